//! The pattern-library reader, and walking with what it accepts. The checksum is recomputed
//! over the input first, so the fuzzer reaches the structural checks behind it (a wrong
//! checksum alone is refused before anything else). A library that parses and indexes is
//! walked on H6's limits: a few footprints, then ticks until it rests; every output finite.
#![no_main]

use gaitmix_core::library::{PatternLibrary, checksum};
use gaitmix_core::model::{RobotParams, Side};
use gaitmix_core::pose::GroundPose;
use gaitmix_mixer::footprint::Footprint;
use gaitmix_mixer::generator::Generator;
use gaitmix_mixer::mix::Patterns;
use gaitmix_mixer::sequence::NOTICE_S;
use gaitmix_mixer::walker::Walker;
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

/// H6's walking parameters, loaded once.
fn h6_params() -> RobotParams {
    static PARAMS: OnceLock<RobotParams> = OnceLock::new();
    *PARAMS.get_or_init(|| gaitmix_robots::h6::robot().expect("H6").model.params)
}

fuzz_target!(|data: &[u8]| {
    let mut bytes = data.to_vec();
    if bytes.len() >= 8 {
        let n = bytes.len() - 8;
        let sum = checksum(&bytes[..n]);
        bytes[n..].copy_from_slice(&sum.to_le_bytes());
    }
    let Ok(lib) = PatternLibrary::parse(&bytes) else {
        return;
    };
    for i in 0..lib.len() {
        let info = lib.info(i).expect("a validated entry");
        for s in [0, info.samples / 2, info.samples - 1] {
            let v = lib.sample(&info, s).expect("a sample inside the pattern");
            assert!(v.iter().all(|x| x.is_finite()));
        }
    }
    let Ok(patterns) = Patterns::new(lib) else {
        return;
    };
    let params = h6_params();
    let g = Generator::new(patterns, &params, Side::Left, GroundPose::default());
    let mut w = Walker::new(g, NOTICE_S);
    for fp in [(90.0, 0.0, 0.0), (160.0, 60.0, 0.0), (0.0, 0.0, 10.0)] {
        let _ = w.command(&Footprint::from_mm_deg(fp.0, fp.1, fp.2));
    }
    // Three steps and the stopping ones; the walker rests well within this at any sample period
    // the reader accepts.
    for _ in 0..20_000 {
        let t = w.tick();
        let s = &t.sample;
        assert!(s.zmp.iter().all(|v| v.is_finite()));
        assert!(s.torso.x.is_finite() && s.torso.y.is_finite() && s.torso.z.is_finite());
        if t.kind.is_none() && w.queued() == 0 && t.t > 0.0 {
            break;
        }
    }
});

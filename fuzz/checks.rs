//! What every fuzz target checks of one input, one function per target. The cargo-fuzz targets
//! (`fuzz/fuzz_targets/*.rs`) call these on libFuzzer's inputs; the workspace's tests
//! (`tests/it/fuzz_seeds.rs`) call them on every committed seed and crash artifact on stable
//! Rust, so a regression of a parser shows up in `cargo test` without the nightly toolchain.
//! Each function panics (the fuzzer's crash) when an input breaks a promise, and returns
//! quietly otherwise.

use std::sync::OnceLock;

use arbitrary::{Arbitrary, Unstructured};
use gaitmix::plot::WalkTrace;
use gaitmix_core::library::{PatternLibrary, checksum};
use gaitmix_core::load::load_robot_from_str;
use gaitmix_core::model::{RobotParams, Side};
use gaitmix_core::pose::GroundPose;
use gaitmix_mixer::footprint::Footprint;
use gaitmix_mixer::generator::Generator;
use gaitmix_mixer::mix::Patterns;
use gaitmix_mixer::planner::Input;
use gaitmix_mixer::scenario::{Commands, Scenario};
use gaitmix_mixer::sequence::NOTICE_S;
use gaitmix_mixer::walker::Walker;
use gaitmix_sim::log::{LogEnd, read_log, recover};

/// H6's walking parameters, loaded once.
fn h6_params() -> RobotParams {
    static PARAMS: OnceLock<RobotParams> = OnceLock::new();
    *PARAMS.get_or_init(|| gaitmix_robots::h6::robot().expect("H6").model.params)
}

/// The scenario parser (`gaitmix run` / `sim` files): any bytes either parse into a scenario
/// whose numbers are all finite and in range, or are a typed error; never a panic.
pub fn scenario(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(sc) = Scenario::parse(text) else {
        return;
    };
    match &sc.commands {
        Commands::Footprints(v) => {
            assert!(!v.is_empty());
            for f in v {
                assert!(f.forward.is_finite() && f.sideward.is_finite() && f.turn.is_finite());
            }
        }
        Commands::Timeline(v) => {
            assert!(!v.is_empty());
            for w in v.windows(2) {
                assert!(w[0].t <= w[1].t, "inputs in time order");
            }
            for i in v {
                assert!(i.t.is_finite() && i.t >= 0.0);
                assert!(i.input.check().is_ok());
            }
        }
    }
    let params = h6_params();
    if let Some(d) = sc.duration_bound(&params) {
        assert!(d >= 0.0);
    }
    let _ = sc.script();
}

/// robot.toml + URDF loading: the input is a robot.toml, a NUL byte, and a URDF. Any bytes
/// either load into a finished model or are a typed error; never a panic or a hang.
pub fn robot(data: &[u8]) {
    let (config, urdf) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, &[][..]),
    };
    let (Ok(config), Ok(urdf)) = (std::str::from_utf8(config), std::str::from_utf8(urdf)) else {
        return;
    };
    let Ok(robot) = load_robot_from_str(config, urdf) else {
        return;
    };
    let m = &robot.model;
    assert!(m.is_finished());
    assert!(m.total_mass().is_finite() && m.total_mass() > 0.0);
    assert_eq!(robot.joint_names.len(), m.n_q());
    assert!(robot.effort.iter().all(|e| e.is_finite() && *e >= 0.0));
    let _ = m.hash();
}

/// The pattern-library reader, and walking with what it accepts. The checksum is recomputed
/// over the input first, so the fuzzer reaches the structural checks behind it (a wrong
/// checksum alone is refused before anything else). A library that parses and indexes is
/// walked on H6's limits: a few footprints, then ticks until it rests; every output finite.
pub fn library(data: &[u8]) {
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
}

/// The MCAP log reader behind `gaitmix plot` (`WalkTrace::from_mcap`) and `gaitmix log
/// recover`: any bytes are a walk, or a typed error; never a panic, an abort on a huge
/// declared size, or a hang. What `recover` writes reads back complete, with the same messages.
pub fn mcap_log(data: &[u8]) {
    let _ = WalkTrace::from_mcap(data);
    let Ok((copy, what)) = recover(data) else {
        return;
    };
    let original = read_log(data).expect("recover read it");
    let again = read_log(&copy).expect("the recovered copy reads");
    assert_eq!(again.end, LogEnd::Complete);
    assert_eq!(again.messages, original.messages);
    assert_eq!(what.messages, original.messages.len());
}

/// One operation on the walker.
#[derive(Arbitrary, Debug)]
enum Op {
    /// A footprint in 0.01 mm and 0.1 degree (± 327 mm, ± 12.7°): mostly inside the limits.
    Footprint {
        forward_mm: i16,
        sideward_mm: i16,
        turn_ddeg: i8,
    },
    /// A footprint of any f64 (NaN, infinities, huge).
    Raw(f64, f64, f64),
    /// The step planner's footprint for a joystick input (any f64), queued when there is one.
    Joystick(f64, f64, f64),
    /// Up to 2047 ticks of 1 ms.
    Ticks(u16),
}

/// The walker's first foot and a sequence of operations.
#[derive(Arbitrary, Debug)]
struct Case {
    right_first: bool,
    ops: Vec<Op>,
}

/// H6 and a walker at rest for each first foot, made once (parsing the 7.6 MB library per
/// input would be most of the work).
fn walkers() -> &'static [Walker<'static>; 2] {
    static WALKERS: OnceLock<[Walker<'static>; 2]> = OnceLock::new();
    WALKERS.get_or_init(|| {
        let robot = gaitmix_robots::h6::robot().expect("H6");
        [Side::Left, Side::Right].map(|first| {
            Walker::from_library(gaitmix_robots::h6::LIBRARY, &robot.model, first)
                .expect("H6 library")
        })
    })
}

/// The walking pattern generator and the sequence manager (`Walker`, the built-in H6 library)
/// fed arbitrary footprint and joystick sequences (the bytes read as a [`Case`], as libFuzzer's
/// `fuzz_target!(|case: Case| ...)` reads them): never a panic; a refused footprint leaves the
/// walker's state as it was; every 1 ms output is finite and the soles stay on or above the
/// ground.
pub fn walker(data: &[u8]) {
    let Ok(case) = Case::arbitrary_take_rest(Unstructured::new(data)) else {
        return;
    };
    let mut w = walkers()[usize::from(case.right_first)].clone();
    for op in case.ops.iter().take(64) {
        let fp = match *op {
            Op::Footprint {
                forward_mm,
                sideward_mm,
                turn_ddeg,
            } => Some(Footprint::from_mm_deg(
                f64::from(forward_mm) * 0.01,
                f64::from(sideward_mm) * 0.01,
                f64::from(turn_ddeg) * 0.1,
            )),
            Op::Raw(a, b, c) => Some(Footprint::from_mm_deg(a, b, c)),
            Op::Joystick(f, s, t) => w.plan(&Input {
                forward: f,
                sideward: s,
                turn: t,
            }),
            Op::Ticks(n) => {
                for _ in 0..(n & 0x7ff) {
                    let t = w.tick();
                    let s = &t.sample;
                    assert!(s.zmp.iter().all(|v| v.is_finite()));
                    for p in [&s.torso, &s.left, &s.right] {
                        assert!(p.x.is_finite() && p.y.is_finite() && p.z.is_finite());
                        assert!(p.yaw.is_finite());
                    }
                    assert!(
                        s.left.z >= -1e-9 && s.right.z >= -1e-9,
                        "soles above the ground"
                    );
                }
                None
            }
        };
        if let Some(fp) = fp {
            let before = *w.state();
            let queued = w.queued();
            if w.command(&fp).is_err() {
                assert_eq!(*w.state(), before, "a refused footprint changes nothing");
                assert_eq!(w.queued(), queued);
            }
        }
    }
}

//! Writes the generated seed corpora of the fuzz targets (`cargo +nightly run --release
//! --example make_seeds` in `fuzz/`); the others are copies of the repository's files
//! (`corpus/scenario/`: examples/ and the mixer's fixtures; `corpus/robot/h6`: H6's robot.toml,
//! a NUL byte, its URDF):
//!
//! - `corpus/mcap_log/`: a short log of a three-frame, two-event walk as `McapLog` writes it,
//!   finished and killed (cut after its last flushed step), with a tiny URDF so it stays small;
//! - `corpus/library/`: the H6 library in compact form at stride 200 (76 kB, every pattern).

use std::io::Cursor;
use std::path::Path;

use gaitmix_sim::log::{Frame, McapLog, Pose3, StepEvent};

const URDF: &str = r#"<robot name="seed"><link name="BODY"/></robot>"#;

fn log(killed: bool) -> Vec<u8> {
    let mut log = McapLog::new(Cursor::new(Vec::new()), "seed", URDF).expect("log");
    let names = vec!["J0".to_string()];
    for k in 0..2 {
        let t = k as f64 * 0.5;
        log.step_event(&StepEvent {
            t,
            index: k + 1,
            kind: "Start",
            foot: "left",
            commanded: [0.1 * k as f64, 0.09, 0.0],
            achieved: None,
        })
        .expect("event");
        for f in 0..3 {
            let t = t + 0.02 * f as f64;
            log.frame(&Frame {
                t,
                links: &[("BODY", Pose3::IDENTITY)],
                joint_names: &names,
                joint_angles: &[0.1],
                joint_targets: &[0.1],
                torso: Pose3::IDENTITY,
                zmp_reference: [0.01 * f as f64, 0.0],
                zmp_measured: Some([0.011 * f as f64, 0.001]),
                support_polygon: &[[0.1, 0.1], [-0.1, 0.1], [-0.1, -0.1]],
            })
            .expect("frame");
        }
        log.flush_step().expect("flush");
    }
    if killed {
        // What a killed writer leaves: everything up to the last flush, no summary or footer.
        let bytes = log.finish().expect("finish").into_inner();
        let summary = mcap::read::footer(&bytes).expect("footer").summary_start as usize;
        return bytes[..summary.saturating_sub(13)].to_vec();
    }
    log.finish().expect("finish").into_inner()
}

fn write(dir: &Path, name: &str, bytes: &[u8]) {
    std::fs::create_dir_all(dir).expect("corpus folder");
    std::fs::write(dir.join(name), bytes).expect("seed written");
}

fn main() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus");
    write(&corpus.join("mcap_log"), "walk.mcap", &log(false));
    write(&corpus.join("mcap_log"), "killed.mcap", &log(true));
    let compact = gaitmix::patterns::library::compact(gaitmix_robots::h6::LIBRARY, 200)
        .expect("the H6 library compacts at stride 200");
    write(&corpus.join("library"), "h6-stride200.gmp", &compact);
}

//! The walking pattern generator and the sequence manager (`Walker`, the built-in H6 library)
//! fed arbitrary footprint and joystick sequences: never a panic; a refused footprint leaves
//! the walker's state as it was; every 1 ms output is finite and the soles stay on or above
//! the ground.
#![no_main]

use std::sync::OnceLock;

use gaitmix_core::model::Side;
use gaitmix_mixer::footprint::Footprint;
use gaitmix_mixer::planner::Input;
use gaitmix_mixer::walker::Walker;
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;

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

fuzz_target!(|case: Case| {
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
});

//! The wire conversions: exact both ways for the control types, and a typed refusal for every
//! kind of bad field a peer can write.

use gaitmix_core::controller::SensorReadings;
use gaitmix_core::library::PatternLibrary;
use gaitmix_core::model::Side;
use gaitmix_core::pose::GroundPose;
use gaitmix_ipc::msg::{Header, MIX_TERMS, SensorsMsg, step_kind};
use gaitmix_ipc::{WireError, wire};
use gaitmix_mixer::footprint::Footprint;
use gaitmix_mixer::generator::Generator;
use gaitmix_mixer::mix::Patterns;
use gaitmix_mixer::walker::rest_pose;

fn with_generator(f: impl FnOnce(&Generator)) {
    let robot = gaitmix_robots::load(None).expect("H6");
    let bytes = gaitmix_robots::library(None).expect("library");
    let lib = PatternLibrary::parse_for(&bytes, robot.model.hash()).expect("parse");
    let patterns = Patterns::new(lib).expect("index");
    let g = Generator::new(
        patterns,
        &robot.model.params,
        Side::Left,
        GroundPose::default(),
    );
    f(&g);
}

#[test]
fn steps_states_and_references_cross_exactly() {
    with_generator(|g| {
        let fp = Footprint {
            forward: 0.12,
            sideward: 0.03,
            turn: 0.0,
        };
        let (step, after) = g.plan(&fp).expect("a start step");
        assert_eq!(wire::step_of(&wire::step(&step), &g.patterns), Ok(step));
        assert_eq!(wire::gen_state_of(&wire::gen_state(&after)), Ok(after));
        let stopping = g.stopping_from(&after);
        assert_eq!(
            wire::stopping_of(&wire::stopping(&stopping), &g.patterns),
            Ok(stopping)
        );
        let body = step.sample(&g.patterns, 300);
        assert_eq!(wire::body_of(&wire::body(&body)), Ok(body));
        let rest = rest_pose(g);
        assert_eq!(wire::body_of(&wire::body(&rest)), Ok(rest));
    });
}

#[test]
fn a_garbled_step_is_refused_with_a_typed_error() {
    with_generator(|g| {
        let (step, _) = g.plan(&Footprint::default()).expect("a start step");
        let good = wire::step(&step);
        let mut m = good;
        m.kind = 42;
        assert_eq!(
            wire::step_of(&m, &g.patterns),
            Err(WireError::BadCode {
                field: "step.kind",
                code: 42
            })
        );
        let mut m = good;
        m.kind = step_kind::NONE;
        assert!(wire::step_of(&m, &g.patterns).is_err());
        let mut m = good;
        m.x_mix.n = MIX_TERMS as u32 + 1;
        assert!(matches!(
            wire::step_of(&m, &g.patterns),
            Err(WireError::BadCode { field: "mix.n", .. })
        ));
        let mut m = good;
        m.x_mix.idx[0] = u16::MAX;
        assert_eq!(
            wire::step_of(&m, &g.patterns),
            Err(WireError::BadStep("mix.idx"))
        );
        let mut m = good;
        m.samples += 1;
        assert_eq!(
            wire::step_of(&m, &g.patterns),
            Err(WireError::BadStep("step.samples"))
        );
        let mut m = good;
        m.stance.x = f64::NAN;
        assert_eq!(
            wire::step_of(&m, &g.patterns),
            Err(WireError::NotFinite {
                field: "step.stance"
            })
        );
        let mut m = good;
        m.swing = 2;
        assert!(matches!(
            wire::step_of(&m, &g.patterns),
            Err(WireError::BadCode {
                field: "step.swing",
                ..
            })
        ));
        let mut s = wire::gen_state(g.state());
        s.mode = 9;
        assert!(wire::gen_state_of(&s).is_err());
    });
}

#[test]
fn garbled_sensors_are_refused_with_a_typed_error() {
    let q = [0.1; 12];
    let r = SensorReadings {
        q: &q,
        ..SensorReadings::NONE
    };
    let mut m = SensorsMsg::zeroed();
    wire::sensors_into(&r, &mut m).expect("fits");
    let back = wire::sensors_of(&m, 12).expect("valid");
    assert_eq!(back.q, &q[..]);
    assert_eq!(back.torso_rotation, r.torso_rotation);
    assert_eq!(
        wire::sensors_of(&m, 13).err(),
        Some(WireError::Mismatch {
            field: "n_q",
            got: 12,
            expected: 13
        })
    );
    let mut bad = m;
    bad.q[3] = f64::INFINITY;
    assert_eq!(
        wire::sensors_of(&bad, 12).err(),
        Some(WireError::NotFinite { field: "q" })
    );
    let mut bad = m;
    bad.torso_rotation = [0.0, 0.0, 0.0, 2.0];
    assert_eq!(
        wire::sensors_of(&bad, 12).err(),
        Some(WireError::NotUnit(2.0))
    );
    let mut bad = m;
    bad.feet[0].kind = 7;
    assert!(matches!(
        wire::sensors_of(&bad, 12),
        Err(WireError::BadCode {
            field: "feet.kind",
            ..
        })
    ));
    let mut bad = m;
    bad.valid = 3;
    assert!(wire::sensors_of(&bad, 12).is_err());
    let mut none = SensorsMsg::zeroed();
    none.valid = 0;
    assert_eq!(wire::sensors_of(&none, 12), Ok(SensorReadings::NONE));
}

#[test]
fn a_stale_or_mistimed_tick_is_refused() {
    let h = Header {
        seq: 5,
        stamp_ns: 5_000_000,
    };
    assert_eq!(wire::check_tick(&h, 5, 1_000_000), Ok(()));
    assert_eq!(
        wire::check_tick(&h, 6, 1_000_000),
        Err(WireError::Sequence {
            got: 5,
            expected: 6
        })
    );
    let late = Header {
        seq: 5,
        stamp_ns: 4_000_000,
    };
    assert_eq!(
        wire::check_tick(&late, 5, 1_000_000),
        Err(WireError::Stamp {
            got_ns: 4_000_000,
            expected_ns: 5_000_000
        })
    );
}

/// Every refusal of the generator crosses with its numbers, the step time of a step time per
/// step (code 8, `UnsupportedPace`) included; an unknown code is a typed error.
#[test]
fn every_step_error_crosses_exactly() {
    use gaitmix_mixer::footprint::{Axis, StepError};
    for e in [
        StepError::NotFinite,
        StepError::OutOfReach {
            axis: Axis::Sideward,
            requested_mm: 150.0,
            limit_mm: 140.0,
        },
        StepError::OutOfReach {
            axis: Axis::TurningForward,
            requested_mm: -130.0,
            limit_mm: -120.0,
        },
        StepError::OutOfReach {
            axis: Axis::TurningSideward,
            requested_mm: 110.0,
            limit_mm: 100.0,
        },
        StepError::CrossingFeet { requested_mm: -3.0 },
        StepError::UnsupportedTurn {
            requested_deg: 25.0,
            limit_deg: 20.0,
        },
        StepError::Reversal {
            start_mm: -120.0,
            end_mm: -100.0,
            limit_mm: 180.0,
        },
        StepError::QueueFull,
        StepError::NotRetargetable,
        StepError::UnsupportedPace {
            requested_ms: 1250.0,
            min_ms: 800.0,
            max_ms: 1100.0,
        },
    ] {
        let (code, v) = wire::step_error_code(&e);
        assert_eq!(wire::step_error_of(code, v).expect("a known code"), e);
    }
    assert!(matches!(
        wire::step_error_of(10, [0.0; 3]),
        Err(WireError::BadCode { .. })
    ));
    // A garbled axis of a reach refusal is refused too, not read as some axis.
    for axis in [4.0, 0.5, -1.0, f64::NAN] {
        assert!(matches!(
            wire::step_error_of(2, [150.0, 140.0, axis]),
            Err(WireError::BadCode { .. })
        ));
    }
}

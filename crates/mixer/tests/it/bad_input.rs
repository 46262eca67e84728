//! Bad input is refused with the key named, never walked as something else: joystick values NaN or beyond [−1, 1], inputs out of time order, an empty
//! file, a footprint a hair beyond its limit, and the walk-duration bound the CLI's time limit
//! rests on.

use gaitmix_core::model::Side;
use gaitmix_mixer::footprint::{Axis, StepError};
use gaitmix_mixer::planner::Input;
use gaitmix_mixer::scenario::Scenario;
use gaitmix_robots::h6;

/// NaN joystick values walked as 0 and values beyond [−1, 1] were clamped, silently.
#[test]
fn joystick_values_that_are_nan_or_beyond_one_are_refused() {
    for (text, key) in [
        ("[[input]]\nt_s = 0.0\nforward = nan\n", "forward = NaN"),
        (
            "[[input]]\nt_s = 0.0\nsideward = -1.0001\n",
            "sideward = -1.0001",
        ),
        ("[[input]]\nt_s = 0.0\nturn = inf\n", "turn = inf"),
    ] {
        let msg = Scenario::parse(text).expect_err(text).to_string();
        assert!(
            msg.contains(key) && msg.contains("input 1"),
            "{text:?}: {msg}"
        );
    }
    let e = Input {
        forward: 0.5,
        sideward: f64::NAN,
        turn: 0.0,
    }
    .check()
    .expect_err("NaN");
    assert_eq!(e.component, "sideward");
    assert!(
        Input {
            forward: -1.0,
            sideward: 1.0,
            turn: 0.0
        }
        .check()
        .is_ok()
    );
}

/// `[[input]]` entries out of time order were applied in file order.
#[test]
fn inputs_out_of_time_order_are_refused() {
    let text = "[[input]]\nt_s = 0.0\nforward = 1.0\n[[input]]\nt_s = 5.0\n[[input]]\nt_s = 4.9\n";
    let msg = Scenario::parse(text).expect_err("out of order").to_string();
    assert!(
        msg.contains("input 3") && msg.contains("time order"),
        "{msg}"
    );
}

/// An empty scenario said "either [[step]] or [[input]], not both".
#[test]
fn an_empty_scenario_says_it_has_no_entries() {
    for text in ["", "first = \"left\"\n"] {
        let msg = Scenario::parse(text).expect_err("empty").to_string();
        assert!(msg.contains("no [[step]] and no [[input]]"), "{msg}");
    }
}

/// 160.0000001 mm was reported as "160.0 mm is beyond the limit 160.0 mm".
#[test]
fn a_footprint_a_hair_beyond_its_limit_prints_the_digits_that_differ() {
    let e = StepError::OutOfReach {
        axis: Axis::Forward,
        requested_mm: 160.000_000_1,
        limit_mm: 160.0,
    };
    assert_eq!(
        e.to_string(),
        "forward offset 160.0000001 mm is beyond the limit 160.0000000 mm"
    );
    let e = StepError::OutOfReach {
        axis: Axis::Sideward,
        requested_mm: 150.0,
        limit_mm: 140.0,
    };
    assert_eq!(
        e.to_string(),
        "sideward offset 150.0 mm is beyond the limit 140.0 mm"
    );
}

/// The bound `gaitmix run` and `sim` compare with their time limit: a step per footprint of the
/// longest step time (of its own step time, scaled alike, where it has one) plus three; none
/// for a timeline that never stops.
#[test]
fn the_duration_bound_counts_every_footprint_and_sees_endless_timelines() {
    let params = h6::robot().expect("H6").model.params;
    let mut text = String::new();
    for _ in 0..100 {
        text.push_str("[[step]]\nforward_mm = 90\n");
    }
    let sc = Scenario::parse(&text).expect("valid");
    assert_eq!(sc.duration_bound(&params), Some(103.0 * 1.2));
    // A footprint with its own step time counts that time, scaled as the longest step (H6's
    // 1.2 s start and stop steps against its 1.0 s normal one): 100 steps of 1.4 s take 140 s,
    // more than 103 of 1.2 s.
    let slow = text.replace("forward_mm = 90\n", "forward_mm = 90\nstep_ms = 1400\n");
    let sc = Scenario::parse(&slow).expect("valid");
    let bound = sc.duration_bound(&params).expect("ends");
    assert!(
        (bound - (100.0 * 1.4 * 1.2 + 3.0 * 1.2)).abs() < 1e-9,
        "{bound}"
    );
    assert!((sc.expected_duration() - (100.0 * 1.4 + 4.0)).abs() < 1e-9);
    let walking = Scenario::parse("[[input]]\nt_s = 0.0\nforward = 1.0\n").expect("valid");
    assert_eq!(walking.duration_bound(&params), None);
    let stopping = Scenario::parse("[[input]]\nt_s = 0.0\nforward = 1.0\n[[input]]\nt_s = 20.0\n")
        .expect("valid");
    assert_eq!(stopping.duration_bound(&params), Some(20.0 + 3.0 * 1.2));
    assert_eq!(stopping.first, Side::Left);
}

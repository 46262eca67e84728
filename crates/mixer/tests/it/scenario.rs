//! Scenario files: what a person writes is validated into the main planner's script, and what
//! is wrong is refused with the entry and key named.

use gaitmix_core::model::Side;
use gaitmix_mixer::main_planner::Script;
use gaitmix_mixer::scenario::{Scenario, ScenarioError};

#[test]
fn a_footprint_scenario_becomes_its_script() {
    let sc = Scenario::parse(
        "first = \"right\"\nclamp = true\n[[step]]\nforward_mm = 90\n[[step]]\nsideward_mm = 40\nturn_deg = 10\n",
    )
    .expect("valid");
    assert_eq!(sc.first, Side::Right);
    let Script::Footprints { list, clamp, .. } = sc.script() else {
        panic!("footprints")
    };
    assert!(clamp);
    assert_eq!(list.len(), 2);
    assert_eq!(list[0].forward, 0.090);
    assert_eq!(list[1].sideward, 0.040);
    assert_eq!(list[1].turn, 10f64.to_radians());
}

#[test]
fn a_timeline_keeps_its_order_and_values() {
    let sc =
        Scenario::parse("[[input]]\nt_s = 0.0\nforward = 0.5\n[[input]]\nt_s = 2.5\nturn = -1.0\n")
            .expect("valid");
    assert_eq!(sc.first, Side::Left);
    let Script::Timeline(list) = sc.script() else {
        panic!("timeline")
    };
    assert_eq!(list.len(), 2);
    assert_eq!((list[0].t, list[0].input.forward), (0.0, 0.5));
    assert_eq!((list[1].t, list[1].input.turn), (2.5, -1.0));
}

#[test]
fn bad_scenarios_are_refused_with_the_entry_named() {
    let cases: [(&str, &str); 7] = [
        ("first = \"left\"\n", "no [[step]] and no [[input]]"),
        (
            "[[step]]\nforward_mm = 1\n[[input]]\nt_s = 0.0\n",
            "both [[step]] and [[input]]",
        ),
        ("[[step]]\nforward_mm = nan\n", "step 1: forward_mm = NaN"),
        (
            "[[step]]\n[[step]]\nturn_deg = inf\n",
            "step 2: turn_deg = inf",
        ),
        (
            "[[input]]\nt_s = 0.0\nforward = 1.5\n",
            "input 1: forward = 1.5 must be in [-1, 1]",
        ),
        (
            "[[input]]\nt_s = 2.0\n[[input]]\nt_s = 1.0\n",
            "input 2: t_s = 1 s comes before the previous input's 2 s",
        ),
        ("[[step]]\nforwrd_mm = 90\n", "unknown field `forwrd_mm`"),
    ];
    for (text, expected) in cases {
        let e = Scenario::parse(text).expect_err(text);
        let msg = e.to_string();
        assert!(msg.contains(expected), "{text:?}: {msg:?}");
        assert!(!matches!(e, ScenarioError::Io(..)));
    }
}

/// `cadence` (a step time per step): "fixed" by default, "natural" on request; anything else is refused by
/// the parser with the value named.
#[test]
fn the_cadence_is_fixed_unless_natural_is_asked_for() {
    use gaitmix_mixer::Cadence;
    let timeline = "[[input]]\nt_s = 0.0\nforward = 0.5\n";
    let sc = Scenario::parse(timeline).expect("valid");
    assert_eq!(sc.cadence, Cadence::Fixed);
    let sc = Scenario::parse(&format!("cadence = \"natural\"\n{timeline}")).expect("valid");
    assert_eq!(sc.cadence, Cadence::Natural);
    match Scenario::parse(&format!("cadence = \"quick\"\n{timeline}")) {
        Err(ScenarioError::Parse(e)) => assert!(e.to_string().contains("quick"), "{e}"),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

/// `[[push]]`: pushes on the torso, in file order, SI units (the point from mm to m); none by
/// default; a negative start, a duration that is not positive, a non-finite force or point, a
/// force of other than three components and unknown keys are refused with the push named.
#[test]
fn pushes_are_read_in_si_units_and_bad_ones_refused() {
    use gaitmix_mixer::scenario::Push;
    let steps = "[[step]]\n[[step]]\n";
    assert!(Scenario::parse(steps).expect("valid").pushes.is_empty());
    let text = format!(
        "{steps}[[push]]\nt_s = 3.5\nduration_s = 0.1\nforce_n = [250, 0, 0]\n\
         [[push]]\nt_s = 1.0\nduration_s = 0.2\nforce_n = [0, -30, 5]\npoint_mm = [10, 0, 100]\n"
    );
    let sc = Scenario::parse(&text).expect("valid");
    assert_eq!(
        sc.pushes,
        vec![
            Push::at_com(3.5, 0.1, [250.0, 0.0, 0.0]),
            Push {
                t: 1.0,
                duration: 0.2,
                force: [0.0, -30.0, 5.0],
                point: Some([0.01, 0.0, 0.1]),
            },
        ]
    );
    assert!(sc.pushes[0].acts_at(3.5) && sc.pushes[0].acts_at(3.59));
    assert!(!sc.pushes[0].acts_at(3.6) && !sc.pushes[0].acts_at(3.49));
    let bad = [
        (
            "t_s = -1.0\nduration_s = 0.1\nforce_n = [1, 0, 0]",
            "push 1: t_s = -1",
        ),
        (
            "t_s = 1.0\nduration_s = 0.0\nforce_n = [1, 0, 0]",
            "push 1: duration_s = 0",
        ),
        (
            "t_s = 1.0\nduration_s = nan\nforce_n = [1, 0, 0]",
            "push 1: duration_s = NaN",
        ),
        (
            "t_s = 1.0\nduration_s = 0.1\nforce_n = [inf, 0, 0]",
            "push 1: force_n = inf",
        ),
        (
            "t_s = 1.0\nduration_s = 0.1\nforce_n = [1, 0, 0]\npoint_mm = [0, nan, 0]",
            "push 1: point_mm = NaN",
        ),
        // Finite, but beyond any push a robot meets (single-precision physics made it inf).
        (
            "t_s = 1.0\nduration_s = 0.1\nforce_n = [0, 1e300, 0]",
            "push 1: force_n = 1e300",
        ),
        (
            "t_s = 1.0\nduration_s = 0.1\nforce_n = [1, 0, 0]\npoint_mm = [0, 0, 2e4]",
            "push 1: point_mm = 20000",
        ),
        (
            "t_s = 1.0\nduration_s = 0.1\nforce_n = [1, 0]",
            "invalid length 2",
        ),
        (
            "t_s = 1.0\nduration_s = 0.1\nforce = [1, 0, 0]",
            "unknown field `force`",
        ),
    ];
    for (push, expected) in bad {
        let text = format!("{steps}[[push]]\n{push}\n");
        let msg = Scenario::parse(&text).expect_err(&text).to_string();
        assert!(msg.contains(expected), "{push:?}: {msg:?}");
    }
}

/// A step time per step (`[[step]] step_ms`): each footprint is walked at its own step time,
/// mixed from H6's pace families, as commanded; one the families do not cover is refused with
/// `UnsupportedPace` naming their range, and the walk goes on.
#[test]
fn each_step_takes_its_own_step_time() {
    use gaitmix_mixer::footprint::StepError;
    use gaitmix_mixer::play::play;
    use gaitmix_mixer::step::StepKind;
    let sc = Scenario::parse(
        "[[step]]\nforward_mm = 60\n\
         [[step]]\nforward_mm = 120\nstep_ms = 800\n\
         [[step]]\nforward_mm = 100\nturn_deg = 12\nstep_ms = 950\n\
         [[step]]\nforward_mm = 80\nsideward_mm = 50\nturn_deg = -7\nstep_ms = 1100\n\
         [[step]]\nforward_mm = 80\nstep_ms = 1500\n\
         [[step]]\nforward_mm = 40\nsideward_mm = 30\n",
    )
    .expect("valid");
    assert_eq!(
        sc.step_times,
        [None, Some(0.8), Some(0.95), Some(1.1), Some(1.5), None]
    );
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let mut w = gaitmix_mixer::Walker::from_paces(
        gaitmix_robots::h6::LIBRARY,
        gaitmix_robots::h6::PACES,
        &robot.model,
        sc.first,
    )
    .expect("walker");
    let walk = play(&mut w, sc.script(), 60_000);
    assert!(!walk.cut);
    // Footprint 5 (index 4): 1.5 s is beyond H6's families.
    assert_eq!(walk.rejected.len(), 1, "{:?}", walk.rejected);
    assert_eq!(walk.rejected[0].at, 4);
    let (lo, hi) = w.generator().step_time_range();
    assert!(matches!(
        walk.rejected[0].error,
        StepError::UnsupportedPace { min_ms, max_ms, .. }
            if (min_ms, max_ms) == (lo * 1e3, hi * 1e3)
    ));
    let dt = w.dt();
    // Start (1.2 s of [walk]), then 0.8, 0.95, 1.1 s and the nominal 1.0 s; then the stop.
    let commanded = [(0, 1.2), (1, 0.8), (2, 0.95), (3, 1.1), (5, 1.0)];
    for (p, (i, t)) in walk.played.iter().zip(commanded) {
        let d = p.step.duration(dt);
        assert!((d - t).abs() <= dt, "footprint {i}: {d} s, commanded {t} s");
        let fp = match &sc.commands {
            gaitmix_mixer::scenario::Commands::Footprints(l) => l[i],
            _ => unreachable!(),
        };
        let f = p.step.footprint;
        assert!(
            (f.forward - fp.forward).abs() < 1e-9
                && (f.sideward - fp.sideward).abs() < 1e-9
                && (f.turn - fp.turn).abs() < 1e-9,
            "footprint {i}: {f:?} against {fp:?}"
        );
    }
    assert_eq!(
        walk.played.last().map(|p| p.step.kind),
        Some(StepKind::Stop)
    );
}

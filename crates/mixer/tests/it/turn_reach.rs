//! A turning step's own reach (robot.toml `limits.turn_forward_mm`, `turn_sideward_mm`): a
//! turning footprint beyond it is refused naming it, the same footprint without a turn is
//! taken, clamping and the joystick planner keep turning steps inside it, and the turning
//! walk's own footprints (Section 6.2) are taken beyond it, while walking or turning but not
//! from rest. Without the keys nothing changes:
//! the limits and the model hash are those of the straight steps.

use gaitmix_core::library::PatternLibrary;
use gaitmix_core::load::load_robot_from_str;
use gaitmix_core::model::Side;
use gaitmix_core::params::RobotParams;
use gaitmix_core::pose::GroundPose;
use gaitmix_mixer::footprint::{Axis, Footprint, StepError};
use gaitmix_mixer::generator::Generator;
use gaitmix_mixer::mix::Patterns;
use gaitmix_mixer::planner::{Input, plan_step};
use gaitmix_robots::h6::{LIBRARY as H6_LIBRARY, ROBOT_TOML, URDF};

/// H6's robot.toml with `lines` added to its `[limits]`.
fn h6_with(lines: &str) -> gaitmix_core::load::LoadedRobot {
    let toml = ROBOT_TOML.replacen("[limits]\n", &format!("[limits]\n{lines}\n"), 1);
    assert_ne!(toml, ROBOT_TOML, "H6's robot.toml has a [limits] table");
    load_robot_from_str(&toml, URDF).expect("loads")
}

fn generator(params: &RobotParams) -> Generator<'static> {
    // H6's library read as it is, whatever the hash of `params`' model.
    let lib = PatternLibrary::parse(H6_LIBRARY).expect("H6's library");
    let patterns = Patterns::new(lib).expect("its index");
    Generator::new(patterns, params, Side::Left, GroundPose::default())
}

/// A plan refused for a turning step's forward reach.
fn beyond_turning_forward<T>(r: Result<T, StepError>) -> bool {
    matches!(
        r,
        Err(StepError::OutOfReach {
            axis: Axis::TurningForward,
            ..
        })
    )
}

fn fp(forward_mm: f64, sideward_mm: f64, turn_deg: f64) -> Footprint {
    Footprint::from_mm_deg(forward_mm, sideward_mm, turn_deg)
}

#[test]
fn without_the_keys_a_turning_step_reaches_as_far_as_a_straight_one() {
    let h6 = gaitmix_robots::h6::robot().expect("H6");
    let p = &h6.model.params;
    assert_eq!(p.turn_forward_limit, p.forward_limit.max(p.backward_limit));
    assert_eq!(p.turn_sideward_limit, p.sideward_limit);
    let l = generator(p).limits;
    assert_eq!(l.reach(true), l.reach(false));
    // The keys at the straight limits change nothing, the hash included (H6's shipped library
    // is keyed by it); a cut changes the hash.
    let same = h6_with(&format!(
        "turn_forward_mm = {}\nturn_sideward_mm = {}",
        p.forward_limit * 1e3,
        p.sideward_limit * 1e3
    ));
    assert_eq!(same.model.hash(), h6.model.hash());
    let cut = h6_with("turn_forward_mm = 100\nturn_sideward_mm = 60");
    assert_ne!(cut.model.hash(), h6.model.hash());
    assert_eq!(cut.model.params.turn_forward_limit, 0.100);
    assert_eq!(cut.model.params.turn_sideward_limit, 0.060);
}

#[test]
fn a_turning_footprint_beyond_its_reach_is_refused_naming_it_and_the_straight_one_is_taken() {
    let cut = h6_with("turn_forward_mm = 120\nturn_sideward_mm = 60");
    let g = generator(&cut.model.params);
    let l = g.limits;
    // H6's turning walk's own footprints reach less far than 120 mm forward (108.5 mm) and
    // 60 mm out: the keys are the reach.
    assert_eq!(l.reach(true), [0.120, 0.120, 0.060]);
    assert_eq!(l.reach(false), [0.160, 0.160, 0.140]);
    let refused = |f: Footprint| g.validate(&f).expect_err("beyond the turning reach");
    for (f, axis, limit_mm) in [
        (fp(135.0, 0.0, 10.0), Axis::TurningForward, 120.0),
        (fp(-135.0, 0.0, -15.0), Axis::TurningForward, -120.0),
        (fp(50.0, 80.0, 20.0), Axis::TurningSideward, 60.0),
        // Beyond the straight limit too: named as the straight limit.
        (fp(170.0, 0.0, 10.0), Axis::Forward, 120.0),
    ] {
        match refused(f) {
            StepError::OutOfReach {
                axis: a,
                limit_mm: lim,
                ..
            } => {
                assert_eq!(a, axis, "{f:?}");
                assert!((lim - limit_mm).abs() < 1e-9, "{f:?}: limit {lim}");
            }
            e => panic!("{f:?}: {e}"),
        }
    }
    assert!(
        refused(fp(135.0, 0.0, 10.0))
            .to_string()
            .contains("turning step's forward offset"),
        "the message names the turning reach"
    );
    // The same footprints without a turn, and turning ones at the reach, are taken.
    for f in [
        fp(135.0, 0.0, 0.0),
        fp(-135.0, 0.0, 0.0),
        fp(50.0, 80.0, 0.0),
        fp(120.0, 60.0, 20.0),
        fp(-120.0, 0.0, -10.0),
    ] {
        g.validate(&f).unwrap_or_else(|e| panic!("{f:?}: {e}"));
    }
    // Clamping brings a turning footprint to the turning reach, a straight one to the limits.
    let (c, how) = g.clamp(&fp(150.0, 100.0, 10.0));
    assert_eq!((c.forward, c.sideward), (0.120, 0.060));
    assert_eq!(how.forward_from, Some(0.150));
    assert_eq!(how.sideward_from, Some(0.100));
    let (c, how) = g.clamp(&fp(150.0, 100.0, 0.0));
    assert_eq!((c.forward, c.sideward), (0.150, 0.100));
    assert!(how.is_none());
    // The joystick planner: a full stick forward while turning steps to the turning reach.
    let s = g.state();
    let turning = plan_step(
        &g,
        s,
        &Input {
            forward: 1.0,
            sideward: 0.0,
            turn: 1.0,
        },
    )
    .expect("a step");
    assert_eq!(turning.forward, 0.120);
    g.validate(&turning).expect("inside the limits");
    let straight = plan_step(
        &g,
        s,
        &Input {
            forward: 1.0,
            sideward: 0.0,
            turn: 0.0,
        },
    )
    .expect("a step");
    assert_eq!(straight.forward, 0.160);
}

#[test]
fn the_turning_walks_own_footprints_are_taken_whatever_the_turning_reach() {
    // A reach of 1 mm: the turning walk's own footprints of Section 6.2 (the segments as built
    // and checked) are still taken, step after step, both ways; a footprint 1 mm beside one is
    // held to the reach.
    let tiny = h6_with("turn_forward_mm = 1\nturn_sideward_mm = 1");
    let g = generator(&tiny.model.params);
    assert_eq!(g.limits.reach(true), [0.001, 0.001, 0.001]);
    for (turn_deg, backward) in [(10.0, false), (-20.0, false), (15.0, true)] {
        let turn = f64::to_radians(turn_deg);
        let mut s = *g.state();
        // From rest the first step is a start step, not a turning one: the own footprint is
        // held to the limits there like any other.
        let own = g
            .turning_walk_footprint(&s, turn, backward)
            .expect("an angle of the library's range");
        assert!(
            beyond_turning_forward(g.plan_from(&s, &own)),
            "from rest: {own:?}"
        );
        // The walk starts straight (a start step in place), then turns.
        let (_, after) = g.plan_from(&s, &fp(0.0, 0.0, 0.0)).expect("start step");
        s = after;
        for k in 0..6 {
            let own = g
                .turning_walk_footprint(&s, turn, backward)
                .expect("an angle of the library's range");
            assert!(own.forward.abs() > 0.001, "beyond the reach: {own:?}");
            assert!(
                g.validate(&own).is_err(),
                "validate alone holds it to the reach"
            );
            let (_, after) = g
                .plan_from(&s, &own)
                .unwrap_or_else(|e| panic!("{turn_deg} deg step {k} {own:?}: {e}"));
            let beside = Footprint {
                forward: own.forward - 0.001f64.copysign(own.forward),
                ..own
            };
            assert!(
                beyond_turning_forward(g.plan_from(&s, &beside)),
                "{turn_deg} deg step {k}: {beside:?} is held to the reach"
            );
            s = after;
        }
    }
}

#[test]
fn clamping_keeps_the_turning_walks_own_footprint_and_brings_any_other_to_the_reach() {
    // `clamp = true` scenarios: the walker clamps each footprint before it plans it. At a
    // 1 mm turning reach, once walking, the turning walk's own footprint is left as it is (the
    // generator takes it), a footprint beside it is brought to the reach.
    let tiny = h6_with("turn_forward_mm = 1\nturn_sideward_mm = 1");
    let mut w = gaitmix_mixer::walker::Walker::new(
        generator(&tiny.model.params),
        gaitmix_mixer::sequence::NOTICE_S,
    );
    let turn = f64::to_radians(10.0);
    let at_rest = w
        .generator()
        .turning_walk_footprint(w.generator().state(), turn, false)
        .expect("the library's angle");
    // At rest the first step is a start step: the own footprint is clamped like any other.
    let (c, how) = w.clamp(&at_rest);
    assert_eq!(c.forward, 0.001, "{how:?}");
    w.command(&fp(0.0, 0.0, 0.0))
        .expect("a start step in place");
    // As many turning steps as the walker's queue holds after the start step.
    for k in 0..3 {
        let own = w
            .generator()
            .turning_walk_footprint(w.generator().state(), turn, false)
            .expect("the library's angle");
        let (c, how) = w.clamp(&own);
        assert_eq!(c, own, "step {k}");
        assert!(how.is_none(), "step {k}: {how:?}");
        let beside = Footprint {
            forward: own.forward - 0.001,
            ..own
        };
        let (c, how) = w.clamp(&beside);
        assert_eq!(c.forward, 0.001, "step {k}");
        assert_eq!(how.forward_from, Some(beside.forward));
        w.command(&own)
            .unwrap_or_else(|e| panic!("step {k} {own:?}: {e}"));
    }
}

//! Stepping to catch a push, in the closed loop on the simulated H6 (beyond the paper): a 0.1 s
//! push on the torso that the balancer alone does not survive while stepping in place is caught
//! by moving the step it hits and the next ones; with capture stepping on and no push, the walk
//! is the walk without it, footprint for footprint.

use gaitmix_core::load::LoadedRobot;
use gaitmix_mixer::footprint::Footprint;
use gaitmix_mixer::main_planner::Script;
use gaitmix_sim::closed_loop::{LoopConfig, Push, run};
use gaitmix_sim::report::Report;

/// The push: 250 N forward for 0.1 s at 3.85 s, late in the fourth step of stepping in place
/// (the balancer alone survives 200 N from this side: docs/results.md).
const PUSH: Push = Push::at_com(3.85, 0.1, [250.0, 0.0, 0.0]);

/// 250 N forwards at 3.4 s: the fourth step of stepping in place (3.2-4.2 s) has just lifted its
/// foot.
const EARLY: Push = Push::at_com(3.4, 0.1, [250.0, 0.0, 0.0]);

fn walk(robot: &LoadedRobot, stepping: bool, pushes: Vec<Push>, fps: &[Footprint]) -> Report {
    walk_logged(robot, stepping, pushes, fps, None)
}

/// [`walk`], writing an MCAP log to `log`.
fn walk_logged(
    robot: &LoadedRobot,
    stepping: bool,
    pushes: Vec<Push>,
    fps: &[Footprint],
    log: Option<&std::path::Path>,
) -> Report {
    let mut cfg = LoopConfig::for_robot(robot);
    cfg.paces = gaitmix_robots::paces(None).expect("H6's pace families");
    cfg.capture.enabled = stepping;
    cfg.pushes = pushes;
    cfg.max_s = 20.0;
    run(
        robot,
        gaitmix_robots::h6::LIBRARY,
        Script::Footprints {
            list: fps,
            clamp: false,
            step_times: &[],
        },
        &cfg,
        log,
        &mut |_| {},
    )
    .expect("runs")
}

#[test]
fn stepping_catches_a_push_the_balancer_alone_does_not() {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let fps = [Footprint::default(); 10];
    let alone = walk(&robot, false, vec![PUSH], &fps);
    let stepping = walk(&robot, true, vec![PUSH], &fps);
    println!(
        "250 N forward push: balancer alone fell {} at {:?} s; stepping fell {} (tilt up to {:.1} deg), {} steps moved: {:?}",
        alone.fell,
        alone.fell_at,
        stepping.fell,
        stepping.max_tilt.to_degrees(),
        stepping.captured.len(),
        stepping
            .captured
            .iter()
            .map(|(t, _, m)| (*t, (m.forward * 1e3).round(), (m.sideward * 1e3).round()))
            .collect::<Vec<_>>()
    );
    assert!(
        alone.fell,
        "the balancer alone survives: not a test of stepping"
    );
    assert!(!stepping.fell, "fell at {:?} s", stepping.fell_at);
    assert!(
        stepping
            .captured
            .iter()
            .any(|(t, _, m)| *t >= PUSH.t && *t < PUSH.t + 0.2 && m.forward > 0.02),
        "the step the push hit was not moved forward"
    );
    // Every step moved stays inside the step limits.
    let lim = {
        let w = gaitmix_mixer::walker::Walker::from_library(
            gaitmix_robots::h6::LIBRARY,
            &robot.model,
            gaitmix_core::model::Side::Left,
        )
        .expect("walker");
        w.generator().limits
    };
    for (_, _, m) in &stepping.captured {
        assert!(m.forward <= lim.forward + 1e-12 && m.forward >= -lim.backward - 1e-12);
        assert!(m.sideward >= 0.0 && m.sideward <= lim.sideward + 1e-12);
    }
    // The robot walked on from where it was caught: it ends ahead of where it stood.
    let last = stepping.footprints.last().expect("steps");
    assert!(last.achieved.x > 0.1, "ended at x = {} m", last.achieved.x);
}

#[test]
fn without_a_push_capture_stepping_changes_nothing() {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let fps = [Footprint::from_mm_deg(100.0, 0.0, 0.0); 6];
    let off = walk(&robot, false, Vec::new(), &fps);
    let on = walk(&robot, true, Vec::new(), &fps);
    assert!(on.captured.is_empty(), "moved {:?}", on.captured);
    assert_eq!(on.footprints, off.footprints);
    assert_eq!(on.commanded, off.commanded);
}

/// A push early in a step and one from the side: the step the push hits is taken again at the
/// quickest pace (0.6 s on the same clock, so it lands 0.36 s sooner) and, its foot in the air,
/// steps out sideways towards the fall.
#[test]
fn an_early_push_is_caught_by_a_quicker_step_and_a_side_push_by_a_step_out() {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let fps = [Footprint::default(); 10];
    let early = EARLY;
    // To the right, 300 N at 3.5 s, while the right foot swings.
    let side = Push::at_com(3.5, 0.1, [0.0, -300.0, 0.0]);
    for (name, push) in [("early forward", early), ("right", side)] {
        let alone = walk(&robot, false, vec![push], &fps);
        let stepping = walk(&robot, true, vec![push], &fps);
        let moved: Vec<_> = stepping
            .captured
            .iter()
            .map(|(t, _, m)| (*t, (m.forward * 1e3).round(), (m.sideward * 1e3).round()))
            .collect();
        println!(
            "{name} push: balancer alone fell {} at {:?} s; stepping fell {} (tilt up to {:.1} deg), moved {moved:?}",
            alone.fell,
            alone.fell_at,
            stepping.fell,
            stepping.max_tilt.to_degrees(),
        );
        assert!(alone.fell, "{name}: the balancer alone survives");
        assert!(!stepping.fell, "{name}: fell at {:?} s", stepping.fell_at);
        // The step the push hit moved within 0.1 s of the push ...
        let (_, _, hit) = stepping
            .captured
            .iter()
            .find(|(t, _, _)| *t >= push.t && *t < push.t + 0.1)
            .unwrap_or_else(|| panic!("{name}: the step the push hit was not moved: {moved:?}"));
        // ... and ended sooner: the next step's footprint was asked for (100 ms before the
        // step's end) before 4.05 s; at the 1.0 s pace it would have been at 4.1 s.
        assert!(
            stepping
                .captured
                .iter()
                .any(|(t, _, _)| *t > push.t + 0.1 && *t < 4.05),
            "{name}: the step the push hit did not end sooner: {moved:?}"
        );
        if push.force[1] != 0.0 {
            assert!(hit.sideward > 0.05, "{name}: no step out: {moved:?}");
        } else {
            assert!(hit.forward > 0.05, "{name}: not moved forward: {moved:?}");
        }
    }
}

/// A step moved mid-step is logged again with the footprint it now lands on: each step's last
/// event before it lands commands exactly where its landing event says it was commanded to,
/// and the step the push hit has a second, moved, event (the foot as first commanded would
/// otherwise stay on the operator's screen while the foot lands 150 mm away).
#[test]
fn a_step_moved_mid_step_is_logged_again_with_its_moved_footprint() {
    use gaitmix_sim::log::{StepEventMsg, TOPIC_STEP_EVENTS, read_log, read_topic};
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let fps = [Footprint::default(); 10];
    let push = EARLY;
    let dir = std::env::temp_dir().join(format!("gaitmix-moved-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("moved.mcap");
    let r = walk_logged(&robot, true, vec![push], &fps, Some(&path));
    let bytes = std::fs::read(&path).expect("log");
    let _ = std::fs::remove_dir_all(&dir);
    assert!(!r.fell, "fell at {:?} s", r.fell_at);
    let log = read_log(&bytes).expect("readable log");
    let messages: Vec<(String, u64, Vec<u8>)> = log
        .messages
        .iter()
        .map(|m| (log.topic(m).to_string(), m.log_time, m.data.clone()))
        .collect();
    let events: Vec<(u64, StepEventMsg)> =
        read_topic(&messages, TOPIC_STEP_EVENTS).expect("step events");
    let xy = |e: &StepEventMsg| [e.commanded.x, e.commanded.y, e.commanded.yaw];
    let mut moves = 0;
    let mut hit = None;
    for index in 1..=r.steps {
        let of: Vec<&(u64, StepEventMsg)> =
            events.iter().filter(|(_, e)| e.index == index).collect();
        let before: Vec<_> = of.iter().filter(|(_, e)| e.achieved.is_none()).collect();
        let landed: Vec<_> = of.iter().filter(|(_, e)| e.achieved.is_some()).collect();
        assert!(!before.is_empty(), "step {index}: no start event");
        assert!(landed.len() <= 1, "step {index}: {} landings", landed.len());
        if let (Some((_, last)), Some((_, land))) = (before.last(), landed.first()) {
            assert_eq!(
                xy(last),
                xy(land),
                "step {index}: the footprint logged before landing is not the one landed on"
            );
        }
        moves += before.len() - 1;
        if before.len() > 1 {
            let (ns, first) = before[0];
            let (moved_ns, moved) = before[1];
            // A step may move on the tick it starts (after the start is booked).
            assert!(
                *moved_ns >= *ns,
                "step {index}: the move is logged before the start"
            );
            let t = *moved_ns as f64 * 1e-9;
            let shift = (moved.commanded.x - first.commanded.x)
                .hypot(moved.commanded.y - first.commanded.y);
            if (push.t..push.t + 0.1).contains(&t) {
                hit = Some(shift);
            }
        }
    }
    assert_eq!(
        events.len(),
        2 * r.steps + moves,
        "events: two per step and one per mid-step move"
    );
    let shift = hit.expect("the step the push hit has no moved event");
    println!(
        "{moves} moved events; the step the push hit moved {:.0} mm",
        shift * 1e3
    );
    assert!(shift > 0.05, "the logged move is only {shift} m");
}

/// The pendulum's bound (`gaitmix robot push-bound`, `gaitmix_mixer::push_bound`) against the
/// simulated H6: a push just after a touchdown (4.1 s: the fourth step's swing foot landed at
/// 0.9 s of its 1.0 s) waits longest for the next one (0.64 s, the next step at its quickest
/// pace), so stepping can add at most `ΔF(0.64 s)` to the push the balancer alone falls to.
/// The balancer alone falls to `FAILS` forwards then; stepping, which the bound says cannot
/// stand above `FAILS + ΔF`, falls to the first 10 N above it. The pendulum's figures are H6's:
/// its mass, its centre of mass at the nominal posture, its forward step limit, its 0.6 s pace.
#[test]
fn above_the_pendulum_bound_stepping_falls_as_the_balancer_alone_does() {
    use gaitmix_mixer::push_bound::RobotBound;
    const FAILS: f64 = 250.0;
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let rb = RobotBound::new(&robot, 0.1).expect("H6's pendulum");
    let (p, tau) = (&robot.model.params, rb.worst_touchdown());
    let bound = rb.pendulum;
    let above = ((FAILS + bound.extra_force(tau)) / 10.0).floor() * 10.0 + 10.0;
    let at = |force: f64| {
        Push::at_com(
            3.2 + p.normal_step - 0.5 * p.double_support,
            0.1,
            [force, 0.0, 0.0],
        )
    };
    let fps = [Footprint::default(); 10];
    let alone = walk(&robot, false, vec![at(FAILS)], &fps);
    let stepping = walk(&robot, true, vec![at(above)], &fps);
    println!(
        "push at {:.2} s, touchdown {tau:.2} s later: balancer alone at {FAILS} N fell {}; bound {:.1} N; stepping at {above} N fell {} ({} steps moved)",
        at(0.0).t,
        alone.fell,
        FAILS + bound.extra_force(tau),
        stepping.fell,
        stepping.captured.len()
    );
    assert!(
        alone.fell,
        "the balancer alone stands {FAILS} N: FAILS is not its limit here"
    );
    // Stepping acted (the bound is about a robot that steps; that stepping catches pushes the
    // balancer alone does not is the tests above).
    assert!(!stepping.captured.is_empty(), "no step was moved");
    assert!(
        stepping.fell,
        "stepping stood {above} N, above the pendulum's bound {:.1} N",
        FAILS + bound.extra_force(tau)
    );
}

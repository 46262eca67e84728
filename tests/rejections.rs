//! Refused footprints in the runners: `gaitmix run` (the walk runner) and the closed loop of
//! `gaitmix sim` report each one with its index and reason, walk on without it, and a scenario
//! whose every footprint is refused ends at once instead of idling to its time limit.

use gaitmix::mixer::footprint::StepError;
use gaitmix::walk::{H6_LIBRARY, Scenario, run};
use gaitmix_sim::closed_loop::{Commands, LoopConfig, run as run_loop};

const MIXED: &str = r#"
first = "left"
[[step]]
forward_mm = 90
sideward_mm = 0
turn_deg = 0
[[step]]
forward_mm = 400
sideward_mm = 0
turn_deg = 0
[[step]]
forward_mm = 90
sideward_mm = -30
turn_deg = 0
[[step]]
forward_mm = 90
sideward_mm = 0
turn_deg = 0
"#;

const REFUSED: &str = r#"
first = "right"
[[step]]
forward_mm = 900
sideward_mm = 0
turn_deg = 0
[[step]]
forward_mm = 0
sideward_mm = 0
turn_deg = 7
"#;

fn check_mixed(rejected: &[gaitmix::walk::Rejected]) {
    assert_eq!(rejected.len(), 2, "{rejected:?}");
    assert_eq!(rejected[0].at, 1);
    assert!(matches!(
        rejected[0].error,
        StepError::OutOfReach { requested_mm, .. } if (requested_mm - 400.0).abs() < 1e-9
    ));
    assert_eq!(rejected[1].at, 2);
    assert!(matches!(rejected[1].error, StepError::CrossingFeet { .. }));
}

#[test]
fn the_walk_runner_reports_refused_footprints_and_walks_on() {
    let robot = gaitmix::robot::default_robot().expect("H6");
    let walk = run(&robot, H6_LIBRARY, &Scenario::parse(MIXED).unwrap(), 60.0).expect("runs");
    check_mixed(&walk.rejected);
    // Two accepted footprints (start + one step) and the automatic stop.
    assert_eq!(walk.played.len(), 3);
    assert!(walk.played.last().unwrap().automatic);

    let walk = run(&robot, H6_LIBRARY, &Scenario::parse(REFUSED).unwrap(), 60.0).expect("runs");
    assert_eq!(walk.rejected.len(), 2);
    assert!(walk.played.is_empty());
    // Ended at the first request instead of standing for the 60 s limit.
    assert_eq!(walk.ticks.len(), 1);
}

#[test]
fn the_closed_loop_reports_refused_footprints_and_walks_on() {
    let robot = gaitmix::robot::default_robot().expect("H6");
    let cfg = LoopConfig::for_robot(&robot);
    let sc = Scenario::parse(MIXED).unwrap();
    let r = run_loop(&robot, H6_LIBRARY, &sc.commands(), &cfg, None, &mut |_| {}).expect("runs");
    check_mixed(&r.rejected);
    assert!(!r.fell);
    assert_eq!(r.steps, 3, "{:?}", r.kinds);

    let sc = Scenario::parse(REFUSED).unwrap();
    let Commands::Footprints(list) = sc.commands() else {
        panic!("a footprint scenario")
    };
    let r = run_loop(
        &robot,
        H6_LIBRARY,
        &Commands::Footprints(list),
        &cfg,
        None,
        &mut |_| {},
    )
    .expect("runs");
    assert_eq!(r.rejected.len(), 2);
    assert_eq!(r.steps, 0);
    assert!(r.sim_s <= cfg.sim.dt * 1.5, "stood for {} s", r.sim_s);
}

//! Tern (`models/tern/`), the second robot, walks on the simulated floor in the closed loop: the
//! demo timeline and its whole footprint range, no fall, footprints within 10 mm and 2 degrees of
//! the command relative to the stance foot, and the reference ZMP tracked as well as measured on
//! 2026-12-16 (mean 11.5 / 11.5 mm, 95th percentile 31.6 / 29.6 mm) + 15 %.
//!
//! The demo timeline's bound was measured again after turning by any angle came in, which
//! changed the walk itself: a change of turning angle while walking (10 to 20 degrees) is now one
//! direct step instead of an end of turning, a straight step and a start of turning. Tern tracks
//! that walk with mean 13.2 mm, p95 38.0 mm (the walk of before: 11.5 / 31.6 mm); H6's demo stays
//! inside its old bound. The footprint range walk did not change.
//!
//! Measured again when Tern's leg servos came down from kp 60 000 to 20 000 N·m/rad (its 40 N·m
//! ankle rolls reach their torque limit at 2 mrad of error, as H6's servos do at theirs): the
//! demo timeline 12.9 / 31.5 mm, the footprint range 10.4 / 27.1 mm.
//!
//! And again when Tern's turning stride went from 88 to 136 mm (models/tern/robot.toml: at 88 mm
//! turning steps to the 160 mm strides missed `gaitmix verify`'s bounds): the demo's turning
//! steps are 96 mm strides (its 0.6 forward of the 160 mm limit), 8 mm from the turning walk's own
//! before and 40 mm now, so more of each is the straight walk's displacement; the demo timeline
//! 14.1 / 36.6 mm (its bound now those + 15 %), the footprint range 10.5 / 27.2 mm (inside its
//! bound of before, 10.4 / 27.1 mm + 15 %).

use gaitmix_mixer::scenario::Scenario;
use gaitmix_sim::closed_loop::{LoopConfig, run};

fn walk(sc: Scenario, mean_mm: f64, p95_mm: f64) {
    let robot = gaitmix_robots::tern::robot().expect("Tern");
    let cfg = LoopConfig {
        first: sc.first,
        ..LoopConfig::for_robot(&robot)
    };
    let r = run(
        &robot,
        gaitmix_robots::tern::LIBRARY,
        sc.script(),
        &cfg,
        None,
        &mut |_| {},
    )
    .expect("runs");
    super::zmp_tracking::check("Tern", &r, mean_mm, p95_mm);
}

#[test]
fn tern_walks_the_demo_timeline() {
    let sc = Scenario::parse(include_str!("../../../../examples/demo.toml")).expect("demo");
    walk(sc, 14.1 * 1.15, 36.6 * 1.15);
}

#[test]
fn tern_walks_its_whole_footprint_range() {
    let sc = Scenario::parse(include_str!("../fixtures/tern_range.toml")).expect("scenario");
    walk(sc, 10.4 * 1.15, 27.1 * 1.15);
}

#[test]
fn a_robot_without_sensor_frames_walks_on_its_soles_force_torque_sensors() {
    // H6 without its 24 load cells: the simulator gives each foot a 6-axis force/torque sensor at
    // the sole frame, the controller reads its wrench, and the walk is as good as with the cells
    // (forward.toml with them: mean 12.3 mm, p95 30.0 mm).
    let toml: String = gaitmix_robots::h6::ROBOT_TOML
        .lines()
        .filter(|l| {
            !l.contains("sensor_frames")
                && !l.trim_start().starts_with("\"LLEG_FSENSOR")
                && !l.trim_start().starts_with("\"RLEG_FSENSOR")
                && l.trim() != "]"
        })
        .collect::<Vec<_>>()
        .join("\n");
    let robot = gaitmix_core::load::load_robot_from_str(&toml, gaitmix_robots::h6::URDF)
        .expect("H6 without sensor frames loads");
    assert_eq!(
        robot.model.leg(gaitmix_core::model::Side::Left).n_sensors,
        0
    );
    let sc = Scenario::parse(include_str!("../../../../examples/forward.toml")).expect("scenario");
    let r = run(
        &robot,
        gaitmix_robots::h6::LIBRARY,
        sc.script(),
        &LoopConfig::for_robot(&robot),
        None,
        &mut |_| {},
    )
    .expect("runs");
    println!(
        "H6 on F/T sensors: fell {}, ZMP mean {:.1} mm, p95 {:.1} mm, inside {:.4}",
        r.fell,
        r.zmp_error_avg * 1e3,
        r.zmp_error_p95 * 1e3,
        r.zmp_inside
    );
    assert!(!r.fell);
    assert!(r.zmp_inside > 0.99);
    assert!(r.zmp_error_avg * 1e3 <= 12.3 * 1.15 && r.zmp_error_p95 * 1e3 <= 30.0 * 1.15);
}

//! What differs on hardware, in the rapier simulation: link masses and centres of mass off the
//! controller's model (seeded), sensors read late. The draws lie within their bounds and repeat
//! with the seed; H6 walks with 10 % mass error, 10 mm CoM error and a 2 ms delay; and each
//! option changes the run (so the walk above is not the nominal one).

use gaitmix_core::load::LoadedRobot;
use gaitmix_mixer::footprint::Footprint;
use gaitmix_mixer::main_planner::Script;
use gaitmix_sim::closed_loop::{LoopConfig, run};
use gaitmix_sim::report::Report;
use gaitmix_sim::world::ModelError;

fn h6() -> (LoadedRobot, &'static [u8]) {
    (
        gaitmix_robots::h6::robot().expect("H6 loads"),
        gaitmix_robots::h6::LIBRARY,
    )
}

#[test]
fn model_error_draws_are_seeded_and_bounded() {
    let e = ModelError {
        seed: 3,
        mass: 0.1,
        com: 0.010,
    };
    let a = e.draws(40);
    assert_eq!(a, e.draws(40));
    assert_ne!(a, ModelError { seed: 4, ..e }.draws(40));
    for (f, shift) in &a {
        assert!((f - 1.0).abs() <= 0.1, "mass factor {f}");
        assert!(shift.norm() <= 0.010, "CoM shift {} m", shift.norm());
    }
    let lo = a.iter().map(|d| d.0).fold(f64::INFINITY, f64::min);
    let hi = a.iter().map(|d| d.0).fold(0.0, f64::max);
    assert!(
        hi - lo > 0.1,
        "the factors spread over the range: {lo}..{hi}"
    );
    // One error's draws do not depend on the other's size.
    let mass_only = ModelError { com: 0.0, ..e }.draws(40);
    for ((f, _), (g, s)) in a.iter().zip(&mass_only) {
        assert_eq!(f, g);
        assert_eq!(s.norm(), 0.0);
    }
}

fn walk(robot: &LoadedRobot, lib: &[u8], cfg: &LoopConfig) -> Report {
    let fps = vec![Footprint::from_mm_deg(90.0, 0.0, 0.0); 6];
    run(
        robot,
        lib,
        Script::Footprints {
            list: &fps,
            clamp: false,
            step_times: &[],
        },
        cfg,
        None,
        &mut |_| {},
    )
    .expect("run")
}

#[test]
fn h6_walks_with_model_errors_and_a_sensor_delay() {
    let (robot, lib) = h6();
    let nominal = walk(&robot, lib, &LoopConfig::for_robot(&robot));
    let mut cfg = LoopConfig::for_robot(&robot);
    cfg.sim.model_error = Some(ModelError {
        seed: 0,
        mass: 0.1,
        com: 0.010,
    });
    cfg.sim.sensor_delay = 2;
    let r = walk(&robot, lib, &cfg);
    println!(
        "rapier H6, 10 % mass, 10 mm CoM, 2 ms delay: fell {}, footprint {:.2} mm, ZMP mean {:.1} mm \
         p95 {:.1} mm (nominal {:.1} / {:.1}), servo limits: {}",
        r.fell,
        r.max_footprint_error() * 1e3,
        r.zmp_error_avg * 1e3,
        r.zmp_error_p95 * 1e3,
        nominal.zmp_error_avg * 1e3,
        nominal.zmp_error_p95 * 1e3,
        r.saturation.summary(&robot.joint_names, 3)
    );
    assert!(!r.fell, "fell at {:?} s", r.fell_at);
    assert!(!r.cut);
    assert_eq!(r.steps, nominal.steps);
    assert!(r.max_footprint_error() <= 0.010);
    // Each option alone changes the run.
    assert_ne!(r.zmp_error_avg, nominal.zmp_error_avg);
    let mut delay_only = LoopConfig::for_robot(&robot);
    delay_only.sim.sensor_delay = 2;
    assert_ne!(
        walk(&robot, lib, &delay_only).zmp_error_avg,
        nominal.zmp_error_avg
    );
}

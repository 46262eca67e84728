//! The motor servo's actuator limits: a joint given a target far from where it is saturates at
//! its torque limit (the URDF effort times `[servo] torque_scale`, read back from the servo)
//! and moves no faster than its URDF velocity limit allows; the run's report counts those
//! steps. Without the limits the same command goes beyond both, so the bounds can fail.

use gaitmix_core::load::LoadedRobot;
use gaitmix_core::posture::{nominal_q, nominal_torso};
use gaitmix_mixer::footprint::Footprint;
use gaitmix_mixer::main_planner::Script;
use gaitmix_sim::closed_loop::{LoopConfig, run};
use gaitmix_sim::world::{Sim, SimConfig};

fn h6() -> LoadedRobot {
    gaitmix_robots::h6::robot().expect("H6 loads")
}

/// What [`step_response`] saw of one joint.
struct Seen {
    /// Largest |torque| read back from the servo, N·m.
    torque: f64,
    /// Largest |rate|, rad/s.
    rate: f64,
    /// Steps at the torque and at the velocity limit, as the servo counted them.
    torque_ticks: u64,
    velocity_ticks: u64,
}

/// H6 held 0.3 m above the floor in free fall (no contact, no gravity load on the joints; every
/// joint servoed), its nominal posture the target, except `steps` (joint, target offset rad):
/// 150 physics steps of 1 ms. Checks on every step that no servo's torque read back exceeds its
/// limit, and returns what it saw of each stepped joint.
fn step_response(robot: &LoadedRobot, torque_scale: f64, steps: &[(&str, f64)]) -> Vec<Seen> {
    let m = &robot.model;
    let mut q = vec![0.0; m.n_q()];
    nominal_q(m, &mut q).expect("posture");
    let mut cfg = SimConfig::for_robot(robot);
    cfg.weld_upper_body = false;
    cfg.gains.torque_scale = torque_scale;
    let mut base = nominal_torso(m);
    base.translation.vector.z += 0.3;
    let mut sim = Sim::new(robot, &cfg, &base, &q).expect("sim");
    let index: Vec<usize> = steps
        .iter()
        .map(|(name, _)| {
            robot
                .joint_names
                .iter()
                .position(|n| n == name)
                .expect("joint")
        })
        .collect();
    let mut targets = q.clone();
    for (&k, (_, d)) in index.iter().zip(steps) {
        targets[k] += d;
    }
    let mut seen: Vec<Seen> = index
        .iter()
        .map(|_| Seen {
            torque: 0.0,
            rate: 0.0,
            torque_ticks: 0,
            velocity_ticks: 0,
        })
        .collect();
    for _ in 0..150 {
        sim.set_targets(&targets);
        sim.step();
        let servo = sim.servo();
        for (k, &tau) in servo.torques().iter().enumerate() {
            if let Some(lim) = servo.limits(k) {
                assert!(
                    tau.abs() <= lim.torque * (1.0 + 1e-5),
                    "{}: torque {tau:.3} N·m beyond its limit {:.3}",
                    robot.joint_names[k],
                    lim.torque
                );
            }
        }
        for (s, &k) in seen.iter_mut().zip(&index) {
            s.torque = s.torque.max(servo.torques()[k].abs());
            s.rate = s.rate.max(servo.velocities()[k].abs());
        }
    }
    let sat = sim.servo().saturation();
    assert_eq!(sat.ticks, 150);
    for (s, &k) in seen.iter_mut().zip(&index) {
        s.torque_ticks = sat.torque_ticks[k];
        s.velocity_ticks = sat.velocity_ticks[k];
    }
    seen
}

/// A hip pitch (a joint of the legs' multibody) and a shoulder pitch (an impulse joint) 0.8 and
/// 1.0 rad off their targets.
const STEPS: [(&str, f64); 2] = [("LLEG_HIP_P", -0.8), ("LARM_SHOULDER_P", -1.0)];

#[test]
fn a_huge_target_step_saturates_within_the_torque_and_velocity_limits() {
    let robot = h6();
    // One joint at a time: the other's reaction on the floating torso is a load of its own.
    for (name, d) in STEPS {
        let s = &step_response(&robot, 1.0, &[(name, d)])[0];
        let k = robot.joint_names.iter().position(|n| n == name).unwrap();
        let (effort, vmax) = (robot.effort[k], robot.velocity[k]);
        assert!(vmax.is_finite(), "{name} has a velocity limit in h6.urdf");
        // The PD law asks far more than the effort at first (kp 6e4 x 0.8 rad on the hip): the
        // servo sits at the limit, and the report counts it.
        assert!(
            s.torque_ticks >= 5,
            "{name}: {} steps at the torque limit",
            s.torque_ticks
        );
        assert!(
            (s.torque - effort).abs() <= 1e-3 * effort,
            "{name}: largest torque {:.2} N·m, effort {effort}",
            s.torque
        );
        // The velocity command is held at the limit; beyond it the servo brakes with its
        // damping (dt kp + kd: 660 N·m·s/rad on the hip, 33 on the shoulder), and in free fall
        // nothing but the other limbs' reaction pushes back: within 10 % of the limit.
        assert!(
            s.velocity_ticks >= 5,
            "{name}: {} steps at the velocity limit",
            s.velocity_ticks
        );
        assert!(
            s.rate <= 1.1 * vmax,
            "{name}: {:.2} rad/s against a limit of {vmax}",
            s.rate
        );
    }
}

#[test]
fn without_the_limits_the_same_step_goes_beyond_them() {
    let mut robot = h6();
    // No velocity limits, efforts 1000 times the URDF's.
    robot.velocity.iter_mut().for_each(|v| *v = f64::INFINITY);
    let seen = step_response(&robot, 1000.0, &STEPS);
    for ((name, _), s) in STEPS.iter().zip(&seen) {
        let k = robot.joint_names.iter().position(|n| n == name).unwrap();
        let urdf_velocity = h6().velocity[k];
        assert!(
            s.torque > 2.0 * robot.effort[k],
            "{name}: {:.1} N·m",
            s.torque
        );
        assert!(s.rate > 1.5 * urdf_velocity, "{name}: {:.2} rad/s", s.rate);
        assert_eq!(s.velocity_ticks, 0, "{name}: no velocity limit to reach");
    }
}

#[test]
fn the_report_counts_every_step_of_a_walk() {
    let robot = h6();
    let lib = gaitmix_robots::h6::LIBRARY;
    let fps = vec![Footprint::from_mm_deg(90.0, 0.0, 0.0); 4];
    let cfg = LoopConfig::for_robot(&robot);
    let r = run(
        &robot,
        lib,
        Script::Footprints {
            list: &fps,
            clamp: false,
            step_times: &[],
        },
        &cfg,
        None,
        &mut |_| {},
    )
    .expect("run");
    assert!(!r.fell);
    let s = &r.saturation;
    let n = robot.model.n_q();
    assert_eq!(s.ticks, (r.sim_s / cfg.sim.dt).round() as u64);
    assert_eq!((s.torque_ticks.len(), s.velocity_ticks.len()), (n, n));
    assert!(s.max_torque_ratio.iter().all(|&x| x <= 1.0 + 1e-9));
    // Welded joints (arms, head, toes) are not servoed: nothing counted.
    for (k, name) in robot.joint_names.iter().enumerate() {
        if name.contains("ARM") || name.contains("HEAD") || name.contains("TOE") {
            assert_eq!(
                (s.torque_ticks[k], s.max_torque_ratio[k]),
                (0, 0.0),
                "{name}"
            );
        }
    }
    assert!(s.worst(3).len() <= 3);
}

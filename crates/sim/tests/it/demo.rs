//! The demo walk: `examples/demo.toml` (the `gaitmix demo` timeline) on the simulated H6 in the
//! closed loop, its MCAP log read back, and pushes.

use gaitmix_core::rng::SplitMix64;
use gaitmix_mixer::scenario::Scenario;
use gaitmix_robots::h6::LIBRARY as H6_LIBRARY;
use gaitmix_sim::closed_loop::{LoopConfig, Push, run};
use gaitmix_sim::log::{CHANNELS, read_messages_tolerant};

fn demo() -> Scenario {
    Scenario::parse(include_str!("../../../../examples/demo.toml")).expect("demo scenario")
}

#[test]
fn the_demo_walk_completes_without_a_fall_and_its_log_reads_back() {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let dir = std::env::temp_dir().join(format!("gaitmix-sim-demo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let log = dir.join("demo.mcap");
    let r = run(
        &robot,
        H6_LIBRARY,
        demo().script(),
        &LoopConfig::for_robot(&robot),
        Some(&log),
        &mut |_| {},
    )
    .expect("runs");
    println!(
        "demo: {} steps, fell {}, footprint max {:.2} mm / {:.3} deg (world drift {:.1} mm / {:.2} deg), ZMP inside {:.4}, RTF {:.2}",
        r.steps,
        r.fell,
        r.max_footprint_error() * 1e3,
        r.max_footprint_yaw_error().to_degrees(),
        r.max_world_drift() * 1e3,
        r.max_world_yaw_drift().to_degrees(),
        r.zmp_inside,
        r.real_time_factor()
    );
    // The walk: at least 30 steps with 160 mm strides, 140 mm side steps, 10 and 20 degree turns
    // both ways, backward steps, a stop and a restart.
    assert!(r.steps >= 30, "{} steps", r.steps);
    let fwd = r
        .commanded
        .iter()
        .map(|f| f.forward)
        .fold(f64::NEG_INFINITY, f64::max);
    let bwd = r
        .commanded
        .iter()
        .map(|f| f.forward)
        .fold(f64::INFINITY, f64::min);
    let side = r.commanded.iter().map(|f| f.sideward).fold(0.0, f64::max);
    assert!((fwd - 0.160).abs() < 1e-9, "longest stride {fwd}");
    assert!(bwd < -0.1, "backward steps: {bwd}");
    assert!((side - 0.140).abs() < 1e-9, "widest side step {side}");
    for deg in [10.0f64, 20.0] {
        for sign in [1.0, -1.0] {
            let t = sign * deg.to_radians();
            assert!(
                r.commanded.iter().any(|f| (f.turn - t).abs() < 1e-9),
                "turn {} deg",
                sign * deg
            );
        }
    }
    assert!(
        r.kinds
            .iter()
            .filter(|k| k.starts_with("Start") && !k.starts_with("StartTurn"))
            .count()
            >= 2,
        "a restart: {:?}",
        r.kinds
    );
    assert!(
        r.kinds.iter().filter(|k| k.starts_with("Stop")).count() >= 2,
        "a stop before the restart"
    );
    // No fall: torso above 80 % of its nominal height, tilt below 15 degrees.
    assert!(!r.fell, "fell at {:?}", r.fell_at);
    assert!(r.min_torso_height > 0.8 * robot.model.params.torso_height);
    assert!(r.max_tilt < 15f64.to_radians());
    // Every footprint within 10 mm and 2 degrees of its command (relative to the stance sole).
    assert!(
        r.max_footprint_error() <= 0.010,
        "footprint error {:.1} mm",
        r.max_footprint_error() * 1e3
    );
    assert!(
        r.max_footprint_yaw_error() <= 2f64.to_radians(),
        "footprint yaw error {:.2} deg",
        r.max_footprint_yaw_error().to_degrees()
    );
    // In the world the landings also carry the slip of all earlier steps (9.2 mm / 0.14 deg on
    // the machine this was written on). The simulation is chaotic in its last bits across CPUs
    // (libm variants), so this is a sanity bound on the accumulated slip, not the footprint bound.
    assert!(
        r.max_world_drift() <= 0.030,
        "world drift {:.1} mm",
        r.max_world_drift() * 1e3
    );
    assert!(
        r.max_world_yaw_drift() <= 2f64.to_radians(),
        "world yaw drift {:.2} deg",
        r.max_world_yaw_drift().to_degrees()
    );
    // The measured ZMP is inside the support polygon at least 99 % of the time.
    assert!(
        r.zmp_inside >= 0.99,
        "ZMP inside {:.4} of the time",
        r.zmp_inside
    );

    // The log: every topic with its schema, the counts the run implies.
    let bytes = std::fs::read(&log).expect("demo.mcap");
    let msgs = read_messages_tolerant(&bytes).expect("readable");
    let count = |topic: &str| msgs.iter().filter(|(t, _, _)| t == topic).count();
    let stream = mcap::MessageStream::new(&bytes).expect("a complete MCAP file");
    let mut schemas = std::collections::BTreeMap::new();
    for m in stream {
        let m = m.expect("message");
        if let Some(s) = &m.channel.schema {
            schemas.insert(m.channel.topic.clone(), s.name.clone());
        }
    }
    for (topic, schema) in CHANNELS {
        assert_eq!(
            schemas.get(topic).map(String::as_str),
            Some(schema),
            "{topic}"
        );
    }
    let frames = (r.sim_s / 1e-3 / LoopConfig::default().log_every as f64).ceil() as usize;
    assert_eq!(count("/robot_description"), 1);
    assert!(
        (count("/tf") as i64 - frames as i64).abs() <= 1,
        "/tf {} vs {frames} frames",
        count("/tf")
    );
    assert_eq!(count("/tf"), count("/zmp"));
    assert_eq!(count("/tf"), count("/joint_states"));
    // Two step events per step: at its start (commanded) and its end (achieved).
    assert_eq!(count("/step_events"), 2 * r.steps);
    assert_eq!(msgs.len() as u64, r.log_messages);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_balancer_keeps_h6_up_under_three_30_n_pushes() {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let mut cfg = LoopConfig::for_robot(&robot);
    // Three 0.1 s pushes of 30 N on the torso at seeded moments, in seeded directions.
    let mut rng = SplitMix64::new(0x2545_F491_4F6C_DD1D);
    for k in 0..3 {
        let u = rng.unit();
        let a = u * std::f64::consts::TAU;
        cfg.pushes.push(Push::at_com(
            4.0 + 14.0 * k as f64 + 6.0 * u,
            0.1,
            [30.0 * a.cos(), 30.0 * a.sin(), 0.0],
        ));
    }
    let r = run(&robot, H6_LIBRARY, demo().script(), &cfg, None, &mut |_| {}).expect("runs");
    println!(
        "pushes {:?}: fell {}, ZMP inside {:.4}",
        cfg.pushes, r.fell, r.zmp_inside
    );
    assert!(!r.fell, "fell at {:?}", r.fell_at);
}

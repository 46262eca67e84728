//! The simulated H6: it stands, it walks a few steps in the closed loop without falling with the
//! measured ZMP inside the support polygon, and two runs with the same inputs log identical
//! messages.

use std::path::Path;

use gaitmix_core::load::{LoadedRobot, load_robot};
use gaitmix_core::model::Side;
use gaitmix_core::posture::{nominal_q, nominal_torso};
use gaitmix_core::sole::foot_pressure;
use gaitmix_mixer::footprint::Footprint;
use gaitmix_mixer::main_planner::Script;
use gaitmix_sim::closed_loop::{LoopConfig, run};
use gaitmix_sim::log::read_messages_tolerant;
use gaitmix_sim::world::{Sim, SimConfig};

fn h6() -> (LoadedRobot, Vec<u8>) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let robot = load_robot(&root.join("models/h6/robot.toml")).expect("H6 loads");
    let lib = std::fs::read(root.join("patterns/h6/library.gmp")).expect("library");
    (robot, lib)
}

/// The simulated robot in its nominal posture over its soles, and that posture's joint angles.
fn nominal(robot: &LoadedRobot) -> (Sim, Vec<f64>) {
    let m = &robot.model;
    let mut q = vec![0.0; m.n_q()];
    nominal_q(m, &mut q).expect("posture");
    let sim = Sim::new(robot, &SimConfig::for_robot(robot), &nominal_torso(m), &q).expect("sim");
    (sim, q)
}

#[test]
fn h6_stands_on_its_soles() {
    let (robot, _) = h6();
    let m = &robot.model;
    let (mut sim, q) = nominal(&robot);
    for _ in 0..1000 {
        sim.set_targets(&q);
        sim.step();
    }
    let s = sim.sensors(&robot);
    let weight = m.total_mass() * gaitmix_core::GRAVITY;
    let total = s.soles[0].total + s.soles[1].total;
    // Static: the soles carry the weight, the centre of pressure is under the CoM.
    assert!(
        (total - weight).abs() < 0.05 * weight,
        "sole forces {total:.1} N, weight {weight:.1} N"
    );
    let poses = sim.link_poses();
    let com = m.com(&poses);
    let z = s.cop_world.expect("in contact");
    assert!(
        (z[0] - com.x).hypot(z[1] - com.y) < 0.03,
        "CoP {z:?} vs CoM ({:.3}, {:.3})",
        com.x,
        com.y
    );
    // The load cells (no noise) give the same centre of pressure as the contacts themselves,
    // once each foot's is placed on its actual sole; so does the exact wrench.
    for feet in [&s.cells, &s.truth] {
        let (mut x, mut y, mut f) = (0.0, 0.0, 0.0);
        for side in Side::BOTH {
            let leg = m.leg(side);
            let p = foot_pressure(leg, &feet[side.index()], 1.0).expect("both feet loaded");
            let sole = poses[leg.foot()] * leg.sole;
            let w = sole * nalgebra::Point3::new(p.cop[0], p.cop[1], 0.0);
            x += p.normal * w.x;
            y += p.normal * w.y;
            f += p.normal;
        }
        let (x, y) = (x / f, y / f);
        assert!(
            (x - z[0]).hypot(y - z[1]) < 1e-6,
            "sensor CoP ({x}, {y}) vs contact CoP {z:?}"
        );
    }
    let torso = poses[m.torso()];
    assert!(
        torso.translation.vector.z > 0.95 * m.params.torso_height,
        "torso sank to {}",
        torso.translation.vector.z
    );
    let tilt = (torso.rotation * nalgebra::Vector3::z()).z.acos();
    assert!(
        tilt < 2f64.to_radians(),
        "tilt {:.2} deg",
        tilt.to_degrees()
    );
}

/// The closed loop on `fps`, as commanded (no clamp, the walk's step time).
fn walk(
    robot: &LoadedRobot,
    lib: &[u8],
    fps: &[Footprint],
    cfg: &LoopConfig,
    log: Option<&Path>,
) -> gaitmix_sim::report::Report {
    let script = Script::Footprints {
        list: fps,
        clamp: false,
        step_times: &[],
    };
    run(robot, lib, script, cfg, log, &mut |_| {}).expect("runs")
}

#[test]
fn h6_walks_six_steps_in_the_closed_loop() {
    let (robot, lib) = h6();
    let fps = vec![Footprint::from_mm_deg(90.0, 0.0, 0.0); 6];
    let r = walk(&robot, &lib, &fps, &LoopConfig::for_robot(&robot), None);
    println!(
        "steps {} fell {} tilt {:.2} deg, ZMP inside {:.3}, footprint error max {:.1} mm, RTF {:.2}",
        r.steps,
        r.fell,
        r.max_tilt.to_degrees(),
        r.zmp_inside,
        r.max_footprint_error() * 1e3,
        r.real_time_factor()
    );
    assert!(!r.fell, "fell at {:?}", r.fell_at);
    assert_eq!(r.steps, 7, "6 steps and the automatic stop");
    assert!(r.min_torso_height > 0.8 * robot.model.params.torso_height);
    assert!(
        r.zmp_inside >= 0.99,
        "measured ZMP inside the support polygon {:.3} of the time",
        r.zmp_inside
    );
}

#[test]
fn same_inputs_give_identical_logs() {
    let (robot, lib) = h6();
    let dir = std::env::temp_dir().join(format!("gaitmix-sim-det-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let fps = vec![Footprint::from_mm_deg(60.0, 0.0, 0.0); 2];
    // With seeded sensor noise: the same seed must give the same run, bit for bit.
    let mut cfg = LoopConfig::for_robot(&robot);
    cfg.sim.noise = Some(gaitmix_sim::sensors::SensorNoise {
        seed: 3,
        force_std: 2.0,
    });
    let mut runs = Vec::new();
    for k in 0..2 {
        let p = dir.join(format!("run{k}.mcap"));
        let r = walk(&robot, &lib, &fps, &cfg, Some(&p));
        let bytes = std::fs::read(&p).expect("log written");
        runs.push((r, read_messages_tolerant(&bytes).expect("readable")));
    }
    assert!(runs[0].1.len() > 100, "{} messages", runs[0].1.len());
    assert_eq!(runs[0].1, runs[1].1, "message streams differ");
    assert_eq!(runs[0].0.footprints, runs[1].0.footprints);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `Sim::push_torso_at`: standing, 100 N pressing the torso down at a point P 100 mm in front of
/// the torso link's centre of mass (P given in the torso link's frame) is carried by the soles,
/// and moves their centre of pressure towards P by statics, `100 N (x_P - x_0) / (m g + 100 N)`
/// from where it stood (`x_0`), within the contact solver's settling (the standing test's 5 %
/// of the weight, 3 mm).
#[test]
fn a_push_at_a_point_is_a_force_and_its_moment() {
    let (robot, _) = h6();
    let m = &robot.model;
    let (mut sim, q) = nominal(&robot);
    let settle = |sim: &mut Sim, push: Option<nalgebra::Vector3<f64>>| {
        // 1 s, as the standing test (rapier puts a body at rest to sleep soon after).
        for _ in 0..1000 {
            sim.set_targets(&q);
            if let Some(at) = push {
                sim.push_torso_at(&nalgebra::Vector3::new(0.0, 0.0, -100.0), &at);
            }
            sim.step();
        }
        let s = sim.sensors(&robot);
        let total = s.soles[0].total + s.soles[1].total;
        let z = sim.link_poses()[m.torso()].translation.vector.z;
        (
            total,
            s.cop_world
                .unwrap_or_else(|| panic!("standing: {total} N, torso at {z} m")),
        )
    };
    let (f0, cop0) = settle(&mut sim, None);
    let torso = m.links().nth(m.torso()).expect("the torso link");
    let pose = sim.link_poses()[m.torso()];
    // 100 mm ahead (world x) of the torso link's centre of mass, in the torso link's frame.
    let com_world = pose * nalgebra::Point3::from(torso.com);
    let at = pose.inverse() * (com_world + nalgebra::Vector3::new(0.1, 0.0, 0.0));
    println!("standing: {f0:.1} N at {cop0:?}; pushed at {at:?} (torso frame)");
    let (f1, cop1) = settle(&mut sim, Some(at.coords));
    let weight = m.total_mass() * gaitmix_core::GRAVITY;
    let expected = 100.0 * (com_world.x + 0.1 - cop0[0]) / (weight + 100.0);
    println!(
        "soles {f0:.1} -> {f1:.1} N; centre of pressure moved {:.1} mm (statics: {:.1} mm)",
        (cop1[0] - cop0[0]) * 1e3,
        expected * 1e3
    );
    assert!((f1 - f0 - 100.0).abs() < 0.05 * weight, "{f0} -> {f1} N");
    assert!(
        (cop1[0] - cop0[0] - expected).abs() < 3e-3,
        "CoP moved {:.1} mm",
        (cop1[0] - cop0[0]) * 1e3
    );
    assert!((cop1[1] - cop0[1]).abs() < 3e-3, "CoP moved sideways");
}

//! Benchmarks of the rapier simulation of H6 (`gaitmix_sim::world::Sim`): one 1 ms physics step
//! with the motor servo acting in it, the robot standing in the walker's rest pose with the servo
//! holding it, every joint servoed on its own motor (`rapier_step_h6_servo_all`, what `gaitmix
//! sim --servo-all` simulates) and with the joints outside the legs welded (`rapier_step_h6`, the
//! default). No controller, no sensors, no log: the physics alone, so 1 ms over its median is the
//! real-time factor no closed loop on this simulation can pass, whatever the rest costs.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use gaitmix::mixer::walker::Walker;
use gaitmix::robots::h6;
use gaitmix::sim::plant::initial_posture;
use gaitmix::sim::world::{Sim, SimConfig};
use gaitmix_core::model::Side;

fn benches(c: &mut Criterion) {
    let robot = h6::robot().expect("H6 loads");
    let m = &robot.model;
    let mut walker = Walker::from_library(h6::LIBRARY, m, Side::Left).expect("library");
    let first = walker.tick().sample;
    let q0 = initial_posture(&robot, &first).expect("rest pose");
    for (name, weld) in [
        ("rapier_step_h6", true),
        ("rapier_step_h6_servo_all", false),
    ] {
        let cfg = SimConfig {
            weld_upper_body: weld,
            ..SimConfig::for_robot(&robot)
        };
        let mut sim = Sim::new(&robot, &cfg, &first.torso.iso(), &q0).expect("simulation");
        // Settle onto the ground first: the steps timed are those of a robot standing.
        for _ in 0..500 {
            sim.step();
        }
        c.bench_function(name, |b| {
            b.iter(|| {
                sim.step();
                black_box(&sim);
            })
        });
    }
}

criterion_group!(benches_group, benches);
criterion_main!(benches_group);

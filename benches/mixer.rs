//! The online path: mixing one step (the paper's 3.8 µs anchor), materialising its 1 kHz poses,
//! one sequence-manager tick, and the step planner; the last two also on the compact library
//! (stride 5, poses from splines).

use criterion::{Criterion, criterion_group, criterion_main};
use gaitmix::mixer::footprint::{Footprint, Pose2};
use gaitmix::mixer::generator::{GenState, Mode};
use gaitmix::mixer::planner::{Input, plan_step};
use gaitmix::mixer::step::StepSample;
use gaitmix::walk::{H6_LIBRARY, walker};
use gaitmix_core::model::Side;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let robot = gaitmix::robot::default_robot().expect("H6 loads");
    let mut w = walker(&robot, H6_LIBRARY, Side::Left).expect("library");
    let w0 = w.generator.patterns.corners.w0;
    // Walking, the left foot 60 mm behind and 50 mm out: a perpendicular mixture of 4 + 4 + 1.
    let state = GenState {
        mode: Mode::Walking,
        swing: Side::Left,
        stance: Pose2::default(),
        start: Pose2 {
            x: -0.06,
            y: w0 + 0.05,
            yaw: 0.0,
        },
    };
    w.generator.set_state(state);
    let fp = Footprint {
        forward: 0.09,
        sideward: 0.1,
        turn: 0.0,
    };
    c.bench_function("mix_step", |b| b.iter(|| w.generator.plan(black_box(&fp))));
    let (step, _) = w.generator.plan(&fp).expect("valid footprint");
    let mut out = vec![StepSample::default(); step.samples];
    c.bench_function("materialize_step", |b| {
        b.iter(|| {
            for (i, o) in out.iter_mut().enumerate() {
                *o = step.sample(&w.generator.patterns, i);
            }
            black_box(&out);
        })
    });
    // The same on the compact library (every 5th sample, the rest from splines).
    let compact = gaitmix_patterns::library::compact(H6_LIBRARY, 5).expect("compacts");
    let wc = {
        let mut wc = walker(&robot, &compact, Side::Left).expect("library");
        wc.generator.set_state(state);
        wc
    };
    let (step_c, _) = wc.generator.plan(&fp).expect("valid footprint");
    c.bench_function("materialize_step_compact", |b| {
        b.iter(|| {
            for (i, o) in out.iter_mut().enumerate() {
                *o = step_c.sample(&wc.generator.patterns, i);
            }
            black_box(&out);
        })
    });
    let input = Input {
        forward: 0.6,
        sideward: 0.3,
        turn: 0.0,
    };
    c.bench_function("plan_step", |b| {
        b.iter(|| plan_step(&w.generator, black_box(&state), black_box(&input)))
    });
    // A continuous walk: commands whenever the sequence manager asks.
    let inputs = [
        Input {
            forward: 0.8,
            ..Input::default()
        },
        Input {
            forward: 0.4,
            sideward: 0.5,
            ..Input::default()
        },
        Input {
            forward: 0.5,
            turn: 0.5,
            ..Input::default()
        },
    ];
    for (name, lib) in [("tick_1ms", H6_LIBRARY), ("tick_1ms_compact", &compact[..])] {
        let mut walk = walker(&robot, lib, Side::Left).expect("library");
        let mut k = 0usize;
        c.bench_function(name, |b| {
            b.iter(|| {
                let t = walk.tick();
                if t.request_next && walk.queued() == 0 {
                    k += 1;
                    let st = *walk.state();
                    if let Some(fp) =
                        plan_step(&walk.generator, &st, &inputs[(k / 8) % inputs.len()])
                    {
                        let _ = walk.command(&fp);
                    }
                }
                black_box(t)
            })
        });
    }
}

criterion_group!(mixer, benches);
criterion_main!(mixer);

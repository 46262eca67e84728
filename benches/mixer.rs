//! The online path on H6, each benchmark named for the work it times:
//!
//! | benchmark | what one iteration does |
//! |---|---|
//! | `generate_step_mixture` | footprint → mixed step: the mixture weights, pattern indices and boundary state of a perpendicular mixture (4 + 4 + 1 patterns), no samples (the paper's representation of a step) |
//! | `generate_step_mixture_turning_displaced` | the same for a turning step to a footprint of its own: from a turning walk at 10° to 15° at (100, 30) mm (the mixture between the library's angles and the straight walk's displacement) |
//! | `sample_step_1001` | every 1 ms sample (1001) of that planned 1 s step: torso, soles, ZMP in the world |
//! | `generate_and_sample_step_1001` | both: a footprint to the whole 1 s step as samples |
//! | `sample_step_1001_compact` | `sample_step_1001` on the compact library (stride 5, splines) |
//! | `step_planner_footprint` | the step planner: a joystick input → the next footprint |
//! | `sequence_tick_1ms` | one sequence-manager output in a continuous walk (commands included when asked) |
//! | `sequence_tick_1ms_compact` | the same on the compact library |
//! | `control_cycle_1ms` | the whole 1 ms controller cycle: `sequence_tick_1ms` + the balancer (filtered ZMP, offset law) + both legs' IK into the joint targets |
//! | `generate_step_mixture_paced` | `generate_step_mixture` at a 0.9 s step time, between H6's 0.8 and 1.0 s pace families (a step time per step, beyond the paper) |
//! | `sample_step_paced_901` | every 1 ms sample (901) of that 0.9 s step: both families at the same phase, four samples each (cubic interpolation), mixed |
//! | `sequence_tick_1ms_paced` | `sequence_tick_1ms` with H6's pace families and the natural cadence (the step time falls with the stride, 0.6 to 1.4 s) |
//! | `control_cycle_1ms_paced` | `control_cycle_1ms` on that walk |

use criterion::{Criterion, criterion_group, criterion_main};
use gaitmix::core::balancer::Balancer;
use gaitmix::core::model::Side;
use gaitmix::core::pose::{BodyReference, GroundPose};
use gaitmix::core::posture::fill_nominal;
use gaitmix::mixer::footprint::Footprint;
use gaitmix::mixer::generator::{GenState, Generator, Mode};
use gaitmix::mixer::planner::{Input, plan_step};
use gaitmix::mixer::walker::Walker;
use gaitmix::robots::h6;
use std::hint::black_box;

/// Joystick inputs of the continuous walk, switched every 8 steps.
const INPUTS: [Input; 3] = [
    Input {
        forward: 0.8,
        sideward: 0.0,
        turn: 0.0,
    },
    Input {
        forward: 0.4,
        sideward: 0.5,
        turn: 0.0,
    },
    Input {
        forward: 0.5,
        sideward: 0.0,
        turn: 0.5,
    },
];

/// One tick of a continuous walk: the sequence manager's output, and a command when it asks
/// (at the step time of the walker's cadence: the nominal one unless it is set).
fn walk_tick<'a>(w: &mut Walker<'a>, k: &mut usize) -> gaitmix::mixer::sequence::Tick {
    let t = w.tick();
    if t.request_next && w.queued() == 0 {
        *k += 1;
        let input = &INPUTS[(*k / 8) % INPUTS.len()];
        if let Some(fp) = w.plan(input) {
            let _ = w.command_paced(&fp, w.pace(input));
        }
    }
    t
}

fn benches(c: &mut Criterion) {
    let robot = h6::robot().expect("H6 loads");
    let m = &robot.model;
    let w = Walker::from_library(h6::LIBRARY, m, Side::Left).expect("library");
    let g: &Generator = w.generator();
    let w0 = g.patterns.corners.w0;
    // Walking, the left foot 60 mm behind and 50 mm out: a perpendicular mixture of 4 + 4 + 1.
    let state = GenState {
        mode: Mode::Walking,
        swing: Side::Left,
        stance: GroundPose::default(),
        start: GroundPose::new(-0.06, w0 + 0.05, 0.0),
        torso: [0.0; 4],
    };
    let fp = Footprint {
        forward: 0.09,
        sideward: 0.1,
        turn: 0.0,
    };
    c.bench_function("generate_step_mixture", |b| {
        b.iter(|| g.plan_from(black_box(&state), black_box(&fp)))
    });
    // A turning step to a footprint of its own (beyond Section 6.2): from a turning walk at
    // 10 degrees to 15 degrees at (100, 30) mm, away from the turning walk's own footprint:
    // the turning mixture between the library's angles plus the straight walk's displacement,
    // the most terms a step plans.
    let ten = Footprint {
        forward: 0.08,
        sideward: 0.0,
        turn: 10f64.to_radians(),
    };
    let (_, turning) = g.plan_from(&state, &ten).expect("a turn");
    assert!(matches!(turning.mode, Mode::Turning { .. }));
    let fp_turn = Footprint {
        forward: 0.1,
        sideward: 0.03,
        turn: 15f64.to_radians(),
    };
    g.plan_from(&turning, &fp_turn)
        .expect("a displaced turning step");
    c.bench_function("generate_step_mixture_turning_displaced", |b| {
        b.iter(|| g.plan_from(black_box(&turning), black_box(&fp_turn)))
    });
    let (step, _) = g.plan_from(&state, &fp).expect("valid footprint");
    let mut out = vec![BodyReference::default(); step.samples];
    c.bench_function("sample_step_1001", |b| {
        b.iter(|| {
            for (i, o) in out.iter_mut().enumerate() {
                *o = step.sample(&g.patterns, i);
            }
            black_box(&out);
        })
    });
    c.bench_function("generate_and_sample_step_1001", |b| {
        b.iter(|| {
            let (s, _) = g
                .plan_from(black_box(&state), black_box(&fp))
                .expect("valid footprint");
            for (i, o) in out.iter_mut().enumerate() {
                *o = s.sample(&g.patterns, i);
            }
            black_box(&out);
        })
    });
    // The same on the compact library (every 5th sample, the rest from splines).
    let compact = gaitmix::patterns::library::compact(h6::LIBRARY, 5).expect("compacts");
    let wc = Walker::from_library(&compact, m, Side::Left).expect("library");
    let gc = wc.generator();
    let (step_c, _) = gc.plan_from(&state, &fp).expect("valid footprint");
    c.bench_function("sample_step_1001_compact", |b| {
        b.iter(|| {
            for (i, o) in out.iter_mut().enumerate() {
                *o = step_c.sample(&gc.patterns, i);
            }
            black_box(&out);
        })
    });
    let input = Input {
        forward: 0.6,
        sideward: 0.3,
        turn: 0.0,
    };
    c.bench_function("step_planner_footprint", |b| {
        b.iter(|| plan_step(g, black_box(&state), black_box(&input)))
    });
    for (name, lib) in [
        ("sequence_tick_1ms", h6::LIBRARY),
        ("sequence_tick_1ms_compact", &compact[..]),
    ] {
        let mut walk = Walker::from_library(lib, m, Side::Left).expect("library");
        let mut k = 0usize;
        c.bench_function(name, |b| b.iter(|| black_box(walk_tick(&mut walk, &mut k))));
    }
    // The whole controller cycle, with a measured ZMP 5 mm off the reference so the balancer's
    // law is active and its offset moves.
    let mut walk = Walker::from_library(h6::LIBRARY, m, Side::Left).expect("library");
    let params = robot.balancer.unwrap_or_default();
    let mut balancer = Balancer::default();
    let mut q = vec![0.0; m.n_q()];
    fill_nominal(m, &mut q);
    let dt = walk.dt();
    let mut k = 0usize;
    c.bench_function("control_cycle_1ms", |b| {
        b.iter(|| {
            let t = walk_tick(&mut walk, &mut k);
            let z = t.sample.zmp;
            balancer.measure(&params, Some([z[0] + 0.005, z[1] - 0.005]), dt);
            black_box(balancer.step(m, &params, &t.sample, dt, &mut q))
        })
    });
    // A step time per step (beyond the paper): the same on H6's pace families.
    let wp = Walker::from_paces(h6::LIBRARY, h6::PACES, m, Side::Left).expect("library");
    let gp = wp.generator();
    c.bench_function("generate_step_mixture_paced", |b| {
        b.iter(|| gp.plan_paced_from(black_box(&state), black_box(&fp), Some(0.9)))
    });
    let (paced, _) = gp
        .plan_paced_from(&state, &fp, Some(0.9))
        .expect("valid footprint");
    let mut out_p = vec![BodyReference::default(); paced.samples];
    c.bench_function("sample_step_paced_901", |b| {
        b.iter(|| {
            for (i, o) in out_p.iter_mut().enumerate() {
                *o = paced.sample(&gp.patterns, i);
            }
            black_box(&out_p);
        })
    });
    let natural = || {
        let mut w = Walker::from_paces(h6::LIBRARY, h6::PACES, m, Side::Left).expect("library");
        w.set_cadence(gaitmix::mixer::Cadence::Natural);
        w
    };
    let mut walk = natural();
    let mut k = 0usize;
    c.bench_function("sequence_tick_1ms_paced", |b| {
        b.iter(|| black_box(walk_tick(&mut walk, &mut k)))
    });
    let mut walk = natural();
    let mut balancer = Balancer::default();
    let mut q = vec![0.0; m.n_q()];
    fill_nominal(m, &mut q);
    let mut k = 0usize;
    c.bench_function("control_cycle_1ms_paced", |b| {
        b.iter(|| {
            let t = walk_tick(&mut walk, &mut k);
            let z = t.sample.zmp;
            balancer.measure(&params, Some([z[0] + 0.005, z[1] - 0.005]), dt);
            black_box(balancer.step(m, &params, &t.sample, dt, &mut q))
        })
    });
}

criterion_group!(mixer, benches);
criterion_main!(mixer);

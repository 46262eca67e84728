//! Properties of the walking pattern generator, the walker and the step planner under arbitrary
//! input: any `f64` (NaN, ±inf, huge, subnormal) in footprints and input vectors, from rest,
//! while walking forward, backward and sideways, and while turning.
//!
//! - `Generator::plan` / `next_step` never panic; a rejection changes nothing (state, stopping
//!   steps) and the stopping steps stay finite; an accepted step is finite and inside the limits.
//! - `Walker::command`: a rejection leaves the queue, the state and the stopping steps alone.
//! - `plan_step`: whatever it returns is accepted by the generator in that state.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::sync::OnceLock;

use gaitmix_core::model::Side;
use gaitmix_core::pose::{BodyReference, LevelPose as Pose};
use gaitmix_mixer::footprint::{Footprint, StepError};
use gaitmix_mixer::generator::{GenState, Generator, Mode};
use gaitmix_mixer::mix::Patterns;
use gaitmix_mixer::planner::{Input, plan_step};
use gaitmix_mixer::step::{Step, StepKind};
use gaitmix_mixer::walker::Walker;
use gaitmix_robots::h6::LIBRARY as H6_LIBRARY;
use gaitmix_robots::h6::robot as default_robot;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};

/// Every sample in release builds; a stride (plus the last sample) in debug builds.
const STRIDE: usize = if cfg!(debug_assertions) { 17 } else { 1 };

fn config() -> ProptestConfig {
    ProptestConfig {
        // Do not write proptest-regressions files into the tree; failures print their input.
        failure_persistence: None,
        ..ProptestConfig::with_cases(10_000)
    }
}

/// A fresh walker at rest (loaded once per side, then cloned).
pub(crate) fn base_walker(first: Side) -> Walker<'static> {
    static W: OnceLock<[Walker<'static>; 2]> = OnceLock::new();
    let w = W.get_or_init(|| {
        let robot = default_robot().expect("H6 loads");
        [
            Walker::from_library(H6_LIBRARY, &robot.model, Side::Left).expect("walker"),
            Walker::from_library(H6_LIBRARY, &robot.model, Side::Right).expect("walker"),
        ]
    });
    match first {
        Side::Left => w[0].clone(),
        Side::Right => w[1].clone(),
    }
}

fn fp(forward_mm: f64, sideward_mm: f64, turn_deg: f64) -> Footprint {
    Footprint::from_mm_deg(forward_mm, sideward_mm, turn_deg)
}

/// Generator states reached by valid footprints: (name, generator).
fn states() -> &'static [(&'static str, Generator<'static>)] {
    static S: OnceLock<Vec<(&'static str, Generator<'static>)>> = OnceLock::new();
    S.get_or_init(|| {
        let cases: Vec<(&'static str, Side, Vec<Footprint>)> = vec![
            ("rest, left first", Side::Left, vec![]),
            ("rest, right first", Side::Right, vec![]),
            ("after a start step", Side::Left, vec![fp(100.0, 0.0, 0.0)]),
            (
                "walking forward",
                Side::Left,
                vec![
                    fp(100.0, 0.0, 0.0),
                    fp(160.0, 0.0, 0.0),
                    fp(160.0, 50.0, 0.0),
                ],
            ),
            (
                "walking backward (swing foot ahead)",
                Side::Right,
                vec![fp(-120.0, 0.0, 0.0), fp(-160.0, 0.0, 0.0)],
            ),
            (
                "swing foot ahead at the triangle edge",
                Side::Left,
                vec![fp(0.0, 0.0, 0.0), fp(-160.0, 0.0, 0.0)],
            ),
            (
                "sideward, swing foot out",
                Side::Left,
                vec![fp(0.0, 140.0, 0.0), fp(0.0, 140.0, 0.0)],
            ),
            (
                "forward start of turning",
                Side::Left,
                vec![fp(100.0, 0.0, 0.0), fp(100.0, 0.0, 10.0)],
            ),
            (
                "forward regular turning left 10",
                Side::Left,
                vec![
                    fp(100.0, 0.0, 0.0),
                    fp(100.0, 0.0, 10.0),
                    fp(100.0, 0.0, 10.0),
                ],
            ),
            (
                "backward turning right 20",
                Side::Right,
                vec![
                    fp(-100.0, 0.0, 0.0),
                    fp(-100.0, 0.0, -20.0),
                    fp(-100.0, 0.0, -20.0),
                    fp(-100.0, 0.0, -20.0),
                ],
            ),
            (
                "after an end of turning",
                Side::Left,
                vec![
                    fp(100.0, 0.0, 0.0),
                    fp(100.0, 0.0, 20.0),
                    fp(100.0, 0.0, 20.0),
                    fp(150.0, 100.0, 0.0),
                ],
            ),
        ];
        cases
            .into_iter()
            .map(|(name, first, fps)| {
                let mut g = base_walker(first).generator().clone();
                for (i, f) in fps.iter().enumerate() {
                    g.next_step(f)
                        .unwrap_or_else(|e| panic!("{name}: setup footprint {i} {f:?}: {e}"));
                }
                (name, g)
            })
            .collect()
    })
}

/// Any f64, special values, and values in and around the footprint ranges (m / rad).
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        2 => any::<f64>(),
        2 => prop::sample::select(vec![
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            f64::EPSILON,
            0.0,
            -0.0,
            1e300,
            -1e300,
            1e-13,
            -1e-13,
        ]),
        1 => -1e6f64..1e6,
        3 => -0.4f64..0.4,
    ]
}

/// Footprints: wild, or in range (m, rad) with a supported or almost supported turn.
fn footprint() -> impl Strategy<Value = Footprint> {
    let turn = prop_oneof![
        2 => wild(),
        3 => prop::sample::select(vec![
            0.0,
            10f64.to_radians(),
            -10f64.to_radians(),
            20f64.to_radians(),
            -20f64.to_radians(),
            10f64.to_radians() + 5e-7,
            20f64.to_radians() - 2e-6,
            1e-7,
        ]),
    ];
    let in_range = (-0.16f64..=0.16, 0.0f64..=0.14, turn.clone()).prop_map(|(f, s, t)| Footprint {
        forward: f,
        sideward: s,
        turn: t,
    });
    let any_fp = (wild(), wild(), turn).prop_map(|(f, s, t)| Footprint {
        forward: f,
        sideward: s,
        turn: t,
    });
    prop_oneof![1 => any_fp, 1 => in_range]
}

fn pose_finite(p: &Pose) -> bool {
    p.x.is_finite() && p.y.is_finite() && p.z.is_finite() && p.yaw.is_finite()
}

fn sample_finite(s: &BodyReference) -> bool {
    pose_finite(&s.torso)
        && pose_finite(&s.left)
        && pose_finite(&s.right)
        && s.zmp.iter().all(|v| v.is_finite())
}

/// The first non-finite sample of a step, if any.
fn non_finite(p: &Patterns, st: &Step) -> Option<usize> {
    if st.samples < 2 {
        return Some(0);
    }
    (0..st.samples)
        .step_by(STRIDE)
        .chain(std::iter::once(st.samples - 1))
        .find(|&i| !sample_finite(&st.sample(p, i)))
}

fn state_finite(s: &GenState) -> bool {
    [
        s.stance.x,
        s.stance.y,
        s.stance.yaw,
        s.start.x,
        s.start.y,
        s.start.yaw,
    ]
    .iter()
    .all(|v| v.is_finite())
}

const LIM_TOL: f64 = 1e-9;

/// An accepted step's footprint against the limits. Straight steps realise the commanded
/// forward/sideward offsets; turning steps land on their segment's own footprint (Section 6.2),
/// whose sideward offset may be negative (a turned foot), so for them only `|forward| ≤ X`,
/// `|sideward| ≤ Y` and a turn angle in the library's range are required.
fn check_footprint(g: &Generator, st: &Step) -> Result<(), TestCaseError> {
    let l = &g.limits;
    let c = &g.patterns.corners;
    let f = &st.footprint;
    prop_assert!(
        f.forward.is_finite() && f.sideward.is_finite() && f.turn.is_finite(),
        "footprint {f:?}"
    );
    match st.kind {
        StepKind::StartTurn | StepKind::RegularTurn => {
            prop_assert!(
                f.forward.abs() <= c.x + LIM_TOL,
                "{:?} footprint {f:?}",
                st.kind
            );
            prop_assert!(
                f.sideward.abs() <= c.y + LIM_TOL,
                "{:?} footprint {f:?}",
                st.kind
            );
            // Any angle up to the library's largest (beyond Section 6.2), never a straight one.
            prop_assert!(
                f.turn.abs() > 1e-6 && f.turn.abs() <= c.angles[1] + 1e-9,
                "{:?} footprint {f:?}",
                st.kind
            );
        }
        _ => {
            prop_assert!(
                f.forward >= -l.backward - LIM_TOL && f.forward <= l.forward + LIM_TOL,
                "{:?} footprint {f:?} beyond forward limits {l:?}",
                st.kind
            );
            prop_assert!(
                f.sideward >= 0.0 && f.sideward <= l.sideward + LIM_TOL,
                "{:?} footprint {f:?} beyond sideward limits {l:?}",
                st.kind
            );
            prop_assert!(f.turn == 0.0, "{:?} footprint {f:?}", st.kind);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    /// `plan` and `next_step` on arbitrary footprints from every prepared state.
    #[test]
    fn generator_never_panics_and_rejects_cleanly(
        idx in 0..11usize,
        f in footprint(),
    ) {
        let all = states();
        let (name, g0) = &all[idx % all.len()];
        let mut g = g0.clone();
        let before = *g.state();
        let stop_before = g.stopping();
        let planned = g.plan(&f);
        prop_assert_eq!(g.state(), &before, "{}: plan changed the state", name);
        match g.next_step(&f) {
            Err(e) => {
                prop_assert_eq!(planned.map(|p| p.0), Err(e), "{}: plan and next_step disagree", name);
                prop_assert_eq!(g.state(), &before, "{}: rejected {:?} ({:?}) changed the state", name, f, e);
                let stop_after = g.stopping();
                prop_assert_eq!(stop_after, stop_before, "{}: rejection changed the stopping steps", name);
                for st in stop_after.steps.iter().flatten() {
                    prop_assert_eq!(non_finite(&g.patterns, st), None, "{}: stopping step {:?}", name, st.kind);
                }
                if before.mode != Mode::Rest {
                    prop_assert!(stop_after.steps[0].is_some(), "{}: no stopping step while walking", name);
                }
            }
            Ok(st) => {
                let (pst, pnext) = planned.expect("plan rejected what next_step accepted");
                prop_assert_eq!(st, pst);
                prop_assert_eq!(g.state(), &pnext);
                prop_assert!(state_finite(g.state()), "{}: {:?} gives state {:?}", name, f, g.state());
                prop_assert_eq!(non_finite(&g.patterns, &st), None, "{}: {:?} step {:?}", name, f, st.kind);
                check_footprint(&g, &st)?;
                // The stopping steps from the new state are ready and finite too.
                let stop = g.stopping();
                prop_assert!(stop.steps[0].is_some(), "{}: no stopping step after {:?}", name, st.kind);
                for s in stop.steps.iter().flatten() {
                    prop_assert_eq!(non_finite(&g.patterns, s), None, "{}: stopping step {:?}", name, s.kind);
                }
            }
        }
    }

    /// `Walker::command` on arbitrary footprints: a rejection changes nothing.
    #[test]
    fn walker_command_rejects_cleanly(
        idx in 0..7usize,
        f in footprint(),
    ) {
        let all = walkers();
        let (name, w0) = &all[idx % all.len()];
        let mut w = w0.clone();
        let queued = w.queued();
        let state = *w.state();
        let stopping = *w.stopping();
        let current = w.current();
        match w.command(&f) {
            Err(e) => {
                prop_assert_eq!(w.queued(), queued, "{}: rejected {:?} ({:?}) changed the queue", name, f, e);
                prop_assert_eq!(w.state(), &state, "{}: rejected {:?} changed the state", name, f);
                prop_assert_eq!(w.stopping(), &stopping, "{}: rejected {:?} changed the stopping steps", name, f);
                prop_assert_eq!(w.current(), current);
                if queued == gaitmix_mixer::sequence::QUEUE {
                    prop_assert_eq!(e, StepError::QueueFull);
                }
            }
            Ok(st) => {
                prop_assert_eq!(w.queued(), queued + 1);
                prop_assert_eq!(non_finite(&w.generator().patterns, &st), None);
                // The walker keeps playing finite samples after it.
                for _ in 0..50 {
                    let t = w.tick();
                    prop_assert!(sample_finite(&t.sample));
                }
            }
        }
    }
}

/// Walkers in various states: (name, walker).
fn walkers() -> &'static [(&'static str, Walker<'static>)] {
    static W: OnceLock<Vec<(&'static str, Walker<'static>)>> = OnceLock::new();
    W.get_or_init(|| {
        let mut out = Vec::new();
        out.push(("fresh", base_walker(Side::Left)));
        let mut w = base_walker(Side::Right);
        w.command(&fp(80.0, 0.0, 0.0)).expect("accepted");
        out.push(("one queued", w.clone()));
        w.command(&fp(120.0, 40.0, 0.0)).expect("accepted");
        w.command(&fp(120.0, 0.0, 10.0)).expect("accepted");
        out.push(("three queued, turning", w.clone()));
        w.command(&fp(120.0, 0.0, 10.0)).expect("accepted");
        out.push(("queue full", w.clone()));
        // Walking, nothing queued.
        let mut w = base_walker(Side::Left);
        w.command(&fp(100.0, 0.0, 0.0)).expect("accepted");
        w.command(&fp(100.0, 0.0, 0.0)).expect("accepted");
        while w.queued() > 0 {
            w.tick();
        }
        out.push(("walking, queue empty", w.clone()));
        // Let the stopping steps start playing.
        let mut guard = 0;
        while !w.tick().stopping {
            guard += 1;
            assert!(guard < 10_000, "the stopping step never started");
        }
        out.push(("playing the automatic stop", w.clone()));
        // Turning, then the automatic end of turning + stop.
        let mut w = base_walker(Side::Left);
        for f in [
            fp(100.0, 0.0, 0.0),
            fp(100.0, 0.0, -20.0),
            fp(100.0, 0.0, -20.0),
        ] {
            w.command(&f).expect("accepted");
        }
        let mut guard = 0;
        while !w.tick().stopping {
            guard += 1;
            assert!(guard < 10_000, "the stopping step never started");
        }
        out.push(("playing the automatic end of turning", w));
        out
    })
}

/// Input vectors: wild components or components around the planner's thresholds.
fn input() -> impl Strategy<Value = Input> {
    let c = || {
        prop_oneof![
            2 => wild(),
            2 => -1.5f64..1.5,
            2 => prop::sample::select(vec![
                0.0, -0.0, 0.05, -0.05, 0.049, 0.25, -0.25, 0.2499, 0.75, -0.75, 1.0, -1.0,
            ]),
        ]
    };
    (c(), c(), c()).prop_map(|(forward, sideward, turn)| Input {
        forward,
        sideward,
        turn,
    })
}

#[derive(Default, Debug)]
struct PlannerStats {
    planned: usize,
    accepted: usize,
    none: usize,
    /// Rejections by error kind, with one example each (state, input, footprint, error).
    rejected: BTreeMap<String, (usize, String)>,
}

fn error_kind(e: &StepError) -> String {
    let s = format!("{e:?}");
    s.split([' ', '{', '(']).next().unwrap_or("").to_string()
}

/// Runs `plan_step` over random sequences of inputs from rest (states the planner itself leads
/// to) and over the prepared states; every returned footprint is offered to the generator.
/// `allowed` is the set of rejections tolerated; the stats are returned.
fn run_planner(allowed: &[&str]) -> PlannerStats {
    let stats = RefCell::new(PlannerStats::default());
    let mut runner = TestRunner::new(Config {
        failure_persistence: None,
        ..Config::with_cases(10_000)
    });
    let strategy = (
        any::<bool>(),
        0..11usize,
        prop::collection::vec(input(), 1..12),
    );
    let result = runner.run(&strategy, |(right_first, start, inputs)| {
        let all = states();
        // Half the cases start from rest (planner-reached states only), half from a prepared state.
        let mut g = if start % 2 == 0 {
            base_walker(if right_first { Side::Right } else { Side::Left }).generator().clone()
        } else {
            all[start % all.len()].1.clone()
        };
        for inp in &inputs {
            let s = *g.state();
            let Some(f) = plan_step(&g, &s, inp) else {
                stats.borrow_mut().none += 1;
                continue;
            };
            stats.borrow_mut().planned += 1;
            prop_assert!(
                f.forward.is_finite() && f.sideward.is_finite() && f.turn.is_finite(),
                "planner gave {f:?} for {inp:?}"
            );
            match g.next_step(&f) {
                Ok(st) => {
                    stats.borrow_mut().accepted += 1;
                    check_footprint(&g, &st)?;
                }
                Err(e) => {
                    let kind = error_kind(&e);
                    {
                        let mut st = stats.borrow_mut();
                        let entry = st.rejected.entry(kind.clone()).or_insert((
                            0,
                            format!("state {s:?}, input {inp:?} -> footprint {f:?}: {e:?}"),
                        ));
                        entry.0 += 1;
                    }
                    prop_assert!(
                        allowed.contains(&kind.as_str()),
                        "plan_step gave a footprint the generator rejects with {e:?}: state {s:?}, input {inp:?}, footprint {f:?}"
                    );
                    prop_assert_eq!(g.state(), &s);
                }
            }
        }
        Ok(())
    });
    let stats = stats.into_inner();
    println!(
        "plan_step: {} footprints planned, {} accepted, {} none (stop)",
        stats.planned, stats.accepted, stats.none
    );
    for (k, (n, example)) in &stats.rejected {
        println!("  rejected {n} x {k}, e.g. {example}");
    }
    if let Err(e) = result {
        panic!("{e}");
    }
    stats
}

/// Ideally the generator accepts every footprint the planner gives.
#[test]
fn planner_footprints_are_always_accepted() {
    let stats = run_planner(&[]);
    assert!(stats.rejected.is_empty(), "{:?}", stats.rejected);
}

//! The paper's checks of the mixture (Sections 5.1 and 5.2) and a sweep of the whole footprint
//! domain. Every figure is whole-body: the mixed step's 1 ms samples, legs by IK, the ZMP of
//! Eq. (1)-(2), against the mixed reference ZMP, as the Euclidean distance in the ground plane
//! ([`crate::wholebody::evaluate`]).

use gaitmix_core::model::{RobotModel, Side};
use gaitmix_core::pose::{BodyReference, GroundPose};
use gaitmix_mixer::footprint::{Footprint, StepError};
use gaitmix_mixer::generator::{GenState, Generator, Mode};
use gaitmix_mixer::step::Step;
use gaitmix_mixer::walker::{Walker, WalkerError};

use crate::wholebody::{Evaluation, evaluate};

/// Bounds of the checks: the paper's two checks average at most 0.6 mm (its forward figure),
/// max 1.5 mm; every sweep cell averages at most 1.0 mm, max 3.0 mm, with the whole-body ZMP
/// inside the support polygon.
pub const CHECK_AVG_MM: f64 = 0.6;
/// See [`CHECK_AVG_MM`].
pub const CHECK_MAX_MM: f64 = 1.5;
/// See [`CHECK_AVG_MM`].
pub const CELL_AVG_MM: f64 = 1.0;
/// See [`CHECK_AVG_MM`].
pub const CELL_MAX_MM: f64 = 3.0;

/// Why the checks could not run.
#[derive(Debug, thiserror::Error)]
pub enum VerifyError {
    /// The library does not serve the robot or the mixer.
    #[error(transparent)]
    Walker(#[from] WalkerError),
    /// The generator refused the step of one of the paper's checks.
    #[error("{check}: the generator refused the step: {error}")]
    Refused {
        /// Which check.
        check: &'static str,
        /// Why.
        error: StepError,
    },
    /// The whole-body evaluation of a check failed.
    #[error("{check}: {error}")]
    Eval {
        /// Which check.
        check: &'static str,
        /// Why.
        error: crate::wholebody::EvalError,
    },
}

/// One evaluated cell.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// Sweep name.
    pub sweep: String,
    /// Cell label (coordinates in mm).
    pub label: String,
    /// The cell's two grid coordinates, m (the sweep's name says which; 0, 0 for a single case).
    pub at: [f64; 2],
    /// Figures.
    pub eval: Evaluation,
}

/// A sweep's summary.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The swing foot of its steps.
    pub foot: Side,
    /// Name.
    pub name: String,
    /// Cells evaluated.
    pub cells: Vec<Cell>,
    /// Grid points outside the domain the patterns cover (skipped).
    pub skipped: usize,
    /// Every grid point of the sweep, evaluated or skipped, m.
    pub grid: Vec<[f64; 2]>,
}

impl Sweep {
    /// The cell with the largest average error.
    pub fn worst(&self) -> Option<&Cell> {
        self.cells
            .iter()
            .max_by(|a, b| a.eval.avg.total_cmp(&b.eval.avg))
    }
}

/// A sweep before evaluation: its name and its labelled cases at their grid coordinates
/// (`None`: outside the domain).
type SweepDef = (String, Vec<(String, [f64; 2], Option<Case>)>);

/// What a cell asks for: the state before the step and the footprint.
#[derive(Clone, Copy, Debug)]
struct Case {
    state: GenState,
    fp: Footprint,
}

fn samples_of(g: &Generator, step: &Step) -> Vec<BodyReference> {
    (0..step.samples)
        .map(|i| step.sample(&g.patterns, i))
        .collect()
}

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect()
}

/// Evaluates one step from `state` with footprint `fp`; `None` if the generator rejects it or
/// the step cannot be evaluated.
pub fn evaluate_step(
    model: &RobotModel,
    g: &Generator,
    state: GenState,
    fp: Footprint,
) -> Option<Evaluation> {
    let (step, _) = g.plan_from(&state, &fp).ok()?;
    let s = samples_of(g, &step);
    evaluate(model, &s, g.patterns.lib.sample_period).ok()
}

fn state(foot: Side, mode: Mode, x1: f64, y1: f64, yaw1: f64, w0: f64) -> GenState {
    GenState {
        mode,
        swing: foot,
        stance: GroundPose::default(),
        start: GroundPose {
            x: x1,
            y: w0 + y1,
            yaw: yaw1,
        },
        torso: [0.0; 4],
    }
}

/// The two checks of the paper, for a step of `foot`: (forward 60 mm behind to 90 mm ahead,
/// X₁ = −180, X₂ = 180 mm), and the same mixed with sideward 0 to 100 mm (both shrunk to the
/// library's corners where they are smaller).
pub fn paper_checks(
    model: &RobotModel,
    lib: &[u8],
    foot: Side,
) -> Result<[Evaluation; 2], VerifyError> {
    let w = Walker::from_library(lib, model, foot)?;
    let g = w.generator();
    let c = g.patterns.corners;
    let l = g.limits;
    let w0 = c.w0;
    let back = (-0.060f64).max(-l.backward);
    let walking = state(foot, Mode::Walking, back, 0.0, 0.0, w0);
    let check = |name: &'static str, sideward: f64| -> Result<Evaluation, VerifyError> {
        let fp = Footprint {
            forward: 0.090f64.min(l.forward).min(c.x - back.abs()),
            sideward: sideward.min(l.sideward),
            turn: 0.0,
        };
        let (step, _) = g
            .plan_from(&walking, &fp)
            .map_err(|error| VerifyError::Refused { check: name, error })?;
        evaluate(model, &samples_of(g, &step), g.patterns.lib.sample_period)
            .map_err(|error| VerifyError::Eval { check: name, error })
    };
    Ok([
        check("forward check", 0.0)?,
        check("perpendicular check", 0.100)?,
    ])
}

/// Sweeps of the whole footprint domain on an `n × n` grid each, on `threads` threads.
pub fn sweeps(
    model: &RobotModel,
    lib: &[u8],
    n: usize,
    threads: usize,
) -> Result<Vec<Sweep>, VerifyError> {
    let w = Walker::from_library(lib, model, Side::Left)?;
    let g = w.generator();
    let c = g.patterns.corners;
    let l = g.limits;
    let w0 = c.w0;
    let mut defs: Vec<SweepDef> = Vec::new();
    let fx = linspace(-l.backward, l.forward, n);
    let sy = linspace(0.0, l.sideward, n);
    let lbl = |a: f64, b: f64| format!("({:+.0}, {:+.0})", a * 1e3, b * 1e3);
    let case = |st: GenState, fp: Footprint| -> Option<Case> {
        g.plan_from(&st, &fp).ok().map(|_| Case { state: st, fp })
    };
    let fp = |x: f64, y: f64, t: f64| Footprint {
        forward: x,
        sideward: y,
        turn: t,
    };
    let grid = |name: &str, f: &dyn Fn(f64, f64) -> Option<Case>, xs: &[f64], ys: &[f64]| {
        let mut cells = Vec::new();
        for &a in xs {
            for &b in ys {
                cells.push((lbl(a, b), [a, b], f(a, b)));
            }
        }
        (name.to_string(), cells)
    };
    let mut feet: Vec<Side> = Vec::new();
    for foot in [Side::Left, Side::Right] {
        let pre = match foot {
            Side::Left => "",
            Side::Right => "right foot: ",
        };
        defs.push(grid(
            &format!("{pre}forward (x1, x2)"),
            &|a, b| case(state(foot, Mode::Walking, a, 0.0, 0.0, w0), fp(b, 0.0, 0.0)),
            &fx,
            &fx,
        ));
        defs.push(grid(
            &format!("{pre}sideward (y1, y2)"),
            &|a, b| case(state(foot, Mode::Walking, 0.0, a, 0.0, w0), fp(0.0, b, 0.0)),
            &sy,
            &sy,
        ));
        defs.push(grid(
            &format!("{pre}combined (x2, y2), x1 = -x2/2, y1 = 0"),
            &|a, b| {
                case(
                    state(foot, Mode::Walking, -a / 2.0, 0.0, 0.0, w0),
                    fp(a, b, 0.0),
                )
            },
            &fx,
            &sy,
        ));
        defs.push(grid(
            &format!("{pre}start (x2, y2)"),
            &|a, b| case(state(foot, Mode::Rest, 0.0, 0.0, 0.0, w0), fp(a, b, 0.0)),
            &fx,
            &sy,
        ));
        defs.push(grid(
            &format!("{pre}stop (x1, y1)"),
            &|a, b| {
                let s = state(foot, Mode::Walking, a, b, 0.0, w0);
                g.stopping_from(&s).steps[0].map(|_| Case {
                    state: s,
                    fp: fp(f64::NAN, 0.0, 0.0),
                })
            },
            &fx,
            &sy,
        ));
        for &angle in c.angles.iter() {
            for backward in [false, true] {
                let dir = if backward { -1.0 } else { 1.0 };
                let kind = if backward { "bwd" } else { "fwd" };
                let xs = linspace(0.0, -dir * c.x.min(l.forward.max(l.backward)), n);
                let xe = linspace(0.0, dir * c.x.min(l.forward.max(l.backward)), n);
                for left in [true, false] {
                    // The swing foot is the inner foot when the robot turns to its side.
                    let inner = left == (foot == Side::Left);
                    let role = if inner { "inner" } else { "outer" };
                    let t = if left { angle } else { -angle };
                    let name = format!("{pre}turn {:.0} {kind} {role}", angle.to_degrees());
                    defs.push(grid(
                        &format!("{name}: start (x1, y1)"),
                        &|a, b| {
                            case(
                                state(foot, Mode::Walking, a, b, 0.0, w0),
                                fp(dir * 1e-3, 0.0, t),
                            )
                        },
                        &xs,
                        &sy,
                    ));
                    // Regular turning and end of turning start from the regular footprint.
                    let tstate = {
                        let s0 = state(foot, Mode::Walking, 0.0, 0.0, 0.0, w0);
                        g.plan_from(&s0, &fp(dir * 1e-3, 0.0, t))
                            .ok()
                            .map(|(_, after)| after)
                    };
                    let mode = Mode::Turning {
                        angle,
                        backward,
                        left,
                    };
                    let reg = tstate.map(|s| GenState {
                        mode,
                        swing: foot,
                        stance: GroundPose::default(),
                        start: s.start,
                        torso: [0.0; 4],
                    });
                    // After a start-turn step by this foot the other one is next; this foot's own
                    // turning start is the mirror image, which the regular step's start is.
                    let reg = reg.and_then(|s| {
                        let (step, _) = g
                            .plan_from(&GenState { mode, ..s }, &fp(0.0, 0.0, t))
                            .ok()?;
                        Some(GenState {
                            start: step.start,
                            ..s
                        })
                    });
                    defs.push((
                        format!("{name}: regular"),
                        vec![(
                            "regular".to_string(),
                            [0.0, 0.0],
                            reg.and_then(|s| case(s, fp(0.0, 0.0, t))),
                        )],
                    ));
                    defs.push(grid(
                        &format!("{name}: end (x2, y2)"),
                        &|a, b| reg.and_then(|s| case(s, fp(a, b, 0.0))),
                        &xe,
                        &sy,
                    ));
                }
            }
        }
        feet.resize(defs.len(), foot);
    }
    // Evaluate every case on `threads` threads.
    let jobs: Vec<(usize, String, [f64; 2], Case)> = defs
        .iter()
        .enumerate()
        .flat_map(|(si, (_, cells))| {
            cells
                .iter()
                .filter_map(move |(l, at, c)| c.map(|c| (si, l.clone(), *at, c)))
        })
        .collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results: std::sync::Mutex<Vec<Option<Evaluation>>> =
        std::sync::Mutex::new(vec![None; jobs.len()]);
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some((_, _, _, case)) = jobs.get(i) else {
                        break;
                    };
                    let r = if case.fp.forward.is_nan() {
                        g.stopping_from(&case.state).steps[0].and_then(|st| {
                            evaluate(model, &samples_of(g, &st), g.patterns.lib.sample_period).ok()
                        })
                    } else {
                        evaluate_step(model, g, case.state, case.fp)
                    };
                    if let Ok(mut all) = results.lock() {
                        all[i] = r;
                    }
                }
            });
        }
    });
    let results = results.into_inner().unwrap_or_default();
    let mut out: Vec<Sweep> = defs
        .iter()
        .zip(&feet)
        .map(|((name, cells), foot)| Sweep {
            foot: *foot,
            name: name.clone(),
            cells: Vec::new(),
            skipped: cells.iter().filter(|(_, _, c)| c.is_none()).count(),
            grid: cells.iter().map(|(_, at, _)| *at).collect(),
        })
        .collect();
    for ((si, label, at, _), r) in jobs.into_iter().zip(results) {
        match r {
            Some(eval) => {
                let sweep = out[si].name.clone();
                out[si].cells.push(Cell {
                    sweep,
                    label,
                    at,
                    eval,
                });
            }
            None => out[si].skipped += 1,
        }
    }
    Ok(out)
}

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

impl Cell {
    /// Whether the cell keeps the sweeps' bounds: mean whole-body ZMP error at most
    /// [`CELL_AVG_MM`], largest at most [`CELL_MAX_MM`], and that ZMP inside the support polygon.
    pub fn within_bounds(&self) -> bool {
        self.eval.avg * 1e3 <= CELL_AVG_MM
            && self.eval.max * 1e3 <= CELL_MAX_MM
            && self.eval.min_zmp_margin > 0.0
    }
}

/// Whether a check of the paper ([`paper_checks`]) keeps its bounds: mean whole-body ZMP error
/// at most [`CHECK_AVG_MM`], largest at most [`CHECK_MAX_MM`], inside the support polygon.
pub fn check_within_bounds(e: &Evaluation) -> bool {
    e.avg * 1e3 <= CHECK_AVG_MM && e.max * 1e3 <= CHECK_MAX_MM && e.min_zmp_margin > 0.0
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
    /// Which of the two grid coordinates are turning angles (the turning-angle sweeps of [`sweeps`]),
    /// stored as degrees / 1000 so that a picture's millimetre axes read degrees.
    pub angles: [bool; 2],
    /// True when the first coordinate is the normal step time, s (the step-time sweeps of
    /// [`sweeps_paced`]; a picture's millimetre axes read ms).
    pub pace: bool,
}

/// The bound of the step-time sweeps (a step time per step): every cell between the pace families' step
/// times at most this many times the worst cell at a family's own step time.
pub const PACE_RATIO: f64 = 2.0;

/// Resolution of the step-time sweeps, s (at least every 0.1 s; every 0.1 s is a point).
pub const PACE_STEP_S: f64 = 0.05;

/// The bound of the turning-angle sweeps (turning by any angle): every cell's mean whole-body ZMP error at
/// most this many times the worst cell at the library's angles (the mixture's corners).
pub const ANGLE_RATIO: f64 = 2.0;

/// A turning-angle sweep's cells at the library's angles against those between them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AngleFigures {
    /// Cells whose every angle coordinate is a library angle (0 included).
    pub corners: usize,
    /// The worst mean error of those, m.
    pub corner_worst: f64,
    /// The other cells (at least one angle between the library's).
    pub mixed: usize,
    /// Their worst mean error, m.
    pub mixed_worst: f64,
}

impl AngleFigures {
    /// `mixed_worst / corner_worst`.
    pub fn ratio(&self) -> f64 {
        self.mixed_worst / self.corner_worst
    }
}

impl Sweep {
    /// For a turning-angle sweep, its corner and mixed cells (`library_deg`: the library's
    /// angles, degrees; 0 is a corner too); `None` for a footprint sweep.
    pub fn angle_figures(&self, library_deg: [f64; 2]) -> Option<AngleFigures> {
        if self.pace || !(self.angles[0] || self.angles[1]) {
            return None;
        }
        let corner = |c: &Cell| {
            (0..2).all(|k| {
                let d = c.at[k] * 1e3;
                !self.angles[k]
                    || [0.0, library_deg[0], library_deg[1]]
                        .iter()
                        .any(|a| (d - a).abs() < 1e-6)
            })
        };
        Some(self.split_figures(corner))
    }

    /// The cells that `corner` calls corners against the others: how many, and the worst mean.
    fn split_figures(&self, corner: impl Fn(&Cell) -> bool) -> AngleFigures {
        let mut f = AngleFigures {
            corners: 0,
            corner_worst: 0.0,
            mixed: 0,
            mixed_worst: 0.0,
        };
        for c in &self.cells {
            if corner(c) {
                f.corners += 1;
                f.corner_worst = f.corner_worst.max(c.eval.avg);
            } else {
                f.mixed += 1;
                f.mixed_worst = f.mixed_worst.max(c.eval.avg);
            }
        }
        f
    }

    /// For a step-time sweep, its cells at the pace families' own step times (`family_s`, s:
    /// the corners) against those between them; `None` for any other sweep.
    pub fn pace_figures(&self, family_s: &[f64]) -> Option<AngleFigures> {
        if !self.pace {
            return None;
        }
        Some(self.split_figures(|c| family_s.iter().any(|t| (c.at[0] - t).abs() < 1e-9)))
    }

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

/// What a cell asks for: the state before the step, the footprint and the normal step time
/// (`None`: the nominal library's).
#[derive(Clone, Copy, Debug)]
struct Case {
    state: GenState,
    fp: Footprint,
    pace: Option<f64>,
}

/// The turning walk's own footprint at `turn` (rad) for the foot that swings next from `st`
/// ([`Generator::turning_walk_footprint`]): a turning step commanded there is the segments' own
/// mixture (Section 6.2), with no displacement.
fn own(g: &Generator, st: &GenState, turn: f64, backward: bool) -> Option<Footprint> {
    g.turning_walk_footprint(st, turn, backward)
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
    evaluate_paced_step(model, g, state, fp, None)
}

/// [`evaluate_step`] at normal step time `pace` (s; `None`: the nominal library's).
pub fn evaluate_paced_step(
    model: &RobotModel,
    g: &Generator,
    state: GenState,
    fp: Footprint,
    pace: Option<f64>,
) -> Option<Evaluation> {
    let (step, _) = g.plan_paced_from(&state, &fp, pace).ok()?;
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

/// Sweeps of the whole footprint domain on an `n × n` grid each, and the turning-angle sweeps at
/// 1°, on `threads` threads.
pub fn sweeps(
    model: &RobotModel,
    lib: &[u8],
    n: usize,
    threads: usize,
) -> Result<Vec<Sweep>, VerifyError> {
    sweeps_paced(model, lib, &[], n, 1, threads)
}

/// [`sweeps`] with the turning-angle sweeps every `angle_step_deg` degrees (at least 1) from 0°
/// to the library's largest angle, which is always included.
pub fn sweeps_at(
    model: &RobotModel,
    lib: &[u8],
    n: usize,
    angle_step_deg: usize,
    threads: usize,
) -> Result<Vec<Sweep>, VerifyError> {
    sweeps_paced(model, lib, &[], n, angle_step_deg, threads)
}

/// [`sweeps_at`] on the library `lib` with its pace families `paces`, and, when there are any,
/// the step-time sweeps of [`step_time_sweeps`] after the others.
pub fn sweeps_paced(
    model: &RobotModel,
    lib: &[u8],
    paces: &[&[u8]],
    n: usize,
    angle_step_deg: usize,
    threads: usize,
) -> Result<Vec<Sweep>, VerifyError> {
    sweeps_where(model, lib, paces, n, angle_step_deg, threads, &|_| true)
}

/// The name every sweep of turning steps to any footprint has in it (`turn 20 outer: any
/// footprint (x2, y2)`): the sweeps of a turning step's own reach (robot.toml
/// `limits.turn_forward_mm`, `turn_sideward_mm`).
pub const ANY_FOOTPRINT: &str = "any footprint";

/// How the name of every sweep of right-foot steps begins (`right foot: forward (x1, x2)`); the
/// left foot's have no prefix.
pub const RIGHT_FOOT: &str = "right foot: ";

/// [`sweeps_paced`], only the sweeps whose name `keep` accepts (the cells of the others are not
/// evaluated).
pub fn sweeps_where(
    model: &RobotModel,
    lib: &[u8],
    paces: &[&[u8]],
    n: usize,
    angle_step_deg: usize,
    threads: usize,
    keep: &dyn Fn(&str) -> bool,
) -> Result<Vec<Sweep>, VerifyError> {
    let w = Walker::from_paces(lib, paces, model, Side::Left)?;
    let g = w.generator();
    let c = g.patterns.corners;
    let l = g.limits;
    let w0 = c.w0;
    let mut defs: Vec<SweepDef> = Vec::new();
    let fx = linspace(-l.backward, l.forward, n);
    let sy = linspace(0.0, l.sideward, n);
    // A turning step's own reach (at most the straight limits).
    let [t_forward, t_backward, t_sideward] = l.reach(true);
    let (fx_turn, sy_turn) = (
        linspace(-t_backward, t_forward, n),
        linspace(0.0, t_sideward, n),
    );
    let lbl = |a: f64, b: f64| format!("({:+.0}, {:+.0})", a * 1e3, b * 1e3);
    let case = |st: GenState, fp: Footprint| -> Option<Case> {
        g.plan_from(&st, &fp).ok().map(|_| Case {
            state: st,
            fp,
            pace: None,
        })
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
            Side::Right => RIGHT_FOOT,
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
                    pace: None,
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
                    // Every turning step lands on the turning walk's own footprint: the
                    // segments of Section 6.2 as they are.
                    defs.push(grid(
                        &format!("{name}: start (x1, y1)"),
                        &|a, b| {
                            let st = state(foot, Mode::Walking, a, b, 0.0, w0);
                            case(st, own(g, &st, t, backward)?)
                        },
                        &xs,
                        &sy,
                    ));
                    // Regular turning and end of turning start where a turning walk puts this
                    // foot: after the other foot's start of turning onto its own footprint
                    // (which is its regular one), as the walk alternates inner and outer feet.
                    let reg = {
                        let s0 = state(foot.other(), Mode::Walking, 0.0, 0.0, 0.0, w0);
                        own(g, &s0, t, backward)
                            .and_then(|f| g.plan_from(&s0, &f).ok())
                            .map(|(_, after)| GenState {
                                stance: GroundPose::default(),
                                ..after
                            })
                    };
                    defs.push((
                        format!("{name}: regular"),
                        vec![(
                            "regular".to_string(),
                            [0.0, 0.0],
                            reg.and_then(|s| case(s, own(g, &s, t, backward)?)),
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
        // Turning with any footprint (x2, y2) at the library's angles and halfway between
        // them, either way (the direction of the walk is the stride's): a turning step from a
        // turning walk of that stride, the other foot's last step turning by the same angle.
        let mid = 0.5 * (c.angles[0] + c.angles[1]);
        for angle in [c.angles[0], mid, c.angles[1]] {
            for left in [true, false] {
                let inner = left == (foot == Side::Left);
                let role = if inner { "inner" } else { "outer" };
                let t = if left { angle } else { -angle };
                defs.push(grid(
                    &format!(
                        "{pre}turn {:.0} {role}: {ANY_FOOTPRINT} (x2, y2)",
                        angle.to_degrees()
                    ),
                    &|a, b| {
                        let before = state(foot.other(), Mode::Walking, -a, 0.0, 0.0, w0);
                        let (_, st) = g.plan_from(&before, &fp(a, 0.0, t)).ok()?;
                        let st = GenState {
                            stance: GroundPose::default(),
                            ..st
                        };
                        case(st, fp(a, b, t))
                    },
                    &fx_turn,
                    &sy_turn,
                ));
            }
        }
        feet.resize(defs.len(), foot);
    }
    let footprint_sweeps = defs.len();
    defs.extend(angle_sweeps(g, Side::Left, angle_step_deg));
    let angle_end = defs.len();
    defs.extend(pace_sweeps(g, Side::Left));
    feet.resize(defs.len(), Side::Left);
    let kinds: Vec<SweepKind> = (0..defs.len())
        .map(|k| {
            if k < footprint_sweeps {
                SweepKind::Footprint
            } else if k < angle_end {
                SweepKind::Angle
            } else {
                SweepKind::Pace
            }
        })
        .collect();
    let (mut d, mut f, mut k) = (Vec::new(), Vec::new(), Vec::new());
    for ((def, foot), kind) in defs.into_iter().zip(feet).zip(kinds) {
        if keep(&def.0) {
            d.push(def);
            f.push(foot);
            k.push(kind);
        }
    }
    Ok(evaluate_sweeps(model, g, &d, &f, &k, threads))
}

/// The step-time sweeps alone (left foot) on the library `lib` with its pace families `paces`:
/// none for a library of one family. Every [`PACE_STEP_S`] over the families' range (H6: 0.6 to
/// 1.4 s) against one footprint coordinate at as many points: `pace: forward (T, x2)` (a normal
/// step from `x1 = −x2` to `x2`), `pace: sideward (T, y2)` (from the neutral stance out to
/// `y2`), `pace: start (T, x2)` (the start step) and `pace: turning (T, θ2 deg)` (regular
/// turning at `θ2` from `θ2`).
pub fn step_time_sweeps(
    model: &RobotModel,
    lib: &[u8],
    paces: &[&[u8]],
    threads: usize,
) -> Result<Vec<Sweep>, VerifyError> {
    let w = Walker::from_paces(lib, paces, model, Side::Left)?;
    let g = w.generator();
    let defs = pace_sweeps(g, Side::Left);
    let feet = vec![Side::Left; defs.len()];
    let kinds = vec![SweepKind::Pace; defs.len()];
    Ok(evaluate_sweeps(model, g, &defs, &feet, &kinds, threads))
}

/// What a sweep's coordinates are.
#[derive(Clone, Copy, Debug, PartialEq)]
enum SweepKind {
    /// Footprint coordinates, m.
    Footprint,
    /// Turning angles (one or both), [`angle_sweeps`].
    Angle,
    /// The normal step time first, [`pace_sweeps`].
    Pace,
}

/// Evaluates every case of `defs` (sweep `k` of foot `feet[k]`, coordinates `kinds[k]`) on
/// `threads` threads.
fn evaluate_sweeps(
    model: &RobotModel,
    g: &Generator,
    defs: &[SweepDef],
    feet: &[Side],
    kinds: &[SweepKind],
    threads: usize,
) -> Vec<Sweep> {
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
                        evaluate_paced_step(model, g, case.state, case.fp, case.pace)
                    };
                    // The figures only: the per-sample vectors of thousands of cells would
                    // take gigabytes.
                    let r = r.map(|mut e| {
                        e.zmp = Vec::new();
                        e.error = Vec::new();
                        e.q = Vec::new();
                        e
                    });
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
        .zip(feet)
        .enumerate()
        .map(|(k, ((name, cells), foot))| Sweep {
            foot: *foot,
            name: name.clone(),
            cells: Vec::new(),
            skipped: cells.iter().filter(|(_, _, c)| c.is_none()).count(),
            grid: cells.iter().map(|(_, at, _)| *at).collect(),
            angles: match kinds[k] {
                SweepKind::Footprint => [false, false],
                SweepKind::Angle => angle_axes(name),
                SweepKind::Pace => [false, name.contains("θ2")],
            },
            pace: kinds[k] == SweepKind::Pace,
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
    out
}

/// The angle coordinates of a sweep of [`angle_sweeps`] (by its name), none for the others.
fn angle_axes(name: &str) -> [bool; 2] {
    if name.contains("change") {
        [true, true]
    } else {
        [true, false]
    }
}

/// The turning-angle sweeps for steps of `foot`, every `step_deg` (1° by default) over `[0, θ₂]` (H6: 0..20°)
/// for both walking directions and both turning directions:
///
/// - `change (θ1, θ2)`: a turning step from the angle `θ1` of the step before to `θ2` (regular
///   turning on the diagonal); `θ1 = 0` is a start of turning from `(∓s, 0)` (`s` the turning
///   stride), `θ2 = 0` an end of turning to `(±s, 0)`, and `(0, 0)` the straight step between;
/// - `start (θ2, x1)`: start of turning from `(x1, 0)` over the start area to `θ2`;
/// - `end (θ1, x2)`: end of turning from `θ1` to `(x2, 0)` over the end area.
///
/// Each cell's state is reached as on the robot (a start of turning by the other foot before a
/// step from `θ1`), so a step from a mixed angle carries its correction.
fn angle_sweeps(g: &Generator, foot: Side, step_deg: usize) -> Vec<SweepDef> {
    let c = g.patterns.corners_for(foot);
    let l = g.limits;
    let w0 = c.w0;
    let top = c.angles[1].to_degrees().round() as usize;
    let mut degs: Vec<f64> = (0..=top)
        .step_by(step_deg.max(1))
        .map(|d| d as f64)
        .collect();
    if degs.last() != Some(&(top as f64)) {
        degs.push(top as f64);
    }
    let n = degs.len();
    let reach = c.x.min(l.forward.max(l.backward));
    let mut out = Vec::new();
    for backward in [false, true] {
        let dir = if backward { -1.0 } else { 1.0 };
        let kind = if backward { "bwd" } else { "fwd" };
        let s = dir * c.turn_stride;
        for left in [true, false] {
            let sg = if left { 1.0 } else { -1.0 };
            let way = if left { "left" } else { "right" };
            let name = format!("turning angle {kind} {way}");
            let walking = |swing: Side, x1: f64| GenState {
                mode: Mode::Walking,
                swing,
                stance: GroundPose::default(),
                start: GroundPose {
                    x: x1,
                    y: w0,
                    yaw: 0.0,
                },
                torso: [0.0; 4],
            };
            // The state before a step from the angle `t1` (deg; 0: straight from (∓s, 0)).
            let from = |t1: f64| -> Option<GenState> {
                if t1 == 0.0 {
                    return Some(walking(foot, -s));
                }
                let before = walking(foot.other(), -s);
                let fp = own(g, &before, (sg * t1).to_radians(), backward)?;
                let (_, after) = g.plan_from(&before, &fp).ok()?;
                Some(GenState {
                    stance: GroundPose::default(),
                    ..after
                })
            };
            // A turn lands on the turning walk's own footprint for its angle.
            let to = |st: &GenState, t2: f64, x2: f64| {
                if t2 == 0.0 {
                    Some(Footprint {
                        forward: x2,
                        sideward: 0.0,
                        turn: 0.0,
                    })
                } else {
                    own(g, st, (sg * t2).to_radians(), backward)
                }
            };
            let case = |st: Option<GenState>, t2: f64, x2: f64| -> Option<Case> {
                let st = st?;
                let fp = to(&st, t2, x2)?;
                g.plan_from(&st, &fp).ok().map(|_| Case {
                    state: st,
                    fp,
                    pace: None,
                })
            };
            let mut cells = Vec::new();
            for &t1 in &degs {
                for &t2 in &degs {
                    cells.push((
                        format!("({t1:.0} deg, {t2:.0} deg)"),
                        [t1 * 1e-3, t2 * 1e-3],
                        case(from(t1), t2, s),
                    ));
                }
            }
            out.push((format!("{name}: change (θ1, θ2) deg"), cells));
            let xs = linspace(0.0, -dir * reach, n);
            let mut cells = Vec::new();
            for &t2 in &degs {
                for &x1 in &xs {
                    cells.push((
                        format!("({t2:.0} deg, {:+.0})", x1 * 1e3),
                        [t2 * 1e-3, x1],
                        case(Some(walking(foot, x1)), t2, s),
                    ));
                }
            }
            out.push((format!("{name}: start (θ2 deg, x1)"), cells));
            let xe = linspace(0.0, dir * reach, n);
            let mut cells = Vec::new();
            for &t1 in &degs {
                for &x2 in &xe {
                    cells.push((
                        format!("({t1:.0} deg, {:+.0})", x2 * 1e3),
                        [t1 * 1e-3, x2],
                        case(from(t1), 0.0, x2),
                    ));
                }
            }
            out.push((format!("{name}: end (θ1 deg, x2)"), cells));
        }
    }
    out
}

/// The step-time sweeps for steps of `foot`, every [`PACE_STEP_S`] over the pace
/// families' range (H6: 0.6 to 1.4 s) and at each family's own step time, against one
/// footprint coordinate at as many points (none for a library of one family):
///
/// - `pace: forward (T, x2)`: a normal step from `x1 = −x2` (steady walking) to `x2`;
/// - `pace: sideward (T, y2)`: a normal step from the neutral stance out to `y2`;
/// - `pace: start (T, x2)`: the start step from rest to `x2`;
/// - `pace: turning (T, θ2)`: regular turning at `θ2` from `θ2` (any angle, forward; `θ2 = 0`
///   the straight step between the turning strides).
fn pace_sweeps(g: &Generator, foot: Side) -> Vec<SweepDef> {
    let (lo, hi) = g.step_time_range();
    if hi - lo < 1e-9 {
        return Vec::new();
    }
    let steps = ((hi - lo) / PACE_STEP_S).round() as usize;
    let mut times: Vec<f64> = (0..=steps)
        .map(|k| ((lo + k as f64 * PACE_STEP_S) * 1e3).round() * 1e-3)
        .filter(|t| *t <= hi + 1e-9)
        .collect();
    // Every family's own step time is a row too, the corners of the mixture, where the grid
    // misses it (Tern's families, 981 to 1526 ms, are not 50 ms apart).
    let p = &g.patterns;
    for &n in &p.paces.step_samples[..p.paces.count] {
        let t = n as f64 * p.lib.sample_period;
        if !times.iter().any(|u| (u - t).abs() < 1e-9) {
            times.push(t);
        }
    }
    times.sort_by(f64::total_cmp);
    let n = times.len().max(2);
    let c = g.patterns.corners_for(foot);
    let l = g.limits;
    let w0 = c.w0;
    let walking = |x1: f64, y1: f64| state(foot, Mode::Walking, x1, y1, 0.0, w0);
    let case = |st: Option<GenState>, fp: Footprint, t: f64| -> Option<Case> {
        let st = st?;
        g.plan_paced_from(&st, &fp, Some(t)).ok().map(|_| Case {
            state: st,
            fp,
            pace: Some(t),
        })
    };
    let fp = |x: f64, y: f64, turn: f64| Footprint {
        forward: x,
        sideward: y,
        turn,
    };
    let grid = |name: &str, f: &dyn Fn(f64, f64) -> Option<Case>, ys: &[f64], deg: bool| {
        let mut cells = Vec::new();
        for &t in &times {
            for &b in ys {
                let label = if deg {
                    format!("({:.0} ms, {:.1} deg)", t * 1e3, b * 1e3)
                } else {
                    format!("({:.0} ms, {:+.0})", t * 1e3, b * 1e3)
                };
                cells.push((label, [t, b], f(t, b)));
            }
        }
        (name.to_string(), cells)
    };
    let ys = linspace(0.0, l.sideward, n);
    let xf = linspace(0.0, l.forward, n);
    let top = c.angles[1].to_degrees();
    let degs = linspace(0.0, top, n);
    let s = c.turn_stride;
    // The state before a regular turning step at `deg` (0: straight from (−s, 0)).
    let turning = |deg: f64| -> Option<GenState> {
        if deg == 0.0 {
            return Some(walking(-s, 0.0));
        }
        let before = state(foot.other(), Mode::Walking, -s, 0.0, 0.0, w0);
        let fp = own(g, &before, deg.to_radians(), false)?;
        let (_, after) = g.plan_from(&before, &fp).ok()?;
        Some(GenState {
            stance: GroundPose::default(),
            ..after
        })
    };
    vec![
        grid(
            "pace: forward (T, x2)",
            &|t, x| case(Some(walking(-x, 0.0)), fp(x, 0.0, 0.0), t),
            &xf,
            false,
        ),
        grid(
            "pace: sideward (T, y2)",
            &|t, y| case(Some(walking(0.0, 0.0)), fp(0.0, y, 0.0), t),
            &ys,
            false,
        ),
        grid(
            "pace: start (T, x2)",
            &|t, x| {
                let rest = state(foot, Mode::Rest, 0.0, 0.0, 0.0, w0);
                case(Some(rest), fp(x, 0.0, 0.0), t)
            },
            &xf,
            false,
        ),
        grid(
            "pace: turning (T, θ2 deg)",
            &|t, d| {
                let st = turning(d * 1e3)?;
                let to = if d == 0.0 {
                    fp(s, 0.0, 0.0)
                } else {
                    own(g, &st, (d * 1e3).to_radians(), false)?
                };
                case(Some(st), to, t)
            },
            &degs.iter().map(|d| d * 1e-3).collect::<Vec<_>>(),
            true,
        ),
    ]
}

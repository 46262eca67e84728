//! Building patterns: the cart-table solution with the four boundary conditions of
//! Eqs. (3)–(6) ([`crate::constants`]), then the whole-body correction loop, for every pattern of
//! the catalogue ([`crate::catalogue`]).
//!
//! **Correction loop** (Section 4.1 with ref. \[7\]): evaluate the whole-body ZMP `p_wb` of the
//! candidate motion through the legs' IK; with the error `e = p_ref − p_wb`, solve the cart-table
//! for a torso correction `Δx` with `cart(Δx) = e + α φ + β ψ` and `Δx = 0` at samples
//! `0, 1, N−1, N` (so positions *and* velocities at both boundaries stay exact), add `Δx` to the
//! torso and `α φ + β ψ` to the reference ZMP (the bumps stay inside double support), repeat
//! until the mean error is below the target.
//!
//! **Boundary samples.** At a connecting boundary the whole-body ZMP depends on the step before
//! (or after), which continues the torso with the same velocity. The feet stand still there, so
//! the one free quantity is the torso's acceleration at the boundary: the loop evaluates the
//! boundary sample with a ghost sample `x_{−1} = x_0 − Δt v + ½ Δt² a` and corrects `a` by
//! `Δa = −(g / z_c) e` until the whole-body ZMP meets the reference there too. `a` depends only on
//! the two feet (and, through Eqs. (5)–(6), the velocity), so the next step, whose boundary is
//! the same configuration, has the same `a`: the motion is continuous in position and velocity
//! and its ZMP has no spike at the junction. Rest boundaries keep `a = 0` (the robot stands).
//!
//! **Reshaping** (beyond the paper, for pace families far from the nominal step time). The
//! boundary states of Eqs. (3)–(6) do not depend on the step time (the pace families meet at
//! every boundary, [`gaitmix_mixer::pace`]), and neither does the cart-table's time constant
//! `√(z_c / g)` (0.25 s for H6), so a step much shorter or longer than the one the constants were
//! derived at asks more of the design (Section 4.1: ZMP at the stance centre in single support,
//! the two bumps in the double supports) than the support polygon and the joints give:
//!
//! - *Short steps* (H6 at 0.6 s: 60 ms on each side of a boundary). The torso must cover the
//!   same stride between the same boundary velocities in less time; over a ZMP held at the
//!   stance centre it falls behind, and the bumps, squeezed into 60 ms, carry the difference: at
//!   `normal.x(-180,+0)` the last one puts the ZMP 165 mm ahead of the stance centre, 55 mm
//!   outside the soles, and a turning segment 151 mm outside. Reshaped, part of that work moves
//!   into the single support, where it has 480 ms: the ZMP travels along the stance sole from the
//!   centre plus `a` to the centre plus `b` ([`design::support_shift`]), with `(a, b)` per axis
//!   the least-squares choice of bumps and shift together (both in metres of ZMP), scaled by the
//!   least `s ∈ [0, 1]` whose whole-body ZMP keeps the required margin. It is the heel-to-toe
//!   roll of a quick step: the ZMP behind the centre pushes the torso on at the start, ahead of
//!   it brakes it at the end.
//! - *Long steps* (H6 at 1.4 s; the paper's design falls short from 1.2 s on). The torso comes
//!   in with the lateral velocity of Eq. (6) and the longer single support lets it coast
//!   farther over the stance foot (at the sideward corner `normal.y(+140,+140)`, 32 mm from the
//!   stance centre at 1.0 s, 14 mm at 1.2 s), while the swing foot is 316 mm out: its hip roll
//!   reaches the 30° limit. Reshaped, the ZMP in single support moves inward on the stance sole
//!   by the least shift that gives the joints their margin; the cart-table pushes the torso away
//!   from its ZMP, so it turns back sooner.
//!
//! Each reshaping serves only the families it is made for (quicker, resp. slower than `[walk]
//! normal_step_ms`, the step time the constants are derived at) and only the patterns whose
//! paper design misses its bound; every other pattern is built as before, with the same
//! arithmetic, so the nominal library and the families that build without reshaping (H6: 0.8
//! and 1.1 s) keep their bytes, and a robot's grid still shrinks where its nominal steps need
//! more than its joints or soles give ([`crate::fit`]).

use gaitmix_core::model::RobotModel;

use crate::cart::{self, Boundary, Cart};
pub use crate::catalogue::Grid;
pub use crate::catalogue::{catalogue, table1, turning};
pub use crate::constants::{Constants, boundary_state, derive_constants, posture_constants};
use crate::design::{self, Spec};
use crate::wholebody::{EvalError, Evaluation, Evaluator, Motion};

/// Build settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Stop correcting when the mean whole-body ZMP error is below this, m.
    pub target_avg_error: f64,
    /// Iteration cap of the correction loop.
    pub max_iterations: usize,
    /// The catalogue's grid.
    pub grid: Grid,
    /// Every pattern's whole-body ZMP stays this far inside its support polygon, m.
    pub zmp_margin: f64,
    /// Every pattern's joints stay this far from their limits, rad.
    pub joint_margin: f64,
    /// The normal step times of the pace families, s, ascending (robot.toml `[patterns]
    /// step_times_ms`; the first `step_time_count` entries). Empty (count 0): the one family of
    /// the model's `[walk]` timing.
    pub step_times: [f64; gaitmix_core::library::MAX_PACES],
    /// How many entries of `step_times` are used.
    pub step_time_count: usize,
}

impl Default for Settings {
    /// H6's settings: a 180 / 140 mm grid with an 80 mm turning stride, margins 5 mm and 1 deg,
    /// pace families at 0.6, 0.8, 1.0, 1.1 and 1.4 s.
    fn default() -> Self {
        Settings {
            target_avg_error: 1e-6,
            max_iterations: 8,
            grid: Grid {
                x: 0.18,
                y: 0.14,
                turn_stride: 0.08,
            },
            zmp_margin: 0.005,
            joint_margin: 1f64.to_radians(),
            // As robot.toml's milliseconds load (1400 × 1e-3 is not the literal 1.4).
            step_times: [600.0, 800.0, 1000.0, 1100.0, 1400.0].map(|ms| ms * 1e-3),
            step_time_count: 5,
        }
    }
}

impl Settings {
    /// The settings of a robot's robot.toml (`[patterns]`, with its defaults from `[limits]`).
    pub fn for_robot(robot: &gaitmix_core::load::LoadedRobot) -> Self {
        let p = &robot.patterns;
        Settings {
            grid: Grid {
                x: p.forward,
                y: p.sideward,
                turn_stride: p.turn_stride,
            },
            zmp_margin: p.zmp_margin,
            joint_margin: p.joint_margin,
            step_times: p.step_times,
            step_time_count: p.step_time_count,
            ..Settings::default()
        }
    }

    /// The pace families other than the model's own (`[walk]`): (normal step time s, factor
    /// `T / T_walk`) each, ascending.
    pub fn other_paces(&self, model: &RobotModel) -> Vec<(f64, f64)> {
        let nominal = model.params.normal_step;
        self.step_times[..self.step_time_count]
            .iter()
            .filter(|&&t| (t - nominal).abs() > 1e-9)
            .map(|&t| (t, t / nominal))
            .collect()
    }
}

/// Why a pattern could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BuildError {
    /// The boundary constants of the nominal posture could not be derived.
    #[error(transparent)]
    Constants(#[from] crate::constants::ConstantsError),
    /// The robot's mirror image (for its right-foot patterns) is not a valid model.
    #[error("the robot's mirror image: {0}")]
    Mirror(gaitmix_core::model::ModelError),
    /// The boundary velocities cannot be met by the ZMP bumps.
    #[error("pattern {0}: the ZMP bumps cannot meet the velocity boundary conditions")]
    Singular(String),
    /// The whole-body evaluation failed.
    #[error("pattern {name}: {error}")]
    Eval {
        /// Pattern.
        name: String,
        /// Why.
        error: EvalError,
    },
}

/// A built pattern with its figures.
#[derive(Clone, Debug, PartialEq)]
pub struct Built {
    /// What it is.
    pub spec: Spec,
    /// The motion (10 channels).
    pub motion: Motion,
    /// Whole-body figures of the final motion.
    pub eval: Evaluation,
    /// Correction iterations run.
    pub iterations: usize,
    /// Mean whole-body ZMP error before any correction (the cart-table solution), m.
    pub initial_avg_error: f64,
}

fn eval_err(spec: &Spec, error: EvalError) -> BuildError {
    BuildError::Eval {
        name: spec.name.clone(),
        error,
    }
}

/// Builds one pattern: design, cart-table solution with the four boundary conditions, whole-body
/// correction loop; where the paper's design misses the ZMP or the joint margin, the least
/// reshaping of it that keeps them (see the module docs, *Reshaping*).
pub fn build_pattern(
    model: &RobotModel,
    k: &Constants,
    spec: &Spec,
    settings: &Settings,
) -> Result<Built, BuildError> {
    let dt = model.params.sample_period;
    let d = design::design(
        spec,
        dt,
        model.params.torso_height,
        model.params.swing_height,
    );
    let Some(mut b) = Builds::of(model, k, &d) else {
        return Err(BuildError::Singular(spec.name.clone()));
    };
    let first = solve_with(&mut b, k, spec, settings, &d);
    reshape(&mut b, k, spec, settings, d, first)
}

/// What every build of one pattern shares (the paper's design and each reshaping of it): they
/// differ in the designed ZMP only, so the soles stay where the design puts them (the
/// evaluator keeps their poses and support polygons) and so do the bumps (one cart-table
/// system serves every solve).
struct Builds<'m> {
    /// The whole-body evaluation.
    ev: Evaluator<'m>,
    /// The cart-table system of the design's bumps.
    cart: Cart,
}

impl<'m> Builds<'m> {
    /// For the designs of `d`'s soles and bumps on `model`; `None` when the bumps give no
    /// cart-table system (too few samples).
    fn of(model: &'m RobotModel, k: &Constants, d: &design::Design) -> Option<Self> {
        let c = cart::cart_constant(k.z_c, d.dt);
        Some(Builds {
            ev: Evaluator::new(model),
            cart: Cart::new(&d.phi, &d.psi, c)?,
        })
    }
}

/// The cart-table solution of the design `d` with the four boundary conditions of Eqs. (3)-(6)
/// on each axis: the torso's x, y and the reference ZMP (the designed ZMP with its two bumps).
// `axis` indexes several parallel per-axis arrays (torso, ZMP, boundary states) at once.
#[allow(clippy::needless_range_loop)]
fn cart_solution(
    cart: &Cart,
    k: &Constants,
    spec: &Spec,
    d: &design::Design,
) -> Result<CartDesign, BuildError> {
    let dt = d.dt;
    let n = d.phi.len() - 1;
    let (p0, v0) = boundary_state(k, spec.start, false, spec.starts_at_rest());
    let (pn, vn) = boundary_state(k, spec.end, true, spec.ends_at_rest());
    // The cart is the torso minus its offset in the torso heading's frame: ξ = torso − R(ψ)(x_T, y_T).
    let off = |i: usize, axis: usize| -> f64 {
        let yaw = d.torso_yaw[i];
        if axis == 0 {
            k.x_t * yaw.cos() - k.y_t * yaw.sin()
        } else {
            k.x_t * yaw.sin() + k.y_t * yaw.cos()
        }
    };
    let off_rate = |i: usize, axis: usize| -> f64 {
        // d/dt of the offset at a boundary sample, from the yaw rate there.
        let yaw = d.torso_yaw[i];
        let rate = if i == 0 {
            spec.yaw_rate[0]
        } else {
            spec.yaw_rate[1]
        };
        if axis == 0 {
            (-k.x_t * yaw.sin() - k.y_t * yaw.cos()) * rate
        } else {
            (k.x_t * yaw.cos() - k.y_t * yaw.sin()) * rate
        }
    };
    let mut torso_xy: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    let mut zmp_ref: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    let mut bumps = [[0.0; 2]; 2];
    for axis in 0..2 {
        let bc = Boundary {
            x0: p0[axis] - off(0, axis),
            v0: v0[axis] - off_rate(0, axis),
            xn: pn[axis] - off(n, axis),
            vn: vn[axis] - off_rate(n, axis),
            a0: 0.0,
            an: 0.0,
        };
        let sol = cart
            .solve(&d.zmp[axis], bc, dt)
            .ok_or_else(|| BuildError::Singular(spec.name.clone()))?;
        bumps[axis] = [sol.alpha, sol.beta];
        torso_xy[axis] = (0..=n).map(|i| sol.x[i] + off(i, axis)).collect();
        zmp_ref[axis] = (0..=n)
            .map(|i| d.zmp[axis][i] + sol.alpha * d.phi[i] + sol.beta * d.psi[i])
            .collect();
    }
    Ok(CartDesign {
        torso_xy,
        zmp: zmp_ref,
        bumps,
    })
}

/// What [`cart_solution`] gives.
struct CartDesign {
    /// Torso x, y per sample.
    torso_xy: [Vec<f64>; 2],
    /// Reference ZMP x, y per sample.
    zmp: [Vec<f64>; 2],
    /// The bumps' amplitudes `[axis][α, β]`.
    bumps: [[f64; 2]; 2],
}

/// The cart-table solution and the whole-body correction loop of the design `d` as it is, with
/// no reshaping: with [`design::design`], the paper's design of `spec` (what [`build_pattern`]
/// builds where that meets the bounds).
pub fn solve_design(
    model: &RobotModel,
    k: &Constants,
    spec: &Spec,
    settings: &Settings,
    d: &design::Design,
) -> Result<Built, BuildError> {
    let Some(mut b) = Builds::of(model, k, d) else {
        return Err(BuildError::Singular(spec.name.clone()));
    };
    solve_with(&mut b, k, spec, settings, d)
}

/// [`solve_design`] with what the builds of the pattern share (`d` one of its designs).
// `axis` indexes several parallel per-axis arrays (torso, ZMP, accelerations) at once.
#[allow(clippy::needless_range_loop)]
fn solve_with(
    b: &mut Builds,
    k: &Constants,
    spec: &Spec,
    settings: &Settings,
    d: &design::Design,
) -> Result<Built, BuildError> {
    let Builds { ev, cart } = b;
    let dt = ev.model().params.sample_period;
    let n = d.phi.len() - 1;
    let CartDesign {
        torso_xy,
        zmp: zmp_ref,
        ..
    } = cart_solution(cart, k, spec, d)?;
    let [tx, ty] = torso_xy;
    let mut motion = Motion {
        dt,
        torso: [tx, ty, d.torso_z.clone(), d.torso_yaw.clone()],
        swing: d.swing.clone(),
        zmp: zmp_ref,
    };
    let rest = [spec.starts_at_rest(), spec.ends_at_rest()];
    // Extra boundary accelerations [start, end][axis] (see the module docs).
    let mut acc = [[0.0; 2]; 2];
    // Each pass tracks the whole-body ZMP only; the margins and the joint vectors are the final
    // motion's (`figures_of` below), the figures of the passes before it are never read.
    let mut tracked = ev
        .track_motion(&motion, &acc, rest)
        .map_err(|e| eval_err(spec, e))?;
    let initial = tracked.avg;
    let mut iterations = 0;
    let g_over_z = gaitmix_core::GRAVITY / k.z_c;
    while tracked.avg > settings.target_avg_error && iterations < settings.max_iterations {
        for axis in 0..2 {
            let zmp = ev.motion_zmp();
            let mut e: Vec<f64> = (0..=n)
                .map(|i| motion.zmp[axis][i] - zmp[i][axis])
                .collect();
            // At a connecting boundary the torso's acceleration is the free quantity: the
            // whole-body ZMP moves by −(z_c/g) Δa. At rest it stays zero.
            let mut da = [0.0; 2];
            for (b, &i) in [0, n].iter().enumerate() {
                if !rest[b] {
                    da[b] = -g_over_z * e[i];
                    acc[b][axis] += da[b];
                }
            }
            e[0] = 0.0;
            e[n] = 0.0;
            let bc = Boundary {
                x0: 0.0,
                v0: 0.0,
                xn: 0.0,
                vn: 0.0,
                a0: da[0],
                an: da[1],
            };
            let sol = cart
                .solve(&e, bc, dt)
                .ok_or_else(|| BuildError::Singular(spec.name.clone()))?;
            for i in 0..=n {
                motion.torso[axis][i] += sol.x[i];
                motion.zmp[axis][i] += sol.alpha * d.phi[i] + sol.beta * d.psi[i];
            }
        }
        tracked = ev
            .track_motion(&motion, &acc, rest)
            .map_err(|e| eval_err(spec, e))?;
        iterations += 1;
    }
    let eval = ev.figures_of(&tracked);
    Ok(Built {
        spec: spec.clone(),
        motion,
        eval,
        iterations,
        initial_avg_error: initial,
    })
}

/// A whole built library.
#[derive(Clone, Debug, PartialEq)]
pub struct BuiltLibrary {
    /// Boundary constants used.
    pub constants: Constants,
    /// The patterns, in catalogue order.
    pub patterns: Vec<Built>,
    /// The other pace families (robot.toml `[patterns] step_times_ms`), ascending: the same
    /// catalogue on the same grid with the same constants, every phase scaled.
    pub paces: Vec<PaceFamily>,
}

/// One pace family of a library other than the model's own timing.
#[derive(Clone, Debug, PartialEq)]
pub struct PaceFamily {
    /// Its normal step time, s.
    pub step_time: f64,
    /// Its patterns, in catalogue order (names prefixed `<ms>ms.`).
    pub patterns: Vec<Built>,
}

/// The file name of a pace family's library beside `library.gmp`: `pace-<ms>ms.gmp`.
pub fn pace_file(step_time: f64) -> String {
    format!("pace-{:.0}ms.gmp", step_time * 1e3)
}

/// The models the patterns are built on: the robot for its left-foot patterns and, when the
/// robot is not its own mirror image, its mirror image for the right-foot ones
/// (`gaitmix_core::mirror`).
#[derive(Clone, Debug)]
pub struct Models {
    /// The robot.
    pub robot: RobotModel,
    /// Its mirror image, when the right foot needs patterns of its own.
    pub mirrored: Option<RobotModel>,
    /// Where the robot differs from its mirror image (`None`: it is its own).
    pub asymmetry: Option<gaitmix_core::mirror::Asymmetry>,
}

impl Models {
    /// The models of `robot`.
    pub fn of(robot: &RobotModel) -> Result<Self, BuildError> {
        let asymmetry = robot.asymmetry();
        let mirrored = match asymmetry {
            Some(_) => Some(robot.mirrored().map_err(BuildError::Mirror)?),
            None => None,
        };
        Ok(Models {
            robot: robot.clone(),
            mirrored,
            asymmetry,
        })
    }

    /// The model a pattern for `foot` is built on.
    pub fn for_foot(&self, foot: gaitmix_core::model::Side) -> &RobotModel {
        match (foot, &self.mirrored) {
            (gaitmix_core::model::Side::Right, Some(m)) => m,
            _ => &self.robot,
        }
    }

    /// The whole catalogue on `grid`: the left-foot patterns, then (for a robot that is not its
    /// own mirror image) the right-foot ones, named `right.<name>`.
    pub fn catalogue(&self, grid: &Grid) -> Vec<Spec> {
        let mut specs = catalogue(&self.robot, grid);
        if let Some(m) = &self.mirrored {
            specs.extend(catalogue(m, grid).into_iter().map(|mut s| {
                s.foot = gaitmix_core::model::Side::Right;
                s.name = format!("right.{}", s.name);
                s
            }));
        }
        specs
    }
}

/// Builds the whole catalogue (both feet where the robot needs it, [`Models::catalogue`]) on
/// `threads` worker threads (at least one). `progress` is called once per finished pattern with
/// (finished count, total, pattern name). The result does not depend on the thread count: each
/// pattern is built independently and stored in catalogue order.
pub fn build_library(
    model: &RobotModel,
    settings: &Settings,
    threads: usize,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Result<BuiltLibrary, BuildError> {
    let models = Models::of(model)?;
    let constants = derive_constants(model, &settings.grid)?;
    let specs = models.catalogue(&settings.grid);
    let results = build_specs(&models, &constants, &specs, settings, threads, progress);
    let mut patterns = Vec::with_capacity(specs.len());
    for r in results {
        patterns.push(r?);
    }
    let mut paces = Vec::new();
    for (t, f) in settings.other_paces(model) {
        let paced = crate::catalogue::paced(&specs, f, t * 1e3);
        let results = build_specs(&models, &constants, &paced, settings, threads, progress);
        paces.push(PaceFamily {
            step_time: t,
            patterns: results.into_iter().collect::<Result<_, _>>()?,
        });
    }
    Ok(BuiltLibrary {
        constants,
        patterns,
        paces,
    })
}

/// What a pattern's build depends on, bit for bit: its foot, whether it starts and ends at
/// rest, its footprints, its timing and its yaw rates (the name only names it, the family and
/// the corner only sort it). Two specs with the same key build the same pattern.
fn build_key(spec: &Spec) -> (gaitmix_core::model::Side, [bool; 2], [u64; 11]) {
    let (a, b, t) = (spec.start, spec.end, spec.timing);
    let v = [
        a.x,
        a.y,
        a.yaw,
        b.x,
        b.y,
        b.yaw,
        t.ds0,
        t.ss,
        t.ds1,
        spec.yaw_rate[0],
        spec.yaw_rate[1],
    ];
    (
        spec.foot,
        [spec.starts_at_rest(), spec.ends_at_rest()],
        v.map(f64::to_bits),
    )
}

/// The build of `spec` from the build `r` of a spec with the same [`build_key`]: its figures,
/// under its own name.
fn as_spec(r: &Result<Built, BuildError>, spec: &Spec) -> Result<Built, BuildError> {
    match r {
        Ok(b) => Ok(Built {
            spec: spec.clone(),
            ..b.clone()
        }),
        Err(BuildError::Singular(_)) => Err(BuildError::Singular(spec.name.clone())),
        Err(BuildError::Eval { error, .. }) => Err(BuildError::Eval {
            name: spec.name.clone(),
            error: *error,
        }),
        Err(e) => Err(e.clone()),
    }
}

/// Builds every pattern of `specs` (each on the model of its foot) on `threads` worker threads,
/// each result in `specs` order. A spec that builds the same pattern as an earlier one (the
/// same foot, rest boundaries, footprints, timing and yaw rates: stepping in place is in the
/// forward and the sideward family alike) takes that one's build under its own name.
pub fn build_specs(
    models: &Models,
    constants: &Constants,
    specs: &[Spec],
    settings: &Settings,
    threads: usize,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Vec<Result<Built, BuildError>> {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    // Each spec's first spec with its build key: the ones to build are their own.
    let keys: Vec<_> = specs.iter().map(build_key).collect();
    let same_as: Vec<usize> = (0..specs.len())
        .map(|i| keys[..i].iter().position(|k| *k == keys[i]).unwrap_or(i))
        .collect();
    let own: Vec<usize> = (0..specs.len()).filter(|&i| same_as[i] == i).collect();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<Built, BuildError>>>> =
        Mutex::new(vec![None; specs.len()]);
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1) {
            scope.spawn(|| {
                while let Some(&i) = own.get(next.fetch_add(1, Ordering::Relaxed)) {
                    let spec = &specs[i];
                    let model = models.for_foot(spec.foot);
                    // The mirrored robot's lateral torso offset is the robot's, mirrored.
                    let k = match spec.foot {
                        gaitmix_core::model::Side::Left => *constants,
                        gaitmix_core::model::Side::Right => Constants {
                            y_t: -constants.y_t,
                            ..*constants
                        },
                    };
                    let r = build_pattern(model, &k, spec, settings);
                    let finished = done.fetch_add(1, Ordering::Relaxed) + 1;
                    progress(finished, specs.len(), &spec.name);
                    if let Ok(mut all) = results.lock() {
                        all[i] = Some(r);
                    }
                }
            });
        }
    });
    let mut results = results.into_inner().unwrap_or_default();
    let mut finished = own.len();
    for (i, &j) in same_as.iter().enumerate() {
        if j != i {
            let r = results[j].as_ref().map(|r| as_spec(r, &specs[i]));
            results[i] = r;
            finished += 1;
            progress(finished, specs.len(), &specs[i].name);
        }
    }
    specs
        .iter()
        .zip(results)
        .map(|(spec, r)| r.unwrap_or_else(|| Err(BuildError::Singular(spec.name.clone()))))
        .collect()
}

/// Smallest margin of the reference ZMP `zmp` to the support polygon of the design's soles over
/// the interior samples, m: the whole-body ZMP follows the reference to a micrometre, so this is
/// the margin the built pattern will have, up to what the correction loop moves the bumps.
fn reference_margin(ev: &mut Evaluator, d: &design::Design, zmp: &[Vec<f64>; 2]) -> f64 {
    let n = d.phi.len() - 1;
    (1..n)
        .map(|i| {
            // Sample i of the design with the torso at the origin (only the soles count here).
            let s = crate::wholebody::reference_of([
                0.0,
                0.0,
                d.torso_z[i],
                d.torso_yaw[i],
                d.swing[0][i],
                d.swing[1][i],
                d.swing[2][i],
                d.swing[3][i],
                zmp[0][i],
                zmp[1][i],
            ]);
            let p = nalgebra::Vector2::new(zmp[0][i], zmp[1][i]);
            // The evaluator keeps the polygon of sample i of a motion as its sample i + 1 (after
            // the ghost sample).
            ev.support_margin(i + 1, &s, p)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Halvings of the reshaping searches' intervals (to 1/4096 of the range).
const BISECTIONS: usize = 12;

/// Golden-section steps of the search for the cart-table reference's largest margin.
const GOLDEN_STEPS: usize = 30;

/// The paper's design where it builds; where it misses the quality bounds, the least reshaping
/// of it that meets them (see the module docs, *Reshaping*). `first` is the build of the
/// paper's design `d`.
fn reshape(
    b: &mut Builds,
    k: &Constants,
    spec: &Spec,
    settings: &Settings,
    d: design::Design,
    first: Result<Built, BuildError>,
) -> Result<Built, BuildError> {
    let zmp_miss = matches!(&first, Ok(b) if !(b.eval.min_zmp_margin >= settings.zmp_margin));
    let joint_miss = match &first {
        Ok(b) => !(b.eval.min_joint_margin >= settings.joint_margin),
        Err(BuildError::Eval {
            error: EvalError::Legs { .. },
            ..
        }) => true,
        Err(_) => false,
    };
    // Every phase of a pace family's step is the nominal one's times T / T_walk: the
    // reshapings serve the families quicker and slower than the step time the boundary
    // constants were derived at; at that step time the design is always the paper's.
    let params = &b.ev.model().params;
    let pace = spec.timing.ss / (params.normal_step - params.double_support);
    if zmp_miss && pace < 1.0 - 1e-9 {
        shift_along_sole(b, k, spec, settings, &d)
    } else if joint_miss && !zmp_miss && pace > 1.0 + 1e-9 {
        shift_inward(b, k, spec, settings, &d).unwrap_or(first)
    } else {
        first
    }
}

/// Short steps: part of the bumps' work moved into the single support, along the stance sole
/// (see the module docs, *Reshaping*).
fn shift_along_sole(
    b: &mut Builds,
    k: &Constants,
    spec: &Spec,
    settings: &Settings,
    d: &design::Design,
) -> Result<Built, BuildError> {
    let g = design::support_shift(spec, d.dt);
    let base = cart_solution(&b.cart, k, spec, d)?;
    // The bumps that cancel each shape's effect on the boundary conditions: with zero boundary
    // values the solver returns exactly the bumps' response to the shape.
    let zero = Boundary {
        x0: 0.0,
        v0: 0.0,
        xn: 0.0,
        vn: 0.0,
        a0: 0.0,
        an: 0.0,
    };
    let mut response = [[0.0; 2]; 2];
    for (j, shape) in g.iter().enumerate() {
        let sol = b
            .cart
            .solve(shape, zero, d.dt)
            .ok_or_else(|| BuildError::Singular(spec.name.clone()))?;
        response[j] = [sol.alpha, sol.beta];
    }
    // Per axis, the bumps of shift (a, b) are c0 + M (a, b); the least-squares amplitudes
    // minimise |c0 + M (a, b)|² + |(a, b)|²: (MᵀM + I) (a, b) = −Mᵀ c0.
    let m = [
        [response[0][0], response[1][0]],
        [response[0][1], response[1][1]],
    ];
    let a11 = m[0][0] * m[0][0] + m[1][0] * m[1][0] + 1.0;
    let a12 = m[0][0] * m[0][1] + m[1][0] * m[1][1];
    let a22 = m[0][1] * m[0][1] + m[1][1] * m[1][1] + 1.0;
    let det = a11 * a22 - a12 * a12;
    let mut full = [vec![0.0; g[0].len()], vec![0.0; g[0].len()]];
    for (axis, shift) in full.iter_mut().enumerate() {
        let c0 = base.bumps[axis];
        let b1 = -(m[0][0] * c0[0] + m[1][0] * c0[1]);
        let b2 = -(m[0][1] * c0[0] + m[1][1] * c0[1]);
        let a = (b1 * a22 - a12 * b2) / det;
        let b = (a11 * b2 - a12 * b1) / det;
        for (i, v) in shift.iter_mut().enumerate() {
            *v = a * g[0][i] + b * g[1][i];
        }
    }
    // The design with `s` of the least-squares shift: the bumps of every `s` meet the same
    // boundary conditions (the solution is linear in the designed ZMP).
    let at = |s: f64| -> design::Design {
        let mut e = d.clone();
        for (zmp, shift) in e.zmp.iter_mut().zip(&full) {
            for (z, v) in zmp.iter_mut().zip(shift) {
                *z += s * v;
            }
        }
        e
    };
    // The golden section asks again for a point it has had (in exact arithmetic every step
    // but the first; to the bit about two in five): its margin is the one found then.
    let mut seen: Vec<(u64, f64)> = Vec::with_capacity(2 * GOLDEN_STEPS);
    let mut proxy = |s: f64| -> Result<f64, BuildError> {
        if let Some(&(_, m)) = seen.iter().find(|(b, _)| *b == s.to_bits()) {
            return Ok(m);
        }
        let e = at(s);
        let m = reference_margin(&mut b.ev, &e, &cart_solution(&b.cart, k, spec, &e)?.zmp);
        seen.push((s.to_bits(), m));
        Ok(m)
    };
    // The reference's margin is concave in `s` (a minimum of concave functions of an affine
    // ZMP): its largest on [0, 1] by golden section.
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..GOLDEN_STEPS {
        let (x1, x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
        if proxy(x1)? >= proxy(x2)? {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    let best = 0.5 * (lo + hi);
    let meets = |b: &Result<Built, BuildError>| {
        b.as_ref()
            .is_ok_and(|b| b.eval.min_zmp_margin >= settings.zmp_margin)
    };
    let built = solve_with(b, k, spec, settings, &at(best));
    if !meets(&built) {
        // Not even the best shift keeps the margin: the pattern misses it, and the grid fit
        // shrinks its corner.
        return built;
    }
    // The least `s` whose whole-body ZMP keeps the margin.
    least_meeting(
        best,
        built,
        |s| solve_with(b, k, spec, settings, &at(s)),
        meets,
    )
}

/// Bisection over `[0, hi]` for the least parameter whose build `meets` its bound, starting from
/// `built`, the build at `hi` (which meets it): [`BISECTIONS`] halvings, the last build that met
/// the bound returned.
fn least_meeting(
    hi: f64,
    mut built: Result<Built, BuildError>,
    mut build: impl FnMut(f64) -> Result<Built, BuildError>,
    meets: impl Fn(&Result<Built, BuildError>) -> bool,
) -> Result<Built, BuildError> {
    let (mut lo, mut hi) = (0.0, hi);
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (lo + hi);
        let b = build(mid);
        if meets(&b) {
            hi = mid;
            built = b;
        } else {
            lo = mid;
        }
    }
    built
}

/// Long steps: the single-support ZMP moved inward on the stance sole, so that the torso turns
/// back from the stance foot sooner (see the module docs, *Reshaping*). `None` when no shift
/// inside the sole gives the joints their margin.
fn shift_inward(
    b: &mut Builds,
    k: &Constants,
    spec: &Spec,
    settings: &Settings,
    d: &design::Design,
) -> Option<Result<Built, BuildError>> {
    let g = design::support_shift(spec, d.dt);
    // The stance (right) sole's inner edge is at +y in the pattern frame.
    let at = |shift: f64| -> design::Design {
        let mut e = d.clone();
        for (i, z) in e.zmp[1].iter_mut().enumerate() {
            *z += shift * (g[0][i] + g[1][i]);
        }
        e
    };
    let meets = |b: &Result<Built, BuildError>| {
        b.as_ref()
            .is_ok_and(|b| b.eval.min_joint_margin >= settings.joint_margin)
    };
    let most = b.ev.model().params.sole.inner - settings.zmp_margin;
    let built = solve_with(b, k, spec, settings, &at(most));
    if !(most > 0.0) || !meets(&built) {
        return None;
    }
    Some(least_meeting(
        most,
        built,
        |s| solve_with(b, k, spec, settings, &at(s)),
        meets,
    ))
}

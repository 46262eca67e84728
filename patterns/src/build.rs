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

use gaitmix_core::model::RobotModel;

use crate::cart::{self, Boundary};
pub use crate::catalogue::Grid;
pub use crate::catalogue::{catalogue, table1, turning};
pub use crate::constants::{Constants, boundary_state, derive_constants, posture_constants};
use crate::design::{self, Spec};
use crate::wholebody::{EvalError, Evaluation, Motion, evaluate_motion};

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
    /// pace families at 0.8, 1.0 and 1.1 s.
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
            step_times: [0.8, 1.0, 1.1, 0.0, 0.0],
            step_time_count: 3,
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
/// correction loop.
// `axis` indexes several parallel per-axis arrays (torso, ZMP, accelerations) at once.
#[allow(clippy::needless_range_loop)]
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
    let n = d.phi.len() - 1;
    let c = cart::cart_constant(k.z_c, dt);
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
    for axis in 0..2 {
        let bc = Boundary {
            x0: p0[axis] - off(0, axis),
            v0: v0[axis] - off_rate(0, axis),
            xn: pn[axis] - off(n, axis),
            vn: vn[axis] - off_rate(n, axis),
            a0: 0.0,
            an: 0.0,
        };
        let sol = cart::solve(&d.zmp[axis], &d.phi, &d.psi, bc, dt, c)
            .ok_or_else(|| BuildError::Singular(spec.name.clone()))?;
        torso_xy[axis] = (0..=n).map(|i| sol.x[i] + off(i, axis)).collect();
        zmp_ref[axis] = (0..=n)
            .map(|i| d.zmp[axis][i] + sol.alpha * d.phi[i] + sol.beta * d.psi[i])
            .collect();
    }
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
    let mut eval = evaluate_motion(model, &motion, &acc, rest).map_err(|e| eval_err(spec, e))?;
    let initial = eval.avg;
    let mut iterations = 0;
    let g_over_z = gaitmix_core::GRAVITY / k.z_c;
    while eval.avg > settings.target_avg_error && iterations < settings.max_iterations {
        for axis in 0..2 {
            let mut e: Vec<f64> = (0..=n)
                .map(|i| motion.zmp[axis][i] - eval.zmp[i][axis])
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
            let sol = cart::solve(&e, &d.phi, &d.psi, bc, dt, c)
                .ok_or_else(|| BuildError::Singular(spec.name.clone()))?;
            for i in 0..=n {
                motion.torso[axis][i] += sol.x[i];
                motion.zmp[axis][i] += sol.alpha * d.phi[i] + sol.beta * d.psi[i];
            }
        }
        eval = evaluate_motion(model, &motion, &acc, rest).map_err(|e| eval_err(spec, e))?;
        iterations += 1;
    }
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

/// Builds every pattern of `specs` (each on the model of its foot) on `threads` worker threads,
/// each result in `specs` order.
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
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<Built, BuildError>>>> =
        Mutex::new(vec![None; specs.len()]);
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(spec) = specs.get(i) else { break };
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
    let results = results.into_inner().unwrap_or_default();
    specs
        .iter()
        .zip(results)
        .map(|(spec, r)| r.unwrap_or_else(|| Err(BuildError::Singular(spec.name.clone()))))
        .collect()
}

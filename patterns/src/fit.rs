//! Fitting the pattern grid to the robot: a library is built on the corners robot.toml asks for
//! (`[patterns]`, defaults from `[limits]`), and when a corner's patterns cannot be built (a leg
//! cannot reach, a joint would pass its limit) or miss the quality bounds (whole-body ZMP too
//! near the edge of the support polygon, a joint too near its limit, the ZMP not followed), the
//! corners those patterns stand on shrink, step by step, to the largest that builds. The result
//! says what was shrunk and why, so the user can put the fitted corners in robot.toml.
//!
//! A pattern stands on the forward corner `X` when its footprints have a forward offset, on the
//! sideward corner `Y` when they have a sideward one, on the turning stride when it is a turning
//! segment that reaches the regular turning footprint. A pattern that misses its bounds and stands
//! on no corner (stepping in place, or a posture that cannot walk) cannot be helped by the grid:
//! that is an error naming the fixes that can.

use gaitmix_core::library::Family;
use gaitmix_core::model::RobotModel;

use crate::build::{
    BuildError, Built, BuiltLibrary, Constants, Grid, Models, Settings, build_specs,
    derive_constants,
};
use crate::design::Spec;

/// Largest mean whole-body ZMP error a pattern may keep, m (the correction loop's target is 1 µm).
pub const MAX_AVG_ERROR: f64 = 1e-4;
/// Largest whole-body ZMP error at any sample of a pattern, m.
pub const MAX_ERROR: f64 = 1e-3;
/// A corner is shrunk by this share of its requested value per attempt.
pub const STEP: f64 = 0.1;
/// A corner is not shrunk below this share of its requested value.
pub const FLOOR: f64 = 0.3;

/// One of the grid's corners.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GridAxis {
    /// The forward corner `X` (`[patterns] forward_mm`).
    Forward,
    /// The sideward corner `Y` (`[patterns] sideward_mm`).
    Sideward,
    /// The turning stride (`[patterns] turn_stride_mm`).
    TurnStride,
}

impl GridAxis {
    /// Its robot.toml key.
    pub fn key(self) -> &'static str {
        match self {
            GridAxis::Forward => "patterns.forward_mm",
            GridAxis::Sideward => "patterns.sideward_mm",
            GridAxis::TurnStride => "patterns.turn_stride_mm",
        }
    }

    fn get(self, g: &Grid) -> f64 {
        match self {
            GridAxis::Forward => g.x,
            GridAxis::Sideward => g.y,
            GridAxis::TurnStride => g.turn_stride,
        }
    }

    fn set(self, g: &mut Grid, v: f64) {
        match self {
            GridAxis::Forward => g.x = v,
            GridAxis::Sideward => g.y = v,
            GridAxis::TurnStride => g.turn_stride = v,
        }
    }
}

/// Why a built pattern misses the quality bounds.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum QualityMiss {
    /// The whole-body ZMP comes too near the edge of the support polygon.
    #[error(
        "whole-body ZMP {margin_mm:.1} mm inside the support polygon, {required_mm:.1} mm required"
    )]
    ZmpMargin {
        /// The pattern's smallest margin, mm.
        margin_mm: f64,
        /// The required margin, mm.
        required_mm: f64,
    },
    /// A leg joint comes too near its limit.
    #[error("a leg joint {margin_deg:.2} deg from its limit, {required_deg:.2} deg required")]
    JointMargin {
        /// The pattern's smallest margin, degrees.
        margin_deg: f64,
        /// The required margin, degrees.
        required_deg: f64,
    },
    /// The whole-body ZMP does not follow the reference.
    #[error(
        "whole-body ZMP error {avg_mm:.4} mm on average, {max_mm:.4} mm at most (bounds {MAX_AVG_ERROR:e} / {MAX_ERROR:e} m)"
    )]
    ZmpError {
        /// Mean error, mm.
        avg_mm: f64,
        /// Largest error, mm.
        max_mm: f64,
    },
}

/// A built pattern against the bounds of `settings`.
pub fn quality(b: &Built, settings: &Settings) -> Result<(), QualityMiss> {
    let e = &b.eval;
    if !(e.min_zmp_margin >= settings.zmp_margin) {
        return Err(QualityMiss::ZmpMargin {
            margin_mm: e.min_zmp_margin * 1e3,
            required_mm: settings.zmp_margin * 1e3,
        });
    }
    if !(e.min_joint_margin >= settings.joint_margin) {
        return Err(QualityMiss::JointMargin {
            margin_deg: e.min_joint_margin.to_degrees(),
            required_deg: settings.joint_margin.to_degrees(),
        });
    }
    if !(e.avg <= MAX_AVG_ERROR && e.max <= MAX_ERROR) {
        return Err(QualityMiss::ZmpError {
            avg_mm: e.avg * 1e3,
            max_mm: e.max * 1e3,
        });
    }
    Ok(())
}

/// A corner shrunk while fitting, and the pattern that made it shrink.
#[derive(Clone, Debug, PartialEq)]
pub struct Shrink {
    /// Which corner.
    pub axis: GridAxis,
    /// Before, m.
    pub from: f64,
    /// After, m.
    pub to: f64,
    /// The pattern that failed at `from`.
    pub pattern: String,
    /// Why it failed.
    pub reason: String,
}

/// A library built on a fitted grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Fitted {
    /// The library.
    pub library: BuiltLibrary,
    /// The grid robot.toml asked for.
    pub requested: Grid,
    /// The grid it was built on.
    pub grid: Grid,
    /// What was shrunk, in order.
    pub shrinks: Vec<Shrink>,
    /// Patterns that miss the quality bounds in the library (only with `allow_misses`).
    pub misses: Vec<(String, QualityMiss)>,
    /// Attempts (catalogue builds) it took.
    pub attempts: usize,
}

/// Why no library could be fitted.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Something the grid does not decide failed (the nominal posture, the constants).
    #[error(transparent)]
    Build(#[from] BuildError),
    /// A corner shrank to its floor and its patterns still fail.
    #[error(
        "{pattern} still fails with {key} shrunk to {at_mm:.0} mm ({floor:.0} % of the {requested_mm:.0} mm asked for): {reason}"
    )]
    Floor {
        /// The corner's robot.toml key.
        key: &'static str,
        /// Its value at the last attempt, mm.
        at_mm: f64,
        /// The value asked for, mm.
        requested_mm: f64,
        /// The floor, percent.
        floor: f64,
        /// The failing pattern.
        pattern: String,
        /// Why.
        reason: String,
    },
    /// A pattern that stands on no corner fails: the grid cannot help.
    #[error("{pattern} fails and no corner of the grid can help: {reason}; fixes: {fix}")]
    NotTheGrid {
        /// The failing pattern.
        pattern: String,
        /// Why.
        reason: String,
        /// What the robot's configuration can change.
        fix: &'static str,
    },
}

/// The corner a failing pattern shrinks: the one it stands on; for a turning segment at a
/// start or end corner the sideward one first (a foot far out is what turning adds to), then
/// the forward one, and the turning stride for the segments at the origin corner and regular
/// turning.
fn axis(spec: &Spec) -> Option<GridAxis> {
    let [a, b] = spec.corner;
    match spec.family {
        Family::Sagittal if a != 0.0 || b != 0.0 => Some(GridAxis::Forward),
        Family::Lateral if a != 0.0 || b != 0.0 => Some(GridAxis::Sideward),
        Family::Turn(_) if b != 0.0 => Some(GridAxis::Sideward),
        Family::Turn(_) if a != 0.0 => Some(GridAxis::Forward),
        Family::Turn(_) => Some(GridAxis::TurnStride),
        _ => None,
    }
}

fn fix_for(reason: &str) -> &'static str {
    if reason.contains("ZMP") && reason.contains("inside") {
        "widen [sole] in robot.toml if the feet allow, lower [patterns] zmp_margin_mm, or lengthen walk.double_support_ms (the ZMP moves between the soles more slowly)"
    } else if reason.contains("joint") || reason.contains("leg") {
        "change [posture] (torso_height_mm lower bends the knees more, stance_width_mm), or lower [patterns] joint_margin_deg"
    } else {
        "lengthen the step times in [walk], or lower [posture] torso_height_mm"
    }
}

/// [`build_specs`] of `specs`, the patterns no corner can help ([`axis`] `None`: stepping in
/// place, the start and stop at rest) first: when one of them fails, or misses the quality
/// bounds and misses are not allowed, the grid cannot help and the others are not built (`None`
/// in the result). The fit's answer is the same as from building them all, only sooner: it
/// stops at the first such failure in catalogue order either way.
#[allow(clippy::too_many_arguments)]
fn build_in_two_rounds(
    models: &Models,
    constants: &Constants,
    specs: &[Spec],
    settings: &Settings,
    threads: usize,
    allow_misses: bool,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Vec<Option<Result<Built, BuildError>>> {
    let n = specs.len();
    let (first, then): (Vec<usize>, Vec<usize>) = (0..n).partition(|&i| axis(&specs[i]).is_none());
    let mut results: Vec<Option<Result<Built, BuildError>>> = (0..n).map(|_| None).collect();
    let mut done = 0;
    for round in [first, then] {
        let some: Vec<Spec> = round.iter().map(|&i| specs[i].clone()).collect();
        let built = build_specs(
            models,
            constants,
            &some,
            settings,
            threads,
            &|d, _, name| progress(done + d, n, name),
        );
        done += some.len();
        let mut hopeless = false;
        for (&i, r) in round.iter().zip(built) {
            hopeless |= axis(&specs[i]).is_none()
                && !matches!(&r, Ok(b) if allow_misses || quality(b, settings).is_ok());
            results[i] = Some(r);
        }
        if hopeless {
            break;
        }
    }
    results
}

/// Rounds a corner down to whole millimetres.
fn mm_floor(v: f64) -> f64 {
    (v * 1e3).floor() * 1e-3
}

/// Builds the library on the grid of `settings`, shrinking corners whose patterns fail or miss
/// the bounds (see the module docs). With `allow_misses`, patterns that miss the quality bounds
/// (but build) are kept and reported instead of shrinking for them. `progress` is called once
/// per finished pattern, with the attempt number.
pub fn build_fitted(
    model: &RobotModel,
    settings: &Settings,
    threads: usize,
    allow_misses: bool,
    progress: &(dyn Fn(usize, usize, usize, &str) + Sync),
) -> Result<Fitted, FitError> {
    let models = Models::of(model)?;
    let requested = settings.grid;
    let mut grid = requested;
    let mut shrinks = Vec::new();
    let mut attempt = 0;
    loop {
        attempt += 1;
        let s = Settings { grid, ..*settings };
        let constants = derive_constants(model, &grid).map_err(BuildError::from)?;
        // Every pace family on the same grid with the same constants (the mixer mixes them at
        // equal phase): the nominal catalogue first, then each other pace's, in one build.
        let nominal = models.catalogue(&grid);
        let per_pace = nominal.len();
        let paces = s.other_paces(model);
        let mut specs = nominal.clone();
        for &(t, f) in &paces {
            specs.extend(crate::catalogue::paced(&nominal, f, t * 1e3));
        }
        let results = build_in_two_rounds(
            &models,
            &constants,
            &specs,
            &s,
            threads,
            allow_misses,
            &|d, n, name| progress(attempt, d, n, name),
        );
        // The first failure of each corner, in catalogue order; failures no corner can help.
        let mut failed: Vec<(GridAxis, String, String)> = Vec::new();
        let mut misses = Vec::new();
        let mut patterns = Vec::with_capacity(specs.len());
        for (spec, r) in specs.iter().zip(results) {
            // Not built: a pattern no corner can help failed in the first round, and the loop
            // stops at it below.
            let Some(r) = r else { continue };
            let reason = match r {
                Ok(b) => match quality(&b, settings) {
                    Ok(()) => {
                        patterns.push(b);
                        continue;
                    }
                    Err(m) if allow_misses => {
                        misses.push((spec.name.clone(), m));
                        patterns.push(b);
                        continue;
                    }
                    Err(m) => m.to_string(),
                },
                Err(BuildError::Eval { error, .. }) => error.to_string(),
                Err(e) => e.to_string(),
            };
            let Some(on) = axis(spec) else {
                return Err(FitError::NotTheGrid {
                    pattern: spec.name.clone(),
                    fix: fix_for(&reason),
                    reason,
                });
            };
            // A turning segment stands on every corner: when a plain family shrinks a corner
            // already, the segment waits for the next attempt.
            let basic_shrinks = failed
                .iter()
                .any(|(_, p, _)| !p.trim_start_matches("right.").starts_with("turn"));
            let turning = matches!(spec.family, Family::Turn(_));
            let known = failed.iter().any(|(a, _, _)| *a == on);
            let waits = turning && basic_shrinks;
            if !(known || waits) {
                failed.push((on, spec.name.clone(), reason));
            }
        }
        if failed.is_empty() {
            let rest = patterns.split_off(per_pace.min(patterns.len()));
            let mut it = rest.into_iter();
            let paces = paces
                .iter()
                .map(|&(step_time, _)| crate::build::PaceFamily {
                    step_time,
                    patterns: it.by_ref().take(per_pace).collect(),
                })
                .collect();
            return Ok(Fitted {
                library: BuiltLibrary {
                    constants,
                    patterns,
                    paces,
                },
                requested,
                grid,
                shrinks,
                misses,
                attempts: attempt,
            });
        }
        for (axis, pattern, reason) in failed {
            let from = axis.get(&grid);
            let to = mm_floor(from - STEP * axis.get(&requested));
            if to < FLOOR * axis.get(&requested) {
                return Err(FitError::Floor {
                    key: axis.key(),
                    at_mm: from * 1e3,
                    requested_mm: axis.get(&requested) * 1e3,
                    floor: FLOOR * 100.0,
                    pattern,
                    reason,
                });
            }
            axis.set(&mut grid, to);
            shrinks.push(Shrink {
                axis,
                from,
                to,
                pattern,
                reason,
            });
        }
        // Regular turning is mixed inside the forward corner (the mixer refuses a library
        // whose turning stride reaches it): a forward corner shrunk below the stride takes the
        // stride with it.
        if grid.turn_stride >= grid.x {
            let (from, to) = (grid.turn_stride, mm_floor(0.95 * grid.x));
            grid.turn_stride = to;
            shrinks.push(Shrink {
                axis: GridAxis::TurnStride,
                from,
                to,
                pattern: "regular turning".into(),
                reason: format!(
                    "the turning stride must stay inside the forward corner, now {:.0} mm",
                    grid.x * 1e3
                ),
            });
        }
    }
}

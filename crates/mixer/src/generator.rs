//! The walking pattern generator (Sections 5 and 6.3): from the next footprint to the next mixed
//! step, connected to the current one by construction (Eqs. (3)–(6)), with a stopping step
//! always ready.
//!
//! State machine: `Rest` → (start step) → `Walking` ⇄ (normal steps) … A turn command while
//! walking gives a start-of-turning step and `Turning`; a turn the same way again gives a turning
//! step from the last angle to the new one (regular turning when they are equal); a turn the
//! other way, or in the other walking direction, gives one step that ends the one turning walk
//! and starts the other (their segments superposed through the feet side by side); a straight
//! footprint gives an end-of-turning step back to `Walking`. A stop step leads to `Rest`. A turn
//! commanded at rest starts with a straight start step (the start patterns have their own
//! timing); turning begins on the next step. Any angle up to the library's largest is mixed from
//! the library's turning segments and the straight patterns ([`crate::turn`]).
//!
//! **Every footprint as commanded.** A turning segment lands on the turning walk's own
//! footprint for its angle (Section 6.2). A turning step commanded anywhere else inside the
//! limits, or started from anywhere else, adds the straight walk's difference between the
//! commanded step and the one the segment stands for: the x-z mixture of Eq. (11) and the y-z
//! mixture of Eq. (9) at the commanded corners minus those at the segment's, weights summing to
//! zero (the superposition of Section 5.2 applied to the turning segments). The step then starts
//! exactly where the walk is and lands exactly on the command, with the segments' turn; its
//! boundaries keep Eqs. (3)–(6) to the second order, and the next step's
//! [`Correction`] fades out the rest. The walking direction of a turning step is its stride's,
//! so a forward turn after a backward step, a reversal while turning and a turn the other way
//! are single steps like any other. A step that, seen as a straight one, is a reversal beyond
//! the triangle the patterns cover (`|x₁| + |x₂| ≤ X`, [`StepError::Reversal`]) is refused.
//!
//! Every function here is allocation-free and panic-free; a rejected footprint leaves the state
//! untouched ([`Generator::plan`] is pure, [`Generator::next_step`] commits only on success).

use gaitmix_core::model::{RobotParams, Side};

use gaitmix_core::pose::GroundPose;

use crate::footprint::{Axis, Footprint, StepError};
use crate::mix::{self, Corners, Edge, Mix, Patterns};
use crate::pace::Cadence;
use crate::step::{Correction, Step, StepKind};
use crate::turn::{self, Segments};

/// What the robot is doing between steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    /// Standing, feet side by side.
    Rest,
    /// Walking straight (any forward/sideward footprint).
    Walking,
    /// Inside a turning walk.
    Turning {
        /// The turning angle of the last step, rad, in `(0, θ₂]` (θ₂ the library's largest).
        angle: f64,
        /// Backward turning walk.
        backward: bool,
        /// Turning to the left (counter-clockwise).
        left: bool,
    },
}

/// The generator's state between steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GenState {
    /// Mode.
    pub mode: Mode,
    /// The foot that swings next.
    pub swing: Side,
    /// World pose of the next stance sole.
    pub stance: GroundPose,
    /// Start of the next swing relative to the stance sole, left-step frame (y outward).
    pub start: GroundPose,
    /// The torso where the last step ended, in the next step's left-step frame: x, y (m) and
    /// their rates (m/s). Set only after a step that ends off the library's corners: a turning
    /// angle between the library's, or a turning step displaced onto its commanded footprint
    /// (the next step's [`crate::step::Correction`] needs it); zero otherwise.
    pub torso: [f64; 4],
}

/// Step limits, m and rad, capped to what the library's grid covers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Forward, between the soles.
    pub forward: f64,
    /// Backward, between the soles.
    pub backward: f64,
    /// Sideward from neutral.
    pub sideward: f64,
    /// How far inside the neutral width a turning footprint may land, m (≥ 0): the turning
    /// walk's own regular footprints of the inner foot stand up to this far inside it.
    pub turn_inside: f64,
    /// How far a turning footprint may land forward, between the soles (robot.toml's turning
    /// reach, at most `forward`). The turning walk's own footprints are taken wherever they
    /// land ([`Generator::plan_from`]).
    pub turn_forward: f64,
    /// How far a turning footprint may land backward (at most `backward`).
    pub turn_backward: f64,
    /// How far a turning footprint may land sideward from neutral (at most `sideward`).
    pub turn_sideward: f64,
}

impl Limits {
    /// The reach of a step, m: forward, backward, sideward; a turning step's own when
    /// `turning`.
    pub fn reach(&self, turning: bool) -> [f64; 3] {
        if turning {
            [self.turn_forward, self.turn_backward, self.turn_sideward]
        } else {
            [self.forward, self.backward, self.sideward]
        }
    }
}

/// How a footprint was clamped to the limits.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Clamp {
    /// Forward offset before clamping, m (`None`: untouched).
    pub forward_from: Option<f64>,
    /// Sideward offset before clamping, m.
    pub sideward_from: Option<f64>,
    /// Turn before clamping (into ± the library's largest angle), rad.
    pub turn_from: Option<f64>,
}

impl Clamp {
    /// True when nothing was changed.
    pub fn is_none(&self) -> bool {
        self.forward_from.is_none() && self.sideward_from.is_none() && self.turn_from.is_none()
    }
}

/// The stopping steps that would follow the last planned step (one while walking, two while
/// turning: end of turning, then stop; none at rest).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stopping {
    /// The steps, in order.
    pub steps: [Option<Step>; 2],
    /// The state once the first step is played.
    pub after_first: GenState,
    /// The state once they are played.
    pub after: GenState,
}

/// The walking pattern generator.
#[derive(Clone, Debug)]
pub struct Generator<'a> {
    /// The indexed pattern library.
    pub patterns: Patterns<'a>,
    /// Step limits.
    pub limits: Limits,
    /// How the step planner chooses the step time of a step for an input vector
    /// ([`crate::planner::plan_pace`]); [`Cadence::Fixed`] by default.
    pub cadence: Cadence,
    state: GenState,
}

const TURN_TOL: f64 = 1e-6;

/// A turning mixture's start and end within this of the walk's start and the commanded
/// footprint (m) need no displacement: the step is the segments' own.
const SAME_POSE: f64 = 1e-9;

/// The swing sole at the start and at the end of mixture `m`, relative to the stance sole
/// (left-step frame): the mixture of its patterns' boundary footprints (the mixed motion is
/// linear in the weights). Weights summing to zero give the change they make.
pub fn ends(p: &Patterns, m: &Mix) -> (GroundPose, GroundPose) {
    let (mut a, mut b) = (GroundPose::default(), GroundPose::default());
    let n = m.n.min(mix::MIX_TERMS);
    for (&i, &w) in m.idx[..n].iter().zip(&m.w[..n]) {
        if let Some(e) = p.edges(i) {
            let [s, t] = &e.ends;
            a.x += w * s.x;
            a.y += w * s.y;
            a.yaw += w * s.yaw;
            b.x += w * t.x;
            b.y += w * t.y;
            b.yaw += w * t.yaw;
        }
    }
    (a, b)
}

/// What moves a step standing for the straight step `eq = [x₁, y₁, x₂, y₂]` (m, `y` outward
/// from the neutral width) so that it starts `delta[0..2]` and ends `delta[2..4]` further: the
/// straight walk's x-z mixture (Eq. (11)) and y-z mixture (Eq. (9)) at the moved corners minus
/// those at `eq`, weights summing to zero (the superposition of Section 5.2). `None` when the
/// moved step leaves the domain of Eq. (11) (a reversal beyond `|x₁| + |x₂| ≤ X`): the
/// commanded step, seen as a straight one, is a reversal the patterns do not cover.
fn displacement(c: &Corners, eq: [f64; 4], delta: [f64; 4]) -> Option<Mix> {
    let (mut m, mut t) = (Mix::empty(), Mix::empty());
    if !mix::normal_x_into(&mut m, c, eq[0] + delta[0], eq[2] + delta[2]) {
        return None;
    }
    // The straight step at `eq`; where it is a reversal beyond the triangle (a turning step
    // mixed from the end of one turning walk and the start of another), the sum of its two
    // halves through the feet side by side, as the turning mixture itself is made.
    if !mix::normal_x_into(&mut t, c, eq[0], eq[2]) {
        let mut u = Mix::empty();
        if !(mix::normal_x_into(&mut t, c, eq[0], 0.0) && mix::normal_x_into(&mut u, c, 0.0, eq[2]))
        {
            return None;
        }
        t.add(&u, 1.0).ok()?;
        t.add_term(c.normal_x[0], -1.0).ok()?;
    }
    m.add(&t, -1.0).ok()?;
    let (y1, y2) = (eq[1] + delta[1], eq[3] + delta[3]);
    mix::bilinear_into(&mut t, c.normal_y, y1 / c.y, y2 / c.y);
    m.add(&t, 1.0).ok()?;
    mix::bilinear_into(&mut t, c.normal_y, eq[1] / c.y, eq[3] / c.y);
    m.add(&t, -1.0).ok()?;
    Some(m)
}

/// The swing sole's start `start` (relative to the stance sole, left-step frame) seen without
/// the turn it starts from: where it would start had the walk not turned, `(x, y)` in m (`x`
/// is minus the previous stride, `y` the neutral width plus the previous sideward offset).
/// A straight start is its own.
pub fn unturned_start(start: &GroundPose) -> (f64, f64) {
    let (sn, cs) = (libm::sin(start.yaw), libm::cos(start.yaw));
    (cs * start.x + sn * start.y, cs * start.y - sn * start.x)
}

/// Whether a step from `s` needs a [`Correction`]: the step before it ended off the library's
/// corners (a turning angle between the library's, or a displaced footprint), so its torso
/// need not be where the next mixture starts.
fn needs_correction(s: &GenState) -> bool {
    s.torso != [0.0; 4]
}

/// A step from `s` with mixtures `x_mix` and `y_mix`, everything else still to fill
/// ([`Generator::fill`]).
fn blank_step(s: &GenState, x_mix: Mix, y_mix: Mix) -> Step {
    Step {
        kind: StepKind::Normal,
        swing: s.swing,
        stance: s.stance,
        stance_sc: [0.0; 2],
        x_mix,
        y_mix,
        base: None,
        samples: 0,
        start: s.start,
        end: GroundPose::default(),
        footprint: Footprint::default(),
        correction: None,
        pace: None,
    }
}

/// The inverse of a relative footprint mirrored into the other foot's left-step frame: where the
/// next swing foot starts, given where this one landed.
pub fn next_start(end: GroundPose) -> GroundPose {
    let (s, c) = (libm::sin(end.yaw), libm::cos(end.yaw));
    let ix = -(c * end.x + s * end.y);
    let iy = -(-s * end.x + c * end.y);
    GroundPose {
        x: ix,
        y: -iy,
        yaw: end.yaw,
    }
}

impl<'a> Generator<'a> {
    /// A generator at rest with the midpoint of the feet at `at`, `first` foot to swing first.
    pub fn new(
        mut patterns: Patterns<'a>,
        params: &RobotParams,
        first: Side,
        at: GroundPose,
    ) -> Self {
        patterns.make_quads(turn::quads);
        let c = patterns.corners;
        // The innermost regular turning footprint of the library (either foot's patterns).
        let mut inside = 0.0f64;
        for corners in [Some(&c), patterns.right.as_ref()].into_iter().flatten() {
            for set in corners.turn.iter().flatten().flatten() {
                if let Some(p) = patterns.info(set.regular) {
                    inside = inside.max(corners.w0 - p.end.y);
                }
            }
        }
        let (forward, backward, sideward) = (
            params.forward_limit.min(c.x),
            params.backward_limit.min(c.x),
            params.sideward_limit.min(c.y),
        );
        let limits = Limits {
            forward,
            backward,
            sideward,
            turn_inside: inside,
            turn_forward: params.turn_forward_limit.min(forward),
            turn_backward: params.turn_forward_limit.min(backward),
            turn_sideward: params.turn_sideward_limit.min(sideward),
        };
        let half = match first {
            Side::Left => -c.w0 / 2.0,
            Side::Right => c.w0 / 2.0,
        };
        let stance = at.compose(0.0, half, 0.0);
        let state = GenState {
            mode: Mode::Rest,
            swing: first,
            stance,
            start: GroundPose {
                x: 0.0,
                y: c.w0,
                yaw: 0.0,
            },
            torso: [0.0; 4],
        };
        Generator {
            patterns,
            limits,
            cadence: Cadence::Fixed,
            state,
        }
    }

    /// The current state.
    pub fn state(&self) -> &GenState {
        &self.state
    }

    /// Replaces the state: only the walker does, when the sequence manager has played a
    /// stopping step on its own (the generator then continues from after it).
    pub(crate) fn set_state(&mut self, s: GenState) {
        self.state = s;
    }

    /// The magnitude of a turn, rad: `None` for a straight step, a library angle when within
    /// `1e-6` rad of one (snapped to it), any angle up to the largest.
    fn turn_angle(&self, turn: f64) -> Result<Option<f64>, StepError> {
        let t = turn.abs();
        if t < TURN_TOL {
            return Ok(None);
        }
        let a = &self.patterns.corners.angles;
        if let Some(k) = (0..2).find(|&k| (t - a[k]).abs() < TURN_TOL) {
            return Ok(Some(a[k]));
        }
        if t < a[1] {
            Ok(Some(t))
        } else {
            Err(StepError::UnsupportedTurn {
                requested_deg: turn.to_degrees(),
                limit_deg: a[1].to_degrees(),
            })
        }
    }

    /// Checks a footprint against the limits.
    pub fn validate(&self, fp: &Footprint) -> Result<(), StepError> {
        if !(fp.forward.is_finite() && fp.sideward.is_finite() && fp.turn.is_finite()) {
            return Err(StepError::NotFinite);
        }
        let l = &self.limits;
        let turning = fp.turn.abs() >= TURN_TOL;
        let [forward, backward, sideward] = l.reach(turning);
        // A turning step beyond its own reach but inside the straight limits is named as such.
        let (ax_f, ax_s) = match turning {
            true => (Axis::TurningForward, Axis::TurningSideward),
            false => (Axis::Forward, Axis::Sideward),
        };
        let axis_of = |v: f64, straight: f64, turning_axis: Axis, plain: Axis| {
            if v.abs() <= straight + 1e-12 {
                turning_axis
            } else {
                plain
            }
        };
        if fp.forward > forward + 1e-12 {
            return Err(StepError::OutOfReach {
                axis: axis_of(fp.forward, l.forward, ax_f, Axis::Forward),
                requested_mm: fp.forward * 1e3,
                limit_mm: forward * 1e3,
            });
        }
        if fp.forward < -backward - 1e-12 {
            return Err(StepError::OutOfReach {
                axis: axis_of(fp.forward, l.backward, ax_f, Axis::Forward),
                requested_mm: fp.forward * 1e3,
                limit_mm: -backward * 1e3,
            });
        }
        let inside = if turning { l.turn_inside + 1e-12 } else { 0.0 };
        if fp.sideward < -inside {
            return Err(StepError::CrossingFeet {
                requested_mm: fp.sideward * 1e3,
            });
        }
        if fp.sideward > sideward + 1e-12 {
            return Err(StepError::OutOfReach {
                axis: axis_of(fp.sideward, l.sideward, ax_s, Axis::Sideward),
                requested_mm: fp.sideward * 1e3,
                limit_mm: sideward * 1e3,
            });
        }
        self.turn_angle(fp.turn).map(|_| ())
    }

    /// Clamps a footprint into the limits (NaN becomes 0), the turn into ± the library's
    /// largest angle, and reports what changed. The turning walk's own footprint from the
    /// current state stays as it is: [`plan_from`](Self::plan_from) takes it wherever it lands.
    pub fn clamp(&self, fp: &Footprint) -> (Footprint, Clamp) {
        if self.is_turning_walks_own(&self.state, fp) {
            return (*fp, Clamp::default());
        }
        let l = &self.limits;
        let mut out = *fp;
        let mut c = Clamp::default();
        let fin = |v: f64| if v.is_finite() { v } else { 0.0 };
        let a1 = self.patterns.corners.angles[1];
        let t = fin(fp.turn).clamp(-a1, a1);
        if (t - fp.turn).abs() >= TURN_TOL || !fp.turn.is_finite() {
            c.turn_from = Some(fp.turn);
            out.turn = t;
        }
        let turning = t.abs() >= TURN_TOL;
        let [forward, backward, sideward] = l.reach(turning);
        let f = fin(fp.forward).clamp(-backward, forward);
        if f != fp.forward {
            c.forward_from = Some(fp.forward);
            out.forward = f;
        }
        let inside = if turning { l.turn_inside } else { 0.0 };
        let s = fin(fp.sideward).clamp(-inside, sideward);
        if s != fp.sideward {
            c.sideward_from = Some(fp.sideward);
            out.sideward = s;
        }
        (out, c)
    }

    /// The normal step time of the nominal library (robot.toml `[walk] normal_step_ms`), s.
    pub fn nominal_step_time(&self) -> f64 {
        let p = &self.patterns;
        p.paces.step_samples[p.paces.nominal] as f64 * p.lib.sample_period
    }

    /// The normal step times the pace families cover, s: `(shortest, longest)`.
    pub fn step_time_range(&self) -> (f64, f64) {
        let (lo, hi) = self.patterns.paces.range();
        let dt = self.patterns.lib.sample_period;
        (lo as f64 * dt, hi as f64 * dt)
    }

    /// Checks a commanded normal step time, s, against the pace families' range.
    pub fn validate_pace(&self, step_time: f64) -> Result<(), StepError> {
        let (lo, hi) = self.step_time_range();
        let tol = 1e-9;
        if step_time.is_finite() && step_time >= lo - tol && step_time <= hi + tol {
            Ok(())
        } else {
            Err(StepError::UnsupportedPace {
                requested_ms: step_time * 1e3,
                min_ms: lo * 1e3,
                max_ms: hi * 1e3,
            })
        }
    }

    /// Sets a step's duration for the normal step time `step_time` (s): the two neighbouring
    /// pace families and the weight that gives the step's group a whole number of samples whose
    /// mixture of the families' durations is exact ([`crate::pace`]). At the nominal library's
    /// own step time the step stays as it is.
    fn apply_pace(&self, step: &mut Step, step_time: f64) -> Result<(), StepError> {
        self.validate_pace(step_time)?;
        let p = &self.patterns;
        let dt = p.lib.sample_period;
        let (lo, hi, a0) = p.paces.bracket(step_time / dt);
        let n_lo = p.family_samples(lo, &step.x_mix).saturating_sub(1);
        let n_hi = p.family_samples(hi, &step.x_mix).saturating_sub(1);
        let (lo, hi, a, n) = if lo == hi || n_lo == n_hi {
            (lo, lo, 0.0, n_lo)
        } else {
            // The step's whole number of samples, and the weight whose mixture of the two
            // durations is exactly it (so the boundary velocities stay those of Eqs. (5)-(6)).
            let n = libm::round((1.0 - a0) * n_lo as f64 + a0 * n_hi as f64) as usize;
            let a = (n as f64 - n_lo as f64) / (n_hi as f64 - n_lo as f64);
            if n == n_lo {
                (lo, lo, 0.0, n)
            } else if n == n_hi {
                (hi, hi, 0.0, n)
            } else {
                (lo, hi, a, n)
            }
        };
        if lo == p.paces.nominal && a == 0.0 {
            return Ok(());
        }
        step.samples = n + 1;
        step.pace = Some(crate::pace::PaceMix {
            lo: lo as u8,
            hi: hi as u8,
            a,
            zmp_k: p.lib.constants.z_c / (gaitmix_core::GRAVITY * dt * dt),
        });
        Ok(())
    }

    /// The step the generator would make for `fp` from state `s`, and the state after it.
    pub fn plan_from(&self, s: &GenState, fp: &Footprint) -> Result<(Step, GenState), StepError> {
        self.plan_paced_from(s, fp, None)
    }

    /// [`plan_from`](Self::plan_from) at normal step time `step_time` (s; `None`: the nominal
    /// library's), mixed between the pace families ([`crate::pace`]); a start or stop step
    /// keeps its group's share of it (robot.toml `[walk]`). A step time outside the families'
    /// range, or NaN, is [`StepError::UnsupportedPace`].
    pub fn plan_paced_from(
        &self,
        s: &GenState,
        fp: &Footprint,
        step_time: Option<f64>,
    ) -> Result<(Step, GenState), StepError> {
        // The step is made in place: its two mixtures are most of its size, and when each
        // stage of a plan returned its mixture by value, half of a straight step's time under
        // `perf` was copying them.
        let mut step = blank_step(s, Mix::empty(), Mix::empty());
        let next = self.plan_into(s, fp, step_time, &mut step)?;
        Ok((step, next))
    }

    /// [`plan_paced_from`](Self::plan_paced_from) into `step`, returning the state after it.
    /// On an error `step` holds no step to play.
    fn plan_into(
        &self,
        s: &GenState,
        fp: &Footprint,
        step_time: Option<f64>,
        step: &mut Step,
    ) -> Result<GenState, StepError> {
        if let Some(t) = step_time {
            self.validate_pace(t)?;
        }
        // The turning walk's own footprint from `s` (Section 6.2 as built and checked) is
        // taken wherever it lands: the outer foot of a large turn may step beyond the straight
        // limits or the turning reach. Any other footprint is held to the limits.
        if !self.is_turning_walks_own(s, fp) {
            self.validate(fp)?;
        }
        let c = self.patterns.corners_for(s.swing);
        let (x1, y1) = (s.start.x, s.start.y - c.w0);
        let turn = self.turn_angle(fp.turn)?;
        let straight_end = GroundPose {
            x: fp.forward,
            y: c.w0 + fp.sideward,
            yaw: 0.0,
        };
        let refused = StepError::UnsupportedTurn {
            requested_deg: fp.turn.to_degrees(),
            limit_deg: c.angles[1].to_degrees(),
        };
        let (fwd, side) = (fp.forward, fp.sideward);
        let left = fp.turn > 0.0;
        // The turning walk's direction: the commanded stride's; a zero stride keeps the walk's.
        let backward_of = |was: bool| {
            if fwd < 0.0 {
                true
            } else if fwd > 0.0 {
                false
            } else {
                was
            }
        };
        let reversal = StepError::Reversal {
            start_mm: x1 * 1e3,
            end_mm: fwd * 1e3,
            limit_mm: c.x * 1e3,
        };
        let (xm, ym) = (&mut step.x_mix, &mut step.y_mix);
        let (kind, end, mode, turning) = match (s.mode, turn) {
            (Mode::Rest, _) => {
                // A turn commanded at rest starts with a straight start step (the start
                // patterns' timing is not the turning segments'); turning begins on the next
                // step. The step's footprint says what is played.
                let side = side.max(0.0);
                mix::lin3_into(xm, c.start_x, fwd, c.x);
                mix::lin2_into(ym, c.start_y, side, c.y);
                let end = GroundPose {
                    y: c.w0 + side,
                    ..straight_end
                };
                (StepKind::Start, end, Mode::Walking, false)
            }
            (Mode::Walking, None) => {
                if !mix::normal_x_into(xm, c, x1, fwd) {
                    return Err(reversal);
                }
                mix::bilinear_into(ym, c.normal_y, y1 / c.y, side / c.y);
                (StepKind::Normal, straight_end, Mode::Walking, false)
            }
            (Mode::Walking, Some(theta)) => {
                let backward = backward_of(x1 > 1e-12);
                let seg = self.segments(backward, left, s.swing);
                // Section 6.2 from the start area (the part of the start outside it is moved
                // by the displacement below); between the library's angles, mixed
                // (crate::turn).
                let (ax1, ay1) = seg.start_area(x1, y1);
                if !seg.start_into(xm, ax1, ay1, theta) {
                    return Err(refused);
                }
                let mode = Mode::Turning {
                    angle: theta,
                    backward,
                    left,
                };
                (StepKind::StartTurn, straight_end, mode, true)
            }
            (
                Mode::Turning {
                    angle,
                    backward: was_back,
                    left: was_left,
                },
                t,
            ) => {
                let from = self.segments(was_back, was_left, s.swing);
                match t {
                    None => {
                        // End of turning into the end area (the rest of the footprint by the
                        // displacement below).
                        let (ax2, ay2) = from.end_area(fwd, side);
                        if !from.end_into(xm, angle, ax2, ay2) {
                            return Err(refused);
                        }
                        (StepKind::EndTurn, straight_end, Mode::Walking, true)
                    }
                    Some(theta) => {
                        let backward = backward_of(was_back);
                        let mode = Mode::Turning {
                            angle: theta,
                            backward,
                            left,
                        };
                        let to = self.segments(backward, left, s.swing);
                        let made = if left == was_left && backward == was_back {
                            // Regular turning (theta = angle) or a change of angle on the way.
                            from.turning_into(xm, angle, theta)
                        } else {
                            // The other way or the other direction: the end of this turning
                            // walk to the feet side by side, plus the start of the new one
                            // from there, minus the step in place they share (the corner
                            // superposition of crate::turn at the end-area and start-area
                            // corner (0, 0)).
                            let mut start = Mix::empty();
                            from.end_into(xm, angle, 0.0, 0.0)
                                && to.start_into(&mut start, 0.0, 0.0, theta)
                                && xm.add(&start, 1.0).is_ok()
                                && xm.add_term(c.normal_x[0], -1.0).is_ok()
                        };
                        if !made {
                            return Err(refused);
                        }
                        (StepKind::RegularTurn, straight_end, mode, true)
                    }
                }
            }
        };
        // Every footprint as commanded: a turning step whose mixture starts or ends elsewhere
        // than the walk's start and the commanded footprint gets the straight walk's
        // difference between the two (Section 5.2: x-z and y-z mixtures superposed on the
        // turning segments). The turn stays the segments' own; at their own footprints the
        // displacement is zero and the step is exactly Section 6.2's.
        let mut end = end;
        let mut displaced = false;
        if turning {
            let (m0, m1) = ends(&self.patterns, &step.x_mix);
            let at = [m0.x, m0.y - c.w0, m1.x, m1.y - c.w0];
            let to = [x1, y1, fwd, side];
            end.yaw = m1.yaw;
            let mut delta = [0.0; 4];
            for k in 0..4 {
                delta[k] = to[k] - at[k];
            }
            if delta.iter().any(|d| d.abs() > SAME_POSE) {
                // The commanded step seen as a straight one: from the walk's start without
                // the turn it starts from (the previous stride and width) to the commanded
                // footprint. The displacement moves the mixture's start and end exactly onto
                // the walk's, from the straight step that far back.
                let (ux, uy) = unturned_start(&s.start);
                let eq = [
                    ux - delta[0],
                    uy - c.w0 - delta[1],
                    fwd - delta[2],
                    side - delta[3],
                ];
                let d = displacement(c, eq, delta).ok_or(reversal)?;
                step.x_mix.add(&d, 1.0).map_err(|_| refused)?;
                displaced = true;
            }
            step.y_mix = step.x_mix;
        }
        let base = match kind {
            StepKind::Start => Some(c.start_x[1]),
            StepKind::Normal => Some(c.normal_x[0]),
            _ => None,
        };
        self.fill(step, kind, s, base, end);
        if let Some(t) = step_time {
            self.apply_pace(step, t)?;
        }
        if needs_correction(s) {
            step.correction = Some(self.correction(s, step));
        }
        Ok(self.after(s, step, mode, displaced))
    }

    fn segments(&self, backward: bool, left: bool, swing: Side) -> Segments<'_> {
        // The swing foot is the inner foot when it is on the side the robot turns to.
        let inner = (swing == Side::Left) == left;
        let c = self.patterns.corners_for(swing);
        let (b, o) = (usize::from(backward), usize::from(!inner));
        Segments {
            corners: c,
            sets: [c.turn[0][b][o], c.turn[1][b][o]],
            backward,
            quads: self.patterns.quads_for(swing).map(|q| &q[b][o]),
        }
    }

    /// The world pose where footprint `fp` puts the sole of the foot that swings next from `s`.
    pub fn landing_for(&self, s: &GenState, fp: &Footprint) -> GroundPose {
        let w0 = self.patterns.corners_for(s.swing).w0;
        let m = match s.swing {
            Side::Left => 1.0,
            Side::Right => -1.0,
        };
        s.stance
            .compose(fp.forward, m * (w0 + fp.sideward), fp.turn)
    }

    /// The footprint of the turning walk's own regular step at `turn` (rad, signed; `backward`
    /// for a backward turning walk) for the foot that swings next from `s`: the regular
    /// segment's landing at a library angle, mixed between them as [`turn::bracket`] mixes
    /// the segments, `(±s, 0)` at 0. A turning step commanded there needs no displacement:
    /// it is the paper's own (Section 6.2). `None` beyond the library's largest angle.
    pub fn turning_walk_footprint(
        &self,
        s: &GenState,
        turn: f64,
        backward: bool,
    ) -> Option<Footprint> {
        let theta = self.turn_angle(turn).ok()?.unwrap_or(0.0);
        let seg = self.segments(backward, turn > 0.0, s.swing);
        let c = seg.corners;
        let mut e = GroundPose::default();
        for (k, w) in turn::bracket(c, theta) {
            let at = if k == 0 {
                GroundPose {
                    x: seg.stride(),
                    y: c.w0,
                    yaw: 0.0,
                }
            } else {
                self.patterns.info(seg.sets[k - 1].regular)?.end
            };
            e.x += w * at.x;
            e.y += w * at.y;
            e.yaw += w * at.yaw;
        }
        let turn = match s.swing {
            Side::Left => e.yaw,
            Side::Right => -e.yaw,
        };
        Some(Footprint {
            forward: e.x,
            sideward: e.y - c.w0,
            turn,
        })
    }

    /// Whether `fp` is, within 1e-9 (m, rad), the turning walk's own footprint from `s` for
    /// its turn (forward or backward by its sign; [`Self::turning_walk_footprint`]), and `s` a
    /// state a turning step leaves from (walking or turning: from rest the first step is a
    /// start step, not a turning one).
    fn is_turning_walks_own(&self, s: &GenState, fp: &Footprint) -> bool {
        let from_a_walk = matches!(s.mode, Mode::Walking | Mode::Turning { .. });
        let finite = fp.forward.is_finite() && fp.sideward.is_finite() && fp.turn.is_finite();
        if !from_a_walk || !finite || fp.turn.abs() < TURN_TOL {
            return false;
        }
        self.turning_walk_footprint(s, fp.turn, fp.forward < 0.0)
            .is_some_and(|own| {
                (own.forward - fp.forward).abs() <= SAME_POSE
                    && (own.sideward - fp.sideward).abs() <= SAME_POSE
                    && (own.turn - fp.turn).abs() <= SAME_POSE
            })
    }

    /// The correction of a step from state `s` whose mixture starts off the exact inverse of
    /// the previous landing (see [`Correction`]).
    fn correction(&self, s: &GenState, step: &Step) -> Correction {
        use gaitmix_core::library::channel as ch;
        let p = &self.patterns;
        let dt = p.lib.sample_period;
        let n = step.samples;
        // The mixture's own first samples (at its pace; the correction is not set yet).
        let v = step
            .local_at_end(p, Edge::Head)
            .unwrap_or_else(|| [0, 1, 2].map(|i| step.local(p, i)));
        // Second-order one-sided rate at the start (the previous step's is taken alike).
        let rate = |c: usize| (-3.0 * v[0][c] + 4.0 * v[1][c] - v[2][c]) / (2.0 * dt);
        let t = n.saturating_sub(1) as f64 * dt;
        // The swing window of the nominal normal step, scaled to this step's duration (every
        // phase of a pace family is scaled alike).
        // A stop step has the stop patterns' timing; every other step the normal steps'.
        let ([mut w0, mut w1], s_nom) = if step.kind == StepKind::Stop {
            (p.stop_window, p.stop_samples)
        } else {
            (p.swing_window, p.paces.step_samples[p.paces.nominal])
        };
        if step.pace.is_some() && s_nom > 0 {
            let r = n.saturating_sub(1) as f64 / s_nom as f64;
            w0 = libm::round(w0 as f64 * r) as usize;
            w1 = (libm::round(w1 as f64 * r) as usize).min(n.saturating_sub(1));
        }
        Correction {
            torso: [
                s.torso[0] - v[0][ch::TORSO_X],
                s.torso[1] - v[0][ch::TORSO_Y],
            ],
            torso_vt: [
                (s.torso[2] - rate(ch::TORSO_X)) * t,
                (s.torso[3] - rate(ch::TORSO_Y)) * t,
            ],
            swing: [s.start.x - v[0][ch::SWING_X], s.start.y - v[0][ch::SWING_Y]],
            zmp_k: p.lib.constants.z_c / (gaitmix_core::GRAVITY * t * t),
            lift: w0,
            land: w1,
        }
    }

    fn make(
        &self,
        kind: StepKind,
        s: &GenState,
        x_mix: Mix,
        y_mix: Mix,
        base: Option<u16>,
        end: GroundPose,
    ) -> Step {
        let mut step = blank_step(s, x_mix, y_mix);
        self.fill(&mut step, kind, s, base, end);
        step
    }

    /// Everything of `step` but its mixtures, for a step of `kind` from `s` to `end`.
    fn fill(
        &self,
        step: &mut Step,
        kind: StepKind,
        s: &GenState,
        base: Option<u16>,
        end: GroundPose,
    ) {
        let w0 = self.patterns.corners.w0;
        let turn = match s.swing {
            Side::Left => end.yaw,
            Side::Right => -end.yaw,
        };
        step.kind = kind;
        step.swing = s.swing;
        step.stance = s.stance;
        step.stance_sc = s.stance.sin_cos();
        step.base = base;
        step.samples = self.patterns.samples(&step.x_mix);
        step.start = s.start;
        step.end = end;
        step.footprint = Footprint {
            forward: end.x,
            sideward: end.y - w0,
            turn,
        };
        step.correction = None;
        step.pace = None;
    }

    fn after(&self, s: &GenState, step: &Step, mode: Mode, displaced: bool) -> GenState {
        let mode = if step.kind == StepKind::Stop {
            Mode::Rest
        } else {
            mode
        };
        let torso = match mode {
            Mode::Rest => [0.0; 4],
            Mode::Turning { angle, .. } if !turn::is_corner(&self.patterns.corners, angle) => {
                self.torso_after(step)
            }
            _ if displaced => self.torso_after(step),
            _ => [0.0; 4],
        };
        GenState {
            mode,
            swing: s.swing.other(),
            stance: step.landing(),
            start: next_start(step.end),
            torso,
        }
    }

    /// The torso at the end of `step` (position, second-order one-sided rate), in the next
    /// step's left-step frame: translated to the landed sole, turned by its yaw, mirrored.
    fn torso_after(&self, step: &Step) -> [f64; 4] {
        use gaitmix_core::library::channel as ch;
        let p = &self.patterns;
        let dt = p.lib.sample_period;
        let n = step.samples;
        if n < 3 {
            return [0.0; 4];
        }
        let v = step
            .local_at_end(p, Edge::Tail)
            .unwrap_or_else(|| [n - 1, n - 2, n - 3].map(|i| step.local(p, i)));
        let rate = |c: usize| (3.0 * v[0][c] - 4.0 * v[1][c] + v[2][c]) / (2.0 * dt);
        let e = step.end;
        let (sn, cs) = (libm::sin(e.yaw), libm::cos(e.yaw));
        let (dx, dy) = (v[0][ch::TORSO_X] - e.x, v[0][ch::TORSO_Y] - e.y);
        let (vx, vy) = (rate(ch::TORSO_X), rate(ch::TORSO_Y));
        [
            cs * dx + sn * dy,
            -(-sn * dx + cs * dy),
            cs * vx + sn * vy,
            -(-sn * vx + cs * vy),
        ]
    }

    /// The step for `fp` from the current state, and the state after it (state unchanged).
    pub fn plan(&self, fp: &Footprint) -> Result<(Step, GenState), StepError> {
        self.plan_from(&self.state, fp)
    }

    /// Makes the next step and commits the state. A rejected footprint changes nothing.
    pub fn next_step(&mut self, fp: &Footprint) -> Result<Step, StepError> {
        self.next_step_paced(fp, None)
    }

    /// [`next_step`](Self::next_step) at normal step time `step_time` (s; `None`: the nominal
    /// library's). A rejected footprint or step time changes nothing.
    pub fn next_step_paced(
        &mut self,
        fp: &Footprint,
        step_time: Option<f64>,
    ) -> Result<Step, StepError> {
        let (step, next) = self.plan_paced_from(&self.state, fp, step_time)?;
        self.state = next;
        Ok(step)
    }

    /// The stop step from state `s` (feet back side by side).
    fn stop_from(&self, s: &GenState) -> (Step, GenState) {
        let c = self.patterns.corners_for(s.swing);
        let xm = mix::lin3(c.stop_x, s.start.x.clamp(-c.x, c.x), c.x);
        let ym = mix::lin2(c.stop_y, (s.start.y - c.w0).clamp(0.0, c.y), c.y);
        let mut step = self.make(
            StepKind::Stop,
            s,
            xm,
            ym,
            Some(c.stop_x[1]),
            GroundPose {
                x: 0.0,
                y: c.w0,
                yaw: 0.0,
            },
        );
        if needs_correction(s) {
            step.correction = Some(self.correction(s, &step));
        }
        (step, self.after(s, &step, Mode::Rest, false))
    }

    /// The stopping steps from state `s`.
    pub fn stopping_from(&self, s: &GenState) -> Stopping {
        match s.mode {
            Mode::Rest => Stopping {
                steps: [None, None],
                after_first: *s,
                after: *s,
            },
            Mode::Walking => {
                let (stop, after) = self.stop_from(s);
                Stopping {
                    steps: [Some(stop), None],
                    after_first: after,
                    after,
                }
            }
            Mode::Turning { .. } => {
                // End of turning with the feet side by side, then the stop step. A plan with a
                // zero footprint cannot fail from a turning state.
                match self.plan_from(s, &Footprint::default()) {
                    Ok((end, mid)) => {
                        let (stop, after) = self.stop_from(&mid);
                        Stopping {
                            steps: [Some(end), Some(stop)],
                            after_first: mid,
                            after,
                        }
                    }
                    Err(_) => Stopping {
                        steps: [None, None],
                        after_first: *s,
                        after: *s,
                    },
                }
            }
        }
    }

    /// The stopping steps from the current state: always ready (Section 6.3).
    pub fn stopping(&self) -> Stopping {
        self.stopping_from(&self.state)
    }
}

//! The step planner (Section 6.3): from an input vector (direction and magnitude of motion in
//! the horizontal plane, and a turn, each in [−1, 1], like a 3-DOF joystick) to the next
//! footprint, always inside the generator's limits and domain.
//!
//! - forward `f` → `f · forward_limit` (or `· backward_limit` when negative);
//! - sideward `s` (positive to the left) → the foot on that side steps out by `|s| · sideward_limit`,
//!   the other foot steps back to neutral, so the robot moves sideways two steps at a time;
//! - for a turning step, the limits are the turning reach (robot.toml `limits.turn_forward_mm`
//!   and `turn_sideward_mm`, by default the same);
//! - turn `r` → 0 for `|r| < 0.25`, otherwise `r · θ₂`, `θ₂` the library's largest turning
//!   angle (H6: 20°), any angle between mixed by the generator ([`crate::turn`]); the library's
//!   own angles at `|r| = θ₁/θ₂` and 1 (H6: 0.5 and 1);
//! - a step that would start and end on one side of the stance foot beyond the covered triangle
//!   is shortened; a turn against the current walking direction starts with the turn type the
//!   swing foot's position allows;
//! - an input inside the dead zone (all `|·| < 0.05`, no turn) plans no step: the walker stops.
//!
//! The step time ([`plan_pace`], beyond the paper): with [`Cadence::Fixed`] (the
//! default) every step takes the nominal library's; with [`Cadence::Natural`] the step planner
//! chooses it with the stride, as a person walks faster by longer *and* quicker steps: with the
//! input's speed `m = max(|f|, |s|)`, `T = T_max − (T_max − T_min) m` over the pace families'
//! range (H6: 1.1 s at a standstill's edge, 0.8 s at full stride: 160 mm in 0.8 s).

use gaitmix_core::model::Side;

use crate::footprint::Footprint;
use crate::generator::{GenState, Generator, Mode};
pub use crate::pace::Cadence;

/// A joystick-like input vector, each component in [−1, 1] (clamped; NaN is 0).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Input {
    /// Forward (+) / backward (−).
    pub forward: f64,
    /// Left (+) / right (−).
    pub sideward: f64,
    /// Turn left (+) / right (−).
    pub turn: f64,
}

/// Dead zone of the horizontal components.
pub const DEAD_ZONE: f64 = 0.05;
/// Below this `|turn|` the planner plans no turn; beyond it, `turn · θ₂`.
pub const TURN_DEAD_ZONE: f64 = 0.25;

/// A component of an [`Input`] that is NaN, infinite or outside [−1, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputError {
    /// `forward`, `sideward` or `turn`.
    pub component: &'static str,
    /// The value given.
    pub value: f64,
}

impl core::fmt::Display for InputError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "{} = {} must be a number in [-1, 1]",
            self.component, self.value
        )
    }
}

impl core::error::Error for InputError {}

impl Input {
    /// Checks every component: finite and in [−1, 1] (the planner itself clamps and reads NaN
    /// as 0, so a glitch on the robot stops it; a script or a caller gets this error instead).
    pub fn check(&self) -> Result<(), InputError> {
        for (component, value) in [
            ("forward", self.forward),
            ("sideward", self.sideward),
            ("turn", self.turn),
        ] {
            if !(value.is_finite() && (-1.0..=1.0).contains(&value)) {
                return Err(InputError { component, value });
            }
        }
        Ok(())
    }

    /// True for an input that plans no step: every component inside its dead zone.
    pub fn is_stop(&self) -> bool {
        let (f, s, r) = (clean(self.forward), clean(self.sideward), clean(self.turn));
        f.abs() < DEAD_ZONE && s.abs() < DEAD_ZONE && r.abs() < TURN_DEAD_ZONE
    }
}

fn clean(v: f64) -> f64 {
    if v.is_finite() {
        v.clamp(-1.0, 1.0)
    } else {
        0.0
    }
}

/// The normal step time for `input` (s) under `cadence`; `None`: the nominal library's.
pub fn plan_pace(g: &Generator, input: &Input, cadence: Cadence) -> Option<f64> {
    match cadence {
        Cadence::Fixed => None,
        Cadence::Natural => {
            let m = clean(input.forward).abs().max(clean(input.sideward).abs());
            let (lo, hi) = g.step_time_range();
            // Whole milliseconds: a step time that reads back as written in a log.
            let t = hi - (hi - lo) * m;
            Some((libm::round(t * 1e3) * 1e-3).clamp(lo, hi))
        }
    }
}

/// The next footprint for `input` from generator state `s`, or `None` to stop.
pub fn plan_step(g: &Generator, s: &GenState, input: &Input) -> Option<Footprint> {
    let (f, sw, r) = (
        clean(input.forward),
        clean(input.sideward),
        clean(input.turn),
    );
    let turn = if r.abs() >= TURN_DEAD_ZONE {
        r * g.patterns.corners.angles[1]
    } else {
        0.0
    };
    if f.abs() < DEAD_ZONE && sw.abs() < DEAD_ZONE && turn == 0.0 {
        return None;
    }
    // A turning step's own reach (robot.toml `limits.turn_forward_mm`, `turn_sideward_mm`).
    let [l_forward, l_backward, l_sideward] = g.limits.reach(turn != 0.0);
    let mut forward = if f >= 0.0 {
        f * l_forward
    } else {
        f * l_backward
    };
    let out = match s.swing {
        Side::Left => sw > 0.0,
        Side::Right => sw < 0.0,
    };
    let sideward = if out { sw.abs() * l_sideward } else { 0.0 };
    let c = &g.patterns.corners;
    // The previous stride, seen without any turn: a step back after a long stride forward (or
    // the reverse) stays inside the triangle Eq. (11) covers, |x₁| + |x₂| ≤ X.
    let x1 = crate::generator::unturned_start(&s.start).0;
    if s.mode != Mode::Rest && x1 * forward > 0.0 && x1.abs() + forward.abs() > c.x {
        forward = (c.x - x1.abs()).max(0.0).copysign(forward);
    }
    Some(Footprint {
        forward,
        sideward,
        turn,
    })
}

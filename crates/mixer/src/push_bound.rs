//! How much stepping can add to the push a robot survives (beyond the paper, issue 14): an upper
//! bound from the linear inverted pendulum, for any step planner that keeps the walk's timing.
//!
//! The pendulum of height `h` (ω = √(g/h)) and mass `m` stands on a centre of pressure `p(t)`;
//! a horizontal push `F` for `d` s adds `F / m` to its acceleration. Its capture point
//! `ξ = c + ċ/ω` obeys `ξ̇ = ω (ξ − p) + F / (m ω)`, so a robot at rest with `ξ(0) = 0` comes to
//! rest again (ξ stays bounded) only if
//!
//! ```text
//! ∫₀^∞ e^(−ω s) F(s) / (m ω) ds  ≤  ω ∫₀^∞ e^(−ω s) p(s) ds,
//! i.e.  F (1 − e^(−ω d)) / (m ω²)  ≤  a + R e^(−ω τ) / (1 − e^(−ω T)),
//! ```
//!
//! with the centre of pressure at the sole's edge `a` from the start (the most any balancer can
//! do standing), and each foot landing `R` further on in the push's direction (the centre of
//! pressure moves with it) at `τ`, `τ + T`, `τ + 2T`, ... after the push starts. The left side
//! with `R = 0` is what the balancer alone holds; so stepping adds at most
//!
//! ```text
//! ΔF(τ) = m ω² R e^(−ω τ) / ((1 − e^(−ω T)) (1 − e^(−ω d)))
//! ```
//!
//! newtons to the largest push the balancer alone survives, whatever the balancer's own margin.
//! Every assumption favours stepping: the centre of pressure jumps to the edges at once, every
//! step reaches the step limit exactly in the push's direction, there is no swing dynamics.
//! What decides is `τ`, the first touchdown after the push ([`first_touchdown`]): the bound
//! falls by `e^(−ω τ)`.
//!
//! `gaitmix robot push-bound` prints it for a robot (README, *Stepping to catch a push*).
//! Allocation-free and panic-free: not finite in, not finite out.

/// Standard gravity, m/s².
const G: f64 = 9.81;

/// The pendulum and the steps of the bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PushBound {
    /// Mass, kg.
    pub mass: f64,
    /// Height of the centre of mass above the ground, m.
    pub height: f64,
    /// How long the push lasts, s.
    pub push_s: f64,
    /// How far each step moves the support on in the push's direction, m (the step limit).
    pub reach: f64,
    /// Time between a step's touchdown and the next one's, s (the shortest step time).
    pub step_s: f64,
}

impl PushBound {
    /// The pendulum's rate `ω = √(g/h)`, 1/s.
    pub fn omega(&self) -> f64 {
        libm::sqrt(G / self.height)
    }

    /// `m ω² / (1 − e^(−ω d))`, N/m: the push that uses one metre of the capture point's margin.
    fn newtons_per_metre(&self) -> f64 {
        let w = self.omega();
        self.mass * w * w / (1.0 - libm::exp(-w * self.push_s))
    }

    /// The share of the support the push uses up: the margin `a` (m) of the centre of pressure
    /// ahead of the centre of mass that holds a push of `force` N without a step,
    /// `F (1 − e^(−ω d)) / (m ω²)`.
    pub fn margin_used(&self, force: f64) -> f64 {
        force / self.newtons_per_metre()
    }

    /// The most stepping adds, N, to the largest push the balancer alone holds when the first
    /// foot lands `tau` s after the push starts and the next ones every
    /// [`step_s`](Self::step_s): `ΔF(τ)` of the module docs.
    pub fn extra_force(&self, tau: f64) -> f64 {
        let w = self.omega();
        let steps = 1.0 / (1.0 - libm::exp(-w * self.step_s));
        self.newtons_per_metre() * self.reach * libm::exp(-w * tau.max(0.0)) * steps
    }

    /// The latest first touchdown, s after the push starts, at which stepping can add `extra`
    /// N ([`extra_force`](Self::extra_force) inverted); `None` when not even a touchdown at
    /// the push's start adds that much.
    pub fn landing_for(&self, extra: f64) -> Option<f64> {
        let at_once = self.extra_force(0.0);
        if !(extra > 0.0 && at_once.is_finite()) {
            return None;
        }
        let tau = libm::log(at_once / extra) / self.omega();
        (tau >= 0.0).then_some(tau)
    }
}

/// The first touchdown of a foot, s after a push `phase` s into a normal step of `normal` s, on
/// a walk of such steps with `double_support` s of both feet down in each (half at its start,
/// half at its end) whose steps may be taken at the quicker `quick` s (every phase scaled, as
/// the pace families are, [`crate::pace`]) from their own start:
///
/// - before the quick step's touchdown (`quick − half` of it), the foot in the air lands then;
/// - after it and before the normal touchdown, the foot in the air lands at the normal
///   touchdown;
/// - in the last double support, the next step is taken quick: its foot lands
///   `normal − phase + quick − half` later.
///
/// `phase` is taken modulo `normal`. Not finite in, not finite out.
pub fn first_touchdown(phase: f64, normal: f64, quick: f64, double_support: f64) -> f64 {
    let mut phase = libm::fmod(phase, normal);
    if phase < 0.0 {
        phase += normal;
    }
    let half = 0.5 * double_support;
    let quick_half = half * quick / normal;
    let quick_land = quick - quick_half;
    if phase < quick_land {
        quick_land - phase
    } else if phase < normal - half {
        normal - half - phase
    } else {
        normal - phase + quick_land
    }
}

/// The longest wait of [`first_touchdown`] over a step: a push just after a touchdown, at the
/// start of the last double support, `half + quick − quick_half` s.
pub fn worst_touchdown(normal: f64, quick: f64, double_support: f64) -> f64 {
    first_touchdown(normal - 0.5 * double_support, normal, quick, double_support)
}

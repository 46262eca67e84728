//! How much stepping can add to the push a robot survives (beyond the paper): an upper
//! bound from the linear inverted pendulum, for any step planner that keeps the walk's timing.
//!
//! The pendulum of height `h` (ω = √(g/h)) and mass `m` stands on a centre of pressure `p(t)`;
//! a horizontal push `F` for `d` s adds `F / m` to its acceleration. Its capture point
//! `ξ = c + ċ/ω` obeys `ξ̇ = ω (ξ − p) + F / (m ω)`, so a robot at rest with `ξ(0) = 0` stays
//! bounded exactly when `∫₀^∞ e^(−ω s) F(s) / (m ω) ds = ω ∫₀^∞ e^(−ω s) p(s) ds`. The centre of
//! pressure can go no further than the sole's edge `a` until the first touchdown `τ` after the
//! push starts, and no further than `R` beyond it at each touchdown, at `τ`, `τ + T`,
//! `τ + 2T`, ...; so the robot comes to rest only if
//!
//! ```text
//! F (1 − e^(−ω d)) / (m ω²)  ≤  a + R e^(−ω τ) / (1 − e^(−ω T)).
//! ```
//!
//! With `R = 0` it is what a balancer alone can hold with the margin `a`; so stepping adds at
//! most
//!
//! ```text
//! ΔF(τ) = m ω² R e^(−ω τ) / ((1 − e^(−ω T)) (1 − e^(−ω d)))
//! ```
//!
//! newtons to the largest push the balancer alone survives, whatever the margin `a`, provided
//! the stepping controller uses the sole no better than the balancer alone does (the same `a`
//! in both: here, one balancer with and without steps). Every other assumption favours
//! stepping: the centre of pressure jumps to the edges at once, every step reaches as far as
//! the step limits let it in the push's direction ([`RobotBound::reach`]), there is no swing
//! dynamics, and a foot in the air may land at any moment from the quick step's touchdown on.
//! What decides is `τ`, the first touchdown after the push ([`first_touchdown`]): the bound
//! falls by `e^(−ω τ)`.
//!
//! `gaitmix robot push-bound` prints it for a robot (docs/push.md).
//! [`PushBound`] and the free functions are allocation-free and panic-free (not finite in, not
//! finite out); [`RobotBound::new`] (std) solves the posture and allocates.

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
        // Not `tau.max(0.0)`: that would turn a NaN into 0.
        let tau = if tau < 0.0 { 0.0 } else { tau };
        self.newtons_per_metre() * self.reach * libm::exp(-w * tau) * steps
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
/// - after it and before the normal touchdown, the foot in the air lands at once (0): a step
///   re-timed to a duration between `quick` and `normal` lands now, and the pace families mix
///   any such duration;
/// - from the normal touchdown on (at its instant the foot is down), in the last double support,
///   the next step is taken quick: its foot lands `normal − phase + quick − half` later.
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
        0.0
    } else {
        normal - phase + quick_land
    }
}

/// The longest wait of [`first_touchdown`] over a step: a push just after a touchdown, at the
/// start of the last double support, `half + quick − quick_half` s.
pub fn worst_touchdown(normal: f64, quick: f64, double_support: f64) -> f64 {
    first_touchdown(normal - 0.5 * double_support, normal, quick, double_support)
}

/// Why a robot's bound could not be set up: its nominal posture has no leg solution, or its
/// forward kinematics refused the joint vector.
#[cfg(feature = "std")]
#[derive(Debug, thiserror::Error)]
pub enum BoundError {
    /// The nominal posture (`gaitmix_core::posture::nominal_q`).
    #[error("solving the nominal posture: {0}")]
    Posture(#[from] gaitmix_core::posture::LegsError),
    /// Forward kinematics of that posture.
    #[error("forward kinematics of the nominal posture: {0}")]
    Kinematics(#[from] gaitmix_core::kinematics::FkError),
}

/// A robot's bound: its pendulum ([`PushBound`]: its mass, its centre of mass's height at the
/// nominal posture) with its walk's timing and step limits (robot.toml).
#[cfg(feature = "std")]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotBound {
    /// The pendulum, its `reach` forwards ([`reach`](Self::reach)), its `step_s`
    /// [`quick`](Self::quick).
    pub pendulum: PushBound,
    /// Normal step time, s.
    pub normal: f64,
    /// The quickest step time: the shortest of the normal step and the pace families'.
    pub quick: f64,
    /// Double support per normal step, s.
    pub double_support: f64,
    /// How far one touchdown moves the edge of the support on, forwards, backwards and sideways,
    /// m. Forwards and backwards the step limit between the feet: the new sole's edge is that far
    /// beyond the stance sole's. Sideways the most of two cases: a foot on the ground steps out
    /// by the sideward limit, and a foot in the air on the push's side lands the stance width
    /// plus the sideward limit away from the stance foot, its outer edge beyond the stance sole's
    /// inner edge by `stance + sideward + outer − inner`.
    pub reach: [f64; 3],
}

#[cfg(feature = "std")]
impl RobotBound {
    /// The bound of `robot` for a push of `push_s` s.
    pub fn new(robot: &gaitmix_core::load::LoadedRobot, push_s: f64) -> Result<Self, BoundError> {
        let m = &robot.model;
        let mut q = std::vec![0.0; m.n_q()];
        gaitmix_core::posture::nominal_q(m, &mut q)?;
        let mut poses = std::boxed::Box::new(gaitmix_core::kinematics::LinkPoses::default());
        gaitmix_core::kinematics::forward_kinematics(
            m,
            &gaitmix_core::posture::nominal_torso(m),
            &q,
            &mut poses,
        )?;
        let p = &m.params;
        let quick = robot
            .patterns
            .step_times()
            .iter()
            .copied()
            .fold(p.normal_step, f64::min);
        Ok(RobotBound {
            pendulum: PushBound {
                mass: m.total_mass(),
                height: m.com(&poses.poses).z,
                push_s,
                reach: p.forward_limit,
                step_s: quick,
            },
            normal: p.normal_step,
            quick,
            double_support: p.double_support,
            reach: [
                p.forward_limit,
                p.backward_limit,
                (p.stance_width + p.sideward_limit + p.sole.outer - p.sole.inner)
                    .max(p.sideward_limit),
            ],
        })
    }

    /// The same with the quickest step taking `quick` s instead.
    pub fn with_quick(mut self, quick: f64) -> Self {
        self.quick = quick;
        self.pendulum.step_s = quick;
        self
    }

    /// How far a step reaches in the direction `direction` (rad; 0 forwards, π/2 to the left),
    /// m: to the edge of the rectangle of [`reach`](Self::reach) (forward or backward by
    /// sideward).
    pub fn reach(&self, direction: f64) -> f64 {
        let (s, c) = (libm::sin(direction), libm::cos(direction));
        let along = if c > 1e-12 {
            self.reach[0] / c
        } else if c < -1e-12 {
            self.reach[1] / -c
        } else {
            f64::INFINITY
        };
        let across = if s.abs() > 1e-12 {
            self.reach[2] / s.abs()
        } else {
            f64::INFINITY
        };
        along.min(across)
    }

    /// The first touchdown after a push `phase` s into a normal step ([`first_touchdown`]), s.
    pub fn touchdown(&self, phase: f64) -> f64 {
        first_touchdown(phase, self.normal, self.quick, self.double_support)
    }

    /// The longest wait for a touchdown over a step ([`worst_touchdown`]), s.
    pub fn worst_touchdown(&self) -> f64 {
        worst_touchdown(self.normal, self.quick, self.double_support)
    }

    /// A foot lifting at the push and swinging at the quickest pace: its single support, s.
    pub fn swing(&self) -> f64 {
        self.quick * (1.0 - self.double_support / self.normal)
    }

    /// The pendulum with the steps reaching `reach` m.
    pub fn pendulum_reaching(&self, reach: f64) -> PushBound {
        PushBound {
            reach,
            ..self.pendulum
        }
    }

    /// The most stepping adds, N, to the push the balancer alone holds, for a push `phase` s
    /// into a step in the direction `direction` (rad).
    pub fn extra_force(&self, phase: f64, direction: f64) -> f64 {
        self.pendulum_reaching(self.reach(direction))
            .extra_force(self.touchdown(phase))
    }
}

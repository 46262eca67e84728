//! The online balancer (Section 6.3): "The ZMP position is measured using force sensors
//! distributed at the feet. In order to reduce the error from the desired ZMP, the horizontal
//! position of the torso is adjusted. Then the desired leg angles are calculated using inverse
//! kinematics. It runs at 1 ms cycle."
//!
//! One module of Figure 8 as one value: [`BalancerParams`] (robot.toml `[balancer]`, immutable),
//! the state [`Balancer`], and two calls per 1 ms tick:
//!
//! 1. [`Balancer::measure`] takes the ZMP measured after the robot's step (`None` without ground
//!    contact) through a first-order low-pass filter of time constant `zmp_filter_s` (the sole
//!    contacts of a rigid robot chatter between the corners of the sole);
//! 2. [`Balancer::step`] takes the next [`BodyReference`] of the sequence manager, updates the
//!    torso offset from the filtered ZMP, shifts the planned torso by it and solves both legs into
//!    the joint targets; it reports a leg without a solution in [`BalancerOutput::legs`] (the
//!    targets then keep their previous leg angles).
//!
//! Control law, per horizontal axis: the torso offset `o` integrates the ZMP error with a leak,
//! `ȯ = K (p_measured − p_reference) − o / τ`, clamped to `|o| ≤ o_max`. On the cart-table
//! `p = x − (z_c/g) ẍ`: at the frequencies of a step the ZMP answers the torso's *acceleration*,
//! opposite to it, so moving the torso towards the side where the measured ZMP is too far
//! accelerates it that way and pulls the ZMP back (on the simulated H6 the opposite sign, the
//! static reading, tips the robot over within two steps). The leak returns the offset to zero
//! when the error vanishes, so the walk keeps the planned footprints. Without a measurement (no
//! ground contact) the offset only leaks. No allocation, no panic.
//!
//! What the field adds, per foot (ankle compliance, a landing that tolerates an early
//! touchdown), lives in [`crate::compliance`]; its parameters are part of [`BalancerParams`] and
//! off by default.

use nalgebra::{Isometry3, Translation3};

use crate::compliance::ComplianceParams;
use crate::model::Model;
use crate::pose::BodyReference;
use crate::posture::{LegsError, Seed, solve_legs};

/// Balancer gains and limits (robot.toml `[balancer]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BalancerParams {
    /// Integral gain `K`, 1/s.
    pub gain: f64,
    /// Largest torso offset, m.
    pub max_offset: f64,
    /// Leak time constant `τ`, s.
    pub leak: f64,
    /// Time constant of the measured ZMP's low-pass filter, s.
    pub zmp_filter_s: f64,
    /// Switch: when false the balancer passes the planned torso through (and the soles: the
    /// foot compliance is off too).
    pub enabled: bool,
    /// The foot compliance (ankle compliance, landing hold); off by default.
    pub compliance: ComplianceParams,
}

impl Default for BalancerParams {
    fn default() -> Self {
        BalancerParams {
            gain: 2.0,
            max_offset: 0.03,
            leak: 0.5,
            zmp_filter_s: 0.02,
            enabled: true,
            compliance: ComplianceParams::default(),
        }
    }
}

/// What one balancer cycle produced besides the joint targets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BalancerOutput {
    /// The horizontal torso offset applied, world frame, m.
    pub offset: [f64; 2],
    /// Both legs solved, or the leg without a solution (its targets unchanged).
    pub legs: Result<(), LegsError>,
}

/// Balancer state: the torso offset and the filtered measured ZMP.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Balancer {
    /// Horizontal torso offset (x, y), world frame, m.
    pub offset: [f64; 2],
    zmp: Option<[f64; 2]>,
}

impl Balancer {
    /// Takes the ZMP measured by the sole sensors (`None`: no ground contact) through the
    /// low-pass filter; returns the filtered ZMP that the next [`Balancer::step`] uses. A lost
    /// contact resets the filter.
    pub fn measure(
        &mut self,
        p: &BalancerParams,
        measured: Option<[f64; 2]>,
        dt: f64,
    ) -> Option<[f64; 2]> {
        self.zmp = match (measured, self.zmp) {
            (Some(z), Some(prev)) => {
                let a = dt / (p.zmp_filter_s + dt);
                Some([
                    prev[0] + a * (z[0] - prev[0]),
                    prev[1] + a * (z[1] - prev[1]),
                ])
            }
            (z, _) => z,
        };
        self.zmp
    }

    /// The filtered measured ZMP (`None` without ground contact).
    pub fn measured(&self) -> Option<[f64; 2]> {
        self.zmp
    }

    /// The offset law for one period `dt` against the reference ZMP; returns the torso offset.
    pub fn update(&mut self, p: &BalancerParams, zmp_ref: [f64; 2], dt: f64) -> [f64; 2] {
        if !p.enabled || !(dt > 0.0) {
            self.offset = [0.0, 0.0];
            return self.offset;
        }
        for k in 0..2 {
            let mut d = -self.offset[k] / p.leak.max(dt);
            if let Some(m) = self.zmp
                && m[k].is_finite()
                && zmp_ref[k].is_finite()
            {
                d += p.gain * (m[k] - zmp_ref[k]);
            }
            let o = (self.offset[k] + dt * d).clamp(-p.max_offset, p.max_offset);
            self.offset[k] = if o.is_finite() { o } else { 0.0 };
        }
        self.offset
    }

    /// The balancer's whole cycle: update the offset, shift the planned torso of `reference`,
    /// solve both legs' IK into the joint targets `q` (other joints untouched; the numerical IK
    /// starts from the legs' previous targets).
    pub fn step<const N: usize>(
        &mut self,
        model: &Model<N>,
        p: &BalancerParams,
        reference: &BodyReference,
        dt: f64,
        q: &mut [f64],
    ) -> BalancerOutput {
        let soles = [reference.left.iso(), reference.right.iso()];
        self.step_soles(model, p, reference, &soles, dt, q)
    }

    /// [`Balancer::step`] with the soles (left, right; world) commanded instead of the
    /// reference's: the planned soles after the foot compliance ([`crate::compliance`]).
    pub fn step_soles<const N: usize>(
        &mut self,
        model: &Model<N>,
        p: &BalancerParams,
        reference: &BodyReference,
        soles: &[Isometry3<f64>; 2],
        dt: f64,
        q: &mut [f64],
    ) -> BalancerOutput {
        let o = self.update(p, reference.zmp, dt);
        let torso = Translation3::new(o[0], o[1], 0.0) * reference.torso.iso();
        let legs = solve_legs(model, &torso, [&soles[0], &soles[1]], Seed::Current, q).map(|_| ());
        BalancerOutput { offset: o, legs }
    }
}

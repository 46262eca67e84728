//! The online balancer (Section 6.3): "The ZMP position is measured using force sensors
//! distributed at the feet. In order to reduce the error from the desired ZMP, the horizontal
//! position of the torso is adjusted. Then the desired leg angles are calculated using inverse
//! kinematics. It runs at 1 ms cycle."
//!
//! Control law, per horizontal axis: the torso offset `o` integrates the ZMP error with a leak,
//! `ȯ = K (p_measured − p_reference) − o / τ`, clamped to `|o| ≤ o_max`. On the cart-table
//! `p = x − (z_c/g) ẍ`: at the frequencies of a step the ZMP answers the torso's *acceleration*,
//! opposite to it, so moving the torso towards the side where the measured ZMP is too far
//! accelerates it that way and pulls the ZMP back (on the simulated H6 the opposite sign, the
//! static reading, tips the robot over within two steps). The leak returns the offset to zero
//! when the error vanishes, so the walk keeps the planned footprints. Without a measurement (no
//! ground contact) the offset only leaks. No allocation, no panic.

use nalgebra::{Isometry3, Translation3};

use crate::ik::{IkError, leg_ik};
use crate::model::{Model, Side};
use crate::posture::{get_leg, set_leg};

/// Balancer gains and limits (robot.toml `[balancer]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BalancerParams {
    /// Integral gain `K`, 1/s.
    pub gain: f64,
    /// Largest torso offset, m.
    pub max_offset: f64,
    /// Leak time constant `τ`, s.
    pub leak: f64,
    /// Switch: when false the balancer passes the planned torso through.
    pub enabled: bool,
}

impl Default for BalancerParams {
    fn default() -> Self {
        BalancerParams {
            gain: 2.0,
            max_offset: 0.03,
            leak: 0.5,
            enabled: true,
        }
    }
}

/// Balancer state: the current torso offset.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Balancer {
    /// Horizontal torso offset (x, y), world frame, m.
    pub offset: [f64; 2],
}

impl Balancer {
    /// One 1 ms update from the reference and the measured ZMP; returns the torso offset.
    pub fn update(
        &mut self,
        p: &BalancerParams,
        zmp_ref: [f64; 2],
        zmp_measured: Option<[f64; 2]>,
        dt: f64,
    ) -> [f64; 2] {
        if !p.enabled || !(dt > 0.0) {
            self.offset = [0.0, 0.0];
            return self.offset;
        }
        for k in 0..2 {
            let mut d = -self.offset[k] / p.leak.max(dt);
            if let Some(m) = zmp_measured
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

    /// The balancer's whole cycle: update the offset, shift the planned torso, solve both legs'
    /// IK into `q` (other joints untouched). On an IK failure `q` keeps its previous leg angles
    /// and the error is returned.
    #[allow(clippy::too_many_arguments)]
    pub fn step<const N: usize>(
        &mut self,
        model: &Model<N>,
        p: &BalancerParams,
        torso: &Isometry3<f64>,
        soles: [&Isometry3<f64>; 2],
        zmp_ref: [f64; 2],
        zmp_measured: Option<[f64; 2]>,
        dt: f64,
        q: &mut [f64],
    ) -> Result<[f64; 2], IkError> {
        let o = self.update(p, zmp_ref, zmp_measured, dt);
        let shifted = Translation3::new(o[0], o[1], 0.0) * torso;
        let mut legs = [[0.0; 6]; 2];
        for side in Side::BOTH {
            let seed = get_leg(model, side, q);
            legs[side.index()] = leg_ik(model, side, &shifted, soles[side.index()], &seed)?.0;
        }
        for side in Side::BOTH {
            set_leg(model, side, &legs[side.index()], q);
        }
        Ok(o)
    }
}

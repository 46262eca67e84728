//! Foot compliance: what the field adds to the paper's torso shift, from each foot's own force
//! sensing. The three mechanisms are off unless robot.toml's `[balancer]` switches them on
//! ([`ComplianceParams`]); the controller ([`crate::controller`]) applies them to the planned
//! soles before both legs' IK.
//!
//! 1. **Ankle compliance** (damping control of each foot's centre of pressure, as in Kajita et
//!    al., "Biped walking stabilization based on linear inverted pendulum tracking", IROS 2010).
//!    Each foot's commanded sole is its planned sole tilted by `θ = (roll, pitch)` about the
//!    sole centre, per axis
//!    `θ̇ = g (M_measured − M_planned) − θ / τ_a`, clamped to `|θ| ≤ θ_max`,
//!    where `M` is the ground's moment on the foot about its sole centre (sole frame):
//!    `M_x = F_z c_y`, `M_y = −F_z c_x` for a centre of pressure `c`. `M_planned` is the
//!    moment of the same normal force at the foot's planned share of the reference ZMP: the
//!    reference ZMP in the planned sole's frame, clamped into the sole rectangle shrunk by
//!    `margin` (a foot the reference has in the air: its sole centre, so an early touchdown
//!    conforms the foot flat). Signs: a centre of pressure too far forward gives
//!    `M_y − M_planned < 0`, a negative pitch lifts the toe, and the stiff ankle servo then
//!    presses the heel: the centre of pressure moves back. Unloaded feet only leak back to the
//!    planned sole.
//! 2. **Landing hold.** When a swing foot is loaded above the contact threshold while its
//!    reference sole is still descending (it touched down early: the stance leg sags, the floor
//!    is higher), its commanded height stops where it is instead of pressing on into the floor;
//!    once the reference has landed, the held height returns to it with the time constant
//!    `release`, `ḣ = −h / τ_r`.
//! 3. **Foot force difference control** (Kajita et al. 2010, ibid.). With both feet loaded,
//!    the split of the weight between them sets where the ZMP lies between the feet, and stiff
//!    position-controlled legs leave that split to sub-millimetre height errors. The share
//!    `α` of the left foot that puts the ZMP nearest the reference, given where each foot's
//!    centre of pressure is (`c_L`, `c_R` on the planned soles, `p` the reference ZMP):
//!    `α = clamp((p − c_R)·(c_L − c_R) / |c_L − c_R|², 0, 1)`. The difference `Δz` of the
//!    soles' heights (left `+Δz/2`, right `−Δz/2`) follows
//!    `Δż = K_f ((F_L − F_R) − (2α − 1)(F_L + F_R)) − Δz / τ_f`, `|Δz| ≤ Δz_max`: a foot
//!    that carries more than its share is lifted. With one foot loaded `Δz` only leaks.
//!
//! No allocation, no panic; non-finite readings leave the state unchanged.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use crate::model::{Model, Side};
use crate::pose::{BodyReference, ON_GROUND_M};
use crate::sole::FootPressure;

/// Gains and limits of the foot compliance (robot.toml `[balancer]`: `ankle_gain`,
/// `ankle_leak_ms`, `ankle_max_deg`, `ankle_margin_mm`, `landing_hold`, `landing_release_ms`,
/// `force_gain`, `force_leak_ms`, `force_max_mm`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComplianceParams {
    /// Ankle compliance gain `g`, rad per N·m·s (0: no ankle compliance).
    pub ankle_gain: f64,
    /// Leak time constant `τ_a` of the ankle tilt, s.
    pub ankle_leak: f64,
    /// Largest ankle tilt per axis, rad.
    pub ankle_max: f64,
    /// Margin of a foot's planned centre of pressure inside its sole rectangle, m.
    pub ankle_margin: f64,
    /// Switch of the landing hold.
    pub landing_hold: bool,
    /// Time constant `τ_r` in which a held sole returns to its reference after touchdown, s.
    pub landing_release: f64,
    /// Foot force difference gain `K_f`, m per N·s (0: no force difference control).
    pub force_gain: f64,
    /// Leak time constant `τ_f` of the height difference, s.
    pub force_leak: f64,
    /// Largest height difference `Δz_max`, m.
    pub force_max: f64,
}

impl Default for ComplianceParams {
    /// Both mechanisms off (the paper's balancer alone); the time constants and limits are
    /// those a robot.toml gets when it switches them on without giving them.
    fn default() -> Self {
        ComplianceParams {
            ankle_gain: 0.0,
            ankle_leak: 0.1,
            ankle_max: 5f64.to_radians(),
            ankle_margin: 0.02,
            landing_hold: false,
            landing_release: 0.05,
            force_gain: 0.0,
            force_leak: 0.2,
            force_max: 0.005,
        }
    }
}

/// The compliance state of both feet.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct FootCompliance {
    /// Per foot (left, right): the ankle tilt (roll, pitch) about the sole centre, sole frame,
    /// rad.
    pub tilt: [[f64; 2]; 2],
    /// Per foot: the height the landing hold added to the planned sole, m (≥ 0).
    pub lift: [f64; 2],
    /// The height difference `Δz` of the force difference control (left `+Δz/2`, right
    /// `−Δz/2`), m.
    pub height_difference: f64,
    /// Per foot: the height the sole is held at while its reference descends.
    hold: [Option<f64>; 2],
    /// Per foot: the reference sole height of the last update, m.
    last_z: [f64; 2],
}

impl FootCompliance {
    /// One period `dt`: updates both feet from their loads `feet` (`None`: not loaded above the
    /// contact threshold) against `reference`. With `enabled` false everything returns to the
    /// planned soles at once.
    pub fn update<const N: usize>(
        &mut self,
        model: &Model<N>,
        p: &ComplianceParams,
        enabled: bool,
        reference: &BodyReference,
        feet: &[Option<FootPressure>; 2],
        dt: f64,
    ) {
        if !enabled || !(dt > 0.0) {
            *self = FootCompliance::default();
            return;
        }
        for side in Side::BOTH {
            let i = side.index();
            let sole = reference.sole(side);
            if !sole.z.is_finite() {
                continue;
            }
            let in_air = sole.z > ON_GROUND_M;
            let loaded = feet[i];
            self.update_tilt(model, p, side, reference, in_air, loaded, dt);
            // Landing hold.
            let descending = in_air && sole.z < self.last_z[i];
            match self.hold[i] {
                Some(h) if in_air => self.lift[i] = (h - sole.z).max(0.0),
                None if p.landing_hold && descending && loaded.is_some() => {
                    self.hold[i] = Some(sole.z + self.lift[i]);
                }
                _ => {
                    self.hold[i] = None;
                    self.lift[i] -= self.lift[i] * (dt / p.landing_release.max(dt));
                }
            }
            self.last_z[i] = sole.z;
        }
        self.update_force_difference(p, reference, feet, dt);
    }

    /// The force difference control.
    fn update_force_difference(
        &mut self,
        p: &ComplianceParams,
        reference: &BodyReference,
        feet: &[Option<FootPressure>; 2],
        dt: f64,
    ) {
        let mut rate = -self.height_difference / p.force_leak.max(dt);
        if p.force_gain > 0.0
            && let [Some(l), Some(r)] = feet
        {
            // Each foot's centre of pressure on its planned sole.
            let on_sole = |side: Side, f: &FootPressure| {
                let g = reference
                    .sole(side)
                    .ground()
                    .compose(f.cop[0], f.cop[1], 0.0);
                [g.x, g.y]
            };
            let (cl, cr) = (on_sole(Side::Left, l), on_sole(Side::Right, r));
            let d = [cl[0] - cr[0], cl[1] - cr[1]];
            let e = [reference.zmp[0] - cr[0], reference.zmp[1] - cr[1]];
            let dd = d[0] * d[0] + d[1] * d[1];
            if dd > 1e-12 {
                let alpha = ((e[0] * d[0] + e[1] * d[1]) / dd).clamp(0.0, 1.0);
                let total = l.normal + r.normal;
                rate += p.force_gain * ((l.normal - r.normal) - (2.0 * alpha - 1.0) * total);
            }
        }
        let max = p.force_max.abs();
        let v = (self.height_difference + dt * rate).max(-max).min(max);
        if v.is_finite() {
            self.height_difference = v;
        }
    }

    /// The ankle tilt of one foot.
    #[allow(clippy::too_many_arguments)]
    fn update_tilt<const N: usize>(
        &mut self,
        model: &Model<N>,
        p: &ComplianceParams,
        side: Side,
        reference: &BodyReference,
        in_air: bool,
        loaded: Option<FootPressure>,
        dt: f64,
    ) {
        let i = side.index();
        let leak = p.ankle_leak.max(dt);
        let mut rate = [-self.tilt[i][0] / leak, -self.tilt[i][1] / leak];
        if p.ankle_gain > 0.0
            && let Some(f) = loaded
        {
            let planned = if in_air {
                [0.0, 0.0]
            } else {
                planned_cop(model, side, reference, p.ankle_margin)
            };
            // M − M_planned: roll from y, pitch from x (see the module's header).
            rate[0] += p.ankle_gain * f.normal * (f.cop[1] - planned[1]);
            rate[1] -= p.ankle_gain * f.normal * (f.cop[0] - planned[0]);
        }
        let max = p.ankle_max.abs();
        for (t, r) in self.tilt[i].iter_mut().zip(rate) {
            let v = (*t + dt * r).max(-max).min(max);
            if v.is_finite() {
                *t = v;
            }
        }
    }

    /// The commanded soles (left, right; world): the planned soles of `reference`, raised or
    /// lowered and tilted about their centres.
    pub fn soles(&self, reference: &BodyReference) -> [Isometry3<f64>; 2] {
        Side::BOTH.map(|side| {
            let i = side.index();
            let half = match side {
                Side::Left => 0.5 * self.height_difference,
                Side::Right => -0.5 * self.height_difference,
            };
            let tilt = UnitQuaternion::from_euler_angles(self.tilt[i][0], self.tilt[i][1], 0.0);
            Translation3::new(0.0, 0.0, self.lift[i] + half) * reference.sole(side).iso() * tilt
        })
    }
}

/// A foot's planned share of the reference ZMP: the reference ZMP in the frame of the foot's
/// planned sole, clamped into its sole rectangle shrunk by `margin` (to the rectangle's centre
/// line where the margin leaves nothing), m.
pub fn planned_cop<const N: usize>(
    model: &Model<N>,
    side: Side,
    reference: &BodyReference,
    margin: f64,
) -> [f64; 2] {
    let r = &model.params.sole;
    let (x, y) = reference
        .sole(side)
        .ground()
        .to_local(reference.zmp[0], reference.zmp[1]);
    // y towards the left: the left sole's outer edge, the right sole's inner edge.
    let (y_min, y_max) = match side {
        Side::Left => (-r.inner, r.outer),
        Side::Right => (-r.outer, r.inner),
    };
    [
        clamp_inside(x, -r.back, r.front, margin),
        clamp_inside(y, y_min, y_max, margin),
    ]
}

/// `v` clamped into `[lo + margin, hi − margin]`, or the interval's middle when that is empty.
fn clamp_inside(v: f64, lo: f64, hi: f64, margin: f64) -> f64 {
    let (a, b) = (lo + margin, hi - margin);
    if a <= b {
        v.clamp(a, b)
    } else {
        0.5 * (lo + hi)
    }
}

//! What the force sensors of a foot read, and the centre of pressure they give.
//!
//! A foot senses its ground reaction in one of two ways ([`FootSensing`]):
//!
//! - **load cells** at the sensor points of robot.toml (`sensor_frames`; H6 has 12 under each
//!   sole plate, Section 6.3: "force sensors distributed at the feet"): one normal force each;
//!   the foot's centre of pressure is their force-weighted mean position;
//! - a **6-axis force/torque sensor** at the sole frame: force and moment; the centre of
//!   pressure on the sole plane is `(−M_y / F_z, M_x / F_z)`.
//!
//! Both give the centre of pressure *in the sole frame*, so a controller can place it on the sole
//! it planned ([`cop_on_planned_soles`]) and compare it with the reference ZMP relative to the
//! feet: a drift of the robot in the world does not move the comparison.
//!
//! For simulators, [`load_cell_forces`] splits a contact force on the sole plate among the load
//! cells as a rigid plate on equal springs does (bolted cells read tension too), so the cells'
//! centre of pressure is the contact's own, exactly.
//!
//! No allocation, no panic.

use nalgebra::{Point3, Vector3};

use crate::leg::{Leg, Side};
use crate::model::{MAX_SENSORS, Model};
use crate::pose::BodyReference;

/// What the sensors of one foot read.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum FootSensing {
    /// Normal forces at the foot's sensor points, N, in the order of robot.toml's
    /// `sensor_frames` (the first `Leg::n_sensors` entries are used). Positive: the ground
    /// pushes the foot up.
    LoadCells([f64; MAX_SENSORS]),
    /// Force (N) and moment (N·m) of the ground on the foot, at the sole frame's origin, in the
    /// sole frame (z up, normal to the sole).
    Wrench {
        /// Force.
        force: [f64; 3],
        /// Moment about the sole frame's origin.
        moment: [f64; 3],
    },
    /// No reading (the foot has no sensor, or the reading was lost).
    #[default]
    None,
}

/// A foot's centre of pressure on its sole plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootPressure {
    /// Centre of pressure in the sole frame (x forward, y left), m.
    pub cop: [f64; 2],
    /// Normal force, N (> 0).
    pub normal: f64,
}

/// The centre of pressure of one foot from its reading, or `None` when the normal force is not
/// above `threshold_n` (or the reading is not finite).
pub fn foot_pressure(leg: &Leg, reading: &FootSensing, threshold_n: f64) -> Option<FootPressure> {
    let (cop, normal) = match reading {
        FootSensing::LoadCells(f) => {
            // The sensor points in the sole frame.
            let to_sole = leg.sole.inverse();
            let (mut sx, mut sy, mut total) = (0.0, 0.0, 0.0);
            for (fi, p) in f.iter().zip(&leg.sensors).take(leg.n_sensors) {
                let s = to_sole * Point3::from(*p);
                sx += fi * s.x;
                sy += fi * s.y;
                total += fi;
            }
            if !(total > 0.0) {
                return None;
            }
            ([sx / total, sy / total], total)
        }
        FootSensing::Wrench { force, moment } => {
            let fz = force[2];
            if !(fz > 0.0) {
                return None;
            }
            ([-moment[1] / fz, moment[0] / fz], fz)
        }
        FootSensing::None => return None,
    };
    let ok = normal > threshold_n && cop[0].is_finite() && cop[1].is_finite() && normal.is_finite();
    ok.then_some(FootPressure { cop, normal })
}

/// The measured ZMP in the frame of the reference: each loaded foot's centre of pressure placed
/// on the sole the reference planned for it, the feet weighted by their normal forces. `None`
/// when no foot carries more than `threshold_n`.
pub fn cop_on_planned_soles<const N: usize>(
    model: &Model<N>,
    reference: &BodyReference,
    feet: &[FootSensing; 2],
    threshold_n: f64,
) -> Option<[f64; 2]> {
    let pressures =
        Side::BOTH.map(|side| foot_pressure(model.leg(side), &feet[side.index()], threshold_n));
    zmp_on_planned_soles(reference, &pressures)
}

/// [`cop_on_planned_soles`] from the feet's centres of pressure (left, right; `None`: not
/// loaded).
pub fn zmp_on_planned_soles(
    reference: &BodyReference,
    pressures: &[Option<FootPressure>; 2],
) -> Option<[f64; 2]> {
    let (mut x, mut y, mut total) = (0.0, 0.0, 0.0);
    for side in Side::BOTH {
        let Some(p) = pressures[side.index()] else {
            continue;
        };
        let w = reference
            .sole(side)
            .ground()
            .compose(p.cop[0], p.cop[1], 0.0);
        x += p.normal * w.x;
        y += p.normal * w.y;
        total += p.normal;
    }
    (total > 0.0).then(|| [x / total, y / total])
}

/// The forces the load cells of `leg` read for a force of `normal` N pushing the sole plate
/// up at `point` (foot-link frame): the split of a rigid plate on equal springs,
/// `f_i = F (1/n + (p − c)ᵀ S⁻¹ (s_i − c))` with `c` the cells' centroid and
/// `S = Σ (s_i − c)(s_i − c)ᵀ` (in the sole plane). The forces sum to `F` and their centre of
/// pressure is `p`; a cell may read tension when `p` lies outside the cells' kern. The forces
/// are added to `out`. Nothing is added for a leg with fewer than three cells or cells on a line.
pub fn load_cell_forces(
    leg: &Leg,
    point: &Vector3<f64>,
    normal: f64,
    out: &mut [f64; MAX_SENSORS],
) {
    let n = leg.n_sensors.min(MAX_SENSORS);
    if n < 3 || !normal.is_finite() {
        return;
    }
    let to_sole = leg.sole.inverse();
    let mut s = [[0.0; 2]; MAX_SENSORS];
    let (mut cx, mut cy) = (0.0, 0.0);
    for (k, p) in leg.sensors.iter().take(n).enumerate() {
        let q = to_sole * Point3::from(*p);
        s[k] = [q.x, q.y];
        cx += q.x;
        cy += q.y;
    }
    let (cx, cy) = (cx / n as f64, cy / n as f64);
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for v in s.iter().take(n) {
        let (dx, dy) = (v[0] - cx, v[1] - cy);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    let det = sxx * syy - sxy * sxy;
    if !(det > 1e-18 * (sxx + syy) * (sxx + syy)) {
        return;
    }
    let pp = to_sole * Point3::from(*point);
    let (px, py) = (pp.x - cx, pp.y - cy);
    // a = S⁻¹ (p − c)
    let ax = (syy * px - sxy * py) / det;
    let ay = (-sxy * px + sxx * py) / det;
    for (o, v) in out.iter_mut().zip(&s).take(n) {
        *o += normal * (1.0 / n as f64 + ax * (v[0] - cx) + ay * (v[1] - cy));
    }
}

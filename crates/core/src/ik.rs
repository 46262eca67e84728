//! Inverse kinematics of one 6-DOF leg: from the torso pose and a target sole pose (both in the
//! world frame) to the six leg joint angles.
//!
//! - **Analytic** ([`LegAnalytic`] legs, such as H6): hip yaw/roll/pitch axes meet in one point,
//!   ankle pitch/roll meet in one point, thigh and shank lie in the sagittal plane. With `r` the
//!   hip point seen from the ankle in the foot frame, `t`, `s` the thigh and shank (x, z) vectors:
//!   - knee: `|t + Ry(q4) s| = |r|`, so `q4 = φ + acos((|r|² − |t|² − |s|²) / (2|t||s|))`, with
//!     `φ = atan2(t_x s_z − t_z s_x, t_x s_x + t_z s_z)`;
//!   - ankle roll `q6 = atan2(r_y, r_z)`; ankle pitch `q5 = β(Ry(−q4) t + s) − β(−r_x, −√(r_y² + r_z²))`
//!     with `β(v) = atan2(v_x, v_z)`;
//!   - hip: `Rz(q1) Rx(q2) Ry(q3) = R_torsoᵀ R_foot Rx(−q6) Ry(−q4 − q5)`, read off the matrix.
//!
//!   Joints whose axis is the negative unit axis (a mirrored leg) take the negated angle.
//! - **Numerical** (any other 6-DOF leg): damped least squares on fixed-size 6×6 matrices from a
//!   seed, at most [`MAX_ITERATIONS`] iterations.
//!
//! Both check the result against the joint limits. No NaN ever leaves this module: an
//! unreachable target or a limit violation is an [`IkError`].

use nalgebra::{Isometry3, Matrix3, Matrix6, UnitQuaternion, Vector3, Vector6};

use crate::kinematics::joint_transform;
use crate::math::{rot_x, rot_y};
use crate::model::{JointKind, LegAnalytic, Model, Side, iso_finite};

/// Iteration cap of the numerical solver.
pub const MAX_ITERATIONS: usize = 100;

/// Position tolerance of the numerical solver, m (and rad for the orientation).
pub const NUMERICAL_TOLERANCE: f64 = 1e-12;

/// Which solver produced a solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IkMethod {
    /// Closed form (see the module docs).
    Analytic,
    /// Damped least squares.
    Numerical,
}

/// Why a leg target has no solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IkError {
    /// The torso pose or the target contains NaN or infinity.
    NotFinite,
    /// The ankle is farther from (or closer to) the hip than the leg can reach.
    OutOfReach {
        /// Hip-to-ankle distance asked for, m.
        distance: f64,
        /// Shortest reachable distance, m.
        min: f64,
        /// Longest reachable distance, m.
        max: f64,
    },
    /// A solution exists only outside a joint's limits.
    JointLimit {
        /// Leg joint index 0..6 (hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll).
        joint: usize,
        /// The angle the target needs, rad.
        angle: f64,
        /// Lower limit, rad.
        lower: f64,
        /// Upper limit, rad.
        upper: f64,
    },
    /// The numerical solver did not converge.
    NoConvergence {
        /// Remaining pose error (position m + orientation rad), Euclidean norm.
        residual: f64,
    },
}

impl core::fmt::Display for IkError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            IkError::NotFinite => write!(f, "the torso pose or the sole target is not finite"),
            IkError::OutOfReach { distance, min, max } => write!(
                f,
                "hip-to-ankle distance {:.1} mm is outside the reach {:.1}..{:.1} mm",
                distance * 1e3,
                min * 1e3,
                max * 1e3
            ),
            IkError::JointLimit {
                joint,
                angle,
                lower,
                upper,
            } => write!(
                f,
                "leg joint {joint} would need {:.2}°, outside its limits {:.2}°..{:.2}°",
                angle.to_degrees(),
                lower.to_degrees(),
                upper.to_degrees()
            ),
            IkError::NoConvergence { residual } => {
                write!(f, "numerical IK did not converge (residual {residual:.3e})")
            }
        }
    }
}

impl core::error::Error for IkError {}

/// Joint angles of the `side` leg that put its sole frame at `sole` (world) with the torso at
/// `torso` (world). Uses the analytic solver when the leg allows it, otherwise the numerical one
/// started at `seed`.
pub fn leg_ik<const N: usize>(
    model: &Model<N>,
    side: Side,
    torso: &Isometry3<f64>,
    sole: &Isometry3<f64>,
    seed: &[f64; 6],
) -> Result<([f64; 6], IkMethod), IkError> {
    if !iso_finite(torso) || !iso_finite(sole) {
        return Err(IkError::NotFinite);
    }
    match model.leg(side).analytic {
        Some(geom) => {
            let q = analytic(model, side, &geom, torso, sole)?;
            Ok((q, IkMethod::Analytic))
        }
        None => numerical(model, side, torso, sole, seed).map(|q| (q, IkMethod::Numerical)),
    }
}

fn limits<const N: usize>(model: &Model<N>, side: Side) -> [(f64, f64); 6] {
    let leg = model.leg(side);
    let mut out = [(0.0, 0.0); 6];
    for (k, o) in out.iter_mut().enumerate() {
        if let JointKind::Revolute { lower, upper, .. } = model.link(leg.links[k]).joint {
            *o = (lower, upper);
        }
    }
    out
}

fn check_limits(q: &[f64; 6], lim: &[(f64, f64); 6]) -> Result<(), IkError> {
    for k in 0..6 {
        let (lower, upper) = lim[k];
        if !(q[k] >= lower && q[k] <= upper) {
            return Err(IkError::JointLimit {
                joint: k,
                angle: q[k],
                lower,
                upper,
            });
        }
    }
    Ok(())
}

fn analytic<const N: usize>(
    model: &Model<N>,
    side: Side,
    g: &LegAnalytic,
    torso: &Isometry3<f64>,
    sole: &Isometry3<f64>,
) -> Result<[f64; 6], IkError> {
    let r_torso: Matrix3<f64> = torso.rotation.to_rotation_matrix().into_inner();
    let r_foot: Matrix3<f64> = sole.rotation.to_rotation_matrix().into_inner();
    let p_ankle = sole.translation.vector - r_foot * g.sole;
    let p_hip = torso.translation.vector + r_torso * g.hip;
    let r = r_foot.transpose() * (p_hip - p_ankle);
    let (a, b) = (g.lengths.thigh, g.lengths.shank);
    let d = r.norm();
    let cos_knee = (d * d - a * a - b * b) / (2.0 * a * b);
    let reach = IkError::OutOfReach {
        distance: d,
        min: (a - b).abs(),
        max: a + b,
    };
    if !(cos_knee.abs() <= 1.0 + 1e-12) || r.y == 0.0 && r.z == 0.0 {
        return Err(reach);
    }
    let phi = g.lengths.phi;
    let bend = libm::acos(cos_knee.clamp(-1.0, 1.0));
    let lim = limits(model, side);
    // Knee-forward branch first; the other branch only if the first breaks a limit.
    let mut first_err = None;
    for q4 in [phi + bend, phi - bend] {
        let q = solve_rest(g, &r_torso, &r_foot, &r, q4);
        match check_limits(&q, &lim) {
            Ok(()) => return Ok(q),
            Err(e) => {
                first_err.get_or_insert(e);
            }
        }
    }
    Err(first_err.unwrap_or(reach))
}

/// Given the knee angle, the ankle and hip angles in closed form; returns signed joint values.
fn solve_rest(
    g: &LegAnalytic,
    r_torso: &Matrix3<f64>,
    r_foot: &Matrix3<f64>,
    r: &Vector3<f64>,
    q4: f64,
) -> [f64; 6] {
    let (t, s) = (g.thigh, g.shank);
    let (sn, cs) = (libm::sin(-q4), libm::cos(-q4));
    let w = [cs * t[0] + sn * t[1] + s[0], -sn * t[0] + cs * t[1] + s[1]];
    let q6 = libm::atan2(r.y, r.z);
    let u = [-r.x, -libm::hypot(r.y, r.z)];
    let q5 = crate::math::wrap_angle(libm::atan2(w[0], w[1]) - libm::atan2(u[0], u[1]));
    let m = r_torso.transpose() * r_foot * rot_x(-q6) * rot_y(-(q4 + q5));
    let q2 = libm::asin(m[(2, 1)].clamp(-1.0, 1.0));
    let q1 = libm::atan2(-m[(0, 1)], m[(1, 1)]);
    let q3 = libm::atan2(-m[(2, 0)], m[(2, 2)]);
    let raw = [q1, q2, q3, q4, q5, q6];
    let mut q = [0.0; 6];
    for k in 0..6 {
        q[k] = g.signs[k] * raw[k];
    }
    q
}

/// World pose of the `side` sole and the world joint frames of the leg, for joint angles `q`.
pub fn leg_fk<const N: usize>(
    model: &Model<N>,
    side: Side,
    torso: &Isometry3<f64>,
    q: &[f64; 6],
) -> (Isometry3<f64>, [Isometry3<f64>; 6]) {
    let leg = model.leg(side);
    let mut frames = [Isometry3::identity(); 6];
    let mut pose = *torso;
    for k in 0..6 {
        let l = model.link(leg.links[k]);
        frames[k] = pose * l.origin;
        pose *= joint_transform(&l.origin, &l.joint, q[k]);
    }
    (pose * leg.sole, frames)
}

/// Damped-least-squares IK from `seed` (any 6-DOF leg). Public so that tests and users can
/// compare it with the analytic solver.
pub fn numerical<const N: usize>(
    model: &Model<N>,
    side: Side,
    torso: &Isometry3<f64>,
    sole: &Isometry3<f64>,
    seed: &[f64; 6],
) -> Result<[f64; 6], IkError> {
    if !iso_finite(torso) || !iso_finite(sole) || !seed.iter().all(|v| v.is_finite()) {
        return Err(IkError::NotFinite);
    }
    let leg = model.leg(side);
    let mut axes = [Vector3::zeros(); 6];
    for (k, a) in axes.iter_mut().enumerate() {
        if let JointKind::Revolute { axis, .. } = model.link(leg.links[k]).joint {
            *a = axis;
        }
    }
    let mut q = *seed;
    let mut residual = f64::INFINITY;
    for _ in 0..MAX_ITERATIONS {
        let (pose, frames) = leg_fk(model, side, torso, &q);
        let e = pose_error(sole, &pose);
        residual = e.norm();
        if residual < NUMERICAL_TOLERANCE {
            let lim = limits(model, side);
            for v in q.iter_mut() {
                *v = crate::math::wrap_angle(*v);
            }
            check_limits(&q, &lim)?;
            return Ok(q);
        }
        let mut j = Matrix6::zeros();
        for k in 0..6 {
            let z = frames[k].rotation * axes[k];
            let o = frames[k].translation.vector;
            let v = z.cross(&(pose.translation.vector - o));
            j.fixed_view_mut::<3, 1>(0, k).copy_from(&v);
            j.fixed_view_mut::<3, 1>(3, k).copy_from(&z);
        }
        // Damping grows with the error: fast near the solution, safe near singularities.
        let lambda = (1e-3 * residual).min(1e-2);
        let lambda2 = lambda * lambda;
        // dq = Jᵀ (J Jᵀ + λ² I)⁻¹ e: the matrix is symmetric positive definite (positive
        // semi-definite plus λ² I), so a Cholesky solve, about a fifth of a general inverse's
        // work; it fails only when λ² is lost to rounding at a singular J.
        let a = j * j.transpose() + Matrix6::identity() * lambda2;
        let Some(chol) = a.cholesky() else { break };
        let dq: Vector6<f64> = j.transpose() * chol.solve(&e);
        for k in 0..6 {
            q[k] += dq[k];
        }
        if !q.iter().all(|v| v.is_finite()) {
            break;
        }
    }
    Err(IkError::NoConvergence { residual })
}

/// Twist error (position; rotation vector) from `actual` to `target`, world frame.
fn pose_error(target: &Isometry3<f64>, actual: &Isometry3<f64>) -> Vector6<f64> {
    let dp = target.translation.vector - actual.translation.vector;
    let dr: UnitQuaternion<f64> = target.rotation * actual.rotation.inverse();
    let w = dr.scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, w.x, w.y, w.z)
}

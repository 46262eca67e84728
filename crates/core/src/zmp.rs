//! The zero moment point (ZMP): the whole-body ZMP of a multibody motion, Eq. (1)–(2) of the
//! paper, and the cart-table ZMP of a single mass.
//!
//! Eq. (1) balances the moments about the ZMP `p = (x_p, y_p, 0)`:
//! `Σ { m_i (r_i − p) × r̈_i + L̇_i } = Σ m_i (r_i − p) × G + T` with `T_x = T_y = 0`. Solved for
//! `p`, with `L̇_i = I_i ω̇_i + ω_i × I_i ω_i` the rate of the body's angular momentum about its CoM
//! (world frame, `I_i = R_i I_local R_iᵀ`):
//!
//! ```text
//! x_p = (Σ m_i (z̈_i + g) x_i − Σ m_i z_i ẍ_i − Σ L̇_iy) / Σ m_i (z̈_i + g)
//! y_p = (Σ m_i (z̈_i + g) y_i − Σ m_i z_i ÿ_i + Σ L̇_ix) / Σ m_i (z̈_i + g)
//! ```
//!
//! **Note on Eq. (2) as printed**: it carries the `I·ω̇` terms with the opposite sign to Eq. (1)
//! (`+ (0,1,0)ᵀ I ω̇` in the numerator of `x_p` over `−Σ m (z̈ + g)`, i.e. `+L̇_y`, and `−L̇_x` in
//! `y_p`). We follow Eq. (1), which is the physics (the test `rigid_body_analytic` checks it against
//! the moment balance of one rotating body). The paper also omits the gyroscopic term
//! `ω × I ω`; we keep it, since it is the exact `L̇` of a rigid body.
//!
//! Derivatives come from central finite differences at the motion's sample period `dt`:
//! `r̈ ≈ (r_{k+1} − 2 r_k + r_{k−1}) / dt²`, `ω_{k±½} = log(R_{k±1} R_kᵀ) / dt` (world frame),
//! `ω_k ≈ (ω_{k+½} + ω_{k−½}) / 2`, `ω̇_k ≈ (ω_{k+½} − ω_{k−½}) / dt`.

use nalgebra::{Isometry3, Matrix3, Point3, UnitQuaternion, Vector2, Vector3};

use crate::GRAVITY;
use crate::kinematics::LinkPoses;
use crate::model::Model;

/// Why a ZMP cannot be computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ZmpError {
    /// The vertical load `Σ m (z̈ + g)` is not positive: the robot is in free fall or flying,
    /// and no ZMP exists.
    NoVerticalLoad {
        /// `Σ m (z̈ + g)`, N.
        load: f64,
    },
    /// The sample period is not a finite positive number.
    BadPeriod,
    /// An input or the result is NaN or infinite.
    NotFinite,
}

impl core::fmt::Display for ZmpError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ZmpError::NoVerticalLoad { load } => {
                write!(
                    f,
                    "no ZMP: the vertical load Σm(z̈+g) = {load:.3} N is not positive"
                )
            }
            ZmpError::BadPeriod => write!(f, "the sample period must be finite and > 0"),
            ZmpError::NotFinite => write!(f, "a ZMP input or result is not finite"),
        }
    }
}

impl core::error::Error for ZmpError {}

/// Sums of Eq. (1) over bodies; [`ZmpSum::zmp`] solves for the ZMP.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ZmpSum {
    /// `Σ m (z̈ + g) x − Σ m z ẍ − Σ L̇_y`.
    pub num_x: f64,
    /// `Σ m (z̈ + g) y − Σ m z ÿ + Σ L̇_x`.
    pub num_y: f64,
    /// `Σ m (z̈ + g)`.
    pub den: f64,
    /// `Σ m g`, the static weight, N: the scale for deciding that there is no vertical load.
    pub weight: f64,
}

/// Below this fraction of the static weight the vertical load counts as zero (free fall): the
/// sums carry rounding of order 1e-12 of the weight, and a ZMP from such a load is meaningless.
pub const MIN_LOAD_FRACTION: f64 = 1e-6;

impl ZmpSum {
    /// Adds one body of mass `m` with CoM position `c`, CoM acceleration `a`, and rate of angular
    /// momentum about its CoM `ldot` (all world frame).
    pub fn add(&mut self, m: f64, c: &Vector3<f64>, a: &Vector3<f64>, ldot: &Vector3<f64>) {
        let fz = m * (a.z + GRAVITY);
        self.num_x += fz * c.x - m * c.z * a.x - ldot.y;
        self.num_y += fz * c.y - m * c.z * a.y + ldot.x;
        self.den += fz;
        self.weight += m * GRAVITY;
    }

    /// The ZMP on the ground plane z = 0.
    pub fn zmp(&self) -> Result<Vector2<f64>, ZmpError> {
        if !(self.num_x.is_finite() && self.num_y.is_finite() && self.den.is_finite()) {
            return Err(ZmpError::NotFinite);
        }
        if !(self.den > MIN_LOAD_FRACTION * self.weight) {
            return Err(ZmpError::NoVerticalLoad { load: self.den });
        }
        Ok(Vector2::new(self.num_x / self.den, self.num_y / self.den))
    }
}

/// Rate of angular momentum `I ω̇ + ω × I ω` of a body from three consecutive orientations.
pub fn angular_momentum_rate(
    rot: [&UnitQuaternion<f64>; 3],
    inertia_local: &Matrix3<f64>,
    dt: f64,
) -> Vector3<f64> {
    let w0 = half_step_rate(rot[0], rot[1], dt);
    let w1 = half_step_rate(rot[1], rot[2], dt);
    angular_momentum_rate_between(&w0, &w1, rot[1], inertia_local, dt)
}

/// A body's angular velocity between two consecutive orientations `dt` apart,
/// `ω_{k+½} = log(R_{k+1} R_kᵀ) / dt` (world frame).
///
/// For the quaternion `(w, v)` of `R_{k+1} R_kᵀ` (`w ≥ 0`, the shorter way round) the log is
/// `2 atan(x) / x · v / w` with `x = |v| / w = tan(θ / 2)`. Between two samples a body turns
/// by far less than 0.02 rad (20 rad/s at 1 ms), `x² < 1e-4`, and there the series
/// `atan(x) / x = 1 − x²/3 + x⁴/5 − x⁶/7` is exact to double precision (the next term is below
/// 1.2e-17): no square root, no arc tangent. Larger turns take the general log.
pub fn half_step_rate(r0: &UnitQuaternion<f64>, r1: &UnitQuaternion<f64>, dt: f64) -> Vector3<f64> {
    let q = r1 * r0.inverse();
    let (w, v) = if q.w < 0.0 {
        (-q.w, -q.imag())
    } else {
        (q.w, q.imag())
    };
    let x2 = v.norm_squared() / (w * w);
    if x2 < 1e-4 {
        let atan_over_x = 1.0 - x2 * (1.0 / 3.0 - x2 * (0.2 - x2 / 7.0));
        v * (2.0 * atan_over_x / (w * dt))
    } else {
        q.scaled_axis() / dt
    }
}

/// [`angular_momentum_rate`] at orientation `rot` from the half-step rates `w0 = ω_{k−½}` and
/// `w1 = ω_{k+½}` either side of it ([`half_step_rate`]).
pub fn angular_momentum_rate_between(
    w0: &Vector3<f64>,
    w1: &Vector3<f64>,
    rot: &UnitQuaternion<f64>,
    inertia_local: &Matrix3<f64>,
    dt: f64,
) -> Vector3<f64> {
    let w = 0.5 * (w0 + w1);
    let wdot = (w1 - w0) / dt;
    // `R (I Rᵀω̇ + Rᵀω × I Rᵀω)`, which is `I_w ω̇ + ω × I_w ω` with `I_w = R I Rᵀ`, in five
    // matrix-vector products instead of two matrix products and two matrix-vector products.
    let r: Matrix3<f64> = rot.to_rotation_matrix().into_inner();
    let (wb, ab) = (r.tr_mul(&w), r.tr_mul(&wdot));
    r * (inertia_local * ab + wb.cross(&(inertia_local * wb)))
}

/// CoM acceleration by the central difference of three CoM positions `dt` apart.
fn com_acceleration(c: [&Vector3<f64>; 3], dt: f64) -> Vector3<f64> {
    (c[2] - 2.0 * c[1] + c[0]) / (dt * dt)
}

/// Whole-body ZMP at sample `k` from the link poses at samples `k − 1`, `k`, `k + 1`, sampled
/// every `dt` seconds.
pub fn whole_body_zmp<const N: usize>(
    model: &Model<N>,
    prev: &LinkPoses<N>,
    now: &LinkPoses<N>,
    next: &LinkPoses<N>,
    dt: f64,
) -> Result<Vector2<f64>, ZmpError> {
    zmp_of_poses(
        model,
        [&prev.poses[..], &now.poses[..], &next.poses[..]],
        dt,
    )
}

/// [`whole_body_zmp`] on plain pose slices (each at least `n_links` long).
pub fn zmp_of_poses<const N: usize>(
    model: &Model<N>,
    poses: [&[Isometry3<f64>]; 3],
    dt: f64,
) -> Result<Vector2<f64>, ZmpError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(ZmpError::BadPeriod);
    }
    let n = model.n_links();
    if poses.iter().any(|p| p.len() < n) {
        return Err(ZmpError::NotFinite);
    }
    let mut sum = ZmpSum::default();
    for (i, l) in model.links().enumerate() {
        if l.mass == 0.0 {
            continue;
        }
        let com = Point3::from(l.com);
        let c = [0, 1, 2].map(|k| (poses[k][i] * com).coords);
        let a = com_acceleration([&c[0], &c[1], &c[2]], dt);
        let ldot = angular_momentum_rate(
            [
                &poses[0][i].rotation,
                &poses[1][i].rotation,
                &poses[2][i].rotation,
            ],
            &l.inertia,
            dt,
        );
        sum.add(l.mass, &c[1], &a, &ldot);
    }
    sum.zmp()
}

/// The whole-body ZMP along a motion, one sample at a time: push the link poses of samples
/// 0, 1, 2, … and from the third on each push gives the ZMP of the sample before it.
///
/// Each body's CoM position and its angular velocity between two samples are computed once and
/// kept for the central differences of the next samples ([`zmp_of_poses`] at every sample
/// computes each three and two times). The result is bit for bit [`zmp_of_poses`] of the same
/// three samples: the same operations on the same numbers, in the same order. No allocation:
/// the window lives in the struct (three CoMs, two orientations and two rates per link).
#[derive(Clone, Debug)]
pub struct ZmpTrack<const N: usize> {
    dt: f64,
    /// CoM positions of the last three samples, sample `j` at `j % 3`.
    com: [[Vector3<f64>; N]; 3],
    /// Orientations of the last two samples, sample `j` at `j % 2`.
    rot: [[UnitQuaternion<f64>; N]; 2],
    /// Half-step rates, the one between samples `j` and `j + 1` at `j % 2`.
    rate: [[Vector3<f64>; N]; 2],
    /// Samples pushed.
    pushed: usize,
}

impl<const N: usize> ZmpTrack<N> {
    /// An empty track for samples `dt` seconds apart.
    pub fn new(dt: f64) -> Result<Self, ZmpError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(ZmpError::BadPeriod);
        }
        Ok(ZmpTrack {
            dt,
            com: [[Vector3::zeros(); N]; 3],
            rot: [[UnitQuaternion::identity(); N]; 2],
            rate: [[Vector3::zeros(); N]; 2],
            pushed: 0,
        })
    }

    /// Samples pushed so far.
    pub fn len(&self) -> usize {
        self.pushed
    }

    /// No sample pushed yet.
    pub fn is_empty(&self) -> bool {
        self.pushed == 0
    }

    /// Adds the link poses of the next sample `j`; from `j = 2` on, returns the ZMP of sample
    /// `j − 1`. Poses shorter than the model's links are refused (`NotFinite`, as
    /// [`zmp_of_poses`] does) and not added.
    pub fn push(
        &mut self,
        model: &Model<N>,
        poses: &[Isometry3<f64>],
    ) -> Option<Result<Vector2<f64>, ZmpError>> {
        let n = model.n_links();
        if poses.len() < n {
            return Some(Err(ZmpError::NotFinite));
        }
        let j = self.pushed;
        let (now, before) = (j % 3, (j + 2) % 3);
        for (i, l) in model.links().enumerate() {
            if l.mass == 0.0 {
                continue;
            }
            self.com[now][i] = (poses[i] * Point3::from(l.com)).coords;
            if j >= 1 {
                self.rate[(j + 1) % 2][i] =
                    half_step_rate(&self.rot[(j + 1) % 2][i], &poses[i].rotation, self.dt);
            }
            self.rot[j % 2][i] = poses[i].rotation;
        }
        self.pushed += 1;
        if j < 2 {
            return None;
        }
        let first = (j + 1) % 3;
        let mut sum = ZmpSum::default();
        for (i, l) in model.links().enumerate() {
            if l.mass == 0.0 {
                continue;
            }
            let c = [&self.com[first][i], &self.com[before][i], &self.com[now][i]];
            let a = com_acceleration(c, self.dt);
            let ldot = angular_momentum_rate_between(
                &self.rate[j % 2][i],
                &self.rate[(j + 1) % 2][i],
                &self.rot[(j + 1) % 2][i],
                &l.inertia,
                self.dt,
            );
            sum.add(l.mass, c[1], &a, &ldot);
        }
        Some(sum.zmp())
    }
}

/// ZMP of a single point mass on a table (the cart-table model of Kagami et al., ref. \[7\]):
/// `p = c − z ĉ̈ / (z̈ + g)` for CoM `c`, CoM acceleration `a`.
pub fn cart_table_zmp(c: &Vector3<f64>, a: &Vector3<f64>) -> Result<Vector2<f64>, ZmpError> {
    let mut sum = ZmpSum::default();
    sum.add(1.0, c, a, &Vector3::zeros());
    sum.zmp()
}

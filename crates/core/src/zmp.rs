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
    #[inline]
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
#[inline]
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
#[inline]
pub fn half_step_rate(r0: &UnitQuaternion<f64>, r1: &UnitQuaternion<f64>, dt: f64) -> Vector3<f64> {
    let (rate, series) = terms::half_step(&quat(r0), &quat(r1), dt);
    if series {
        Vector3::from(rate)
    } else {
        general_half_step(r0, r1, dt)
    }
}

/// [`half_step_rate`] by the general log (`q.scaled_axis() / dt`), for a turn too large for
/// the series.
#[cold]
fn general_half_step(r0: &UnitQuaternion<f64>, r1: &UnitQuaternion<f64>, dt: f64) -> Vector3<f64> {
    (r1 * r0.inverse()).scaled_axis() / dt
}

/// [`angular_momentum_rate`] at orientation `rot` from the half-step rates `w0 = ω_{k−½}` and
/// `w1 = ω_{k+½}` either side of it ([`half_step_rate`]).
///
/// `R (I Rᵀω̇ + Rᵀω × I Rᵀω)` with `ω = (w0 + w1) / 2`, `ω̇ = (w1 − w0) / dt`, which is
/// `I_w ω̇ + ω × I_w ω` with `I_w = R I Rᵀ`, in five matrix-vector products instead of two
/// matrix products and two matrix-vector products.
#[inline]
pub fn angular_momentum_rate_between(
    w0: &Vector3<f64>,
    w1: &Vector3<f64>,
    rot: &UnitQuaternion<f64>,
    inertia_local: &Matrix3<f64>,
    dt: f64,
) -> Vector3<f64> {
    Vector3::from(terms::momentum_rate(
        &(*w0).into(),
        &(*w1).into(),
        &quat(rot),
        &rows(inertia_local),
        dt,
    ))
}

/// CoM acceleration by the central difference of three CoM positions `dt` apart.
#[inline]
fn com_acceleration(c: [&Vector3<f64>; 3], dt: f64) -> Vector3<f64> {
    Vector3::from(terms::acceleration(
        &(*c[0]).into(),
        &(*c[1]).into(),
        &(*c[2]).into(),
        dt,
    ))
}

/// A unit quaternion's coordinates `[i, j, k, w]`.
#[inline]
fn quat(q: &UnitQuaternion<f64>) -> [f64; 4] {
    q.coords.into()
}

/// A matrix row by row.
#[inline]
fn rows(m: &Matrix3<f64>) -> [f64; 9] {
    [
        m[(0, 0)],
        m[(0, 1)],
        m[(0, 2)],
        m[(1, 0)],
        m[(1, 1)],
        m[(1, 2)],
        m[(2, 0)],
        m[(2, 1)],
        m[(2, 2)],
    ]
}

/// The terms of Eq. (1) on plain numbers: vectors `[x, y, z]`, quaternions `[i, j, k, w]`,
/// matrices row by row. Each function does the operations nalgebra does for the expression
/// its doc writes, in nalgebra's order (a quaternion product term by term as
/// `Quaternion × Quaternion` writes it, `v × p` as `Vector3::cross`, a matrix times a vector
/// row by row as `(a₀ x₀ + a₁ x₁) + a₂ x₂`, as its `gemv` sums the columns, `Rᵀ x` column by
/// column as `dot` sums, `|v|²` as `(x² + y²) + z²`): the public functions of the module are
/// these, and [`ZmpTrack`] runs them over all bodies side by side, where the compiler can do
/// two bodies in one instruction. `crates/core/tests/it/zmp.rs` checks them bit for bit
/// against the nalgebra expressions.
mod terms {
    /// `a × b`.
    #[inline(always)]
    pub(super) fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }

    /// `q p` for the unit quaternion `q = (v, w)`: `t = 2 (v × p)`, `t w + v × t + p`
    /// (nalgebra's `UnitQuaternion × Vector3`).
    #[inline(always)]
    pub(super) fn rotate(q: &[f64; 4], p: &[f64; 3]) -> [f64; 3] {
        let v = [q[0], q[1], q[2]];
        let c = cross(&v, p);
        let t = [c[0] * 2.0, c[1] * 2.0, c[2] * 2.0];
        let u = cross(&v, &t);
        [
            t[0] * q[3] + u[0] + p[0],
            t[1] * q[3] + u[1] + p[1],
            t[2] * q[3] + u[2] + p[2],
        ]
    }

    /// `r1 r0⁻¹` (the inverse of a unit quaternion is its conjugate).
    #[inline(always)]
    pub(super) fn between(r0: &[f64; 4], r1: &[f64; 4]) -> [f64; 4] {
        let a = r1;
        let b = [-r0[0], -r0[1], -r0[2], r0[3]];
        [
            a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
            a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
            a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
            a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2],
        ]
    }

    /// [`super::half_step_rate`] by the series, and whether the series holds (`x² < 1e-4`;
    /// where it does not, the rate is to be taken by the general log).
    #[inline(always)]
    pub(super) fn half_step(r0: &[f64; 4], r1: &[f64; 4], dt: f64) -> ([f64; 3], bool) {
        let q = between(r0, r1);
        let (w, v) = if q[3] < 0.0 {
            (-q[3], [-q[0], -q[1], -q[2]])
        } else {
            (q[3], [q[0], q[1], q[2]])
        };
        let x2 = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) / (w * w);
        let atan_over_x = 1.0 - x2 * (1.0 / 3.0 - x2 * (0.2 - x2 / 7.0));
        let s = 2.0 * atan_over_x / (w * dt);
        ([v[0] * s, v[1] * s, v[2] * s], x2 < 1e-4)
    }

    /// The rotation matrix of the unit quaternion `q` (nalgebra's `to_rotation_matrix`), row
    /// by row.
    #[inline(always)]
    pub(super) fn matrix(q: &[f64; 4]) -> [f64; 9] {
        let (i, j, k, w) = (q[0], q[1], q[2], q[3]);
        let ww = w * w;
        let ii = i * i;
        let jj = j * j;
        let kk = k * k;
        let ij = i * j * 2.0;
        let wk = w * k * 2.0;
        let wj = w * j * 2.0;
        let ik = i * k * 2.0;
        let jk = j * k * 2.0;
        let wi = w * i * 2.0;
        [
            ww + ii - jj - kk,
            ij - wk,
            wj + ik,
            wk + ij,
            ww - ii + jj - kk,
            jk - wi,
            ik - wj,
            wi + jk,
            ww - ii - jj + kk,
        ]
    }

    /// `m x`.
    #[inline(always)]
    pub(super) fn mul(m: &[f64; 9], x: &[f64; 3]) -> [f64; 3] {
        [
            m[0] * x[0] + m[1] * x[1] + m[2] * x[2],
            m[3] * x[0] + m[4] * x[1] + m[5] * x[2],
            m[6] * x[0] + m[7] * x[1] + m[8] * x[2],
        ]
    }

    /// `mᵀ x`.
    #[inline(always)]
    pub(super) fn tr_mul(m: &[f64; 9], x: &[f64; 3]) -> [f64; 3] {
        [
            m[0] * x[0] + m[3] * x[1] + m[6] * x[2],
            m[1] * x[0] + m[4] * x[1] + m[7] * x[2],
            m[2] * x[0] + m[5] * x[1] + m[8] * x[2],
        ]
    }

    /// [`super::angular_momentum_rate_between`]: `R (I Rᵀω̇ + Rᵀω × I Rᵀω)`.
    #[inline(always)]
    pub(super) fn momentum_rate(
        w0: &[f64; 3],
        w1: &[f64; 3],
        rot: &[f64; 4],
        inertia: &[f64; 9],
        dt: f64,
    ) -> [f64; 3] {
        let w = [
            0.5 * (w0[0] + w1[0]),
            0.5 * (w0[1] + w1[1]),
            0.5 * (w0[2] + w1[2]),
        ];
        let wdot = [
            (w1[0] - w0[0]) / dt,
            (w1[1] - w0[1]) / dt,
            (w1[2] - w0[2]) / dt,
        ];
        let r = matrix(rot);
        let (wb, ab) = (tr_mul(&r, &w), tr_mul(&r, &wdot));
        let iab = mul(inertia, &ab);
        let c = cross(&wb, &mul(inertia, &wb));
        mul(&r, &[iab[0] + c[0], iab[1] + c[1], iab[2] + c[2]])
    }

    /// `(c2 − 2 c1 + c0) / dt²`.
    #[inline(always)]
    pub(super) fn acceleration(c0: &[f64; 3], c1: &[f64; 3], c2: &[f64; 3], dt: f64) -> [f64; 3] {
        let d = dt * dt;
        [
            (c2[0] - 2.0 * c1[0] + c0[0]) / d,
            (c2[1] - 2.0 * c1[1] + c0[1]) / d,
            (c2[2] - 2.0 * c1[2] + c0[2]) / d,
        ]
    }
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
/// the window lives in the struct (three CoMs, two orientations and two rates per body).
///
/// A track belongs to one model: the bodies with mass (their links, masses, CoMs and inertias)
/// are read from the model of the first push. The window keeps each quantity's components for
/// all bodies side by side (`[component][body]`), so that each step of a push (the CoMs, the
/// rates, the terms of the sums) is one loop over the bodies that the compiler can run two
/// bodies at a time; the sums then add the bodies' terms in link order, as [`zmp_of_poses`]
/// does.
#[derive(Clone, Debug)]
pub struct ZmpTrack<const N: usize> {
    dt: f64,
    /// Bodies with mass, in link order: how many.
    bodies: usize,
    /// Each body's link index.
    link: [usize; N],
    /// Each body's mass, kg.
    mass: [f64; N],
    /// Each body's CoM in its link frame.
    com_local: [[f64; N]; 3],
    /// Each body's inertia about its CoM in its link frame, row by row.
    inertia: [[f64; N]; 9],
    /// The positions of the link frames of the last sample.
    origin: [[f64; N]; 3],
    /// CoM positions of the last three samples, sample `j` at `j % 3`.
    com: [[[f64; N]; 3]; 3],
    /// Orientations `[i, j, k, w]` of the last two samples, sample `j` at `j % 2`.
    rot: [[[f64; N]; 4]; 2],
    /// Half-step rates, the one between samples `j` and `j + 1` at `j % 2`.
    rate: [[[f64; N]; 3]; 2],
    /// Whether the series of the half-step rate held, per body (the last rates).
    series: [bool; N],
    /// The CoM accelerations and the rates of angular momentum of the last ZMP.
    acc: [[f64; N]; 3],
    /// See `acc`.
    ldot: [[f64; N]; 3],
    /// Samples pushed.
    pushed: usize,
}

impl<const N: usize> Default for ZmpTrack<N> {
    /// An empty track for samples a second apart ([`ZmpTrack::restart`] gives it a motion's
    /// period).
    fn default() -> Self {
        ZmpTrack {
            dt: 1.0,
            bodies: 0,
            link: [0; N],
            mass: [0.0; N],
            com_local: [[0.0; N]; 3],
            inertia: [[0.0; N]; 9],
            origin: [[0.0; N]; 3],
            com: [[[0.0; N]; 3]; 3],
            rot: [[[0.0; N]; 4]; 2],
            rate: [[[0.0; N]; 3]; 2],
            series: [true; N],
            acc: [[0.0; N]; 3],
            ldot: [[0.0; N]; 3],
            pushed: 0,
        }
    }
}

impl<const N: usize> ZmpTrack<N> {
    /// An empty track for samples `dt` seconds apart.
    pub fn new(dt: f64) -> Result<Self, ZmpError> {
        let mut track = Self::default();
        track.restart(dt)?;
        Ok(track)
    }

    /// Empties the track for a new motion sampled every `dt` seconds, as [`ZmpTrack::new`] makes
    /// one (without making the window again: every slot is written before it is read, and the
    /// bodies are read again at the first push). A bad period leaves the track as it was.
    pub fn restart(&mut self, dt: f64) -> Result<(), ZmpError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(ZmpError::BadPeriod);
        }
        self.dt = dt;
        self.pushed = 0;
        Ok(())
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
    // `b` indexes the window's parallel per-body arrays (components side by side) at once.
    #[allow(clippy::needless_range_loop)]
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
        if j == 0 {
            self.read_bodies(model);
        }
        let nb = self.bodies;
        let dt = self.dt;
        let (now, before, first) = (j % 3, (j + 2) % 3, (j + 1) % 3);
        let (this, last) = (j % 2, (j + 1) % 2);
        // This sample's orientations (in the slot of sample j − 2, which no step reads any
        // more) and link origins.
        for b in 0..nb {
            let pose = &poses[self.link[b]];
            for c in 0..4 {
                self.rot[this][c][b] = pose.rotation.coords[c];
            }
            for c in 0..3 {
                self.origin[c][b] = pose.translation.vector[c];
            }
        }
        // The CoMs: `pose · com` (nalgebra's `Isometry × Point`: the rotated point plus the
        // translation).
        {
            let [qi, qj, qk, qw] = &self.rot[this];
            let [lx, ly, lz] = &self.com_local;
            let [ox, oy, oz] = &self.origin;
            let [cx, cy, cz] = &mut self.com[now];
            for b in 0..nb {
                let p = terms::rotate(&[qi[b], qj[b], qk[b], qw[b]], &[lx[b], ly[b], lz[b]]);
                cx[b] = p[0] + ox[b];
                cy[b] = p[1] + oy[b];
                cz[b] = p[2] + oz[b];
            }
        }
        if j >= 1 {
            let [ai, aj, ak, aw] = &self.rot[last];
            let [bi, bj, bk, bw] = &self.rot[this];
            let [rx, ry, rz] = &mut self.rate[last];
            let mut all = true;
            for b in 0..nb {
                let (r, series) = terms::half_step(
                    &[ai[b], aj[b], ak[b], aw[b]],
                    &[bi[b], bj[b], bk[b], bw[b]],
                    dt,
                );
                rx[b] = r[0];
                ry[b] = r[1];
                rz[b] = r[2];
                self.series[b] = series;
                all &= series;
            }
            if !all {
                // A turn too large for the series: the general log, as `half_step_rate` takes.
                for b in (0..nb).filter(|&b| !self.series[b]) {
                    let r0 = unit(&self.rot[last], b);
                    let r1 = unit(&self.rot[this], b);
                    let r = general_half_step(&r0, &r1, dt);
                    for c in 0..3 {
                        self.rate[last][c][b] = r[c];
                    }
                }
            }
        }
        self.pushed += 1;
        if j < 2 {
            return None;
        }
        {
            let [c0x, c0y, c0z] = &self.com[first];
            let [c1x, c1y, c1z] = &self.com[before];
            let [c2x, c2y, c2z] = &self.com[now];
            let [ax, ay, az] = &mut self.acc;
            for b in 0..nb {
                let a = terms::acceleration(
                    &[c0x[b], c0y[b], c0z[b]],
                    &[c1x[b], c1y[b], c1z[b]],
                    &[c2x[b], c2y[b], c2z[b]],
                    dt,
                );
                ax[b] = a[0];
                ay[b] = a[1];
                az[b] = a[2];
            }
        }
        {
            let [ux, uy, uz] = &self.rate[this];
            let [vx, vy, vz] = &self.rate[last];
            let [qi, qj, qk, qw] = &self.rot[last];
            let m = &self.inertia;
            let [lx, ly, lz] = &mut self.ldot;
            for b in 0..nb {
                let inertia = [
                    m[0][b], m[1][b], m[2][b], m[3][b], m[4][b], m[5][b], m[6][b], m[7][b], m[8][b],
                ];
                let l = terms::momentum_rate(
                    &[ux[b], uy[b], uz[b]],
                    &[vx[b], vy[b], vz[b]],
                    &[qi[b], qj[b], qk[b], qw[b]],
                    &inertia,
                    dt,
                );
                lx[b] = l[0];
                ly[b] = l[1];
                lz[b] = l[2];
            }
        }
        let mut sum = ZmpSum::default();
        let c = &self.com[before];
        for b in 0..nb {
            sum.add(
                self.mass[b],
                &Vector3::new(c[0][b], c[1][b], c[2][b]),
                &Vector3::new(self.acc[0][b], self.acc[1][b], self.acc[2][b]),
                &Vector3::new(self.ldot[0][b], self.ldot[1][b], self.ldot[2][b]),
            );
        }
        Some(sum.zmp())
    }

    /// The bodies with mass of `model`, in link order.
    fn read_bodies(&mut self, model: &Model<N>) {
        self.bodies = 0;
        for (i, l) in model.links().enumerate().take(N) {
            if l.mass == 0.0 {
                continue;
            }
            let b = self.bodies;
            self.link[b] = i;
            self.mass[b] = l.mass;
            for c in 0..3 {
                self.com_local[c][b] = l.com[c];
            }
            for (c, v) in rows(&l.inertia).into_iter().enumerate() {
                self.inertia[c][b] = v;
            }
            self.bodies += 1;
        }
    }
}

/// Body `b`'s orientation in the window slot `rot`.
fn unit<const N: usize>(rot: &[[f64; N]; 4], b: usize) -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
        rot[3][b], rot[0][b], rot[1][b], rot[2][b],
    ))
}

/// ZMP of a single point mass on a table (the cart-table model of Kagami et al., ref. \[7\]):
/// `p = c − z ĉ̈ / (z̈ + g)` for CoM `c`, CoM acceleration `a`.
pub fn cart_table_zmp(c: &Vector3<f64>, a: &Vector3<f64>) -> Result<Vector2<f64>, ZmpError> {
    let mut sum = ZmpSum::default();
    sum.add(1.0, c, a, &Vector3::zeros());
    sum.zmp()
}

//! Forward kinematics of every link.
//!
//! `pose[i] = pose[parent] · origin_i · R(axis_i, q_i)`, links parents-first, so one pass over the
//! links suffices. The workspace [`LinkPoses`] is preallocated by the caller; nothing allocates.

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::model::{JointKind, Model, Side};

/// World poses of every link of a model of capacity `N` (only the first `n_links` are used).
#[derive(Clone, Debug, PartialEq)]
pub struct LinkPoses<const N: usize> {
    /// The poses, indexed like the model's links.
    pub poses: [Isometry3<f64>; N],
}

impl<const N: usize> Default for LinkPoses<N> {
    fn default() -> Self {
        LinkPoses {
            poses: [Isometry3::identity(); N],
        }
    }
}

/// Why forward kinematics could not run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FkError {
    /// The joint vector is shorter than the model's movable joints.
    WrongLength {
        /// Number of movable joints.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// A joint angle or the base pose is NaN or infinite.
    NotFinite,
}

impl core::fmt::Display for FkError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            FkError::WrongLength { expected, got } => {
                write!(
                    f,
                    "joint vector has {got} entries, the model needs {expected}"
                )
            }
            FkError::NotFinite => write!(f, "a joint angle or the base pose is not finite"),
        }
    }
}

impl core::error::Error for FkError {}

/// The transform of a joint at angle `q` (origin, then the joint's own motion).
///
/// `origin · (0, R(axis, q))` is `(t + rot · 0, rot · R)` for the origin `(t, rot)`; a rotation
/// (a finite one: a model's origins are checked finite) turns the zero vector into exactly +0
/// in every component, so the translation is `t + 0`, taken as that, with no rotation of a zero
/// vector (the same numbers as the full product, bit for bit, a −0 in `t` becoming +0 as there).
#[inline]
pub fn joint_transform(origin: &Isometry3<f64>, joint: &JointKind, q: f64) -> Isometry3<f64> {
    match joint {
        JointKind::Fixed => *origin,
        JointKind::Revolute { axis, .. } => {
            let r = UnitQuaternion::from_axis_angle(&Unit::new_unchecked(*axis), q);
            Isometry3::from_parts(
                Translation3::from(origin.translation.vector + Vector3::zeros()),
                origin.rotation * r,
            )
        }
    }
}

/// A joint vector of the model's length and finite numbers, and a finite base pose.
fn check_inputs<const N: usize>(
    model: &Model<N>,
    base: &Isometry3<f64>,
    q: &[f64],
) -> Result<(), FkError> {
    if q.len() < model.n_q() {
        return Err(FkError::WrongLength {
            expected: model.n_q(),
            got: q.len(),
        });
    }
    if !q[..model.n_q()].iter().all(|v| v.is_finite())
        || !base
            .translation
            .vector
            .iter()
            .chain(base.rotation.coords.iter())
            .all(|v| v.is_finite())
    {
        return Err(FkError::NotFinite);
    }
    Ok(())
}

/// World poses of all links, given the root link's world pose `base` and the joint vector `q`
/// (one angle per movable joint, in link order; see [`crate::model::Link::q_index`]).
pub fn forward_kinematics<const N: usize>(
    model: &Model<N>,
    base: &Isometry3<f64>,
    q: &[f64],
    out: &mut LinkPoses<N>,
) -> Result<(), FkError> {
    check_inputs(model, base, q)?;
    for (i, l) in model.links().enumerate() {
        let angle = l.q_index.map_or(0.0, |k| q[k]);
        let local = joint_transform(&l.origin, &l.joint, angle);
        out.poses[i] = match l.parent {
            None => *base,
            Some(p) => out.poses[p] * local,
        };
    }
    Ok(())
}

/// The links whose poses the whole-body dynamics of Eq. (1) needs: those with mass, and every
/// link on the way to one from the root. The others (sole, sensor and camera frames) carry
/// nothing the ZMP sums; [`forward_kinematics_of`] skips them.
pub fn mass_carriers<const N: usize>(model: &Model<N>) -> [bool; N] {
    let mut need = [false; N];
    // Children after their parents: from the last link back, each marks its parent.
    for i in (0..model.n_links().min(N)).rev() {
        let l = model.link(i);
        if l.mass > 0.0 {
            need[i] = true;
        }
        if need[i]
            && let Some(p) = l.parent
            && let Some(n) = need.get_mut(p)
        {
            *n = true;
        }
    }
    need
}

/// Each link's joint transform ([`joint_transform`]) at the angle it was last computed for:
/// along a motion most joints hold their angle (the arms and the head while the legs walk),
/// and a transform at the same angle is the same transform. A cache belongs to one model (its
/// joints' origins and axes are not in it): a fresh one for another.
#[derive(Clone, Debug)]
pub struct JointCache<const N: usize> {
    angle: [u64; N],
    local: [Isometry3<f64>; N],
    filled: [bool; N],
}

impl<const N: usize> Default for JointCache<N> {
    fn default() -> Self {
        JointCache {
            angle: [0; N],
            local: [Isometry3::identity(); N],
            filled: [false; N],
        }
    }
}

/// [`forward_kinematics`] of the links `needed` marks (a link's parent marked with it, as
/// [`mass_carriers`] marks them); the other poses in `out` are left as they were. A joint whose
/// angle is, bit for bit, the one `cache` holds its transform for is not computed again. The
/// poses it computes are those of [`forward_kinematics`] bit for bit: each from its parent's,
/// in the same operations.
pub fn forward_kinematics_of<const N: usize>(
    model: &Model<N>,
    base: &Isometry3<f64>,
    q: &[f64],
    needed: &[bool; N],
    cache: &mut JointCache<N>,
    out: &mut LinkPoses<N>,
) -> Result<(), FkError> {
    forward_kinematics_along(model, &LinkList::of(model, needed), base, q, cache, out)
}

/// The links [`forward_kinematics_of`] poses, parents first: made once from the marks of the
/// links needed, for [`forward_kinematics_along`] at every sample of a motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LinkList<const N: usize> {
    links: [usize; N],
    len: usize,
}

impl<const N: usize> LinkList<N> {
    /// The links of `model` that `needed` marks, in link order (parents first).
    pub fn of(model: &Model<N>, needed: &[bool; N]) -> Self {
        let mut list = LinkList {
            links: [0; N],
            len: 0,
        };
        for (i, _) in needed
            .iter()
            .enumerate()
            .take(model.n_links())
            .filter(|(_, n)| **n)
        {
            list.links[list.len] = i;
            list.len += 1;
        }
        list
    }

    /// The links, parents first.
    pub fn links(&self) -> &[usize] {
        &self.links[..self.len]
    }
}

/// [`forward_kinematics_of`] of the links of `list`.
pub fn forward_kinematics_along<const N: usize>(
    model: &Model<N>,
    list: &LinkList<N>,
    base: &Isometry3<f64>,
    q: &[f64],
    cache: &mut JointCache<N>,
    out: &mut LinkPoses<N>,
) -> Result<(), FkError> {
    check_inputs(model, base, q)?;
    for &i in list.links() {
        let l = model.link(i);
        let angle = l.q_index.map_or(0.0, |k| q[k]);
        let bits = angle.to_bits();
        let local = if cache.filled[i] && cache.angle[i] == bits {
            cache.local[i]
        } else {
            let t = joint_transform(&l.origin, &l.joint, angle);
            cache.angle[i] = bits;
            cache.local[i] = t;
            cache.filled[i] = true;
            t
        };
        out.poses[i] = match l.parent {
            None => *base,
            Some(p) => out.poses[p] * local,
        };
    }
    Ok(())
}

/// The model for the whole-body ZMP of a motion whose joints outside the legs hold their
/// nominal angles ([`Link::nominal`](crate::model::Link::nominal)), as every pattern does: those
/// links then move as one rigid body with the root, and here they are that body. The root
/// carries their summed mass, their common centre of mass and their inertia about it (each
/// link's own inertia turned into the root frame, plus `m (|d|² 1 − d dᵀ)` for its CoM's offset
/// `d` from the common one); the links themselves carry none. The legs (each link from the hip
/// yaw down, with what hangs on it: foot, toes, sole frames) are unchanged.
///
/// The sums of Eq. (1) over the bodies of this model are the rigid assembly's: the same
/// momentum, so the same ZMP, up to how the upper body's rotation is discretised (its members'
/// CoMs by central differences, or the composite's `I ω̇ + ω × I ω` from the same
/// orientations; both second-order in the sample period): 3 nm at most for a torso turning at
/// 1 rad/s and swaying at 0.5 rad/s, sampled every 1 ms (`crates/core/tests/it/zmp.rs`). The
/// ZMP then sums under half the bodies on H6 (15 of 33) and forward kinematics skips the arms
/// and the head.
///
/// For the ZMP only: the links outside the legs no longer carry their masses, as
/// [`Model::finish`] requires of a link behind a movable joint, and the model's
/// [`hash`](Model::hash) is not the robot's.
pub fn lumped_outside_legs<const N: usize>(model: &Model<N>) -> Model<N> {
    let n = model.n_links().min(N);
    // In a leg: a leg link, or a link below one (parents come first).
    let mut in_leg = [false; N];
    for side in Side::BOTH {
        for &i in &model.leg(side).links {
            if let Some(v) = in_leg.get_mut(i) {
                *v = true;
            }
        }
    }
    for i in 0..n {
        if let Some(p) = model.link(i).parent
            && in_leg[p]
        {
            in_leg[i] = true;
        }
    }
    // Each link's pose in the root frame at the nominal angles.
    let mut q = [0.0; N];
    for l in model.links() {
        if let Some(v) = l.q_index.and_then(|k| q.get_mut(k)) {
            *v = l.nominal;
        }
    }
    let mut poses = LinkPoses::<N>::default();
    if forward_kinematics(model, &Isometry3::identity(), &q, &mut poses).is_err() {
        // Nominal angles that are not finite (a model `finish` did not pass): nothing to lump.
        return model.clone();
    }
    let rigid = |i: usize| !in_leg[i] && model.link(i).mass > 0.0;
    let mass: f64 = (0..n)
        .filter(|&i| rigid(i))
        .map(|i| model.link(i).mass)
        .sum();
    let mut out = model.clone();
    if !(mass > 0.0) {
        return out;
    }
    let com_of = |i: usize| (poses.poses[i] * Point3::from(model.link(i).com)).coords;
    let com = (0..n)
        .filter(|&i| rigid(i))
        .fold(Vector3::zeros(), |c, i| c + model.link(i).mass * com_of(i))
        / mass;
    let mut inertia = Matrix3::zeros();
    for i in (0..n).filter(|&i| rigid(i)) {
        let l = model.link(i);
        let r = poses.poses[i].rotation.to_rotation_matrix().into_inner();
        let d = com_of(i) - com;
        inertia += r * l.inertia * r.transpose()
            + l.mass * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
    }
    for (i, slot) in out.links.iter_mut().enumerate().take(n) {
        if let Some(l) = slot
            && !in_leg[i]
        {
            if i == 0 {
                l.mass = mass;
                l.com = com;
                l.inertia = inertia;
            } else {
                l.mass = 0.0;
                l.inertia = Matrix3::zeros();
            }
        }
    }
    out
}

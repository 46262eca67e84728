//! The robot's mirror image about its sagittal (x-z) plane, and how far a robot is from it.
//!
//! Patterns are built for left-foot steps; a right-foot step is the mirror image of a left-foot
//! pattern (Section 6.2). That is exact only for a robot that is its own mirror image. For one
//! that is not (a battery to one side, legs that differ), the right-foot patterns are built as
//! left-foot patterns *of the mirrored robot* ([`Model::mirrored`]): mirroring them back gives the
//! real robot's right steps. [`Model::asymmetry`] decides whether that is needed.
//!
//! Mirroring `M = diag(1, −1, 1)`: positions `y → −y`, frame rotations `R → M R M`, inertia
//! tensors `I → M I M`, a revolute axis `a → −M a` (a rotation by `q` about `a` mirrors to a
//! rotation by the same `q` about `−M a`, so joint angles and limits keep their meaning), and the
//! two legs swap sides.

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

use crate::leg::Side;
use crate::model::{JointKind, Link, Model, ModelError};

fn m3(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.x, -v.y, v.z)
}

fn mirror_iso(iso: &Isometry3<f64>) -> Isometry3<f64> {
    let t = iso.translation.vector;
    // M R M for a unit quaternion (w, x, y, z): (w, −x, y, −z).
    let q = iso.rotation.quaternion();
    let r = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(q.w, -q.i, q.j, -q.k));
    Isometry3::from_parts(Translation3::from(m3(&t)), r)
}

fn mirror_inertia(i: &Matrix3<f64>) -> Matrix3<f64> {
    let m = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
    m * i * m
}

fn mirror_joint(j: &JointKind) -> JointKind {
    match *j {
        JointKind::Fixed => JointKind::Fixed,
        JointKind::Revolute { axis, lower, upper } => JointKind::Revolute {
            axis: -m3(&axis),
            lower,
            upper,
        },
    }
}

/// Where a robot first differs from its mirror image (see [`Model::asymmetry`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Asymmetry {
    /// Leg joint `joint` (0 = hip, 5 = ankle roll) differs from its mirror image on the other
    /// leg: origin, axis or limits.
    LegJoint {
        /// Index in the leg, 0..6.
        joint: usize,
    },
    /// The mass properties of leg link `joint` differ from its mirror image's.
    LegLink {
        /// Index in the leg, 0..6.
        joint: usize,
    },
    /// The sole frames or the sensor points differ from their mirror images.
    Sole,
    /// The centre of mass of the whole robot at zero joint angles lies off the sagittal plane
    /// by this much, m.
    CentreOfMass {
        /// Its lateral offset, m.
        y: f64,
    },
}

impl core::fmt::Display for Asymmetry {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Asymmetry::LegJoint { joint } => write!(
                f,
                "leg joint {joint} of the right leg is not the mirror image of the left leg's"
            ),
            Asymmetry::LegLink { joint } => write!(
                f,
                "the mass of leg link {joint} of the right leg is not the mirror image of the left leg's"
            ),
            Asymmetry::Sole => write!(f, "the soles or their sensors are not mirror images"),
            Asymmetry::CentreOfMass { y } => write!(
                f,
                "the centre of mass lies {:.2} mm off the sagittal plane",
                y * 1e3
            ),
        }
    }
}

/// Lengths (m), angles (rad) and relative masses within this count as equal.
pub const SYMMETRY_TOLERANCE: f64 = 1e-6;

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= SYMMETRY_TOLERANCE * scale.max(1.0)
}

fn close_v(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    (a - b).norm() <= SYMMETRY_TOLERANCE
}

/// Whether joint `r` is the mirror image of joint `l`: mirrored origin, and the mirrored axis with
/// the same limits, or the axis the other way with the limits negated.
fn joint_mirrors(l: &Link, r: &Link) -> bool {
    let o = mirror_iso(&l.origin);
    if !close_v(&o.translation.vector, &r.origin.translation.vector)
        || o.rotation.angle_to(&r.origin.rotation) > SYMMETRY_TOLERANCE
    {
        return false;
    }
    match (mirror_joint(&l.joint), r.joint) {
        (
            JointKind::Revolute { axis, lower, upper },
            JointKind::Revolute {
                axis: ar,
                lower: lr,
                upper: ur,
            },
        ) => {
            let same = close_v(&axis, &ar) && close(lower, lr, 1.0) && close(upper, ur, 1.0);
            let flipped = close_v(&axis, &-ar) && close(lower, -ur, 1.0) && close(upper, -lr, 1.0);
            same || flipped
        }
        (JointKind::Fixed, JointKind::Fixed) => true,
        _ => false,
    }
}

fn mass_mirrors(l: &Link, r: &Link) -> bool {
    close(l.mass, r.mass, l.mass)
        && close_v(&m3(&l.com), &r.com)
        && (mirror_inertia(&l.inertia) - r.inertia).norm()
            <= SYMMETRY_TOLERANCE * l.inertia.norm().max(1.0)
}

impl<const N: usize> Model<N> {
    /// The mirror image of the robot about its sagittal plane (see the module docs), validated.
    pub fn mirrored(&self) -> Result<Self, ModelError> {
        let mut m = self.clone();
        for l in m.links.iter_mut().take(m.n_links).flatten() {
            l.origin = mirror_iso(&l.origin);
            l.joint = mirror_joint(&l.joint);
            l.com = m3(&l.com);
            l.inertia = mirror_inertia(&l.inertia);
        }
        for leg in m.legs.iter_mut().flatten() {
            leg.sole = mirror_iso(&leg.sole);
            for s in leg.sensors.iter_mut() {
                *s = m3(s);
            }
            leg.analytic = None;
        }
        m.legs.swap(0, 1);
        m.finish()?;
        Ok(m)
    }

    /// Where the robot first differs from its mirror image, beyond [`SYMMETRY_TOLERANCE`]:
    /// the legs joint by joint (origins, axes up to their sense with the limits negated, limits,
    /// masses, centres of mass, inertias), the soles and sensors, and the whole robot's centre of
    /// mass at zero joint angles; `None` for a robot that is its own mirror image (H6).
    pub fn asymmetry(&self) -> Option<Asymmetry> {
        let (l, r) = (self.leg(Side::Left), self.leg(Side::Right));
        for k in 0..6 {
            let (a, b) = (self.link(l.links[k]), self.link(r.links[k]));
            if !joint_mirrors(a, b) {
                return Some(Asymmetry::LegJoint { joint: k });
            }
            if !mass_mirrors(a, b) {
                return Some(Asymmetry::LegLink { joint: k });
            }
        }
        let ms = mirror_iso(&l.sole);
        let sole_ok = close_v(&ms.translation.vector, &r.sole.translation.vector)
            && ms.rotation.angle_to(&r.sole.rotation) <= SYMMETRY_TOLERANCE
            && l.n_sensors == r.n_sensors
            && (0..l.n_sensors).all(|k| {
                let p = m3(&l.sensors[k]);
                (0..r.n_sensors).any(|j| close_v(&p, &r.sensors[j]))
            });
        if !sole_ok {
            return Some(Asymmetry::Sole);
        }
        // The whole robot's CoM at zero angles, the torso at the origin.
        let mut poses = [Isometry3::identity(); N];
        for (i, link) in self.links().enumerate() {
            poses[i] = match link.parent {
                None => Isometry3::identity(),
                Some(p) => {
                    poses[p] * crate::kinematics::joint_transform(&link.origin, &link.joint, 0.0)
                }
            };
        }
        let com = self.com(&poses[..self.n_links()]);
        if com.y.abs() > SYMMETRY_TOLERANCE {
            return Some(Asymmetry::CentreOfMass { y: com.y });
        }
        None
    }
}

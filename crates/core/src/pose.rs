//! The pose vocabulary of gaitmix: a pose on the ground, a level pose in space, and the body
//! reference that the sequence manager sends every 1 ms.
//!
//! | type | what | used for |
//! |---|---|---|
//! | [`GroundPose`] | x, y (m), yaw (rad) in a frame on the ground | soles on the ground in the world, footprints of patterns relative to the stance sole |
//! | [`LevelPose`] | x, y, z (m), yaw (rad): a frame kept level | torso and soles of a pattern or a mixed step (the patterns keep both level) |
//! | [`BodyReference`] | torso, both soles, reference ZMP | one 1 ms output of the sequence manager (Figure 8), the input of the balancer |
//! | `nalgebra::Isometry3` | any rigid pose | kinematics, IK, the simulation |
//!
//! The *commanded* footprint of the walking pattern generator (forward, outward sideward, turn:
//! relative to the stance sole in the command's own convention) is not a pose: it is
//! `gaitmix_mixer::Footprint`.
//!
//! Frames follow REP-103 (x forward, y left, z up); yaw is counter-clockwise about z.

use nalgebra::{Isometry3, Quaternion, SimdComplexField, Translation3, UnitQuaternion};

use crate::model::Side;

/// A pose on the ground: position x, y (m) and yaw (rad) in some frame on the ground (the world,
/// or a stance sole).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct GroundPose {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Yaw, rad.
    pub yaw: f64,
}

impl GroundPose {
    /// A pose from its parts.
    pub const fn new(x: f64, y: f64, yaw: f64) -> Self {
        GroundPose { x, y, yaw }
    }

    /// `self ∘ (x, y, yaw)`: a pose given in this pose's frame, expressed in this pose's parent
    /// frame.
    pub fn compose(&self, x: f64, y: f64, yaw: f64) -> GroundPose {
        self.compose_sc(self.sin_cos(), x, y, yaw)
    }

    /// [`GroundPose::compose`] with this pose's yaw given as its sine and cosine (no
    /// trigonometry).
    pub fn compose_sc(&self, sin_cos: [f64; 2], x: f64, y: f64, yaw: f64) -> GroundPose {
        let [s, c] = sin_cos;
        GroundPose {
            x: self.x + c * x - s * y,
            y: self.y + s * x + c * y,
            yaw: self.yaw + yaw,
        }
    }

    /// Sine and cosine of the yaw.
    pub fn sin_cos(&self) -> [f64; 2] {
        [libm::sin(self.yaw), libm::cos(self.yaw)]
    }

    /// A point of the parent frame in this pose's frame.
    pub fn to_local(&self, x: f64, y: f64) -> (f64, f64) {
        let [s, c] = self.sin_cos();
        let (dx, dy) = (x - self.x, y - self.y);
        (c * dx + s * dy, -s * dx + c * dy)
    }

    /// `other` seen from this pose: its position in this pose's frame and its yaw relative to
    /// this pose's yaw, wrapped to (−π, π].
    pub fn relative(&self, other: &GroundPose) -> GroundPose {
        let (x, y) = self.to_local(other.x, other.y);
        GroundPose {
            x,
            y,
            yaw: crate::math::wrap_angle(other.yaw - self.yaw),
        }
    }

    /// The level pose at height `z`.
    pub fn at_height(&self, z: f64) -> LevelPose {
        LevelPose {
            x: self.x,
            y: self.y,
            z,
            yaw: self.yaw,
        }
    }

    /// The ground pose (x, y and the yaw about z) of a rigid pose.
    pub fn of_isometry(iso: &Isometry3<f64>) -> GroundPose {
        let (_, _, yaw) = iso.rotation.euler_angles();
        GroundPose {
            x: iso.translation.vector.x,
            y: iso.translation.vector.y,
            yaw,
        }
    }
}

/// `UnitQuaternion::from_euler_angles(0.0, 0.0, yaw)` bit for bit, with one sine and cosine
/// instead of three: nalgebra's products and sums with the roll's and pitch's `(sin 0, cos 0) =
/// (+0, 1)` written out, the factors of one dropped (exact) and the products with `+0` kept, so
/// every component, the signs of its zeros included, is the same number.
pub fn yaw_rotation(yaw: f64) -> UnitQuaternion<f64> {
    let (sy, cy) = SimdComplexField::simd_sin_cos(yaw * 0.5);
    let (zero_cy, zero_sy) = (0.0 * cy, 0.0 * sy);
    UnitQuaternion::new_unchecked(Quaternion::new(
        cy + zero_sy,
        zero_cy - zero_sy,
        zero_cy + zero_sy,
        sy - zero_cy,
    ))
}

/// A level pose in space: position x, y, z (m) and yaw (rad), no roll or pitch.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct LevelPose {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// z, m.
    pub z: f64,
    /// Yaw, rad.
    pub yaw: f64,
}

impl LevelPose {
    /// A pose from its parts.
    pub const fn new(x: f64, y: f64, z: f64, yaw: f64) -> Self {
        LevelPose { x, y, z, yaw }
    }

    /// The rigid pose: translation, then the yaw about z.
    pub fn iso(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(self.x, self.y, self.z),
            yaw_rotation(self.yaw),
        )
    }

    /// Its projection on the ground (x, y, yaw).
    pub fn ground(&self) -> GroundPose {
        GroundPose {
            x: self.x,
            y: self.y,
            yaw: self.yaw,
        }
    }
}

/// Height at or below which a sole counts as on the ground, m.
pub const ON_GROUND_M: f64 = 1e-9;

/// What the sequence manager outputs every sample period and the balancer takes in: the planned
/// torso and soles, world frame, and the reference ZMP on the ground.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BodyReference {
    /// Torso pose.
    pub torso: LevelPose,
    /// Left sole pose.
    pub left: LevelPose,
    /// Right sole pose.
    pub right: LevelPose,
    /// Reference ZMP, world x, y, m.
    pub zmp: [f64; 2],
    /// True while a swing sole is in the air.
    pub single_support: bool,
}

impl BodyReference {
    /// The sole of `side`.
    pub fn sole(&self, side: Side) -> &LevelPose {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }

    /// True when the sole of `side` is on the ground (`z ≤` [`ON_GROUND_M`]).
    pub fn on_ground(&self, side: Side) -> bool {
        self.sole(side).z <= ON_GROUND_M
    }
}

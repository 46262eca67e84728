//! The two legs the walking controller drives: which side, the six joints from the torso to
//! the foot with the sole frame and sensors, and the geometry the analytic IK needs.

use nalgebra::{Isometry3, Vector3};

/// Maximum number of sole force-sensor frames per foot.
pub const MAX_SENSORS: usize = 16;

/// Left or right.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// The left leg (y > 0).
    Left,
    /// The right leg (y < 0).
    Right,
}

impl Side {
    /// Both sides, left first.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// Index 0 for left, 1 for right.
    pub fn index(self) -> usize {
        match self {
            Side::Left => 0,
            Side::Right => 1,
        }
    }

    /// The other side.
    pub fn other(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// +1 for left, −1 for right: the sign of y that points outward.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
}

/// Geometry of a leg that the analytic IK can solve: hip yaw, roll, pitch about ±z, ±x, ±y with a
/// common point, knee and ankle pitch about ±y, ankle roll about ±x through the ankle-pitch point,
/// thigh and shank in the sagittal plane, all joint frames aligned with the torso at zero angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegAnalytic {
    /// Hip point (intersection of the hip axes) in the torso frame, m.
    pub hip: Vector3<f64>,
    /// Hip point to knee axis, (x, z) in the torso frame at zero angles, m.
    pub thigh: [f64; 2],
    /// Knee axis to ankle point, (x, z), m.
    pub shank: [f64; 2],
    /// Sign (+1 or −1) of each joint axis relative to z, x, y, y, y, x.
    pub signs: [f64; 6],
    /// Sole frame in the foot (ankle-roll) link frame, m; its rotation is the identity.
    pub sole: Vector3<f64>,
    /// What the knee's closed form takes from the fixed geometry alone, made once with the leg
    /// (the IK of every sample and every control cycle reads them): `|t|`, `|s|` and the knee
    /// angle `φ` at which thigh and shank line up ([`LegAnalytic::new`]).
    pub lengths: KneeGeometry,
}

/// The knee's fixed geometry for the closed form of [`crate::ik`]: `|t|`, `|s|` and
/// `φ = atan2(t_x s_z − t_z s_x, t_x s_x + t_z s_z)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KneeGeometry {
    /// Thigh length `|t|`, m.
    pub thigh: f64,
    /// Shank length `|s|`, m.
    pub shank: f64,
    /// `φ`, rad.
    pub phi: f64,
}

impl LegAnalytic {
    /// The leg of hip point `hip`, thigh `thigh` and shank `shank` ((x, z), m), joint signs
    /// `signs` and sole point `sole`, with its [`KneeGeometry`].
    pub fn new(
        hip: Vector3<f64>,
        thigh: [f64; 2],
        shank: [f64; 2],
        signs: [f64; 6],
        sole: Vector3<f64>,
    ) -> Self {
        let (t, s) = (thigh, shank);
        LegAnalytic {
            hip,
            thigh,
            shank,
            signs,
            sole,
            lengths: KneeGeometry {
                thigh: libm::hypot(t[0], t[1]),
                shank: libm::hypot(s[0], s[1]),
                phi: libm::atan2(t[0] * s[1] - t[1] * s[0], t[0] * s[0] + t[1] * s[1]),
            },
        }
    }
}

/// One leg: six joints from the torso to the foot, and the sole frames.
#[derive(Clone, Debug, PartialEq)]
pub struct Leg {
    /// The links whose parent joints are hip yaw, hip roll, hip pitch, knee, ankle pitch,
    /// ankle roll (in chain order). The last one is the foot link.
    pub links: [usize; 6],
    /// Toe link (its parent joint is the toe joint), if the robot has one.
    pub toe: Option<usize>,
    /// Sole frame (centre of the sole rectangle on the sole plane) in the foot link frame.
    pub sole: Isometry3<f64>,
    /// Sole force-sensor points in the foot link frame, m; the first `n_sensors` are valid.
    pub sensors: [Vector3<f64>; MAX_SENSORS],
    /// Number of valid sensor points.
    pub n_sensors: usize,
    /// Set by [`Model::finish`](crate::model::Model::finish) when the analytic IK applies.
    pub analytic: Option<LegAnalytic>,
}

impl Leg {
    /// The foot (ankle-roll child) link index.
    pub fn foot(&self) -> usize {
        self.links[5]
    }
}

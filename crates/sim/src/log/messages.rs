//! The JSON messages of the log (serialised with serde_json: fields in declaration order,
//! deterministic numbers). The writer serialises them; the types a reader needs deserialise too.

use std::borrow::Cow;

use serde::{Deserialize, Serialize};

use super::{NS_PER_S, Pose3};

/// A time stamp `{sec, nsec}` (Foxglove `time`).
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
pub struct Time {
    /// Seconds.
    pub sec: u32,
    /// Nanoseconds.
    pub nsec: u32,
}

impl Time {
    pub(crate) fn from_ns(ns: u64) -> Self {
        // ns < 2^32 s, checked by `time_ns`.
        Time {
            sec: (ns / NS_PER_S) as u32,
            nsec: (ns % NS_PER_S) as u32,
        }
    }
}

#[derive(Serialize, Clone, Copy)]
pub(crate) struct Duration {
    pub(crate) sec: i32,
    pub(crate) nsec: u32,
}

impl Duration {
    pub(crate) const ZERO: Duration = Duration { sec: 0, nsec: 0 };
}

/// A vector `{x, y, z}`, m.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
pub struct Vec3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

impl From<[f64; 3]> for Vec3 {
    fn from(v: [f64; 3]) -> Self {
        Vec3 {
            x: v[0],
            y: v[1],
            z: v[2],
        }
    }
}

/// A unit quaternion `{x, y, z, w}`.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
pub struct Quat {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl From<[f64; 4]> for Quat {
    fn from(q: [f64; 4]) -> Self {
        Quat {
            x: q[0],
            y: q[1],
            z: q[2],
            w: q[3],
        }
    }
}

/// A pose: position and orientation (Foxglove `Pose`).
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
pub struct PoseMsg {
    /// Position, m.
    pub position: Vec3,
    /// Orientation.
    pub orientation: Quat,
}

impl From<Pose3> for PoseMsg {
    fn from(p: Pose3) -> Self {
        PoseMsg {
            position: Vec3::from(p.position),
            orientation: Quat::from(p.orientation),
        }
    }
}

/// A point on the ground `{x, y}`, m.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
pub struct Xy {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
}

impl From<[f64; 2]> for Xy {
    fn from(p: [f64; 2]) -> Self {
        Xy { x: p[0], y: p[1] }
    }
}

/// A pose on the ground `{x, y, yaw}` (m, rad), world frame.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
pub struct XyYaw {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Yaw, rad.
    pub yaw: f64,
}

impl From<[f64; 3]> for XyYaw {
    fn from(p: [f64; 3]) -> Self {
        XyYaw {
            x: p[0],
            y: p[1],
            yaw: p[2],
        }
    }
}

#[derive(Serialize, Clone, Copy)]
pub(crate) struct Color {
    pub(crate) r: f64,
    pub(crate) g: f64,
    pub(crate) b: f64,
    pub(crate) a: f64,
}

impl Color {
    pub(crate) const fn rgba(r: f64, g: f64, b: f64, a: f64) -> Self {
        Color { r, g, b, a }
    }
}

#[derive(Serialize)]
pub(crate) struct RobotDescriptionMsg<'a> {
    pub(crate) data: &'a str,
}

#[derive(Serialize)]
pub(crate) struct FrameTransformMsg<'a> {
    pub(crate) timestamp: Time,
    pub(crate) parent_frame_id: &'a str,
    pub(crate) child_frame_id: &'a str,
    pub(crate) translation: Vec3,
    pub(crate) rotation: Quat,
}

#[derive(Serialize)]
pub(crate) struct FrameTransformsMsg<'a> {
    pub(crate) transforms: Vec<FrameTransformMsg<'a>>,
}

#[derive(Serialize)]
pub(crate) struct GaitmixJointStateMsg<'a> {
    pub(crate) timestamp: Time,
    pub(crate) name: &'a [String],
    pub(crate) position: &'a [f64],
    pub(crate) target: &'a [f64],
}

/// A `/torso_pose` message (Foxglove `PoseInFrame`).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct PoseInFrameMsg<'a> {
    /// When.
    pub timestamp: Time,
    /// The frame of the pose.
    pub frame_id: Cow<'a, str>,
    /// The pose.
    pub pose: PoseMsg,
}

/// A `/zmp` message: the reference and the measured ZMP (`null` without contact).
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
pub struct ZmpMsg {
    /// When.
    pub timestamp: Time,
    /// Reference ZMP, world frame.
    pub reference: Xy,
    /// Measured ZMP, world frame; `None` without ground contact.
    pub measured: Option<Xy>,
}

/// One joint of a `/joints` message (Foxglove `JointState`).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct JointStateMsg<'a> {
    /// Joint name (URDF `<joint name>`).
    pub name: Cow<'a, str>,
    /// Measured angle, rad.
    pub position: f64,
}

/// A `/joints` message (Foxglove `JointStates`).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct JointStatesMsg<'a> {
    /// When.
    pub timestamp: Time,
    /// Every joint, in the robot's joint order.
    pub joints: Vec<JointStateMsg<'a>>,
}

/// A `/zmp/reference` or `/zmp/measured` message (Foxglove `Point3InFrame`, z = 0).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct Point3InFrameMsg<'a> {
    /// When.
    pub timestamp: Time,
    /// The frame of the point ([`super::WORLD_FRAME`]).
    pub frame_id: Cow<'a, str>,
    /// The point, m.
    pub point: Vec3,
}

/// A `/step_events` message.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct StepEventMsg<'a> {
    /// When.
    pub timestamp: Time,
    /// Step index (1-based, in play order).
    pub index: usize,
    /// The step's kind (`Start`, `Normal`, …).
    pub kind: Cow<'a, str>,
    /// The swing foot, `left` or `right`.
    pub foot: Cow<'a, str>,
    /// Where the swing sole was commanded to land, world frame.
    pub commanded: XyYaw,
    /// Where it landed (once it has), world frame.
    pub achieved: Option<XyYaw>,
    /// A footprint the generator refused (kind `refused`, index 0: no step played it): which
    /// one and why. Absent on every other event.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refused: Option<RefusedMsg<'a>>,
}

/// Why a footprint of a `/step_events` refusal was not walked.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct RefusedMsg<'a> {
    /// The footprint's place in its script: its 0-based index in the scenario's `[[step]]`
    /// list, or the tick at which a timeline's step planner gave it.
    pub footprint: usize,
    /// The generator's reason, as `StepError` prints it.
    pub reason: Cow<'a, str>,
}

/// `foxglove.LineType.LINE_LOOP`.
pub(crate) const LINE_LOOP: u8 = 1;

/// Placeholder element type of the primitive lists gaitmix leaves empty.
pub(crate) type Unused = u8;

#[derive(Serialize)]
pub(crate) struct LinePrimitive {
    #[serde(rename = "type")]
    pub(crate) kind: u8,
    pub(crate) pose: PoseMsg,
    pub(crate) thickness: f64,
    pub(crate) scale_invariant: bool,
    pub(crate) points: Vec<Vec3>,
    pub(crate) color: Color,
    pub(crate) colors: &'static [Color],
    pub(crate) indices: &'static [u32],
}

#[derive(Serialize)]
pub(crate) struct CubePrimitive {
    pub(crate) pose: PoseMsg,
    pub(crate) size: Vec3,
    pub(crate) color: Color,
}

#[derive(Serialize)]
pub(crate) struct SpherePrimitive {
    pub(crate) pose: PoseMsg,
    pub(crate) size: Vec3,
    pub(crate) color: Color,
}

#[derive(Serialize)]
pub(crate) struct KeyValue<'a> {
    pub(crate) key: &'a str,
    pub(crate) value: &'a str,
}

#[derive(Serialize)]
pub(crate) struct SceneEntity<'a> {
    pub(crate) timestamp: Time,
    pub(crate) frame_id: &'a str,
    pub(crate) id: String,
    pub(crate) lifetime: Duration,
    pub(crate) frame_locked: bool,
    pub(crate) metadata: Vec<KeyValue<'a>>,
    pub(crate) arrows: &'static [Unused],
    pub(crate) cubes: Vec<CubePrimitive>,
    pub(crate) spheres: Vec<SpherePrimitive>,
    pub(crate) cylinders: &'static [Unused],
    pub(crate) lines: Vec<LinePrimitive>,
    pub(crate) triangles: &'static [Unused],
    pub(crate) texts: &'static [Unused],
    pub(crate) models: &'static [Unused],
}

#[derive(Serialize)]
pub(crate) struct SceneUpdateMsg<'a> {
    pub(crate) deletions: &'static [Unused],
    pub(crate) entities: Vec<SceneEntity<'a>>,
}

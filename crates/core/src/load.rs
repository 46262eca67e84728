//! The std loader: a robot's URDF (read with `urdf-rs`) and its `robot.toml`, into a validated
//! [`Model`]. Feature `std`.
//!
//! `robot.toml` (all lengths in mm, times in ms, angles in degrees, as named):
//!
//! ```toml
//! name = "H6"
//! urdf = "h6.urdf"              # relative to the robot.toml
//! torso_link = "BODY"           # the floating base the controller moves
//! dof_paper = 35                # optional: DOF as the robot's documentation counts them
//!
//! [legs.left]                   # and [legs.right]
//! joints = ["LLEG_HIP_Y", "LLEG_HIP_R", "LLEG_HIP_P", "LLEG_KNEE_P", "LLEG_ANKLE_P", "LLEG_ANKLE_R"]
//! toe_joint = "LLEG_TOE_P"      # optional
//! sole_frame = "LLEG_SOLE"      # a frame fixed to the foot, at the sole centre on the sole plane
//! # sole_origin_mm = [30, 0, -80] # or, without such a frame: its origin in the foot link frame
//! sensor_frames = ["LLEG_FSENSOR0"]   # optional, frames fixed to the foot
//!
//! [sole]                        # rectangle about the sole frame
//! front_mm = 110.0
//! back_mm = 110.0
//! inner_mm = 70.0
//! outer_mm = 70.0
//!
//! [posture]
//! torso_height_mm = 470.0
//! torso_height_range_mm = [440.0, 500.0]
//! stance_width_mm = 176.0
//! joint_deg = { LARM_ELBOW_P = -20.0 }   # optional: angles of joints that legs' IK does not set
//!
//! [limits]
//! forward_mm = 160.0
//! backward_mm = 160.0
//! sideward_mm = 140.0
//! turn_deg = [10.0, 20.0]
//! turn_forward_mm = 120.0       # optional: a turning step's reach, forward and backward
//! turn_sideward_mm = 100.0      # optional: and sideward (default: the limits above)
//!
//! [walk]
//! start_step_ms = 1200.0
//! normal_step_ms = 1000.0
//! stop_step_ms = 1200.0
//! double_support_ms = 200.0
//! swing_height_mm = 30.0
//! sample_ms = 1.0
//! ```
//!
//! Optional sections for the simulator and the balancer (not part of the model hash: they do not
//! change the patterns):
//!
//! ```toml
//! [servo]                       # PD motor servo of every joint
//! kp_leg = 100000.0             # N·m/rad
//! kd_leg = 1000.0               # N·m·s/rad
//! kp_other = 5000.0
//! kd_other = 50.0
//! torque_scale = 1.0            # torque limits = URDF efforts × this
//!
//! [patterns]                    # how the pattern library is built (every key optional)
//! forward_mm = 180.0            # corner X of the x-z patterns (default: max of limits.forward/backward)
//! sideward_mm = 140.0           # corner Y of the y-z patterns (default: limits.sideward_mm)
//! turn_stride_mm = 80.0         # stride of regular turning (default: forward_mm / 2)
//! zmp_margin_mm = 5.0           # whole-body ZMP this far inside the support polygon (default 5)
//! joint_margin_deg = 1.0        # every joint this far from its limits (default 1)
//! step_times_ms = [800.0, 1000.0, 1200.0]  # normal step times of the pace families (default: [walk.normal_step_ms])
//!
//! [balancer]                    # online balancer (gaitmix_core::balancer)
//! gain = 2.0                    # 1/s
//! max_offset_mm = 30.0
//! leak_s = 0.5
//! zmp_filter_ms = 20.0          # optional: low-pass filter of the measured ZMP
//! # optional, the foot compliance (gaitmix_core::compliance), off unless given:
//! ankle_gain = 0.0              # ankle compliance, rad/(N·m·s); 0: off
//! ankle_leak_ms = 100.0         # its leak time constant
//! ankle_max_deg = 5.0           # its largest tilt per axis
//! ankle_margin_mm = 20.0        # a foot's planned centre of pressure inside its sole by this
//! landing_hold = false          # hold a swing sole loaded before its planned touchdown
//! landing_release_ms = 50.0     # time constant of the return to the reference after touchdown
//! force_gain = 0.0              # foot force difference control, m/(N·s); 0: off
//! force_leak_ms = 200.0         # its leak time constant
//! force_max_mm = 5.0            # its largest height difference between the soles
//! ```
//!
//! Unknown keys are errors, so a typo never silently falls back to a default.

use std::boxed::Box;
use std::path::{Path, PathBuf};
use std::string::{String, ToString};
use std::vec::Vec;
use std::{format, vec};

use std::sync::Arc;

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;

mod urdf_place;
pub use urdf_place::{UrdfOwner, UrdfPlace, UrdfProblem};

use crate::model::{
    self, DEFAULT_CAPACITY, JointKind, Leg, Link, MAX_SENSORS, Model, ModelError, RobotModel,
    RobotParams, Side, SoleRect,
};

/// Why a robot could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The URDF is not well-formed or not a URDF.
    #[error(
        "malformed URDF {path}: {}{}",
        if *truncated { "the text ends before </robot> (truncated?): " } else { "" },
        UrdfCause { at, source }
    )]
    Urdf {
        /// The file.
        path: PathBuf,
        /// The text does not end with `</robot>`: the XML parser's words for a text cut short
        /// ("No elements found", "Unexpected end of stream") do not say so.
        truncated: bool,
        /// Where in the text the error is, when it could be found: urdf-rs says what is wrong
        /// with an element but not where the element is. (Boxed: it is most of the variant's
        /// size, and every `Result` of the loader carries the error.)
        at: Option<Box<UrdfPlace>>,
        /// What the parser said.
        source: urdf_rs::UrdfError,
    },
    /// `robot.toml` is not valid TOML or does not match the schema.
    #[error("invalid robot config {path}: {source}")]
    Config {
        /// The file.
        path: PathBuf,
        /// What the parser said.
        source: toml::de::Error,
    },
    /// The URDF's links do not form one tree.
    #[error("the URDF is not a single tree: {0}")]
    NotATree(String),
    /// A joint type gaitmix does not model.
    #[error(
        "joint `{joint}` is of type {kind}; gaitmix supports revolute, continuous and fixed joints"
    )]
    UnsupportedJoint {
        /// Joint name.
        joint: String,
        /// Its URDF type.
        kind: String,
    },
    /// A leg gives neither `sole_frame` nor `sole_origin_mm`, or both.
    #[error("legs.{}: give exactly one of sole_frame and sole_origin_mm", if *.0 == Side::Left { "left" } else { "right" })]
    SoleFrame(Side),
    /// A frame named in the config is not rigidly attached to its foot.
    #[error("frame `{frame}` is not fixed to the foot link `{foot}`")]
    NotOnFoot {
        /// The frame.
        frame: String,
        /// The foot link.
        foot: String,
    },
    /// The model fails validation.
    #[error("invalid robot model: {0}")]
    Model(#[from] ModelError),
    /// The URDF text is longer than [`MAX_URDF_BYTES`].
    #[error(
        "the URDF is {len} bytes, more than {MAX_URDF_BYTES} (a robot of at most {DEFAULT_CAPACITY} links)"
    )]
    UrdfTooLarge {
        /// Its length, bytes.
        len: usize,
    },
    /// Two joints share a name.
    #[error("two joints are named `{0}`")]
    DuplicateJoint(String),
    /// A link or a joint has an empty name (robot.toml could not name it).
    #[error("a {0} of the URDF has an empty name")]
    EmptyName(&'static str),
    /// A leg lists one load-cell frame twice (each would count the same force twice).
    #[error("legs.{side}.sensor_frames lists `{frame}` more than once")]
    DuplicateSensor {
        /// Which leg, `left` or `right`.
        side: &'static str,
        /// The frame.
        frame: String,
    },
    /// A leg joint follows another joint (URDF `<mimic>`): the leg's six joints must each be
    /// driven on their own for its inverse kinematics.
    #[error(
        "leg joint `{0}` has a <mimic> element: a leg's six joints must each move on their own"
    )]
    MimicInLeg(String),
    /// A movable joint's effort limit (the simulator's torque limit) is NaN, infinite or
    /// negative.
    #[error("joint `{joint}` has effort limit {effort} N·m; it must be finite and >= 0")]
    BadEffort {
        /// Joint name.
        joint: String,
        /// The URDF `<limit effort>`.
        effort: f64,
    },
    /// A link's mesh file could not be found or read.
    #[error("link `{link}`: {source}")]
    Mesh {
        /// The link whose geometry names the mesh.
        link: String,
        /// Why.
        #[source]
        source: crate::mesh::MeshError,
    },
    /// A link's geometry has a size or origin that is NaN, infinite, zero or negative.
    #[error("link `{link}`: {message}")]
    Geometry {
        /// The link.
        link: String,
        /// What is wrong.
        message: String,
    },
    /// A movable joint's velocity limit is NaN, infinite or negative.
    #[error("joint `{joint}` has velocity limit {velocity} rad/s; it must be finite and >= 0")]
    BadVelocity {
        /// Joint name.
        joint: String,
        /// The URDF `<limit velocity>`.
        velocity: f64,
    },
}

/// Longest URDF text read, bytes: far more than any robot of [`DEFAULT_CAPACITY`] links
/// needs, and a bound on the parser's work.
pub const MAX_URDF_BYTES: usize = 16 << 20;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotToml {
    name: String,
    urdf: PathBuf,
    torso_link: String,
    #[serde(default)]
    dof_paper: Option<u32>,
    legs: LegsToml,
    sole: SoleToml,
    posture: PostureToml,
    limits: LimitsToml,
    walk: WalkToml,
    #[serde(default)]
    servo: Option<ServoToml>,
    #[serde(default)]
    balancer: Option<BalancerToml>,
    #[serde(default)]
    patterns: Option<PatternsToml>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct PatternsToml {
    forward_mm: Option<f64>,
    sideward_mm: Option<f64>,
    turn_stride_mm: Option<f64>,
    zmp_margin_mm: Option<f64>,
    joint_margin_deg: Option<f64>,
    step_times_ms: Option<Vec<f64>>,
}

/// How a robot's pattern library is built (robot.toml `[patterns]`; every key optional). Not part
/// of the model hash: the mixer reads the grid from the library itself.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PatternConfig {
    /// Corner `X` of the x-z patterns (Eq. (11)), m; default: the larger of `limits.forward_mm`
    /// and `limits.backward_mm`.
    pub forward: f64,
    /// Corner `Y` of the y-z patterns (Eq. (9)), m; default: `limits.sideward_mm`.
    pub sideward: f64,
    /// Forward stride of regular turning, m; default: half of `forward`.
    pub turn_stride: f64,
    /// The whole-body ZMP of every pattern stays this far inside the support polygon, m
    /// (default 5 mm).
    pub zmp_margin: f64,
    /// Every joint of every pattern stays this far from its limits, rad (default 1 deg).
    pub joint_margin: f64,
    /// The normal step times of the pace families the library is built for, s, ascending, the
    /// first [`step_time_count`](Self::step_time_count) entries used (the rest zero); one of
    /// them is `walk.normal_step_ms` (the library's own file, `library.gmp`). Every phase of
    /// every group is scaled by `T / T_walk` in a family (`[walk]` gives `T_walk`'s); default:
    /// the one family of `[walk]`.
    pub step_times: [f64; crate::library::MAX_PACES],
    /// How many entries of [`step_times`](Self::step_times) are used (1 ..= `MAX_PACES`).
    pub step_time_count: usize,
}

impl PatternConfig {
    /// The normal step times of the pace families, s, ascending.
    pub fn step_times(&self) -> &[f64] {
        &self.step_times[..self.step_time_count]
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ServoToml {
    kp_leg: f64,
    kd_leg: f64,
    kp_other: f64,
    kd_other: f64,
    #[serde(default = "one")]
    torque_scale: f64,
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BalancerToml {
    gain: f64,
    max_offset_mm: f64,
    leak_s: f64,
    #[serde(default = "zmp_filter_ms")]
    zmp_filter_ms: f64,
    #[serde(default = "yes")]
    enabled: bool,
    #[serde(default)]
    ankle_gain: f64,
    #[serde(default = "ankle_leak_ms")]
    ankle_leak_ms: f64,
    #[serde(default = "ankle_max_deg")]
    ankle_max_deg: f64,
    #[serde(default = "ankle_margin_mm")]
    ankle_margin_mm: f64,
    #[serde(default)]
    landing_hold: bool,
    #[serde(default = "landing_release_ms")]
    landing_release_ms: f64,
    #[serde(default)]
    force_gain: f64,
    #[serde(default = "force_leak_ms")]
    force_leak_ms: f64,
    #[serde(default = "force_max_mm")]
    force_max_mm: f64,
}

fn zmp_filter_ms() -> f64 {
    20.0
}

fn ankle_leak_ms() -> f64 {
    crate::compliance::ComplianceParams::default().ankle_leak * 1e3
}

fn ankle_max_deg() -> f64 {
    crate::compliance::ComplianceParams::default()
        .ankle_max
        .to_degrees()
}

fn ankle_margin_mm() -> f64 {
    crate::compliance::ComplianceParams::default().ankle_margin * 1e3
}

fn landing_release_ms() -> f64 {
    crate::compliance::ComplianceParams::default().landing_release * 1e3
}

fn force_leak_ms() -> f64 {
    crate::compliance::ComplianceParams::default().force_leak * 1e3
}

fn force_max_mm() -> f64 {
    crate::compliance::ComplianceParams::default().force_max * 1e3
}

fn yes() -> bool {
    true
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LegsToml {
    left: LegToml,
    right: LegToml,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LegToml {
    joints: Vec<String>,
    #[serde(default)]
    toe_joint: Option<String>,
    #[serde(default)]
    sole_frame: Option<String>,
    #[serde(default)]
    sole_origin_mm: Option<[f64; 3]>,
    #[serde(default)]
    sensor_frames: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SoleToml {
    front_mm: f64,
    back_mm: f64,
    inner_mm: f64,
    outer_mm: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PostureToml {
    torso_height_mm: f64,
    #[serde(default)]
    joint_deg: std::collections::BTreeMap<String, f64>,
    #[serde(deserialize_with = "exactly_two")]
    torso_height_range_mm: [f64; 2],
    stance_width_mm: f64,
}

/// A pair of numbers from a TOML array of exactly two (`[10.0, 20.0]`): one of any other length is
/// an error naming the key, not cut to its first two numbers.
fn exactly_two<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    let v: Vec<f64> = Vec::deserialize(d)?;
    <[f64; 2]>::try_from(v.as_slice())
        .map_err(|_| serde::de::Error::invalid_length(v.len(), &"exactly two numbers"))
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LimitsToml {
    forward_mm: f64,
    backward_mm: f64,
    sideward_mm: f64,
    #[serde(deserialize_with = "exactly_two")]
    turn_deg: [f64; 2],
    #[serde(default)]
    turn_forward_mm: Option<f64>,
    #[serde(default)]
    turn_sideward_mm: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WalkToml {
    start_step_ms: f64,
    normal_step_ms: f64,
    stop_step_ms: f64,
    double_support_ms: f64,
    swing_height_mm: f64,
    sample_ms: f64,
}

/// A loaded robot: the validated model and facts of its files the model does not carry.
#[derive(Clone, Debug)]
pub struct LoadedRobot {
    /// The model.
    pub model: RobotModel,
    /// The URDF file that was read.
    pub urdf_path: PathBuf,
    /// The URDF text (for logs that embed the robot description).
    pub urdf_text: String,
    /// DOF as the robot's documentation counts them (`dof_paper`), if given.
    pub dof_documented: Option<u32>,
    /// URDF joint names of the joint vector `q`, in order.
    pub joint_names: Vec<String>,
    /// Effort limit of each joint of `q` (URDF `<limit effort>`), N·m.
    pub effort: Vec<f64>,
    /// Velocity limit of each joint of `q` (URDF `<limit velocity>`), rad/s; infinite where the
    /// URDF gives 0 or nothing (a URDF's way of saying "not limited").
    pub velocity: Vec<f64>,
    /// Servo gains (`[servo]`), if the config gives them.
    pub servo: Option<crate::servo::ServoGains>,
    /// Balancer gains and limits (`[balancer]`), if the config gives them.
    pub balancer: Option<crate::balancer::BalancerParams>,
    /// How the pattern library is built (`[patterns]`, defaults from `[limits]`).
    pub patterns: PatternConfig,
    /// Collision geometry of every link, in its link frame.
    pub geometry: Vec<Geometry>,
}

/// One collision shape of a link.
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    /// Link index.
    pub link: usize,
    /// Pose of the shape in the link frame.
    pub origin: Isometry3<f64>,
    /// The shape.
    pub shape: Shape,
}

/// A collision shape of a link, in its geometry frame (the URDF `<origin>` of the geometry).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Box with full side lengths, m.
    Box([f64; 3]),
    /// Cylinder along the local z axis, m.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Length, m.
        length: f64,
    },
    /// Capsule along the local z axis: a cylinder of `length` with a half sphere on each end, m.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Length between the centres of the end spheres, m.
        length: f64,
    },
    /// Sphere, m.
    Sphere(f64),
    /// A mesh, as its vertices (scaled by the URDF's `scale`, no duplicates), m; the simulator
    /// collides with their convex hull.
    Mesh(Arc<[Point3<f64>]>),
}

/// How far above a foot's lowest point its geometry still counts as its sole, m: `robot init`
/// proposes the sole from these points and the simulator stands a mesh foot on them. Exact for
/// boxes, spheres and cylinders, and wide enough for a mesh whose flat bottom is tessellated
/// with a slight camber.
pub const SOLE_TOLERANCE: f64 = 0.002;

/// The lowest of a foot's points (least z) and the rectangle, in x and y, of those within
/// [`SOLE_TOLERANCE`] of it: the sole `robot init` proposes and a mesh foot stands on in the
/// simulator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LowestRect {
    /// The lowest z, m.
    pub bottom: f64,
    /// Least x and y of the points near the bottom, m.
    pub lo: [f64; 2],
    /// Largest x and y of those points, m.
    pub hi: [f64; 2],
    /// How many points are near the bottom.
    pub points: usize,
}

impl LowestRect {
    /// The rectangle of `points`; `None` when there are none.
    pub fn of(points: &[Point3<f64>]) -> Option<LowestRect> {
        let bottom = points.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
        if !bottom.is_finite() {
            return None;
        }
        let mut r = LowestRect {
            bottom,
            lo: [f64::INFINITY; 2],
            hi: [f64::NEG_INFINITY; 2],
            points: 0,
        };
        for p in points.iter().filter(|p| p.z < bottom + SOLE_TOLERANCE) {
            r.points += 1;
            for k in 0..2 {
                r.lo[k] = r.lo[k].min(p[k]);
                r.hi[k] = r.hi[k].max(p[k]);
            }
        }
        Some(r)
    }
}

/// The geometry elements a foot touches the ground with: its collision elements, or its visual
/// ones when it has none (many published URDFs give the feet only a visual mesh).
pub fn contact_elements(link: &urdf_rs::Link) -> Vec<(&urdf_rs::Pose, &urdf_rs::Geometry)> {
    if link.collision.is_empty() {
        link.visual
            .iter()
            .map(|v| (&v.origin, &v.geometry))
            .collect()
    } else {
        link.collision
            .iter()
            .map(|c| (&c.origin, &c.geometry))
            .collect()
    }
}

/// Points of a rim circle sampled where a cylinder stands on its end (its whole rim is lowest).
const RIM_SAMPLES: usize = 16;

impl Shape {
    /// The farthest the shape reaches along the unit direction `dir`, for the shape placed at
    /// `pose`: `max over its points p of dir · p`, exactly (a box by its corners, a cylinder by its
    /// rims, a mesh by its vertices), m.
    pub fn support(&self, pose: &Isometry3<f64>, dir: &Vector3<f64>) -> f64 {
        let c = pose.translation.vector;
        let axis = pose.rotation * Vector3::z();
        // The farthest point of a circle of radius r about `axis` is r |dir - (dir·axis) axis|.
        let rim = |r: f64| r * (dir - axis * dir.dot(&axis)).norm();
        match self {
            Shape::Box([x, y, z]) => {
                let d = pose.rotation.inverse() * dir;
                c.dot(dir) + (d.x.abs() * x + d.y.abs() * y + d.z.abs() * z) / 2.0
            }
            Shape::Cylinder { radius, length } => {
                c.dot(dir) + (axis.dot(dir)).abs() * length / 2.0 + rim(*radius)
            }
            Shape::Capsule { radius, length } => {
                c.dot(dir) + (axis.dot(dir)).abs() * length / 2.0 + radius
            }
            Shape::Sphere(r) => c.dot(dir) + r,
            Shape::Mesh(points) => points
                .iter()
                .map(|p| (pose * p).coords.dot(dir))
                .fold(f64::NEG_INFINITY, f64::max),
        }
    }

    /// Candidates for the shape's lowest points (least world z) placed at `pose`: every point
    /// where it would touch a level floor is one of them or lies between them. A box gives its
    /// corners, a sphere its bottom, a capsule its two bottoms, a cylinder the lowest point of
    /// each rim (its whole rim, sampled, when it stands on an end), a mesh its vertices.
    pub fn lowest_candidates(&self, pose: &Isometry3<f64>) -> Vec<Point3<f64>> {
        let c = Point3::from(pose.translation.vector);
        let axis = pose.rotation * Vector3::z();
        let down = -Vector3::z();
        match self {
            Shape::Box([x, y, z]) => {
                let mut out = Vec::with_capacity(8);
                for sx in [-0.5, 0.5] {
                    for sy in [-0.5, 0.5] {
                        for sz in [-0.5, 0.5] {
                            out.push(pose * Point3::new(sx * x, sy * y, sz * z));
                        }
                    }
                }
                out
            }
            Shape::Sphere(r) => vec![c + down * *r],
            Shape::Capsule { radius, length } => [-0.5, 0.5]
                .iter()
                .map(|s| c + axis * (s * length) + down * *radius)
                .collect(),
            Shape::Cylinder { radius, length } => {
                let radial = down - axis * down.dot(&axis);
                let mut out = Vec::new();
                for s in [-0.5, 0.5] {
                    let centre = c + axis * (s * length);
                    if radial.norm() > 1e-6 {
                        out.push(centre + radial.normalize() * *radius);
                    } else {
                        // Standing on an end: the rim is level, every point of it is lowest.
                        let u = pose.rotation * Vector3::x();
                        let v = pose.rotation * Vector3::y();
                        for k in 0..RIM_SAMPLES {
                            let a = core::f64::consts::TAU * k as f64 / RIM_SAMPLES as f64;
                            out.push(centre + (u * libm::cos(a) + v * libm::sin(a)) * *radius);
                        }
                    }
                }
                out
            }
            Shape::Mesh(points) => points.iter().map(|p| pose * p).collect(),
        }
    }

    /// Whether every number of the shape is finite and every size is positive (mesh vertices are
    /// checked finite when read).
    pub fn is_valid(&self) -> bool {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        match self {
            Shape::Box(s) => s.iter().all(|v| pos(*v)),
            Shape::Cylinder { radius, length } => pos(*radius) && pos(*length),
            Shape::Capsule { radius, length } => {
                pos(*radius) && length.is_finite() && *length >= 0.0
            }
            Shape::Sphere(r) => pos(*r),
            Shape::Mesh(points) => !points.is_empty(),
        }
    }
}

impl LoadedRobot {
    /// Lowest and highest world z of the collision geometry for the link poses `poses`, m.
    pub fn z_extent(&self, poses: &[Isometry3<f64>]) -> (f64, f64) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for g in &self.geometry {
            let pose = poses[g.link] * g.origin;
            lo = lo.min(-g.shape.support(&pose, &-Vector3::z()));
            hi = hi.max(g.shape.support(&pose, &Vector3::z()));
        }
        (lo, hi)
    }
}

/// The most a robot.toml is read of, bytes (H6's is 6 kB).
pub const MAX_CONFIG_BYTES: u64 = 1 << 20;

/// The bytes of `path`, at most `max`: a longer file (or a device without end, `/dev/zero`) is
/// an error of kind `FileTooLarge` after `max + 1` bytes, not a read until memory runs out.
pub fn read_at_most(path: &Path, max: u64) -> std::io::Result<std::vec::Vec<u8>> {
    use std::io::Read;
    let mut bytes = std::vec::Vec::new();
    std::fs::File::open(path)?
        .take(max.saturating_add(1))
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(std::io::Error::new(
            std::io::ErrorKind::FileTooLarge,
            format!("more than {max} bytes (the most this file is read of)"),
        ));
    }
    Ok(bytes)
}

/// [`read_at_most`] as UTF-8 text.
pub fn read_text_at_most(path: &Path, max: u64) -> std::io::Result<std::string::String> {
    std::string::String::from_utf8(read_at_most(path, max)?)
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e))
}

fn read(path: &Path, max: u64) -> Result<String, LoadError> {
    read_text_at_most(path, max).map_err(|source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    })
}

fn nm(s: &str) -> Result<model::Name, ModelError> {
    model::name(s).ok_or(ModelError::NameTooLong)
}

fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    // URDF rpy: fixed-axis roll, pitch, yaw, i.e. R = Rz(yaw) Ry(pitch) Rx(roll).
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, pi, ya),
    )
}

/// Loads a robot from its `robot.toml` (which names the URDF).
pub fn load_robot(config: &Path) -> Result<LoadedRobot, LoadError> {
    let text = read(config, MAX_CONFIG_BYTES)?;
    let cfg: RobotToml = toml::from_str(&text).map_err(|source| LoadError::Config {
        path: config.to_path_buf(),
        source,
    })?;
    let urdf_path = config.parent().unwrap_or(Path::new(".")).join(&cfg.urdf);
    let urdf_text = read(&urdf_path, MAX_URDF_BYTES as u64)?;
    let robot = parse_urdf(&urdf_text, &urdf_path)?;
    build(&cfg, &robot, urdf_path, urdf_text)
}

/// Loads a robot from a URDF text and a `robot.toml` text (for tests and embedding).
pub fn load_robot_from_str(config_toml: &str, urdf: &str) -> Result<LoadedRobot, LoadError> {
    load_robot_from_str_at(config_toml, urdf, Path::new("<string>"))
}

/// [`load_robot_from_str`] for a URDF read from `urdf_path` (kept in the robot and in errors).
pub fn load_robot_from_str_at(
    config_toml: &str,
    urdf: &str,
    urdf_path: &Path,
) -> Result<LoadedRobot, LoadError> {
    let cfg: RobotToml = toml::from_str(config_toml).map_err(|source| LoadError::Config {
        path: PathBuf::from("<string>"),
        source,
    })?;
    let robot = parse_urdf(urdf, urdf_path)?;
    build(&cfg, &robot, urdf_path.to_path_buf(), urdf.to_string())
}

/// Parses a URDF text of at most [`MAX_URDF_BYTES`], read from `path` (named in errors). An
/// error of urdf-rs comes with its place in the text when it can be found
/// ([`LoadError::Urdf`]'s `at`).
pub fn parse_urdf(text: &str, path: &Path) -> Result<urdf_rs::Robot, LoadError> {
    if text.len() > MAX_URDF_BYTES {
        return Err(LoadError::UrdfTooLarge { len: text.len() });
    }
    urdf_rs::read_from_string(text).map_err(|source| LoadError::Urdf {
        path: path.to_path_buf(),
        // A URDF that never closes its <robot> element is truncated.
        truncated: !text.trim_end().ends_with("</robot>"),
        at: urdf_place::locate(text, &source.to_string()).map(Box::new),
        source,
    })
}

/// The end of [`LoadError::Urdf`]'s message: the place and what is wrong there, then urdf-rs's
/// own words; or urdf-rs's words alone when the place is unknown.
struct UrdfCause<'a> {
    at: &'a Option<Box<UrdfPlace>>,
    source: &'a urdf_rs::UrdfError,
}

impl core::fmt::Display for UrdfCause<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self.at {
            Some(place) => {
                let words = self.source.to_string();
                // serde-xml-rs prefixes the errors of the types it reads with this; it tells a
                // user nothing.
                let words = words.strip_prefix("custom: ").unwrap_or(&words);
                write!(f, "{place} (urdf-rs: {words})")
            }
            None => write!(f, "{}", self.source),
        }
    }
}

/// The link and joint names of a URDF, checked before the tree is walked: at most
/// [`DEFAULT_CAPACITY`] links (so the checks below stay small), no name used twice.
fn check_names(robot: &urdf_rs::Robot) -> Result<(), LoadError> {
    if robot.links.len() > DEFAULT_CAPACITY {
        return Err(ModelError::TooManyLinks {
            capacity: DEFAULT_CAPACITY,
        }
        .into());
    }
    if robot.joints.len() + 1 != robot.links.len() {
        return Err(LoadError::NotATree(format!(
            "{} joints for {} links (a tree has one joint fewer than links)",
            robot.joints.len(),
            robot.links.len()
        )));
    }
    if robot.links.iter().any(|l| l.name.is_empty()) {
        return Err(LoadError::EmptyName("link"));
    }
    if robot.joints.iter().any(|j| j.name.is_empty()) {
        return Err(LoadError::EmptyName("joint"));
    }
    let mut links = std::collections::BTreeSet::new();
    for l in &robot.links {
        if !links.insert(l.name.as_str()) {
            return Err(ModelError::DuplicateLink(nm(&l.name)?).into());
        }
    }
    let mut joints = std::collections::BTreeSet::new();
    for j in &robot.joints {
        if !joints.insert(j.name.as_str()) {
            return Err(LoadError::DuplicateJoint(j.name.clone()));
        }
    }
    Ok(())
}

fn params(cfg: &RobotToml) -> RobotParams {
    let mm = 1e-3;
    let ms = 1e-3;
    RobotParams {
        sole: SoleRect {
            front: cfg.sole.front_mm * mm,
            back: cfg.sole.back_mm * mm,
            inner: cfg.sole.inner_mm * mm,
            outer: cfg.sole.outer_mm * mm,
        },
        torso_height: cfg.posture.torso_height_mm * mm,
        torso_height_min: cfg.posture.torso_height_range_mm[0] * mm,
        torso_height_max: cfg.posture.torso_height_range_mm[1] * mm,
        stance_width: cfg.posture.stance_width_mm * mm,
        forward_limit: cfg.limits.forward_mm * mm,
        backward_limit: cfg.limits.backward_mm * mm,
        sideward_limit: cfg.limits.sideward_mm * mm,
        turn_forward_limit: cfg
            .limits
            .turn_forward_mm
            .unwrap_or(cfg.limits.forward_mm.max(cfg.limits.backward_mm))
            * mm,
        turn_sideward_limit: cfg
            .limits
            .turn_sideward_mm
            .unwrap_or(cfg.limits.sideward_mm)
            * mm,
        turn_angles: cfg.limits.turn_deg.map(f64::to_radians),
        start_step: cfg.walk.start_step_ms * ms,
        normal_step: cfg.walk.normal_step_ms * ms,
        stop_step: cfg.walk.stop_step_ms * ms,
        double_support: cfg.walk.double_support_ms * ms,
        swing_height: cfg.walk.swing_height_mm * mm,
        sample_period: cfg.walk.sample_ms * ms,
    }
}

fn build(
    cfg: &RobotToml,
    robot: &urdf_rs::Robot,
    urdf_path: PathBuf,
    urdf_text: String,
) -> Result<LoadedRobot, LoadError> {
    check_names(robot)?;
    let mut model: RobotModel = Model::new(nm(&cfg.name)?, params(cfg));
    // The root: the one link that is no joint's child.
    let is_child = |l: &str| robot.joints.iter().any(|j| j.child.link == l);
    let roots: Vec<&urdf_rs::Link> = robot.links.iter().filter(|l| !is_child(&l.name)).collect();
    let [root] = roots.as_slice() else {
        return Err(LoadError::NotATree(format!("{} root links", roots.len())));
    };
    for l in &robot.links {
        if robot
            .joints
            .iter()
            .filter(|j| j.child.link == l.name)
            .count()
            > 1
        {
            return Err(LoadError::NotATree(format!(
                "link `{}` has more than one parent",
                l.name
            )));
        }
    }
    // Depth-first from the root, children in URDF joint order: parents come first.
    let mut order: Vec<(&urdf_rs::Link, Option<&urdf_rs::Joint>, Option<usize>)> = Vec::new();
    let mut stack: Vec<(&str, Option<&urdf_rs::Joint>, Option<usize>)> =
        vec![(root.name.as_str(), None, None)];
    let mut joint_names = Vec::new();
    let mut effort = Vec::new();
    let mut velocity = Vec::new();
    while let Some((name, joint, parent)) = stack.pop() {
        let link = robot.links.iter().find(|l| l.name == name).ok_or_else(|| {
            LoadError::Model(ModelError::MissingLink(
                model::name(name).unwrap_or_default(),
            ))
        })?;
        if order.iter().any(|(l, _, _)| l.name == name) {
            return Err(LoadError::NotATree(format!(
                "link `{name}` is reached twice"
            )));
        }
        let index = order.len();
        order.push((link, joint, parent));
        for j in robot.joints.iter().rev().filter(|j| j.parent.link == name) {
            stack.push((j.child.link.as_str(), Some(j), Some(index)));
        }
    }
    if order.len() != robot.links.len() {
        return Err(LoadError::NotATree(
            "some links are not connected to the root".into(),
        ));
    }
    for (link, joint, parent) in &order {
        let (origin, kind, jname) = match joint {
            None => (Isometry3::identity(), JointKind::Fixed, ""),
            Some(j) => {
                let kind = match j.joint_type {
                    urdf_rs::JointType::Fixed => JointKind::Fixed,
                    urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                        let a = Vector3::from(j.axis.xyz.0);
                        let n = a.norm();
                        if !(n.is_finite() && n > 0.0) {
                            return Err(ModelError::BadAxis(nm(&j.name)?).into());
                        }
                        let (lower, upper) = if j.joint_type == urdf_rs::JointType::Continuous {
                            (f64::NEG_INFINITY, f64::INFINITY)
                        } else {
                            (j.limit.lower, j.limit.upper)
                        };
                        JointKind::Revolute {
                            axis: a / n,
                            lower,
                            upper,
                        }
                    }
                    ref other => {
                        return Err(LoadError::UnsupportedJoint {
                            joint: j.name.clone(),
                            kind: format!("{other:?}").to_lowercase(),
                        });
                    }
                };
                (pose(&j.origin), kind, j.name.as_str())
            }
        };
        if kind.is_movable() {
            let e = joint.map_or(0.0, |j| j.limit.effort);
            if !(e.is_finite() && e >= 0.0) {
                return Err(LoadError::BadEffort {
                    joint: jname.to_string(),
                    effort: e,
                });
            }
            let v = joint.map_or(0.0, |j| j.limit.velocity);
            if !(v.is_finite() && v >= 0.0) {
                return Err(LoadError::BadVelocity {
                    joint: jname.to_string(),
                    velocity: v,
                });
            }
            joint_names.push(jname.to_string());
            effort.push(e);
            velocity.push(if v > 0.0 { v } else { f64::INFINITY });
        }
        let inertial = &link.inertial;
        let r = pose(&inertial.origin);
        let i = &inertial.inertia;
        let i_local = Matrix3::new(
            i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
        );
        let rm = r.rotation.to_rotation_matrix().into_inner();
        // A leg may hang on a link welded to the torso (a URDF's mass-less `base_link` over its
        // pelvis): the hip joint is then placed on the torso itself, through the fixed joints
        // between, which is the same rigid body; every link's pose is unchanged.
        let (parent, origin) = if [&cfg.legs.left, &cfg.legs.right]
            .iter()
            .any(|l| l.joints.first().is_some_and(|j| j == jname))
        {
            onto_torso(&order, *parent, origin, &cfg.torso_link)
        } else {
            (*parent, origin)
        };
        model.add_link(Link {
            name: nm(&link.name)?,
            joint_name: nm(jname)?,
            parent,
            origin,
            joint: kind,
            q_index: None,
            mass: inertial.mass.value,
            com: r.translation.vector,
            inertia: rm * i_local * rm.transpose(),
            nominal: cfg
                .posture
                .joint_deg
                .get(jname)
                .map_or(0.0, |d| d.to_radians()),
        })?;
    }
    for (j, deg) in &cfg.posture.joint_deg {
        let Some(i) = model.find_joint(j) else {
            return Err(ModelError::MissingJoint(model::name(j).unwrap_or_default()).into());
        };
        let JointKind::Revolute { lower, upper, .. } = model.link(i).joint else {
            return Err(ModelError::MissingJoint(model::name(j).unwrap_or_default()).into());
        };
        let angle = deg.to_radians();
        if !(angle.is_finite() && lower <= angle && angle <= upper) {
            return Err(ModelError::NominalOutsideLimits {
                joint: nm(j)?,
                angle,
                lower,
                upper,
            }
            .into());
        }
    }
    let torso = model
        .find_link(&cfg.torso_link)
        .ok_or_else(|| ModelError::MissingLink(model::name(&cfg.torso_link).unwrap_or_default()))?;
    model.set_torso(torso)?;
    for (side, leg_cfg) in [(Side::Left, &cfg.legs.left), (Side::Right, &cfg.legs.right)] {
        if let Some(j) = robot
            .joints
            .iter()
            .find(|j| j.mimic.is_some() && leg_cfg.joints.contains(&j.name))
        {
            return Err(LoadError::MimicInLeg(j.name.clone()));
        }
        let leg = build_leg(&model, side, leg_cfg)?;
        model.set_leg(side, leg);
    }
    model.finish()?;
    let geometry = link_geometry(&model, &order, &urdf_path)?;
    check_gains(cfg)?;
    let patterns = pattern_config(cfg)?;
    Ok(LoadedRobot {
        patterns,
        model,
        urdf_path,
        urdf_text,
        dof_documented: cfg.dof_paper,
        servo: cfg.servo.as_ref().map(|s| crate::servo::ServoGains {
            kp_leg: s.kp_leg,
            kd_leg: s.kd_leg,
            kp_other: s.kp_other,
            kd_other: s.kd_other,
            torque_scale: s.torque_scale,
        }),
        balancer: cfg
            .balancer
            .as_ref()
            .map(|b| crate::balancer::BalancerParams {
                gain: b.gain,
                max_offset: b.max_offset_mm * 1e-3,
                leak: b.leak_s,
                zmp_filter_s: b.zmp_filter_ms * 1e-3,
                enabled: b.enabled,
                compliance: crate::compliance::ComplianceParams {
                    ankle_gain: b.ankle_gain,
                    ankle_leak: b.ankle_leak_ms * 1e-3,
                    ankle_max: b.ankle_max_deg.to_radians(),
                    ankle_margin: b.ankle_margin_mm * 1e-3,
                    landing_hold: b.landing_hold,
                    landing_release: b.landing_release_ms * 1e-3,
                    force_gain: b.force_gain,
                    force_leak: b.force_leak_ms * 1e-3,
                    force_max: b.force_max_mm * 1e-3,
                },
            }),
        joint_names,
        effort,
        velocity,
        geometry,
    })
}

/// `parent` and the joint `origin` in it, re-expressed on the link `torso` when `parent` is
/// welded to it by fixed joints (from below: the torso is an ancestor); unchanged otherwise.
fn onto_torso(
    order: &[(&urdf_rs::Link, Option<&urdf_rs::Joint>, Option<usize>)],
    parent: Option<usize>,
    origin: Isometry3<f64>,
    torso: &str,
) -> (Option<usize>, Isometry3<f64>) {
    let (mut p, mut o) = (parent, origin);
    while let Some(pi) = p {
        let (link, joint, up) = order[pi];
        if link.name == torso {
            return (p, o);
        }
        match joint {
            Some(j) if j.joint_type == urdf_rs::JointType::Fixed => {
                o = pose(&j.origin) * o;
                p = up;
            }
            _ => break,
        }
    }
    (parent, origin)
}

/// The shapes of URDF geometry elements, each mesh file read once (a URDF often names one mesh
/// for several links, or for both the visual and the collision element).
#[derive(Default)]
pub struct MeshCache {
    /// Vertices by file and scale (as bits: a scale is finite, checked before it is a key).
    meshes: std::collections::BTreeMap<MeshKey, Arc<[Point3<f64>]>>,
}

type MeshKey = (PathBuf, [u64; 3]);

impl MeshCache {
    /// The shape of one URDF `<geometry>` of a URDF read from `urdf_path` (mesh files resolved
    /// by [`crate::mesh::resolve`]).
    pub fn shape(
        &mut self,
        g: &urdf_rs::Geometry,
        urdf_path: &Path,
    ) -> Result<Shape, crate::mesh::MeshError> {
        Ok(match g {
            urdf_rs::Geometry::Box { size } => Shape::Box(size.0),
            urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
                radius: *radius,
                length: *length,
            },
            urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
                radius: *radius,
                length: *length,
            },
            urdf_rs::Geometry::Sphere { radius } => Shape::Sphere(*radius),
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let scale = scale.map_or([1.0; 3], |s| s.0);
                if !scale.iter().all(|v| v.is_finite() && *v > 0.0) {
                    return Err(crate::mesh::MeshError::Scale {
                        uri: filename.clone(),
                        scale,
                    });
                }
                let path = crate::mesh::resolve(filename, urdf_path)?;
                let key = (path, scale.map(f64::to_bits));
                if let Some(p) = self.meshes.get(&key) {
                    return Ok(Shape::Mesh(p.clone()));
                }
                let p: Arc<[Point3<f64>]> = crate::mesh::vertices(&key.0, scale)?.into();
                self.meshes.insert(key, p.clone());
                Shape::Mesh(p)
            }
        })
    }
}

/// The collision geometry of every link, in its link frame. A foot or toe link without
/// collision geometry takes its visual geometry instead (many published URDFs give the feet only
/// a visual mesh), so that it still touches the ground in the simulator. Mesh files are resolved
/// against the URDF's path ([`crate::mesh::resolve`]) and each file is read once.
fn link_geometry(
    model: &RobotModel,
    order: &[(&urdf_rs::Link, Option<&urdf_rs::Joint>, Option<usize>)],
    urdf_path: &Path,
) -> Result<Vec<Geometry>, LoadError> {
    let feet: Vec<usize> = Side::BOTH
        .iter()
        .flat_map(|s| {
            let leg = model.leg(*s);
            core::iter::once(leg.foot()).chain(leg.toe)
        })
        .collect();
    let mut meshes = MeshCache::default();
    let mut geometry = Vec::new();
    for (i, (link, _, _)) in order.iter().enumerate() {
        let parts = if feet.contains(&i) {
            contact_elements(link)
        } else {
            link.collision
                .iter()
                .map(|c| (&c.origin, &c.geometry))
                .collect()
        };
        let bad = |what: String| LoadError::Geometry {
            link: link.name.clone(),
            message: what,
        };
        for (origin, g) in parts {
            let shape = meshes
                .shape(g, urdf_path)
                .map_err(|source| LoadError::Mesh {
                    link: link.name.clone(),
                    source,
                })?;
            if !shape.is_valid() {
                return Err(bad(format!("{shape:?}: sizes must be finite and > 0")));
            }
            let origin_ok = origin
                .xyz
                .0
                .iter()
                .chain(origin.rpy.0.iter())
                .all(|v| v.is_finite());
            if !origin_ok {
                return Err(bad(format!(
                    "geometry origin xyz {:?} rpy {:?} is not finite",
                    origin.xyz.0, origin.rpy.0
                )));
            }
            geometry.push(Geometry {
                link: i,
                origin: pose(origin),
                shape,
            });
        }
    }
    Ok(geometry)
}

/// The `[patterns]` section with its defaults, every value range-checked (a corner of at most
/// 2 m, margins of at most 100 mm and 30 deg).
fn pattern_config(cfg: &RobotToml) -> Result<PatternConfig, LoadError> {
    let p = cfg.patterns.as_ref();
    let get = |v: Option<f64>, default: f64| v.unwrap_or(default);
    let forward = get(
        p.and_then(|p| p.forward_mm),
        cfg.limits.forward_mm.max(cfg.limits.backward_mm),
    );
    let sideward = get(p.and_then(|p| p.sideward_mm), cfg.limits.sideward_mm);
    let turn_stride = get(p.and_then(|p| p.turn_stride_mm), forward / 2.0);
    let zmp_margin = get(p.and_then(|p| p.zmp_margin_mm), 5.0);
    let joint_margin = get(p.and_then(|p| p.joint_margin_deg), 1.0);
    for (v, lo, hi, key) in [
        (forward, 0.0, 2000.0, "patterns.forward_mm"),
        (sideward, 0.0, 2000.0, "patterns.sideward_mm"),
        (turn_stride, 0.0, 2000.0, "patterns.turn_stride_mm"),
    ] {
        if !(v > lo && v <= hi) {
            return Err(ModelError::BadParam {
                key,
                value: v,
                expected: "must be in (0, 2000] mm",
            }
            .into());
        }
    }
    if !(0.0..=100.0).contains(&zmp_margin) {
        return Err(ModelError::BadParam {
            key: "patterns.zmp_margin_mm",
            value: zmp_margin,
            expected: "must be in [0, 100] mm",
        }
        .into());
    }
    if !(0.0..=30.0).contains(&joint_margin) {
        return Err(ModelError::BadParam {
            key: "patterns.joint_margin_deg",
            value: joint_margin,
            expected: "must be in [0, 30] degrees",
        }
        .into());
    }
    let (step_times, step_time_count) =
        step_times(cfg, p.and_then(|p| p.step_times_ms.as_deref()))?;
    Ok(PatternConfig {
        forward: forward * 1e-3,
        sideward: sideward * 1e-3,
        turn_stride: turn_stride * 1e-3,
        zmp_margin: zmp_margin * 1e-3,
        joint_margin: joint_margin.to_radians(),
        step_times,
        step_time_count,
    })
}

/// `[patterns] step_times_ms`: strictly ascending, at most `MAX_PACES`, `walk.normal_step_ms`
/// among them, each in [100, 10000] ms and scaling every `[walk]` step time to whole samples.
fn step_times(
    cfg: &RobotToml,
    given: Option<&[f64]>,
) -> Result<([f64; crate::library::MAX_PACES], usize), LoadError> {
    use crate::library::MAX_PACES;
    const KEY: &str = "patterns.step_times_ms";
    let w = &cfg.walk;
    let nominal = [w.normal_step_ms];
    let list = given.unwrap_or(&nominal);
    let bad = |value: f64, expected: &'static str| -> LoadError {
        ModelError::BadParam {
            key: KEY,
            value,
            expected,
        }
        .into()
    };
    if list.is_empty() || list.len() > MAX_PACES {
        return Err(bad(list.len() as f64, "must list 1 to 5 step times"));
    }
    let mut out = [0.0; MAX_PACES];
    for (k, &t) in list.iter().enumerate() {
        if !(100.0..=10_000.0).contains(&t) {
            return Err(bad(t, "every step time must be in [100, 10000] ms"));
        }
        if k > 0 && !(t > list[k - 1]) {
            return Err(bad(t, "step times must be strictly ascending"));
        }
        // Every phase of every group scales by t / normal: each must stay whole samples.
        let f = t / w.normal_step_ms;
        for d in [
            w.start_step_ms,
            w.normal_step_ms,
            w.stop_step_ms,
            w.double_support_ms / 2.0,
        ] {
            let samples = d * f / w.sample_ms;
            if (samples - samples.round()).abs() > 1e-6 {
                return Err(bad(
                    t,
                    "must scale every [walk] step time (and half the double support) to whole samples",
                ));
            }
        }
        out[k] = t * 1e-3;
    }
    if !list.contains(&w.normal_step_ms) {
        return Err(bad(w.normal_step_ms, "must include walk.normal_step_ms"));
    }
    Ok((out, list.len()))
}

/// The `[servo]` and `[balancer]` numbers: gains and limits in `[0, 1e9]`, scales and time
/// constants in `(0, 1e9]` (beyond, a PD torque can overflow to infinity and NaN).
fn check_gains(cfg: &RobotToml) -> Result<(), LoadError> {
    const MAX: f64 = 1e9;
    let at_least_zero = |key, v: f64| {
        if (0.0..=MAX).contains(&v) {
            Ok(())
        } else {
            Err(ModelError::BadParam {
                key,
                value: v,
                expected: "must be in [0, 1e9]",
            })
        }
    };
    let positive = |key, v: f64| {
        if v > 0.0 && v <= MAX {
            Ok(())
        } else {
            Err(ModelError::BadParam {
                key,
                value: v,
                expected: "must be in (0, 1e9]",
            })
        }
    };
    let within = |key, v: f64, max: f64, expected| {
        if (0.0..=max).contains(&v) {
            Ok(())
        } else {
            Err(ModelError::BadParam {
                key,
                value: v,
                expected,
            })
        }
    };
    if let Some(s) = &cfg.servo {
        at_least_zero("servo.kp_leg", s.kp_leg)?;
        at_least_zero("servo.kd_leg", s.kd_leg)?;
        at_least_zero("servo.kp_other", s.kp_other)?;
        at_least_zero("servo.kd_other", s.kd_other)?;
        positive("servo.torque_scale", s.torque_scale)?;
    }
    if let Some(b) = &cfg.balancer {
        at_least_zero("balancer.gain", b.gain)?;
        at_least_zero("balancer.max_offset_mm", b.max_offset_mm)?;
        positive("balancer.leak_s", b.leak_s)?;
        at_least_zero("balancer.zmp_filter_ms", b.zmp_filter_ms)?;
        at_least_zero("balancer.ankle_gain", b.ankle_gain)?;
        positive("balancer.ankle_leak_ms", b.ankle_leak_ms)?;
        // A tilt of the sole beyond 45 degrees is no compliance any more.
        within(
            "balancer.ankle_max_deg",
            b.ankle_max_deg,
            45.0,
            "must be in [0, 45] degrees",
        )?;
        at_least_zero("balancer.ankle_margin_mm", b.ankle_margin_mm)?;
        positive("balancer.landing_release_ms", b.landing_release_ms)?;
        at_least_zero("balancer.force_gain", b.force_gain)?;
        positive("balancer.force_leak_ms", b.force_leak_ms)?;
        // More than a few centimetres between the soles is a step, not a correction.
        within(
            "balancer.force_max_mm",
            b.force_max_mm,
            50.0,
            "must be in [0, 50] mm",
        )?;
    }
    Ok(())
}

fn joint_link(model: &RobotModel, joint: &str) -> Result<usize, LoadError> {
    model
        .find_joint(joint)
        .ok_or_else(|| ModelError::MissingJoint(model::name(joint).unwrap_or_default()).into())
}

/// Pose of frame link `frame` in the `foot` link, through fixed joints only.
fn frame_on_foot(
    model: &RobotModel,
    foot: usize,
    frame: &str,
) -> Result<Isometry3<f64>, LoadError> {
    let mut i = model
        .find_link(frame)
        .ok_or_else(|| ModelError::MissingLink(model::name(frame).unwrap_or_default()))?;
    let not_on_foot = || LoadError::NotOnFoot {
        frame: frame.to_string(),
        foot: model.link(foot).name.to_string(),
    };
    let mut pose = Isometry3::identity();
    while i != foot {
        let l = model.link(i);
        if l.joint.is_movable() {
            return Err(not_on_foot());
        }
        pose = l.origin * pose;
        i = l.parent.ok_or_else(not_on_foot)?;
    }
    Ok(pose)
}

fn build_leg(model: &RobotModel, side: Side, cfg: &LegToml) -> Result<Leg, LoadError> {
    let [a, b, c, d, e, f] = cfg.joints.as_slice() else {
        return Err(ModelError::LegNotSixDof {
            side,
            reason: "the config lists a number of joints other than six",
        }
        .into());
    };
    let mut links = [0; 6];
    for (slot, j) in links.iter_mut().zip([a, b, c, d, e, f]) {
        *slot = joint_link(model, j)?;
    }
    let foot = links[5];
    let toe = match &cfg.toe_joint {
        Some(t) => Some(joint_link(model, t)?),
        None => None,
    };
    let sole = match (&cfg.sole_frame, cfg.sole_origin_mm) {
        (Some(f), None) => frame_on_foot(model, foot, f)?,
        (None, Some(o)) if o.iter().all(|v| v.is_finite() && v.abs() <= 2000.0) => {
            Isometry3::from_parts(
                Translation3::new(o[0] * 1e-3, o[1] * 1e-3, o[2] * 1e-3),
                UnitQuaternion::identity(),
            )
        }
        (None, Some(o)) => {
            return Err(ModelError::BadParam {
                key: "legs.*.sole_origin_mm",
                value: o
                    .iter()
                    .copied()
                    .find(|v| !(v.is_finite() && v.abs() <= 2000.0))
                    .unwrap_or(f64::NAN),
                expected: "must be finite, within ±2000 mm",
            }
            .into());
        }
        _ => return Err(LoadError::SoleFrame(side)),
    };
    if cfg.sensor_frames.len() > MAX_SENSORS {
        return Err(ModelError::TooManySensors(side).into());
    }
    for (k, name) in cfg.sensor_frames.iter().enumerate() {
        if cfg.sensor_frames[..k].contains(name) {
            return Err(LoadError::DuplicateSensor {
                side: if side == Side::Left { "left" } else { "right" },
                frame: name.clone(),
            });
        }
    }
    let mut sensors = [Vector3::zeros(); MAX_SENSORS];
    for (s, name) in sensors.iter_mut().zip(&cfg.sensor_frames) {
        *s = frame_on_foot(model, foot, name)?.translation.vector;
    }
    Ok(Leg {
        links,
        toe,
        sole,
        sensors,
        n_sensors: cfg.sensor_frames.len(),
        analytic: None,
    })
}

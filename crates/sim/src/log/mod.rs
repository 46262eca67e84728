//! The MCAP log of a simulation run, with Foxglove schemas so the file opens in Foxglove.
//!
//! Files: `writer.rs` ([`McapLog`]), `messages.rs` (the JSON message types, which the writer
//! serialises and [`read_topic`] deserialises), `schema.rs` (their JSON schemas), `reader.rs`
//! ([`read_log`]: any file, finished or killed, without trusting its sizes), `recover.rs`
//! ([`recover`]: a killed file made complete and indexed).
//!
//! [`McapLog`] writes one [MCAP](https://mcap.dev) file per run. Every message is JSON
//! (`message_encoding = "json"`) and every channel has a JSON schema
//! (`schema.encoding = "jsonschema"`); the Foxglove types use their Foxglove schema names, so the
//! 3D, Plot and Raw Messages panels recognise them.
//!
//! | Topic | Schema | Written by |
//! |-------|--------|------------|
//! | [`/robot_description`](TOPIC_ROBOT_DESCRIPTION) | `std_msgs/String` `{data}` (the URDF) | [`McapLog::new`], once, at t = 0 |
//! | [`/tf`](TOPIC_TF) | `foxglove.FrameTransforms`: `world` → the root link (the torso) and each link's parent → the link, as the URDF's tree (`world` → every link for a log made without a robot, [`McapLog::new`]) | [`McapLog::frame`] |
//! | [`/joint_states`](TOPIC_JOINT_STATES) | `gaitmix.JointState` `{timestamp, name[], position[], target[]}` | [`McapLog::frame`] |
//! | [`/torso_pose`](TOPIC_TORSO_POSE) | `foxglove.PoseInFrame` (frame `world`) | [`McapLog::frame`] |
//! | [`/zmp`](TOPIC_ZMP) | `gaitmix.Zmp` `{timestamp, reference {x, y}, measured {x, y} \| null}` | [`McapLog::frame`] |
//! | [`/support_polygon`](TOPIC_SUPPORT_POLYGON) | `foxglove.SceneUpdate`: a line loop, plus a sphere per ZMP | [`McapLog::frame`] |
//! | [`/joints`](TOPIC_JOINTS) | `foxglove.JointStates`: each joint's measured angle | [`McapLog::frame`] |
//! | [`/zmp/reference`](TOPIC_ZMP_REFERENCE) | `foxglove.Point3InFrame` (frame `world`, z = 0) | [`McapLog::frame`] |
//! | [`/zmp/measured`](TOPIC_ZMP_MEASURED) | `foxglove.Point3InFrame` (frame `world`, z = 0), only with ground contact | [`McapLog::frame`] |
//! | [`/step_events`](TOPIC_STEP_EVENTS) | `gaitmix.StepEvent` `{timestamp, index, kind, foot, commanded, achieved}` | [`McapLog::step_event`] |
//! | [`/footprints`](TOPIC_FOOTPRINTS) | `foxglove.SceneUpdate`: a cube per commanded (blue) and achieved (green) footprint | [`McapLog::step_event`] |
//!
//! The last three are the standard-schema twins of `/joint_states` and `/zmp` (which keep the
//! project's own schemas for the tools that read them): Foxglove's Plot panel plots
//! `/zmp/measured.point.x` and its 3D panel poses the URDF of `/robot_description` from `/tf`.
//!
//! **Live view.** A [`Tee`] given to [`McapLog::with_tee`] receives every message as it is
//! written, as the same bytes on the same channel (`gaitmix sim --live` serves them to Foxglove
//! over its WebSocket protocol), so a recorded run and a live one look the same; a log may have
//! a tee and no file.
//!
//! A file-level MCAP metadata record [`METADATA_NAME`] holds `{"robot": robot_name}`.
//!
//! **Times.** Every message's `log_time` and `publish_time` is the simulation time in
//! nanoseconds (`round(t * 1e9)`), and the `timestamp` fields hold the same instant as
//! `{sec, nsec}`; the wall clock is never read, so two runs with the same inputs write the same
//! messages (and, with this writer's single-threaded zstd, the same bytes).
//!
//! **Killed runs.** Messages are written in zstd-compressed chunks.
//! [`McapLog::flush_step`] ends the current chunk and flushes it to the OS, so a process killed
//! afterwards leaves a file whose messages up to that call are readable (without the summary
//! and footer, which [`McapLog::finish`] writes); [`read_log`] reads such a file and says it
//! was [`LogEnd::Truncated`], and [`recover`] (`gaitmix log recover`) writes its complete,
//! indexed copy, which the standard indexed readers open. Messages after the last flush are
//! lost unless a chunk filled up (1 MiB uncompressed) and was written on its own. Dropping a
//! [`McapLog`] without [`McapLog::finish`] still finishes the file (the `mcap` writer does so on
//! drop, ignoring errors); a run stopped by a signal finishes it (see
//! `gaitmix_sim::closed_loop::LoopConfig::stop`).

use mcap::McapError;

mod messages;
mod reader;
mod recover;
mod schema;
mod writer;

pub use messages::{
    JointStateMsg, JointStatesMsg, Point3InFrameMsg, PoseInFrameMsg, StepEventMsg, Time, Vec3, Xy,
    XyYaw, ZmpMsg,
};
pub use reader::{
    ChannelRecord, LogEnd, LogRecords, MAX_RECORD_LEN, MessageRecord, SchemaRecord, read_log,
    read_messages_tolerant, read_topic,
};
pub use recover::{Recovered, recover};
pub use writer::{McapLog, Tee};

/// The most a log is read of to be drawn or recovered, bytes (a walk of H6 logs about 0.15 MB
/// per simulated second: this is hours of walking).
pub const MAX_LOG_BYTES: u64 = 4 << 30;

/// Topic of the robot's URDF (`std_msgs/String`-like `{"data": urdf}`), written once at t = 0.
pub const TOPIC_ROBOT_DESCRIPTION: &str = "/robot_description";
/// Topic of the world pose of every link (`foxglove.FrameTransforms`, parent [`WORLD_FRAME`]).
pub const TOPIC_TF: &str = "/tf";
/// Topic of the measured and commanded joint angles (`gaitmix.JointState`).
pub const TOPIC_JOINT_STATES: &str = "/joint_states";
/// Topic of the torso pose (`foxglove.PoseInFrame`, frame [`WORLD_FRAME`]).
pub const TOPIC_TORSO_POSE: &str = "/torso_pose";
/// Topic of the reference and measured ZMP (`gaitmix.Zmp`).
pub const TOPIC_ZMP: &str = "/zmp";
/// Topic of the support polygon and the ZMPs drawn on the ground (`foxglove.SceneUpdate`).
pub const TOPIC_SUPPORT_POLYGON: &str = "/support_polygon";
/// Topic of the step events (`gaitmix.StepEvent`).
pub const TOPIC_STEP_EVENTS: &str = "/step_events";
/// Topic of the commanded and achieved footprints so far (`foxglove.SceneUpdate`).
pub const TOPIC_FOOTPRINTS: &str = "/footprints";
/// Topic of the measured joint angles in the standard schema (`foxglove.JointStates`).
pub const TOPIC_JOINTS: &str = "/joints";
/// Topic of the reference ZMP as a point (`foxglove.Point3InFrame`, frame [`WORLD_FRAME`]).
pub const TOPIC_ZMP_REFERENCE: &str = "/zmp/reference";
/// Topic of the measured ZMP as a point (`foxglove.Point3InFrame`), only with ground contact.
pub const TOPIC_ZMP_MEASURED: &str = "/zmp/measured";
/// The fixed frame: the parent of every link transform and the frame of every pose.
pub const WORLD_FRAME: &str = "world";
/// Name of the MCAP metadata record holding `{"robot": robot_name}`.
pub const METADATA_NAME: &str = "gaitmix.run";
/// Message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "json";
/// Schema encoding of every schema.
pub const SCHEMA_ENCODING: &str = "jsonschema";

/// Every channel of the log as `(topic, schema name)`, in the order the channels are added.
pub const CHANNELS: [(&str, &str); 11] = [
    (TOPIC_ROBOT_DESCRIPTION, "std_msgs/String"),
    (TOPIC_TF, "foxglove.FrameTransforms"),
    (TOPIC_JOINT_STATES, "gaitmix.JointState"),
    (TOPIC_TORSO_POSE, "foxglove.PoseInFrame"),
    (TOPIC_ZMP, "gaitmix.Zmp"),
    (TOPIC_SUPPORT_POLYGON, "foxglove.SceneUpdate"),
    (TOPIC_STEP_EVENTS, "gaitmix.StepEvent"),
    (TOPIC_FOOTPRINTS, "foxglove.SceneUpdate"),
    (TOPIC_JOINTS, "foxglove.JointStates"),
    (TOPIC_ZMP_REFERENCE, "foxglove.Point3InFrame"),
    (TOPIC_ZMP_MEASURED, "foxglove.Point3InFrame"),
];

/// Every channel as `(topic, schema name, JSON schema bytes)`, in [`CHANNELS`] order: what a
/// [`Tee`] advertises so its messages decode as the log's do.
pub fn channel_schemas() -> Vec<(&'static str, &'static str, Vec<u8>)> {
    CHANNELS
        .iter()
        .map(|(topic, name)| {
            (
                *topic,
                *name,
                schema::schema_for(name).to_string().into_bytes(),
            )
        })
        .collect()
}

/// Default size of a footprint cube (length along the foot, width, height), m.
pub const DEFAULT_FOOTPRINT_SIZE: [f64; 3] = [0.20, 0.10, 0.005];

/// Number of messages [`McapLog::frame`] writes per call with a measured ZMP (one less, no
/// [`TOPIC_ZMP_MEASURED`], without).
pub const MESSAGES_PER_FRAME: u64 = 8;
/// Number of messages [`McapLog::step_event`] writes per call.
pub const MESSAGES_PER_STEP_EVENT: u64 = 2;

// Channel indices into `McapLog::channels` / `CHANNELS`.
pub(crate) const CH_ROBOT: usize = 0;
pub(crate) const CH_TF: usize = 1;
pub(crate) const CH_JOINTS: usize = 2;
pub(crate) const CH_TORSO: usize = 3;
pub(crate) const CH_ZMP: usize = 4;
pub(crate) const CH_SUPPORT: usize = 5;
pub(crate) const CH_STEPS: usize = 6;
pub(crate) const CH_FOOTPRINTS: usize = 7;
pub(crate) const CH_JOINTS_STD: usize = 8;
pub(crate) const CH_ZMP_REFERENCE: usize = 9;
pub(crate) const CH_ZMP_MEASURED: usize = 10;

/// Largest sim time accepted, s (Foxglove's `timestamp.sec` is a `u32`).
pub(crate) const MAX_TIME_S: f64 = u32::MAX as f64;
pub(crate) const NS_PER_S: u64 = 1_000_000_000;

/// An error writing or reading a log.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LogError {
    /// An I/O error of the underlying file or writer.
    #[error("MCAP log I/O error: {0}")]
    Io(#[from] std::io::Error),
    /// An error of the `mcap` writer or reader (which includes the I/O errors it meets).
    #[error("MCAP error: {0}")]
    Mcap(#[from] McapError),
    /// A message could not be serialised to JSON.
    #[error("JSON serialisation failed: {0}")]
    Json(#[from] serde_json::Error),
    /// A sim time that is not finite, negative, or beyond 2^32 s.
    #[error("invalid sim time {0} s: must be finite, >= 0 and < 2^32 s")]
    InvalidTime(f64),
    /// A frame whose joint names, angles and targets differ in length.
    #[error("frame has {names} joint names, {angles} joint angles and {targets} joint targets")]
    JointLengthMismatch {
        /// Number of joint names.
        names: usize,
        /// Number of measured joint angles.
        angles: usize,
        /// Number of joint targets.
        targets: usize,
    },
    /// [`McapLog::finish`] of a log that has no file (only a tee): use [`McapLog::close`].
    #[error("this log has no file to finish")]
    NoFile,
    /// The bytes do not start with the MCAP magic.
    #[error("not an MCAP file: bad start magic")]
    NotMcap,
    /// A schema, channel or metadata record whose strings or maps claim more bytes than it has.
    #[error("corrupted MCAP record (opcode {opcode:#04x}): a length inside it exceeds the record")]
    BadRecord {
        /// The record's opcode.
        opcode: u8,
    },
    /// A message of a known topic does not have its schema's fields.
    #[error("message {index} on {topic}: {error}")]
    Message {
        /// Topic.
        topic: String,
        /// Index among the messages of that topic.
        index: usize,
        /// What is wrong.
        error: serde_json::Error,
    },
}

/// A pose in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose3 {
    /// Position, m.
    pub position: [f64; 3],
    /// Orientation as a unit quaternion `[x, y, z, w]`.
    pub orientation: [f64; 4],
}

impl Pose3 {
    /// The identity pose (origin, no rotation).
    pub const IDENTITY: Pose3 = Pose3 {
        position: [0.0; 3],
        orientation: [0.0, 0.0, 0.0, 1.0],
    };
}

/// The state of the simulation at one instant, logged by [`McapLog::frame`].
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// Sim time, s (the messages' `log_time` and `publish_time`).
    pub t: f64,
    /// World pose of every link, `(link name, pose)`: `foxglove.FrameTransforms` on [`TOPIC_TF`]
    /// with parent [`WORLD_FRAME`] and the link name as child frame.
    pub links: &'a [(&'a str, Pose3)],
    /// Joint names (same length as `joint_angles` and `joint_targets`).
    pub joint_names: &'a [String],
    /// Measured joint angles, rad.
    pub joint_angles: &'a [f64],
    /// Joint angles commanded by the balancer/servo, rad.
    pub joint_targets: &'a [f64],
    /// Torso pose: `foxglove.PoseInFrame` on [`TOPIC_TORSO_POSE`].
    pub torso: Pose3,
    /// Reference ZMP on the ground, world x, y, m.
    pub zmp_reference: [f64; 2],
    /// Measured ZMP on the ground, world x, y, m; `None` when the robot is not on the ground.
    pub zmp_measured: Option<[f64; 2]>,
    /// Support polygon vertices on the ground (world x, y, m), counter-clockwise: a line loop
    /// on [`TOPIC_SUPPORT_POLYGON`].
    pub support_polygon: &'a [[f64; 2]],
}

/// A step event, logged by [`McapLog::step_event`].
#[derive(Debug, Clone, Copy)]
pub struct StepEvent<'a> {
    /// Sim time, s.
    pub t: f64,
    /// Step index; the footprint cubes of a step are replaced by later events of the same index.
    /// A step logs one event as it starts and one as it lands, and one more, between them, each
    /// time it is moved mid-step (stepping to catch a push: the moved `commanded`, no
    /// `achieved`).
    pub index: usize,
    /// Kind of event, e.g. `"liftoff"` or `"touchdown"`.
    pub kind: &'a str,
    /// Swing foot, e.g. `"left"`.
    pub foot: &'a str,
    /// Commanded footprint: world x, y (m) and yaw (rad).
    pub commanded: [f64; 3],
    /// Achieved footprint (world x, y, yaw), once the foot has landed.
    pub achieved: Option<[f64; 3]>,
}

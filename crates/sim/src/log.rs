//! The MCAP log of a simulation run, with Foxglove schemas so the file opens in Foxglove.
//!
//! [`McapLog`] writes one [MCAP](https://mcap.dev) file per run. Every message is JSON
//! (`message_encoding = "json"`) and every channel has a JSON schema
//! (`schema.encoding = "jsonschema"`); the Foxglove types use their Foxglove schema names, so the
//! 3D, Plot and Raw Messages panels recognise them.
//!
//! | Topic | Schema | Written by |
//! |-------|--------|------------|
//! | [`/robot_description`](TOPIC_ROBOT_DESCRIPTION) | `std_msgs/String` `{data}` (the URDF) | [`McapLog::new`], once, at t = 0 |
//! | [`/tf`](TOPIC_TF) | `foxglove.FrameTransforms`: `world` → every link | [`McapLog::frame`] |
//! | [`/joint_states`](TOPIC_JOINT_STATES) | `gaitmix.JointState` `{timestamp, name[], position[], target[]}` | [`McapLog::frame`] |
//! | [`/torso_pose`](TOPIC_TORSO_POSE) | `foxglove.PoseInFrame` (frame `world`) | [`McapLog::frame`] |
//! | [`/zmp`](TOPIC_ZMP) | `gaitmix.Zmp` `{timestamp, reference {x, y}, measured {x, y} \| null}` | [`McapLog::frame`] |
//! | [`/support_polygon`](TOPIC_SUPPORT_POLYGON) | `foxglove.SceneUpdate`: a line loop, plus a sphere per ZMP | [`McapLog::frame`] |
//! | [`/step_events`](TOPIC_STEP_EVENTS) | `gaitmix.StepEvent` `{timestamp, index, kind, foot, commanded, achieved}` | [`McapLog::step_event`] |
//! | [`/footprints`](TOPIC_FOOTPRINTS) | `foxglove.SceneUpdate`: a cube per commanded (blue) and achieved (green) footprint | [`McapLog::step_event`] |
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
//! and footer, which [`McapLog::finish`] writes); [`read_messages_tolerant`] reads such a file.
//! Messages after the last flush are lost unless a chunk filled up (1 MiB uncompressed) and was
//! written on its own. Dropping a [`McapLog`] without [`McapLog::finish`] still finishes the
//! file (the `mcap` writer does so on drop, ignoring errors).

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use mcap::records::{MessageHeader, Metadata};
use mcap::{McapError, WriteOptions, Writer};
use serde::Serialize;
use serde_json::{Value, json};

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
/// The fixed frame: the parent of every link transform and the frame of every pose.
pub const WORLD_FRAME: &str = "world";
/// Name of the MCAP metadata record holding `{"robot": robot_name}`.
pub const METADATA_NAME: &str = "gaitmix.run";
/// Message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "json";
/// Schema encoding of every schema.
pub const SCHEMA_ENCODING: &str = "jsonschema";

/// Every channel of the log as `(topic, schema name)`, in the order the channels are added.
pub const CHANNELS: [(&str, &str); 8] = [
    (TOPIC_ROBOT_DESCRIPTION, "std_msgs/String"),
    (TOPIC_TF, "foxglove.FrameTransforms"),
    (TOPIC_JOINT_STATES, "gaitmix.JointState"),
    (TOPIC_TORSO_POSE, "foxglove.PoseInFrame"),
    (TOPIC_ZMP, "gaitmix.Zmp"),
    (TOPIC_SUPPORT_POLYGON, "foxglove.SceneUpdate"),
    (TOPIC_STEP_EVENTS, "gaitmix.StepEvent"),
    (TOPIC_FOOTPRINTS, "foxglove.SceneUpdate"),
];

/// Default size of a footprint cube (length along the foot, width, height), m.
pub const DEFAULT_FOOTPRINT_SIZE: [f64; 3] = [0.20, 0.10, 0.005];

/// Number of messages [`McapLog::frame`] writes per call.
pub const MESSAGES_PER_FRAME: u64 = 5;
/// Number of messages [`McapLog::step_event`] writes per call.
pub const MESSAGES_PER_STEP_EVENT: u64 = 2;

// Channel indices into `McapLog::channels` / `CHANNELS`.
const CH_ROBOT: usize = 0;
const CH_TF: usize = 1;
const CH_JOINTS: usize = 2;
const CH_TORSO: usize = 3;
const CH_ZMP: usize = 4;
const CH_SUPPORT: usize = 5;
const CH_STEPS: usize = 6;
const CH_FOOTPRINTS: usize = 7;

/// Largest sim time accepted, s (Foxglove's `timestamp.sec` is a `u32`).
const MAX_TIME_S: f64 = u32::MAX as f64;
const NS_PER_S: u64 = 1_000_000_000;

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
    /// The bytes do not start with the MCAP magic.
    #[error("not an MCAP file: bad start magic")]
    NotMcap,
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

/// The footprints of one step seen so far.
#[derive(Debug, Clone)]
struct FootprintState {
    foot: String,
    commanded: [f64; 3],
    achieved: Option<[f64; 3]>,
}

/// An MCAP log of a simulation run (see the [module docs](self) for topics and schemas).
pub struct McapLog<W: Write + Seek> {
    writer: Writer<W>,
    channels: [u16; CHANNELS.len()],
    sequences: [u32; CHANNELS.len()],
    message_count: u64,
    footprints: BTreeMap<usize, FootprintState>,
    footprint_size: [f64; 3],
}

impl McapLog<BufWriter<File>> {
    /// Creates (truncates) the file at `path` and starts a log in it, as [`McapLog::new`].
    pub fn create(
        path: &Path,
        robot_name: &str,
        urdf: &str,
    ) -> Result<McapLog<BufWriter<File>>, LogError> {
        let file = File::create(path)?;
        McapLog::new(BufWriter::new(file), robot_name, urdf)
    }
}

impl<W: Write + Seek> McapLog<W> {
    /// Starts a log in `writer`: writes the header, the `{"robot": robot_name}` metadata record,
    /// every schema and channel, and the URDF on [`TOPIC_ROBOT_DESCRIPTION`] at t = 0, then
    /// flushes, so even a run killed in its first step leaves the robot description.
    pub fn new(writer: W, robot_name: &str, urdf: &str) -> Result<Self, LogError> {
        let options = WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .chunk_size(Some(WriteOptions::DEFAULT_CHUNK_SIZE))
            // Single-threaded compression: no worker threads per log, and the same bytes on
            // every machine.
            .compression_threads(0)
            .profile("");
        let mut writer = options.create(writer)?;

        let mut metadata = BTreeMap::new();
        metadata.insert("robot".to_string(), robot_name.to_string());
        writer.write_metadata(&Metadata {
            name: METADATA_NAME.to_string(),
            metadata,
        })?;

        let mut channels = [0u16; CHANNELS.len()];
        for (i, (topic, schema_name)) in CHANNELS.iter().enumerate() {
            let schema = serde_json::to_vec(&schema_for(schema_name))?;
            let schema_id = writer.add_schema(schema_name, SCHEMA_ENCODING, &schema)?;
            channels[i] =
                writer.add_channel(schema_id, topic, MESSAGE_ENCODING, &BTreeMap::new())?;
        }

        let mut log = McapLog {
            writer,
            channels,
            sequences: [0; CHANNELS.len()],
            message_count: 0,
            footprints: BTreeMap::new(),
            footprint_size: DEFAULT_FOOTPRINT_SIZE,
        };
        log.write_json(CH_ROBOT, 0, &RobotDescriptionMsg { data: urdf })?;
        log.writer.flush()?;
        Ok(log)
    }

    /// Sets the size of the footprint cubes on [`TOPIC_FOOTPRINTS`] (length, width, height, m;
    /// default [`DEFAULT_FOOTPRINT_SIZE`]), for the step events logged from now on.
    pub fn set_footprint_size(&mut self, size: [f64; 3]) {
        self.footprint_size = size;
    }

    /// Logs one frame: [`MESSAGES_PER_FRAME`] messages, on [`TOPIC_TF`],
    /// [`TOPIC_JOINT_STATES`], [`TOPIC_TORSO_POSE`], [`TOPIC_ZMP`] and
    /// [`TOPIC_SUPPORT_POLYGON`], all at `f.t`.
    ///
    /// Fails without writing anything if `f.t` is invalid or the joint slices differ in length.
    /// Non-finite values are written as JSON `null`.
    pub fn frame(&mut self, f: &Frame) -> Result<(), LogError> {
        let ns = time_ns(f.t)?;
        if f.joint_names.len() != f.joint_angles.len()
            || f.joint_names.len() != f.joint_targets.len()
        {
            return Err(LogError::JointLengthMismatch {
                names: f.joint_names.len(),
                angles: f.joint_angles.len(),
                targets: f.joint_targets.len(),
            });
        }
        let timestamp = Time::from_ns(ns);

        let tf = FrameTransformsMsg {
            transforms: f
                .links
                .iter()
                .map(|(name, pose)| FrameTransformMsg {
                    timestamp,
                    parent_frame_id: WORLD_FRAME,
                    child_frame_id: name,
                    translation: Vec3::from(pose.position),
                    rotation: Quat::from(pose.orientation),
                })
                .collect(),
        };
        self.write_json(CH_TF, ns, &tf)?;

        let joints = JointStateMsg {
            timestamp,
            name: f.joint_names,
            position: f.joint_angles,
            target: f.joint_targets,
        };
        self.write_json(CH_JOINTS, ns, &joints)?;

        let torso = PoseInFrameMsg {
            timestamp,
            frame_id: WORLD_FRAME,
            pose: PoseMsg::from(f.torso),
        };
        self.write_json(CH_TORSO, ns, &torso)?;

        let zmp = ZmpMsg {
            timestamp,
            reference: Xy::from(f.zmp_reference),
            measured: f.zmp_measured.map(Xy::from),
        };
        self.write_json(CH_ZMP, ns, &zmp)?;

        let mut lines = Vec::new();
        if f.support_polygon.len() >= 2 {
            lines.push(LinePrimitive {
                kind: LINE_LOOP,
                pose: PoseMsg::from(Pose3::IDENTITY),
                thickness: 0.005,
                scale_invariant: false,
                points: f
                    .support_polygon
                    .iter()
                    .map(|p| Vec3 {
                        x: p[0],
                        y: p[1],
                        z: 0.0,
                    })
                    .collect(),
                color: Color::rgba(1.0, 0.6, 0.0, 1.0),
                colors: &[],
                indices: &[],
            });
        }
        let mut spheres = vec![zmp_sphere(f.zmp_reference, Color::rgba(1.0, 0.0, 0.0, 1.0))];
        if let Some(m) = f.zmp_measured {
            spheres.push(zmp_sphere(m, Color::rgba(1.0, 1.0, 0.0, 1.0)));
        }
        let support = SceneUpdateMsg {
            deletions: &[],
            entities: vec![SceneEntity {
                timestamp,
                frame_id: WORLD_FRAME,
                id: "support_polygon".to_string(),
                lifetime: Duration::ZERO,
                frame_locked: false,
                metadata: Vec::new(),
                arrows: &[],
                cubes: Vec::new(),
                spheres,
                cylinders: &[],
                lines,
                triangles: &[],
                texts: &[],
                models: &[],
            }],
        };
        self.write_json(CH_SUPPORT, ns, &support)
    }

    /// Logs a step event: [`MESSAGES_PER_STEP_EVENT`] messages, the event on
    /// [`TOPIC_STEP_EVENTS`] and a `foxglove.SceneUpdate` on [`TOPIC_FOOTPRINTS`] holding every
    /// footprint so far, one entity `step_<index>` per step with a blue cube for the commanded
    /// and a green cube for the achieved footprint (a later event of the same index replaces the
    /// step's commanded footprint, and its achieved one if given).
    pub fn step_event(&mut self, e: &StepEvent) -> Result<(), LogError> {
        let ns = time_ns(e.t)?;
        let timestamp = Time::from_ns(ns);
        let msg = StepEventMsg {
            timestamp,
            index: e.index,
            kind: e.kind,
            foot: e.foot,
            commanded: Footprint::from(e.commanded),
            achieved: e.achieved.map(Footprint::from),
        };
        self.write_json(CH_STEPS, ns, &msg)?;

        let previous = self.footprints.get(&e.index).and_then(|s| s.achieved);
        self.footprints.insert(
            e.index,
            FootprintState {
                foot: e.foot.to_string(),
                commanded: e.commanded,
                achieved: e.achieved.or(previous),
            },
        );
        let size = self.footprint_size;
        let entities = self
            .footprints
            .iter()
            .map(|(index, s)| {
                let mut cubes = vec![footprint_cube(
                    s.commanded,
                    size,
                    Color::rgba(0.1, 0.3, 1.0, 0.6),
                )];
                if let Some(a) = s.achieved {
                    cubes.push(footprint_cube(a, size, Color::rgba(0.1, 0.8, 0.2, 0.8)));
                }
                SceneEntity {
                    timestamp,
                    frame_id: WORLD_FRAME,
                    id: format!("step_{index}"),
                    lifetime: Duration::ZERO,
                    frame_locked: false,
                    metadata: vec![KeyValue {
                        key: "foot",
                        value: &s.foot,
                    }],
                    arrows: &[],
                    cubes,
                    spheres: Vec::new(),
                    cylinders: &[],
                    lines: Vec::new(),
                    triangles: &[],
                    texts: &[],
                    models: &[],
                }
            })
            .collect();
        let update = SceneUpdateMsg {
            deletions: &[],
            entities,
        };
        let data = serde_json::to_vec(&update)?;
        self.write_raw(CH_FOOTPRINTS, ns, &data)
    }

    /// Ends the current chunk and flushes it to the OS (call once per walking step): a process
    /// killed afterwards leaves every message logged so far readable with
    /// [`read_messages_tolerant`]. This does not `fsync`.
    pub fn flush_step(&mut self) -> Result<(), LogError> {
        self.writer.flush()?;
        Ok(())
    }

    /// Ends the last chunk, writes the summary (schemas, channels, statistics, indexes) and the
    /// footer, flushes, and returns the underlying writer.
    pub fn finish(mut self) -> Result<W, LogError> {
        self.writer.finish()?;
        let mut inner = self.writer.into_inner();
        inner.flush()?;
        Ok(inner)
    }

    /// Number of messages written so far, on all topics (the URDF included).
    pub fn message_count(&self) -> u64 {
        self.message_count
    }

    fn write_json<T: Serialize>(&mut self, ch: usize, ns: u64, msg: &T) -> Result<(), LogError> {
        let data = serde_json::to_vec(msg)?;
        self.write_raw(ch, ns, &data)
    }

    fn write_raw(&mut self, ch: usize, ns: u64, data: &[u8]) -> Result<(), LogError> {
        let header = MessageHeader {
            channel_id: self.channels[ch],
            sequence: self.sequences[ch],
            log_time: ns,
            publish_time: ns,
        };
        self.writer.write_to_known_channel(&header, data)?;
        self.sequences[ch] = self.sequences[ch].wrapping_add(1);
        self.message_count += 1;
        Ok(())
    }
}

/// Reads the messages of an MCAP file, finished or not, as `(topic, log_time, data)` in file
/// order.
///
/// A file whose writer was killed ends without a summary and footer, and often with a
/// half-written chunk or record; reading stops there and returns every message before it. The
/// data end record also ends reading, so the summary of a finished file is not needed. Fails
/// with [`LogError::NotMcap`] if `bytes` do not start with the MCAP magic (an empty file, or one
/// cut inside the magic, reads as no messages), and with [`LogError::Mcap`] on errors other
/// than a truncated tail (e.g. a message on an unknown channel, or a corrupt compressed chunk).
pub fn read_messages_tolerant(bytes: &[u8]) -> Result<Vec<(String, u64, Vec<u8>)>, LogError> {
    if bytes.len() < mcap::MAGIC.len() {
        return if mcap::MAGIC.starts_with(bytes) {
            Ok(Vec::new())
        } else {
            Err(LogError::NotMcap)
        };
    }
    if !bytes.starts_with(mcap::MAGIC) {
        return Err(LogError::NotMcap);
    }
    let stream =
        mcap::MessageStream::new_with_options(bytes, mcap::read::Options::IgnoreEndMagic.into())?;
    let mut out = Vec::new();
    for message in stream {
        match message {
            Ok(m) => out.push((m.channel.topic.clone(), m.log_time, m.data.into_owned())),
            Err(e) if is_truncation(&e) => break,
            Err(e) => return Err(e.into()),
        }
    }
    Ok(out)
}

/// Whether a reader error is what a file cut at an arbitrary byte produces.
fn is_truncation(e: &McapError) -> bool {
    match e {
        McapError::UnexpectedEof
        | McapError::UnexpectedEoc
        | McapError::RecordTooLarge { .. }
        | McapError::ChunkTooLarge(_)
        | McapError::BadChunkLength { .. } => true,
        McapError::Io(io) => io.kind() == std::io::ErrorKind::UnexpectedEof,
        _ => false,
    }
}

/// Sim time in s to ns.
fn time_ns(t: f64) -> Result<u64, LogError> {
    if !t.is_finite() || !(0.0..MAX_TIME_S).contains(&t) {
        return Err(LogError::InvalidTime(t));
    }
    // In range: at most ~4.3e18 < u64::MAX.
    Ok((t * 1e9).round() as u64)
}

fn zmp_sphere(p: [f64; 2], color: Color) -> SpherePrimitive {
    SpherePrimitive {
        pose: PoseMsg::from(Pose3 {
            position: [p[0], p[1], 0.0],
            orientation: [0.0, 0.0, 0.0, 1.0],
        }),
        size: Vec3 {
            x: 0.02,
            y: 0.02,
            z: 0.02,
        },
        color,
    }
}

fn footprint_cube(xy_yaw: [f64; 3], size: [f64; 3], color: Color) -> CubePrimitive {
    let half_yaw = 0.5 * xy_yaw[2];
    CubePrimitive {
        pose: PoseMsg::from(Pose3 {
            position: [xy_yaw[0], xy_yaw[1], 0.5 * size[2]],
            orientation: [0.0, 0.0, half_yaw.sin(), half_yaw.cos()],
        }),
        size: Vec3::from(size),
        color,
    }
}

// ---------------------------------------------------------------------------------------------
// Messages (serialised with serde_json: fields in declaration order, deterministic numbers).

#[derive(Serialize, Clone, Copy)]
struct Time {
    sec: u32,
    nsec: u32,
}

impl Time {
    fn from_ns(ns: u64) -> Self {
        // ns < 2^32 s, checked by `time_ns`.
        Time {
            sec: (ns / NS_PER_S) as u32,
            nsec: (ns % NS_PER_S) as u32,
        }
    }
}

#[derive(Serialize, Clone, Copy)]
struct Duration {
    sec: i32,
    nsec: u32,
}

impl Duration {
    const ZERO: Duration = Duration { sec: 0, nsec: 0 };
}

#[derive(Serialize, Clone, Copy)]
struct Vec3 {
    x: f64,
    y: f64,
    z: f64,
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

#[derive(Serialize, Clone, Copy)]
struct Quat {
    x: f64,
    y: f64,
    z: f64,
    w: f64,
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

#[derive(Serialize, Clone, Copy)]
struct PoseMsg {
    position: Vec3,
    orientation: Quat,
}

impl From<Pose3> for PoseMsg {
    fn from(p: Pose3) -> Self {
        PoseMsg {
            position: Vec3::from(p.position),
            orientation: Quat::from(p.orientation),
        }
    }
}

#[derive(Serialize, Clone, Copy)]
struct Xy {
    x: f64,
    y: f64,
}

impl From<[f64; 2]> for Xy {
    fn from(p: [f64; 2]) -> Self {
        Xy { x: p[0], y: p[1] }
    }
}

#[derive(Serialize, Clone, Copy)]
struct Footprint {
    x: f64,
    y: f64,
    yaw: f64,
}

impl From<[f64; 3]> for Footprint {
    fn from(p: [f64; 3]) -> Self {
        Footprint {
            x: p[0],
            y: p[1],
            yaw: p[2],
        }
    }
}

#[derive(Serialize, Clone, Copy)]
struct Color {
    r: f64,
    g: f64,
    b: f64,
    a: f64,
}

impl Color {
    const fn rgba(r: f64, g: f64, b: f64, a: f64) -> Self {
        Color { r, g, b, a }
    }
}

#[derive(Serialize)]
struct RobotDescriptionMsg<'a> {
    data: &'a str,
}

#[derive(Serialize)]
struct FrameTransformMsg<'a> {
    timestamp: Time,
    parent_frame_id: &'a str,
    child_frame_id: &'a str,
    translation: Vec3,
    rotation: Quat,
}

#[derive(Serialize)]
struct FrameTransformsMsg<'a> {
    transforms: Vec<FrameTransformMsg<'a>>,
}

#[derive(Serialize)]
struct JointStateMsg<'a> {
    timestamp: Time,
    name: &'a [String],
    position: &'a [f64],
    target: &'a [f64],
}

#[derive(Serialize)]
struct PoseInFrameMsg<'a> {
    timestamp: Time,
    frame_id: &'a str,
    pose: PoseMsg,
}

#[derive(Serialize)]
struct ZmpMsg {
    timestamp: Time,
    reference: Xy,
    measured: Option<Xy>,
}

#[derive(Serialize)]
struct StepEventMsg<'a> {
    timestamp: Time,
    index: usize,
    kind: &'a str,
    foot: &'a str,
    commanded: Footprint,
    achieved: Option<Footprint>,
}

/// `foxglove.LineType.LINE_LOOP`.
const LINE_LOOP: u8 = 1;

/// Placeholder element type of the primitive lists gaitmix leaves empty.
type Unused = u8;

#[derive(Serialize)]
struct LinePrimitive {
    #[serde(rename = "type")]
    kind: u8,
    pose: PoseMsg,
    thickness: f64,
    scale_invariant: bool,
    points: Vec<Vec3>,
    color: Color,
    colors: &'static [Color],
    indices: &'static [u32],
}

#[derive(Serialize)]
struct CubePrimitive {
    pose: PoseMsg,
    size: Vec3,
    color: Color,
}

#[derive(Serialize)]
struct SpherePrimitive {
    pose: PoseMsg,
    size: Vec3,
    color: Color,
}

#[derive(Serialize)]
struct KeyValue<'a> {
    key: &'a str,
    value: &'a str,
}

#[derive(Serialize)]
struct SceneEntity<'a> {
    timestamp: Time,
    frame_id: &'a str,
    id: String,
    lifetime: Duration,
    frame_locked: bool,
    metadata: Vec<KeyValue<'a>>,
    arrows: &'static [Unused],
    cubes: Vec<CubePrimitive>,
    spheres: Vec<SpherePrimitive>,
    cylinders: &'static [Unused],
    lines: Vec<LinePrimitive>,
    triangles: &'static [Unused],
    texts: &'static [Unused],
    models: &'static [Unused],
}

#[derive(Serialize)]
struct SceneUpdateMsg<'a> {
    deletions: &'static [Unused],
    entities: Vec<SceneEntity<'a>>,
}

// ---------------------------------------------------------------------------------------------
// JSON schemas (the subset of the Foxglove schemas gaitmix writes, with Foxglove's field names).

fn schema_for(name: &str) -> Value {
    match name {
        "std_msgs/String" => json!({
            "title": "std_msgs/String",
            "description": "The robot description (URDF XML)",
            "type": "object",
            "properties": { "data": { "type": "string", "description": "URDF XML" } },
            "required": ["data"]
        }),
        "foxglove.FrameTransforms" => json!({
            "title": "foxglove.FrameTransforms",
            "description": "An array of FrameTransform messages",
            "type": "object",
            "properties": {
                "transforms": {
                    "type": "array",
                    "items": frame_transform_schema(),
                    "description": "Array of transforms"
                }
            },
            "required": ["transforms"]
        }),
        "gaitmix.JointState" => json!({
            "title": "gaitmix.JointState",
            "description": "Measured and commanded joint angles",
            "type": "object",
            "properties": {
                "timestamp": time_schema("Sim time"),
                "name": string_array_schema("Joint names"),
                "position": number_array_schema("Measured joint angles, rad"),
                "target": number_array_schema("Commanded joint angles, rad")
            },
            "required": ["timestamp", "name", "position", "target"]
        }),
        "foxglove.PoseInFrame" => json!({
            "title": "foxglove.PoseInFrame",
            "description": "A timestamped pose for an object or reference frame in 3D space",
            "type": "object",
            "properties": {
                "timestamp": time_schema("Timestamp of pose"),
                "frame_id": { "type": "string", "description": "Frame of reference for pose position and orientation" },
                "pose": pose_schema("Pose in 3D space")
            },
            "required": ["timestamp", "frame_id", "pose"]
        }),
        "gaitmix.Zmp" => json!({
            "title": "gaitmix.Zmp",
            "description": "Reference and measured zero-moment point on the ground, world frame, m",
            "type": "object",
            "properties": {
                "timestamp": time_schema("Sim time"),
                "reference": xy_schema("Reference ZMP"),
                "measured": {
                    "oneOf": [xy_schema("Measured ZMP"), { "type": "null" }],
                    "description": "Measured ZMP, null when the robot is not on the ground"
                }
            },
            "required": ["timestamp", "reference", "measured"]
        }),
        "foxglove.SceneUpdate" => json!({
            "title": "foxglove.SceneUpdate",
            "description": "An update to the entities displayed in a 3D scene",
            "type": "object",
            "properties": {
                "deletions": {
                    "type": "array",
                    "items": scene_entity_deletion_schema(),
                    "description": "Scene entities to delete"
                },
                "entities": {
                    "type": "array",
                    "items": scene_entity_schema(),
                    "description": "Scene entities to add or replace"
                }
            },
            "required": ["deletions", "entities"]
        }),
        "gaitmix.StepEvent" => json!({
            "title": "gaitmix.StepEvent",
            "description": "A step event with its commanded and achieved footprints",
            "type": "object",
            "properties": {
                "timestamp": time_schema("Sim time"),
                "index": { "type": "integer", "minimum": 0, "description": "Step index" },
                "kind": { "type": "string", "description": "Kind of event" },
                "foot": { "type": "string", "description": "Swing foot" },
                "commanded": footprint_schema("Commanded footprint"),
                "achieved": {
                    "oneOf": [footprint_schema("Achieved footprint"), { "type": "null" }],
                    "description": "Achieved footprint, null until the foot has landed"
                }
            },
            "required": ["timestamp", "index", "kind", "foot", "commanded", "achieved"]
        }),
        _ => json!({ "type": "object" }),
    }
}

fn time_schema(description: &str) -> Value {
    json!({
        "type": "object",
        "title": "time",
        "properties": {
            "sec": { "type": "integer", "minimum": 0 },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 }
        },
        "description": description
    })
}

fn duration_schema(description: &str) -> Value {
    json!({
        "type": "object",
        "title": "duration",
        "properties": {
            "sec": { "type": "integer" },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 }
        },
        "description": description
    })
}

fn number_schema(description: &str) -> Value {
    json!({ "type": "number", "description": description })
}

fn number_array_schema(description: &str) -> Value {
    json!({ "type": "array", "items": { "type": "number" }, "description": description })
}

fn string_array_schema(description: &str) -> Value {
    json!({ "type": "array", "items": { "type": "string" }, "description": description })
}

fn xyz_schema(title: &str, description: &str) -> Value {
    json!({
        "title": title,
        "description": description,
        "type": "object",
        "properties": {
            "x": number_schema("x coordinate"),
            "y": number_schema("y coordinate"),
            "z": number_schema("z coordinate")
        },
        "required": ["x", "y", "z"]
    })
}

fn vector3_schema(description: &str) -> Value {
    xyz_schema("foxglove.Vector3", description)
}

fn quaternion_schema(description: &str) -> Value {
    json!({
        "title": "foxglove.Quaternion",
        "description": description,
        "type": "object",
        "properties": {
            "x": number_schema("x value"),
            "y": number_schema("y value"),
            "z": number_schema("z value"),
            "w": number_schema("w value")
        },
        "required": ["x", "y", "z", "w"]
    })
}

fn pose_schema(description: &str) -> Value {
    json!({
        "title": "foxglove.Pose",
        "description": description,
        "type": "object",
        "properties": {
            "position": vector3_schema("Point denoting position in 3D space"),
            "orientation": quaternion_schema("Quaternion denoting orientation in 3D space")
        },
        "required": ["position", "orientation"]
    })
}

fn color_schema(description: &str) -> Value {
    json!({
        "title": "foxglove.Color",
        "description": description,
        "type": "object",
        "properties": {
            "r": number_schema("Red value between 0 and 1"),
            "g": number_schema("Green value between 0 and 1"),
            "b": number_schema("Blue value between 0 and 1"),
            "a": number_schema("Alpha value between 0 and 1")
        },
        "required": ["r", "g", "b", "a"]
    })
}

fn xy_schema(description: &str) -> Value {
    json!({
        "type": "object",
        "description": description,
        "properties": {
            "x": number_schema("World x, m"),
            "y": number_schema("World y, m")
        },
        "required": ["x", "y"]
    })
}

fn footprint_schema(description: &str) -> Value {
    json!({
        "type": "object",
        "description": description,
        "properties": {
            "x": number_schema("World x, m"),
            "y": number_schema("World y, m"),
            "yaw": number_schema("Yaw about world z, rad")
        },
        "required": ["x", "y", "yaw"]
    })
}

fn frame_transform_schema() -> Value {
    json!({
        "title": "foxglove.FrameTransform",
        "description": "A transform between two reference frames in 3D space",
        "type": "object",
        "properties": {
            "timestamp": time_schema("Timestamp of transform"),
            "parent_frame_id": { "type": "string", "description": "Name of the parent frame" },
            "child_frame_id": { "type": "string", "description": "Name of the child frame" },
            "translation": vector3_schema("Translation component of the transform"),
            "rotation": quaternion_schema("Rotation component of the transform")
        },
        "required": ["timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation"]
    })
}

fn scene_entity_deletion_schema() -> Value {
    json!({
        "title": "foxglove.SceneEntityDeletion",
        "description": "Command to remove previously published entities",
        "type": "object",
        "properties": {
            "timestamp": time_schema("Timestamp of the deletion"),
            "type": {
                "title": "foxglove.SceneEntityDeletionType",
                "description": "Type of deletion action to perform",
                "oneOf": [
                    { "title": "MATCHING_ID", "const": 0, "description": "Delete the existing entity on the same topic that has the provided `id`" },
                    { "title": "ALL", "const": 1, "description": "Delete all existing entities on the same topic" }
                ]
            },
            "id": { "type": "string", "description": "Identifier which must match if `type` is `MATCHING_ID`" }
        },
        "required": ["timestamp", "type", "id"]
    })
}

fn unused_primitives_schema(description: &str) -> Value {
    json!({ "type": "array", "items": { "type": "object" }, "description": description })
}

fn scene_entity_schema() -> Value {
    let cube = json!({
        "title": "foxglove.CubePrimitive",
        "description": "A primitive representing a cube or rectangular prism",
        "type": "object",
        "properties": {
            "pose": pose_schema("Position of the center of the cube and orientation of the cube"),
            "size": vector3_schema("Size of the cube along each axis"),
            "color": color_schema("Color of the cube")
        },
        "required": ["pose", "size", "color"]
    });
    let sphere = json!({
        "title": "foxglove.SpherePrimitive",
        "description": "A primitive representing a sphere or ellipsoid",
        "type": "object",
        "properties": {
            "pose": pose_schema("Position of the center of the sphere and orientation of the sphere"),
            "size": vector3_schema("Size (diameter) of the sphere along each axis"),
            "color": color_schema("Color of the sphere")
        },
        "required": ["pose", "size", "color"]
    });
    let line = json!({
        "title": "foxglove.LinePrimitive",
        "description": "A primitive representing a series of points connected by lines",
        "type": "object",
        "properties": {
            "type": {
                "title": "foxglove.LineType",
                "description": "Drawing primitive to use for lines",
                "oneOf": [
                    { "title": "LINE_STRIP", "const": 0, "description": "Connected line segments: 0-1, 1-2, ..., (n-1)-n" },
                    { "title": "LINE_LOOP", "const": 1, "description": "Closed polygon: 0-1, 1-2, ..., (n-1)-n, n-0" },
                    { "title": "LINE_LIST", "const": 2, "description": "Individual line segments: 0-1, 2-3, 4-5, ..." }
                ]
            },
            "pose": pose_schema("Origin of lines relative to reference frame"),
            "thickness": number_schema("Line thickness"),
            "scale_invariant": { "type": "boolean", "description": "Whether `thickness` is in screen pixels (true) or world units (false)" },
            "points": {
                "type": "array",
                "items": xyz_schema("foxglove.Point3", "A point representing a position in 3D space"),
                "description": "Points along the line"
            },
            "color": color_schema("Solid color to use for the whole line. Ignored if `colors` is non-empty."),
            "colors": {
                "type": "array",
                "items": color_schema("A color in RGBA format"),
                "description": "Per-point colors (if non-empty, must have the same length as `points`)."
            },
            "indices": {
                "type": "array",
                "items": { "type": "integer", "minimum": 0 },
                "description": "Indices into the `points` and `colors` attribute arrays"
            }
        },
        "required": ["type", "pose", "thickness", "scale_invariant", "points", "color", "colors", "indices"]
    });
    json!({
        "title": "foxglove.SceneEntity",
        "description": "A visual element in a 3D scene",
        "type": "object",
        "properties": {
            "timestamp": time_schema("Timestamp of the entity"),
            "frame_id": { "type": "string", "description": "Frame of reference" },
            "id": { "type": "string", "description": "Identifier for the entity. A entity will replace any prior entity on the same topic with the same `id`." },
            "lifetime": duration_schema("Length of time (relative to `timestamp`) after which the entity should be automatically removed. Zero value indicates the entity should remain visible until it is replaced or deleted."),
            "frame_locked": { "type": "boolean", "description": "Whether the entity should keep its location in the fixed frame (false) or follow the frame specified in `frame_id` as it moves relative to the fixed frame (true)" },
            "metadata": {
                "type": "array",
                "items": {
                    "title": "foxglove.KeyValuePair",
                    "description": "A key with its associated value",
                    "type": "object",
                    "properties": {
                        "key": { "type": "string", "description": "Key" },
                        "value": { "type": "string", "description": "Value" }
                    },
                    "required": ["key", "value"]
                },
                "description": "Additional user-provided metadata associated with the entity. Keys must be unique."
            },
            "arrows": unused_primitives_schema("Arrow primitives (foxglove.ArrowPrimitive; unused by gaitmix)"),
            "cubes": { "type": "array", "items": cube, "description": "Cube primitives" },
            "spheres": { "type": "array", "items": sphere, "description": "Sphere primitives" },
            "cylinders": unused_primitives_schema("Cylinder primitives (foxglove.CylinderPrimitive; unused by gaitmix)"),
            "lines": { "type": "array", "items": line, "description": "Line primitives" },
            "triangles": unused_primitives_schema("Triangle list primitives (foxglove.TriangleListPrimitive; unused by gaitmix)"),
            "texts": unused_primitives_schema("Text primitives (foxglove.TextPrimitive; unused by gaitmix)"),
            "models": unused_primitives_schema("Model primitives (foxglove.ModelPrimitive; unused by gaitmix)")
        },
        "required": [
            "timestamp", "frame_id", "id", "lifetime", "frame_locked", "metadata", "arrows",
            "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"
        ]
    })
}

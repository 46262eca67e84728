//! [`McapLog`]: writes one MCAP file per run (see the [module docs](crate::log)).

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use gaitmix_core::load::LoadedRobot;
use mcap::records::{MessageHeader, Metadata};
use mcap::{WriteOptions, Writer};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use serde::Serialize;

use super::messages::*;
use super::schema::schema_for;
use super::*;

/// The footprints of one step seen so far.
#[derive(Debug, Clone)]
struct FootprintState {
    foot: String,
    commanded: [f64; 3],
    achieved: Option<[f64; 3]>,
}

/// Where the messages of a log go besides its file: the live view. Each call is one message as
/// the log writes it (channel index into [`CHANNELS`], log time in ns, JSON bytes).
pub trait Tee: Send {
    /// One message on channel `channel` (an index into [`CHANNELS`]) at `log_time_ns`.
    fn message(&mut self, channel: usize, log_time_ns: u64, data: &[u8]);
}

/// An MCAP log of a simulation run (see the [module docs](crate::log) for topics and schemas).
pub struct McapLog<W: Write + Seek> {
    /// The MCAP file; `None` for a log that only feeds its tee.
    writer: Option<Writer<W>>,
    tee: Option<Box<dyn Tee>>,
    channels: [u16; CHANNELS.len()],
    sequences: [u32; CHANNELS.len()],
    message_count: u64,
    footprints: BTreeMap<usize, FootprintState>,
    footprint_size: [f64; 3],
    /// Each link's parent index (the URDF tree), empty for `world` → every link.
    parents: Vec<Option<usize>>,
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

    /// The log of a run of `robot`: in a file created at `path` if given, through `tee` if given
    /// (either may be absent), with [`TOPIC_TF`] as the robot's link tree
    /// ([`McapLog::set_link_tree`]).
    pub fn for_robot(
        path: Option<&Path>,
        robot: &LoadedRobot,
        tee: Option<Box<dyn Tee>>,
    ) -> Result<McapLog<BufWriter<File>>, LogError> {
        let file = match path {
            Some(p) => Some(BufWriter::new(File::create(p)?)),
            None => None,
        };
        let m = &robot.model;
        let mut log = McapLog::with_tee(file, m.name.as_str(), &robot.urdf_text, tee)?;
        let parents: Vec<Option<usize>> = m.links().map(|l| l.parent).collect();
        log.set_link_tree(&parents);
        Ok(log)
    }
}

impl<W: Write + Seek> McapLog<W> {
    /// Starts a log in `writer`: writes the header, the `{"robot": robot_name}` metadata record,
    /// every schema and channel, and the URDF on [`TOPIC_ROBOT_DESCRIPTION`] at t = 0, then
    /// flushes, so even a run killed in its first step leaves the robot description.
    pub fn new(writer: W, robot_name: &str, urdf: &str) -> Result<Self, LogError> {
        McapLog::with_tee(Some(writer), robot_name, urdf, None)
    }

    /// [`McapLog::new`] with every message also given to `tee`, or to `tee` only when `writer`
    /// is `None`.
    pub fn with_tee(
        writer: Option<W>,
        robot_name: &str,
        urdf: &str,
        tee: Option<Box<dyn Tee>>,
    ) -> Result<Self, LogError> {
        let mut channels = [0u16; CHANNELS.len()];
        let writer = match writer {
            Some(w) => {
                let mut writer = write_options().create(w)?;
                let mut metadata = BTreeMap::new();
                metadata.insert("robot".to_string(), robot_name.to_string());
                writer.write_metadata(&Metadata {
                    name: METADATA_NAME.to_string(),
                    metadata,
                })?;
                for (i, (topic, schema_name)) in CHANNELS.iter().enumerate() {
                    let schema = serde_json::to_vec(&schema_for(schema_name))?;
                    let schema_id = writer.add_schema(schema_name, SCHEMA_ENCODING, &schema)?;
                    channels[i] =
                        writer.add_channel(schema_id, topic, MESSAGE_ENCODING, &BTreeMap::new())?;
                }
                Some(writer)
            }
            None => None,
        };

        let mut log = McapLog {
            writer,
            tee,
            channels,
            sequences: [0; CHANNELS.len()],
            message_count: 0,
            footprints: BTreeMap::new(),
            footprint_size: DEFAULT_FOOTPRINT_SIZE,
            parents: Vec::new(),
        };
        log.write_json(CH_ROBOT, 0, &RobotDescriptionMsg { data: urdf })?;
        log.flush_step()?;
        Ok(log)
    }

    /// Writes [`TOPIC_TF`] as the link tree `parents` (each link's parent index in the frames'
    /// `links` order, `None` for the root): `world` → root and parent → child, the poses a
    /// URDF viewer expects (Foxglove's 3D panel poses the URDF from them). Without it (or when a
    /// frame has another number of links) every link is written in `world`.
    pub fn set_link_tree(&mut self, parents: &[Option<usize>]) {
        self.parents = parents.to_vec();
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

        let tree = self.parents.len() == f.links.len();
        let tf = FrameTransformsMsg {
            transforms: f
                .links
                .iter()
                .enumerate()
                .map(|(i, (name, pose))| {
                    let (parent, local) = match self.parents.get(i).copied().flatten() {
                        Some(p) if tree && p < f.links.len() => {
                            (f.links[p].0, relative(&f.links[p].1, pose))
                        }
                        _ => (WORLD_FRAME, *pose),
                    };
                    FrameTransformMsg {
                        timestamp,
                        parent_frame_id: parent,
                        child_frame_id: name,
                        translation: Vec3::from(local.position),
                        rotation: Quat::from(local.orientation),
                    }
                })
                .collect(),
        };
        self.write_json(CH_TF, ns, &tf)?;

        let joints = GaitmixJointStateMsg {
            timestamp,
            name: f.joint_names,
            position: f.joint_angles,
            target: f.joint_targets,
        };
        self.write_json(CH_JOINTS, ns, &joints)?;

        let torso = PoseInFrameMsg {
            timestamp,
            frame_id: Cow::Borrowed(WORLD_FRAME),
            pose: PoseMsg::from(f.torso),
        };
        self.write_json(CH_TORSO, ns, &torso)?;

        let zmp = ZmpMsg {
            timestamp,
            reference: Xy::from(f.zmp_reference),
            measured: f.zmp_measured.map(Xy::from),
        };
        self.write_json(CH_ZMP, ns, &zmp)?;
        let joints = JointStatesMsg {
            timestamp,
            joints: f
                .joint_names
                .iter()
                .zip(f.joint_angles)
                .map(|(name, &position)| JointStateMsg {
                    name: Cow::Borrowed(name.as_str()),
                    position,
                })
                .collect(),
        };
        self.write_json(CH_JOINTS_STD, ns, &joints)?;
        self.write_json(
            CH_ZMP_REFERENCE,
            ns,
            &ground_point(timestamp, f.zmp_reference),
        )?;
        if let Some(m) = f.zmp_measured {
            self.write_json(CH_ZMP_MEASURED, ns, &ground_point(timestamp, m))?;
        }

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

    /// A footprint the generator refused, on `/step_events` (no footprint cube: nothing was
    /// walked): `footprint` as the message's `refused.footprint`, the swing foot and the world
    /// pose it would have landed on, and the reason.
    pub fn refused_event(
        &mut self,
        t: f64,
        footprint: usize,
        foot: &str,
        commanded: [f64; 3],
        reason: &str,
    ) -> Result<(), LogError> {
        let ns = time_ns(t)?;
        let msg = StepEventMsg {
            timestamp: Time::from_ns(ns),
            index: 0,
            kind: Cow::Borrowed("refused"),
            foot: Cow::Borrowed(foot),
            commanded: XyYaw::from(commanded),
            achieved: None,
            refused: Some(RefusedMsg {
                footprint,
                reason: Cow::Borrowed(reason),
            }),
        };
        self.write_json(CH_STEPS, ns, &msg)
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
            kind: Cow::Borrowed(e.kind),
            foot: Cow::Borrowed(e.foot),
            commanded: XyYaw::from(e.commanded),
            achieved: e.achieved.map(XyYaw::from),
            refused: None,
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
    /// [`super::read_messages_tolerant`]. This does not `fsync`.
    pub fn flush_step(&mut self) -> Result<(), LogError> {
        if let Some(w) = self.writer.as_mut() {
            w.flush()?;
        }
        Ok(())
    }

    /// Ends the last chunk, writes the summary (schemas, channels, statistics, indexes) and the
    /// footer, flushes, and returns the underlying writer. A log without a file has none to
    /// return ([`LogError::NoFile`]): end it with [`McapLog::close`].
    pub fn finish(self) -> Result<W, LogError> {
        let Some(mut writer) = self.writer else {
            return Err(LogError::NoFile);
        };
        writer.finish()?;
        let mut inner = writer.into_inner();
        inner.flush()?;
        Ok(inner)
    }

    /// Ends the log: [`McapLog::finish`] for a log with a file, nothing more for one without.
    pub fn close(self) -> Result<(), LogError> {
        if self.writer.is_some() {
            self.finish()?;
        }
        Ok(())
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
        if let Some(w) = self.writer.as_mut() {
            let header = MessageHeader {
                channel_id: self.channels[ch],
                sequence: self.sequences[ch],
                log_time: ns,
                publish_time: ns,
            };
            w.write_to_known_channel(&header, data)?;
        }
        if let Some(tee) = self.tee.as_mut() {
            tee.message(ch, ns, data);
        }
        self.sequences[ch] = self.sequences[ch].wrapping_add(1);
        self.message_count += 1;
        Ok(())
    }
}

/// The options of every log this crate writes (a run's, and a recovered copy's).
pub(crate) fn write_options() -> WriteOptions {
    WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .chunk_size(Some(WriteOptions::DEFAULT_CHUNK_SIZE))
        // Single-threaded compression: no worker threads per log, and the same bytes on every
        // machine.
        .compression_threads(0)
        .profile("")
}

/// Sim time in s to ns.
fn time_ns(t: f64) -> Result<u64, LogError> {
    if !t.is_finite() || !(0.0..MAX_TIME_S).contains(&t) {
        return Err(LogError::InvalidTime(t));
    }
    // In range: at most ~4.3e18 < u64::MAX.
    Ok((t * 1e9).round() as u64)
}

/// The pose `child` (world) in the frame of `parent` (world): `parent⁻¹ · child`.
fn relative(parent: &Pose3, child: &Pose3) -> Pose3 {
    let iso = |p: &Pose3| {
        let [x, y, z] = p.position;
        let [qx, qy, qz, qw] = p.orientation;
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::new_unchecked(Quaternion::new(qw, qx, qy, qz)),
        )
    };
    let r = iso(parent).inverse() * iso(child);
    let q = r.rotation.coords;
    Pose3 {
        position: [r.translation.x, r.translation.y, r.translation.z],
        orientation: [q.x, q.y, q.z, q.w],
    }
}

/// A point on the ground (z = 0) in [`WORLD_FRAME`].
fn ground_point(timestamp: Time, p: [f64; 2]) -> Point3InFrameMsg<'static> {
    Point3InFrameMsg {
        timestamp,
        frame_id: Cow::Borrowed(WORLD_FRAME),
        point: Vec3 {
            x: p[0],
            y: p[1],
            z: 0.0,
        },
    }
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

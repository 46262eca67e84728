//! Tests of the MCAP log: topics, schemas and message counts read back with the `mcap` crate,
//! identical messages from identical runs, and the file of a killed run readable up to its last
//! flushed step.

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader, Cursor, Seek, Write};
use std::path::PathBuf;
use std::process::{Command, Stdio};

use gaitmix_sim::log::{
    CHANNELS, Frame, MESSAGES_PER_FRAME, MESSAGES_PER_STEP_EVENT, METADATA_NAME, McapLog, Pose3,
    StepEvent, TOPIC_FOOTPRINTS, TOPIC_JOINT_STATES, TOPIC_JOINTS, TOPIC_ROBOT_DESCRIPTION,
    TOPIC_STEP_EVENTS, TOPIC_SUPPORT_POLYGON, TOPIC_TF, TOPIC_TORSO_POSE, TOPIC_ZMP,
    TOPIC_ZMP_MEASURED, TOPIC_ZMP_REFERENCE, read_messages_tolerant,
};
use serde_json::Value;

const ROBOT: &str = "h6-test";
const URDF: &str = r#"<?xml version="1.0"?>
<robot name="h6-test">
  <link name="torso"/><link name="left_thigh"/><link name="left_foot"/>
  <link name="right_thigh"/><link name="right_foot"/>
</robot>
"#;
const LINKS: [&str; 5] = [
    "torso",
    "left_thigh",
    "left_foot",
    "right_thigh",
    "right_foot",
];
const FRAMES_PER_STEP: usize = 500;
const DT: f64 = 0.002;
/// Frames at the start of each step logged as airborne (no measured ZMP, empty polygon).
const AIRBORNE_FRAMES: usize = 10;

/// (topic, log_time, data) of every message, in file order.
type Messages = Vec<(String, u64, Vec<u8>)>;

fn joint_names() -> Vec<String> {
    (0..12).map(|i| format!("joint_{i}")).collect()
}

/// Made-up but smooth poses of every link at time `t`.
fn link_poses(t: f64) -> Vec<(&'static str, Pose3)> {
    LINKS
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let k = i as f64;
            let yaw = 0.1 * (t + k).sin();
            (
                *name,
                Pose3 {
                    position: [
                        0.3 * t + 0.01 * k,
                        0.1 * (k - 2.0),
                        0.8 - 0.15 * k + 0.01 * (3.0 * t).sin(),
                    ],
                    orientation: [0.0, 0.0, (0.5 * yaw).sin(), (0.5 * yaw).cos()],
                },
            )
        })
        .collect()
}

/// Logs step `step` of a synthetic walk: a liftoff event, `FRAMES_PER_STEP` frames, a touchdown
/// event, then `flush_step` if `flush`.
fn write_step<W: Write + Seek>(log: &mut McapLog<W>, step: usize, flush: bool) {
    let names = joint_names();
    let foot = if step.is_multiple_of(2) {
        "left"
    } else {
        "right"
    };
    let commanded = [
        0.15 * (step + 1) as f64,
        if step.is_multiple_of(2) { 0.1 } else { -0.1 },
        0.02 * step as f64,
    ];
    let t0 = (step * FRAMES_PER_STEP) as f64 * DT;
    log.step_event(&StepEvent {
        t: t0,
        index: step,
        kind: "liftoff",
        foot,
        commanded,
        achieved: None,
    })
    .expect("liftoff event");
    for i in 0..FRAMES_PER_STEP {
        let t = (step * FRAMES_PER_STEP + i) as f64 * DT;
        let links = link_poses(t);
        let angles: Vec<f64> = (0..names.len())
            .map(|j| 0.2 * (t + j as f64).sin())
            .collect();
        let targets: Vec<f64> = (0..names.len())
            .map(|j| 0.2 * (t + 0.01 + j as f64).sin())
            .collect();
        let airborne = i < AIRBORNE_FRAMES;
        let cx = 0.3 * t;
        let polygon = [
            [cx - 0.1, -0.15],
            [cx + 0.1, -0.15],
            [cx + 0.1, 0.15],
            [cx - 0.1, 0.15],
        ];
        log.frame(&Frame {
            t,
            links: &links,
            joint_names: &names,
            joint_angles: &angles,
            joint_targets: &targets,
            torso: links[0].1,
            zmp_reference: [cx, 0.05 * (5.0 * t).sin()],
            zmp_measured: if airborne {
                None
            } else {
                Some([cx + 0.003, 0.05 * (5.0 * t).sin() - 0.002])
            },
            support_polygon: if airborne { &[] } else { &polygon },
        })
        .expect("frame");
    }
    let t1 = ((step + 1) * FRAMES_PER_STEP) as f64 * DT - DT;
    let achieved = [
        commanded[0] + 0.004,
        commanded[1] - 0.002,
        commanded[2] + 0.001,
    ];
    log.step_event(&StepEvent {
        t: t1,
        index: step,
        kind: "touchdown",
        foot,
        commanded,
        achieved: Some(achieved),
    })
    .expect("touchdown event");
    if flush {
        log.flush_step().expect("flush_step");
    }
}

/// A finished synthetic run of `steps` steps, in memory.
fn run_in_memory(steps: usize) -> Vec<u8> {
    let mut log = McapLog::new(Cursor::new(Vec::new()), ROBOT, URDF).expect("new log");
    for step in 0..steps {
        write_step(&mut log, step, true);
    }
    log.finish().expect("finish").into_inner()
}

/// Reads a finished file strictly (end magic and all).
fn read_strict(bytes: &[u8]) -> Messages {
    mcap::MessageStream::new(bytes)
        .expect("message stream")
        .map(|m| {
            let m = m.expect("message");
            (m.channel.topic.clone(), m.log_time, m.data.into_owned())
        })
        .collect()
}

fn tmp_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name)
}

fn expected_counts(steps: u64) -> BTreeMap<&'static str, u64> {
    let frames = steps * FRAMES_PER_STEP as u64;
    let events = steps * 2;
    BTreeMap::from([
        (TOPIC_ROBOT_DESCRIPTION, 1),
        (TOPIC_TF, frames),
        (TOPIC_JOINT_STATES, frames),
        (TOPIC_TORSO_POSE, frames),
        (TOPIC_ZMP, frames),
        (TOPIC_SUPPORT_POLYGON, frames),
        (TOPIC_STEP_EVENTS, events),
        (TOPIC_FOOTPRINTS, events),
        (TOPIC_JOINTS, frames),
        (TOPIC_ZMP_REFERENCE, frames),
        // No measured ZMP while airborne.
        (TOPIC_ZMP_MEASURED, frames - steps * AIRBORNE_FRAMES as u64),
    ])
}

#[test]
fn synthetic_log_reads_back_with_topics_schemas_and_counts() {
    let path = tmp_path("log_synthetic.mcap");
    let mut log = McapLog::create(&path, ROBOT, URDF).expect("create");
    for step in 0..3 {
        write_step(&mut log, step, true);
    }
    let total = log.message_count();
    assert_eq!(
        total,
        1 + 3 * FRAMES_PER_STEP as u64 * MESSAGES_PER_FRAME - 3 * AIRBORNE_FRAMES as u64
            + 3 * 2 * MESSAGES_PER_STEP_EVENT
    );
    log.finish().expect("finish");
    let bytes = std::fs::read(&path).expect("read file");

    // Messages, channels and schemas, read with the strict reader.
    let mut counts: BTreeMap<String, u64> = BTreeMap::new();
    let mut schemas: BTreeMap<String, (String, String, String)> = BTreeMap::new();
    let mut last_time: BTreeMap<String, u64> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).expect("stream") {
        let m = m.expect("message");
        let topic = m.channel.topic.clone();
        *counts.entry(topic.clone()).or_default() += 1;
        let schema = m
            .channel
            .schema
            .as_ref()
            .expect("every channel has a schema");
        schemas.insert(
            topic.clone(),
            (
                schema.name.clone(),
                schema.encoding.clone(),
                m.channel.message_encoding.clone(),
            ),
        );
        // Each message is valid JSON; per topic, times never go backwards.
        let _: Value = serde_json::from_slice(&m.data).expect("message is JSON");
        let t = last_time.entry(topic).or_insert(0);
        assert!(m.log_time >= *t && m.publish_time == m.log_time);
        *t = m.log_time;
    }
    let expected: BTreeMap<String, u64> = expected_counts(3)
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
    assert_eq!(counts, expected);
    assert_eq!(counts.values().sum::<u64>(), total);
    for (topic, schema_name) in CHANNELS {
        let (name, encoding, message_encoding) = &schemas[topic];
        assert_eq!(name, schema_name, "{topic}");
        assert_eq!(encoding, "jsonschema", "{topic}");
        assert_eq!(message_encoding, "json", "{topic}");
    }

    // The summary agrees, and the schemas are JSON schemas titled with their names.
    let summary = mcap::Summary::read(&bytes)
        .expect("summary")
        .expect("has a summary");
    let stats = summary.stats.as_ref().expect("statistics");
    assert_eq!(stats.message_count, total);
    assert_eq!(stats.channel_count as usize, CHANNELS.len());
    assert_eq!(stats.message_start_time, 0);
    assert_eq!(
        stats.message_end_time,
        ((3 * FRAMES_PER_STEP - 1) as f64 * DT * 1e9).round() as u64
    );
    assert!(
        stats.chunk_count >= 3,
        "one chunk per flushed step at least"
    );
    for channel in summary.channels.values() {
        assert_eq!(
            stats.channel_message_counts[&channel.id],
            expected[&channel.topic]
        );
        let schema = channel.schema.as_ref().expect("schema");
        let json: Value = serde_json::from_slice(&schema.data).expect("schema is JSON");
        assert_eq!(json["title"], schema.name.as_str());
        assert_eq!(json["type"], "object");
    }
    let metadata = summary
        .metadata_indexes
        .iter()
        .find(|m| m.name == METADATA_NAME)
        .expect("run metadata");
    assert_eq!(
        mcap::read::metadata(&bytes, metadata)
            .expect("metadata")
            .metadata["robot"],
        ROBOT
    );

    // Spot checks of the message contents.
    let messages = read_strict(&bytes);
    let first = |topic: &str| -> Value {
        let (_, _, data) = messages
            .iter()
            .find(|(t, _, _)| t == topic)
            .expect("topic present");
        serde_json::from_slice(data).expect("JSON")
    };
    assert_eq!(first(TOPIC_ROBOT_DESCRIPTION)["data"], URDF);
    let tf = first(TOPIC_TF);
    assert_eq!(
        tf["transforms"].as_array().expect("transforms").len(),
        LINKS.len()
    );
    assert_eq!(tf["transforms"][2]["parent_frame_id"], "world");
    assert_eq!(tf["transforms"][2]["child_frame_id"], "left_foot");
    // (serde_json's default float parser may be 1 ulp off; the writer's output is exact.)
    let w = tf["transforms"][2]["rotation"]["w"].as_f64().expect("w");
    assert!((w - link_poses(0.0)[2].1.orientation[3]).abs() < 1e-15);
    assert_eq!(first(TOPIC_TORSO_POSE)["frame_id"], "world");
    assert_eq!(
        first(TOPIC_JOINT_STATES)["name"]
            .as_array()
            .expect("names")
            .len(),
        12
    );
    assert!(
        first(TOPIC_ZMP)["measured"].is_null(),
        "airborne first frame"
    );
    assert_eq!(
        first(TOPIC_SUPPORT_POLYGON)["entities"][0]["lines"]
            .as_array()
            .expect("lines")
            .len(),
        0
    );
    let (_, t, data) = messages
        .iter()
        .filter(|(topic, _, _)| topic == TOPIC_ZMP)
        .nth(AIRBORNE_FRAMES)
        .expect("grounded frame");
    assert_eq!(*t, ((AIRBORNE_FRAMES as f64 * DT) * 1e9).round() as u64);
    let zmp: Value = serde_json::from_slice(data).expect("JSON");
    assert!(zmp["measured"]["x"].is_f64() && zmp["reference"]["y"].is_f64());
    let (_, _, data) = messages
        .iter()
        .filter(|(topic, _, _)| topic == TOPIC_SUPPORT_POLYGON)
        .nth(AIRBORNE_FRAMES)
        .expect("grounded frame");
    let support: Value = serde_json::from_slice(data).expect("JSON");
    assert_eq!(support["entities"][0]["lines"][0]["type"], 1, "LINE_LOOP");
    assert_eq!(
        support["entities"][0]["lines"][0]["points"]
            .as_array()
            .expect("points")
            .len(),
        4
    );
    let (_, _, data) = messages
        .iter()
        .rfind(|(topic, _, _)| topic == TOPIC_FOOTPRINTS)
        .expect("footprints");
    let footprints: Value = serde_json::from_slice(data).expect("JSON");
    let entities = footprints["entities"].as_array().expect("entities");
    assert_eq!(entities.len(), 3, "one entity per step so far");
    assert_eq!(entities[1]["id"], "step_1");
    assert_eq!(
        entities[1]["cubes"].as_array().expect("cubes").len(),
        2,
        "commanded and achieved"
    );
    let (_, _, data) = messages
        .iter()
        .rfind(|(topic, _, _)| topic == TOPIC_STEP_EVENTS)
        .expect("events");
    let event: Value = serde_json::from_slice(data).expect("JSON");
    assert_eq!(event["kind"], "touchdown");
    assert_eq!(event["index"], 2);

    // The tolerant reader reads a finished file completely.
    assert_eq!(
        read_messages_tolerant(&bytes).expect("tolerant read"),
        messages
    );
}

#[test]
fn identical_runs_write_identical_messages() {
    let a = run_in_memory(2);
    let b = run_in_memory(2);
    let (ma, mb) = (read_strict(&a), read_strict(&b));
    assert_eq!(ma.len() as u64, expected_counts(2).values().sum::<u64>());
    assert_eq!(ma, mb, "same messages (topic, log_time, data)");
    assert_eq!(a, b, "same bytes");
}

/// Checks that the messages recovered from the file of a run killed in step 2 (0-based) are
/// the first messages of a finished 3-step run, and at least the `flushed` ones. (More may be
/// recovered: a chunk that reaches the target chunk size is written out without a flush.)
fn assert_recovered(bytes: &[u8], flushed: u64) {
    let recovered = read_messages_tolerant(bytes).expect("tolerant read");
    let reference = read_strict(&run_in_memory(3));
    assert!(
        recovered.len() as u64 >= flushed,
        "recovered {} messages, flushed {flushed}",
        recovered.len()
    );
    assert!(
        recovered.len() < reference.len(),
        "the unflushed tail is lost"
    );
    assert_eq!(recovered[..], reference[..recovered.len()]);
    // Everything up to the last flush: the robot description, both steps, nothing of step 2
    // but what a full chunk carried.
    assert_eq!(
        recovered[..flushed as usize],
        read_strict(&run_in_memory(2))[..]
    );
}

#[test]
fn killed_run_is_readable_up_to_its_last_flushed_step() {
    let path = tmp_path("log_killed_in_process.mcap");
    let mut log = McapLog::create(&path, ROBOT, URDF).expect("create");
    write_step(&mut log, 0, true);
    write_step(&mut log, 1, true);
    let flushed = log.message_count();
    // Part of a third step, not flushed: the chunk stays open, partly in the BufWriter.
    write_step(&mut log, 2, false);
    assert!(log.message_count() > flushed);

    // What a process killed now leaves: the bytes that reached the OS.
    let bytes = std::fs::read(&path).expect("read file");
    std::mem::forget(log); // never finished, never flushed again
    assert!(
        mcap::Summary::read(&bytes).is_err()
            || mcap::Summary::read(&bytes).is_ok_and(|s| s.is_none())
    );
    assert!(
        mcap::MessageStream::new(&bytes)
            .expect("stream")
            .any(|m| m.is_err()),
        "strict reader fails"
    );

    assert_recovered(&bytes, flushed);
}

const CHILD_ENV: &str = "GAITMIX_LOG_TEST_KILLED_CHILD";
const READY: &str = "GAITMIX-LOG-READY";

/// Runs as a child process of `killed_process_leaves_a_readable_file` (and does nothing
/// otherwise): logs two flushed steps and part of a third, reports, and waits to be killed.
#[test]
fn killed_child_process_writer() {
    let Ok(path) = std::env::var(CHILD_ENV) else {
        return;
    };
    let mut log = McapLog::create(path.as_ref(), ROBOT, URDF).expect("create");
    write_step(&mut log, 0, true);
    write_step(&mut log, 1, true);
    let flushed = log.message_count();
    write_step(&mut log, 2, false);
    let mut out = std::io::stdout().lock();
    writeln!(out, "{READY} {flushed}").expect("stdout");
    out.flush().expect("stdout");
    drop(out);
    std::thread::sleep(std::time::Duration::from_secs(60));
    std::mem::forget(log);
}

#[test]
fn killed_process_leaves_a_readable_file() {
    let path = tmp_path("log_killed_process.mcap");
    let _ = std::fs::remove_file(&path);
    let mut child = Command::new(std::env::current_exe().expect("test binary"))
        .args([
            "--exact",
            "log::killed_child_process_writer",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD_ENV, &path)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn child");
    let stdout = child.stdout.take().expect("child stdout");
    let flushed: Option<u64> = BufReader::new(stdout)
        .lines()
        .map_while(Result::ok)
        .find_map(|line| {
            // libtest prints "test <name> ... " before the child's own output.
            line.split_once(READY)
                .map(|(_, n)| n.trim().parse().expect("count"))
        });
    child.kill().expect("kill child"); // SIGKILL on Unix: no destructors, no flushing
    let status = child.wait().expect("wait child");
    let flushed = flushed.expect("child reported readiness");
    assert!(!status.success(), "child was killed");

    let bytes = std::fs::read(&path).expect("read file");
    assert_recovered(&bytes, flushed);
}

#[test]
fn errors_are_returned_not_panicked() {
    let mut log = McapLog::new(Cursor::new(Vec::new()), ROBOT, URDF).expect("new log");
    let names = joint_names();
    let frame = Frame {
        t: f64::NAN,
        links: &[],
        joint_names: &names,
        joint_angles: &[0.0; 12],
        joint_targets: &[0.0; 12],
        torso: Pose3::IDENTITY,
        zmp_reference: [0.0, 0.0],
        zmp_measured: None,
        support_polygon: &[],
    };
    assert!(matches!(
        log.frame(&frame),
        Err(gaitmix_sim::log::LogError::InvalidTime(_))
    ));
    assert!(matches!(
        log.frame(&Frame {
            t: 0.1,
            joint_angles: &[0.0; 3],
            ..frame
        }),
        Err(gaitmix_sim::log::LogError::JointLengthMismatch {
            names: 12,
            angles: 3,
            targets: 12
        })
    ));
    assert_eq!(log.message_count(), 1, "only the robot description");
    assert!(matches!(
        read_messages_tolerant(b"not an mcap file"),
        Err(gaitmix_sim::log::LogError::NotMcap)
    ));
    assert_eq!(
        read_messages_tolerant(&mcap::MAGIC[..3])
            .expect("cut in the magic")
            .len(),
        0
    );

    // A writer whose I/O fails gives an error, not a panic.
    struct Failing;
    impl Write for Failing {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::Error::other("disk full"))
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    impl Seek for Failing {
        fn seek(&mut self, _: std::io::SeekFrom) -> std::io::Result<u64> {
            Ok(0)
        }
    }
    assert!(McapLog::new(Failing, ROBOT, URDF).is_err());
}

#[test]
fn a_file_cut_at_any_byte_reads_as_a_prefix() {
    let bytes = run_in_memory(2);
    let full = read_strict(&bytes);
    let mut previous = 0;
    // Every byte of the start (magic, header, metadata, schemas, channels), then ~150 cuts.
    let stride = bytes.len() / 150 + 1;
    let cuts = (0..512).chain((512..bytes.len()).step_by(stride));
    for cut in cuts.chain([bytes.len() - 1]) {
        let recovered = read_messages_tolerant(&bytes[..cut])
            .unwrap_or_else(|e| panic!("cut at {cut} of {}: {e}", bytes.len()));
        assert!(
            recovered.len() >= previous,
            "more bytes never read fewer messages"
        );
        assert_eq!(recovered[..], full[..recovered.len()], "cut at {cut}");
        previous = recovered.len();
    }
    assert_eq!(previous, full.len(), "only the summary is missing");
}

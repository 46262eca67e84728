//! Lockstep `gaitmix launch` (every module of Figure 8 its own process over iceoryx2)
//! writes the same log as `gaitmix sim` (one process): the same payloads, in the same order, at
//! the same times, on every topic.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use gaitmix::sim::log::read_messages_tolerant;

use super::golden::cli;

/// A scratch folder and namespace of this test process and `name`.
pub(crate) fn scratch(name: &str) -> (PathBuf, String) {
    let ns = format!("it-{}-{name}", std::process::id());
    let d = std::env::temp_dir().join(format!("gaitmix-{ns}"));
    std::fs::create_dir_all(&d).expect("scratch dir");
    (d, ns)
}

/// Removes every iceoryx2 file of `ns` (the run has ended).
pub(crate) fn purge(ns: &str) {
    if let Ok(n) = gaitmix_ipc::Namespace::new(ns) {
        n.purge_files();
    }
}

type Topics = BTreeMap<String, Vec<(u64, Vec<u8>)>>;

fn by_topic(log: &Path) -> Topics {
    let bytes = std::fs::read(log).expect("the log");
    let mut out = Topics::new();
    for (topic, time, data) in read_messages_tolerant(&bytes).expect("a readable log") {
        out.entry(topic).or_default().push((time, data));
    }
    out
}

/// Runs `scenario` both ways and compares the logs topic by topic.
fn same_log(scenario: &str, name: &str) {
    same_log_with(scenario, name, &[]);
}

/// [`same_log`] with the options `extra` given to both runs.
fn same_log_with(scenario: &str, name: &str, extra: &[&str]) -> Topics {
    let (dir, ns) = scratch(name);
    let a = dir.join("a.mcap");
    let b = dir.join("b.mcap");
    let (a_s, b_s) = (a.to_str().expect("utf-8"), b.to_str().expect("utf-8"));
    let with = |args: &[&str]| -> Vec<String> {
        args.iter().chain(extra).map(|s| s.to_string()).collect()
    };
    let launch = with(&["launch", scenario, "--log", a_s, "--ns", &ns, "--quiet"]);
    cli(&launch.iter().map(String::as_str).collect::<Vec<_>>());
    purge(&ns);
    let sim = with(&["sim", scenario, "--log", b_s]);
    cli(&sim.iter().map(String::as_str).collect::<Vec<_>>());
    let (ta, tb) = (by_topic(&a), by_topic(&b));
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(
        ta.keys().collect::<Vec<_>>(),
        tb.keys().collect::<Vec<_>>(),
        "the same topics"
    );
    for (topic, ma) in &ta {
        let mb = &tb[topic];
        assert_eq!(ma.len(), mb.len(), "{topic}: message count");
        for (i, (x, y)) in ma.iter().zip(mb).enumerate() {
            assert_eq!(x.0, y.0, "{topic} message {i}: log time");
            assert!(
                x.1 == y.1,
                "{topic} message {i} differs:\n launch {}\n sim    {}",
                String::from_utf8_lossy(&x.1),
                String::from_utf8_lossy(&y.1)
            );
        }
    }
    ta
}

#[test]
fn lockstep_launch_logs_what_sim_logs_forward() {
    same_log("examples/forward.toml", "fwd");
}

#[test]
fn lockstep_launch_logs_what_sim_logs_demo() {
    same_log("examples/demo.toml", "demo");
}

/// A scenario's `[[push]]` (250 N forwards late in the fourth step of stepping in place) with
/// push stepping: the sequence manager's process moves the next footprint and the step being
/// played as the one-process loop does, on the lean the robot's clock carries.
#[test]
fn lockstep_launch_logs_what_sim_logs_push_stepping() {
    let topics = same_log_with("examples/push.toml", "push", &["--push-stepping"]);
    // The push moved a step mid-step: a step logs a second event without `achieved` when it is
    // moved (the case exercises push stepping, not only the walk).
    let mut unlanded: BTreeMap<u64, usize> = BTreeMap::new();
    for (_, m) in &topics["/step_events"] {
        let v: serde_json::Value = serde_json::from_slice(m).expect("a JSON step event");
        if v["achieved"].is_null() {
            *unlanded
                .entry(v["index"].as_u64().expect("an index"))
                .or_default() += 1;
        }
    }
    let moved = unlanded.values().filter(|n| **n >= 2).count();
    assert!(moved >= 1, "no step was moved for the push");
}

/// The natural cadence of a joystick timeline (`cadence = "natural"`): steps mixed between the
/// pace families travel between the processes with their pace mixture and step time.
#[test]
fn lockstep_launch_logs_what_sim_logs_natural_cadence() {
    same_log("examples/turns_and_pace.toml", "pace");
}

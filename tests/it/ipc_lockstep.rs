//! Lockstep `gaitmix launch` (every module of Figure 8 its own process over iceoryx2)
//! writes the same log as `gaitmix sim` (one process): the same payloads, in the same order, at
//! the same times, on every topic.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use gaitmix::sim::log::read_messages_tolerant;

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

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn gaitmix(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the CLI starts");
    assert!(
        out.status.success(),
        "gaitmix {args:?}: {:?}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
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
    let (dir, ns) = scratch(name);
    let a = dir.join("a.mcap");
    let b = dir.join("b.mcap");
    let (a_s, b_s) = (a.to_str().expect("utf-8"), b.to_str().expect("utf-8"));
    gaitmix(&["launch", scenario, "--log", a_s, "--ns", &ns, "--quiet"]);
    purge(&ns);
    gaitmix(&["sim", scenario, "--log", b_s]);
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
}

#[test]
fn lockstep_launch_logs_what_sim_logs_forward() {
    same_log("examples/forward.toml", "fwd");
}

#[test]
fn lockstep_launch_logs_what_sim_logs_demo() {
    same_log("examples/demo.toml", "demo");
}

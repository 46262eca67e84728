//! A footprint the generator cannot take is refused with its reason, and the walk says so where a
//! script looks: the table on standard output, the `/step_events` of the log, and the exit status
//! (3: the walk went on without it), for `run`, `sim` and `launch` alike; nothing is replaced.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gaitmix-refusals-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

fn gaitmix(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args(args)
        .output()
        .expect("gaitmix runs")
}

fn p(path: &Path) -> &str {
    path.to_str().expect("utf-8 path")
}

/// Footprints 2 and 3 of the fixture are refused (beyond the forward limit, feet crossing).
fn fixture() -> PathBuf {
    root().join("crates/mixer/tests/fixtures/some_refused.toml")
}

fn check(out: &Output, what: &str) {
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{what}: {stdout}\n{stderr}");
    for n in [2, 3] {
        assert!(
            stdout.contains(&format!("rejected footprint {n} ")),
            "{what}: footprint {n} not listed: {stdout}"
        );
    }
    assert!(
        stderr.contains("2 footprint(s) refused") || stderr.contains("footprints refused"),
        "{what}: {stderr}"
    );
}

#[test]
fn run_and_sim_exit_3_after_listing_the_refused_footprints() {
    let dir = scratch("run-sim");
    let csv = dir.join("walk.csv");
    let out = gaitmix(&["run", p(&fixture()), "--export", p(&csv)]);
    check(&out, "run");
    // The export is still written: the walk of the footprints that were taken.
    assert!(
        std::fs::metadata(&csv)
            .map(|m| m.len() > 0)
            .unwrap_or(false)
    );

    let log = dir.join("walk.mcap");
    let out = gaitmix(&["sim", p(&fixture()), "--log", p(&log)]);
    check(&out, "sim");
    assert_eq!(refusals(&log), [(1, "forward"), (2, "cross")]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn launch_exits_3_and_its_log_has_what_sims_has() {
    let dir = scratch("launch");
    let log = dir.join("walk.mcap");
    let out = gaitmix(&["launch", p(&fixture()), "--quiet", "--log", p(&log)]);
    check(&out, "launch");
    assert_eq!(refusals(&log), [(1, "forward"), (2, "cross")]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The refusals on a log's `/step_events`: each footprint's 0-based index and a word of its
/// reason (`forward` for a forward limit, `cross` for feet that would cross).
fn refusals(log: &Path) -> Vec<(u64, &'static str)> {
    let bytes = std::fs::read(log).expect("the log");
    let msgs = gaitmix::sim::log::read_messages_tolerant(&bytes).expect("readable");
    msgs.iter()
        .filter(|(t, _, _)| t == "/step_events")
        .filter_map(|(_, _, data)| {
            let v: serde_json::Value = serde_json::from_slice(data).ok()?;
            let r = v.get("refused")?;
            assert_eq!(v["kind"], "refused");
            let reason = r["reason"].as_str().unwrap_or("");
            let word = ["forward", "cross"]
                .into_iter()
                .find(|w| reason.contains(w))
                .unwrap_or("?");
            Some((r["footprint"].as_u64()?, word))
        })
        .collect()
}

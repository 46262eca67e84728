//! Ctrl-C (SIGINT) and SIGTERM during `gaitmix demo`, `sim` and `launch`
//! finish the MCAP log (summary, index, footer) and exit with 128 + the signal; after SIGKILL,
//! `gaitmix log recover` makes the log complete and indexed. "Indexed" is checked with the
//! `mcap` crate's summary reader, which reads the footer, the summary and the chunk indexes, and
//! reads every message through those indexes; the Python `mcap` reader's indexed path is
//! checked by crates/py/tests/test_logs.py.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use gaitmix::sim::log::read_messages_tolerant;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gaitmix-signal-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

fn start(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("RUST_BACKTRACE")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("gaitmix starts")
}

/// Waits until the log holds `events` step events (the run walks), at most two minutes.
fn wait_for_steps(log: &Path, events: usize) {
    for _ in 0..1200 {
        let n = std::fs::read(log)
            .ok()
            .and_then(|b| read_messages_tolerant(&b).ok())
            .map_or(0, |m| {
                m.iter().filter(|(t, _, _)| t == "/step_events").count()
            });
        if n >= events {
            return;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    panic!("{} never reached {events} step events", log.display());
}

fn signal(child: &Child, sig: i32) {
    let pid = i32::try_from(child.id()).expect("pid");
    // SAFETY: kill(2) on our own child's pid with a valid signal number.
    let r = unsafe { libc::kill(pid, sig) };
    assert_eq!(r, 0, "kill");
}

/// The messages of a complete log, read through its summary and chunk indexes.
fn read_indexed(bytes: &[u8]) -> usize {
    let summary = mcap::Summary::read(bytes)
        .expect("a readable summary")
        .expect("the log has a summary");
    assert!(!summary.chunk_indexes.is_empty(), "chunk indexes");
    let mut n = 0;
    for index in &summary.chunk_indexes {
        for m in summary
            .stream_chunk(bytes, index)
            .expect("an indexed chunk")
        {
            m.expect("a message");
            n += 1;
        }
    }
    let stats = summary.stats.expect("statistics");
    assert_eq!(stats.message_count, n as u64);
    n
}

#[test]
fn sigint_and_sigterm_finish_the_log_and_exit_with_the_signal() {
    let dir = scratch("int");
    for (cmd, sig, code, name) in [
        ("demo", libc::SIGINT, 130, "SIGINT"),
        ("sim", libc::SIGTERM, 143, "SIGTERM"),
    ] {
        let log = dir.join(format!("{cmd}.mcap"));
        let mut args = vec![cmd];
        if cmd == "sim" {
            args.push("examples/demo.toml");
        } else {
            args.push("--quick");
        }
        args.extend(["--log", log.to_str().expect("utf-8")]);
        let child = start(&args);
        wait_for_steps(&log, 4);
        signal(&child, sig);
        let out = child.wait_with_output().expect("it ends");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{cmd}: {stderr}");
        assert!(
            stderr.contains(&format!("interrupted by {name}")) && stderr.contains("is complete"),
            "{cmd}: {stderr}"
        );
        let bytes = std::fs::read(&log).expect("the log");
        let n = read_indexed(&bytes);
        assert_eq!(n, read_messages_tolerant(&bytes).expect("readable").len());
        assert!(
            !log.with_extension("svg").exists(),
            "no picture of a stopped run"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn log_recover_makes_a_killed_log_complete_and_indexed() {
    let dir = scratch("kill");
    let log = dir.join("killed.mcap");
    let mut child = start(&["demo", "--quick", "--log", log.to_str().expect("utf-8")]);
    wait_for_steps(&log, 4);
    child.kill().expect("SIGKILL");
    let _ = child.wait();
    let killed = std::fs::read(&log).expect("the killed log");
    assert!(
        mcap::Summary::read(&killed).is_err(),
        "no footer: not indexed"
    );
    let recovered = dir.join("recovered.mcap");
    let out = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args(["log", "recover"])
        .args([&log, &recovered])
        .output()
        .expect("recover runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("ended without its footer"), "{stdout}");
    let bytes = std::fs::read(&recovered).expect("the copy");
    let n = read_indexed(&bytes);
    assert_eq!(
        read_messages_tolerant(&bytes).expect("readable"),
        read_messages_tolerant(&killed).expect("readable")
    );
    assert!(n > 0);
    assert_eq!(
        std::fs::read(&log).expect("input"),
        killed,
        "input unchanged"
    );
    // The input itself as the output is refused.
    let out = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args(["log", "recover"])
        .args([&log, &log])
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("recover runs");
    assert_eq!(out.status.code(), Some(1));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sigint_to_launch_stops_the_nodes_in_order_and_finishes_the_log() {
    let dir = scratch("launch");
    let log = dir.join("walk.mcap");
    let ns = format!("gxsig{}", std::process::id());
    // In real time, so that the walk is still going when the signal comes.
    let child = start(&[
        "launch",
        "examples/demo.toml",
        "--realtime",
        "--quiet",
        "--ns",
        &ns,
        "--log",
        log.to_str().expect("utf-8"),
    ]);
    wait_for_steps(&log, 4);
    signal(&child, libc::SIGINT);
    let out = child.wait_with_output().expect("it ends");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(
        stderr.contains("interrupted by SIGINT") && stderr.contains("is complete"),
        "{stderr}"
    );
    let bytes = std::fs::read(&log).expect("the log");
    let n = read_indexed(&bytes);
    assert_eq!(n, read_messages_tolerant(&bytes).expect("readable").len());
    // The walk was cut: fewer step events than the whole demo's (2 per footprint, 45 steps).
    let events = read_messages_tolerant(&bytes)
        .expect("readable")
        .iter()
        .filter(|(t, _, _)| t == "/step_events")
        .count();
    assert!((4..90).contains(&events), "{events} step events");
    let _ = std::fs::remove_dir_all(&dir);
}

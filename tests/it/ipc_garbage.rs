//! The run's shared memory as untrusted input: garbage written into the files of a running
//! `gaitmix launch` (every file of one kind at once: the topics' data, their iceoryx2 management
//! and dynamic configs, the event services, the bells), as another process with write access to
//! `/dev/shm` could. Each run must end, in bounded time, with no node left running and no file
//! left behind; a run that cannot go on says which module failed and why; the robot's report,
//! when the robot lived to write it, says it is standing. `bash scripts/faults.sh` runs the
//! sweep of every kind and every kind of garbage at seeded random instants.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use gaitmix::core::rng::SplitMix64;

use super::ipc_faults::{WalkLaunch, launch_walk};

/// The kinds of file a run has in `/dev/shm`, by the end of their names.
const KINDS: [&str; 7] = [
    ".blackboard_data",
    ".blackboard_mgmt",
    ".dynamic",
    ".event_mgmt",
    ".global_mgmt",
    "bell_robot",
    "bell_balancer",
];

/// A run that has not ended this long after the garbage hangs (the walk is 5 s, a peer timeout
/// 5 s).
const HANG: Duration = Duration::from_secs(60);

/// What is written.
#[derive(Clone, Copy, Debug)]
enum Garbage {
    /// Every byte zero, the length kept.
    Zeros,
    /// Seeded random bytes, the length kept.
    Random,
    /// Cut to zero bytes.
    Truncated,
    /// 64 seeded single-bit flips.
    Flips,
}

const GARBAGE: [Garbage; 4] = [
    Garbage::Zeros,
    Garbage::Random,
    Garbage::Truncated,
    Garbage::Flips,
];

fn spoil(path: &PathBuf, how: Garbage, rng: &mut SplitMix64) {
    let Ok(len) = std::fs::metadata(path).map(|m| m.len() as usize) else {
        return;
    };
    let bytes = match how {
        Garbage::Zeros => vec![0u8; len],
        Garbage::Random => (0..len).map(|_| (rng.next_u64() >> 56) as u8).collect(),
        Garbage::Truncated => Vec::new(),
        Garbage::Flips => {
            let Ok(mut b) = std::fs::read(path) else {
                return;
            };
            for _ in 0..64 {
                if b.is_empty() {
                    break;
                }
                let i = (rng.next_u64() % b.len() as u64) as usize;
                b[i] ^= 1 << (rng.next_u64() % 8);
            }
            b
        }
    };
    // In place (the mapping stays the file's): the same inode, opened for writing.
    use std::io::Write;
    if let Ok(mut f) = std::fs::OpenOptions::new()
        .write(true)
        .truncate(matches!(how, Garbage::Truncated))
        .open(path)
    {
        let _ = f.write_all(&bytes);
    }
}

/// What one run came to.
struct Outcome {
    /// The launch did not end within [`HANG`] of the garbage (then killed).
    hung: bool,
    success: bool,
    stderr: String,
    report: Option<serde_json::Value>,
    /// From the garbage to the launch's end.
    took: Duration,
    /// Nodes of the run still alive 1 s after the launch ended.
    left_running: Vec<String>,
    /// Files of the run's namespace left.
    left_files: usize,
    /// Files the garbage was written into.
    spoiled: usize,
}

fn alive(pid: i32) -> bool {
    // SAFETY: kill(2) with signal 0 only checks that the process exists.
    unsafe { libc::kill(pid, 0) == 0 }
}

/// `launch` of WALK, `how` written into every file of `kind` of its namespace `at` after every
/// node started (and, when `set_up`, every topic was open).
fn launch_with_garbage(
    kind: &str,
    how: Garbage,
    realtime: bool,
    at: Duration,
    seed: u64,
    set_up: bool,
    tag: &str,
) -> Outcome {
    let WalkLaunch {
        dir,
        ns,
        report,
        pids,
        err,
        mut child,
    } = launch_walk(&format!("g{tag}"), realtime, false);
    // Every node started (the pid file lists the robot last), then `at`.
    let t0 = Instant::now();
    while !std::fs::read_to_string(&pids).is_ok_and(|t| t.contains("robot ")) {
        assert!(t0.elapsed() < Duration::from_secs(30), "no pid file");
        std::thread::sleep(Duration::from_millis(5));
    }
    // The CI cases spoil a run that is set up (every topic open: 13 boards without a logger);
    // the sweep's instants fall anywhere, the start included.
    let namespace = gaitmix_ipc::Namespace::new(&ns).expect("ns");
    let boards = || {
        namespace
            .files()
            .iter()
            .filter(|f| f.to_string_lossy().ends_with(".blackboard_data"))
            .count()
    };
    while set_up && boards() < 13 && t0.elapsed() < Duration::from_secs(30) {
        std::thread::sleep(Duration::from_millis(2));
    }
    let started = Instant::now();
    while started.elapsed() < at {
        std::thread::sleep(Duration::from_millis(2));
    }
    let mut rng = SplitMix64::new(seed);
    let files: Vec<PathBuf> = namespace
        .files()
        .into_iter()
        .filter(|f| f.starts_with("/dev/shm") && f.to_string_lossy().ends_with(kind))
        .collect();
    for f in &files {
        spoil(f, how, &mut rng);
    }
    let spoiled_at = Instant::now();
    let mut hung = false;
    let success = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s.success();
        }
        if spoiled_at.elapsed() > HANG {
            // Its nodes get SIGTERM from the kernel as launch dies, and end within 10 s of it.
            let _ = child.kill();
            let _ = child.wait();
            hung = true;
            break false;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let took = spoiled_at.elapsed();
    std::thread::sleep(Duration::from_secs(if hung { 11 } else { 1 }));
    let left_running: Vec<String> = std::fs::read_to_string(&pids)
        .unwrap_or_default()
        .lines()
        .filter_map(|l| l.split_once(' '))
        .filter(|(_, p)| p.trim().parse::<i32>().is_ok_and(alive))
        .map(|(m, _)| m.to_string())
        .collect();
    let left_files = namespace.files().len();
    // Whatever the test's verdict, nothing of the run stays behind it.
    namespace.purge_files();
    let out = Outcome {
        hung,
        success,
        stderr: std::fs::read_to_string(&err).unwrap_or_default(),
        report: std::fs::read_to_string(&report)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok()),
        took,
        left_running,
        left_files,
        spoiled: files.len(),
    };
    let _ = std::fs::remove_dir_all(&dir);
    out
}

/// The bounds every run keeps: it ended (no hang),
/// nothing of it is left, an error names a module, and a robot that wrote its report stands.
fn beyond_bounds(o: &Outcome) -> Option<String> {
    if o.hung {
        return Some(format!("hung: no end within {} s", HANG.as_secs()));
    }
    if !o.left_running.is_empty() {
        return Some(format!("nodes left running: {:?}", o.left_running));
    }
    if o.left_files > 0 {
        return Some(format!("{} files left", o.left_files));
    }
    if !o.success && !o.stderr.contains("failed: ") {
        return Some(format!("failed without naming a module: {}", o.stderr));
    }
    // iceoryx2's debug dumps of a broken structure run to kilobytes a line; every line of the
    // run's output is short enough to read.
    if let Some(l) = o.stderr.lines().find(|l| l.len() > 400) {
        return Some(format!("a line of {} bytes reached the output", l.len()));
    }
    if let Some(r) = &o.report
        && !(r["fell"] == false && r["max_tilt_deg"].as_f64().unwrap_or(99.0) < 2.0)
    {
        return Some(format!("not standing: {r}"));
    }
    None
}

fn line(kind: &str, how: Garbage, realtime: bool, at: Duration, o: &Outcome) -> String {
    format!(
        "{kind} {how:?} {} at {:.2} s ({} files): {} after {:.2} s, {}",
        if realtime { "real time" } else { "lockstep" },
        at.as_secs_f64(),
        o.spoiled,
        if o.success { "ok" } else { "failed" },
        o.took.as_secs_f64(),
        o.report
            .as_ref()
            .map_or("no report".to_string(), |r| format!(
                "end {}, fell {}, tilt {:.2} deg",
                r["end"], r["fell"], r["max_tilt_deg"]
            ))
    )
}

/// Garbage in the data of every topic (the messages' slots and the streams' heads) is refused
/// by the slots' checks: the walk goes on, or, where a lost reference cannot be made up in
/// lockstep, the robot holds the last one and says so; the robot stands. A truncated dynamic
/// config kills the nodes that touch it by SIGBUS, and the launch ends naming them. Zeroed
/// bells only wake their waiters early.
#[test]
fn garbage_in_the_runs_shared_memory_ends_cleanly_or_is_refused() {
    let cases: [(&str, Garbage, bool); 5] = [
        (".blackboard_data", Garbage::Random, false),
        (".blackboard_data", Garbage::Zeros, true),
        (".dynamic", Garbage::Truncated, false),
        ("bell_balancer", Garbage::Zeros, true),
        ("bell_robot", Garbage::Random, true),
    ];
    let mut bad = Vec::new();
    for (i, (kind, how, realtime)) in cases.into_iter().enumerate() {
        let at = Duration::from_millis(if realtime { 1500 } else { 300 });
        let o = launch_with_garbage(
            kind,
            how,
            realtime,
            at,
            7 + i as u64,
            true,
            &format!("c{i}"),
        );
        let l = line(kind, how, realtime, at, &o);
        println!("{l}");
        assert!(o.spoiled > 0, "{kind}: no such file in the run");
        if let Some(why) = beyond_bounds(&o) {
            bad.push(format!("{l}: {why}"));
        }
        // The slots' checks: garbage in the data never stops a walk nor fells the robot.
        if kind == ".blackboard_data"
            && !(o.success && o.report.as_ref().is_some_and(|r| r["end"] == "Finished"))
        {
            bad.push(format!("{l}: the walk did not finish: {}", o.stderr));
        }
        if kind == ".dynamic" && !(o.stderr.contains("SIGBUS") && o.took < Duration::from_secs(20))
        {
            bad.push(format!("{l}: {}", o.stderr));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// The whole sweep (`bash scripts/faults.sh garbage`): `GAITMIX_GARBAGE_RUNS` runs (default 20)
/// for every kind of file, each kind of garbage in turn, in real time and in lockstep, at seeded
/// random instants of the walk (about 5 s of wall time a run).
#[test]
#[ignore = "long: scripts/faults.sh"]
fn garbage_in_every_kind_of_shared_memory_file_at_random_times() {
    let runs: usize = std::env::var("GAITMIX_GARBAGE_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20);
    let seed = std::env::var("GAITMIX_KILL_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(9u64);
    let mut rng = SplitMix64::new(seed ^ 0x0047_4152_4241_4745);
    let (mut lines, mut bad, mut no_report) = (Vec::new(), Vec::new(), 0);
    for kind in KINDS {
        for i in 0..runs {
            // The garbage and the timing in turn: zeros, random, truncated, flips in real time,
            // then the four in lockstep, and again.
            let how = GARBAGE[i % GARBAGE.len()];
            let realtime = (i / GARBAGE.len()).is_multiple_of(2);
            let span = if realtime { 4.0 } else { 0.8 };
            let at = Duration::from_secs_f64(0.05 + rng.unit() * span);
            let o = launch_with_garbage(
                kind,
                how,
                realtime,
                at,
                rng.next_u64(),
                false,
                &format!("s{i}"),
            );
            let l = line(kind, how, realtime, at, &o);
            println!("{l}");
            no_report += usize::from(o.report.is_none());
            if let Some(why) = beyond_bounds(&o) {
                bad.push(format!("{l}: {why}"));
            }
            lines.push(l);
        }
    }
    println!(
        "{} runs, {} beyond their bounds, {} without the robot's report (the robot node itself ended by the fault)",
        lines.len(),
        bad.len(),
        no_report
    );
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

//! Faults as on a real robot: one node of a real-time `gaitmix launch` is SIGKILLed at a
//! seeded random time. Main planner or generator killed: the robot reaches a stop step and
//! stands (no fall, torso tilt under 2°). Logger killed: the walk completes. In every run the log
//! is readable up to its last flushed step; a logger started again mid-run writes a new file.
//!
//! CI runs 7 kills per module (21); `GAITMIX_KILL_RUNS=100` (scripts/kill_test.sh) runs 100 in
//! all, `GAITMIX_KILL_SEED` picks another seed.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use gaitmix::core::rng::SplitMix64;
use gaitmix::sim::log::read_messages_tolerant;

use super::ipc_lockstep::{purge, scratch};

/// A start, two turning steps, a straight one, the stop: about 5 s.
pub(crate) const WALK: &str = "first = \"left\"
[[step]]
forward_mm = 100
[[step]]
forward_mm = 120
turn_deg = 10
[[step]]
forward_mm = 120
turn_deg = 10
[[step]]
forward_mm = 100
";
/// Every module of a launch, by its `gaitmix node` name.
const MODULES: [&str; 6] = [
    "main-planner",
    "generator",
    "sequence-manager",
    "balancer",
    "robot",
    "logger",
];

/// How long the walk lasts, s (the kill times fall inside it).
const WALK_S: f64 = 5.0;

fn runs_per_module() -> usize {
    std::env::var("GAITMIX_KILL_RUNS")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
        .map_or(7, |n| n.div_ceil(3))
}

fn seed() -> u64 {
    std::env::var("GAITMIX_KILL_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(9)
}

struct Run {
    dir: PathBuf,
    ns: String,
    log: PathBuf,
    report: PathBuf,
    pids: PathBuf,
    child: Child,
}

fn start(name: &str, scenario: &Path) -> Run {
    let (dir, ns) = scratch(name);
    let log = dir.join("walk.mcap");
    let report = dir.join("report.json");
    let pids = dir.join("pids");
    let child = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .arg("launch")
        .arg(scenario)
        .args([
            "--realtime",
            "--quiet",
            "--max-s",
            "30",
            "--ns",
            &ns,
            "--log",
        ])
        .arg(&log)
        .arg("--report")
        .arg(&report)
        .arg("--pids")
        .arg(&pids)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("gaitmix launch starts");
    Run {
        dir,
        ns,
        log,
        report,
        pids,
        child,
    }
}

fn pid_of(run: &Run, module: &str) -> i32 {
    let t0 = Instant::now();
    loop {
        if let Ok(text) = std::fs::read_to_string(&run.pids)
            && let Some(pid) = text
                .lines()
                .filter_map(|l| l.split_once(' '))
                .find(|(m, _)| *m == module)
                .and_then(|(_, p)| p.trim().parse().ok())
        {
            return pid;
        }
        assert!(t0.elapsed() < Duration::from_secs(20), "no pid file");
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Waits for the first step event in the log (the walk has begun), at most 20 s.
fn wait_until_walking(run: &Run) -> Instant {
    let t0 = Instant::now();
    loop {
        if std::fs::metadata(&run.report).is_ok() {
            break;
        }
        let started = std::fs::read(&run.log)
            .ok()
            .and_then(|b| read_messages_tolerant(&b).ok())
            .is_some_and(|m| m.iter().any(|x| x.0 == "/step_events"));
        if started || t0.elapsed() > Duration::from_secs(20) {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    Instant::now()
}

/// Waits until the log holds a message logged `t_s` seconds or more after its first one (the
/// walk's own clock), at most 60 s of wall time.
fn wait_until_sim_time(run: &Run, t_s: f64) {
    let t0 = Instant::now();
    let reached = |m: &Messages| {
        m.first().is_some_and(|f| {
            m.iter()
                .any(|x| x.1.saturating_sub(f.1) as f64 * 1e-9 >= t_s)
        })
    };
    while t0.elapsed() < Duration::from_secs(60) {
        let done = std::fs::read(&run.log)
            .ok()
            .and_then(|b| read_messages_tolerant(&b).ok())
            .is_some_and(|m| reached(&m));
        if done {
            return;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    panic!("the walk's log did not reach {t_s} s");
}

fn sigkill(pid: i32) {
    // SAFETY: kill(2) of a child of the launch this test started.
    unsafe {
        libc::kill(pid, libc::SIGKILL);
    }
}

/// A log's messages: topic, log time, payload.
type Messages = Vec<(String, u64, Vec<u8>)>;

fn finish(run: Run) -> (serde_json::Value, Messages, Run) {
    let (r, m, run, _) = finish_status(run);
    (r, m, run)
}

fn finish_status(mut run: Run) -> (serde_json::Value, Messages, Run, std::process::ExitStatus) {
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = run.child.try_wait().expect("wait") {
            break s;
        }
        if t0.elapsed() > Duration::from_secs(90) {
            let _ = run.child.kill();
            let _ = run.child.wait();
            panic!("launch did not end");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    purge(&run.ns);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&run.report).expect("the robot's report"))
            .expect("JSON");
    let bytes = std::fs::read(&run.log).expect("the log");
    let msgs = read_messages_tolerant(&bytes).expect("the log reads up to its last flushed step");
    assert_eq!(
        msgs.first().map(|m| m.0.as_str()),
        Some("/robot_description"),
        "the log starts with the robot"
    );
    (report, msgs, run, status)
}

fn kills(module: &str) {
    let n = runs_per_module();
    let mut rng = SplitMix64::new(seed() ^ module.len() as u64);
    let (dir, _) = scratch(&format!("walk-{module}"));
    let scenario = dir.join("walk.toml");
    std::fs::write(&scenario, WALK).expect("scenario");
    let mut lines = Vec::new();
    for i in 0..n {
        let at = Duration::from_secs_f64(0.2 + rng.unit() * (WALK_S - 0.2));
        let run = start(&format!("{module}{i}"), &scenario);
        let pid = pid_of(&run, module);
        let began = wait_until_walking(&run);
        while began.elapsed() < at {
            std::thread::sleep(Duration::from_millis(2));
        }
        sigkill(pid);
        let (r, msgs, run, status) = finish_status(run);
        let tilt = r["max_tilt_deg"].as_f64().expect("tilt");
        let end = r["end"].as_str().expect("end").to_string();
        let kinds: Vec<String> = r["kinds"]
            .as_array()
            .expect("kinds")
            .iter()
            .map(|k| k.as_str().unwrap_or("").to_string())
            .collect();
        lines.push(format!(
            "{module} killed at {:.2} s: end {end}, steps {kinds:?}, max tilt {tilt:.2} deg, {} log messages",
            at.as_secs_f64(),
            msgs.len()
        ));
        assert_eq!(r["fell"], false, "{}", lines.join("\n"));
        // The whole walk is 5 steps in lockstep (4 footprints and the stop); a kill only cuts
        // it short, with at most one more automatic stopping step. Each step is booked once,
        // however late its reference came.
        assert!(kinds.len() <= 6, "steps booked once: {}", lines.join("\n"));
        match module {
            "logger" => assert_eq!(end, "Finished", "the walk completes: {}", lines.join("\n")),
            _ => {
                if end == "Stranded" {
                    assert!(
                        !status.success(),
                        "launch reports the killed node: {}",
                        lines.join("\n")
                    );
                }
                assert!(tilt < 2.0, "torso tilt: {}", lines.join("\n"));
                assert!(
                    end == "Finished" || end == "Stranded",
                    "it comes to rest: {}",
                    lines.join("\n")
                );
                assert!(
                    kinds.last().is_none_or(|k| k.starts_with("Stop")),
                    "the last step is a stop step: {}",
                    lines.join("\n")
                );
            }
        }
        let _ = std::fs::remove_dir_all(&run.dir);
    }
    let _ = std::fs::remove_dir_all(&dir);
    println!("{}", lines.join("\n"));
}

#[test]
fn killing_the_main_planner_brings_the_robot_to_rest_standing() {
    kills("main-planner");
}

#[test]
fn killing_the_generator_brings_the_robot_to_rest_standing() {
    kills("generator");
}

#[test]
fn killing_the_logger_leaves_the_walk_going_and_a_readable_log() {
    kills("logger");
}

#[test]
fn a_logger_started_again_writes_a_new_file() {
    let (dir, _) = scratch("walk-restart");
    let scenario = dir.join("walk.toml");
    std::fs::write(&scenario, WALK).expect("scenario");
    let run = start("restart", &scenario);
    let pid = pid_of(&run, "logger");
    let began = wait_until_walking(&run);
    while began.elapsed() < Duration::from_millis(1500) {
        std::thread::sleep(Duration::from_millis(5));
    }
    sigkill(pid);
    std::thread::sleep(Duration::from_millis(200));
    let mut again = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args(["node", "logger"])
        .arg(&scenario)
        .args(["--realtime", "--quiet", "--ns", &run.ns, "--log"])
        .arg(&run.log)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the logger starts again");
    let (r, first, run) = finish(run);
    let _ = again.wait();
    assert_eq!(r["end"], "Finished", "the walk completes");
    let second: Vec<PathBuf> = std::fs::read_dir(&run.dir)
        .expect("dir")
        .map(|e| e.expect("entry").path())
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("walk.t"))
        })
        .collect();
    assert_eq!(second.len(), 1, "one new file: {second:?}");
    let bytes = std::fs::read(&second[0]).expect("the second log");
    let msgs = read_messages_tolerant(&bytes).expect("readable");
    let frames = msgs.iter().filter(|m| m.0 == "/tf").count();
    assert!(
        frames > 20,
        "the second file has the rest of the walk: {frames} frames (first file {} messages)",
        first.len()
    );
    let _ = std::fs::remove_dir_all(&run.dir);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn killing_the_balancer_hands_the_legs_to_the_robots_own_controller_and_says_so() {
    let (dir, _) = scratch("walk-balancer");
    let scenario = dir.join("walk.toml");
    std::fs::write(&scenario, WALK).expect("scenario");
    let run = start("balancer", &scenario);
    let pid = pid_of(&run, "balancer");
    wait_until_walking(&run);
    // Killed after 0.6 s of the walk's own time (the log's clock, not the wall's: a loaded
    // machine runs the real-time walk slower than the wall clock).
    wait_until_sim_time(&run, 0.6);
    sigkill(pid);
    let (r, _, run) = finish(run);
    let lost = r["balancer_lost_at"].as_f64();
    assert!(
        lost.is_some_and(|t| t > 0.5),
        "the robot says when the balancer went: {r}"
    );
    assert!(
        r["held"].as_u64().is_some_and(|h| h > 100),
        "ticks without the balancer's targets: {r}"
    );
    // The robot's own controller balanced the rest of the walk.
    assert_eq!(r["fell"], false, "{r}");
    assert!(r["max_tilt_deg"].as_f64().expect("tilt") < 2.0, "{r}");
    let _ = std::fs::remove_dir_all(&run.dir);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_next_start_cleans_up_after_a_whole_run_killed() {
    let (dir, _) = scratch("walk-whole");
    let scenario = dir.join("walk.toml");
    std::fs::write(&scenario, WALK).expect("scenario");
    let mut run = start("whole", &scenario);
    let modules = [
        "robot",
        "balancer",
        "sequence-manager",
        "generator",
        "main-planner",
        "logger",
    ];
    let pids: Vec<i32> = modules.iter().map(|m| pid_of(&run, m)).collect();
    wait_until_walking(&run);
    // Everything at once, launch too: nobody cleans up.
    sigkill(run.child.id() as i32);
    for pid in &pids {
        sigkill(*pid);
    }
    let _ = run.child.wait();
    std::thread::sleep(Duration::from_millis(200));
    let ns = gaitmix_ipc::Namespace::new(&run.ns).expect("ns");
    let left = ns.files().len();
    assert!(left > 10, "a killed run leaves its files ({left})");
    // The next launch in the same namespace starts, walks, and leaves nothing behind.
    let out = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .arg("launch")
        .arg(&scenario)
        .args(["--ns", &run.ns])
        .output()
        .expect("launch");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "the next start: {stderr}");
    // No process maps the killed run's files: they go before iceoryx2 reads any of them.
    assert!(
        stderr.contains(&format!(
            "files of namespace {} that no process uses",
            run.ns
        )),
        "the start found the dead run's files and removed them: {stderr}"
    );
    assert_eq!(
        ns.files(),
        Vec::<PathBuf>::new(),
        "no file of the namespace is left"
    );
    let _ = std::fs::remove_dir_all(&run.dir);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Each module's node started alone (no `launch`, no other node in its namespace) gives up
/// after `--wait-peers-s`, with an error naming the namespace, and leaves none of the run's
/// files: it waited forever before, and its files stayed in /dev/shm.
#[test]
fn a_node_started_alone_gives_up_and_leaves_no_files() {
    for module in MODULES {
        let (dir, ns) = scratch(&format!("alone-{module}"));
        let log = dir.join("walk.mcap");
        let t0 = Instant::now();
        let out = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
            .args(["node", module, "examples/forward.toml", "--quiet"])
            .args(["--ns", &ns, "--wait-peers-s", "0.5", "--log"])
            .arg(&log)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdin(Stdio::null())
            .output()
            .expect("the node starts");
        let took = t0.elapsed();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{module}: {stderr}");
        assert!(
            stderr.contains("no other module of namespace") && stderr.contains(&ns),
            "{module}: {stderr}"
        );
        assert!(took < Duration::from_secs(20), "{module}: {took:?}");
        let left = gaitmix_ipc::Namespace::new(&ns).expect("ns").files();
        assert!(left.is_empty(), "{module} left {left:?}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

fn signal(pid: i32, sig: libc::c_int) {
    // SAFETY: kill(2) of a child of the launch this test started.
    unsafe {
        libc::kill(pid, sig);
    }
}

/// A `gaitmix launch` of [`WALK`] in a scratch folder and namespace of its own: its robot's
/// report, its pid file and its standard error in that folder.
pub(crate) struct WalkLaunch {
    pub(crate) dir: PathBuf,
    pub(crate) ns: String,
    pub(crate) report: PathBuf,
    pub(crate) pids: PathBuf,
    pub(crate) err: PathBuf,
    pub(crate) child: Child,
}

/// Starts [`WalkLaunch`] `name`, in real time or lockstep, with a log (`walk.mcap`) or none.
pub(crate) fn launch_walk(name: &str, realtime: bool, log: bool) -> WalkLaunch {
    let (dir, ns) = scratch(name);
    let scenario = dir.join("walk.toml");
    std::fs::write(&scenario, WALK).expect("scenario");
    let (report, pids, err) = (
        dir.join("report.json"),
        dir.join("pids"),
        dir.join("stderr"),
    );
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_gaitmix"));
    cmd.arg("launch").arg(&scenario);
    if realtime {
        cmd.arg("--realtime");
    }
    if log {
        cmd.arg("--log").arg(dir.join("walk.mcap"));
    }
    let child = cmd
        .args(["--quiet", "--ns", &ns, "--report"])
        .arg(&report)
        .arg("--pids")
        .arg(&pids)
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&err).expect("stderr file"))
        .spawn()
        .expect("gaitmix launch starts");
    WalkLaunch {
        dir,
        ns,
        report,
        pids,
        err,
        child,
    }
}

/// `launch` of WALK with one module stopped (SIGSTOP) 1 s into the walk, and resumed after
/// `resume` if given: the launch's exit status, its standard error, the robot's report (when it
/// wrote one), and how long after the stop the launch ended.
fn launch_with_a_stopped(
    module: &str,
    realtime: bool,
    resume: Option<Duration>,
) -> (
    std::process::ExitStatus,
    String,
    Option<serde_json::Value>,
    Duration,
) {
    launch_with_a_stopped_at(module, realtime, Duration::from_secs(1), resume, "")
}

/// [`launch_with_a_stopped`] with the stop `at` into the walk, in a namespace tagged `tag`.
fn launch_with_a_stopped_at(
    module: &str,
    realtime: bool,
    at: Duration,
    resume: Option<Duration>,
    tag: &str,
) -> (
    std::process::ExitStatus,
    String,
    Option<serde_json::Value>,
    Duration,
) {
    let resumed = resume.map_or(0, |d| d.as_millis());
    let WalkLaunch {
        dir,
        ns,
        report,
        pids,
        err,
        mut child,
    } = launch_walk(
        &format!("stopped-{module}-{realtime}-{resumed}{tag}"),
        realtime,
        true,
    );
    let run = Run {
        dir: dir.clone(),
        ns: ns.clone(),
        log: dir.join("walk.mcap"),
        report: report.clone(),
        pids,
        child: Command::new("true").spawn().expect("true"),
    };
    let pid = pid_of(&run, module);
    let began = wait_until_walking(&run);
    while began.elapsed() < at {
        std::thread::sleep(Duration::from_millis(2));
    }
    signal(pid, libc::SIGSTOP);
    let stopped = Instant::now();
    if let Some(d) = resume {
        std::thread::sleep(d);
        signal(pid, libc::SIGCONT);
    }
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if stopped.elapsed() > Duration::from_secs(60) {
            signal(pid, libc::SIGKILL);
            let _ = child.kill();
            let _ = child.wait();
            panic!("launch did not end with {module} stopped");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let took = stopped.elapsed();
    let stderr = std::fs::read_to_string(&err).unwrap_or_default();
    let r = std::fs::read_to_string(&report)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    let left = gaitmix_ipc::Namespace::new(&ns).expect("ns").files();
    assert!(left.is_empty(), "{module}: files left {left:?}");
    let _ = std::fs::remove_dir_all(&dir);
    (status, stderr, r, took)
}

/// The sequence manager stopped for 1 s across the end of the step the robot has on (real
/// time): the robot goes on with what the sequence manager plays next (the generator's answer
/// for the next step, or the stopping steps), so the walk goes on smoothly when its references
/// come again. Holding the step's last sample instead tilted the torso 5.8 deg at 2.35 s.
#[test]
fn a_sequence_manager_stopped_across_a_steps_end_leaves_the_walk_going_on_smoothly() {
    let mut lines = Vec::new();
    for at in [1.2, 2.35] {
        let (status, stderr, report, _) = launch_with_a_stopped_at(
            "sequence-manager",
            true,
            Duration::from_secs_f64(at),
            Some(Duration::from_secs(1)),
            &format!("-x{}", (at * 100.0) as u32),
        );
        let r = report.expect("the robot's report");
        let tilt = r["max_tilt_deg"].as_f64().expect("tilt");
        lines.push(format!(
            "stopped at {at} s: {} tilt {tilt:.2} deg",
            r["end"]
        ));
        assert!(status.success(), "{stderr}");
        assert_eq!(r["fell"], false, "{r}");
        assert!(tilt < 2.0, "{}", lines.join("\n"));
    }
    println!("{}", lines.join("\n"));
}

/// A module frozen for good (SIGSTOP, never resumed: as a deadlocked or starved process, alive
/// and silent) ends the launch within 5 s with an error naming it, the robot standing; launch
/// waited forever before. One module in lockstep, one in real time.
#[test]
fn a_module_frozen_for_good_ends_the_launch_naming_it() {
    for (module, realtime) in [("generator", false), ("balancer", true)] {
        let (status, stderr, report, took) = launch_with_a_stopped(module, realtime, None);
        assert!(!status.success(), "{module}: {stderr}");
        assert!(
            stderr.contains(&format!("failed: {module} (frozen")),
            "{module}: {stderr}"
        );
        assert!(
            took < Duration::from_secs(5),
            "{module}: ended {took:?} after"
        );
        let r = report.expect("the robot's report");
        assert_eq!(r["fell"], false, "{module}: {r}");
        assert!(
            r["max_tilt_deg"].as_f64().expect("tilt") < 2.0,
            "{module}: {r}"
        );
    }
}

/// A module stopped for a second and resumed (a debugger's breakpoint, a starved process) is
/// not taken for frozen: the walk goes on to its end, standing, and the launch succeeds. The
/// logger (on no control path) and the balancer (the robot's own controller drives the legs
/// meanwhile; with the last targets held, a second in single support tilted H6 by 3.7-6.8 deg
/// or toppled it).
#[test]
fn a_module_stopped_for_a_while_and_resumed_lets_the_walk_go_on() {
    for (module, ms) in [("logger", 1000), ("balancer", 1000)] {
        let (status, stderr, report, _) =
            launch_with_a_stopped(module, true, Some(Duration::from_millis(ms)));
        assert!(status.success(), "{module}: {stderr}");
        let r = report.expect("the robot's report");
        assert_eq!(
            (r["end"].as_str(), r["fell"].as_bool()),
            (Some("Finished"), Some(false)),
            "{module}: {r}"
        );
        assert!(
            r["max_tilt_deg"].as_f64().expect("tilt") < 2.0,
            "{module}: {r}"
        );
    }
}

/// The whole SIGSTOP sweep (`bash scripts/freeze_test.sh`, about 8 s a run): each of the six
/// modules stopped at seeded random times inside the walk for 0.1 s, 1 s and for good,
/// `GAITMIX_FREEZE_RUNS` runs of each in real time and half as many in lockstep. Every run
/// ends standing; a stop the run survives lets the walk finish (exit 0), one for good ends the
/// launch within 5 s naming the module.
#[test]
#[ignore = "long: scripts/freeze_test.sh"]
fn stopping_each_module_at_random_times_for_a_while_or_for_good() {
    let runs: usize = std::env::var("GAITMIX_FREEZE_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20);
    // The modules to stop, in this order (`GAITMIX_FREEZE_MODULES=robot,balancer`): all six
    // by default. Each module's runs draw their times from a generator of their own, so a
    // module's runs are the same whichever others run before it.
    let only = std::env::var("GAITMIX_FREEZE_MODULES").ok();
    let modules: Vec<&str> = match &only {
        Some(list) => list
            .split(',')
            .map(|m| {
                *MODULES
                    .iter()
                    .find(|k| **k == m.trim())
                    .unwrap_or_else(|| panic!("GAITMIX_FREEZE_MODULES: no module {m:?}"))
            })
            .collect(),
        None => MODULES.to_vec(),
    };
    let (mut lines, mut bad) = (Vec::new(), Vec::new());
    for module in modules {
        let mut rng = SplitMix64::new(seed() ^ 0x0053_4947_5354_4f50 ^ module.len() as u64);
        for (realtime, n) in [(true, runs), (false, runs.div_ceil(2))] {
            for pause in [Some(100), Some(1000), None] {
                for i in 0..n {
                    // Inside the walk: its 5 s in real time, about a second of wall time
                    // in lockstep (the loop runs as fast as it computes).
                    let span = if realtime { WALK_S - 1.0 } else { 0.8 };
                    let at = Duration::from_secs_f64(0.05 + rng.unit() * span);
                    let resume = pause.map(Duration::from_millis);
                    let (status, stderr, report, took) =
                        launch_with_a_stopped_at(module, realtime, at, resume, &format!("-{i}"));
                    let line = format!(
                        "{module} {} stopped at {:.2} s for {}: {} after {:.2} s, {}",
                        if realtime { "real time" } else { "lockstep" },
                        at.as_secs_f64(),
                        pause.map_or("good".to_string(), |p| format!("{p} ms")),
                        if status.success() { "ok" } else { "failed" },
                        took.as_secs_f64(),
                        report.as_ref().map_or("no report".to_string(), |r| format!(
                            "end {}, fell {}, tilt {:.2} deg",
                            r["end"], r["fell"], r["max_tilt_deg"]
                        ))
                    );
                    println!("{line}");
                    let standing = report.as_ref().is_none_or(|r| {
                        r["fell"] == false && r["max_tilt_deg"].as_f64().unwrap_or(99.0) < 2.0
                    });
                    let ended_right = match pause {
                        Some(_) => status.success(),
                        None => {
                            !status.success()
                                && stderr.contains(&format!("failed: {module} (frozen"))
                                && took < Duration::from_secs(5)
                        }
                    };
                    if !(standing && ended_right) {
                        bad.push(line.clone());
                    }
                    lines.push(line);
                }
            }
        }
    }
    println!("{} runs, {} beyond their bounds", lines.len(), bad.len());
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

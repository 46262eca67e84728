//! Status lines of processes sharing one standard error (`say!`), and the stuck-loop watchdog
//! (`signal::exit_if_stuck`), each run in child processes: this test binary started again with
//! `GAITMIX_LINES_CHILD` naming what the child does (the `child` test below, ignored otherwise).

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Lines each writer child writes.
const LINES: usize = 3000;

/// The `n`th line of writer `who`: a prefix, its number and a body of 180 characters, built
/// from formatted pieces (as a node's status lines are).
fn expected(who: &str, n: usize) -> String {
    format!("[{who}] line {n} of {LINES}: {}", "x".repeat(180))
}

/// This binary again, running only the `child` test with `what` to do.
fn spawn_child(what: &str) -> Command {
    let mut c = Command::new(std::env::current_exe().expect("the test binary"));
    c.args([
        "--exact",
        "lines::child",
        "--ignored",
        "--nocapture",
        "--quiet",
    ])
    .env("GAITMIX_LINES_CHILD", what)
    .stdout(Stdio::null());
    c
}

/// What a child started by [`spawn_child`] does: `say:WHO` / `eprintln:WHO` writes [`LINES`] lines
/// with that macro; `stuck` starts the watchdog at 300 ms and spins without progress;
/// `busy` starts it and marks progress every 10 ms for 1.5 s, then ends.
#[test]
#[ignore = "a child process of the tests in this file"]
fn child() {
    let Ok(what) = std::env::var("GAITMIX_LINES_CHILD") else {
        return;
    };
    let x = "x".repeat(180);
    match what.split_once(':') {
        Some(("say", who)) => {
            for n in 0..LINES {
                gaitmix_ipc::say!("[{who}] line {n} of {LINES}: {x}");
            }
        }
        Some(("eprintln", who)) => {
            for n in 0..LINES {
                eprintln!("[{who}] line {n} of {LINES}: {x}");
            }
        }
        _ if what == "stuck" => {
            gaitmix_ipc::signal::exit_if_stuck(Duration::from_millis(300));
            let t0 = Instant::now();
            while t0.elapsed() < Duration::from_secs(10) {
                std::hint::spin_loop();
            }
        }
        _ if what == "busy" => {
            gaitmix_ipc::signal::exit_if_stuck(Duration::from_millis(300));
            let t0 = Instant::now();
            while t0.elapsed() < Duration::from_millis(1500) {
                gaitmix_ipc::signal::progress();
                std::thread::sleep(Duration::from_millis(10));
            }
        }
        _ => panic!("unknown child {what}"),
    }
}

/// Runs two writer children with `how` on one pipe as their standard error; the lines that
/// are not one of theirs whole, and how many lines came.
fn two_writers(how: &str) -> (usize, usize) {
    let (mut r, w) = std::io::pipe().expect("a pipe");
    let mut kids: Vec<_> = ["A", "B"]
        .iter()
        .map(|who| {
            spawn_child(&format!("{how}:{who}"))
                .stderr(w.try_clone().expect("pipe"))
                .spawn()
                .expect("a child")
        })
        .collect();
    drop(w);
    let mut text = String::new();
    r.read_to_string(&mut text).expect("the children's lines");
    for k in &mut kids {
        assert!(k.wait().expect("a child").success());
    }
    let whole: std::collections::HashSet<String> = (0..LINES)
        .flat_map(|n| [expected("A", n), expected("B", n)])
        .collect();
    let lines: Vec<&str> = text.lines().collect();
    let broken = lines.iter().filter(|l| !whole.contains(**l)).count();
    (broken, lines.len())
}

#[test]
fn lines_of_two_processes_on_one_standard_error_stay_whole() {
    let (broken, n) = two_writers("say");
    assert_eq!(
        (broken, n),
        (0, 2 * LINES),
        "say!: {broken} of {n} lines broken"
    );
    // The standard library's eprintln! for comparison (not a bound: whether its pieces
    // interleave depends on the scheduler).
    let (broken, n) = two_writers("eprintln");
    println!("eprintln!: {broken} of {n} lines broken");
}

#[test]
fn a_process_whose_loops_stop_is_ended_by_its_watchdog() {
    let t0 = Instant::now();
    let out = spawn_child("stuck")
        .stderr(Stdio::piped())
        .output()
        .expect("a child");
    let took = t0.elapsed();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(gaitmix_ipc::signal::STUCK_EXIT),
        "{err}"
    );
    assert!(err.contains("made no progress for 0 s"), "{err}");
    // 300 ms of rounds of 100 ms, and the child's start; the child would spin for 10 s.
    assert!(took < Duration::from_secs(5), "{took:?}");
}

#[test]
fn a_process_that_makes_progress_or_is_stopped_and_resumed_is_not_taken_for_stuck() {
    let kid = spawn_child("busy")
        .stderr(Stdio::piped())
        .spawn()
        .expect("a child");
    std::thread::sleep(Duration::from_millis(300));
    let pid = kid.id() as libc::pid_t;
    // SAFETY: signals to our own child.
    unsafe { libc::kill(pid, libc::SIGSTOP) };
    std::thread::sleep(Duration::from_secs(1));
    // SAFETY: as above.
    unsafe { libc::kill(pid, libc::SIGCONT) };
    let out = kid.wait_with_output().expect("the child");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{:?}: {err}", out.status);
    assert!(!err.contains("made no progress"), "{err}");
}

//! The robot → balancer → robot round trip across processes, in real time (`cargo bench --bench
//! ipc_latency`): `gaitmix launch --realtime` walks for 60 s at 1 ms, the robot node timing every
//! tick from writing the sensors to reading the balancer's targets, beside the same loop with the
//! controller called in the robot's own process (`--inprocess-balancer`). Prints p50, p99, p99.9,
//! max, the deadline misses (targets later than the 500 µs deadline: the servo held the last
//! ones) and the timer overruns, with the machine's load average. Not a test: nothing is
//! asserted. `GAITMIX_BENCH_S=10` runs shorter walks; `GAITMIX_BENCH_FIFO=1` adds a run with
//! every node under SCHED_FIFO (needs root).
//!
//! The machine's floor beside them: two processes that do nothing but wake each other through
//! a futex in shared memory, on the same 1 ms timer (no iceoryx2, no controller, no physics).
//! A round trip of the walk pays the same two wake-ups of a sleeping process, so its p99 cannot
//! be under the floor's p99 plus the controller's.

use std::process::Command;

const WALK: &str = "first = \"left\"
[[input]]
t_s = 0.0
forward = 0.6
[[input]]
t_s = 25.0
turn = 0.5
forward = 0.6
[[input]]
t_s = 32.0
forward = -0.6
[[input]]
t_s = 100.0
forward = 0.0
";

fn loadavg() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_default()
}

fn run(label: &str, tag: &str, secs: f64, extra: &[&str]) -> Option<serde_json::Value> {
    let dir = std::env::temp_dir().join(format!("gaitmix-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).ok()?;
    let scenario = dir.join("walk.toml");
    std::fs::write(&scenario, WALK).ok()?;
    let report = dir.join(format!("{tag}.json"));
    let ns = format!("bench-{}-{tag}", std::process::id());
    let before = loadavg();
    let status = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .arg("launch")
        .arg(&scenario)
        .args([
            "--realtime",
            "--quiet",
            "--ns",
            &ns,
            "--max-s",
            &secs.to_string(),
            "--report",
        ])
        .arg(&report)
        .args(extra)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .ok()?;
    let after = loadavg();
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).ok()?).ok()?;
    let _ = std::fs::remove_dir_all(&dir);
    if !status.success() {
        eprintln!("{label}: launch ended with {status}");
    }
    let l = &r["latency"];
    println!(
        "{label:<28} {:>7} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>8} {:>9} {:>6} {:>5}  {before} -> {after}",
        l["n"],
        l["p50_us"].as_f64().unwrap_or(f64::NAN),
        l["p99_us"].as_f64().unwrap_or(f64::NAN),
        l["p999_us"].as_f64().unwrap_or(f64::NAN),
        l["max_us"].as_f64().unwrap_or(f64::NAN),
        r["late"],
        r["overruns"],
        r["held"],
        r["fell"],
    );
    Some(r)
}

/// The floor: a parent and a forked child wake each other through a futex in shared memory,
/// once per 1 ms timerfd tick, for `secs`. Returns the round trips, ns, sorted.
fn futex_floor(secs: f64) -> Vec<u64> {
    use std::sync::atomic::{AtomicU32, Ordering};
    fn wait(a: &AtomicU32, seen: u32) {
        // SAFETY: `a` is a live u32 in the shared mapping; FUTEX_WAIT only reads it.
        unsafe {
            libc::syscall(
                libc::SYS_futex,
                a.as_ptr(),
                libc::FUTEX_WAIT,
                seen,
                core::ptr::null::<libc::timespec>(),
            )
        };
    }
    fn wake(a: &AtomicU32) {
        // SAFETY: as above; FUTEX_WAKE does not touch the memory.
        unsafe { libc::syscall(libc::SYS_futex, a.as_ptr(), libc::FUTEX_WAKE, 1) };
    }
    let n = (secs * 1000.0) as u32;
    let mut out = Vec::with_capacity(n as usize);
    // SAFETY: an anonymous shared page holding two AtomicU32 (suitably aligned), mapped before
    // the fork so both processes see it; the child only touches it, a timer and _exit.
    unsafe {
        let page = libc::mmap(
            core::ptr::null_mut(),
            4096,
            libc::PROT_READ | libc::PROT_WRITE,
            libc::MAP_SHARED | libc::MAP_ANONYMOUS,
            -1,
            0,
        );
        if page == libc::MAP_FAILED {
            return out;
        }
        let ping = &*(page as *const AtomicU32);
        let pong = &*((page as *const AtomicU32).add(16));
        let pid = libc::fork();
        if pid < 0 {
            return out;
        }
        if pid == 0 {
            let mut seen = 0;
            loop {
                let v = ping.load(Ordering::Acquire);
                if v == seen {
                    wait(ping, seen);
                    continue;
                }
                seen = v;
                if v == u32::MAX {
                    libc::_exit(0);
                }
                pong.store(v, Ordering::Release);
                wake(pong);
            }
        }
        let tfd = libc::timerfd_create(libc::CLOCK_MONOTONIC, libc::TFD_CLOEXEC);
        let period = libc::timespec {
            tv_sec: 0,
            tv_nsec: 1_000_000,
        };
        let spec = libc::itimerspec {
            it_interval: period,
            it_value: period,
        };
        libc::timerfd_settime(tfd, 0, &spec, core::ptr::null_mut());
        let mut buf = [0u8; 8];
        for i in 1..=n {
            libc::read(tfd, buf.as_mut_ptr().cast(), 8);
            let start = std::time::Instant::now();
            ping.store(i, Ordering::Release);
            wake(ping);
            loop {
                let v = pong.load(Ordering::Acquire);
                if v == i {
                    break;
                }
                wait(pong, v);
            }
            out.push(start.elapsed().as_nanos() as u64);
        }
        ping.store(u32::MAX, Ordering::Release);
        wake(ping);
        libc::waitpid(pid, core::ptr::null_mut(), 0);
        libc::close(tfd);
        libc::munmap(page, 4096);
    }
    out.sort_unstable();
    out
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` passes nothing: then just build.
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let secs: f64 = std::env::var("GAITMIX_BENCH_S")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(60.0);
    println!(
        "robot -> balancer -> robot round trip, {secs} s at 1 ms, real time (sensors written -> targets read), microseconds"
    );
    println!(
        "{:<28} {:>7} {:>9} {:>9} {:>9} {:>9} {:>8} {:>9} {:>6} {:>5}  load average before -> after",
        "loop", "ticks", "p50", "p99", "p99.9", "max", "missed", "overruns", "held", "fell"
    );
    run("processes (iceoryx2)", "procs", secs, &[]);
    run(
        "one process (direct call)",
        "direct",
        secs,
        &["--inprocess-balancer"],
    );
    let before = loadavg();
    let floor = futex_floor(secs);
    if !floor.is_empty() {
        let q =
            |f: f64| floor[((floor.len() as f64 * f) as usize).min(floor.len() - 1)] as f64 / 1e3;
        println!(
            "{:<28} {:>7} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>8} {:>9} {:>6} {:>5}  {before} -> {}",
            "floor: futex, no work",
            floor.len(),
            q(0.5),
            q(0.99),
            q(0.999),
            q(1.0),
            "-",
            "-",
            "-",
            "-",
            loadavg()
        );
    }
    if std::env::var_os("GAITMIX_BENCH_FIFO").is_some_and(|v| v == "1") {
        // Every node under SCHED_FIFO (priority 80) with its memory locked, as real-time modules
        // run on a robot's computer: `launch --rt-priority` passes it to each node.
        run(
            "processes, SCHED_FIFO 80",
            "procs-fifo",
            secs,
            &["--rt-priority", "80"],
        );
        run(
            "one process, SCHED_FIFO 80",
            "direct-fifo",
            secs,
            &["--inprocess-balancer", "--rt-priority", "80"],
        );
    }
    println!(
        "missed: targets later than the 500 us deadline (the servo held the last ones); overruns: 1 ms timer expirations the robot's loop was late for"
    );
}

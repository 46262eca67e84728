//! The robot → balancer → robot round trip across processes, in real time (`cargo bench --bench
//! ipc_latency`): `gaitmix launch --realtime` walks for 60 s at 1 ms, the robot node timing every
//! tick from writing the sensors to reading the balancer's targets (data through iceoryx2, the
//! two wake-ups through the nodes' futex bells, `gaitmix_ipc::Bell`), beside the same loop with the
//! controller called in the robot's own process (`--inprocess-balancer`). Prints p50, p99, p99.9,
//! max, the deadline misses (targets later than the 500 µs deadline: the servo held the last
//! ones) and the timer overruns, with the machine's load average. Not a test: nothing is
//! asserted. `GAITMIX_BENCH_S=10` runs shorter walks; `GAITMIX_BENCH_FIFO=1` adds a run with
//! every node under SCHED_FIFO (needs root).
//!
//! The machine's floor beside them: two processes that do nothing but wake each other on the
//! same 1 ms timer (no iceoryx2, no controller, no physics), through a futex in shared memory
//! and through a Unix datagram socket pair waited on in epoll (the wake-up path of an iceoryx2
//! event). A round trip of the walk pays two such wake-ups of a sleeping process. And the same
//! ping-pong through iceoryx2 events themselves: the `ipc::Service` the nodes use (its event is
//! a Unix datagram) against a service type whose event is iceoryx2's semaphore (futex) concept,
//! each side in the listener's `blocking_wait`.

use std::process::Command;
use std::time::Duration;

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

/// How the two processes of a floor run wake each other.
#[derive(Clone, Copy)]
enum Wake {
    /// A futex word each way in a shared page.
    Futex,
    /// A Unix datagram socket pair, each side sleeping in epoll and draining its socket after
    /// a wake-up: the path of an iceoryx2 0.10 event on Linux (the notifier sends a datagram,
    /// the listener's fd is in the node's epoll set, `try_wait` drains it).
    Datagram,
}

fn futex_wait(a: &std::sync::atomic::AtomicU32, seen: u32) {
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

fn futex_wake(a: &std::sync::atomic::AtomicU32) {
    // SAFETY: as above; FUTEX_WAKE does not touch the memory.
    unsafe { libc::syscall(libc::SYS_futex, a.as_ptr(), libc::FUTEX_WAKE, 1) };
}

/// A poller on `fd` (the nodes' epoll set).
fn poller_of(fd: i32) -> Option<gaitmix_ipc::Poller> {
    let p = gaitmix_ipc::Poller::new().ok()?;
    p.add(fd, 0).ok()?;
    Some(p)
}

/// Sleeps in the poller until `fd` is readable, then drains it.
fn datagram_wait(p: &mut gaitmix_ipc::Poller, fd: i32) {
    let mut buf = [0u8; 8];
    let _ = p.wait(None);
    // SAFETY: the buffer is ours and as long as passed.
    while unsafe { libc::recv(fd, buf.as_mut_ptr().cast(), 8, libc::MSG_DONTWAIT) } > 0 {}
}

/// The 1 ms clock of a floor or ping-pong run: the robot node's timerfd, slept on in a poller.
struct Ticks {
    timer: gaitmix_ipc::TimerFd,
    poller: gaitmix_ipc::Poller,
}

impl Ticks {
    fn new() -> Option<Self> {
        let timer = gaitmix_ipc::TimerFd::new(Duration::from_millis(1)).ok()?;
        let poller = poller_of(timer.fd())?;
        Some(Ticks { timer, poller })
    }

    /// Blocks until the next tick.
    fn next(&mut self) {
        while self.timer.consume() == 0 {
            let _ = self.poller.wait(Some(Duration::from_millis(5)));
        }
    }
}

fn datagram_send(fd: i32, v: u32) {
    let b = v.to_ne_bytes();
    // SAFETY: `b` is 4 bytes long.
    unsafe { libc::send(fd, b.as_ptr().cast(), 4, 0) };
}

/// The floor: a parent and a forked child wake each other (`wake`), once per 1 ms timerfd
/// tick, for `secs`, and do nothing else. Returns the round trips, ns, sorted.
fn floor(secs: f64, wake: Wake) -> Vec<u64> {
    use std::sync::atomic::{AtomicU32, Ordering};
    let n = (secs * 1000.0) as u32;
    let mut out = Vec::with_capacity(n as usize);
    // SAFETY: an anonymous shared page holding two AtomicU32 (suitably aligned) and a socket
    // pair, made before the fork so both processes have them; the child only touches them and
    // _exits (the parent kills it at the end).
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
        let mut sp = [0i32; 2];
        if libc::socketpair(libc::AF_UNIX, libc::SOCK_DGRAM, 0, sp.as_mut_ptr()) < 0 {
            libc::munmap(page, 4096);
            return out;
        }
        let ping = &*(page as *const AtomicU32);
        let pong = &*((page as *const AtomicU32).add(16));
        let pid = libc::fork();
        if pid < 0 {
            return out;
        }
        if pid == 0 {
            let Some(mut ep) = poller_of(sp[1]) else {
                libc::_exit(1);
            };
            let mut seen = 0;
            loop {
                match wake {
                    Wake::Futex => {
                        let v = ping.load(Ordering::Acquire);
                        if v == seen {
                            futex_wait(ping, seen);
                            continue;
                        }
                        seen = v;
                        pong.store(v, Ordering::Release);
                        futex_wake(pong);
                    }
                    Wake::Datagram => {
                        datagram_wait(&mut ep, sp[1]);
                        datagram_send(sp[1], 0);
                    }
                }
            }
        }
        let (Some(mut ep), Some(mut ticks)) = (poller_of(sp[0]), Ticks::new()) else {
            libc::kill(pid, libc::SIGKILL);
            libc::waitpid(pid, core::ptr::null_mut(), 0);
            return out;
        };
        for i in 1..=n {
            ticks.next();
            let start = std::time::Instant::now();
            match wake {
                Wake::Futex => {
                    ping.store(i, Ordering::Release);
                    futex_wake(ping);
                    loop {
                        let v = pong.load(Ordering::Acquire);
                        if v == i {
                            break;
                        }
                        futex_wait(pong, v);
                    }
                }
                Wake::Datagram => {
                    datagram_send(sp[0], i);
                    datagram_wait(&mut ep, sp[0]);
                }
            }
            out.push(start.elapsed().as_nanos() as u64);
        }
        libc::kill(pid, libc::SIGKILL);
        libc::waitpid(pid, core::ptr::null_mut(), 0);
        for fd in sp {
            libc::close(fd);
        }
        libc::munmap(page, 4096);
    }
    out.sort_unstable();
    out
}

/// An iceoryx2 service type like `ipc::Service`, except for its event: iceoryx2's semaphore
/// (futex in shared memory) concept instead of a Unix datagram (the lever docs/processes.md's
/// *Latency* weighs; here only to measure it).
mod bell {
    use core::fmt::Debug;
    use core::time::Duration;

    use iceoryx2::prelude::*;
    use iceoryx2_bb_elementary_traits::testing::abandonable::Abandonable;
    use iceoryx2_bb_elementary_traits::zero_copy_send::ZeroCopySend;
    use iceoryx2_cal::shm_allocator::bump_allocator::BumpAllocator;
    use iceoryx2_cal::shm_allocator::pool_allocator::PoolAllocator;
    use iceoryx2_cal::{
        arc_sync_policy, bag, dynamic_storage, event, hash, monitoring, reactor,
        resizable_shared_memory, serialize, shared_memory, static_storage, zero_copy_connection,
    };

    /// `ipc::Service` with the semaphore event.
    #[derive(Debug, Clone)]
    pub struct SemService {}

    impl iceoryx2::service::Service for SemService {
        type StaticStorage = static_storage::recommended::Ipc;
        type ConfigSerializer = serialize::recommended::Recommended;
        type PersistentDynamicStorage<T: Debug + Send + Sync + ZeroCopySend + 'static> =
            dynamic_storage::recommended::PersistentIpc<T>;
        type Bag = bag::recommended::Recommended;
        type DynamicStorage<T: Debug + Send + Sync + ZeroCopySend + 'static> =
            dynamic_storage::recommended::Ipc<T>;
        type ServiceNameHasher = hash::recommended::Recommended;
        type SharedMemory = shared_memory::recommended::Ipc<PoolAllocator>;
        type ResizableSharedMemory = resizable_shared_memory::recommended::Ipc<PoolAllocator>;
        type Connection = zero_copy_connection::recommended::Ipc;
        type Event = event::SemaphoreShmCountingBitSet;
        type Monitoring = monitoring::recommended::Ipc;
        type Reactor = reactor::recommended::Ipc;
        type ArcThreadSafetyPolicy<T: Send + Debug + Abandonable> =
            arc_sync_policy::single_threaded::SingleThreaded<T>;
        type BlackboardMgmt<KeyType: Send + Sync + Debug + ZeroCopySend + 'static> =
            dynamic_storage::recommended::Ipc<KeyType>;
        type BlackboardPayload = shared_memory::recommended::Ipc<BumpAllocator>;
        type UniqueId = iceoryx2::unique_id_generator::unique_system_id::UniqueSystemId;
    }

    impl iceoryx2::service::internal::ServiceInternal<SemService> for SemService {}

    const PING: EventId = EventId::new(1);
    const STOP: EventId = EventId::new(2);

    type Ports<S> = (
        iceoryx2::port::listener::Listener<S>,
        iceoryx2::port::notifier::Notifier<S>,
    );

    /// This side's listener (on `listen`) and notifier (on `notify`), services `tag/...`.
    fn ports<S: iceoryx2::service::Service>(
        node: &Node<S>,
        tag: &str,
        listen: &str,
        notify: &str,
    ) -> Option<Ports<S>> {
        let open = |what: &str| {
            let name: ServiceName = format!("gaitmix-bench/{tag}/{what}")
                .as_str()
                .try_into()
                .ok()?;
            node.service_builder(&name).event().open_or_create().ok()
        };
        let (l, n) = (open(listen)?, open(notify)?);
        Some((
            l.listener_builder().create().ok()?,
            n.notifier_builder().create().ok()?,
        ))
    }

    /// The child's side: answers every ping until the stop.
    pub fn pong<S: iceoryx2::service::Service>(tag: &str) {
        let Ok(node) = NodeBuilder::new().create::<S>() else {
            return;
        };
        let Some((listener, notifier)) = ports(&node, tag, "ping", "pong") else {
            return;
        };
        loop {
            let mut stop = false;
            match listener.blocking_wait(|a| stop |= a.id == STOP) {
                Ok(n) if n > 0 && !stop => {
                    let _ = notifier.notify_with_custom_event_id(PING);
                }
                _ => return,
            }
        }
    }

    /// The parent's side: one ping and its answer per 1 ms timerfd tick for `secs`, the child
    /// (this binary again, `--bell-pong KIND TAG`) answering. Round trips, ns, sorted.
    pub fn round_trips<S: iceoryx2::service::Service>(kind: &str, secs: f64) -> Vec<u64> {
        let mut out = Vec::new();
        let tag = format!("{}-{kind}", std::process::id());
        let Ok(node) = NodeBuilder::new().create::<S>() else {
            return out;
        };
        let Some((listener, notifier)) = ports(&node, &tag, "pong", "ping") else {
            return out;
        };
        let Ok(exe) = std::env::current_exe() else {
            return out;
        };
        let Ok(mut child) = std::process::Command::new(exe)
            .args(["--bell-pong", kind, &tag])
            .stderr(std::process::Stdio::null())
            .spawn()
        else {
            return out;
        };
        // The child's listener and notifier connected (a ping before would be lost).
        let t0 = std::time::Instant::now();
        while notifier.notify_with_custom_event_id(PING).map_or(0, |n| n) == 0
            || listener
                .timed_wait(|_| {}, Duration::from_millis(20))
                .map_or(0, |n| n)
                == 0
        {
            if t0.elapsed() > Duration::from_secs(10) {
                let _ = child.kill();
                let _ = child.wait();
                return out;
            }
        }
        let n = (secs * 1000.0) as usize;
        out.reserve(n);
        let Some(mut ticks) = super::Ticks::new() else {
            return out;
        };
        while out.len() < n {
            ticks.next();
            let start = std::time::Instant::now();
            let _ = notifier.notify_with_custom_event_id(PING);
            // A blocking wait: iceoryx2's `timed_wait` on the semaphore event is an adaptive
            // wait (10 000 `sched_yield`s, then sleeps of 100 µs and 10 ms), i.e. polling,
            // which the nodes may not do; its `blocking_wait` is `sem_wait`.
            match listener.blocking_wait(|_| {}) {
                Ok(n) if n > 0 => out.push(start.elapsed().as_nanos() as u64),
                Ok(_) => {}
                Err(_) => break,
            }
        }
        let _ = notifier.notify_with_custom_event_id(STOP);
        let _ = child.wait();
        out.sort_unstable();
        out
    }
}

fn main() {
    // The child of the iceoryx2 event floor.
    let args: Vec<String> = std::env::args().collect();
    if let [_, flag, kind, tag, ..] = args.as_slice()
        && flag == "--bell-pong"
    {
        match kind.as_str() {
            "semaphore" => bell::pong::<bell::SemService>(tag),
            _ => bell::pong::<iceoryx2::prelude::ipc::Service>(tag),
        }
        return;
    }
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
    run("processes (iceoryx2+bells)", "procs", secs, &[]);
    run(
        "one process (direct call)",
        "direct",
        secs,
        &["--inprocess-balancer"],
    );
    for (label, wake) in [
        ("floor: futex, no work", Some(Wake::Futex)),
        ("floor: datagram+epoll", Some(Wake::Datagram)),
        ("iceoryx2 event, ipc", None),
        ("iceoryx2 event, semaphore", None),
    ] {
        let before = loadavg();
        let f = match wake {
            Some(w) => floor(secs, w),
            None if label.contains("semaphore") => {
                bell::round_trips::<bell::SemService>("semaphore", secs)
            }
            None => bell::round_trips::<iceoryx2::prelude::ipc::Service>("ipc", secs),
        };
        if f.is_empty() {
            continue;
        }
        let q = |p: f64| f[((f.len() as f64 * p) as usize).min(f.len() - 1)] as f64 / 1e3;
        println!(
            "{label:<28} {:>7} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>8} {:>9} {:>6} {:>5}  {before} -> {}",
            f.len(),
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

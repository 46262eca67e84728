//! The futex bell: a ring is never lost between a look at the topics and the wait, a wait
//! without a ring times out, another process's ring wakes a sleeper, ringing and waiting
//! allocate nothing, a bad name is refused, and the namespace's purge removes the bell's file.

use std::process::Command;
use std::time::{Duration, Instant};

use gaitmix_ipc::alloc_count::thread_allocs;
use gaitmix_ipc::{Bell, IpcError, Namespace};

#[test]
fn a_ring_after_arming_is_kept_and_no_ring_times_out() {
    let ns = Namespace::for_test("bell").expect("ns");
    {
        let waiter = Bell::open(&ns, "b").expect("bell");
        let ringer = Bell::open(&ns, "b").expect("the same bell, opened again");
        // Rung between the look at the topics (after `arm`) and the wait: the wait returns at
        // once, with true.
        let armed = waiter.arm();
        ringer.ring();
        assert!(
            waiter.wait(armed, Duration::from_secs(10)),
            "the ring is kept"
        );
        // Nothing rang since: false, after the timeout.
        let armed = waiter.arm();
        let t = Instant::now();
        assert!(!waiter.wait(armed, Duration::from_millis(20)), "no ring");
        assert!(
            t.elapsed() >= Duration::from_millis(20),
            "slept to the timeout"
        );
        // Another bell of the namespace is another word.
        let other = Bell::open(&ns, "c").expect("bell");
        let armed = waiter.arm();
        other.ring();
        assert!(!waiter.wait(armed, Duration::from_millis(1)));
        assert!(
            ns.files()
                .iter()
                .any(|f| f.ends_with(format!("{}bell_b", ns.file_prefix())))
        );
    }
    ns.purge_files();
    assert!(ns.files().is_empty(), "the purge removes the bells");
}

#[test]
fn another_process_rings_a_sleeping_waiter_awake() {
    if let Ok(ns) = std::env::var("GAITMIX_BELL_CHILD") {
        // The child: ring the parent's bell after it has gone to sleep.
        let ns = Namespace::new(&ns).expect("ns");
        let bell = Bell::open(&ns, "wake").expect("bell");
        std::thread::sleep(Duration::from_millis(200));
        bell.ring();
        return;
    }
    let ns = Namespace::for_test("bellproc").expect("ns");
    {
        let bell = Bell::open(&ns, "wake").expect("bell");
        let armed = bell.arm();
        let mut child = Command::new(std::env::current_exe().expect("exe"))
            .args([
                "bell::another_process_rings_a_sleeping_waiter_awake",
                "--exact",
                "--nocapture",
            ])
            .env("GAITMIX_BELL_CHILD", ns.as_str())
            .spawn()
            .expect("child");
        let t = Instant::now();
        // Woken by the child's ring (about 200 ms), long before the 30 s timeout.
        let mut rang = false;
        while !rang && t.elapsed() < Duration::from_secs(30) {
            rang = bell.wait(armed, Duration::from_secs(30));
        }
        assert!(rang, "the child's ring woke the wait");
        assert!(
            t.elapsed() < Duration::from_secs(20),
            "woken after {:?}",
            t.elapsed()
        );
        assert!(child.wait().expect("child").success());
    }
    ns.purge_files();
}

#[test]
fn ringing_and_waiting_allocate_nothing() {
    let ns = Namespace::for_test("bellalloc").expect("ns");
    {
        let a = Bell::open(&ns, "a").expect("bell");
        let b = Bell::open(&ns, "a").expect("bell");
        let before = thread_allocs();
        let mut rang = 0;
        for _ in 0..10_000 {
            let armed = a.arm();
            b.ring();
            rang += usize::from(a.wait(armed, Duration::from_millis(100)));
        }
        let armed = a.arm();
        rang += usize::from(a.wait(armed, Duration::ZERO));
        assert_eq!(thread_allocs() - before, 0, "allocations");
        assert_eq!(rang, 10_000, "every ring seen, the timed-out wait not");
    }
    ns.purge_files();
}

#[test]
fn a_bell_name_that_is_not_a_plain_word_is_refused() {
    let ns = Namespace::for_test("bellname").expect("ns");
    for bad in ["", "../x", "a/b", "a b"] {
        match Bell::open(&ns, bad) {
            Err(IpcError::Op { .. }) => {}
            other => panic!("{bad:?}: {other:?}"),
        }
    }
    ns.purge_files();
}

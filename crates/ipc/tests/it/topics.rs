//! The transport: latest values, streams in order with losses counted, a writer killed by SIGKILL
//! replaced on another lane, namespaces that never mix, and no heap allocation per message.

use std::process::Command;
use std::time::Duration;

use gaitmix_ipc::alloc_count::thread_allocs;
use gaitmix_ipc::msg::{Header, JointTargetsMsg, ReferenceMsg, SensorsMsg};
use gaitmix_ipc::topic::{
    JointTargetsReader, JointTargetsWriter, RING, ReferenceStreamReader, ReferenceStreamWriter,
    SensorsReader, SensorsWriter,
};
use gaitmix_ipc::{Ipc, Namespace, Poller};

fn sensors(seq: u64) -> SensorsMsg {
    let mut m = SensorsMsg::zeroed();
    m.header = Header {
        seq,
        stamp_ns: seq * 1_000_000,
    };
    m.q[0] = seq as f64;
    m
}

fn reference(seq: u64) -> ReferenceMsg {
    ReferenceMsg {
        header: Header {
            seq,
            stamp_ns: seq * 1_000_000,
        },
        t: seq as f64 * 1e-3,
        ..ReferenceMsg::default()
    }
}

#[test]
fn a_latest_value_topic_gives_the_newest_message_once() {
    let ns = Namespace::for_test("latest").expect("ns");
    {
        let ipc = Ipc::new(&ns, "test").expect("node");
        let mut w = SensorsWriter::open(&ipc, "sensors").expect("writer");
        let mut r = SensorsReader::open(&ipc, "sensors").expect("reader");
        assert_eq!(r.take(), None, "nothing before the first write");
        w.write(&sensors(1)).expect("write");
        w.write(&sensors(2)).expect("write");
        assert_eq!(r.take().map(|m| m.header.seq), Some(2), "the newest");
        assert_eq!(r.take(), None, "only once");
        assert_eq!(r.peek().map(|m| m.q[0]), Some(2.0), "peek still sees it");
        assert_eq!(r.writers(), 1);
        assert!(
            r.drain_events().expect("events") >= 1,
            "each write woke the reader"
        );
    }
    ns.purge_files();
}

#[test]
fn a_stream_gives_every_message_in_order_and_counts_what_was_overwritten() {
    let ns = Namespace::for_test("stream").expect("ns");
    {
        let ipc = Ipc::new(&ns, "test").expect("node");
        let mut w = ReferenceStreamWriter::open(&ipc, "reference").expect("writer");
        let mut r = ReferenceStreamReader::open(&ipc, "reference").expect("reader");
        for k in 0..10 {
            w.push(&reference(k)).expect("push");
        }
        let got: Vec<u64> = std::iter::from_fn(|| r.next())
            .map(|m| m.header.seq)
            .collect();
        assert_eq!(got, (0..10).collect::<Vec<_>>());
        // More than a ring's worth before the reader looks: the oldest are lost, and counted.
        for k in 10..(10 + RING as u64 + 20) {
            w.push(&reference(k)).expect("push");
        }
        let got: Vec<u64> = std::iter::from_fn(|| r.next())
            .map(|m| m.header.seq)
            .collect();
        assert_eq!(got.len() as u64 + r.lost(), RING as u64 + 20);
        assert_eq!(r.lost(), 20);
        assert_eq!(got.first(), Some(&30));
        assert_eq!(got.last(), Some(&(9 + RING as u64 + 20)));
        assert_eq!(r.position(), w.count());
    }
    ns.purge_files();
}

#[test]
fn two_namespaces_never_mix() {
    let (a, b) = (
        Namespace::for_test("mix-a").expect("ns"),
        Namespace::for_test("mix-b").expect("ns"),
    );
    {
        let ia = Ipc::new(&a, "test").expect("node");
        let ib = Ipc::new(&b, "test").expect("node");
        let mut wa = SensorsWriter::open(&ia, "sensors").expect("writer");
        let mut rb = SensorsReader::open(&ib, "sensors").expect("reader");
        wa.write(&sensors(7)).expect("write");
        assert_eq!(rb.take(), None);
        assert_eq!(rb.writers(), 0);
        assert!(
            a.files()
                .iter()
                .all(|f| f.to_string_lossy().contains("gx_mix-a-"))
        );
    }
    a.purge_files();
    b.purge_files();
    assert!(a.files().is_empty(), "purged");
}

/// The child of `a_writer_killed_by_sigkill_is_replaced_on_another_lane`: writes and waits.
#[test]
fn child_writer_that_gets_killed() {
    let Ok(ns) = std::env::var("GAITMIX_IPC_CHILD_NS") else {
        return;
    };
    let ns = Namespace::new(&ns).expect("ns");
    let ipc = Ipc::new(&ns, "child").expect("node");
    let mut w = JointTargetsWriter::open(&ipc, "targets").expect("writer");
    let mut m = JointTargetsMsg::zeroed();
    m.header.seq = 1;
    w.write(&m).expect("write");
    std::thread::sleep(Duration::from_secs(60));
}

#[test]
fn a_writer_killed_by_sigkill_is_replaced_on_another_lane() {
    let ns = Namespace::for_test("killed").expect("ns");
    {
        let ipc = Ipc::new(&ns, "test").expect("node");
        let mut r = JointTargetsReader::open(&ipc, "targets").expect("reader");
        let mut child = Command::new(std::env::current_exe().expect("test binary"))
            .args([
                "--exact",
                "topics::child_writer_that_gets_killed",
                "--nocapture",
            ])
            .env("GAITMIX_IPC_CHILD_NS", ns.as_str())
            .spawn()
            .expect("child");
        let mut first = None;
        for _ in 0..5000 {
            first = r.take();
            if first.is_some() {
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        assert_eq!(first.map(|m| m.header.seq), Some(1), "the child wrote");
        child.kill().expect("SIGKILL");
        let _ = child.wait();
        // The dead writer still counts until someone cleans up; a new node does.
        let ipc2 = Ipc::new(&ns, "restarted").expect("node");
        ipc2.cleanup();
        assert_eq!(r.writers(), 0, "the killed writer is cleaned up");
        let mut w = JointTargetsWriter::open(&ipc2, "targets").expect("a new writer gets a lane");
        let mut m = JointTargetsMsg::zeroed();
        m.header.seq = 2;
        w.write(&m).expect("write");
        assert_eq!(
            r.take().map(|m| m.header.seq),
            Some(2),
            "the reader follows the new writer"
        );
        assert_eq!(r.writers(), 1);
    }
    ns.purge_files();
}

#[test]
fn sending_receiving_and_waking_allocate_nothing() {
    let ns = Namespace::for_test("alloc").expect("ns");
    {
        let ipc = Ipc::new(&ns, "test").expect("node");
        let mut ws = SensorsWriter::open(&ipc, "sensors").expect("writer");
        let mut rs = SensorsReader::open(&ipc, "sensors").expect("reader");
        let mut wr = ReferenceStreamWriter::open(&ipc, "reference").expect("writer");
        let mut rr = ReferenceStreamReader::open(&ipc, "reference").expect("reader");
        let mut poller = Poller::new().expect("poller");
        poller.add(rs.fd(), 0).expect("add");
        poller.add(rr.fd(), 1).expect("add");
        let mut n = 0u64;
        let mut one_round = |k: u64| {
            ws.write(&sensors(k)).expect("write");
            wr.push(&reference(k)).expect("push");
            let ready = poller.wait(Some(Duration::from_millis(100))).expect("wait");
            assert!(ready >= 1);
            rs.drain_events().expect("drain");
            rr.drain_events().expect("drain");
            n += rs.take().map_or(0, |m| m.header.seq);
            for m in rr.by_ref() {
                n += m.header.seq;
            }
        };
        for k in 0..100 {
            one_round(k);
        }
        let before = thread_allocs();
        for k in 100..10_100 {
            one_round(k);
        }
        let allocs = thread_allocs() - before;
        assert_eq!(allocs, 0, "{allocs} allocations in 10 000 rounds");
        assert!(n > 0);
    }
    ns.purge_files();
}

/// Overwrites every blackboard data file of `ns` with `fill(i)` for byte `i`, keeping its length
/// (what another process with write access to `/dev/shm` could do mid-run).
fn overwrite_boards(ns: &Namespace, fill: &dyn Fn(usize) -> u8) -> usize {
    let boards: Vec<_> = ns
        .files()
        .into_iter()
        .filter(|f| f.to_string_lossy().ends_with(".blackboard_data"))
        .collect();
    for f in &boards {
        let len = std::fs::metadata(f).expect("size").len() as usize;
        let bytes: Vec<u8> = (0..len).map(fill).collect();
        std::fs::write(f, bytes).expect("overwrite");
    }
    boards.len()
}

/// A seeded byte stream (xorshift64*), the same on every run.
fn garbage(i: usize) -> u8 {
    let mut x = (i as u64).wrapping_add(0x9E37_79B9_7F4A_7C15);
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    (x.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 56) as u8
}

#[test]
fn slots_changed_in_shared_memory_are_refused_counted_and_the_writers_next_message_read() {
    let ns = Namespace::for_test("corrupt").expect("ns");
    {
        let ipc = Ipc::new(&ns, "test").expect("node");
        let mut w = SensorsWriter::open(&ipc, "sensors").expect("writer");
        let mut r = SensorsReader::open(&ipc, "sensors").expect("reader");
        w.write(&sensors(1)).expect("write");
        assert_eq!(r.take().map(|m| m.header.seq), Some(1));
        assert_eq!(r.corrupt(), 0, "an intact topic has nothing refused");
        assert_eq!(overwrite_boards(&ns, &garbage), 1, "one board");
        // All four lanes are garbage now: none is read as a message, each is counted.
        assert_eq!(r.peek(), None, "garbage is not a message");
        assert_eq!(r.corrupt(), 4, "four lanes refused");
        w.write(&sensors(2)).expect("write");
        assert_eq!(
            r.take().map(|m| m.header.seq),
            Some(2),
            "the writer's next message is read"
        );
        // A zeroed board reads as never written: nothing, and nothing counted.
        let before = r.corrupt();
        overwrite_boards(&ns, &|_| 0);
        assert_eq!(r.peek(), None);
        assert_eq!(
            r.corrupt(),
            before,
            "zeros are an unwritten lane, not corruption"
        );
        w.write(&sensors(3)).expect("write");
        assert_eq!(r.take().map(|m| m.header.seq), Some(3));
    }
    ns.purge_files();
    let ns = Namespace::for_test("corrupt-stream").expect("ns");
    {
        let ipc = Ipc::new(&ns, "test").expect("node");
        let mut w = ReferenceStreamWriter::open(&ipc, "reference").expect("writer");
        let mut r = ReferenceStreamReader::open(&ipc, "reference").expect("reader");
        for k in 1..=3 {
            w.push(&reference(k)).expect("push");
        }
        assert_eq!(r.next().map(|m| m.header.seq), Some(1));
        // Messages 2 and 3 pushed but not read when the board is overwritten: lost, counted;
        // the heads of all four lanes refused; the next push is read.
        assert_eq!(overwrite_boards(&ns, &garbage), 1);
        assert_eq!(r.next(), None, "garbage is not a message");
        assert_eq!(r.corrupt(), 4, "four heads refused");
        w.push(&reference(4)).expect("push");
        let got: Vec<u64> = std::iter::from_fn(|| r.next())
            .map(|m| m.header.seq)
            .collect();
        assert_eq!(got, vec![4], "only the message written after the garbage");
        assert_eq!(r.lost(), 2, "messages 2 and 3 lost");
        assert_eq!(r.position(), w.count());
    }
    ns.purge_files();
}

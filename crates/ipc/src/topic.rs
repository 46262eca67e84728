//! Topics: how a message crosses between processes without a heap allocation.
//!
//! Every topic is two iceoryx2 services of one name (`gaitmix/<ns>/<topic>`):
//!
//! * a **blackboard** holding the data. iceoryx2's publish-subscribe send allocates one `Rc` per
//!   loaned sample in 0.10; a blackboard entry is updated in place
//!   (`EntryHandleMut::update_with_copy`, a lock-free single-producer cell in shared memory) and
//!   read by copy, neither of which allocates;
//! * an **event** service for the wake-ups: the writer notifies after each update, readers wait
//!   on their listener's file descriptor (with [`crate::Poller`]). The 1 ms round trip's two
//!   waits (the balancer's, the real-time robot's) are on [`crate::Bell`]s instead.
//!
//! Two kinds, as concrete types per message (the macro at the bottom; iceoryx2's generics are
//! instantiated here, once, and never in a crate that uses these):
//!
//! * **latest value** (`*Writer` / `*Reader`): the newest message wins. Right for the periodic
//!   state (sensors, targets, the body reference) and for request/answer exchanges, where a
//!   reader waits for the message whose sequence number it expects;
//! * **stream** (`*StreamWriter` / `*StreamReader`): a ring of [`RING`] messages and a head, for
//!   what must arrive complete and in order (step events, log frames). A reader that falls more
//!   than [`RING`] behind loses the oldest and counts them.
//!
//! **Lanes.** A blackboard entry has one producer for its lifetime, and a writer killed by
//! SIGKILL never gives its entries back. So each topic has [`LANES`] lanes (one entry, or one
//! ring and head, each): a writer takes the first free lane, stamps every slot with its writer
//! id (CLOCK_MONOTONIC at its start: a restarted writer's is larger), and a reader follows the
//! lane of the newest writer. A topic's writer can therefore be restarted `LANES − 1` times
//! after a kill within one run (a clean exit frees its lane).

use core::fmt::Debug;

use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::{Notifier, NotifierNotifyError};
use iceoryx2::port::reader::{EntryHandle, Reader};
use iceoryx2::port::writer::{EntryHandleMut, Writer};
use iceoryx2::prelude::*;
use iceoryx2::service::builder::blackboard::{BlackboardCreateError, BlackboardOpenError};
use iceoryx2::service::port_factory::blackboard::PortFactory as BlackboardFactory;
use iceoryx2::service::port_factory::event::PortFactory as EventFactory;

use crate::error::{IpcError, Op};
use crate::ns::Ipc;
use crate::{Svc, clock};

/// Lanes per topic (see the module docs).
pub const LANES: usize = 4;
/// Messages in a stream's ring.
pub const RING: usize = 64;
/// Readers per topic (blackboard readers, event listeners).
pub const MAX_READERS: usize = 8;
/// Nodes per service.
pub const MAX_NODES: usize = 16;

/// Attribute every gaitmix service carries; a process of another schema fails to open it.
pub const SCHEMA_KEY: &str = "gaitmix.schema";
/// The schema version (the message layouts and wake-ups of this build; 2: the round trip's
/// [`crate::Bell`]s; 3: every slot and stream head sealed with its check, [`seal`]).
pub const SCHEMA_VERSION: &str = "3";

/// The event id of "new data".
const DATA: EventId = EventId::new(1);

/// The slot of a blackboard entry: the writer's id, its message counter, its check, the message.
pub(crate) trait SlotType: Copy + Debug + ZeroCopySend + 'static {
    type Msg: Copy + Debug;
    fn new(writer: u64, count: u64, msg: Self::Msg) -> Self;
    fn writer(&self) -> u64;
    fn count(&self) -> u64;
    fn msg(&self) -> &Self::Msg;
    /// The slot's check matches its writer, counter and message ([`seal`]).
    fn intact(&self) -> bool;
}

/// The check of a slot or a stream head: XXH3-64 of `payload` (the message's bytes; empty for a
/// head) with the XXH3-64 of `writer` and `count` (16 bytes, little-endian) as its seed.
///
/// Shared memory is input from other processes: anything with write access to `/dev/shm` can
/// change a slot under its reader. A reader takes a slot only when its check matches, so zeroed,
/// truncated-and-regrown or random bytes are refused (and counted) instead of read as a message
/// or followed as a writer's lane. Not a defence against a writer that forges checks.
pub fn seal(writer: u64, count: u64, payload: &[u8]) -> u64 {
    let mut key = [0u8; 16];
    key[..8].copy_from_slice(&writer.to_le_bytes());
    key[8..].copy_from_slice(&count.to_le_bytes());
    xxhash_rust::xxh3::xxh3_64_with_seed(payload, xxhash_rust::xxh3::xxh3_64(&key))
}

/// The bytes of a message, for [`seal`].
fn bytes_of<M: Copy>(msg: &M) -> &[u8] {
    // SAFETY: every message is `#[repr(C)]` plain data whose fields fill it with no hidden
    // padding (explicit `_pad*` fields: `crates/ipc/tests/it/layout.rs` checks each type), so
    // every byte is initialised; the slice lives as long as the borrow of `msg`.
    unsafe { core::slice::from_raw_parts((msg as *const M).cast::<u8>(), size_of::<M>()) }
}

/// A stream's head: `[writer id, messages written, check]` (the check [`seal`] of the two with
/// no payload).
type Head = [u64; 3];

fn head(writer: u64, count: u64) -> Head {
    [writer, count, seal(writer, count, &[])]
}

fn head_intact(h: &Head) -> bool {
    h[2] == seal(h[0], h[1], &[])
}

fn attributes() -> Result<(AttributeSpecifier, AttributeVerifier), IpcError> {
    let key: iceoryx2::service::attribute::AttributeKey = SCHEMA_KEY
        .try_into()
        .map_err(|_| IpcError::op(Op::Name, "schema key"))?;
    let value: iceoryx2::service::attribute::AttributeValue = SCHEMA_VERSION
        .try_into()
        .map_err(|_| IpcError::op(Op::Name, "schema value"))?;
    let spec = AttributeSpecifier::new()
        .define(&key, &value)
        .map_err(|e| IpcError::op_from(Op::Name, "", e))?;
    let verify = AttributeVerifier::new()
        .require(&key, &value)
        .map_err(|e| IpcError::op_from(Op::Name, "", e))?;
    Ok((spec, verify))
}

/// The blackboard and event services of one topic.
struct Services {
    name: String,
    board: BlackboardFactory<Svc, u64>,
    event: EventFactory<Svc>,
}

/// A board reader and, for a woken reader, its listener.
type ReaderPorts = (Reader<Svc, u64>, Option<Listener<Svc>>);

impl Services {
    /// Opens (or creates, with `define` adding every entry) both services of `topic`.
    fn open(
        ipc: &Ipc,
        topic: &str,
        define: &dyn Fn(
            iceoryx2::service::builder::blackboard::Creator<u64, Svc>,
        ) -> iceoryx2::service::builder::blackboard::Creator<u64, Svc>,
    ) -> Result<Self, IpcError> {
        let name = ipc.namespace().service(topic)?;
        let (spec, verify) = attributes()?;
        let text = name.to_string();
        // Open, or create when nobody has yet; two processes racing to create retry.
        let mut board = None;
        for _ in 0..200 {
            match ipc
                .node()
                .service_builder(&name)
                .blackboard_opener::<u64>()
                .max_readers(MAX_READERS)
                .max_nodes(MAX_NODES)
                .open_with_attributes(&verify)
            {
                Ok(b) => {
                    board = Some(b);
                    break;
                }
                Err(BlackboardOpenError::DoesNotExist)
                | Err(BlackboardOpenError::IsMarkedForDestruction)
                | Err(BlackboardOpenError::ServiceInCorruptedState) => {}
                Err(e) => return Err(IpcError::op_from(Op::OpenService, text.to_string(), e)),
            }
            let creator = ipc
                .node()
                .service_builder(&name)
                .blackboard_creator::<u64>()
                .max_readers(MAX_READERS)
                .max_nodes(MAX_NODES);
            match define(creator).create_with_attributes(&spec) {
                Ok(b) => {
                    board = Some(b);
                    break;
                }
                Err(BlackboardCreateError::AlreadyExists)
                | Err(BlackboardCreateError::IsBeingCreatedByAnotherInstance) => {}
                Err(e) => return Err(IpcError::op_from(Op::OpenService, text.to_string(), e)),
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        let board =
            board.ok_or_else(|| IpcError::op(Op::OpenService, format!("{text}: contended")))?;
        let event = ipc
            .node()
            .service_builder(&name)
            .event()
            .max_notifiers(LANES)
            .max_listeners(MAX_READERS)
            .max_nodes(MAX_NODES)
            .event_id_max_value(4)
            .open_or_create_with_attributes(&verify)
            .map_err(|e| IpcError::op_from(Op::OpenService, format!("{text} (event)"), e))?;
        Ok(Services {
            name: text,
            board,
            event,
        })
    }

    fn notifier(&self) -> Result<Notifier<Svc>, IpcError> {
        self.event
            .notifier_builder()
            .default_event_id(DATA)
            .create()
            .map_err(|e| IpcError::op_from(Op::CreatePort, format!("{} notifier", self.name), e))
    }

    fn listener(&self) -> Result<Listener<Svc>, IpcError> {
        self.event
            .listener_builder()
            .create()
            .map_err(|e| IpcError::op_from(Op::CreatePort, format!("{} listener", self.name), e))
    }

    fn writers(&self) -> usize {
        self.event.dynamic_config().number_of_notifiers()
    }

    /// A reader of the board and, when `woken`, a listener for its updates, the listener
    /// first: no update after it can go unnoticed.
    fn reader(&self, woken: bool) -> Result<ReaderPorts, IpcError> {
        let listener = if woken { Some(self.listener()?) } else { None };
        let reader =
            self.board.reader_builder().create().map_err(|e| {
                IpcError::op_from(Op::CreatePort, format!("{} reader", self.name), e)
            })?;
        Ok((reader, listener))
    }
}

fn notify(n: &Notifier<Svc>, name: &str) -> Result<(), IpcError> {
    match n.notify() {
        Ok(_) | Err(NotifierNotifyError::MissedDeadline) => Ok(()),
        Err(e) => Err(IpcError::op_from(Op::Notify, name.to_string(), e)),
    }
}

/// Consumes the listener's pending wake-ups (the fd is level-triggered); returns how many.
fn drain(l: &Listener<Svc>, name: &str) -> Result<u64, IpcError> {
    let mut n = 0;
    l.try_wait(|a| n += a.count)
        .map_err(|e| IpcError::op_from(Op::Wait, name.to_string(), e))?;
    Ok(n)
}

fn fd(l: &Listener<Svc>) -> i32 {
    // SAFETY: the number is only registered with an epoll set while the listener lives.
    unsafe { l.file_descriptor().native_handle() }
}

/// The methods every reader of a topic has over its services and its listener (`services`,
/// `listener` fields): consume the wake-ups, the listener's fd (−1 without one), the writers.
macro_rules! woken_reader {
    () => {
        pub(crate) fn drain_events(&self) -> Result<u64, IpcError> {
            match &self.listener {
                Some(l) => drain(l, &self.services.name),
                None => Ok(0),
            }
        }

        pub(crate) fn fd(&self) -> i32 {
            self.listener.as_ref().map_or(-1, fd)
        }

        pub(crate) fn writers(&self) -> usize {
            self.services.writers()
        }
    };
}

/// The writing side of a latest-value topic.
pub(crate) struct LatestWriter<S: SlotType> {
    services: Services,
    _writer: Writer<Svc, u64>,
    entry: EntryHandleMut<Svc, u64, S>,
    notifier: Notifier<Svc>,
    id: u64,
    count: u64,
}

fn latest_define<S: SlotType + Default>(
    c: iceoryx2::service::builder::blackboard::Creator<u64, Svc>,
) -> iceoryx2::service::builder::blackboard::Creator<u64, Svc> {
    let mut c = c;
    for lane in 0..LANES as u64 {
        c = c.add::<S>(lane, S::default());
    }
    c
}

impl<S: SlotType + Default> LatestWriter<S> {
    pub(crate) fn open(ipc: &Ipc, topic: &str) -> Result<Self, IpcError> {
        let services = Services::open(ipc, topic, &latest_define::<S>)?;
        let writer = services.board.writer_builder().create().map_err(|e| {
            IpcError::op_from(
                Op::CreatePort,
                format!("{} writer (is another writer running?)", services.name),
                e,
            )
        })?;
        let mut entry = None;
        for lane in 0..LANES as u64 {
            if let Ok(e) = writer.entry::<S>(&lane) {
                entry = Some(e);
                break;
            }
        }
        let entry = entry.ok_or_else(|| IpcError::NoFreeLane(services.name.clone()))?;
        let notifier = services.notifier()?;
        Ok(LatestWriter {
            services,
            _writer: writer,
            entry,
            notifier,
            id: clock::writer_id(),
            count: 0,
        })
    }

    pub(crate) fn write(&mut self, msg: &S::Msg) -> Result<(), IpcError> {
        self.count += 1;
        self.entry
            .update_with_copy(S::new(self.id, self.count, *msg));
        notify(&self.notifier, &self.services.name)
    }

    pub(crate) fn readers(&self) -> usize {
        self.services.event.dynamic_config().number_of_listeners()
    }
}

/// The reading side of a latest-value topic.
pub(crate) struct LatestReader<S: SlotType> {
    services: Services,
    _reader: Reader<Svc, u64>,
    entries: Vec<EntryHandle<Svc, u64, S>>,
    listener: Option<Listener<Svc>>,
    seen: (u64, u64),
    /// Slots read whose check failed ([`seal`]).
    corrupt: core::cell::Cell<u64>,
}

impl<S: SlotType + Default> LatestReader<S> {
    /// `woken`: with a listener (a reader that waits for updates); without, it only looks.
    pub(crate) fn open(ipc: &Ipc, topic: &str, woken: bool) -> Result<Self, IpcError> {
        let services = Services::open(ipc, topic, &latest_define::<S>)?;
        let (reader, listener) = services.reader(woken)?;
        let mut entries = Vec::with_capacity(LANES);
        for lane in 0..LANES as u64 {
            entries.push(reader.entry::<S>(&lane).map_err(|e| {
                IpcError::op_from(Op::CreatePort, format!("{} entry", services.name), e)
            })?);
        }
        Ok(LatestReader {
            services,
            _reader: reader,
            entries,
            listener,
            seen: (0, 0),
            corrupt: core::cell::Cell::new(0),
        })
    }

    /// The newest slot over all lanes (`None` before any write).
    fn newest(&self) -> Option<S> {
        let mut best: Option<S> = None;
        for e in &self.entries {
            let s = *e.get();
            if s.count() == 0 && s.writer() == 0 {
                // Never written (the lane's initial value).
                continue;
            }
            if !s.intact() {
                self.corrupt.set(self.corrupt.get() + 1);
                continue;
            }
            if s.count() > 0
                && best.is_none_or(|b| (s.writer(), s.count()) > (b.writer(), b.count()))
            {
                best = Some(s);
            }
        }
        best
    }

    /// The newest message if it is new since the last `take`.
    pub(crate) fn take(&mut self) -> Option<S::Msg> {
        let s = self.newest()?;
        let key = (s.writer(), s.count());
        if key == self.seen {
            return None;
        }
        self.seen = key;
        Some(*s.msg())
    }

    /// The newest message, new or not.
    pub(crate) fn peek(&self) -> Option<S::Msg> {
        self.newest().map(|s| *s.msg())
    }

    pub(crate) fn corrupt(&self) -> u64 {
        self.corrupt.get()
    }

    woken_reader!();
}

fn stream_define<S: SlotType + Default>(
    c: iceoryx2::service::builder::blackboard::Creator<u64, Svc>,
) -> iceoryx2::service::builder::blackboard::Creator<u64, Svc> {
    let mut c = c;
    for lane in 0..LANES as u64 {
        let base = lane * (RING as u64 + 1);
        c = c.add::<Head>(base, [0, 0, 0]);
        for i in 0..RING as u64 {
            c = c.add::<S>(base + 1 + i, S::default());
        }
    }
    c
}

/// The writing side of a stream.
pub(crate) struct StreamWriter<S: SlotType> {
    services: Services,
    _writer: Writer<Svc, u64>,
    head: EntryHandleMut<Svc, u64, Head>,
    ring: Vec<EntryHandleMut<Svc, u64, S>>,
    notifier: Notifier<Svc>,
    id: u64,
    count: u64,
}

impl<S: SlotType + Default> StreamWriter<S> {
    pub(crate) fn open(ipc: &Ipc, topic: &str) -> Result<Self, IpcError> {
        let services = Services::open(ipc, topic, &stream_define::<S>)?;
        let writer = services.board.writer_builder().create().map_err(|e| {
            IpcError::op_from(
                Op::CreatePort,
                format!("{} writer (is another writer running?)", services.name),
                e,
            )
        })?;
        let mut taken = None;
        for lane in 0..LANES as u64 {
            let base = lane * (RING as u64 + 1);
            let Ok(head) = writer.entry::<Head>(&base) else {
                continue;
            };
            let mut ring = Vec::with_capacity(RING);
            for i in 0..RING as u64 {
                ring.push(writer.entry::<S>(&(base + 1 + i)).map_err(|e| {
                    IpcError::op_from(Op::CreatePort, format!("{} ring", services.name), e)
                })?);
            }
            taken = Some((head, ring));
            break;
        }
        let (head, ring) = taken.ok_or_else(|| IpcError::NoFreeLane(services.name.clone()))?;
        let notifier = services.notifier()?;
        Ok(StreamWriter {
            services,
            _writer: writer,
            head,
            ring,
            notifier,
            id: clock::writer_id(),
            count: 0,
        })
    }

    pub(crate) fn push(&mut self, msg: &S::Msg) -> Result<(), IpcError> {
        self.count += 1;
        let i = ((self.count - 1) % RING as u64) as usize;
        self.ring[i].update_with_copy(S::new(self.id, self.count, *msg));
        self.head.update_with_copy(head(self.id, self.count));
        notify(&self.notifier, &self.services.name)
    }

    pub(crate) fn count(&self) -> u64 {
        self.count
    }

    pub(crate) fn readers(&self) -> usize {
        self.services.event.dynamic_config().number_of_listeners()
    }
}

/// The reading side of a stream.
pub(crate) struct StreamReader<S: SlotType> {
    services: Services,
    _reader: Reader<Svc, u64>,
    heads: Vec<EntryHandle<Svc, u64, Head>>,
    rings: Vec<Vec<EntryHandle<Svc, u64, S>>>,
    listener: Option<Listener<Svc>>,
    writer: u64,
    lane: usize,
    next: u64,
    lost: u64,
    corrupt: u64,
}

impl<S: SlotType + Default> StreamReader<S> {
    /// `woken`: with a listener (a reader that waits for messages); without, it only looks.
    pub(crate) fn open(ipc: &Ipc, topic: &str, woken: bool) -> Result<Self, IpcError> {
        let services = Services::open(ipc, topic, &stream_define::<S>)?;
        let (reader, listener) = services.reader(woken)?;
        let mut heads = Vec::with_capacity(LANES);
        let mut rings = Vec::with_capacity(LANES);
        let err = |e| IpcError::op_from(Op::CreatePort, format!("{} entry", services.name), e);
        for lane in 0..LANES as u64 {
            let base = lane * (RING as u64 + 1);
            heads.push(reader.entry::<Head>(&base).map_err(err)?);
            let mut ring = Vec::with_capacity(RING);
            for i in 0..RING as u64 {
                ring.push(reader.entry::<S>(&(base + 1 + i)).map_err(err)?);
            }
            rings.push(ring);
        }
        Ok(StreamReader {
            services,
            _reader: reader,
            heads,
            rings,
            listener,
            writer: 0,
            lane: 0,
            next: 1,
            lost: 0,
            corrupt: 0,
        })
    }

    /// The next message in order, if any. A newer writer (a restart) restarts the stream at its
    /// first message still in the ring.
    pub(crate) fn next(&mut self) -> Option<S::Msg> {
        // The lane of the newest writer.
        let mut best: Option<(usize, Head)> = None;
        for (lane, h) in self.heads.iter().enumerate() {
            let head = *h.get();
            if head == [0, 0, 0] {
                // Never written.
                continue;
            }
            if !head_intact(&head) {
                self.corrupt += 1;
                continue;
            }
            if head[1] > 0 && best.is_none_or(|(_, b)| head[0] > b[0]) {
                best = Some((lane, head));
            }
        }
        let (lane, head) = best?;
        if head[0] != self.writer {
            self.writer = head[0];
            self.lane = lane;
            self.next = head[1].saturating_sub(RING as u64 - 1).max(1);
        }
        let ring = &self.rings[self.lane];
        while self.next <= head[1] {
            let s = *ring[((self.next - 1) % RING as u64) as usize].get();
            if !s.intact() {
                // Changed under the stream (not by its writer): that message is lost.
                self.corrupt += 1;
                self.lost += 1;
                self.next += 1;
                continue;
            }
            if s.writer() == self.writer && s.count() == self.next {
                self.next += 1;
                return Some(*s.msg());
            }
            if s.writer() == self.writer && s.count() > self.next {
                // Overwritten before we read it.
                let oldest = s.count().saturating_sub(RING as u64 - 1).max(self.next + 1);
                self.lost += oldest - self.next;
                self.next = oldest;
                continue;
            }
            // Not yet visible (cannot happen after the head); try again later.
            return None;
        }
        None
    }

    pub(crate) fn lost(&self) -> u64 {
        self.lost
    }

    pub(crate) fn corrupt(&self) -> u64 {
        self.corrupt
    }

    pub(crate) fn position(&self) -> u64 {
        self.next - 1
    }

    woken_reader!();
}

/// Generates, for one message type, its blackboard slot (with a cross-language type name) and
/// the concrete, non-generic writer and reader types of a latest-value topic or a stream.
macro_rules! slot {
    ($slot:ident, $msg:ty, $name:literal) => {
        #[doc = concat!("The blackboard slot of [`", stringify!($msg), "`]: writer id, counter, message (`docs/ipc.md`).")]
        #[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
        #[repr(C)]
        #[type_name($name)]
        pub struct $slot {
            /// The writer's id (CLOCK_MONOTONIC ns at its start).
            pub writer: u64,
            /// The writer's message counter (1, 2, …; 0: never written).
            pub count: u64,
            /// [`seal`] of `writer`, `count` and the message's bytes.
            pub check: u64,
            /// The message.
            pub msg: $msg,
        }

        impl SlotType for $slot {
            type Msg = $msg;
            fn new(writer: u64, count: u64, msg: $msg) -> Self {
                let check = seal(writer, count, bytes_of(&msg));
                $slot {
                    writer,
                    count,
                    check,
                    msg,
                }
            }
            fn intact(&self) -> bool {
                self.check == seal(self.writer, self.count, bytes_of(&self.msg))
            }
            fn writer(&self) -> u64 {
                self.writer
            }
            fn count(&self) -> u64 {
                self.count
            }
            fn msg(&self) -> &$msg {
                &self.msg
            }
        }
    };
}

/// The public wake-up methods of a reader type (a newtype over an inner reader), woken by
/// `$on` ("a write", "a push").
macro_rules! reader_wakeups {
    ($on:literal) => {
        /// Consumes the pending wake-ups (after every wake-up of a poller).
        pub fn drain_events(&self) -> Result<u64, IpcError> {
            self.0.drain_events()
        }
        #[doc = concat!("The file descriptor that becomes readable on ", $on, " (for [`crate::Poller`]).")]
        pub fn fd(&self) -> i32 {
            self.0.fd()
        }
        /// Writers registered (a killed one counts until [`Ipc::cleanup`] removed it).
        pub fn writers(&self) -> usize {
            self.0.writers()
        }
    };
}

macro_rules! latest {
    ($slot:ident, $writer:ident, $reader:ident, $msg:ty) => {
        #[doc = concat!("Writes [`", stringify!($msg), "`] on a latest-value topic (no allocation).")]
        pub struct $writer(LatestWriter<$slot>);

        impl $writer {
            /// Opens the topic (creating it if needed) and takes a free lane.
            pub fn open(ipc: &Ipc, topic: &str) -> Result<Self, IpcError> {
                LatestWriter::open(ipc, topic).map($writer)
            }
            /// Replaces the topic's value and wakes the readers.
            pub fn write(&mut self, msg: &$msg) -> Result<(), IpcError> {
                self.0.write(msg)
            }
            /// Readers connected (their listeners).
            pub fn readers(&self) -> usize {
                self.0.readers()
            }
        }

        #[doc = concat!("Reads [`", stringify!($msg), "`] from a latest-value topic (no allocation).")]
        pub struct $reader(LatestReader<$slot>);

        impl $reader {
            /// Opens the topic (creating it if needed), woken by every write.
            pub fn open(ipc: &Ipc, topic: &str) -> Result<Self, IpcError> {
                LatestReader::open(ipc, topic, true).map($reader)
            }
            /// Opens the topic without a listener: the reader only looks ([`Self::take`],
            /// [`Self::peek`]) and costs the writer no wake-up (`fd` is −1).
            pub fn open_unwoken(ipc: &Ipc, topic: &str) -> Result<Self, IpcError> {
                LatestReader::open(ipc, topic, false).map($reader)
            }
            /// The newest message, if it is new since the last call.
            pub fn take(&mut self) -> Option<$msg> {
                self.0.take()
            }
            /// The newest message, new or not.
            pub fn peek(&self) -> Option<$msg> {
                self.0.peek()
            }
            /// Slots refused because their check did not match (changed in shared memory by
            /// something other than their writer), counted at every read.
            pub fn corrupt(&self) -> u64 {
                self.0.corrupt()
            }
            reader_wakeups!("a write");
        }
    };
}

macro_rules! stream {
    ($slot:ident, $writer:ident, $reader:ident, $msg:ty) => {
        #[doc = concat!("Appends [`", stringify!($msg), "`] to a stream (no allocation).")]
        pub struct $writer(StreamWriter<$slot>);

        impl $writer {
            /// Opens the stream (creating it if needed) and takes a free lane.
            pub fn open(ipc: &Ipc, topic: &str) -> Result<Self, IpcError> {
                StreamWriter::open(ipc, topic).map($writer)
            }
            /// Appends a message and wakes the readers.
            pub fn push(&mut self, msg: &$msg) -> Result<(), IpcError> {
                self.0.push(msg)
            }
            /// Messages pushed so far.
            pub fn count(&self) -> u64 {
                self.0.count()
            }
            /// Readers connected (their listeners).
            pub fn readers(&self) -> usize {
                self.0.readers()
            }
        }

        #[doc = concat!("Reads [`", stringify!($msg), "`] from a stream, in order (no allocation).")]
        ///
        /// As an [`Iterator`], `next()` gives the next message that has come, and `None` until
        /// another does (the iterator is not fused).
        pub struct $reader(StreamReader<$slot>);

        impl Iterator for $reader {
            type Item = $msg;
            /// The next message in order, if one has come.
            fn next(&mut self) -> Option<$msg> {
                self.0.next()
            }
        }

        impl $reader {
            /// Opens the stream (creating it if needed), woken by every push.
            pub fn open(ipc: &Ipc, topic: &str) -> Result<Self, IpcError> {
                StreamReader::open(ipc, topic, true).map($reader)
            }
            /// Opens the stream without a listener: the reader only looks ([`Self::next`]) and
            /// costs the writer no wake-up (`fd` is −1).
            pub fn open_unwoken(ipc: &Ipc, topic: &str) -> Result<Self, IpcError> {
                StreamReader::open(ipc, topic, false).map($reader)
            }
            /// Messages overwritten before they were read, or refused as corrupt.
            pub fn lost(&self) -> u64 {
                self.0.lost()
            }
            /// Heads and slots refused because their check did not match (changed in shared
            /// memory by something other than their writer).
            pub fn corrupt(&self) -> u64 {
                self.0.corrupt()
            }
            /// The writer's counter of the last message read or lost (its `count()` then).
            pub fn position(&self) -> u64 {
                self.0.position()
            }
            reader_wakeups!("a push");
        }
    };
}

use crate::msg::*;

slot!(InputSlot, InputMsg, "gaitmix.Input/v1");
slot!(FootprintSlot, FootprintMsg, "gaitmix.Footprint/v1");
slot!(CommandQuerySlot, CommandQueryMsg, "gaitmix.CommandQuery/v1");
slot!(StepRequestSlot, StepRequestMsg, "gaitmix.StepRequest/v1");
slot!(MixedStepSlot, MixedStepMsg, "gaitmix.MixedStep/v1");
slot!(ReferenceSlot, ReferenceMsg, "gaitmix.Reference/v1");
slot!(SensorsSlot, SensorsMsg, "gaitmix.Sensors/v1");
slot!(TickSlot, TickMsg, "gaitmix.Tick/v1");
slot!(JointTargetsSlot, JointTargetsMsg, "gaitmix.JointTargets/v1");
slot!(StepEventSlot, StepEventMsg, "gaitmix.StepEvent/v1");
slot!(FrameSlot, FrameMsg, "gaitmix.Frame/v1");
slot!(LoggerStatusSlot, LoggerStatusMsg, "gaitmix.LoggerStatus/v1");

latest!(InputSlot, InputWriter, InputReader, InputMsg);
latest!(
    FootprintSlot,
    FootprintWriter,
    FootprintReader,
    FootprintMsg
);
latest!(
    CommandQuerySlot,
    CommandQueryWriter,
    CommandQueryReader,
    CommandQueryMsg
);
latest!(
    StepRequestSlot,
    StepRequestWriter,
    StepRequestReader,
    StepRequestMsg
);
latest!(
    MixedStepSlot,
    MixedStepWriter,
    MixedStepReader,
    MixedStepMsg
);
stream!(
    ReferenceSlot,
    ReferenceStreamWriter,
    ReferenceStreamReader,
    ReferenceMsg
);
latest!(SensorsSlot, SensorsWriter, SensorsReader, SensorsMsg);
latest!(TickSlot, TickWriter, TickReader, TickMsg);
latest!(
    JointTargetsSlot,
    JointTargetsWriter,
    JointTargetsReader,
    JointTargetsMsg
);
latest!(
    LoggerStatusSlot,
    LoggerStatusWriter,
    LoggerStatusReader,
    LoggerStatusMsg
);
stream!(
    StepEventSlot,
    StepEventStreamWriter,
    StepEventStreamReader,
    StepEventMsg
);
stream!(FrameSlot, FrameStreamWriter, FrameStreamReader, FrameMsg);

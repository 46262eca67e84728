//! The logger node: the run's MCAP log, written from the robot's step events and frames through
//! the same functions as the one-process loop ([`write_step_event`], [`write_frame`]), so the two
//! logs hold the same messages. Step events and frames are written in tick order (a tick's events
//! before its frame), the chunk flushed after each step start: a killed logger leaves a file
//! readable up to its last step. A logger that joins a run in progress (a restart) starts a new
//! file beside the first: `walk.mcap` → `walk.t12345ms.mcap`.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::time::Duration;

use gaitmix_core::load::LoadedRobot;
use gaitmix_ipc::msg::{FrameMsg, Header, LoggerStatusMsg, StepEventMsg, event};
use gaitmix_ipc::topic::{
    FrameStreamReader, LoggerStatusWriter, SensorsReader, StepEventStreamReader,
};
use gaitmix_ipc::{Ipc, topics, wire};
use gaitmix_sim::book::write_step_event;
use gaitmix_sim::evaluate::{FrameParts, write_frame};
use gaitmix_sim::log::{McapLog, Pose3, Tee};

use crate::{Counters, NodeError, NodeOptions, RunWatch, Status, Waiter};

/// The logger as a process.
pub struct LoggerNode<'r> {
    _ipc: Ipc,
    robot: &'r LoadedRobot,
    /// The file, if the log has one (a logger may feed only the live view).
    path: Option<PathBuf>,
    log: Option<McapLog<BufWriter<File>>>,
    link_names: Vec<String>,
    frames: FrameStreamReader,
    events: StepEventStreamReader,
    sensors: SensorsReader,
    status_out: LoggerStatusWriter,
    waiter: Waiter,
    watch: RunWatch,
    status: Status,
    pending_event: Option<StepEventMsg>,
    pending_frame: Option<FrameMsg>,
    status_seq: u64,
    written: u64,
    /// What it counted.
    pub counters: Counters,
}

/// The file a logger writes for `path`: `path` itself, or beside it when it joins a run that is
/// under way at `t_ms` (a restarted logger does not overwrite the first file).
pub fn log_path(path: &Path, joined_at_ms: Option<u64>) -> PathBuf {
    match joined_at_ms {
        None => path.to_path_buf(),
        Some(ms) => {
            let stem = path
                .file_stem()
                .map_or("log".into(), |s| s.to_string_lossy().to_string());
            path.with_file_name(format!("{stem}.t{ms}ms.mcap"))
        }
    }
}

impl<'r> LoggerNode<'r> {
    /// Opens the topics of `opts.ns` and creates the log for `robot` at `path` (see [`log_path`]).
    pub fn new(opts: &NodeOptions, robot: &'r LoadedRobot, path: &Path) -> Result<Self, NodeError> {
        LoggerNode::with_tee(opts, robot, Some(path), None)
    }

    /// [`LoggerNode::new`] with every message also given to `tee` (the live view), or to `tee`
    /// only when `path` is `None`. With neither there is nothing to log: [`NodeError::NoOutput`].
    pub fn with_tee(
        opts: &NodeOptions,
        robot: &'r LoadedRobot,
        path: Option<&Path>,
        tee: Option<Box<dyn Tee>>,
    ) -> Result<Self, NodeError> {
        if path.is_none() && tee.is_none() {
            return Err(NodeError::NoOutput);
        }
        let ipc = Ipc::new(&opts.ns, "logger")?;
        let frames = FrameStreamReader::open(&ipc, topics::FRAMES)?;
        let events = StepEventStreamReader::open(&ipc, topics::STEP_EVENTS)?;
        let sensors = SensorsReader::open_unwoken(&ipc, topics::SENSORS)?;
        let status_out = LoggerStatusWriter::open(&ipc, topics::LOGGER)?;
        let waiter = Waiter::new(&[frames.fd(), events.fd()])?;
        let joined = sensors
            .peek()
            .filter(|s| s.end == 0 && s.header.seq > 0)
            .map(|s| s.header.stamp_ns / 1_000_000);
        let path = path.map(|p| log_path(p, joined));
        let m = &robot.model;
        let log = McapLog::for_robot(path.as_deref(), robot, tee)?;
        Ok(LoggerNode {
            _ipc: ipc,
            robot,
            path,
            log: Some(log),
            link_names: m.links().map(|l| l.name.to_string()).collect(),
            frames,
            events,
            sensors,
            status_out,
            waiter,
            watch: RunWatch::new(),
            status: Status::new(opts.status_every),
            pending_event: None,
            pending_frame: None,
            status_seq: 0,
            written: 0,
            counters: Counters::default(),
        })
    }

    /// The file being written, if any.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// Writes everything that has come, in tick order.
    fn write_pending(&mut self) -> Result<bool, NodeError> {
        let mut wrote = false;
        loop {
            if self.pending_event.is_none() {
                self.pending_event = self.events.next();
            }
            if self.pending_frame.is_none() {
                self.pending_frame = self.frames.next();
            }
            let event_first = match (&self.pending_event, &self.pending_frame) {
                (None, None) => return Ok(wrote),
                (Some(_), None) => true,
                (None, Some(_)) => false,
                (Some(e), Some(f)) => e.header.stamp_ns <= f.header.stamp_ns,
            };
            if event_first {
                if let Some(e) = self.pending_event.take() {
                    self.write_event(&e)?;
                }
            } else if let Some(f) = self.pending_frame.take() {
                self.write_frame(&f)?;
            }
            wrote = true;
        }
    }

    fn write_event(&mut self, e: &StepEventMsg) -> Result<(), NodeError> {
        let Some(log) = self.log.as_mut() else {
            return Ok(());
        };
        let achieved = match e.event {
            event::STARTED | event::MOVED => None,
            event::LANDED => Some(e.achieved),
            event::REJECTED => {
                // A refused footprint, as the one-process loop logs it.
                let (Ok(error), Ok(foot)) = (
                    wire::step_error_of(e.error, e.error_values),
                    wire::side_of("foot", e.foot),
                ) else {
                    self.counters.refused += 1;
                    return Ok(());
                };
                log.refused_event(
                    e.t,
                    e.index as usize,
                    gaitmix_sim::book::foot_name(foot),
                    e.commanded,
                    &error.to_string(),
                )?;
                self.counters.handled += 1;
                return Ok(());
            }
            _ => {
                self.counters.refused += 1;
                return Ok(());
            }
        };
        let (Ok(Some(kind)), Ok(foot)) =
            (wire::kind_of("kind", e.kind), wire::side_of("foot", e.foot))
        else {
            self.counters.refused += 1;
            return Ok(());
        };
        write_step_event(
            log,
            e.t,
            e.index as usize,
            kind,
            foot,
            e.commanded,
            achieved,
        )?;
        self.counters.handled += 1;
        Ok(())
    }

    fn write_frame(&mut self, f: &FrameMsg) -> Result<(), NodeError> {
        let m = &self.robot.model;
        let Some(log) = self.log.as_mut() else {
            return Ok(());
        };
        if f.n_links as usize != m.n_links()
            || f.n_q as usize != m.n_q()
            || f.n_polygon as usize > f.polygon.len()
            || f.has_zmp_measured > 1
        {
            self.counters.refused += 1;
            return Ok(());
        }
        let pose = |p: &[f64; 7]| Pose3 {
            position: [p[0], p[1], p[2]],
            orientation: [p[3], p[4], p[5], p[6]],
        };
        let links: Vec<Pose3> = f.links[..m.n_links()].iter().map(pose).collect();
        let parts = FrameParts {
            t: f.t,
            links: &links,
            joint_angles: &f.q[..m.n_q()],
            joint_targets: &f.targets[..m.n_q()],
            torso: pose(&f.torso),
            zmp_reference: f.zmp_reference,
            zmp_measured: (f.has_zmp_measured == 1).then_some(f.zmp_measured),
            polygon: &f.polygon[..f.n_polygon as usize],
        };
        write_frame(log, &self.link_names, &self.robot.joint_names, &parts)?;
        self.counters.handled += 1;
        Ok(())
    }

    fn publish(&mut self, finished: bool, stamp_ns: u64) -> Result<(), NodeError> {
        self.status_seq += 1;
        self.status_out.write(&LoggerStatusMsg {
            header: Header {
                seq: self.status_seq,
                stamp_ns,
            },
            frames: self.frames.position(),
            events: self.events.position(),
            lost: self.frames.lost() + self.events.lost(),
            messages: self.log.as_ref().map_or(0, |l| l.message_count()),
            finished: u8::from(finished),
            _pad: [0; 7],
        })?;
        Ok(())
    }

    /// Waits up to `timeout` and writes what came. False once the run has ended (the file is
    /// then finished) or a signal arrived.
    pub fn step(&mut self, timeout: Duration) -> Result<bool, NodeError> {
        self.waiter.wait(timeout)?;
        self.frames.drain_events()?;
        self.events.drain_events()?;
        self.sensors.drain_events()?;
        let ended = self.sensors.peek().is_some_and(|s| self.watch.ended(&s));
        if self.write_pending()? {
            let stamp = self.frames.position();
            self.publish(false, stamp)?;
        }
        if self.status.due() {
            gaitmix_ipc::say!(
                "[logger] {}: {} messages, {} lost, {} refused",
                self.path
                    .as_deref()
                    .map_or("live view".into(), Path::to_string_lossy),
                self.log.as_ref().map_or(0, |l| l.message_count()),
                self.frames.lost() + self.events.lost(),
                self.counters.refused
            );
        }
        if ended || gaitmix_ipc::signal::stop_requested() {
            self.finish()?;
            return Ok(false);
        }
        Ok(true)
    }

    /// Writes what is left, finishes the file (summary and footer) and says so.
    pub fn finish(&mut self) -> Result<u64, NodeError> {
        self.write_pending()?;
        if let Some(l) = self.log.take() {
            self.written = l.message_count();
            l.close()?;
        }
        self.publish(true, 0)?;
        Ok(self.written)
    }

    /// Logs until the run ends or a signal arrives; returns the messages written.
    pub fn run(&mut self) -> Result<u64, NodeError> {
        // Each round marks progress for the stuck-loop watchdog (`gaitmix node`).
        while {
            gaitmix_ipc::signal::progress();
            self.step(Duration::from_millis(100))?
        } {}
        Ok(self.written)
    }
}

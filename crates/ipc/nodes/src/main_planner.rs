//! The main planner node: answers the generator's command queries from its [`Script`]
//! ([`Script::command`]: the footprint at the queried position, or the input vector in force at the
//! queried time). It holds nothing but the script, so a restarted main planner answers as the old
//! one would.

use std::time::Duration;

use gaitmix_ipc::msg::{FootprintMsg, Header, InputMsg};
use gaitmix_ipc::topic::{CommandQueryReader, FootprintWriter, InputWriter, SensorsReader};
use gaitmix_ipc::{Ipc, topics, wire};
use gaitmix_mixer::main_planner::{Command, Script};

use crate::{Counters, NodeError, NodeOptions, RunWatch, Status, Waiter};

/// The main planner as a process.
pub struct MainPlannerNode<'s> {
    ipc: Ipc,
    script: Script<'s>,
    last_t: f64,
    queries: CommandQueryReader,
    footprint: FootprintWriter,
    input: InputWriter,
    sensors: SensorsReader,
    waiter: Waiter,
    watch: RunWatch,
    status: Status,
    /// What it counted.
    pub counters: Counters,
}

impl<'s> MainPlannerNode<'s> {
    /// Opens the topics of `opts.ns` for `script`.
    pub fn new(opts: &NodeOptions, script: Script<'s>) -> Result<Self, NodeError> {
        let ipc = Ipc::new(&opts.ns, "main-planner")?;
        let queries = CommandQueryReader::open(&ipc, topics::COMMAND_QUERY)?;
        let footprint = FootprintWriter::open(&ipc, topics::FOOTPRINT)?;
        let input = InputWriter::open(&ipc, topics::INPUT)?;
        let sensors = SensorsReader::open_unwoken(&ipc, topics::SENSORS)?;
        let waiter = Waiter::new(&[queries.fd()])?;
        Ok(MainPlannerNode {
            ipc,
            last_t: script.last_input_time(),
            script,
            queries,
            footprint,
            input,
            sensors,
            waiter,
            watch: RunWatch::new(),
            status: Status::new(opts.status_every),
            counters: Counters::default(),
        })
    }

    /// Waits up to `timeout` for a query and answers it. False once the run has ended or a
    /// signal arrived.
    pub fn step(&mut self, timeout: Duration) -> Result<bool, NodeError> {
        let woken = self.waiter.wait(timeout)?;
        self.queries.drain_events()?;
        let query = self.queries.take();
        self.waiter.note(woken, query.is_some());
        if let Some(q) = query {
            if q.t.is_finite() && q.cursor <= usize::MAX as u64 {
                self.answer(&q.header, q.cursor as usize, q.t)?;
                self.counters.handled += 1;
            } else {
                self.counters.refused += 1;
            }
        }
        if self.status.due() {
            gaitmix_ipc::say!(
                "[main-planner] {} queries answered, {} refused",
                self.counters.handled,
                self.counters.refused
            );
        }
        let ended = self.sensors.peek().is_some_and(|s| self.watch.ended(&s));
        Ok(!ended && !gaitmix_ipc::signal::stop_requested())
    }

    fn answer(&mut self, h: &Header, cursor: usize, t: f64) -> Result<(), NodeError> {
        let header = Header {
            seq: h.seq,
            stamp_ns: h.stamp_ns,
        };
        let done = u8::from(self.script.played(cursor, t, self.last_t));
        match self.script.command(cursor, t) {
            Command::Footprint {
                at,
                footprint,
                clamp,
                step_time,
            } => self.footprint.write(&FootprintMsg {
                header,
                at: at as u64,
                footprint: wire::footprint(&footprint),
                clamp: u8::from(clamp),
                end: 0,
                has_step_time: u8::from(step_time.is_some()),
                _pad: [0; 5],
                step_time: step_time.unwrap_or(0.0),
            })?,
            Command::End => self.footprint.write(&FootprintMsg {
                header,
                at: cursor as u64,
                end: 1,
                ..FootprintMsg::default()
            })?,
            Command::Input(i) => self.input.write(&InputMsg {
                header,
                forward: i.forward,
                sideward: i.sideward,
                turn: i.turn,
                done,
                _pad: [0; 7],
            })?,
        }
        Ok(())
    }

    /// Answers queries until the run ends or a signal arrives.
    pub fn run(&mut self) -> Result<Counters, NodeError> {
        // Each round marks progress for the stuck-loop watchdog (`gaitmix node`).
        while {
            gaitmix_ipc::signal::progress();
            self.step(Duration::from_millis(100))?
        } {}
        let _ = &self.ipc;
        Ok(self.counters)
    }
}

//! The sequence manager node: [`SequenceManager`](gaitmix_mixer::sequence::SequenceManager) on the robot's clock (the `tick` topic). It runs
//! one tick ahead of the robot: when the robot steps tick `k` it computes tick `k + 1` and appends
//! its body reference to the `reference` stream, so the balancer finds the reference of a tick
//! ready when that tick's sensors come (the robot → balancer → robot round trip has no third hop,
//! and the sequence manager works while the robot's physics step runs).
//!
//! From 100 ms before a step's end it requests the next step from the generator, with the state
//! to plan from; in lockstep it waits for the answer before its next tick (a step answered at tick
//! `k` is played from tick `k + 1`, as in one process). With no generator, or a main planner gone,
//! nothing is queued and it plays the stopping step it holds
//! ([`gaitmix_mixer::sequence::SequenceManager::stopping`]).
//!
//! It holds a [`Walker`] (the sequence manager with a generator for the state, the stopping steps
//! and mid-step moves) whose steps come planned from the generator node
//! ([`Walker::push_planned`]), so push stepping runs here as in one process ([`PushStepping`]): it
//! decides each tick on the torso's lean the robot's clock carries, moves the next footprint in
//! the request and the step being played on its own.

use std::time::Duration;

use gaitmix_core::load::LoadedRobot;
use gaitmix_core::model::Side;
use gaitmix_ipc::msg::{
    Header, MixedStepMsg, ReferenceMsg, StepMsg, StepRequestMsg, outcome, ref_flags,
};
use gaitmix_ipc::topic::{MixedStepReader, ReferenceStreamWriter, StepRequestWriter, TickReader};
use gaitmix_ipc::{Bell, Ipc, WireError, bells, topics, wire};
use gaitmix_mixer::capture::{CaptureParams, PushStepping};
use gaitmix_mixer::mix::Patterns;
use gaitmix_mixer::walker::Walker;

use crate::{
    Counters, NodeError, NodeOptions, RunWatch, Status, Timing, Wait, Waiter, alive, period_ns,
    wait_for,
};

/// The sequence manager as a process.
pub struct SequenceNode<'a> {
    ipc: Ipc,
    walker: Walker<'a>,
    stepping: PushStepping,
    clock: TickReader,
    requests: StepRequestWriter,
    answers: MixedStepReader,
    refs: ReferenceStreamWriter,
    /// Rung after each reference: the balancer waits on it.
    balancer_bell: Bell,
    waiter: Waiter,
    answer_waiter: Waiter,
    basis: u64,
    cursor: u64,
    done: bool,
    no_command: bool,
    request_seq: u64,
    /// Real time: since when the last request has had no answer.
    pending_since: Option<std::time::Instant>,
    next_tick: u64,
    dt_ns: u64,
    timing: Timing,
    liveness: Duration,
    peer_timeout: Duration,
    watch: RunWatch,
    status: Status,
    /// What it counted.
    pub counters: Counters,
    /// Steps queued.
    pub queued: u64,
    /// Requests left without a step because no generator answered.
    pub unanswered: u64,
}

impl<'a> SequenceNode<'a> {
    /// Opens the topics of `opts.ns`; the robot at rest at the origin with the `first` foot to
    /// swing first, the pattern library `library` and its pace families `paces` (as
    /// `Walker::from_paces`), push stepping with `capture`.
    pub fn new(
        opts: &NodeOptions,
        robot: &LoadedRobot,
        library: &'a [u8],
        paces: &[&'a [u8]],
        first: Side,
        capture: CaptureParams,
    ) -> Result<Self, NodeError> {
        let walker = Walker::from_paces(library, paces, &robot.model, first)?;
        let dt = walker.dt();
        let ipc = Ipc::new(&opts.ns, "sequence-manager")?;
        let clock = TickReader::open(&ipc, topics::TICK)?;
        let requests = StepRequestWriter::open(&ipc, topics::STEP_REQUEST)?;
        let answers = MixedStepReader::open(&ipc, topics::MIXED_STEP)?;
        let refs = ReferenceStreamWriter::open(&ipc, topics::REFERENCE)?;
        let balancer_bell = Bell::open(&opts.ns, bells::BALANCER)?;
        let waiter = Waiter::new(&[clock.fd(), answers.fd()])?;
        let answer_waiter = Waiter::new(&[answers.fd()])?;
        Ok(SequenceNode {
            ipc,
            walker,
            stepping: PushStepping::new(capture),
            clock,
            requests,
            answers,
            refs,
            balancer_bell,
            waiter,
            answer_waiter,
            basis: 1,
            cursor: 0,
            done: false,
            no_command: false,
            request_seq: 0,
            pending_since: None,
            next_tick: 0,
            dt_ns: period_ns(dt),
            timing: opts.timing,
            liveness: opts.liveness,
            peer_timeout: opts.peer_timeout,
            watch: RunWatch::new(),
            status: Status::new(opts.status_every),
            counters: Counters::default(),
            queued: 0,
            unanswered: 0,
        })
    }

    fn patterns(&self) -> &Patterns<'a> {
        self.walker.patterns()
    }

    /// In lockstep, waits until a generator is there (so the first request is answered as in
    /// one process), then computes and publishes tick 0.
    pub fn start(&mut self) -> Result<bool, NodeError> {
        if self.timing == Timing::Lockstep {
            let mut status = Status::new(Some(Duration::from_secs(2)));
            while self.answers.writers() == 0 {
                gaitmix_ipc::signal::progress();
                if gaitmix_ipc::signal::stop_requested() {
                    return Ok(false);
                }
                if status.due() {
                    gaitmix_ipc::say!("[sequence-manager] waiting for the generator");
                }
                std::thread::sleep(Duration::from_millis(5));
            }
        }
        self.compute_tick()?;
        Ok(true)
    }

    /// Waits up to `timeout` for the robot's sensors (and, in real time, answers) and runs the
    /// ticks they call for. False once the run has ended or a signal arrived.
    pub fn step(&mut self, timeout: Duration) -> Result<bool, NodeError> {
        let woken = self.waiter.wait(timeout)?;
        self.clock.drain_events()?;
        self.answers.drain_events()?;
        if self.timing == Timing::RealTime {
            if let Some(a) = self.answers.take() {
                self.pending_since = None;
                self.apply(&a);
            } else if self
                .pending_since
                .is_some_and(|t| t.elapsed() > self.liveness)
            {
                // Unanswered: is there a generator at all? (a fault path: cleans dead nodes)
                self.pending_since = None;
                if !alive(&self.ipc, &|| self.answers.writers(), true) {
                    self.no_command = true;
                    self.unanswered += 1;
                }
            }
        }
        let tick = self.clock.take();
        self.waiter.note(woken, tick.is_some());
        if let Some(s) = tick {
            if s.end == 1 && self.watch.run == Some(s.run) {
                return Ok(false);
            }
            if s.end == 0 {
                self.watch.run = Some(s.run);
            }
            if s.header.stamp_ns != s.header.seq.saturating_mul(self.dt_ns) {
                self.counters.refused += 1;
            } else {
                self.counters.handled += 1;
                // Push stepping decides the next tick on the lean the controller read on this
                // one.
                self.stepping.observe((s.has_lean == 1).then_some(s.lean));
                // One tick ahead of the robot; after a gap (real time) catch up.
                while self.next_tick <= s.header.seq + 1 {
                    self.compute_tick()?;
                }
            }
        }
        if self.status.due() {
            gaitmix_ipc::say!(
                "[sequence-manager] tick {}, {} steps queued, {} refused, {} requests unanswered",
                self.next_tick,
                self.queued,
                self.counters.refused,
                self.unanswered
            );
        }
        Ok(!gaitmix_ipc::signal::stop_requested())
    }

    fn compute_tick(&mut self) -> Result<(), NodeError> {
        let j = self.next_tick;
        self.next_tick += 1;
        let tick = self.walker.tick();
        if tick.fallback.is_some() {
            // A stopping step started on its own: the generator continues from after it.
            self.basis += 1;
        }
        let stamp_ns = j.saturating_mul(self.dt_ns);
        if self.walker.wants_step(&tick) {
            self.request_seq += 1;
            let seq = self.request_seq;
            let shift = self.stepping.next_shift(&self.walker, &tick);
            self.requests.write(&StepRequestMsg {
                header: Header { seq, stamp_ns },
                tick: j,
                t: tick.t,
                basis: self.basis,
                cursor: self.cursor,
                state: wire::gen_state(self.walker.state()),
                has_shift: u8::from(shift.is_some()),
                _pad: [0; 7],
                shift: shift.unwrap_or_default(),
            })?;
            if self.timing == Timing::RealTime {
                self.pending_since
                    .get_or_insert_with(std::time::Instant::now);
            } else {
                let got = wait_for(
                    &self.ipc,
                    &mut self.answer_waiter,
                    self.liveness,
                    self.peer_timeout,
                    &mut self.answers,
                    &mut |a| a.take().filter(|a| a.header.seq == seq),
                )?;
                match got {
                    Wait::Got(a) => self.apply(&a),
                    Wait::Gone | Wait::Stopped => {
                        self.unanswered += 1;
                        self.counters.peer_lost += 1;
                        self.no_command = true;
                    }
                }
            }
        }
        // The step being played moved to catch a push (the robot books it anew).
        let moved = self.stepping.on_tick(&mut self.walker, &tick).is_some();
        let at_rest = tick.kind.is_none();
        let mut flags = 0;
        if moved {
            flags |= ref_flags::MOVED;
            // The state to plan from has changed: an answer to a request made before (real
            // time: still on its way) is refused by its basis and asked again.
            self.basis += 1;
        }
        if tick.step_started {
            flags |= ref_flags::STEP_STARTED;
        }
        if tick.request_next {
            flags |= ref_flags::REQUEST_NEXT;
        }
        if tick.stopping {
            flags |= ref_flags::STOPPING;
        }
        if self.done && at_rest && self.walker.queued() == 0 {
            flags |= ref_flags::FINISHED;
        }
        if at_rest && (self.no_command || self.answers.writers() == 0) {
            flags |= ref_flags::STRANDED;
        }
        let step = self
            .walker
            .current()
            .map_or(StepMsg::default(), |s| wire::step(&s));
        self.refs.push(&ReferenceMsg {
            header: Header { seq: j, stamp_ns },
            t: tick.t,
            body: wire::body(&tick.sample),
            index: tick.index as u64,
            steps_started: tick.steps_started as u64,
            flags,
            _pad: [0; 7],
            step,
        })?;
        self.balancer_bell.ring();
        Ok(())
    }

    /// Takes an answer of the generator, or refuses it (counted): garbled, or planned from a
    /// state that is no longer the one to plan from.
    fn apply(&mut self, a: &MixedStepMsg) {
        match self.check(a) {
            Ok(()) => self.counters.handled += 1,
            Err(_) => self.counters.refused += 1,
        }
    }

    fn check(&mut self, a: &MixedStepMsg) -> Result<(), WireError> {
        if a.basis != self.basis {
            return Err(WireError::Sequence {
                got: a.basis,
                expected: self.basis,
            });
        }
        match a.outcome {
            outcome::STEP => {
                let step = wire::step_of(&a.step, self.patterns())?;
                let stopping = wire::stopping_of(&a.stopping, self.patterns())?;
                let after = wire::gen_state_of(&a.after)?;
                let step_time = match a.has_step_time {
                    0 => None,
                    1 if a.step_time.is_finite() => Some(a.step_time),
                    _ => return Err(WireError::BadStep("step_time")),
                };
                self.walker
                    .push_planned(step, stopping, after, step_time)
                    .map_err(|_| WireError::BadStep("queue full"))?;
                self.queued += 1;
                self.basis += 1;
                self.cursor = a.cursor;
                self.done = false;
                self.no_command = false;
            }
            outcome::NONE => {
                self.cursor = a.cursor;
                self.done = a.done == 1;
                self.no_command = false;
            }
            outcome::NO_COMMAND => {
                self.no_command = true;
                self.unanswered += 1;
            }
            c => {
                return Err(WireError::BadCode {
                    field: "outcome",
                    code: c as u64,
                });
            }
        }
        Ok(())
    }

    /// Runs until the run ends or a signal arrives.
    pub fn run(&mut self) -> Result<Counters, NodeError> {
        if !self.start()? {
            return Ok(self.counters);
        }
        // Each round marks progress for the stuck-loop watchdog (`gaitmix node`).
        while {
            gaitmix_ipc::signal::progress();
            self.step(Duration::from_millis(100))?
        } {}
        Ok(self.counters)
    }
}

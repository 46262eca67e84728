//! The generator node: the step planner and the walking pattern generator. On each step request
//! of the sequence manager it asks the main planner for the command at the request's script
//! position and time, plans from the state the request carries ([`Generator::plan_from`],
//! [`plan_step`]) and answers with the mixed step, the stopping steps after it and the state after
//! it ([`respond`], the same logic as in one process). It keeps no state between requests: a
//! restarted generator answers the next request as the old one would.
//!
//! A request that carries a move (push stepping in the sequence manager:
//! [`gaitmix_mixer::capture::PushStepping::next_shift`]) has its footprint moved as in one process
//! ([`Capturing`]), and the answer says so.
//!
//! No main planner (dead, or never started): the answer is "no command", and the sequence manager
//! plays its stopping step.

use std::time::Duration;

use gaitmix_core::load::LoadedRobot;
use gaitmix_core::model::Side;
use gaitmix_core::pose::GroundPose;
use gaitmix_ipc::msg::{
    CommandQueryMsg, Header, MixedStepMsg, StepEventMsg, StepRequestMsg, event, outcome,
};
use gaitmix_ipc::topic::{
    CommandQueryWriter, FootprintReader, InputReader, MixedStepWriter, SensorsReader,
    StepEventStreamWriter, StepRequestReader,
};
use gaitmix_ipc::{Ipc, topics, wire};
use gaitmix_mixer::capture::{CaptureParams, Capturing, quick_step_time};
use gaitmix_mixer::footprint::{Footprint, StepError};
use gaitmix_mixer::generator::{Clamp, GenState, Generator};
use gaitmix_mixer::main_planner::{Command, PlannerEvent, StepSink, respond};
use gaitmix_mixer::planner::{Cadence, Input, plan_step};
use gaitmix_mixer::step::Step;

use crate::{Counters, NodeError, NodeOptions, RunWatch, Status, Wait, Waiter, wait_for};

/// The generator planning from a request's state.
struct Planning<'g, 'a> {
    g: &'g Generator<'a>,
    state: GenState,
    after: Option<GenState>,
    /// The step time the step was planned with.
    step_time: Option<f64>,
}

impl StepSink for Planning<'_, '_> {
    fn clamp(&self, fp: &Footprint) -> (Footprint, Clamp) {
        self.g.clamp(fp)
    }
    fn plan(&self, input: &Input) -> Option<Footprint> {
        plan_step(self.g, &self.state, input)
    }
    fn command(&mut self, fp: &Footprint) -> Result<Step, StepError> {
        self.command_paced(fp, None)
    }
    fn pace(&self, input: &Input) -> Option<f64> {
        gaitmix_mixer::planner::plan_pace(self.g, input, self.g.cadence)
    }
    fn command_paced(&mut self, fp: &Footprint, step_time: Option<f64>) -> Result<Step, StepError> {
        let (step, after) = self.g.plan_paced_from(&self.state, fp, step_time)?;
        self.after = Some(after);
        self.step_time = step_time;
        Ok(step)
    }
}

/// The main planner's two answer topics.
struct Answers {
    footprint: FootprintReader,
    input: InputReader,
}

impl crate::Peer for Answers {
    fn drain(&self) {
        let _ = self.footprint.drain_events();
        let _ = self.input.drain_events();
    }
    fn writers(&self) -> usize {
        self.footprint.writers() + self.input.writers()
    }
}

/// The link to the main planner: queries out, answers in.
struct MainPlannerLink {
    query: CommandQueryWriter,
    answers: Answers,
    waiter: Waiter,
    seq: u64,
    /// The main planner's last answer said the script has been played.
    done: bool,
    refused: u64,
    /// [`NodeOptions::peer_timeout`].
    peer_timeout: Duration,
}

impl MainPlannerLink {
    /// One query and its answer (`None`: the main planner is gone).
    fn ask(
        &mut self,
        ipc: &Ipc,
        liveness: Duration,
        stamp_ns: u64,
        cursor: usize,
        t: f64,
    ) -> Result<Option<Command>, NodeError> {
        self.seq += 1;
        let seq = self.seq;
        self.query.write(&CommandQueryMsg {
            header: Header { seq, stamp_ns },
            cursor: cursor as u64,
            t,
        })?;
        let Self {
            answers,
            waiter,
            done,
            refused,
            peer_timeout,
            ..
        } = self;
        let got = wait_for(
            ipc,
            waiter,
            liveness,
            *peer_timeout,
            answers,
            &mut |a: &mut Answers| {
                if let Some(f) = a.footprint.take()
                    && f.header.seq == seq
                {
                    if f.end == 1 {
                        *done = true;
                        return Some(Some(Command::End));
                    }
                    if f.end != 0 || f.clamp > 1 || f.has_step_time > 1 || f.at > usize::MAX as u64
                    {
                        *refused += 1;
                        return Some(None);
                    }
                    *done = false;
                    // A garbled step time is the generator's to refuse (UnsupportedPace).
                    return Some(Some(Command::Footprint {
                        at: f.at as usize,
                        footprint: wire::footprint_of(&f.footprint),
                        clamp: f.clamp == 1,
                        step_time: (f.has_step_time == 1).then_some(f.step_time),
                    }));
                }
                if let Some(i) = a.input.take()
                    && i.header.seq == seq
                {
                    if i.done > 1 {
                        *refused += 1;
                        return Some(None);
                    }
                    *done = i.done == 1;
                    // NaN and out-of-range components are the step planner's to clean.
                    return Some(Some(Command::Input(Input {
                        forward: i.forward,
                        sideward: i.sideward,
                        turn: i.turn,
                    })));
                }
                None
            },
        )?;
        Ok(match got {
            // A refused answer ends the request like a missing one: no step this time.
            Wait::Got(c) => c,
            Wait::Gone | Wait::Stopped => None,
        })
    }
}

/// The generator as a process.
pub struct GeneratorNode<'a> {
    ipc: Ipc,
    generator: Generator<'a>,
    capture: CaptureParams,
    requests: StepRequestReader,
    steps: MixedStepWriter,
    events: StepEventStreamWriter,
    link: MainPlannerLink,
    sensors: SensorsReader,
    waiter: Waiter,
    watch: RunWatch,
    status: Status,
    liveness: Duration,
    /// What it counted.
    pub counters: Counters,
}

impl<'a> GeneratorNode<'a> {
    /// Opens the topics of `opts.ns`; plans with `robot`'s limits on the `library` bytes and
    /// its pace families `paces`, step times by `cadence`, moved footprints with `capture`.
    pub fn new(
        opts: &NodeOptions,
        robot: &LoadedRobot,
        library: &'a [u8],
        paces: &[&'a [u8]],
        cadence: Cadence,
        capture: CaptureParams,
    ) -> Result<Self, NodeError> {
        let patterns = gaitmix_mixer::walker::patterns_of(library, paces, &robot.model)?;
        // The state is the request's; `first` and the origin only seed an unused default.
        let mut generator = Generator::new(
            patterns,
            &robot.model.params,
            Side::Left,
            GroundPose::default(),
        );
        generator.cadence = cadence;
        let ipc = Ipc::new(&opts.ns, "generator")?;
        let requests = StepRequestReader::open(&ipc, topics::STEP_REQUEST)?;
        let steps = MixedStepWriter::open(&ipc, topics::MIXED_STEP)?;
        let events = StepEventStreamWriter::open(&ipc, topics::PLANNER_EVENTS)?;
        let query = CommandQueryWriter::open(&ipc, topics::COMMAND_QUERY)?;
        let footprint = FootprintReader::open(&ipc, topics::FOOTPRINT)?;
        let input = InputReader::open(&ipc, topics::INPUT)?;
        let sensors = SensorsReader::open_unwoken(&ipc, topics::SENSORS)?;
        let link_waiter = Waiter::new(&[footprint.fd(), input.fd()])?;
        let waiter = Waiter::new(&[requests.fd()])?;
        Ok(GeneratorNode {
            ipc,
            generator,
            capture,
            requests,
            steps,
            events,
            link: MainPlannerLink {
                query,
                answers: Answers { footprint, input },
                waiter: link_waiter,
                seq: 0,
                done: false,
                refused: 0,
                peer_timeout: opts.peer_timeout,
            },
            sensors,
            waiter,
            watch: RunWatch::new(),
            status: Status::new(opts.status_every),
            liveness: opts.liveness,
            counters: Counters::default(),
        })
    }

    /// Waits up to `timeout` for a request and answers it. False once the run has ended or a
    /// signal arrived.
    pub fn step(&mut self, timeout: Duration) -> Result<bool, NodeError> {
        let woken = self.waiter.wait(timeout)?;
        self.requests.drain_events()?;
        let request = self.requests.take();
        self.waiter.note(woken, request.is_some());
        if let Some(r) = request {
            match wire::gen_state_of(&r.state) {
                Ok(state) if r.t.is_finite() && r.cursor <= usize::MAX as u64 => {
                    self.answer(&r, state)?;
                    self.counters.handled += 1;
                }
                _ => self.counters.refused += 1,
            }
        }
        if self.status.due() {
            gaitmix_ipc::say!(
                "[generator] {} requests answered, {} refused, {} without a main planner",
                self.counters.handled,
                self.counters.refused + self.link.refused,
                self.counters.peer_lost
            );
        }
        let ended = self.sensors.peek().is_some_and(|s| self.watch.ended(&s));
        Ok(!ended && !gaitmix_ipc::signal::stop_requested())
    }

    fn answer(&mut self, r: &StepRequestMsg, state: GenState) -> Result<(), NodeError> {
        let mut planning = Planning {
            g: &self.generator,
            state,
            after: None,
            step_time: None,
        };
        // Push stepping's move of the footprint, as in one process.
        let shift = (r.has_shift == 1 && r.shift.iter().all(|v| v.is_finite())).then_some(r.shift);
        let quick = quick_step_time(&self.capture, &self.generator);
        let mut cursor = r.cursor as usize;
        let (ipc, link, events, liveness) =
            (&self.ipc, &mut self.link, &mut self.events, self.liveness);
        let stamp_ns = r.header.stamp_ns;
        let mut ask_error = None;
        let mut event_error = None;
        let mut seq = events.count();
        let mut source = |next, t| match link.ask(ipc, liveness, stamp_ns, next, t) {
            Ok(c) => c,
            Err(e) => {
                ask_error.get_or_insert(e);
                None
            }
        };
        let g = &self.generator;
        let mut on_event = |e: PlannerEvent| {
            seq += 1;
            let mut m = planner_event(&e, seq, stamp_ns, r.t);
            if let PlannerEvent::Rejected(r) = &e {
                // Where the refused footprint would have landed, for the log.
                let at = g.landing_for(&state, &r.footprint);
                m.foot = wire::side_code(state.swing);
                m.commanded = [at.x, at.y, at.yaw];
            }
            if let Err(e) = events.push(&m) {
                event_error.get_or_insert(NodeError::Ipc(e));
            }
        };
        let mut answer = |sink: &mut dyn StepSink| {
            respond(
                &mut cursor,
                r.t,
                r.tick as usize,
                &mut source,
                sink,
                &mut on_event,
            )
        };
        let (made, moved) = match shift {
            Some(shift) => {
                let mut c = Capturing::with_step_time(&mut planning, shift, quick);
                let made = answer(&mut c);
                (made, c.moved)
            }
            None => (answer(&mut planning), None),
        };
        if let Some((asked, made)) = moved {
            seq += 1;
            let mut m = StepEventMsg {
                header: Header { seq, stamp_ns },
                t: r.t,
                event: event::CAPTURED,
                ..StepEventMsg::default()
            };
            m.from = wire::footprint(&asked);
            m.footprint = wire::footprint(&made);
            if let Err(e) = events.push(&m) {
                event_error.get_or_insert(NodeError::Ipc(e));
            }
        }
        if let Some(e) = ask_error.or(event_error) {
            return Err(e);
        }
        let mut msg = MixedStepMsg {
            header: r.header,
            basis: r.basis,
            cursor: cursor as u64,
            done: u8::from(self.link.done),
            ..MixedStepMsg::default()
        };
        match made {
            Ok(Some(step)) => {
                let after = planning.after.unwrap_or(state);
                msg.outcome = outcome::STEP;
                msg.done = 0;
                msg.step = wire::step(&step);
                msg.stopping = wire::stopping(&self.generator.stopping_from(&after));
                msg.after = wire::gen_state(&after);
                msg.has_step_time = u8::from(planning.step_time.is_some());
                msg.step_time = planning.step_time.unwrap_or(0.0);
                if let Some((asked, _)) = moved {
                    msg.moved = 1;
                    msg.moved_from = wire::footprint(&asked);
                }
            }
            Ok(None) => msg.outcome = outcome::NONE,
            Err(_) => {
                msg.outcome = outcome::NO_COMMAND;
                self.counters.peer_lost += 1;
            }
        }
        self.steps.write(&msg)?;
        Ok(())
    }

    /// Answers requests until the run ends or a signal arrives.
    pub fn run(&mut self) -> Result<Counters, NodeError> {
        // Each round marks progress for the stuck-loop watchdog (`gaitmix node`).
        while {
            gaitmix_ipc::signal::progress();
            self.step(Duration::from_millis(100))?
        } {}
        Ok(self.counters)
    }
}

/// A planner event as a step event message.
fn planner_event(e: &PlannerEvent, seq: u64, stamp_ns: u64, t: f64) -> StepEventMsg {
    let mut m = StepEventMsg {
        header: Header { seq, stamp_ns },
        t,
        ..StepEventMsg::default()
    };
    match e {
        PlannerEvent::Queued(step) => {
            m.event = event::QUEUED;
            m.kind = wire::kind_code(step.kind);
            m.foot = wire::side_code(step.swing);
            m.footprint = wire::footprint(&step.footprint);
            let c = step.landing();
            m.commanded = [c.x, c.y, c.yaw];
        }
        PlannerEvent::Rejected(r) => {
            m.event = event::REJECTED;
            m.index = r.at as u64;
            m.footprint = wire::footprint(&r.footprint);
            let (code, values) = wire::step_error_code(&r.error);
            m.error = code;
            m.error_values = values;
        }
        PlannerEvent::Clamped { at, from, to } => {
            m.event = event::CLAMPED;
            m.index = *at as u64;
            m.from = wire::footprint(from);
            m.footprint = wire::footprint(to);
        }
    }
    m
}

//! The robot node: the 1 ms clock of the run and the one node real hardware replaces. It runs
//! the same robot side of a tick as the one-process loop ([`Plant`]): step bookkeeping, the
//! servo on the balancer's targets, one physics step, the sensors, the tick's figures, the log
//! frame; it publishes the sensors of the next tick, the step events and the frames.
//!
//! **Lockstep**: it waits for the targets of tick `k` before it steps. **Real time**: it ticks on
//! a 1 ms timerfd, publishes the sensors at the tick and waits for the targets until
//! [`RobotOptions::deadline`]; a target that is not there by then is counted (`late`). On every
//! tick without the balancer's targets (late, the balancer stopped or killed) the robot's own
//! controller, stepped every tick on the same reference and readings as the balancer node,
//! drives the servo; a balancer gone is said once. The run ends when the script has been played and the robot stands, when it
//! falls, when it has stood with no command source for [`RobotOptions::hold_s`], at the time limit,
//! or on SIGINT/SIGTERM.

use std::time::{Duration, Instant};

use gaitmix_core::controller::{Controller, ControllerParams};
use gaitmix_core::load::LoadedRobot;
use gaitmix_core::pose::GroundPose;
use gaitmix_ipc::msg::{
    FrameMsg, Header, JointTargetsMsg, MAX_JOINTS, MAX_LINKS, MAX_POLYGON, MixedStepMsg,
    ReferenceMsg, SensorsMsg, StepEventMsg, TickMsg, event, outcome, ref_flags, step_kind,
};
use gaitmix_ipc::topic::{
    FrameStreamWriter, JointTargetsReader, LoggerStatusReader, MixedStepReader, RING,
    ReferenceStreamReader, SensorsWriter, StepEventStreamReader, StepEventStreamWriter, TickWriter,
};
use gaitmix_ipc::{Bell, Ipc, TimerFd, bells, clock, topics, wire};
use gaitmix_mixer::footprint::Rejected;
use gaitmix_mixer::mix::Patterns;
use gaitmix_mixer::step::Step;
use gaitmix_sim::book::BookEvent;
use gaitmix_sim::closed_loop::LoopConfig;
use gaitmix_sim::plant::{Plant, initial_posture};
use gaitmix_sim::report::Report;

use crate::{NodeError, NodeOptions, Status, Timing, Wait, Waiter, alive, period_ns, wait_for};

/// What the robot node is asked to do.
#[derive(Clone, Debug)]
pub struct RobotOptions {
    /// The simulation, pushes, log rate, time limit (and the balancer's gains, for
    /// `inprocess_balancer`).
    pub cfg: LoopConfig,
    /// Wait for a logger before the first tick (so the log starts at t = 0).
    pub wait_for_logger: bool,
    /// End the run after standing this long with no command source (main planner or generator
    /// gone), s.
    pub hold_s: f64,
    /// Real time: how long after a tick starts the targets may come.
    pub deadline: Duration,
    /// Run the controller in this process instead of waiting for a balancer node (the one-process
    /// loop of the latency benchmark).
    pub inprocess_balancer: bool,
}

impl RobotOptions {
    /// `cfg`, no logger, 1 s hold, a 500 µs deadline, the balancer in its own process.
    pub fn new(cfg: LoopConfig) -> Self {
        RobotOptions {
            cfg,
            wait_for_logger: false,
            hold_s: 1.0,
            deadline: Duration::from_micros(500),
            inprocess_balancer: false,
        }
    }
}

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    /// The script was played and the robot stands.
    Finished,
    /// The torso fell (below 80 % of its height or tilted beyond 15°).
    Fell,
    /// The robot stood with no command source for `hold_s`.
    Stranded,
    /// The time limit.
    Cut,
    /// SIGINT or SIGTERM.
    Stopped,
    /// A file of the run's shared memory was truncated under the robot (a recovered SIGBUS,
    /// [`gaitmix_ipc::signal::memory_fault`]): it ends its run at once.
    SharedMemoryLost,
    /// Lockstep: the sequence manager, alive, sent no reference for two ticks in a row within
    /// the peer timeout (hung, or its messages refused as corrupt).
    Hung,
}

/// How long the robot waits for the sequence manager's first reference (the default of a
/// node's `--wait-peers-s`: the sequence manager loads its library first).
const FIRST_REFERENCE_WAIT: Duration = Duration::from_secs(60);

/// What the robot got for a tick's reference.
// By value: a box would allocate on every tick of the 1 ms path.
#[allow(clippy::large_enum_variant)]
enum Reference {
    /// The reference.
    Got(ReferenceMsg),
    /// Lost on the way: a later one came, or the stream lost messages (refused as corrupt).
    Lost,
    /// Not there (real time: late; lockstep: the peer timeout passed, or a stop).
    Missing,
}

/// Round-trip figures (sensors sent → targets received), ns.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Latency {
    /// Round trips measured.
    pub n: usize,
    /// Median.
    pub p50_ns: u64,
    /// 99th percentile.
    pub p99_ns: u64,
    /// 99.9th percentile.
    pub p999_ns: u64,
    /// Largest.
    pub max_ns: u64,
}

impl Latency {
    fn of(v: &mut [u64]) -> Self {
        if v.is_empty() {
            return Latency::default();
        }
        v.sort_unstable();
        let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
        Latency {
            n: v.len(),
            p50_ns: q(0.5),
            p99_ns: q(0.99),
            p999_ns: q(0.999),
            max_ns: v[v.len() - 1],
        }
    }
}

/// What a run of the robot node gave.
#[derive(Clone, Debug)]
pub struct RobotSummary {
    /// The closed loop's report (as `gaitmix sim` gives it).
    pub report: Report,
    /// Why it ended.
    pub end: End,
    /// Ticks run.
    pub ticks: u64,
    /// Ticks whose targets did not come (balancer gone, or late in real time): the servo held
    /// the last ones.
    pub held: u64,
    /// Real time: ticks whose targets came after the deadline.
    pub late: u64,
    /// Real time: timer expirations that passed without a tick (the loop overran).
    pub overruns: u64,
    /// Ticks whose reference was missing (real time) or refused.
    pub reference_missing: u64,
    /// Messages refused.
    pub refused: u64,
    /// When the balancer was found gone, s.
    pub balancer_lost_at: Option<f64>,
    /// Sensors → targets round trips.
    pub latency: Latency,
    /// Frames and step events sent to the logger.
    pub frames: u64,
    /// Step events sent.
    pub events: u64,
}

/// The robot as a process.
pub struct RobotNode<'r> {
    ipc: Ipc,
    robot: &'r LoadedRobot,
    patterns: Patterns<'r>,
    opts: RobotOptions,
    timing: Timing,
    liveness: Duration,
    peer_timeout: Duration,
    sensors: SensorsWriter,
    clock: TickWriter,
    targets: JointTargetsReader,
    refs: ReferenceStreamReader,
    step_events: StepEventStreamWriter,
    planner_events: StepEventStreamReader,
    frames: FrameStreamWriter,
    logger: LoggerStatusReader,
    /// The generator's answers to the sequence manager (read, never waited on), the newest
    /// two: what the sequence manager plays after the step the robot has on, should its
    /// references stop coming ([`RobotNode::carried_on`]).
    mixed: MixedStepReader,
    answers: [Option<MixedStepMsg>; 2],
    targets_waiter: Waiter,
    /// Its bell, rung by the balancer with the targets (real time), and the balancer's, rung
    /// with the sensors.
    bell: Bell,
    balancer_bell: Bell,
    refs_waiter: Waiter,
    logger_waiter: Waiter,
    status: Status,
    run_id: u64,
    dt: f64,
    dt_ns: u64,
}

impl<'r> RobotNode<'r> {
    /// Opens the topics of `opts.ns` for `robot` with its pattern library `library` and pace
    /// families `paces` (to check the steps the sequence manager reports).
    pub fn new(
        node: &NodeOptions,
        robot: &'r LoadedRobot,
        library: &'r [u8],
        paces: &[&'r [u8]],
        opts: RobotOptions,
    ) -> Result<Self, NodeError> {
        let patterns = gaitmix_mixer::walker::patterns_of(library, paces, &robot.model)?;
        let dt = patterns.lib.sample_period;
        let ipc = Ipc::new(&node.ns, "robot")?;
        let sensors = SensorsWriter::open(&ipc, topics::SENSORS)?;
        let clock = TickWriter::open(&ipc, topics::TICK)?;
        let targets = JointTargetsReader::open(&ipc, topics::TARGETS)?;
        let refs = ReferenceStreamReader::open(&ipc, topics::REFERENCE)?;
        let step_events = StepEventStreamWriter::open(&ipc, topics::STEP_EVENTS)?;
        let planner_events = StepEventStreamReader::open_unwoken(&ipc, topics::PLANNER_EVENTS)?;
        let frames = FrameStreamWriter::open(&ipc, topics::FRAMES)?;
        let logger = LoggerStatusReader::open(&ipc, topics::LOGGER)?;
        let mixed = MixedStepReader::open_unwoken(&ipc, topics::MIXED_STEP)?;
        let targets_waiter = Waiter::new(&[targets.fd()])?;
        let bell = Bell::open(&node.ns, bells::ROBOT)?;
        let balancer_bell = Bell::open(&node.ns, bells::BALANCER)?;
        let refs_waiter = Waiter::new(&[refs.fd()])?;
        let logger_waiter = Waiter::new(&[logger.fd()])?;
        if robot.model.n_q() > MAX_JOINTS || robot.model.n_links() > MAX_LINKS {
            return Err(NodeError::TooLarge {
                joints: robot.model.n_q(),
                links: robot.model.n_links(),
                max_joints: MAX_JOINTS,
                max_links: MAX_LINKS,
            });
        }
        Ok(RobotNode {
            ipc,
            robot,
            patterns,
            opts,
            timing: node.timing,
            liveness: node.liveness,
            peer_timeout: node.peer_timeout,
            sensors,
            clock,
            targets,
            refs,
            step_events,
            planner_events,
            frames,
            logger,
            mixed,
            answers: [None; 2],
            targets_waiter,
            bell,
            balancer_bell,
            refs_waiter,
            logger_waiter,
            status: Status::new(node.status_every),
            run_id: clock::mono_ns(),
            dt,
            dt_ns: period_ns(dt),
        })
    }

    /// The reference of tick `k` from the stream (`None`: the sequence manager is gone; real
    /// time: not there yet).
    fn reference(
        &mut self,
        k: u64,
        last: &mut Option<ReferenceMsg>,
    ) -> Result<Reference, NodeError> {
        let dt_ns = self.dt_ns;
        // Real time: a tick whose reference came late passes on its step start, so the
        // bookkeeping sees every step.
        let mut carried = 0u8;
        let lost0 = self.refs.lost();
        // Some(Some(r)): tick k's reference; Some(None): it is lost (a later one came, or the
        // stream lost messages, refused as corrupt); None: not there yet.
        let mut find = |refs: &mut ReferenceStreamReader| {
            if let Some(l) = last
                && l.header.seq == k
            {
                return Some(Some(*l));
            }
            for mut r in refs.by_ref() {
                if wire::check_tick(&r.header, r.header.seq, dt_ns).is_err() {
                    continue;
                }
                if r.header.seq < k {
                    carried |= r.flags & ref_flags::STEP_STARTED;
                    *last = Some(r);
                    continue;
                }
                r.flags |= carried;
                *last = Some(r);
                if r.header.seq == k {
                    return Some(Some(r));
                }
                return Some(None);
            }
            // Nothing for tick k yet: a step start among the skipped references waits in the
            // last one, to be passed on when it is used.
            if carried != 0
                && let Some(l) = last.as_mut()
            {
                l.flags |= carried;
            }
            (refs.lost() > lost0).then_some(None)
        };
        if self.timing == Timing::RealTime {
            return Ok(match find(&mut self.refs) {
                Some(Some(r)) => Reference::Got(r),
                Some(None) => Reference::Lost,
                None => Reference::Missing,
            });
        }
        match wait_for(
            &self.ipc,
            &mut self.refs_waiter,
            self.liveness,
            self.peer_timeout,
            &mut self.refs,
            &mut find,
        )? {
            Wait::Got(Some(r)) => Ok(Reference::Got(r)),
            Wait::Got(None) => Ok(Reference::Lost),
            Wait::Gone | Wait::Stopped => Ok(Reference::Missing),
        }
    }

    /// The reference of tick `k` made from the last one that came, `r` (the sequence manager
    /// late or silent): its step sampled `k − r.tick` samples further on, up to the step's last
    /// sample, which is then held. Holding `r` itself froze the body mid-step (a second of a
    /// silent sequence manager in single support tilted H6 by 6-10 deg). No step starts or
    /// request flags are passed on; the step is the library's own, so nothing is allocated.
    fn carried_on(&self, r: &ReferenceMsg, k: u64) -> ReferenceMsg {
        let mut out = *r;
        out.flags &= !(ref_flags::STEP_STARTED | ref_flags::REQUEST_NEXT | ref_flags::MOVED);
        let ahead = k.saturating_sub(r.header.seq);
        if ahead == 0 || r.step.kind == step_kind::NONE {
            return out;
        }
        let Ok(step) = wire::step_of(&r.step, &self.patterns) else {
            return out;
        };
        let last = step.samples.saturating_sub(1);
        let i = (r.index as usize).saturating_add(ahead as usize);
        out.index = i.min(last) as u64;
        if i < last {
            out.body = wire::body(&step.sample(&self.patterns, i));
            return out;
        }
        // Past the step's end (its last sample is the next step's first): on with what the
        // sequence manager plays next, so that when its references come again they go on
        // from where the robot is. That is the generator's answer for the next step if it came
        // (a step that starts where this one lands), else the stopping steps that came with
        // this step (Section 6.3: the sequence manager plays them when no step came in time);
        // the last sample held when neither is known.
        let mut j = i - last;
        let mut next = [None, None, None];
        self.what_follows(&step, &mut next);
        let mut body = step.sample(&self.patterns, last);
        for s in next.iter().flatten() {
            let end = s.samples.saturating_sub(1);
            body = s.sample(&self.patterns, j.min(end));
            if j < end {
                break;
            }
            j -= end;
        }
        out.body = wire::body(&body);
        out
    }

    /// Keeps the newest two of the generator's answers (one read of the topic's head per
    /// tick; a new answer, about one per step, is checked and copied).
    fn note_answers(&mut self) {
        if let Some(a) = self.mixed.take() {
            self.answers = [Some(a), self.answers[0]];
        }
    }

    /// The steps the sequence manager plays after `step`, into `next`: the answer that
    /// starts where `step` lands and the stopping steps after that answer, or the stopping
    /// steps that came with `step` itself; none when neither answer is known.
    fn what_follows(&self, step: &Step, next: &mut [Option<Step>; 3]) {
        let p = &self.patterns;
        let lands = step.landing();
        let same = |a: GroundPose, b: GroundPose| {
            (a.x - b.x).abs() < 1e-9 && (a.y - b.y).abs() < 1e-9 && (a.yaw - b.yaw).abs() < 1e-9
        };
        // Each answer decoded once; the next step wins over this step's own stopping steps.
        let mut own = None;
        for a in self.answers.iter().flatten() {
            if a.outcome != outcome::STEP {
                continue;
            }
            let Ok(s) = wire::step_of(&a.step, p) else {
                continue;
            };
            let stop = wire::stopping_of(&a.stopping, p).ok();
            if s.swing == step.swing.other() && same(s.stance, lands) {
                next[0] = Some(s);
                if let Some(stop) = stop {
                    next[1] = stop.steps[0];
                    next[2] = stop.steps[1];
                }
                return;
            }
            let is_this = s.swing == step.swing
                && same(s.stance, step.stance)
                && same(s.end, step.end)
                && s.samples == step.samples;
            if is_this {
                own = stop;
            }
        }
        if let Some(stop) = own {
            next[0] = stop.steps[0];
            next[1] = stop.steps[1];
        }
    }

    fn wait_peers(&mut self) -> bool {
        let mut status = Status::new(Some(Duration::from_secs(2)));
        loop {
            gaitmix_ipc::signal::progress();
            let balancer = self.opts.inprocess_balancer || self.targets.writers() > 0;
            let logger = !self.opts.wait_for_logger || self.logger.writers() > 0;
            if balancer && logger {
                return true;
            }
            if gaitmix_ipc::signal::stop_requested() {
                return false;
            }
            if status.due() {
                gaitmix_ipc::say!(
                    "[robot] waiting for {}",
                    if balancer {
                        "the logger"
                    } else {
                        "the balancer"
                    }
                );
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// The clock of the sequence manager: tick `k` is being stepped; with it the torso's lean
    /// the controller read on this tick (push stepping decides the next tick on it).
    fn publish_tick(&mut self, k: u64, plant: &Plant, end: bool) -> Result<(), NodeError> {
        let lean = plant.last_sensors().map(|_| plant.readings().lean());
        self.clock.write(&TickMsg {
            header: Header {
                seq: k,
                stamp_ns: k * self.dt_ns,
            },
            run: self.run_id,
            end: u8::from(end),
            has_lean: u8::from(lean.is_some()),
            _pad: [0; 6],
            lean: lean.unwrap_or_default(),
        })?;
        Ok(())
    }

    fn publish_sensors(&mut self, k: u64, plant: &Plant, end: bool) -> Result<u64, NodeError> {
        let mut m = SensorsMsg::zeroed();
        m.header = Header {
            seq: k,
            stamp_ns: k * self.dt_ns,
        };
        m.run = self.run_id;
        m.end = u8::from(end);
        if plant.last_sensors().is_some() {
            wire::sensors_into(&plant.readings(), &mut m).map_err(|error| NodeError::Refused {
                what: "own sensors",
                error,
            })?;
        }
        let now = clock::mono_ns();
        m.sent_mono_ns = now;
        self.sensors.write(&m)?;
        self.balancer_bell.ring();
        Ok(now)
    }

    /// Runs the robot until the run ends.
    pub fn run(&mut self) -> Result<RobotSummary, NodeError> {
        self.run_with(&mut |_| {})
    }

    /// [`RobotNode::run`], calling `on_tick` with each tick's number before the tick.
    pub fn run_with(&mut self, on_tick: &mut dyn FnMut(u64)) -> Result<RobotSummary, NodeError> {
        let m = &self.robot.model;
        let dt = self.dt;
        let params = ControllerParams::for_model(m, self.opts.cfg.balancer, dt);
        // The first reference: the robot's first pose.
        let mut last_ref: Option<ReferenceMsg> = None;
        // The tick (sequence number) of the reference whose step start was last booked.
        let mut started_seq: Option<u64> = None;
        let mut status = Status::new(Some(Duration::from_secs(2)));
        let waited = Instant::now();
        let first = loop {
            gaitmix_ipc::signal::progress();
            let mut later = false;
            if let Some(r) = self.refs.next() {
                if r.header.seq == 0 {
                    break r;
                }
                later = true;
            }
            if gaitmix_ipc::signal::stop_requested() {
                return Err(NodeError::PeerLost(
                    "sequence manager (stopped before it came)",
                ));
            }
            // The first reference comes once: lost on the way (refused as corrupt in shared
            // memory, or a later one came first), the run cannot begin; and it does not wait
            // beyond what a node alone waits for its peers.
            if later || self.refs.lost() > 0 || self.refs.corrupt() > 0 {
                return Err(NodeError::PeerLost(
                    "sequence manager's first reference (lost in shared memory: the run cannot begin)",
                ));
            }
            if waited.elapsed() > FIRST_REFERENCE_WAIT {
                return Err(NodeError::PeerLost(
                    "sequence manager (no first reference within 60 s)",
                ));
            }
            if status.due() {
                gaitmix_ipc::say!("[robot] waiting for the sequence manager's first reference");
            }
            self.refs_waiter.wait(Duration::from_millis(100))?;
            self.refs.drain_events()?;
        };
        last_ref = last_ref.or(Some(first));
        let body0 = wire::body_of(&first.body).map_err(|error| NodeError::Refused {
            what: "first reference",
            error,
        })?;
        let q0 = initial_posture(self.robot, &body0).map_err(NodeError::Posture)?;
        let mut plant = Plant::new(
            self.robot,
            &self.opts.cfg,
            &body0,
            &q0,
            params.contact_threshold_n,
        )?;
        let mut controller: Controller<{ gaitmix_core::DEFAULT_CAPACITY }> = Controller::new(&q0);
        let mut q = q0.clone();
        let mut rates = vec![0.0; q.len()];
        // The in-process controller's targets when the balancer node's do not come.
        let (mut own_q, mut own_rates) = (q.clone(), vec![0.0; q.len()]);
        let mut report = Report::starting();
        if !self.wait_peers() {
            return Err(NodeError::PeerLost("balancer (stopped before it came)"));
        }
        let max_ticks = (self.opts.cfg.max_s / dt) as u64;
        let hold_ticks = (self.opts.hold_s / dt).round() as u64;
        let nominal_h = m.params.torso_height;
        let names: Vec<String> = m.links().map(|l| l.name.to_string()).collect();
        let _ = &names;
        let mut rtt: Vec<u64> = Vec::with_capacity(max_ticks.min(1 << 22) as usize);
        let mut frame = FrameMsg::zeroed();
        let (mut held, mut late, mut overruns, mut missing, mut refused) =
            (0u64, 0u64, 0u64, 0u64, 0u64);
        let mut balancer_lost_at = None;
        let mut stranded_ticks = 0u64;
        let mut held_in_a_row = 0u64;
        // Lockstep ticks in a row without their reference from a live sequence manager.
        let mut refs_missing_in_a_row = 0u32;
        // Lockstep: the balancer, alive, let a wait for its targets run out; until it answers
        // again the robot waits a millisecond for them, not the peer timeout every tick (a
        // balancer that lost its references to garbage made each tick a 5 s wait).
        let mut balancer_silent = false;
        let mut end = End::Cut;
        let timer = match self.timing {
            Timing::RealTime => Some(TimerFd::new(Duration::from_nanos(self.dt_ns))?),
            Timing::Lockstep => None,
        };
        let mut tick_poller = match &timer {
            Some(t) => Some(Waiter::new(&[t.fd()])?),
            None => None,
        };
        let wall0 = Instant::now();
        let mut k = 0u64;
        while k < max_ticks {
            gaitmix_ipc::signal::progress();
            on_tick(k);
            let t = k as f64 * dt;
            // The clock: in real time the timerfd, in lockstep at once.
            if let (Some(timer), Some(p)) = (&timer, tick_poller.as_mut()) {
                let mut n = timer.consume();
                while n == 0 {
                    p.wait(Duration::from_millis(5))?;
                    n = timer.consume();
                }
                overruns += n - 1;
            }
            let tick_start = Instant::now();
            let sent = self.publish_sensors(k, &plant, false)?;
            // The targets of tick k.
            let mut got: Option<JointTargetsMsg> = None;
            // This tick's targets came from the balancer node and were valid.
            let mut fresh = false;
            if self.opts.inprocess_balancer {
                let r = last_ref_for(&mut self.refs, k, &mut last_ref, self.dt_ns);
                if let Some(r) = r
                    && let Ok(body) = wire::body_of(&r.body)
                {
                    let status =
                        controller.step(m, &params, &body, &plant.readings(), &mut q, &mut rates);
                    if status.legs.is_err() {
                        report.ik_failures += 1;
                    }
                    rtt.push(clock::mono_ns().saturating_sub(sent));
                }
            } else {
                let n_q = q.len();
                let mut check =
                    |targets: &mut JointTargetsReader| targets.take().filter(|x| x.header.seq == k);
                match self.timing {
                    Timing::Lockstep => {
                        let give_up = if balancer_silent {
                            Duration::from_millis(1)
                        } else {
                            self.peer_timeout
                        };
                        match wait_for(
                            &self.ipc,
                            &mut self.targets_waiter,
                            self.liveness,
                            give_up,
                            &mut self.targets,
                            &mut check,
                        )? {
                            Wait::Got(x) => got = Some(x),
                            Wait::Gone | Wait::Stopped => {}
                        }
                        balancer_silent = got.is_none();
                    }
                    // On the robot's bell, not the topic's event (the round trip's latency:
                    // module docs of `gaitmix_ipc::bell`); armed before each look at the targets.
                    Timing::RealTime => loop {
                        let armed = self.bell.arm();
                        if let Some(x) = check(&mut self.targets) {
                            got = Some(x);
                            break;
                        }
                        let left = self.opts.deadline.saturating_sub(tick_start.elapsed());
                        if left.is_zero() {
                            late += 1;
                            break;
                        }
                        self.bell.wait(armed, left);
                    },
                }
                match got {
                    Some(x)
                        if x.n_q as usize == n_q
                            && x.legs_ok <= 1
                            && finite(&x.q[..n_q])
                            && finite(&x.rates[..n_q]) =>
                    {
                        fresh = true;
                        rtt.push(clock::mono_ns().saturating_sub(sent));
                        q.copy_from_slice(&x.q[..n_q]);
                        rates.copy_from_slice(&x.rates[..n_q]);
                        if x.legs_ok == 0 {
                            report.ik_failures += 1;
                        }
                        held_in_a_row = 0;
                        if balancer_lost_at.take().is_some() {
                            gaitmix_ipc::say!("[robot] t = {t:.3} s: the balancer is back");
                        }
                    }
                    other => {
                        if other.is_some() {
                            refused += 1;
                        }
                        held += 1;
                        held_in_a_row += 1;
                        // Gone, or only late? Lockstep waits end only when it is gone; in real
                        // time ask after a liveness period of missed targets (cleaning up dead
                        // nodes: a fault path).
                        let gone = match self.timing {
                            Timing::Lockstep => {
                                !alive(&self.ipc, &|| self.targets.writers(), false)
                            }
                            // Once per liveness period of missed targets, not every tick after
                            // the first (a cleanup costs milliseconds: the ticks overran).
                            Timing::RealTime => {
                                let period =
                                    (self.liveness.as_secs_f64() / dt).round().max(1.0) as u64;
                                held_in_a_row.is_multiple_of(period)
                                    && !alive(&self.ipc, &|| self.targets.writers(), true)
                            }
                        };
                        if gone && balancer_lost_at.is_none() {
                            balancer_lost_at = Some(t);
                            gaitmix_ipc::say!(
                                "[robot] t = {t:.3} s: the balancer is gone: the robot's own controller drives the legs"
                            );
                        }
                    }
                }
            }
            // The sequence manager computes tick k + 1 while this one steps.
            self.publish_tick(k, &plant, false)?;
            // The reference of tick k (bookkeeping, figures, the frame); the generator's
            // answers, for a gap in the references.
            self.note_answers();
            let got = self.reference(k, &mut last_ref)?;
            let mut r = match got {
                Reference::Got(r) => {
                    refs_missing_in_a_row = 0;
                    r
                }
                // Lost in shared memory (refused as corrupt): the step goes on from the last
                // one that came, at once.
                Reference::Lost if last_ref.is_some() => {
                    missing += 1;
                    self.carried_on(&last_ref.unwrap_or_default(), k)
                }
                Reference::Lost | Reference::Missing if self.timing == Timing::RealTime => {
                    missing += 1;
                    match last_ref {
                        Some(r) => self.carried_on(&r, k),
                        None => return Err(NodeError::PeerLost("sequence manager")),
                    }
                }
                // Stopped (SIGTERM, or launch ending the run) while waiting for it: the run
                // ends here, its report written, as on a stop between ticks.
                _ if gaitmix_ipc::signal::stop_requested() => {
                    end = End::Stopped;
                    break;
                }
                // Lockstep, the sequence manager alive but no reference for this tick within
                // the peer timeout: its message was lost (refused as corrupt in shared memory)
                // or it hangs. Once, the tick holds the last reference and the walk goes on
                // (its next reference comes after this tick's clock); twice in a row, it hangs.
                _ if self.refs.writers() > 0 => {
                    refs_missing_in_a_row += 1;
                    missing += 1;
                    match last_ref {
                        Some(r) if refs_missing_in_a_row == 1 => {
                            gaitmix_ipc::say!(
                                "[robot] tick {k}: no reference within {:.1} s ({} of its slots refused as corrupt so far): the step goes on from the last one",
                                self.peer_timeout.as_secs_f64(),
                                self.refs.corrupt()
                            );
                            self.carried_on(&r, k)
                        }
                        _ => {
                            gaitmix_ipc::say!(
                                "[robot] tick {k}: the sequence manager is alive but sent no reference within {:.1} s, twice in a row ({} of its slots refused as corrupt): taken for hung; the run ends here",
                                self.peer_timeout.as_secs_f64(),
                                self.refs.corrupt()
                            );
                            end = End::Hung;
                            break;
                        }
                    }
                }
                _ => return Err(NodeError::PeerLost("sequence manager")),
            };
            // A step starts once: a reference used again (the sequence manager late, in real
            // time) does not start its step again on every tick it is held.
            if r.flags & ref_flags::STEP_STARTED != 0 {
                if started_seq == Some(r.header.seq) {
                    r.flags &= !ref_flags::STEP_STARTED;
                } else {
                    started_seq = Some(r.header.seq);
                }
            }
            let body = match wire::body_of(&r.body) {
                Ok(b) => b,
                Err(_) => {
                    refused += 1;
                    body0
                }
            };
            // The generator's refusals and clamps, for the report.
            for e in self.planner_events.by_ref() {
                planner_event(&e, &mut report);
                if e.event == event::REJECTED {
                    // On to the logger's /step_events.
                    let mut m = e;
                    m.header.seq = self.step_events.count() + 1;
                    self.step_events.push(&m)?;
                }
            }
            let started = if r.step.kind != step_kind::NONE {
                match wire::step_of(&r.step, &self.patterns) {
                    Ok(s) => Some(s),
                    Err(_) => {
                        refused += 1;
                        None
                    }
                }
            } else {
                None
            };
            let events = plant.book(
                r.flags & ref_flags::STEP_STARTED != 0,
                r.step.kind == step_kind::NONE,
                started,
                r.flags & ref_flags::STOPPING != 0,
                &mut report,
            );
            for e in events.iter().flatten() {
                let msg = book_event(e, self.step_events.count() + 1, k * self.dt_ns, t);
                self.step_events.push(&msg)?;
            }
            // The sequence manager moved the step being played to catch a push: its landing is
            // booked against the new footprint, as in one process.
            if r.flags & ref_flags::MOVED != 0
                && let Some(step) = started
            {
                let asked = plant.booked().map(|s| s.footprint);
                if let Some(e) = plant.retarget(Some(step)) {
                    report.record(&e);
                    if let Some(asked) = asked {
                        report.captured.push((t, asked, step.footprint));
                    }
                    let msg = book_event(&e, self.step_events.count() + 1, k * self.dt_ns, t);
                    self.step_events.push(&msg)?;
                }
            }
            // The controller of this process, stepped on every tick with the reference and the
            // readings the balancer node is given: on a tick whose targets did not come (late in
            // real time, the balancer stopped, starved or gone) its targets drive the servo,
            // not the last ones held (a second of held targets in single support can topple
            // the robot). It costs one control period, about a microsecond.
            let use_rates = if self.opts.inprocess_balancer {
                &rates
            } else {
                let status = controller.step(
                    m,
                    &params,
                    &body,
                    &plant.readings(),
                    &mut own_q,
                    &mut own_rates,
                );
                if !fresh {
                    if status.legs.is_err() {
                        report.ik_failures += 1;
                    }
                    q.copy_from_slice(&own_q);
                    &own_rates
                } else {
                    &rates
                }
            };
            plant.actuate(t, &q, use_rates);
            let eval = plant.sense(&body, &mut report);
            if k.is_multiple_of(self.opts.cfg.log_every.max(1) as u64) {
                let polygon = eval.polygon_points();
                let parts = plant.frame_parts(t, &q, &body, &eval, &polygon);
                fill_frame(&mut frame, k, k * self.dt_ns, &parts);
                self.frames.push(&frame)?;
                self.backpressure()?;
            }
            plant.end_tick();
            report.sim_s = t + dt;
            k += 1;
            if self.status.due() {
                gaitmix_ipc::say!(
                    "[robot] t = {t:.1} s, {} steps, held {held}, late {late}, overruns {overruns}",
                    report.steps
                );
            }
            if eval.fell(nominal_h) {
                report.fell = true;
                report.fell_at = Some(t);
                report.cut = false;
                end = End::Fell;
                break;
            }
            if r.flags & ref_flags::FINISHED != 0 && !plant.in_step() {
                report.cut = false;
                end = End::Finished;
                break;
            }
            if r.flags & ref_flags::STRANDED != 0 && !plant.in_step() {
                stranded_ticks += 1;
                if stranded_ticks >= hold_ticks {
                    report.cut = false;
                    end = End::Stranded;
                    break;
                }
            } else {
                stranded_ticks = 0;
            }
            if gaitmix_ipc::signal::stop_requested() {
                end = End::Stopped;
                break;
            }
            if gaitmix_ipc::signal::memory_fault() {
                end = End::SharedMemoryLost;
                break;
            }
        }
        report.wall_s = wall0.elapsed().as_secs_f64();
        // The last message of the run: the others end with it (over lost shared memory, as far
        // as it goes: the report comes first).
        let last = self
            .publish_sensors(k, &plant, true)
            .and_then(|_| self.publish_tick(k, &plant, true));
        if end != End::SharedMemoryLost {
            last?;
        }
        let frames = self.frames.count();
        let events = self.step_events.count();
        plant.finish(&mut report);
        Ok(RobotSummary {
            report,
            end,
            ticks: k,
            held,
            late,
            overruns,
            reference_missing: missing,
            refused,
            balancer_lost_at,
            latency: Latency::of(&mut rtt),
            frames,
            events,
        })
    }

    /// Lockstep: waits while the logger is more than half a ring behind (it would lose frames).
    fn backpressure(&mut self) -> Result<(), NodeError> {
        if self.timing != Timing::Lockstep {
            return Ok(());
        }
        self.logger.drain_events()?;
        let pushed = self.frames.count();
        let half = RING as u64 / 2;
        let mut check = |l: &mut LoggerStatusReader| {
            let s = l.peek()?;
            (s.frames + half > pushed).then_some(())
        };
        if self.logger.writers() == 0 {
            return Ok(());
        }
        let _ = wait_for(
            &self.ipc,
            &mut self.logger_waiter,
            self.liveness,
            self.peer_timeout,
            &mut self.logger,
            &mut check,
        )?;
        Ok(())
    }
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The newest reference of tick `k` from the stream (in-process balancer mode).
fn last_ref_for(
    refs: &mut ReferenceStreamReader,
    k: u64,
    last: &mut Option<ReferenceMsg>,
    dt_ns: u64,
) -> Option<ReferenceMsg> {
    if let Some(l) = last
        && l.header.seq == k
    {
        return Some(*l);
    }
    for r in refs.by_ref() {
        if wire::check_tick(&r.header, r.header.seq, dt_ns).is_err() {
            continue;
        }
        *last = Some(r);
        if r.header.seq == k {
            return Some(r);
        }
    }
    None
}

/// A generator event into the report (refusals and clamps, as the one-process loop records them).
fn planner_event(e: &StepEventMsg, report: &mut Report) {
    match e.event {
        event::REJECTED => {
            if let Ok(error) = wire::step_error_of(e.error, e.error_values) {
                report.rejected.push(Rejected {
                    at: e.index as usize,
                    footprint: wire::footprint_of(&e.footprint),
                    error,
                });
            }
        }
        event::CLAMPED => report.clamped.push((
            e.index as usize,
            wire::footprint_of(&e.from),
            wire::footprint_of(&e.footprint),
        )),
        event::CAPTURED => report.captured.push((
            e.t,
            wire::footprint_of(&e.from),
            wire::footprint_of(&e.footprint),
        )),
        _ => {}
    }
}

/// A bookkeeping event as a step event message.
fn book_event(e: &BookEvent, seq: u64, stamp_ns: u64, t: f64) -> StepEventMsg {
    let mut m = StepEventMsg {
        header: Header { seq, stamp_ns },
        t,
        ..StepEventMsg::default()
    };
    match e {
        BookEvent::Landed { record, kind } => {
            m.event = event::LANDED;
            m.index = record.index as u64;
            m.kind = wire::kind_code(*kind);
            m.foot = wire::side_code(record.foot);
            let g = |p: &gaitmix_core::pose::GroundPose| [p.x, p.y, p.yaw];
            m.commanded = g(&record.commanded);
            m.achieved = g(&record.achieved);
            m.stance_commanded = g(&record.stance_commanded);
            m.stance_achieved = g(&record.stance_achieved);
        }
        BookEvent::Started { index, step, .. } | BookEvent::Moved { index, step } => {
            m.event = match e {
                BookEvent::Moved { .. } => event::MOVED,
                _ => event::STARTED,
            };
            m.index = *index as u64;
            m.kind = wire::kind_code(step.kind);
            m.foot = wire::side_code(step.swing);
            m.stopping = u8::from(matches!(e, BookEvent::Started { stopping: true, .. }));
            let c = step.landing();
            m.commanded = [c.x, c.y, c.yaw];
            m.footprint = wire::footprint(&step.footprint);
        }
    }
    m
}

fn pose7(p: &gaitmix_sim::log::Pose3) -> [f64; 7] {
    let [x, y, z] = p.position;
    let [qx, qy, qz, qw] = p.orientation;
    [x, y, z, qx, qy, qz, qw]
}

/// Fills a frame message from the frame's parts (exact copies).
fn fill_frame(f: &mut FrameMsg, k: u64, stamp_ns: u64, p: &gaitmix_sim::evaluate::FrameParts) {
    f.header = Header { seq: k, stamp_ns };
    f.t = p.t;
    let n = p.links.len().min(MAX_LINKS);
    f.n_links = n as u32;
    for (dst, src) in f.links.iter_mut().zip(&p.links[..n]) {
        *dst = pose7(src);
    }
    let nq = p.joint_angles.len().min(MAX_JOINTS);
    f.n_q = nq as u32;
    f.q[..nq].copy_from_slice(&p.joint_angles[..nq]);
    f.targets[..nq].copy_from_slice(&p.joint_targets[..nq]);
    f.torso = pose7(&p.torso);
    f.zmp_reference = p.zmp_reference;
    f.has_zmp_measured = u8::from(p.zmp_measured.is_some());
    f.zmp_measured = p.zmp_measured.unwrap_or([0.0; 2]);
    let np = p.polygon.len().min(MAX_POLYGON);
    f.n_polygon = np as u32;
    f.polygon[..np].copy_from_slice(&p.polygon[..np]);
}

//! The balancer node: [`Controller::step`] on the robot's sensors of tick `k` and the sequence
//! manager's reference of tick `k`, answered with the joint targets of tick `k`. It starts in the
//! robot's first posture ([`initial_posture`] of the first reference), as the one-process loop
//! does. A refused message (garbled, out of range, a stale tick) is counted and not answered: the
//! robot holds its last targets.

use std::time::Duration;

use gaitmix_core::controller::{Controller, ControllerParams};
use gaitmix_core::load::LoadedRobot;
use gaitmix_ipc::msg::{Header, JointTargetsMsg, MAX_JOINTS, ReferenceMsg, SensorsMsg};
use gaitmix_ipc::topic::{JointTargetsWriter, ReferenceStreamReader, SensorsReader};
use gaitmix_ipc::{Bell, Ipc, bells, clock, topics, wire};
use gaitmix_sim::plant::initial_posture;

use crate::{Counters, NodeError, NodeOptions, RunWatch, Status, period_ns};

/// References kept (the sequence manager runs one tick ahead).
const KEPT: usize = 8;

/// The balancer as a process.
pub struct BalancerNode<'r> {
    _ipc: Ipc,
    robot: &'r LoadedRobot,
    params: ControllerParams,
    controller: Controller<{ gaitmix_core::DEFAULT_CAPACITY }>,
    q: Vec<f64>,
    rates: Vec<f64>,
    sensors: SensorsReader,
    refs: ReferenceStreamReader,
    targets: JointTargetsWriter,
    /// Its wake-up ([`bells::BALANCER`]) and the ring count last read.
    bell: Bell,
    armed: u32,
    /// The robot's, rung after each answer.
    robot_bell: Bell,
    kept: [Option<ReferenceMsg>; KEPT],
    pending: Option<SensorsMsg>,
    answered: Option<u64>,
    dt_ns: u64,
    watch: RunWatch,
    status: Status,
    /// What it counted.
    pub counters: Counters,
    /// Cycles whose legs had no IK solution.
    pub ik_failures: u64,
}

impl<'r> BalancerNode<'r> {
    /// Opens the topics of `opts.ns` and waits for the sequence manager's first reference (the
    /// robot's first posture). `dt` is the control period (the library's), `balancer` the gains.
    pub fn new(
        opts: &NodeOptions,
        robot: &'r LoadedRobot,
        balancer: gaitmix_core::balancer::BalancerParams,
        dt: f64,
    ) -> Result<Option<Self>, NodeError> {
        let ipc = Ipc::new(&opts.ns, "balancer")?;
        // Woken by its bell, rung by the robot (sensors) and the sequence manager (references),
        // not by the topics' events (module docs of `gaitmix_ipc::bell`).
        let bell = Bell::open(&opts.ns, bells::BALANCER)?;
        let robot_bell = Bell::open(&opts.ns, bells::ROBOT)?;
        let mut armed = bell.arm();
        let sensors = SensorsReader::open_unwoken(&ipc, topics::SENSORS)?;
        let mut refs = ReferenceStreamReader::open_unwoken(&ipc, topics::REFERENCE)?;
        let targets = JointTargetsWriter::open(&ipc, topics::TARGETS)?;
        let m = &robot.model;
        let mut status = Status::new(Some(Duration::from_secs(2)));
        let first = loop {
            gaitmix_ipc::signal::progress();
            if let Some(r) = refs.next() {
                if r.header.seq == 0 {
                    break r;
                }
                continue;
            }
            if gaitmix_ipc::signal::stop_requested() {
                return Ok(None);
            }
            if status.due() {
                gaitmix_ipc::say!("[balancer] waiting for the sequence manager's first reference");
            }
            bell.wait(armed, Duration::from_millis(100));
            armed = bell.arm();
        };
        let body = wire::body_of(&first.body).map_err(|error| NodeError::Refused {
            what: "first reference",
            error,
        })?;
        let q = initial_posture(robot, &body).map_err(NodeError::Posture)?;
        if q.len() > MAX_JOINTS {
            return Err(NodeError::TooLarge {
                joints: q.len(),
                links: robot.model.n_links(),
                max_joints: MAX_JOINTS,
                max_links: gaitmix_ipc::msg::MAX_LINKS,
            });
        }
        let mut kept = [None; KEPT];
        kept[0] = Some(first);
        Ok(Some(BalancerNode {
            _ipc: ipc,
            robot,
            params: ControllerParams::for_model(m, balancer, dt),
            controller: Controller::new(&q),
            rates: vec![0.0; q.len()],
            q,
            sensors,
            refs,
            targets,
            bell,
            armed,
            robot_bell,
            kept,
            pending: None,
            answered: None,
            dt_ns: period_ns(dt),
            watch: RunWatch::new(),
            status: Status::new(opts.status_every),
            counters: Counters::default(),
            ik_failures: 0,
        }))
    }

    /// Waits up to `timeout` for sensors or references and answers every tick it can. False
    /// once the run has ended or a signal arrived.
    ///
    /// The sensors are read, and answered when their tick's reference is kept, before the
    /// references are read: the sequence manager runs one tick ahead, so the reference is
    /// normally kept since its own ring, and reading the stream stays off the robot → balancer
    /// → robot round trip (its latency: module docs of `gaitmix_ipc::bell`).
    pub fn step(&mut self, timeout: Duration) -> Result<bool, NodeError> {
        // Asleep unless the bell rang since the topics were last read; armed again before they
        // are read now, so a ring while they are read makes the next wait return at once.
        self.bell.wait(self.armed, timeout);
        self.armed = self.bell.arm();
        if !self.take_sensors() {
            return Ok(false);
        }
        self.try_answer()?;
        for r in self.refs.by_ref() {
            if wire::check_tick(&r.header, r.header.seq, self.dt_ns).is_ok() {
                self.kept[(r.header.seq % KEPT as u64) as usize] = Some(r);
            } else {
                self.counters.refused += 1;
            }
        }
        // Sensors that came while the references were read, or before their reference.
        if !self.take_sensors() {
            return Ok(false);
        }
        self.try_answer()?;
        if self.status.due() {
            gaitmix_ipc::say!(
                "[balancer] {} ticks answered, {} refused, {} IK failures",
                self.counters.handled,
                self.counters.refused,
                self.ik_failures
            );
        }
        Ok(!gaitmix_ipc::signal::stop_requested())
    }

    /// Keeps new sensors as pending (a stale or garbled tick is counted and dropped). False
    /// when they mark the end of the run.
    fn take_sensors(&mut self) -> bool {
        if let Some(s) = self.sensors.take() {
            if self.watch.ended(&s) {
                return false;
            }
            let fresh = self.answered.is_none_or(|a| s.header.seq > a);
            if fresh && wire::check_tick(&s.header, s.header.seq, self.dt_ns).is_ok() {
                self.pending = Some(s);
            } else {
                self.counters.refused += 1;
            }
        }
        true
    }

    /// Answers the pending sensors when their tick's reference is kept.
    fn try_answer(&mut self) -> Result<(), NodeError> {
        if let Some(s) = self.pending {
            let k = s.header.seq;
            let r = self.kept[(k % KEPT as u64) as usize].filter(|r| r.header.seq == k);
            if let Some(r) = r {
                self.pending = None;
                self.answer(&s, &r)?;
            }
        }
        Ok(())
    }

    fn answer(&mut self, s: &SensorsMsg, r: &ReferenceMsg) -> Result<(), NodeError> {
        let m = &self.robot.model;
        let (readings, body) = match (wire::sensors_of(s, m.n_q()), wire::body_of(&r.body)) {
            (Ok(readings), Ok(body)) => (readings, body),
            _ => {
                self.counters.refused += 1;
                return Ok(());
            }
        };
        let status = self.controller.step(
            m,
            &self.params,
            &body,
            &readings,
            &mut self.q,
            &mut self.rates,
        );
        if status.legs.is_err() {
            self.ik_failures += 1;
        }
        let mut msg = JointTargetsMsg::zeroed();
        msg.header = Header {
            seq: s.header.seq,
            stamp_ns: s.header.stamp_ns,
        };
        msg.sensors_mono_ns = s.sent_mono_ns;
        msg.n_q = self.q.len() as u32;
        msg.legs_ok = u8::from(status.legs.is_ok());
        msg.offset = status.offset;
        msg.q[..self.q.len()].copy_from_slice(&self.q);
        msg.rates[..self.rates.len()].copy_from_slice(&self.rates);
        msg.sent_mono_ns = clock::mono_ns();
        self.targets.write(&msg)?;
        self.robot_bell.ring();
        self.answered = Some(s.header.seq);
        self.counters.handled += 1;
        Ok(())
    }

    /// Answers until the run ends or a signal arrives.
    pub fn run(&mut self) -> Result<Counters, NodeError> {
        // Each round marks progress for the stuck-loop watchdog (`gaitmix node`).
        while {
            gaitmix_ipc::signal::progress();
            self.step(Duration::from_millis(100))?
        } {}
        Ok(self.counters)
    }
}

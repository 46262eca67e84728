//! [`Plant`]: the robot side of one closed-loop tick (motor servo, simulated robot, sensors, step
//! bookkeeping, evaluation), the same for the one-process loop ([`crate::closed_loop`]) and the
//! robot node of the process split, so both compute the same numbers in the same order.
//!
//! Per tick `k`, after the sequence manager's tick: [`Plant::book`] (the step that ended and the
//! one that starts, from the link poses before the physics step), the controller's call on
//! [`Plant::readings`] (read after the step of tick `k − 1`), [`Plant::actuate`] (servo targets,
//! pushes, one physics step), [`Plant::sense`] (sensors and the tick's figures), the log frame
//! ([`Plant::frame_parts`]).

use gaitmix_core::controller::SensorReadings;
use gaitmix_core::load::LoadedRobot;
use gaitmix_core::pose::BodyReference;
use gaitmix_core::posture::{LegsError, Seed, fill_nominal, solve_legs};
use gaitmix_mixer::step::Step;
use nalgebra::{Isometry3, Vector3};

use crate::book::{BookEvent, StepBook};
use crate::config::LoopConfig;
use crate::error::Error;
use crate::evaluate::{Evaluator, FrameParts, TickEval, pose3};
use crate::log::Pose3;
use crate::report::Report;
use crate::sensors::Sensors;
use crate::world::Sim;
use gaitmix_mixer::scenario::Push;

/// The joint vector of the robot's first pose: the nominal posture with both legs solved (knee
/// bent) for the sequence manager's first reference. The robot starts in it and the controller's
/// servo holds it.
pub fn initial_posture(robot: &LoadedRobot, first: &BodyReference) -> Result<Vec<f64>, LegsError> {
    let m = &robot.model;
    let mut q = vec![0.0; m.n_q()];
    fill_nominal(m, &mut q);
    let torso0 = first.torso.iso();
    let soles0 = [first.left.iso(), first.right.iso()];
    solve_legs(m, &torso0, [&soles0[0], &soles0[1]], Seed::KneeBent, &mut q)?;
    Ok(q)
}

/// The simulated robot in a closed loop.
pub struct Plant<'r> {
    robot: &'r LoadedRobot,
    sim: Sim,
    book: StepBook,
    eval: Evaluator,
    pushes: Vec<Push>,
    contact_threshold_n: f64,
    /// What the sensors read after each of the last physics steps, oldest first (nothing before
    /// the first): the controller reads the oldest, `[sim] sensor_delay` ticks old.
    readings: std::collections::VecDeque<Sensors>,
    sensor_delay: usize,
    /// The readings of the tick in progress (kept until [`Plant::frame_parts`]).
    fresh: Option<Sensors>,
    links: Vec<Pose3>,
}

impl<'r> Plant<'r> {
    /// The robot standing in the pose of `first` (the sequence manager's first reference) with the
    /// joint angles `q0` ([`initial_posture`]); `contact_threshold_n` as the controller's.
    pub fn new(
        robot: &'r LoadedRobot,
        cfg: &LoopConfig,
        first: &BodyReference,
        q0: &[f64],
        contact_threshold_n: f64,
    ) -> Result<Self, Error> {
        let sim = Sim::new(robot, &cfg.sim, &first.torso.iso(), q0)?;
        Ok(Plant {
            robot,
            sim,
            book: StepBook::new(),
            eval: Evaluator::new(),
            pushes: cfg.pushes.clone(),
            contact_threshold_n,
            readings: std::collections::VecDeque::with_capacity(cfg.sim.sensor_delay + 2),
            sensor_delay: cfg.sim.sensor_delay,
            fresh: None,
            links: Vec::with_capacity(robot.model.n_links()),
        })
    }

    /// The simulation.
    pub fn sim(&self) -> &Sim {
        &self.sim
    }

    /// True while a step is being played (for the end of a run: the last step has landed).
    pub fn in_step(&self) -> bool {
        self.book.in_step()
    }

    /// Step bookkeeping for the sequence manager's tick (`step_started`, at rest, the step now
    /// played, automatic stopping step); each event is also added to `report`.
    pub fn book(
        &mut self,
        step_started: bool,
        at_rest: bool,
        started: Option<Step>,
        stopping: bool,
        report: &mut Report,
    ) -> [Option<BookEvent>; 2] {
        if !self.book.wants_poses(step_started, at_rest) {
            return [None, None];
        }
        let poses = self.sim.link_poses();
        let events = self.book.update(
            &self.robot.model,
            &poses,
            step_started,
            at_rest,
            started,
            stopping,
        );
        for e in events.iter().flatten() {
            report.record(e);
        }
        events
    }

    /// The step being played, as booked (the footprint it lands on).
    pub fn booked(&self) -> Option<Step> {
        self.book.current()
    }

    /// The step being played took another footprint mid-step (`Walker::retarget`): its landing
    /// is booked against the new one. Returns the event to log and record
    /// ([`BookEvent::Moved`]).
    pub fn retarget(&mut self, step: Option<Step>) -> Option<BookEvent> {
        self.book.retarget(step?)
    }

    /// What the controller reads this tick: the sensors after the last physics step, or
    /// `sensor_delay` steps before it (the oldest kept until there is one that old).
    pub fn readings(&self) -> SensorReadings<'_> {
        match self.readings.front() {
            Some(r) => SensorReadings {
                feet: r.cells,
                torso_rotation: r.torso_rotation,
                torso_rate: r.torso_rate,
                q: &r.q,
            },
            None => SensorReadings::NONE,
        }
    }

    /// The servo's targets and rates, the pushes of time `t` (s), one physics step.
    pub fn actuate(&mut self, t: f64, q: &[f64], rates: &[f64]) {
        self.sim.command(q, rates);
        for p in &self.pushes {
            if p.acts_at(t) {
                let force = Vector3::from(p.force);
                match p.point {
                    None => self.sim.push_torso(&force),
                    Some(at) => self.sim.push_torso_at(&force, &Vector3::from(at)),
                }
            }
        }
        self.sim.step();
    }

    /// Reads the sensors after the step and measures the tick against its reference `s`.
    pub fn sense(&mut self, s: &BodyReference, report: &mut Report) -> TickEval {
        let sensors = self.sim.sensors(self.robot);
        let poses: Vec<Isometry3<f64>> = self.sim.link_poses();
        let eval = self.eval.tick(
            &self.robot.model,
            self.contact_threshold_n,
            s,
            &sensors,
            &poses,
            report,
        );
        self.links.clear();
        self.links.extend(poses.iter().map(pose3));
        self.fresh = Some(sensors);
        eval
    }

    /// The log frame of this tick (after [`Plant::sense`]): `targets` the controller's joint
    /// targets, `polygon` from [`TickEval::polygon_points`].
    pub fn frame_parts<'a>(
        &'a self,
        t: f64,
        targets: &'a [f64],
        s: &BodyReference,
        eval: &TickEval,
        polygon: &'a [[f64; 2]],
    ) -> FrameParts<'a> {
        let (angles, measured) = match &self.fresh {
            Some(f) => (f.q.as_slice(), f.cop_world),
            None => (&[][..], None),
        };
        FrameParts {
            t,
            links: &self.links,
            joint_angles: angles,
            joint_targets: targets,
            torso: pose3(&eval.torso),
            zmp_reference: s.zmp,
            zmp_measured: measured,
            polygon,
        }
    }

    /// Ends the tick: this tick's sensors become the next tick's readings.
    pub fn end_tick(&mut self) {
        if let Some(f) = self.fresh.take() {
            self.readings.push_back(f);
            if self.readings.len() > self.sensor_delay + 1 {
                self.readings.pop_front();
            }
        }
    }

    /// The sensors the controller reads this tick (`None` before the first step): those of
    /// [`Plant::readings`].
    pub fn last_sensors(&self) -> Option<&Sensors> {
        self.readings.front()
    }

    /// The run's ZMP figures and the servos' ticks at their limits into `report`.
    pub fn finish(self, report: &mut Report) {
        self.eval.finish(report);
        report.saturation = self.sim.servo().saturation().clone();
    }
}

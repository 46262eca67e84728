//! The sequence manager (Section 6.3): queues mixed steps and outputs, every sample period
//! (1 ms), the interpolated poses of the torso and both soles and the reference ZMP. It raises
//! [`Tick::request_next`] from 100 ms before the current step ends while nothing is queued after
//! it, and if no step has come by then it plays the generator's stopping steps, so the robot is
//! never left without a way to stop.
//!
//! Consecutive steps share their boundary sample: samples `0 .. N−1` of a step are played, then
//! sample 0 of the next one (equal to the first step's sample `N` by Eqs. (3)–(6)).
//! [`Walker`] puts the walking pattern generator and the sequence manager together; its
//! [`Walker::tick`] is the 1 ms path: no allocation, no lock, no panic.

use crate::footprint::{Footprint, StepError};
use crate::generator::{GenState, Generator, Stopping};
use crate::step::{Step, StepKind, StepSample};

/// Step queue capacity.
pub const QUEUE: usize = 4;

/// What the sequence manager outputs every sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tick {
    /// Time since the walker was created, s.
    pub t: f64,
    /// Poses and reference ZMP.
    pub sample: StepSample,
    /// The step being played, if any (`None` at rest).
    pub kind: Option<StepKind>,
    /// Sample index inside the current step.
    pub index: usize,
    /// Number of steps started so far.
    pub steps_started: usize,
    /// True on the first sample of a step.
    pub step_started: bool,
    /// True when the walker wants the next footprint (within 100 ms of the end of the last queued
    /// step, or at rest).
    pub request_next: bool,
    /// True when the current step is one of the automatic stopping steps.
    pub stopping: bool,
}

/// Walking pattern generator + sequence manager.
#[derive(Clone, Debug)]
pub struct Walker<'a> {
    /// The generator (its state is the state after the last queued step).
    pub generator: Generator<'a>,
    queue: [Option<Step>; QUEUE],
    head: usize,
    len: usize,
    current: Option<(Step, bool)>,
    index: usize,
    ticks: u64,
    started: usize,
    fallback: Stopping,
    last: StepSample,
    notice: usize,
}

impl<'a> Walker<'a> {
    /// A walker at rest. `notice_s` is how long before a step's end the next one is requested
    /// (the paper: 100 ms).
    pub fn new(generator: Generator<'a>, notice_s: f64) -> Self {
        let dt = generator.patterns.lib.sample_period;
        let fallback = generator.stopping();
        let s = generator.state();
        let w0 = generator.patterns.corners.w0;
        // At rest: the torso over the midpoint (x_T ahead), feet side by side.
        let k = generator.patterns.lib.constants;
        let swing_sole = s.stance.compose(s.start.x, side_sign(s) * s.start.y, 0.0);
        let mid = s.stance.compose(0.0, side_sign(s) * w0 / 2.0, 0.0);
        let torso = mid.compose(k.x_t, 0.0, 0.0);
        let z_t = first_torso_height(&generator);
        let sole = |p: crate::footprint::Pose2| crate::step::Pose {
            x: p.x,
            y: p.y,
            z: 0.0,
            yaw: p.yaw,
        };
        let (left, right) = match s.swing {
            gaitmix_core::model::Side::Left => (sole(swing_sole), sole(s.stance)),
            gaitmix_core::model::Side::Right => (sole(s.stance), sole(swing_sole)),
        };
        let last = StepSample {
            torso: crate::step::Pose {
                x: torso.x,
                y: torso.y,
                z: z_t,
                yaw: torso.yaw,
            },
            left,
            right,
            zmp: [mid.x, mid.y],
            single_support: false,
        };
        let notice = libm::round(notice_s / dt) as usize;
        Walker {
            generator,
            queue: [None; QUEUE],
            head: 0,
            len: 0,
            current: None,
            index: 0,
            ticks: 0,
            started: 0,
            fallback,
            last,
            notice,
        }
    }

    /// Queues the step for `fp`. On error nothing changes (state, queue, stopping steps).
    pub fn command(&mut self, fp: &Footprint) -> Result<Step, StepError> {
        if self.len == QUEUE {
            return Err(StepError::QueueFull);
        }
        let step = self.generator.next_step(fp)?;
        self.queue[(self.head + self.len) % QUEUE] = Some(step);
        self.len += 1;
        self.fallback = self.generator.stopping();
        Ok(step)
    }

    /// The stopping steps that will play if no further footprint comes.
    pub fn stopping(&self) -> &Stopping {
        &self.fallback
    }

    /// The step being played.
    pub fn current(&self) -> Option<Step> {
        self.current.map(|(s, _)| s)
    }

    /// Steps queued after the current one.
    pub fn queued(&self) -> usize {
        self.len
    }

    /// The generator state after the last queued step.
    pub fn state(&self) -> &GenState {
        self.generator.state()
    }

    fn pop(&mut self) -> Option<Step> {
        if self.len == 0 {
            return None;
        }
        let s = self.queue[self.head].take();
        self.head = (self.head + 1) % QUEUE;
        self.len -= 1;
        s
    }

    /// One sample period: the next output of the sequence manager.
    pub fn tick(&mut self) -> Tick {
        let dt = self.generator.patterns.lib.sample_period;
        let mut step_started = false;
        // Finish the current step after its sample N − 1: sample N is the next step's sample 0.
        if let Some((step, _)) = &self.current
            && self.index + 2 >= step.samples
        {
            self.current = None;
        }
        if self.current.is_none() {
            let next = match self.pop() {
                Some(s) => Some((s, false)),
                None => {
                    // Nothing came in time: play the first stopping step (Section 6.3). The
                    // generator continues from after it, so a footprint that comes now is
                    // still taken; if none does, the next stopping step (stop after an end of
                    // turning) follows the same way.
                    let first = self.fallback.steps[0];
                    if first.is_some() {
                        self.generator.set_state(self.fallback.after_first);
                        self.fallback = self.generator.stopping();
                    }
                    first.map(|s| (s, true))
                }
            };
            if let Some(n) = next {
                self.current = Some(n);
                self.index = 0;
                self.started += 1;
                step_started = true;
            }
        } else {
            self.index += 1;
        }
        let t = self.ticks as f64 * dt;
        self.ticks += 1;
        match &self.current {
            Some((step, stopping)) => {
                let sample = step.sample(&self.generator.patterns, self.index);
                // Keep the step's final sample for holding the pose at rest afterwards.
                if self.index + 3 >= step.samples {
                    self.last = step.sample(&self.generator.patterns, step.samples - 1);
                }
                let remaining = step.samples - 1 - self.index;
                let more = self.len > 0;
                Tick {
                    t,
                    sample,
                    kind: Some(step.kind),
                    index: self.index,
                    steps_started: self.started,
                    step_started,
                    request_next: !more && remaining <= self.notice,
                    stopping: *stopping,
                }
            }
            None => Tick {
                t,
                sample: self.last,
                kind: None,
                index: 0,
                steps_started: self.started,
                step_started: false,
                request_next: true,
                stopping: false,
            },
        }
    }
}

fn side_sign(s: &GenState) -> f64 {
    match s.swing {
        gaitmix_core::model::Side::Left => 1.0,
        gaitmix_core::model::Side::Right => -1.0,
    }
}

fn first_torso_height(g: &Generator) -> f64 {
    let c = &g.patterns.corners;
    g.patterns
        .info(c.start_x[1])
        .and_then(|p| {
            g.patterns
                .lib
                .value(p, 0, gaitmix_core::library::channel::TORSO_Z)
        })
        .unwrap_or(0.0)
}

//! The sequence manager (Section 6.3): queues mixed steps and outputs, every sample period
//! (1 ms), the interpolated poses of the torso and both soles and the reference ZMP. It raises
//! [`Tick::request_next`] from 100 ms before the current step ends while nothing is queued after
//! it, and if no step has come by then it plays the stopping steps it holds, so the robot is
//! never left without a way to stop.
//!
//! One module of Figure 8 as one value: input [`SequenceManager::push`] (a mixed step and the
//! stopping steps that would follow it, as the walking pattern generator made them), output one
//! [`Tick`] per [`SequenceManager::tick`]. It needs the pattern library to sample steps, not the
//! generator: in a process of its own it still holds a stopping step if the generator dies.
//!
//! Invariants: consecutive steps share their boundary sample: samples `0 .. N−1` of a step are
//! played, then sample 0 of the next one (equal to the first step's sample `N` by Eqs. (3)–(6)).
//! The queue is private; only [`SequenceManager::push`] fills it. No allocation, no lock, no
//! panic.

use gaitmix_core::pose::{BodyReference, LevelPose};

use crate::footprint::StepError;
use crate::generator::{GenState, Stopping};
use crate::mix::Patterns;
use crate::step::{Step, StepKind};

/// Step queue capacity.
pub const QUEUE: usize = 4;

/// How long before a step's end the sequence manager asks for the next footprint (Section 6.3:
/// 100 ms), s.
pub const NOTICE_S: f64 = 0.1;

/// How many retargets of one step can blend at once ([`SequenceManager::retarget`]).
pub const BLENDS: usize = 4;

/// What the sequence manager outputs every sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tick {
    /// Time since the sequence manager was created, s.
    pub t: f64,
    /// Poses and reference ZMP.
    pub sample: BodyReference,
    /// The step being played, if any (`None` at rest).
    pub kind: Option<StepKind>,
    /// Sample index inside the current step.
    pub index: usize,
    /// Number of steps started so far.
    pub steps_started: usize,
    /// True on the first sample of a step.
    pub step_started: bool,
    /// True when the sequence manager wants the next footprint (within 100 ms of the end of the
    /// last queued step, or at rest).
    pub request_next: bool,
    /// True while the current step is one of the automatic stopping steps.
    pub stopping: bool,
    /// On the first sample of an automatic stopping step: the generator state after it, from
    /// which the walking pattern generator must continue (it had planned from the end of the
    /// last queued step).
    pub fallback: Option<GenState>,
}

/// The sequence manager: a queue of mixed steps and the step being played.
#[derive(Clone, Debug)]
pub struct SequenceManager {
    queue: [Option<Step>; QUEUE],
    head: usize,
    len: usize,
    current: Option<(Step, bool)>,
    /// Steps taking the current one's place mid-step ([`SequenceManager::retarget`]), oldest
    /// first: the step, the index its blend started at, the blend's length in samples.
    blends: [Option<(Step, usize, usize)>; BLENDS],
    index: usize,
    ticks: u64,
    started: usize,
    fallback: Stopping,
    last: BodyReference,
    notice: usize,
    dt: f64,
}

impl SequenceManager {
    /// A sequence manager holding the pose `rest` at rest, with `stopping` as its stopping steps
    /// (none at rest), sample period `dt` and the notice `notice_s` before a step's end.
    pub fn new(rest: BodyReference, stopping: Stopping, dt: f64, notice_s: f64) -> Self {
        SequenceManager {
            queue: [None; QUEUE],
            head: 0,
            len: 0,
            current: None,
            blends: [None; BLENDS],
            index: 0,
            ticks: 0,
            started: 0,
            fallback: stopping,
            last: rest,
            notice: libm::round(notice_s / dt) as usize,
            dt,
        }
    }

    /// True when no further step can be queued.
    pub fn is_full(&self) -> bool {
        self.len == QUEUE
    }

    /// Queues `step`, with `stopping`, the stopping steps that follow it. On
    /// [`StepError::QueueFull`] nothing changes.
    pub fn push(&mut self, step: Step, stopping: Stopping) -> Result<(), StepError> {
        if self.is_full() {
            return Err(StepError::QueueFull);
        }
        self.queue[(self.head + self.len) % QUEUE] = Some(step);
        self.len += 1;
        self.fallback = stopping;
        Ok(())
    }

    /// The stopping steps that will play if no further step comes.
    pub fn stopping(&self) -> &Stopping {
        &self.fallback
    }

    /// The step being played (the one taking its place, during a [`retarget`](Self::retarget)).
    pub fn current(&self) -> Option<Step> {
        match self.blends.iter().rev().flatten().next() {
            Some((to, _, _)) => Some(*to),
            None => self.current.map(|(s, _)| s),
        }
    }

    /// Replaces the step being played, from the next sample on, by `step` (planned from the
    /// same start with another footprint, and the same number of samples or fewer: a quicker
    /// step, on the same clock from the step's start), blending from the one to the other over
    /// `over` samples with a smoothstep `3s² − 2s³` (position continuous, velocity continuous at
    /// both ends), then playing `step` alone to its end; `stopping` are the stopping steps after
    /// it. Beyond the paper: a footprint moved within the step a push hits.
    /// A retarget while another's blend is under way blends from what that one plays, so a step
    /// can be moved again as the estimate of a push improves; when a later blend is over, the
    /// earlier ones are too. Refused with [`StepError::QueueFull`] when a step is queued after
    /// the current one (it was planned from the current step's end) or [`BLENDS`] blends are
    /// under way, and with
    /// [`StepError::NotRetargetable`] when no step is played, the current one is a stopping step,
    /// `step` is longer than the current one or the blend would not end before `step` does.
    /// Nothing changes on error.
    pub fn retarget(
        &mut self,
        step: Step,
        stopping: Stopping,
        over: usize,
    ) -> Result<(), StepError> {
        let free = self.blends.iter().position(Option::is_none);
        let (Some(free), 0) = (free, self.len) else {
            return Err(StepError::QueueFull);
        };
        let (Some((_, false)), Some(cur)) = (self.current, self.current()) else {
            return Err(StepError::NotRetargetable);
        };
        if step.samples > cur.samples || over == 0 || self.index + over + 2 >= step.samples {
            return Err(StepError::NotRetargetable);
        }
        self.blends[free] = Some((step, self.index, over));
        self.fallback = stopping;
        Ok(())
    }

    /// Steps queued after the current one.
    pub fn queued(&self) -> usize {
        self.len
    }

    /// Sample period, s.
    pub fn dt(&self) -> f64 {
        self.dt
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

    /// The first stopping step, if any, and the stopping steps that remain after it.
    fn take_fallback(&mut self) -> Option<(Step, GenState)> {
        let f = self.fallback;
        let first = f.steps[0]?;
        self.fallback = Stopping {
            steps: [f.steps[1], None],
            after_first: f.after,
            after: f.after,
        };
        Some((first, f.after_first))
    }

    /// One sample period: the next output, sampled from the library `p`.
    pub fn tick(&mut self, p: &Patterns) -> Tick {
        let dt = self.dt;
        let mut step_started = false;
        let mut fallback = None;
        // Finish the current step after its sample N − 1: sample N is the next step's sample 0.
        if let Some((step, _)) = &self.current
            && self.index + 2 >= step.samples
        {
            self.current = None;
            self.blends = [None; BLENDS];
        }
        if self.current.is_none() {
            let next = match self.pop() {
                Some(s) => Some((s, false)),
                None => {
                    // Nothing came in time: play the first stopping step (Section 6.3). The
                    // generator continues from after it, so a footprint that comes now is still
                    // taken; if none does, the next stopping step (stop after an end of turning)
                    // follows the same way.
                    self.take_fallback().map(|(s, after)| {
                        fallback = Some(after);
                        (s, true)
                    })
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
        // A retarget's blend over: the new step alone from here on, and the blends before it
        // with it.
        let done = self
            .blends
            .iter()
            .rposition(|b| matches!(b, Some((_, from, over)) if self.index >= from + over));
        if let Some(j) = done {
            if let (Some((to, _, _)), Some(cur)) = (self.blends[j], self.current.as_mut()) {
                cur.0 = to;
            }
            self.blends.rotate_left(j + 1);
            for b in &mut self.blends[BLENDS - (j + 1)..] {
                *b = None;
            }
        }
        let t = self.ticks as f64 * dt;
        self.ticks += 1;
        match &self.current {
            Some((step, stopping)) => {
                let mut sample = step.sample(p, self.index);
                // Each retarget from what was played when it came.
                for (to, from, over) in self.blends.iter().flatten() {
                    let s = self.index.saturating_sub(*from) as f64 / *over as f64;
                    sample = blend(&sample, &to.sample(p, self.index), s.min(1.0));
                }
                // Keep the step's final sample for holding the pose at rest afterwards.
                if self.index + 3 >= step.samples {
                    self.last = step.sample(p, step.samples - 1);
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
                    fallback,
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
                fallback: None,
            },
        }
    }
}

/// `a` and `b` mixed by the smoothstep of `s` ∈ [0, 1] (`a` at 0, `b` at 1): every pose
/// coordinate and the reference ZMP; single support while either is in single support.
fn blend(a: &BodyReference, b: &BodyReference, s: f64) -> BodyReference {
    let w = s * s * (3.0 - 2.0 * s);
    let mix = |x: f64, y: f64| x + w * (y - x);
    let pose = |p: &LevelPose, q: &LevelPose| LevelPose {
        x: mix(p.x, q.x),
        y: mix(p.y, q.y),
        z: mix(p.z, q.z),
        yaw: mix(p.yaw, q.yaw),
    };
    BodyReference {
        torso: pose(&a.torso, &b.torso),
        left: pose(&a.left, &b.left),
        right: pose(&a.right, &b.right),
        zmp: [mix(a.zmp[0], b.zmp[0]), mix(a.zmp[1], b.zmp[1])],
        single_support: a.single_support || b.single_support,
    }
}

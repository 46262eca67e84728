//! [`Walker`]: the walking pattern generator and the sequence manager of Figure 8 in one value,
//! for a controller that runs both in one process. Footprints go in through
//! [`Walker::command`]; [`Walker::tick`] is the 1 ms path (no allocation, no lock, no panic).
//!
//! The generator is private: its state is always the state after the last queued step, and
//! only the walker moves it (when the sequence manager plays a stopping step on its own).

use gaitmix_core::library::{LibraryError, PatternLibrary, channel};
use gaitmix_core::model::{Model, Side};
use gaitmix_core::pose::{BodyReference, GroundPose};

use crate::footprint::{Footprint, StepError};
use crate::generator::{Clamp, GenState, Generator, Stopping};
use crate::mix::{IndexError, Patterns};
use crate::planner::{Input, plan_step};
use crate::sequence::{NOTICE_S, SequenceManager, Tick};
use crate::step::Step;

/// Why a walker cannot be made for a library.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WalkerError {
    /// The library is unreadable, corrupted or built for another model.
    Library(LibraryError),
    /// The library lacks what the mixer needs.
    Index(IndexError),
    /// A pace family does not fit the nominal library.
    Pace(crate::pace::PaceError),
}

impl core::fmt::Display for WalkerError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            WalkerError::Library(e) => write!(f, "pattern library: {e}"),
            WalkerError::Index(e) => write!(f, "pattern library: {e}"),
            WalkerError::Pace(e) => write!(f, "pattern library: {e}"),
        }
    }
}

impl core::error::Error for WalkerError {}

/// Walking pattern generator + sequence manager.
#[derive(Clone, Debug)]
pub struct Walker<'a> {
    generator: Generator<'a>,
    sequence: SequenceManager,
    /// The generator state before the last commanded step and its step time, for
    /// [`Walker::retarget`]; cleared when the sequence manager plays a stopping step itself.
    before_last: Option<(GenState, Option<f64>)>,
}

impl<'a> Walker<'a> {
    /// A walker at rest. `notice_s` is how long before a step's end the next one is requested
    /// (the paper: [`NOTICE_S`], 100 ms).
    pub fn new(generator: Generator<'a>, notice_s: f64) -> Self {
        let dt = generator.patterns.lib.sample_period;
        let rest = rest_pose(&generator);
        let sequence = SequenceManager::new(rest, generator.stopping(), dt, notice_s);
        Walker {
            generator,
            sequence,
            before_last: None,
        }
    }

    /// A walker at rest at the world origin, `first` foot to swing first, on the library `bytes`
    /// built for `model` (checked against the model's hash), with the paper's 100 ms notice.
    pub fn from_library<const N: usize>(
        bytes: &'a [u8],
        model: &Model<N>,
        first: Side,
    ) -> Result<Self, WalkerError> {
        let lib = PatternLibrary::parse_for(bytes, model.hash()).map_err(WalkerError::Library)?;
        let patterns = Patterns::new(lib).map_err(WalkerError::Index)?;
        let g = Generator::new(patterns, &model.params, first, GroundPose::default());
        Ok(Walker::new(g, NOTICE_S))
    }

    /// Queues the step for `fp`. On error nothing changes (state, queue, stopping steps).
    pub fn command(&mut self, fp: &Footprint) -> Result<Step, StepError> {
        if self.sequence.is_full() {
            return Err(StepError::QueueFull);
        }
        let before = *self.generator.state();
        let step = self.generator.next_step(fp)?;
        self.sequence.push(step, self.generator.stopping())?;
        self.before_last = Some((before, None));
        Ok(step)
    }

    /// [`command`](Self::command) at normal step time `step_time` (s; `None`: the nominal
    /// library's), mixed between the pace families ([`crate::pace`]). On error (a step time
    /// outside the families', NaN) nothing changes.
    pub fn command_paced(
        &mut self,
        fp: &Footprint,
        step_time: Option<f64>,
    ) -> Result<Step, StepError> {
        if self.sequence.is_full() {
            return Err(StepError::QueueFull);
        }
        let before = *self.generator.state();
        let step = self.generator.next_step_paced(fp, step_time)?;
        self.sequence.push(step, self.generator.stopping())?;
        self.before_last = Some((before, step_time));
        Ok(step)
    }

    /// Queues `step`, planned elsewhere from [`state`](Self::state) (a generator in another
    /// process: [`Generator::plan_paced_from`] at step time `step_time`), with the `stopping` steps
    /// after it and `after`, the state after it: the walker is then where
    /// [`command_paced`](Self::command_paced) of the same footprint would have left it, and can
    /// [`retarget`](Self::retarget) the step. On error (the queue full) nothing changes.
    pub fn push_planned(
        &mut self,
        step: Step,
        stopping: Stopping,
        after: GenState,
        step_time: Option<f64>,
    ) -> Result<(), StepError> {
        let before = *self.generator.state();
        self.sequence.push(step, stopping)?;
        self.generator.set_state(after);
        self.before_last = Some((before, step_time));
        Ok(())
    }

    /// Gives the step being played another footprint, mid-step (beyond the paper:
    /// stepping to catch a push within the step it hits): the step is planned again from
    /// where it started with `fp` and the same step time, and the sequence manager blends the
    /// played reference from the old step to the new one over the next `over` samples
    /// ([`SequenceManager::retarget`]); the next steps and the stopping steps connect to the new
    /// one as to any step (Eqs. (3)–(6) at its end). Only while nothing is queued after the
    /// current step and it is not a stopping step. A step can be given another footprint again
    /// while an earlier one still blends in (up to [`BLENDS`](crate::sequence::BLENDS) at once):
    /// the new blend starts from what is played, so a footprint can follow an estimate that
    /// improves during the step. On error nothing changes.
    pub fn retarget(&mut self, fp: &Footprint, over: usize) -> Result<Step, StepError> {
        self.retarget_paced(fp, None, over)
    }

    /// The step that [`retarget_paced`](Self::retarget_paced) would play for `fp` and
    /// `step_time`, without changing anything: to find where and when it lands before choosing
    /// the blend.
    pub fn replan(&self, fp: &Footprint, step_time: Option<f64>) -> Result<Step, StepError> {
        let Some((before, played)) = self.before_last else {
            return Err(StepError::NotRetargetable);
        };
        let (step, _) = self
            .generator
            .plan_paced_from(&before, fp, step_time.or(played))?;
        Ok(step)
    }

    /// [`retarget`](Self::retarget) at another normal step time `step_time` (s; `None`: the
    /// played step's own), mixed between the pace families as
    /// [`command_paced`](Self::command_paced) does: a quicker step lands sooner. Not longer than
    /// the step being played (the blend runs on the played step's clock). On error nothing
    /// changes.
    pub fn retarget_paced(
        &mut self,
        fp: &Footprint,
        step_time: Option<f64>,
        over: usize,
    ) -> Result<Step, StepError> {
        let Some((before, played)) = self.before_last else {
            return Err(StepError::NotRetargetable);
        };
        if self.sequence.queued() > 0 {
            return Err(StepError::QueueFull);
        }
        let step_time = step_time.or(played);
        let (step, after) = self.generator.plan_paced_from(&before, fp, step_time)?;
        let stopping = self.generator.stopping_from(&after);
        self.sequence.retarget(step, stopping, over)?;
        self.generator.set_state(after);
        self.before_last = Some((before, step_time));
        Ok(step)
    }

    /// A walker on the nominal library `bytes` and its pace families `paces` (each built for
    /// `model` with it, [`Patterns::add_pace`]), otherwise as [`from_library`](Self::from_library).
    pub fn from_paces<const N: usize>(
        bytes: &'a [u8],
        paces: &[&'a [u8]],
        model: &Model<N>,
        first: Side,
    ) -> Result<Self, WalkerError> {
        let patterns = patterns_of(bytes, paces, model)?;
        let g = Generator::new(patterns, &model.params, first, GroundPose::default());
        Ok(Walker::new(g, NOTICE_S))
    }

    /// The step planner (Section 6.3) after the last queued step: the footprint for a
    /// joystick-like `input`, or `None` to stop.
    pub fn plan(&self, input: &Input) -> Option<Footprint> {
        plan_step(&self.generator, self.generator.state(), input)
    }

    /// The step planner's step time for `input` (s; `None`: the nominal library's), by the
    /// walker's cadence ([`crate::planner::plan_pace`]).
    pub fn pace(&self, input: &Input) -> Option<f64> {
        crate::planner::plan_pace(&self.generator, input, self.generator.cadence)
    }

    /// Sets how the step planner chooses step times for input vectors (the default:
    /// [`Cadence::Fixed`](crate::planner::Cadence), the nominal library's).
    pub fn set_cadence(&mut self, cadence: crate::planner::Cadence) {
        self.generator.cadence = cadence;
    }

    /// `fp` clamped into the generator's limits, and what was changed.
    pub fn clamp(&self, fp: &Footprint) -> (Footprint, Clamp) {
        self.generator.clamp(fp)
    }

    /// One sample period: the next output of the sequence manager.
    pub fn tick(&mut self) -> Tick {
        let t = self.sequence.tick(&self.generator.patterns);
        if let Some(after) = t.fallback {
            self.generator.set_state(after);
            self.before_last = None;
        }
        t
    }

    /// The walking pattern generator (read only).
    pub fn generator(&self) -> &Generator<'a> {
        &self.generator
    }

    /// The indexed pattern library.
    pub fn patterns(&self) -> &Patterns<'a> {
        &self.generator.patterns
    }

    /// Sample period, s.
    pub fn dt(&self) -> f64 {
        self.sequence.dt()
    }

    /// The stopping steps that will play if no further footprint comes.
    pub fn stopping(&self) -> &Stopping {
        self.sequence.stopping()
    }

    /// The step being played.
    pub fn current(&self) -> Option<Step> {
        self.sequence.current()
    }

    /// Steps queued after the current one.
    pub fn queued(&self) -> usize {
        self.sequence.queued()
    }

    /// True when `tick` (this walker's last) asks for the next step and none is queued: the
    /// moment the main planner answers (Section 6.3: 100 ms before the step's end), wherever it
    /// runs.
    pub fn wants_step(&self, tick: &Tick) -> bool {
        tick.request_next && self.sequence.queued() == 0
    }

    /// The generator state after the last queued step.
    pub fn state(&self) -> &GenState {
        self.generator.state()
    }
}

/// The indexed library `bytes` with its pace families `paces`, each checked against `model`'s
/// hash ([`Patterns::add_pace`]): what a walker mixes from, and what a process that only reads
/// steps (a sequence manager, a robot booking them) checks them against.
pub fn patterns_of<'a, const N: usize>(
    bytes: &'a [u8],
    paces: &[&'a [u8]],
    model: &Model<N>,
) -> Result<Patterns<'a>, WalkerError> {
    let lib = PatternLibrary::parse_for(bytes, model.hash()).map_err(WalkerError::Library)?;
    let mut patterns = Patterns::new(lib).map_err(WalkerError::Index)?;
    for b in paces {
        let l = PatternLibrary::parse_for(b, model.hash()).map_err(WalkerError::Library)?;
        patterns.add_pace(l).map_err(WalkerError::Pace)?;
    }
    Ok(patterns)
}

/// The pose at rest before the first step (what a [`SequenceManager`] holds until its first
/// step; a sequence manager in its own process starts from it too): the torso over the midpoint of
/// the feet (`x_T` ahead, `y_T` to the left) at the start patterns' height, the feet side by side.
pub fn rest_pose(g: &Generator) -> BodyReference {
    let s = g.state();
    let c = &g.patterns.corners;
    let sign = match s.swing {
        Side::Left => 1.0,
        Side::Right => -1.0,
    };
    let k = g.patterns.lib.constants;
    let swing_sole = s.stance.compose(s.start.x, sign * s.start.y, 0.0);
    let mid = s.stance.compose(0.0, sign * c.w0 / 2.0, 0.0);
    let torso = mid.compose(k.x_t, k.y_t, 0.0);
    let z_t = g
        .patterns
        .info(c.start_x[1])
        .and_then(|p| g.patterns.lib.value(p, 0, channel::TORSO_Z))
        .unwrap_or(0.0);
    let (left, right) = match s.swing {
        Side::Left => (swing_sole.at_height(0.0), s.stance.at_height(0.0)),
        Side::Right => (s.stance.at_height(0.0), swing_sole.at_height(0.0)),
    };
    BodyReference {
        torso: torso.at_height(z_t),
        left,
        right,
        zmp: [mid.x, mid.y],
        single_support: false,
    }
}

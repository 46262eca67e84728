//! The main planner of Figure 8: what the robot is told to do, one step at a time. A scripted
//! [`Script`], either a list of footprints (one per step, feet alternating) or a joystick-like
//! timeline of input vectors that the step planner turns into footprints.
//!
//! One value with one call per sample: [`MainPlanner::on_tick`] answers the sequence manager's
//! request for the next footprint ([`Tick::request_next`] with nothing queued) and reports what
//! it did as [`PlannerEvent`]s; [`MainPlanner::finished`] says when the script is done and the
//! walker is at rest. Every runner of the project (open loop, the simulated closed loop, Python,
//! a process node) uses this one. No allocation: the planner holds only its position in the
//! script, which the caller passes to every call (always the same one).
//!
//! Split for a main planner in another process than the generator: [`Script::command`] is what
//! the main planner answers for a script position and a time (a [`Command`]), and [`respond`]
//! is what the step planner and the walking pattern generator do with the commands, through a
//! [`StepSink`]; [`MainPlanner::on_tick`] is the two in one process.

use crate::footprint::{Footprint, Rejected, StepError};
use crate::generator::Clamp;
use crate::planner::Input;
use crate::sequence::Tick;
use crate::step::Step;
use crate::walker::Walker;

/// What the main planner answers for a script position and a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Command {
    /// The footprint at script index `at`; clamp it into the limits instead of refusing it.
    Footprint {
        /// Index in the script.
        at: usize,
        /// The footprint.
        footprint: Footprint,
        /// Clamp instead of refusing.
        clamp: bool,
        /// The step's normal step time, s (`None`: the nominal library's).
        step_time: Option<f64>,
    },
    /// The input vector in force (a timeline).
    Input(Input),
    /// Nothing more: the footprint list has been played.
    End,
}

/// Where a step planner and a walking pattern generator take commands: the [`Walker`] in one
/// process, or a generator node planning from a sequence manager's state.
pub trait StepSink {
    /// `fp` clamped into the limits, and what was changed.
    fn clamp(&self, fp: &Footprint) -> (Footprint, Clamp);
    /// The step planner: the footprint for `input`, or `None` to stop.
    fn plan(&self, input: &Input) -> Option<Footprint>;
    /// Makes (and queues) the step for `fp`.
    fn command(&mut self, fp: &Footprint) -> Result<Step, StepError>;
    /// The step planner's step time for `input` (s; `None`: the nominal library's).
    fn pace(&self, input: &Input) -> Option<f64>;
    /// Makes (and queues) the step for `fp` at normal step time `step_time` (s; `None`: the
    /// nominal library's).
    fn command_paced(&mut self, fp: &Footprint, step_time: Option<f64>) -> Result<Step, StepError>;
}

impl StepSink for Walker<'_> {
    fn clamp(&self, fp: &Footprint) -> (Footprint, Clamp) {
        Walker::clamp(self, fp)
    }
    fn plan(&self, input: &Input) -> Option<Footprint> {
        Walker::plan(self, input)
    }
    fn command(&mut self, fp: &Footprint) -> Result<Step, StepError> {
        Walker::command(self, fp)
    }
    fn pace(&self, input: &Input) -> Option<f64> {
        Walker::pace(self, input)
    }
    fn command_paced(&mut self, fp: &Footprint, step_time: Option<f64>) -> Result<Step, StepError> {
        Walker::command_paced(self, fp, step_time)
    }
}

/// The main planner went away before it answered (a process that died).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NoCommand;

/// Answers one request of the sequence manager at time `t` (tick `tick_index`), from script
/// position `*next`: asks `source` for commands (skipping footprints the generator refuses) until
/// a step is made or there is none; `*next` moves past every footprint given. `source` returns
/// `None` when the main planner is gone. Returns the step made, if any.
pub fn respond(
    next: &mut usize,
    t: f64,
    tick_index: usize,
    source: &mut dyn FnMut(usize, f64) -> Option<Command>,
    sink: &mut dyn StepSink,
    events: &mut dyn FnMut(PlannerEvent),
) -> Result<Option<Step>, NoCommand> {
    loop {
        match source(*next, t).ok_or(NoCommand)? {
            Command::End => return Ok(None),
            Command::Footprint {
                at,
                footprint: given,
                clamp,
                step_time,
            } => {
                *next = at + 1;
                let mut fp = given;
                if clamp {
                    let (to, report) = sink.clamp(&given);
                    if !report.is_none() {
                        events(PlannerEvent::Clamped {
                            at,
                            from: given,
                            to,
                        });
                    }
                    fp = to;
                }
                match sink.command_paced(&fp, step_time) {
                    Ok(step) => {
                        events(PlannerEvent::Queued(step));
                        return Ok(Some(step));
                    }
                    Err(error) => events(PlannerEvent::Rejected(Rejected {
                        at,
                        footprint: fp,
                        error,
                    })),
                }
            }
            Command::Input(input) => {
                let Some(fp) = sink.plan(&input) else {
                    return Ok(None);
                };
                // The step time with the stride, from the same input (the cadence's).
                let pace = sink.pace(&input);
                return match sink.command_paced(&fp, pace) {
                    Ok(step) => {
                        events(PlannerEvent::Queued(step));
                        Ok(Some(step))
                    }
                    Err(error) => {
                        events(PlannerEvent::Rejected(Rejected {
                            at: tick_index,
                            footprint: fp,
                            error,
                        }));
                        Ok(None)
                    }
                };
            }
        }
    }
}

/// A joystick-like input vector from time `t` on.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TimedInput {
    /// From this time on, s (since the walker was created).
    pub t: f64,
    /// The input.
    pub input: Input,
}

/// What the main planner plays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Script<'a> {
    /// One footprint per step; with `clamp`, out-of-range footprints are clamped into the
    /// limits instead of refused.
    Footprints {
        /// The footprints, in order.
        list: &'a [Footprint],
        /// Clamp instead of refusing.
        clamp: bool,
        /// The normal step time of each footprint, s (`None`: the nominal library's); empty,
        /// or shorter than `list`, for the nominal step time of the rest (scenario `step_ms`).
        step_times: &'a [Option<f64>],
    },
    /// A timeline of input vectors, sorted by time; the one in force is the last whose time has
    /// come.
    Timeline(&'a [TimedInput]),
}

/// What the main planner did on one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
// A `Step` (about 550 bytes since a turning mixture holds up to 16 terms) by value: no_std
// without alloc cannot box it, and an event is made once per step.
#[allow(clippy::large_enum_variant)]
pub enum PlannerEvent {
    /// A step was queued.
    Queued(Step),
    /// A footprint was refused (the walk goes on without it). `at` is the footprint's index in
    /// the script, or the tick it was planned at (timeline).
    Rejected(Rejected),
    /// A footprint was clamped into the limits before it was queued.
    Clamped {
        /// Index of the footprint in the script.
        at: usize,
        /// As the script gave it.
        from: Footprint,
        /// As it was given to the generator.
        to: Footprint,
    },
}

/// The main planner: how far its script has been played.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MainPlanner {
    next: usize,
    last_t: f64,
}

impl<'a> Script<'a> {
    /// The input of the timeline in force at time `t` (none before the first entry, none for
    /// footprints).
    pub fn input_at(&self, t: f64) -> Input {
        match self {
            Script::Timeline(list) => list
                .iter()
                .rev()
                .find(|i| i.t <= t)
                .map_or(Input::default(), |i| i.input),
            Script::Footprints { .. } => Input::default(),
        }
    }

    /// Time of the timeline's last entry, s (0 for footprints).
    pub fn last_input_time(&self) -> f64 {
        match self {
            Script::Timeline(list) => list.iter().map(|i| i.t).fold(0.0, f64::max),
            Script::Footprints { .. } => 0.0,
        }
    }

    /// The main planner's answer for script position `next` at time `t` (s): the footprint at
    /// `next`, or the input in force at `t`.
    pub fn command(&self, next: usize, t: f64) -> Command {
        match *self {
            Script::Footprints {
                list,
                clamp,
                step_times,
            } => match list.get(next) {
                Some(&footprint) => Command::Footprint {
                    at: next,
                    footprint,
                    clamp,
                    step_time: step_times.get(next).copied().flatten(),
                },
                None => Command::End,
            },
            Script::Timeline(_) => Command::Input(self.input_at(t)),
        }
    }

    /// True when the script has been played at position `next` and time `t`: every footprint
    /// given, or the timeline's last entry passed (`last_t`: [`Script::last_input_time`]).
    pub fn played(&self, next: usize, t: f64, last_t: f64) -> bool {
        match self {
            Script::Footprints { list, .. } => next >= list.len(),
            Script::Timeline(_) => t > last_t,
        }
    }
}

impl MainPlanner {
    /// A planner at the start of `script` (the one every later call is given).
    pub fn new(script: &Script<'_>) -> Self {
        MainPlanner {
            next: 0,
            last_t: script.last_input_time(),
        }
    }

    /// How many footprints of a footprint script have been given (or refused).
    pub fn given(&self) -> usize {
        self.next
    }

    /// Answers the sequence manager: when `tick` requests the next footprint and nothing is
    /// queued, gives the walker the next footprint of the script (skipping refused ones) or the
    /// step planner's footprint for the input in force. `tick_index` counts the ticks from 0.
    pub fn on_tick(
        &mut self,
        script: &Script<'_>,
        walker: &mut Walker,
        tick: &Tick,
        tick_index: usize,
        events: &mut dyn FnMut(PlannerEvent),
    ) {
        if !walker.wants_step(tick) {
            return;
        }
        self.answer(script, walker, tick, tick_index, events);
    }

    /// The answer of [`on_tick`](Self::on_tick) given to another sink than the walker itself
    /// (e.g. [`crate::capture::Capturing`], which moves the footprint to catch a push); the
    /// caller has checked that the tick requests a footprint and nothing is queued.
    pub fn answer(
        &mut self,
        script: &Script<'_>,
        sink: &mut dyn StepSink,
        tick: &Tick,
        tick_index: usize,
        events: &mut dyn FnMut(PlannerEvent),
    ) {
        // In one process the main planner always answers.
        let _ = respond(
            &mut self.next,
            tick.t,
            tick_index,
            &mut |next, t| Some(script.command(next, t)),
            sink,
            events,
        );
    }

    /// True when the script has been played (every footprint given, or the timeline's last
    /// entry passed) and the walker is at rest with nothing queued.
    pub fn finished(&self, script: &Script<'_>, walker: &Walker, tick: &Tick) -> bool {
        script.played(self.next, tick.t, self.last_t) && tick.kind.is_none() && walker.queued() == 0
    }
}

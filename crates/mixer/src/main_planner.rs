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

use crate::footprint::{Footprint, Rejected};
use crate::planner::Input;
use crate::sequence::Tick;
use crate::step::Step;
use crate::walker::Walker;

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
    },
    /// A timeline of input vectors, sorted by time; the one in force is the last whose time has
    /// come.
    Timeline(&'a [TimedInput]),
}

/// What the main planner did on one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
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
        if !(tick.request_next && walker.queued() == 0) {
            return;
        }
        match *script {
            Script::Footprints { list, clamp } => {
                while let Some(&given) = list.get(self.next) {
                    let at = self.next;
                    self.next += 1;
                    let mut fp = given;
                    if clamp {
                        let (to, report) = walker.clamp(&given);
                        if !report.is_none() {
                            events(PlannerEvent::Clamped {
                                at,
                                from: given,
                                to,
                            });
                        }
                        fp = to;
                    }
                    match walker.command(&fp) {
                        Ok(step) => {
                            events(PlannerEvent::Queued(step));
                            break;
                        }
                        Err(error) => events(PlannerEvent::Rejected(Rejected {
                            at,
                            footprint: fp,
                            error,
                        })),
                    }
                }
            }
            Script::Timeline(_) => {
                let input = script.input_at(tick.t);
                if let Some(fp) = walker.plan(&input) {
                    match walker.command(&fp) {
                        Ok(step) => events(PlannerEvent::Queued(step)),
                        Err(error) => events(PlannerEvent::Rejected(Rejected {
                            at: tick_index,
                            footprint: fp,
                            error,
                        })),
                    }
                }
            }
        }
    }

    /// True when the script has been played (every footprint given, or the timeline's last
    /// entry passed) and the walker is at rest with nothing queued.
    pub fn finished(&self, script: &Script<'_>, walker: &Walker, tick: &Tick) -> bool {
        let given = match script {
            Script::Footprints { list, .. } => self.next >= list.len(),
            Script::Timeline(_) => tick.t > self.last_t,
        };
        given && tick.kind.is_none() && walker.queued() == 0
    }
}

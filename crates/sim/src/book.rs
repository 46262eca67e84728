//! Step bookkeeping of a closed loop, shared by the one-process loop ([`crate::closed_loop`]) and
//! the robot node of the process split: when a step starts, the one before it has landed, and its
//! achieved footprint is read from the simulated soles ([`FootprintRecord`]); the log gets a step
//! event for each ([`write_step_event`]), flushed once per step.

use gaitmix_core::model::{RobotModel, Side};
use gaitmix_core::pose::GroundPose;
use gaitmix_mixer::step::{Step, StepKind};
use nalgebra::Isometry3;

use crate::log::{LogError, McapLog, StepEvent};
use crate::report::{FootprintRecord, Report};

/// What the bookkeeping saw on one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
// The `Step` by value (Copy, one per step started), as the mixer passes it.
#[allow(clippy::large_enum_variant)]
pub enum BookEvent {
    /// The step being played ended: where its swing sole landed.
    Landed {
        /// Its record (index, foot, commanded and achieved landing and stance).
        record: FootprintRecord,
        /// Its kind.
        kind: StepKind,
    },
    /// A step started.
    Started {
        /// Its index (1-based, in play order).
        index: usize,
        /// The step.
        step: Step,
        /// An automatic stopping step of the sequence manager.
        stopping: bool,
    },
    /// The step being played took another footprint mid-step (stepping to catch a push): the
    /// step as it now lands.
    Moved {
        /// Its index (that of its `Started`).
        index: usize,
        /// The step, moved.
        step: Step,
    },
}

/// The step being played and the count of steps started.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepBook {
    current: Option<(usize, Step)>,
    started: usize,
}

impl StepBook {
    /// Nothing played yet.
    pub fn new() -> Self {
        StepBook::default()
    }

    /// True when [`StepBook::update`] needs the link poses this tick: a step starts, or the
    /// robot has come to rest after one.
    pub fn wants_poses(&self, step_started: bool, at_rest: bool) -> bool {
        step_started || (at_rest && self.current.is_some())
    }

    /// The step being played now lands as `step` (moved mid-step); the event to log, none
    /// when no step is being played.
    pub fn retarget(&mut self, step: Step) -> Option<BookEvent> {
        let (index, s) = self.current.as_mut()?;
        *s = step;
        Some(BookEvent::Moved {
            index: *index,
            step,
        })
    }

    /// The step being played, as booked.
    pub fn current(&self) -> Option<Step> {
        self.current.map(|(_, s)| s)
    }

    /// True while a step is being played.
    pub fn in_step(&self) -> bool {
        self.current.is_some()
    }

    /// One tick: `step_started` and `at_rest` from the sequence manager's tick, `started` the step
    /// it now plays, `poses` the simulated links before this tick's physics step (only read when
    /// [`StepBook::wants_poses`]). Returns the landing of the step that ended, then the start of
    /// the new one, in that order.
    pub fn update(
        &mut self,
        m: &RobotModel,
        poses: &[Isometry3<f64>],
        step_started: bool,
        at_rest: bool,
        started: Option<Step>,
        stopping: bool,
    ) -> [Option<BookEvent>; 2] {
        let mut out = [None, None];
        if !self.wants_poses(step_started, at_rest) {
            return out;
        }
        if let Some((idx, step)) = self.current.take() {
            let side = step.swing;
            let sole = poses[m.leg(side).foot()] * m.leg(side).sole;
            let stance = poses[m.leg(side.other()).foot()] * m.leg(side.other()).sole;
            out[0] = Some(BookEvent::Landed {
                record: FootprintRecord {
                    index: idx,
                    foot: side,
                    commanded: step.landing(),
                    achieved: GroundPose::of_isometry(&sole),
                    stance_commanded: step.stance,
                    stance_achieved: GroundPose::of_isometry(&stance),
                },
                kind: step.kind,
            });
        }
        if step_started && let Some(step) = started {
            self.started += 1;
            self.current = Some((self.started, step));
            out[1] = Some(BookEvent::Started {
                index: self.started,
                step,
                stopping,
            });
        }
        out
    }
}

impl Report {
    /// Adds a bookkeeping event to the report (steps, kinds, commanded footprints, records).
    pub fn record(&mut self, e: &BookEvent) {
        match e {
            BookEvent::Landed { record, .. } => self.footprints.push(*record),
            BookEvent::Started { step, stopping, .. } => {
                self.steps += 1;
                self.kinds.push(format!(
                    "{:?}{}",
                    step.kind,
                    if *stopping { "*" } else { "" }
                ));
                self.commanded.push(step.footprint);
                self.step_samples.push(step.samples);
            }
            BookEvent::Moved { step, .. } => {
                if let Some(c) = self.commanded.last_mut() {
                    *c = step.footprint;
                }
            }
        }
    }
}

/// The log's name of a foot.
pub fn foot_name(s: Side) -> &'static str {
    if s == Side::Left { "left" } else { "right" }
}

/// Writes a step event at `t` (s) to the log, and ends the log's chunk after a step start (so a
/// killed run's log is readable up to its last step). The one-process loop and the logger node
/// both write through this.
pub fn write_step_event<W: std::io::Write + std::io::Seek>(
    lg: &mut McapLog<W>,
    t: f64,
    index: usize,
    kind: StepKind,
    foot: Side,
    commanded: [f64; 3],
    achieved: Option<[f64; 3]>,
) -> Result<(), LogError> {
    lg.step_event(&StepEvent {
        t,
        index,
        kind: &format!("{kind:?}"),
        foot: foot_name(foot),
        commanded,
        achieved,
    })?;
    if achieved.is_none() {
        lg.flush_step()?;
    }
    Ok(())
}

/// [`write_step_event`] of a bookkeeping event.
pub fn log_book_event<W: std::io::Write + std::io::Seek>(
    lg: &mut McapLog<W>,
    t: f64,
    e: &BookEvent,
) -> Result<(), LogError> {
    match e {
        BookEvent::Landed { record, kind } => {
            let c = record.commanded;
            let a = record.achieved;
            write_step_event(
                lg,
                t,
                record.index,
                *kind,
                record.foot,
                [c.x, c.y, c.yaw],
                Some([a.x, a.y, a.yaw]),
            )
        }
        BookEvent::Started { index, step, .. } | BookEvent::Moved { index, step } => {
            let c = step.landing();
            write_step_event(
                lg,
                t,
                *index,
                step.kind,
                step.swing,
                [c.x, c.y, c.yaw],
                None,
            )
        }
    }
}

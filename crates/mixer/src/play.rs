//! Playing a script open loop (feature `std`): the main planner, the walking pattern generator
//! and the sequence manager, tick after tick, every 1 ms output kept. What `gaitmix run` shows
//! and exports, and what the whole-body evaluation of a walk reads.

use std::vec::Vec;

use crate::footprint::{Footprint, Rejected};
use crate::main_planner::{MainPlanner, PlannerEvent, Script};
use crate::sequence::Tick;
use crate::step::Step;
use crate::walker::Walker;

/// A step that was played, with the tick range it covers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Played {
    /// The step.
    pub step: Step,
    /// First tick of the step.
    pub first_tick: usize,
    /// One past its last tick.
    pub end_tick: usize,
    /// True for an automatic stopping step.
    pub automatic: bool,
}

/// A finished walk.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Walk {
    /// Every 1 ms output.
    pub ticks: Vec<Tick>,
    /// The steps, in play order.
    pub played: Vec<Played>,
    /// Footprints that were rejected (the walk went on without them).
    pub rejected: Vec<Rejected>,
    /// Footprints that were clamped: (script index, requested, realised).
    pub clamped: Vec<(usize, Footprint, Footprint)>,
    /// True when the walk ended because `max_ticks` ran out before the script was played.
    pub cut: bool,
}

/// Plays `script` on `walker` until it is played and the walker rests, or for at most
/// `max_ticks` ticks (then [`Walk::cut`] is set).
pub fn play(walker: &mut Walker, script: Script<'_>, max_ticks: usize) -> Walk {
    let mut planner = MainPlanner::new(&script);
    let mut walk = Walk {
        cut: true,
        ..Walk::default()
    };
    for k in 0..max_ticks {
        let tick = walker.tick();
        if tick.step_started {
            if let Some(p) = walk.played.last_mut() {
                p.end_tick = k;
            }
            if let Some(step) = walker.current().filter(|s| Some(s.kind) == tick.kind) {
                walk.played.push(Played {
                    step,
                    first_tick: k,
                    end_tick: k,
                    automatic: tick.stopping,
                });
            }
        }
        walk.ticks.push(tick);
        planner.on_tick(&script, walker, &tick, k, &mut |e| match e {
            PlannerEvent::Rejected(r) => walk.rejected.push(r),
            PlannerEvent::Clamped { at, from, to } => walk.clamped.push((at, from, to)),
            PlannerEvent::Queued(_) => {}
        });
        if tick.request_next && planner.finished(&script, walker, &tick) {
            walk.cut = false;
            break;
        }
    }
    if let Some(p) = walk.played.last_mut() {
        p.end_tick = walk.ticks.len();
    }
    walk
}

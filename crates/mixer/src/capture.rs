//! Stepping to catch a push (beyond the paper): when the robot's state says the
//! balancer alone cannot hold it, the step planner moves the next footprint towards where the
//! robot is falling, within the limits, and the step is mixed like any other.
//!
//! The estimate is the *capture point* of the linear inverted pendulum of height `h`
//! (ω = √(g/h)): the point on the ground where the robot would have to step to come to rest,
//! `ξ = c + ċ/ω`. Only its deviation from the planned motion matters here. On a robot whose servo
//! holds the posture, a push first tips the whole body about the edge of the sole, so the centre
//! of mass deviates by `h` times the torso's tilt and moves at `h` times its rate (the torso's
//! orientation and rate are what the balancer's inertial sensor reads):
//!
//! - `e = h u` and `ė = h (ω × u)`, `u` the horizontal part of the torso's up axis (world
//!   frame) and `ω` its angular rate, and
//! - `Δξ = e + ė / ω` (ω = √(g/h) here).
//!
//! When `|Δξ|` exceeds [`CaptureParams::threshold`] (the balancer's own range: its largest torso
//! offset is a few centimetres), the footprint asked of the generator is moved by
//! `gain · Δξ`, expressed in the stance sole's frame (forward, outward), and clamped into the
//! step limits; a sideward move towards the stance foot is not possible for this foot (the feet
//! would cross) and waits for the next step, where the other foot steps out. With pace families
//! the step is taken at the shortest step time they cover, so the foot lands sooner.
//!
//! Where it applies: [`Capturing`] wraps the [`Walker`] as the [`StepSink`] the main planner
//! answers through ([`crate::MainPlanner::answer`]); the request for the next footprint comes,
//! as every request, 100 ms before the current step ends (Section 6.3), so the reaction is
//! within the step that the push hits. No allocation, no panic: the 1 ms path.

use gaitmix_core::model::Side;

use crate::footprint::{Footprint, StepError};
use crate::generator::{Clamp, Generator};
use crate::main_planner::StepSink;
use crate::planner::Input;
use crate::sequence::Tick;
use crate::step::Step;
use crate::walker::Walker;

/// How long the deviation must stay below half the threshold after an episode before a new
/// one can start, s (half a step).
pub const CALM_S: f64 = 0.5;

/// Standard gravity, m/s².
const G: f64 = 9.81;

/// How the step planner answers a push (robot.toml could carry them; the closed loop's
/// `LoopConfig::capture`). Off by default: the paper's walk keeps its footprints exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CaptureParams {
    /// Switch.
    pub enabled: bool,
    /// The capture point deviation beyond which the next footprint is moved, m.
    pub threshold: f64,
    /// The footprint moves by `gain` times the capture point deviation.
    pub gain: f64,
    /// Take a moved step at the shortest step time of the pace families.
    pub quick: bool,
    /// The share of the move across the stance sole (outward) against along it, for the next
    /// footprints; 0 by default: the next step's foot is still on the ground, and to step out
    /// with it the robot first puts its weight on the other foot, which speeds the fall towards
    /// the first (docs/push.md).
    pub lateral: f64,
    /// The same share for the step being played while its swing foot is in the air (stepping
    /// out then costs no weight shift; [`lateral`](Self::lateral) before it lifts); 1 by default.
    pub lateral_mid_step: f64,
    /// Also move the step being played, mid-step ([`CaptureState::on_tick`]).
    pub mid_step: bool,
    /// Height of the pendulum (the centre of mass), m: `ω = √(g/h)`; set from the robot
    /// (`LoopConfig::for_robot`: the torso height); 0 turns capture stepping off.
    pub height: f64,
    /// The deviation is carried forward to the touchdown of the moved step as the pendulum
    /// diverges, `Δξ e^(ω τ)` (`τ` from now to touchdown), by at most this factor; 1: the
    /// deviation as it is now. 12 by default (`e^(ω τ)` of a touchdown 0.55 s ahead on H6): the
    /// deviation is first read while the push still acts, so it is an underestimate, and a step
    /// is moved once (docs/push.md).
    pub max_growth: f64,
    /// How long after the deviation first exceeds the threshold footprints may move, s
    /// ([`CaptureState`]).
    pub episode_s: f64,
    /// The shortest blend from the old footprint to the new one mid-step, s.
    pub min_blend_s: f64,
    /// The blend ends this long before the swing sole touches down, s.
    pub land_margin_s: f64,
}

impl Default for CaptureParams {
    fn default() -> Self {
        CaptureParams {
            enabled: false,
            threshold: 0.02,
            gain: 1.0,
            quick: true,
            lateral: 0.0,
            lateral_mid_step: 1.0,
            mid_step: true,
            height: 0.0,
            max_growth: 12.0,
            episode_s: 1.5,
            min_blend_s: 0.1,
            land_margin_s: 0.02,
        }
    }
}

/// The capture point deviation, world frame (x, y), m, of a robot whose torso's up axis leans
/// by `up` (its horizontal components, world frame: (sin of the forward lean, sin of the lean to
/// the left) for an upright plan) and changes at `up_rate` (1/s), with its centre of mass `h` m
/// above the ground: `h up + h up_rate / ω`. Not finite in, zero out.
pub fn capture_deviation(up: [f64; 2], up_rate: [f64; 2], h: f64) -> [f64; 2] {
    if !(h > 0.0 && h.is_finite()) {
        return [0.0, 0.0];
    }
    let omega = libm::sqrt(G / h);
    let out = [
        h * up[0] + h * up_rate[0] / omega,
        h * up[1] + h * up_rate[1] / omega,
    ];
    if out.iter().all(|v| v.is_finite()) {
        out
    } else {
        [0.0, 0.0]
    }
}

/// The move of a footprint for the capture point deviation `dev` (world, m), in the frame of a
/// step of the `swing` foot from a stance sole of yaw `stance_yaw` (rad): `(forward, outward)`,
/// m, carried forward `tau` s to the touchdown ([`CaptureParams::max_growth`]). `None` when the
/// deviation is within the threshold or capture stepping is off.
pub fn footprint_shift(
    p: &CaptureParams,
    stance_yaw: f64,
    swing: Side,
    dev: [f64; 2],
    tau: f64,
) -> Option<[f64; 2]> {
    let usable = p.enabled
        && p.gain.is_finite()
        && p.threshold.is_finite()
        && p.height > 0.0
        && p.max_growth >= 1.0
        && p.lateral.is_finite()
        && p.lateral_mid_step.is_finite();
    if !usable {
        return None;
    }
    let norm = libm::hypot(dev[0], dev[1]);
    if !(norm > p.threshold) {
        return None;
    }
    let omega = libm::sqrt(G / p.height);
    let growth = libm::exp(omega * tau.max(0.0)).min(p.max_growth);
    let k = p.gain * growth;
    let (c, sn) = (libm::cos(stance_yaw), libm::sin(stance_yaw));
    // World → stance sole frame.
    let fwd = c * dev[0] + sn * dev[1];
    let left = -sn * dev[0] + c * dev[1];
    let outward = match swing {
        Side::Left => left,
        Side::Right => -left,
    };
    // Outward only: a move towards the stance foot narrows the support where the robot falls
    // (the other foot steps out at the next step).
    Some([k * fwd, k * p.lateral * outward.max(0.0)])
}

/// `fp` moved by `shift` (forward, outward, m) and clamped into the sink's limits.
fn moved<S: StepSink + ?Sized>(sink: &S, fp: &Footprint, shift: [f64; 2], k: f64) -> Footprint {
    let want = Footprint {
        forward: fp.forward + k * shift[0],
        sideward: fp.sideward + k * shift[1],
        turn: fp.turn,
    };
    sink.clamp(&want).0
}

/// The state of stepping to catch a push: the push episode and the mid-step half.
///
/// An episode starts when the capture point deviation exceeds [`CaptureParams::threshold`] and
/// lasts [`CaptureParams::episode_s`]; footprints move only within it, and a new one starts only
/// once the deviation has stayed below half the threshold for [`CALM_S`] after it. Without it the loop feeds on itself:
/// a robot stepping sideways leans into its steps, the lean reads as a deviation, the next step
/// moves further out, and so on to the limit and a fall (seen in the sweep before it was added).
///
/// The mid-step half ([`CaptureState::on_tick`]): once per step, within an episode, while the
/// swing sole is still to land at least [`CaptureParams::min_blend_s`] from now, the step being
/// played takes the moved footprint, with [`CaptureParams::quick`] at the shortest pace when
/// that still lands after the shortest blend ([`Walker::retarget_paced`], else
/// [`Walker::retarget`] at its own pace), blended in until just before touchdown. The other
/// half moves the next footprint at the sequence manager's request ([`Capturing`]) when
/// [`CaptureState::active`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CaptureState {
    /// The step (count of steps started) last moved, so a step is moved once.
    moved_step: usize,
    /// When the episode under way started, s.
    since: Option<f64>,
    /// True from the start of an episode until the deviation has stayed below half the
    /// threshold for [`CALM_S`] after it.
    spent: bool,
    /// Since when the deviation has been below half the threshold, s.
    calm_since: Option<f64>,
    /// Whether the last observation was within an episode.
    active: bool,
}

impl CaptureState {
    /// Takes the deviation `dev` (m) at time `t` (s): starts, continues or ends the episode;
    /// returns whether footprints may move now.
    pub fn observe(&mut self, p: &CaptureParams, t: f64, dev: [f64; 2]) -> bool {
        let norm = libm::hypot(dev[0], dev[1]);
        if !self.spent && norm > p.threshold {
            self.since = Some(t);
            self.spent = true;
            self.calm_since = None;
        } else if self.spent {
            // Re-armed once the deviation has stayed below half the threshold for a while
            // after the episode (the sway a caught push leaves crosses the threshold again).
            let ended = self.since.is_none_or(|s| t - s > p.episode_s);
            if !(norm >= 0.5 * p.threshold) {
                let calm = *self.calm_since.get_or_insert(t);
                if ended && t - calm >= CALM_S {
                    self.spent = false;
                }
            } else {
                self.calm_since = None;
            }
        }
        self.active = p.enabled && self.since.is_some_and(|s| t >= s && t - s <= p.episode_s);
        self.active
    }

    /// Whether the last observation was within an episode.
    pub fn active(&self) -> bool {
        self.active
    }

    /// One tick after the walker's: observes `dev` and returns the footprint as it was and as
    /// it now is when the step being played was moved.
    pub fn on_tick(
        &mut self,
        p: &CaptureParams,
        walker: &mut Walker,
        tick: &Tick,
        dev: [f64; 2],
    ) -> Option<(Footprint, Footprint)> {
        if !self.observe(p, tick.t, dev)
            || !p.mid_step
            || tick.stopping
            || tick.steps_started == self.moved_step
        {
            return None;
        }
        let step = walker.current()?;
        let dt = walker.dt();
        let margin = libm::round(p.land_margin_s / dt) as usize;
        let min = libm::round(p.min_blend_s / dt) as usize;
        // Stepping out sideways costs no weight shift only while the swing foot is in the air.
        let pm = CaptureParams {
            lateral: if tick.sample.single_support {
                p.lateral_mid_step
            } else {
                p.lateral
            },
            ..*p
        };
        // The blend for a step `s` played from this tick: until `margin` before its touchdown,
        // at least `min` long; `None` when it has landed or lands within that.
        let blend = |w: &Walker, s: &Step| {
            s.touchdown(w.patterns(), tick.index, 10)
                .and_then(|land| land.checked_sub(tick.index + margin))
                .filter(|over| *over >= min.max(1))
        };
        // With `quick`, first the step again at the shortest step time, on the same clock from
        // the step's start: its swing lands sooner, so the pendulum diverges less before it.
        // Then at its own pace. A step too late for both (landed, or landing within the
        // shortest blend) stays too late, so it is not looked at again (the touchdown search
        // reads up to a tenth of its samples).
        let quick = quick_time(p, walker, step.samples).and_then(|t| {
            let q = walker.replan(&step.footprint, Some(t)).ok()?;
            Some((Some(t), blend(walker, &q)?))
        });
        let own = blend(walker, &step).map(|over| (None, over));
        for (step_time, over) in [quick, own].into_iter().flatten() {
            let tau = (margin + over) as f64 * dt;
            let shift = footprint_shift(&pm, step.stance.yaw, step.swing, dev, tau)?;
            for k in [1.0, 0.5] {
                let to = moved(&*walker, &step.footprint, shift, k);
                if walker.retarget_paced(&to, step_time, over).is_ok() {
                    self.moved_step = tick.steps_started;
                    return Some((step.footprint, to));
                }
            }
        }
        // Not this step (too late, or refused at both paces, e.g. outside the covered domain):
        // the next footprint still moves.
        self.moved_step = tick.steps_started;
        None
    }
}

/// The step time a moved step takes with `p.quick`: the pace families' shortest, when it is
/// shorter than a step of `samples` samples (else `None`: as played).
fn quick_time(p: &CaptureParams, walker: &Walker, samples: usize) -> Option<f64> {
    let (shortest, _) = walker.generator().step_time_range();
    let played = samples.saturating_sub(1) as f64 * walker.dt();
    (p.quick && shortest < played - 1e-9).then_some(shortest)
}

/// The step time of a moved next step with `p.quick`: the shortest the generator's pace
/// families cover, when it is shorter than its nominal step time (else `None`: as asked).
pub fn quick_step_time(p: &CaptureParams, g: &Generator) -> Option<f64> {
    let (shortest, _) = g.step_time_range();
    (p.quick && shortest < g.nominal_step_time() - 1e-9).then_some(shortest)
}

/// A step planner's sink (the [`Walker`] in one process, a generator planning from a sequence
/// manager's state in another) with the next footprint moved by `shift` (forward, outward, m;
/// [`footprint_shift`]), clamped into the limits. A moved footprint the generator refuses (a
/// step outside the covered domain) falls back to half the move, then to the footprint as
/// asked, so a push never costs the walk its step.
pub struct Capturing<'w, S: StepSink + ?Sized> {
    /// The sink the steps are made by.
    pub sink: &'w mut S,
    /// The move, (forward, outward), m.
    pub shift: [f64; 2],
    /// The step time of a moved step (s; `None`: as asked).
    pub step_time: Option<f64>,
    /// Set when a step was made with a move: the footprint as asked and as made.
    pub moved: Option<(Footprint, Footprint)>,
}

impl<'w, 'a> Capturing<'w, Walker<'a>> {
    /// The sink for `walker` and the move `shift`; with `p.quick` a moved step takes the
    /// shortest step time the walker's pace families cover ([`quick_step_time`]).
    pub fn new(walker: &'w mut Walker<'a>, p: &CaptureParams, shift: [f64; 2]) -> Self {
        let step_time = quick_step_time(p, walker.generator());
        Capturing::with_step_time(walker, shift, step_time)
    }
}

impl<'w, S: StepSink + ?Sized> Capturing<'w, S> {
    /// The sink `sink` with the move `shift`, a moved step at `step_time` (s; `None`: as asked).
    pub fn with_step_time(sink: &'w mut S, shift: [f64; 2], step_time: Option<f64>) -> Self {
        Capturing {
            sink,
            shift,
            step_time,
            moved: None,
        }
    }

    fn make(&mut self, fp: &Footprint, step_time: Option<f64>) -> Result<Step, StepError> {
        for k in [1.0, 0.5] {
            let to = moved(&*self.sink, fp, self.shift, k);
            if let Ok(step) = self.sink.command_paced(&to, self.step_time.or(step_time)) {
                self.moved = Some((*fp, to));
                return Ok(step);
            }
        }
        self.sink.command_paced(fp, step_time)
    }
}

impl<S: StepSink + ?Sized> StepSink for Capturing<'_, S> {
    fn clamp(&self, fp: &Footprint) -> (Footprint, Clamp) {
        self.sink.clamp(fp)
    }
    fn plan(&self, input: &Input) -> Option<Footprint> {
        // A push while the input says stop still gets its step.
        Some(self.sink.plan(input).unwrap_or_default())
    }
    fn command(&mut self, fp: &Footprint) -> Result<Step, StepError> {
        self.make(fp, None)
    }
    fn pace(&self, input: &Input) -> Option<f64> {
        self.sink.pace(input)
    }
    fn command_paced(&mut self, fp: &Footprint, step_time: Option<f64>) -> Result<Step, StepError> {
        self.make(fp, step_time)
    }
}

/// Push stepping as one task of the loop of Figure 8, the same wherever the sequence manager
/// runs (in the one-process loop, or in its own process one tick ahead of the robot): on each
/// tick it decides from the torso's lean the controller read on the tick before
/// ([`observe`](Self::observe)), which is what a sequence manager one tick ahead has when it
/// computes a tick. It moves the next footprint at the sequence manager's request
/// ([`next_shift`](Self::next_shift), given to [`Capturing`]) and the step being played
/// ([`on_tick`](Self::on_tick), [`CaptureState::on_tick`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PushStepping {
    /// Its parameters ([`CaptureParams::enabled`] off: it never moves a footprint).
    pub params: CaptureParams,
    state: CaptureState,
    /// The capture point deviation from the last lean observed (world x, y, m).
    dev: Option<[f64; 2]>,
}

impl PushStepping {
    /// The task with `params`, no lean observed yet.
    pub fn new(params: CaptureParams) -> Self {
        PushStepping {
            params,
            state: CaptureState::default(),
            dev: None,
        }
    }

    /// Takes the torso's lean the controller read on this tick
    /// (`gaitmix_core::controller::SensorReadings::lean`; `None` before the robot's first
    /// reading), for the next tick's decisions.
    pub fn observe(&mut self, lean: Option<[f64; 4]>) {
        self.dev = lean.map(|l| capture_deviation([l[0], l[1]], [l[2], l[3]], self.params.height));
    }

    /// The capture point deviation the next decisions take (world x, y, m).
    pub fn deviation(&self) -> Option<[f64; 2]> {
        self.dev
    }

    /// The move of the footprint the sequence manager asks for at `tick` (forward, outward, m),
    /// when the tick asks, nothing is queued and a push episode is under way: carried forward to
    /// the next step's touchdown (the rest of this step, then about the swing of the next, its
    /// shortest step time less the double support: taken as 80 %).
    pub fn next_shift(&self, walker: &Walker, tick: &Tick) -> Option<[f64; 2]> {
        if !(walker.wants_step(tick) && self.state.active()) {
            return None;
        }
        let dt = walker.dt();
        let rest = walker.current().map_or(0.0, |c| {
            c.samples.saturating_sub(tick.index + 1) as f64 * dt
        });
        let tau = rest + 0.8 * walker.generator().step_time_range().0;
        let st = walker.state();
        footprint_shift(&self.params, st.stance.yaw, st.swing, self.dev?, tau)
    }

    /// After the main planner's answer on `tick`: moves the step being played when the push
    /// calls for it; returns the footprint as it was and as it now is.
    pub fn on_tick(&mut self, walker: &mut Walker, tick: &Tick) -> Option<(Footprint, Footprint)> {
        if !self.params.enabled {
            return None;
        }
        let dev = self.dev?;
        self.state.on_tick(&self.params, walker, tick, dev)
    }
}

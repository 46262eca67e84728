//! Scenario files (TOML; feature `std`): the scripts of the main planner as a person writes
//! them, validated into a [`Scenario`] whose [`Scenario::script`] the main planner plays.
//!
//! ```toml
//! first = "left"          # which foot swings first: "left" or "right"
//! clamp = false           # optional: clamp out-of-range footprints instead of rejecting them
//! cadence = "fixed"       # optional, timelines: "fixed" (every step at [walk]'s step time) or
//!                         # "natural" (the step time falls with the input's speed, 1.1 to 0.8 s
//!                         # for H6: longer and quicker steps; gaitmix_mixer::planner::plan_pace)
//!
//! [[step]]                # one footprint per step, feet alternate
//! forward_mm = 90         # swing sole relative to the stance sole
//! sideward_mm = 0         # outward offset from the neutral stance (>= 0)
//! turn_deg = 0            # 0, or ± one of the library's turning angles (10, 20 for H6)
//!
//! # or, instead of steps, a timeline of input vectors (each component in [-1, 1]):
//! # [[input]]
//! # t_s = 0.0
//! # forward = 1.0
//! # sideward = 0.0
//! # turn = 0.0
//!
//! [[push]]                # optional, any number: a force on the torso (the simulators apply it)
//! t_s = 3.5               # start, s
//! duration_s = 0.1        # how long, s (> 0)
//! force_n = [250, 0, 0]   # world frame, N (each within ±100000)
//! point_mm = [0, 0, 100]  # optional: where, in the torso link's frame (default: its centre of mass)
//! ```
//!
//! Refused here, with the entry named: both or neither of `[[step]]` and `[[input]]`, unknown
//! keys, non-finite numbers, input components outside [-1, 1], input times that are negative
//! or out of order, pushes with a negative start, a duration that is not positive, a force
//! beyond ±100 kN or a point beyond 10 m. Footprints beyond the robot's limits are the generator's to refuse (or
//! clamp), step by step, since the limits belong to the robot.

use std::path::Path;
use std::string::{String, ToString};
use std::vec::Vec;

use gaitmix_core::model::{RobotParams, Side};
use serde::Deserialize;

use crate::footprint::Footprint;
use crate::main_planner::{Script, TimedInput};
use crate::planner::Input;

/// What a scenario commands.
#[derive(Clone, Debug, PartialEq)]
pub enum Commands {
    /// One footprint per step.
    Footprints(Vec<Footprint>),
    /// A timeline of input vectors, sorted by time.
    Timeline(Vec<TimedInput>),
}

/// A push on the torso: a force held for a while, the disturbance a scenario's `[[push]]` gives
/// the simulators (the walk itself does not see it coming).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Push {
    /// Start, s.
    pub t: f64,
    /// Duration, s.
    pub duration: f64,
    /// Force, N, world frame.
    pub force: [f64; 3],
    /// Where it acts, m, in the torso link's frame; `None`: at the torso's centre of mass (no
    /// moment about it).
    pub point: Option<[f64; 3]>,
}

impl Push {
    /// A push of `force` (N, world frame) at the torso's centre of mass from `t` for `duration`
    /// (s).
    pub const fn at_com(t: f64, duration: f64, force: [f64; 3]) -> Self {
        Push {
            t,
            duration,
            force,
            point: None,
        }
    }

    /// The first field out of its range, as (key, value, what it must be): the start finite and
    /// at least 0, the duration finite and positive, each force component finite and within
    /// [`MAX_PUSH_N`], the point finite and within [`MAX_PUSH_POINT`] of the torso frame.
    pub fn out_of_range(&self) -> Option<(&'static str, f64, &'static str)> {
        if !(self.t.is_finite() && self.t >= 0.0) {
            return Some(("t_s", self.t, "must be finite and >= 0"));
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Some(("duration_s", self.duration, "must be finite and > 0"));
        }
        if let Some(&f) = self.force.iter().find(|f| !(f.abs() <= MAX_PUSH_N)) {
            return Some(("force_n", f, "must be finite, within ±100000 N"));
        }
        if let Some(&v) = self
            .point
            .iter()
            .flatten()
            .find(|v| !(v.abs() <= MAX_PUSH_POINT))
        {
            return Some(("point_mm", v * 1e3, "must be finite, within ±10000 mm"));
        }
        None
    }

    /// True while the push acts at time `t` (s): from its start, for its duration.
    pub fn acts_at(&self, t: f64) -> bool {
        t >= self.t && t < self.t + self.duration
    }
}

/// A number as a message shows it: in full up to a billion, in exponent form beyond (`1e300`,
/// not its 301 digits).
struct Short(f64);

impl core::fmt::Display for Short {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.0.is_finite() && self.0.abs() >= 1e9 {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

/// Largest force component of a push, N: ten tonnes-force, far beyond what any robot
/// survives, and small enough that the simulators' single-precision forces stay finite.
pub const MAX_PUSH_N: f64 = 1e5;

/// Farthest a push's point may lie from the torso's frame, m.
pub const MAX_PUSH_POINT: f64 = 10.0;

/// A validated scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Which foot swings first.
    pub first: Side,
    /// Clamp out-of-range footprints instead of rejecting them (footprints only).
    pub clamp: bool,
    /// How the step planner chooses step times (timelines; footprints take the nominal one).
    pub cadence: crate::planner::Cadence,
    /// The footprints or the timeline.
    pub commands: Commands,
    /// The normal step time of each footprint (`[[step]] step_ms`), s; `None` where the step
    /// takes the nominal one. Empty for a timeline.
    pub step_times: Vec<Option<f64>>,
    /// Pushes on the torso (`[[push]]`), in file order.
    pub pushes: Vec<Push>,
}

/// Why a scenario cannot run.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// Unreadable file.
    #[error("cannot read {0}: {1}")]
    Io(String, std::io::Error),
    /// Not a valid scenario file.
    #[error("invalid scenario: {0}")]
    Parse(#[source] toml::de::Error),
    /// Neither `[[step]]` nor `[[input]]` entries.
    #[error("the scenario has no [[step]] and no [[input]] entries: give one of the two")]
    Empty,
    /// Both `[[step]]` and `[[input]]` entries.
    #[error("the scenario has both [[step]] and [[input]] entries: give one of the two")]
    Both,
    /// A number that is NaN or infinite, or out of its range.
    #[error("{entry} {index}: {key} = {} {expected}", Short(*value))]
    Value {
        /// `step`, `input` or `push`.
        entry: &'static str,
        /// 1-based index of the entry in the file.
        index: usize,
        /// The key.
        key: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// An input earlier than the one before it.
    #[error(
        "input {index}: t_s = {t} s comes before the previous input's {previous} s (inputs must be in time order)"
    )]
    TimeOrder {
        /// 1-based index of the entry.
        index: usize,
        /// Its time, s.
        t: f64,
        /// The previous entry's time, s.
        previous: f64,
    },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioToml {
    #[serde(default = "left")]
    first: FirstFoot,
    #[serde(default)]
    clamp: bool,
    #[serde(default)]
    cadence: CadenceToml,
    #[serde(default)]
    step: Vec<StepToml>,
    #[serde(default)]
    input: Vec<InputToml>,
    #[serde(default)]
    push: Vec<PushToml>,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
enum CadenceToml {
    #[default]
    Fixed,
    Natural,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
enum FirstFoot {
    Left,
    Right,
}

fn left() -> FirstFoot {
    FirstFoot::Left
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StepToml {
    #[serde(default)]
    forward_mm: f64,
    #[serde(default)]
    sideward_mm: f64,
    #[serde(default)]
    turn_deg: f64,
    #[serde(default)]
    step_ms: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct InputToml {
    t_s: f64,
    #[serde(default)]
    forward: f64,
    #[serde(default)]
    sideward: f64,
    #[serde(default)]
    turn: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PushToml {
    t_s: f64,
    duration_s: f64,
    force_n: [f64; 3],
    #[serde(default)]
    point_mm: Option<[f64; 3]>,
}

/// The most a scenario file is read of, bytes (a walk of 100 000 footprints is 3 MB).
pub const MAX_SCENARIO_BYTES: u64 = 64 << 20;

impl Scenario {
    /// Parses and validates a scenario.
    pub fn parse(text: &str) -> Result<Self, ScenarioError> {
        let s: ScenarioToml = toml::from_str(text).map_err(ScenarioError::Parse)?;
        let first = match s.first {
            FirstFoot::Left => Side::Left,
            FirstFoot::Right => Side::Right,
        };
        let commands = match (s.step.is_empty(), s.input.is_empty()) {
            (true, true) => return Err(ScenarioError::Empty),
            (false, false) => return Err(ScenarioError::Both),
            (false, true) => Commands::Footprints(footprints(&s.step)?),
            (true, false) => Commands::Timeline(timeline(&s.input)?),
        };
        Ok(Scenario {
            first,
            clamp: s.clamp,
            cadence: match s.cadence {
                CadenceToml::Fixed => crate::planner::Cadence::Fixed,
                CadenceToml::Natural => crate::planner::Cadence::Natural,
            },
            commands,
            step_times: step_times(&s.step)?,
            pushes: pushes(&s.push)?,
        })
    }

    /// Reads and validates a scenario file (of at most [`MAX_SCENARIO_BYTES`]).
    pub fn read(path: &Path) -> Result<Self, ScenarioError> {
        let text = gaitmix_core::load::read_text_at_most(path, MAX_SCENARIO_BYTES)
            .map_err(|e| ScenarioError::Io(path.display().to_string(), e))?;
        Self::parse(&text)
    }

    /// The script the main planner plays.
    pub fn script(&self) -> Script<'_> {
        match &self.commands {
            Commands::Footprints(list) => Script::Footprints {
                list,
                clamp: self.clamp,
                step_times: &self.step_times,
            },
            Commands::Timeline(list) => Script::Timeline(list),
        }
    }

    /// True for a joystick timeline.
    pub fn is_timeline(&self) -> bool {
        matches!(self.commands, Commands::Timeline(_))
    }

    /// An upper bound of the walk's duration on a robot with the step timing of `params`, s:
    /// every footprint one step, of the longest step time or, with its own `step_ms`, of that
    /// time scaled as the start and stop steps scale theirs; plus the automatic end-of-turning
    /// and stop steps and one step of slack, each of the longest step time; for a timeline, its
    /// last time plus as much. `None` for a timeline whose last input keeps walking (never in
    /// the dead zone): that walk never ends.
    pub fn duration_bound(&self, params: &RobotParams) -> Option<f64> {
        let step = params
            .start_step
            .max(params.normal_step)
            .max(params.stop_step);
        match &self.commands {
            Commands::Footprints(v) => {
                let own = |i: usize| self.step_times.get(i).copied().flatten();
                let paced: f64 = (0..v.len()).filter_map(own).sum();
                let unpaced = (0..v.len()).filter(|&i| own(i).is_none()).count();
                Some((unpaced as f64 + 3.0) * step + paced * (step / params.normal_step))
            }
            Commands::Timeline(v) => match v.last() {
                Some(last) if !last.input.is_stop() => None,
                _ => Some(v.iter().map(|i| i.t).fold(0.0, f64::max) + 3.0 * step),
            },
        }
    }

    /// A rough duration of the scenario, s: the timeline's last time, or each footprint's
    /// `step_ms` (1.1 s where it has none), plus 4 s for starting and stopping (for progress
    /// bars).
    pub fn expected_duration(&self) -> f64 {
        match &self.commands {
            Commands::Timeline(v) => v.iter().map(|i| i.t).fold(0.0, f64::max) + 4.0,
            Commands::Footprints(v) => {
                let own = |i: usize| self.step_times.get(i).copied().flatten().unwrap_or(1.1);
                (0..v.len()).map(own).sum::<f64>() + 4.0
            }
        }
    }
}

fn check(
    entry: &'static str,
    index: usize,
    key: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<(), ScenarioError> {
    if ok {
        Ok(())
    } else {
        Err(ScenarioError::Value {
            entry,
            index,
            key,
            value,
            expected,
        })
    }
}

fn footprints(steps: &[StepToml]) -> Result<Vec<Footprint>, ScenarioError> {
    let mut out = Vec::with_capacity(steps.len());
    for (i, s) in steps.iter().enumerate() {
        for (key, v) in [
            ("forward_mm", s.forward_mm),
            ("sideward_mm", s.sideward_mm),
            ("turn_deg", s.turn_deg),
        ] {
            check(
                "step",
                i + 1,
                key,
                v,
                v.is_finite(),
                "is not a finite number",
            )?;
        }
        out.push(Footprint::from_mm_deg(
            s.forward_mm,
            s.sideward_mm,
            s.turn_deg,
        ));
    }
    Ok(out)
}

/// Each `[[step]]`'s `step_ms` as seconds: a finite, positive number (whether the library's
/// pace families cover it is the generator's to say, per step).
fn step_times(steps: &[StepToml]) -> Result<Vec<Option<f64>>, ScenarioError> {
    let mut out = Vec::with_capacity(steps.len());
    for (i, s) in steps.iter().enumerate() {
        if let Some(ms) = s.step_ms {
            check(
                "step",
                i + 1,
                "step_ms",
                ms,
                ms.is_finite() && ms > 0.0,
                "must be a finite number of milliseconds > 0",
            )?;
        }
        out.push(s.step_ms.map(|ms| ms / 1e3));
    }
    if out.iter().all(Option::is_none) {
        out.clear();
    }
    Ok(out)
}

fn timeline(inputs: &[InputToml]) -> Result<Vec<TimedInput>, ScenarioError> {
    let mut out: Vec<TimedInput> = Vec::with_capacity(inputs.len());
    for (i, s) in inputs.iter().enumerate() {
        let t_ok = s.t_s.is_finite() && s.t_s >= 0.0;
        check(
            "input",
            i + 1,
            "t_s",
            s.t_s,
            t_ok,
            "must be finite and >= 0",
        )?;
        let input = Input {
            forward: s.forward,
            sideward: s.sideward,
            turn: s.turn,
        };
        if let Err(e) = input.check() {
            return Err(ScenarioError::Value {
                entry: "input",
                index: i + 1,
                key: e.component,
                value: e.value,
                expected: "must be in [-1, 1]",
            });
        }
        if let Some(prev) = out.last()
            && s.t_s < prev.t
        {
            return Err(ScenarioError::TimeOrder {
                index: i + 1,
                t: s.t_s,
                previous: prev.t,
            });
        }
        out.push(TimedInput { t: s.t_s, input });
    }
    Ok(out)
}

fn pushes(list: &[PushToml]) -> Result<Vec<Push>, ScenarioError> {
    let mut out = Vec::with_capacity(list.len());
    for (i, p) in list.iter().enumerate() {
        let push = Push {
            t: p.t_s,
            duration: p.duration_s,
            force: p.force_n,
            point: p.point_mm.map(|m| m.map(|v| v * 1e-3)),
        };
        if let Some((key, value, why)) = push.out_of_range() {
            check("push", i + 1, key, value, false, why)?;
        }
        out.push(push);
    }
    Ok(out)
}

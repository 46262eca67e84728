//! Walks: scenario files, running the walking pattern generator and the sequence manager over a
//! scenario, and the CSV export of the whole-body motion.
//!
//! Scenario format (TOML), either footprints or a joystick timeline:
//!
//! ```toml
//! first = "left"          # which foot swings first: "left" or "right"
//! clamp = false           # optional: clamp out-of-range footprints instead of rejecting them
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
//! ```

use std::fmt::Write as _;
use std::path::Path;

use gaitmix_core::library::PatternLibrary;
use gaitmix_core::load::LoadedRobot;
use gaitmix_core::model::Side;
pub use gaitmix_mixer::footprint::Rejected;
use gaitmix_mixer::footprint::{Footprint, Pose2};
use gaitmix_mixer::generator::Generator;
use gaitmix_mixer::mix::Patterns;
use gaitmix_mixer::planner::{Input, plan_step};
use gaitmix_mixer::sequence::{Tick, Walker};
use gaitmix_mixer::step::Step;
use nalgebra::UnitQuaternion;
use serde::Deserialize;

/// The shipped H6 pattern library, built into the binary.
pub static H6_LIBRARY: &[u8] = include_bytes!("../patterns/h6/library.gmp");

/// The notice the sequence manager gives before a step ends (Section 6.3: 100 ms).
pub const NOTICE_S: f64 = 0.1;

/// A scenario file.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Which foot swings first.
    #[serde(default = "default_first")]
    pub first: FirstFoot,
    /// Clamp out-of-range footprints instead of rejecting them.
    #[serde(default)]
    pub clamp: bool,
    /// Footprints.
    #[serde(default)]
    pub step: Vec<StepCmd>,
    /// Joystick timeline.
    #[serde(default)]
    pub input: Vec<InputCmd>,
}

/// Which foot swings first.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum FirstFoot {
    /// Left foot first.
    Left,
    /// Right foot first.
    Right,
}

fn default_first() -> FirstFoot {
    FirstFoot::Left
}

/// One footprint of a scenario.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StepCmd {
    /// Forward offset between the soles, mm.
    #[serde(default)]
    pub forward_mm: f64,
    /// Outward offset from the neutral stance, mm.
    #[serde(default)]
    pub sideward_mm: f64,
    /// Turn, degrees.
    #[serde(default)]
    pub turn_deg: f64,
}

/// One joystick input from time `t_s` on.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InputCmd {
    /// Time, s.
    pub t_s: f64,
    /// Forward component.
    #[serde(default)]
    pub forward: f64,
    /// Sideward component (left +).
    #[serde(default)]
    pub sideward: f64,
    /// Turn component (left +).
    #[serde(default)]
    pub turn: f64,
}

/// Why a scenario cannot run.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// Unreadable file.
    #[error("cannot read {0}: {1}")]
    Io(String, std::io::Error),
    /// Not a valid scenario.
    #[error("invalid scenario: {0}")]
    Parse(String),
    /// Both or neither of `step` and `input`.
    #[error("a scenario needs either [[step]] entries or [[input]] entries, not both")]
    Shape,
    /// The library does not serve the mixer.
    #[error("pattern library: {0}")]
    Library(String),
}

impl Scenario {
    /// Parses a scenario.
    pub fn parse(text: &str) -> Result<Self, ScenarioError> {
        let s: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Parse(e.to_string()))?;
        if s.step.is_empty() == s.input.is_empty() {
            return Err(ScenarioError::Shape);
        }
        Ok(s)
    }

    /// Reads a scenario file.
    pub fn read(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ScenarioError::Io(path.display().to_string(), e))?;
        Self::parse(&text)
    }
}

impl Scenario {
    /// What the scenario commands, for the closed loop of `gaitmix-sim`.
    pub fn commands(&self) -> gaitmix_sim::closed_loop::Commands {
        use gaitmix_sim::closed_loop::Commands;
        if self.step.is_empty() {
            Commands::Inputs(
                self.input
                    .iter()
                    .map(|i| {
                        (
                            i.t_s,
                            Input {
                                forward: i.forward,
                                sideward: i.sideward,
                                turn: i.turn,
                            },
                        )
                    })
                    .collect(),
            )
        } else {
            Commands::Footprints(
                self.step
                    .iter()
                    .map(|s| Footprint::from_mm_deg(s.forward_mm, s.sideward_mm, s.turn_deg))
                    .collect(),
            )
        }
    }
}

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
#[derive(Clone, Debug, PartialEq)]
pub struct Walk {
    /// Every 1 ms output.
    pub ticks: Vec<Tick>,
    /// The steps, in play order.
    pub played: Vec<Played>,
    /// Footprints that were rejected (the walk went on without them).
    pub rejected: Vec<Rejected>,
    /// Footprints that were clamped: (scenario index, requested, realised).
    pub clamped: Vec<(usize, Footprint, Footprint)>,
}

/// A walker on a library for a robot, at rest at the origin.
pub fn walker<'a>(
    robot: &LoadedRobot,
    lib: &'a [u8],
    first: Side,
) -> Result<Walker<'a>, ScenarioError> {
    let lib = PatternLibrary::parse_for(lib, robot.model.hash())
        .map_err(|e| ScenarioError::Library(e.to_string()))?;
    let patterns = Patterns::new(lib).map_err(|e| ScenarioError::Library(e.to_string()))?;
    let g = Generator::new(patterns, &robot.model.params, first, Pose2::default());
    Ok(Walker::new(g, NOTICE_S))
}

/// Runs a scenario to the end (at rest after the last step), at most `max_s` seconds.
pub fn run(
    robot: &LoadedRobot,
    lib: &[u8],
    sc: &Scenario,
    max_s: f64,
) -> Result<Walk, ScenarioError> {
    let first = match sc.first {
        FirstFoot::Left => Side::Left,
        FirstFoot::Right => Side::Right,
    };
    let mut w = walker(robot, lib, first)?;
    let dt = w.generator.patterns.lib.sample_period;
    let max_ticks = (max_s / dt) as usize;
    let mut walk = Walk {
        ticks: Vec::new(),
        played: Vec::new(),
        rejected: Vec::new(),
        clamped: Vec::new(),
    };
    let mut next_fp = 0usize;
    let last_input_t = sc.input.iter().map(|i| i.t_s).fold(0.0, f64::max);
    for k in 0..max_ticks {
        let tick = w.tick();
        if tick.step_started {
            if let Some(p) = walk.played.last_mut() {
                p.end_tick = k;
            }
            if let Some(step) = current_step(&w, &tick) {
                walk.played.push(Played {
                    step,
                    first_tick: k,
                    end_tick: k,
                    automatic: tick.stopping,
                });
            }
        }
        walk.ticks.push(tick);
        if tick.request_next && w.queued() == 0 {
            if !sc.step.is_empty() {
                // Footprint mode: feed the next footprint, skipping rejected ones.
                while next_fp < sc.step.len() {
                    let c = sc.step[next_fp];
                    let mut fp = Footprint::from_mm_deg(c.forward_mm, c.sideward_mm, c.turn_deg);
                    if sc.clamp {
                        let (cl, report) = w.generator.clamp(&fp);
                        if !report.is_none() {
                            walk.clamped.push((next_fp, fp, cl));
                        }
                        fp = cl;
                    }
                    next_fp += 1;
                    match w.command(&fp) {
                        Ok(_) => break,
                        Err(error) => walk.rejected.push(Rejected {
                            at: next_fp - 1,
                            footprint: fp,
                            error,
                        }),
                    }
                }
                // Done: every footprint given (or refused) and the walker at rest.
                if next_fp >= sc.step.len() && tick.kind.is_none() && w.queued() == 0 {
                    break;
                }
            } else {
                let t = tick.t;
                let input =
                    sc.input
                        .iter()
                        .rev()
                        .find(|i| i.t_s <= t)
                        .map_or(Input::default(), |i| Input {
                            forward: i.forward,
                            sideward: i.sideward,
                            turn: i.turn,
                        });
                let state = *w.state();
                if let Some(fp) = plan_step(&w.generator, &state, &input) {
                    if let Err(error) = w.command(&fp) {
                        walk.rejected.push(Rejected {
                            at: k,
                            footprint: fp,
                            error,
                        });
                    }
                } else if tick.kind.is_none() && t > last_input_t {
                    break;
                }
            }
        }
    }
    if let Some(p) = walk.played.last_mut() {
        p.end_tick = walk.ticks.len();
    }
    Ok(walk)
}

fn current_step(w: &Walker, tick: &Tick) -> Option<Step> {
    w.current().filter(|s| Some(s.kind) == tick.kind)
}

/// Writes the whole-body motion as CSV in the format of DESIGN.md: `t, base_x .. base_qz`, one
/// column per URDF joint (rad), `zmp_ref_x, zmp_ref_y`; every value as the shortest text that
/// reads back to the same `f64`.
pub fn csv(robot: &LoadedRobot, ticks: &[Tick], q: &[Vec<f64>]) -> String {
    let mut out = String::new();
    out.push_str("t,base_x,base_y,base_z,base_qw,base_qx,base_qy,base_qz");
    for n in &robot.joint_names {
        out.push(',');
        out.push_str(n);
    }
    out.push_str(",zmp_ref_x,zmp_ref_y\n");
    for (tk, qi) in ticks.iter().zip(q) {
        let s = &tk.sample;
        let r = UnitQuaternion::from_euler_angles(0.0, 0.0, s.torso.yaw);
        let _ = write!(
            out,
            "{},{},{},{},{},{},{},{}",
            tk.t, s.torso.x, s.torso.y, s.torso.z, r.w, r.i, r.j, r.k
        );
        for v in qi {
            let _ = write!(out, ",{v}");
        }
        let _ = writeln!(out, ",{},{}", s.zmp[0], s.zmp[1]);
    }
    out
}

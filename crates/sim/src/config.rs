//! [`LoopConfig`]: the settings of a closed-loop run, shared by the one-process loop
//! ([`crate::closed_loop`]) and the robot's side of a tick ([`crate::plant`]) wherever it runs.

use gaitmix_core::balancer::BalancerParams;
use gaitmix_core::load::LoadedRobot;
use gaitmix_core::model::Side;
use gaitmix_mixer::capture::CaptureParams;
use gaitmix_mixer::scenario::Push;

use crate::stop::StopFlag;
use crate::world::SimConfig;

/// Settings of a closed-loop run.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopConfig {
    /// Simulation.
    pub sim: SimConfig,
    /// Balancer.
    pub balancer: BalancerParams,
    /// Pushes on the torso.
    pub pushes: Vec<Push>,
    /// Stepping to catch a push (off by default; [`gaitmix_mixer::capture`]).
    pub capture: CaptureParams,
    /// Log a frame every this many ticks.
    pub log_every: usize,
    /// Longest run, s.
    pub max_s: f64,
    /// Which foot swings first.
    pub first: Side,
    /// The pattern library's pace families (`gaitmix_robots::paces`), for steps at other step
    /// times than the library's own; none by default.
    pub paces: Vec<std::borrow::Cow<'static, [u8]>>,
    /// How the step planner chooses step times (a scenario's `cadence`).
    pub cadence: gaitmix_mixer::Cadence,
    /// Raised (by a signal handler, another thread) to end the run early: the loop checks it
    /// every tick, finishes the log and returns a [`Report`](crate::report::Report) with `interrupted` set.
    pub stop: StopFlag,
}

impl LoopConfig {
    /// The defaults with the robot's own `[servo]` and `[balancer]` sections.
    pub fn for_robot(robot: &LoadedRobot) -> Self {
        LoopConfig {
            sim: SimConfig::for_robot(robot),
            balancer: robot.balancer.unwrap_or_default(),
            capture: CaptureParams {
                height: robot.model.params.torso_height,
                ..CaptureParams::default()
            },
            ..LoopConfig::default()
        }
    }
}

impl Default for LoopConfig {
    fn default() -> Self {
        LoopConfig {
            sim: SimConfig::default(),
            balancer: BalancerParams::default(),
            pushes: Vec::new(),
            capture: CaptureParams::default(),
            log_every: 20,
            max_s: 300.0,
            first: Side::Left,
            paces: Vec::new(),
            cadence: gaitmix_mixer::Cadence::Fixed,
            stop: StopFlag::default(),
        }
    }
}

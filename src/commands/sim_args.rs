//! The options of a simulated run, shared by `demo`, `sim`, `sim --teleop`, `launch` and `node`,
//! and the closed loop's settings and pattern library they give.

use std::path::PathBuf;

use anyhow::Context;
use gaitmix::core::load::LoadedRobot;
use gaitmix::mixer::scenario::Scenario;
use gaitmix::sim::closed_loop::{LoopConfig, StopFlag};

use super::check_range;

/// Arguments shared by `demo` and `sim`.
#[derive(clap::Args)]
pub struct SimArgs {
    /// The robot's robot.toml; the built-in H6 when omitted.
    #[arg(long)]
    pub(crate) robot: Option<PathBuf>,
    /// A pattern-library folder; the built-in H6 library when omitted.
    #[arg(long)]
    pub(crate) library: Option<PathBuf>,
    /// MCAP log to write, and its picture beside it (`walk.mcap` -> `walk.svg`). `demo`'s
    /// default names the run: demo.mcap, or demo-no-balancer.mcap, demo-servo-all.mcap, ... for
    /// the options that change it.
    #[arg(long)]
    pub(crate) log: Option<PathBuf>,
    /// Switch the online balancer off.
    #[arg(long)]
    pub(crate) no_balancer: bool,
    /// Step to catch a push: when the capture point (from the torso's tilt and rate) leaves
    /// the balancer's range, the step being played and the next ones move towards the fall,
    /// within the step limits (beyond the paper).
    #[arg(long)]
    pub(crate) push_stepping: bool,
    /// Seed of the sensor noise (--noise-n) and, in `demo`, of the times and directions of the
    /// pushes of its comparison run.
    #[arg(long, default_value_t = 7)]
    pub(crate) seed: u64,
    /// Servo every joint on its own PD motor (arms, head and toes too) instead of holding the
    /// joints outside the legs at their targets as an ideally stiff servo; about half as fast.
    #[arg(long)]
    pub(crate) servo_all: bool,
    /// Standard deviation of the noise on each sole sensor force, N (0: none; at most 1e4).
    #[arg(long, default_value_t = 0.0)]
    pub(crate) noise_n: f64,
    /// Serve a live view to Foxglove (its WebSocket protocol) on HOST:PORT, default
    /// 127.0.0.1:8765 (`--live=0.0.0.0:9000`; port 0: any free one, printed); the run then keeps
    /// to the wall clock. See docs/live.md.
    #[cfg(feature = "live")]
    #[arg(long, value_name = "HOST:PORT", num_args = 0..=1, require_equals = true,
          default_missing_value = gaitmix::live::DEFAULT_ADDR)]
    pub(crate) live: Option<String>,
    /// With --live: start the run once a Foxglove client has subscribed.
    #[cfg(feature = "live")]
    #[arg(long, requires = "live")]
    pub(crate) wait_client: bool,
}

/// Largest `--noise-n`, N (a hundred times the robot's weight on one sensor is no sensor).
const MAX_NOISE_N: f64 = 1e4;
impl SimArgs {
    /// These options as command-line arguments (without `--log`), for the nodes `gaitmix launch`
    /// starts.
    pub(crate) fn forwarded(&self) -> Vec<String> {
        let mut v = vec!["--seed".to_string(), self.seed.to_string()];
        if let Some(r) = &self.robot {
            v.extend(["--robot".to_string(), r.display().to_string()]);
        }
        if let Some(l) = &self.library {
            v.extend(["--library".to_string(), l.display().to_string()]);
        }
        if self.no_balancer {
            v.push("--no-balancer".to_string());
        }
        if self.servo_all {
            v.push("--servo-all".to_string());
        }
        if self.push_stepping {
            v.push("--push-stepping".to_string());
        }
        if self.noise_n > 0.0 {
            v.extend(["--noise-n".to_string(), self.noise_n.to_string()]);
        }
        v
    }
}

/// Arguments of `gaitmix sim`.
#[derive(clap::Args)]
pub struct ScenarioArgs {
    /// The scenario (the `gaitmix run` format); none with --teleop.
    #[cfg_attr(feature = "live", arg(required_unless_present = "teleop"))]
    pub(crate) scenario: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) common: SimArgs,
    /// Longest simulated walk, s (at most a day). Default: 300 s, and a scenario that may be
    /// longer is refused; with --max-s a longer walk is cut there, with a warning.
    #[arg(long)]
    pub(crate) max_s: Option<f64>,
    /// Drive the robot by hand from the keyboard (arrows or W/A/S/D walk, Q/E turn, space
    /// stops, Esc ends) in real time instead of a scenario, with the live view (--live, on its
    /// default address unless given).
    #[cfg(feature = "live")]
    #[arg(long, conflicts_with = "scenario")]
    pub(crate) teleop: bool,
    /// With --teleop: drive from a gamepad (left stick walks, right stick turns, South stops,
    /// Start ends) instead of the keyboard.
    #[cfg(feature = "gamepad")]
    #[arg(long, requires = "teleop")]
    pub(crate) gamepad: bool,
}

/// The pattern library of `args` (`--library`, or the built-in one).
pub(crate) fn library(args: &SimArgs) -> anyhow::Result<std::borrow::Cow<'static, [u8]>> {
    gaitmix::robots::library(args.library.as_deref()).context("reading the pattern library")
}

pub(crate) fn config(
    robot: &LoadedRobot,
    sc: &Scenario,
    args: &SimArgs,
    stop: &StopFlag,
) -> anyhow::Result<LoopConfig> {
    check_range("--noise-n", args.noise_n, 0.0, MAX_NOISE_N)?;
    let mut cfg = LoopConfig {
        first: sc.first,
        stop: stop.clone(),
        paces: gaitmix::robots::paces(args.library.as_deref())
            .context("reading the pattern library's pace families")?,
        cadence: sc.cadence,
        pushes: sc.pushes.clone(),
        ..LoopConfig::for_robot(robot)
    };
    super::warn_unpaced("the scenario", sc.cadence, cfg.paces.len());
    cfg.balancer.enabled = !args.no_balancer;
    cfg.capture.enabled = args.push_stepping;
    cfg.sim.weld_upper_body = !args.servo_all;
    if args.noise_n > 0.0 {
        cfg.sim.noise = Some(gaitmix::sim::sensors::SensorNoise {
            seed: args.seed,
            force_std: args.noise_n,
        });
    }
    Ok(cfg)
}

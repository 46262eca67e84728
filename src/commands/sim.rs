//! `gaitmix demo` and `gaitmix sim SCENARIO.toml`: the closed loop of Figure 8 on the simulated
//! robot, logged to MCAP.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::check_range;
use super::progress::Progress;
use anyhow::{Context, bail};
use gaitmix::core::load::LoadedRobot;
use gaitmix::core::rng::SplitMix64;
use gaitmix::mixer::scenario::Scenario;
use gaitmix::sim::closed_loop::{Live, LoopConfig, Push, StopFlag, run_live};
use gaitmix::sim::report::Report;

/// The demo walk (examples/demo.toml), built in.
pub const DEMO: &str = include_str!("../../examples/demo.toml");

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
    no_balancer: bool,
    /// Step to catch a push: when the capture point (from the torso's tilt and rate) leaves
    /// the balancer's range, the step being played and the next ones move towards the fall,
    /// within the step limits (beyond the paper).
    #[arg(long)]
    pub(crate) push_stepping: bool,
    /// Seed of the sensor noise (--noise-n) and, in `demo`, of the times and directions of the
    /// pushes of its comparison run.
    #[arg(long, default_value_t = 7)]
    seed: u64,
    /// Servo every joint on its own PD motor (arms, head and toes too) instead of holding the
    /// joints outside the legs at their targets as an ideally stiff servo; about half as fast.
    #[arg(long)]
    servo_all: bool,
    /// Standard deviation of the noise on each sole sensor force, N (0: none; at most 1e4).
    #[arg(long, default_value_t = 0.0)]
    noise_n: f64,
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
/// Default limit of a `sim` run, s.
const DEFAULT_MAX_S: f64 = 300.0;
/// Largest `--max-s` of `sim`, s (a day).
const MAX_MAX_S: f64 = 86_400.0;

/// A run stopped by SIGINT or SIGTERM: its log was finished; the process exits with
/// 128 + the signal number, as a shell reports a process the signal ended.
#[derive(Debug, thiserror::Error)]
#[error("interrupted by {name}{at}{log}")]
pub struct Interrupted {
    /// `SIGINT` or `SIGTERM`.
    name: &'static str,
    /// The signal number.
    signal: i32,
    /// Where the run was (the simulated time reached), as text.
    at: String,
    /// What became of the log, as text (empty without a log).
    log: String,
}

impl Interrupted {
    /// A run of processes (`gaitmix launch`) that `signal` stopped; `log` as in the message.
    pub(crate) fn of_processes(signal: i32, log: String) -> Self {
        Interrupted {
            name: signal_name(signal),
            signal,
            at: ": the nodes were stopped in order".to_string(),
            log,
        }
    }

    /// The exit code: 128 + the signal number (130 for SIGINT, 143 for SIGTERM).
    pub fn exit_code(&self) -> u8 {
        u8::try_from(128 + self.signal).unwrap_or(1)
    }
}

/// The stop flag of the closed loop, raised by SIGINT (Ctrl-C) and SIGTERM, and which of them
/// came. A second signal while the run finishes its log ends the process at once (exit 130).
pub(crate) fn stop_on_signals() -> anyhow::Result<(StopFlag, Arc<AtomicUsize>)> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let stop = StopFlag::new();
    let which = Arc::new(AtomicUsize::new(0));
    for sig in [SIGINT, SIGTERM] {
        // Registered first, so that only a signal arriving after the flag is raised exits.
        signal_hook::flag::register_conditional_shutdown(sig, 130, Arc::clone(stop.as_atomic()))
            .context("installing the signal handlers")?;
        signal_hook::flag::register_usize(sig, Arc::clone(&which), sig as usize)
            .context("installing the signal handlers")?;
        signal_hook::flag::register(sig, Arc::clone(stop.as_atomic()))
            .context("installing the signal handlers")?;
    }
    Ok((stop, which))
}

/// `SIGTERM` or `SIGINT`.
fn signal_name(signal: i32) -> &'static str {
    if signal == signal_hook::consts::SIGTERM {
        "SIGTERM"
    } else {
        "SIGINT"
    }
}

/// The error of a run that `which` (a signal number) interrupted.
pub(crate) fn interrupted(which: &AtomicUsize, r: &Report, log: Option<&Path>) -> Interrupted {
    let signal = which.load(Ordering::Relaxed) as i32;
    Interrupted {
        name: signal_name(signal),
        signal,
        at: format!(" at t = {:.3} s simulated", r.sim_s),
        log: log.map_or(String::new(), |l| {
            format!(
                "; the log {} is complete ({} messages)",
                l.display(),
                r.log_messages
            )
        }),
    }
}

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

/// Arguments of `gaitmix demo`.
#[derive(clap::Args)]
pub struct DemoArgs {
    #[command(flatten)]
    common: SimArgs,
    /// Only the main run (skip the balancer-off and push comparisons).
    #[arg(long)]
    quick: bool,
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

pub(crate) fn library(args: &SimArgs) -> anyhow::Result<std::borrow::Cow<'static, [u8]>> {
    gaitmix::robots::library(args.library.as_deref()).context("reading the pattern library")
}

fn simulate(
    robot: &LoadedRobot,
    lib: &[u8],
    sc: &Scenario,
    cfg: &LoopConfig,
    log: Option<&Path>,
    label: &str,
    live: Live<'_>,
) -> anyhow::Result<Report> {
    let mut progress = Progress::new(label, sc.expected_duration());
    let r = run_live(robot, lib, sc.script(), cfg, log, live, &mut |t| {
        progress.at(t)
    });
    progress.finish(r.as_ref().map_or(0.0, |r| r.sim_s));
    Ok(r?)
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

/// What the columns of the run table mean (printed under it, and in docs/simulation.md).
pub const TABLE_LEGEND: &str = "\
steps:           steps played; fell: when the robot fell, s of simulated time (torso below 80 % of its height or tilted over 15 deg), or no
fp mm / fp deg:  largest footprint error: the landed swing sole relative to the landed stance sole, against the commanded footprint
drift mm/deg:    largest distance (and yaw) of a landing from where it was planned in the world: the slip of all steps so far
ZMP mean/p95 mm: closed loop: |measured centre of pressure - reference ZMP| over the ticks in contact, mean and 95th percentile,
                 each foot's exact centre of pressure on its planned sole (not `verify`'s whole-body error of the mixed pattern itself, 0.26 mm)
in 10mm %:       share of the ticks in contact whose centre of pressure lies 10 mm or more inside the support polygon
min h mm:        lowest torso height; tilt deg: largest torso tilt
RTF:             real-time factor: simulated seconds per wall-clock second (logging included)";

pub(crate) fn print_table(rows: &[(&str, &Report)]) -> anyhow::Result<()> {
    outln!(
        "{:<26} {:>5} {:>5} {:>6} {:>6} {:>12} {:>11} {:>10} {:>9} {:>8} {:>8} {:>6}",
        "run",
        "steps",
        "fell",
        "fp mm",
        "fp deg",
        "drift mm/deg",
        "ZMP mean mm",
        "ZMP p95 mm",
        "in 10mm %",
        "min h mm",
        "tilt deg",
        "RTF"
    )?;
    for (name, r) in rows {
        let fell = match r.fell_at {
            Some(t) if r.fell => format!("{t:.1}s"),
            _ => "no".to_string(),
        };
        outln!(
            "{:<26} {:>5} {:>5} {:>6.1} {:>6.2} {:>12} {:>11.1} {:>10.1} {:>9.2} {:>8.0} {:>8.2} {:>6.1}",
            name,
            r.steps,
            fell,
            r.max_footprint_error() * 1e3,
            r.max_footprint_yaw_error().to_degrees(),
            format!(
                "{:.1}/{:.2}",
                r.max_world_drift() * 1e3,
                r.max_world_yaw_drift().to_degrees()
            ),
            r.zmp_error_avg * 1e3,
            r.zmp_error_p95 * 1e3,
            r.zmp_inside * 100.0,
            r.min_torso_height * 1e3,
            r.max_tilt.to_degrees(),
            r.real_time_factor()
        )?;
    }
    outln!("{TABLE_LEGEND}")?;
    Ok(())
}

/// Each run's servo steps at the actuator limits (the URDF efforts times `[servo]
/// torque_scale`, the URDF velocity limits), with the three joints that spent the most there.
pub(crate) fn print_saturation(
    robot: &LoadedRobot,
    rows: &[(&str, &Report)],
) -> anyhow::Result<()> {
    for (name, r) in rows {
        let s = &r.saturation;
        outln!(
            "servo limits, {name}: joint-steps at the torque limit {}, at the velocity limit {} (of {} steps); worst: {}",
            s.torque_total(),
            s.velocity_total(),
            s.ticks,
            s.summary(&robot.joint_names, 3)
        )?;
    }
    Ok(())
}

/// The footprints the generator refused: by scenario index (footprints) or time (joystick).
pub(crate) fn print_rejected(r: &Report, sc: &Scenario, dt: f64) -> anyhow::Result<()> {
    for x in &r.rejected {
        if sc.is_timeline() {
            outln!("rejected footprint at t = {:.3} s {x}", x.at as f64 * dt)?;
        } else {
            outln!("rejected footprint {} {x}", x.at + 1)?;
        }
    }
    Ok(())
}

/// Draws the log's picture beside it (`walk.mcap` -> `walk.svg`).
fn picture(robot: &LoadedRobot, log: &Path, title: &str) -> anyhow::Result<()> {
    let out = log.with_extension("svg");
    let (_, text) = gaitmix::plot::plot_log(log, &robot.model, title)
        .with_context(|| format!("drawing {}", log.display()))?;
    gaitmix::output::write_file(&out, text.as_bytes())
        .with_context(|| format!("writing {}", out.display()))?;
    outln!("picture: {}", out.display())?;
    Ok(())
}

/// What ran and how it ended, for a picture's title: "balancer on, 45 steps, t = 47.5 s" or
/// "balancer off, fell at step 12 / t = 11.8 s".
fn outcome(cfg: &LoopConfig, r: &Report) -> String {
    let balancer = if cfg.balancer.enabled {
        "balancer on"
    } else {
        "balancer off"
    };
    match r.fell_at {
        Some(t) if r.fell => format!("{balancer}, fell at step {} / t = {t:.1} s", r.steps),
        _ => format!("{balancer}, {} steps, t = {:.1} s", r.steps, r.sim_s),
    }
}

/// The default log of `demo`: `demo.mcap`, named after each option that changes the run
/// (`demo-no-balancer.mcap`, `demo-tern-servo-all.mcap`), so that runs do not overwrite each
/// other's files.
fn demo_log_name(args: &SimArgs, robot: &str) -> PathBuf {
    let mut name = String::from("demo");
    if args.robot.is_some() {
        name.push('-');
        name.push_str(&robot.to_lowercase());
    }
    if let Some(lib) = args.library.as_ref().and_then(|l| l.file_name()) {
        name.push('-');
        name.push_str(&lib.to_string_lossy());
    }
    for (on, tag) in [
        (args.no_balancer, "-no-balancer"),
        (args.push_stepping, "-push-stepping"),
        (args.servo_all, "-servo-all"),
        (args.noise_n > 0.0, "-noise"),
    ] {
        if on {
            name.push_str(tag);
        }
    }
    PathBuf::from(format!("{name}.mcap"))
}

/// Three push times, seeded, spread over the walk.
fn pushes(seed: u64, end: f64) -> Vec<Push> {
    let mut rng = SplitMix64::new(seed);
    (0..3)
        .map(|k| {
            let t = end * (k as f64 + 0.2 + 0.6 * rng.unit()) / 3.0;
            let a = rng.unit() * std::f64::consts::TAU;
            Push::at_com(t, 0.1, [30.0 * a.cos(), 30.0 * a.sin(), 0.0])
        })
        .collect()
}

/// `gaitmix demo`.
pub fn demo(args: &DemoArgs) -> anyhow::Result<()> {
    let robot = super::load_robot(args.common.robot.as_deref())?;
    let lib = library(&args.common)?;
    let sc = Scenario::parse(DEMO)?;
    let log = args
        .common
        .log
        .clone()
        .unwrap_or_else(|| demo_log_name(&args.common, &robot.model.name));
    let (stop, which) = stop_on_signals()?;
    let cfg = config(&robot, &sc, &args.common, &stop)?;
    let server = super::live::serve(&args.common, &robot)?;
    let live = super::live::parts(server.as_ref());
    let main = simulate(&robot, &lib, &sc, &cfg, Some(&log), "demo walk", live)?;
    drop(server);
    if main.interrupted {
        return Err(interrupted(&which, &main, Some(&log)).into());
    }
    let mut rows: Vec<(String, Report)> = vec![(
        if cfg.balancer.enabled {
            "demo, balancer on"
        } else {
            "demo, balancer off"
        }
        .into(),
        main.clone(),
    )];
    if !args.quick {
        let off = LoopConfig {
            balancer: gaitmix::core::balancer::BalancerParams {
                enabled: !cfg.balancer.enabled,
                ..cfg.balancer
            },
            ..cfg.clone()
        };
        let r = simulate(&robot, &lib, &sc, &off, None, "comparison", Live::default())?;
        if r.interrupted {
            return Err(interrupted(&which, &r, None).into());
        }
        rows.push((
            if off.balancer.enabled {
                "balancer on"
            } else {
                "balancer off"
            }
            .into(),
            r,
        ));
        // The scenario's own pushes and three more.
        let mut pushed = cfg.clone();
        pushed.pushes.extend(pushes(args.common.seed, main.sim_s));
        let r = simulate(&robot, &lib, &sc, &pushed, None, "pushes", Live::default())?;
        if r.interrupted {
            return Err(interrupted(&which, &r, None).into());
        }
        rows.push((format!("3 x 30 N pushes (seed {})", args.common.seed), r));
    }
    let view: Vec<(&str, &Report)> = rows.iter().map(|(n, r)| (n.as_str(), r)).collect();
    print_table(&view)?;
    print_saturation(&robot, &view)?;
    print_rejected(&main, &sc, cfg.sim.dt)?;
    outln!(
        "steps: {} (* an automatic stopping step)",
        main.kinds.join(" ")
    )?;
    outln!(
        "log: {} ({} messages); open it in Foxglove",
        log.display(),
        main.log_messages
    )?;
    let title = format!(
        "{}: the demo walk on the simulated robot, {}",
        robot.model.name,
        outcome(&cfg, &main)
    );
    picture(&robot, &log, &title)
}

/// `gaitmix sim SCENARIO.toml`.
pub fn sim(args: &ScenarioArgs) -> anyhow::Result<()> {
    #[cfg(feature = "live")]
    if args.teleop {
        return super::live::teleop(args);
    }
    let Some(scenario) = args.scenario.as_deref() else {
        bail!("sim: a scenario is needed");
    };
    let robot = super::load_robot(args.common.robot.as_deref())?;
    let lib = library(&args.common)?;
    let sc =
        Scenario::read(scenario).with_context(|| format!("scenario {}", scenario.display()))?;
    let (stop, which) = stop_on_signals()?;
    let mut cfg = config(&robot, &sc, &args.common, &stop)?;
    cfg.max_s = super::time_limit(
        &sc,
        scenario,
        &robot.model.params,
        args.max_s,
        DEFAULT_MAX_S,
        MAX_MAX_S,
    )?;
    let log = args.common.log.as_deref();
    let server = super::live::serve(&args.common, &robot)?;
    let r = simulate(
        &robot,
        &lib,
        &sc,
        &cfg,
        log,
        "simulating",
        super::live::parts(server.as_ref()),
    )?;
    drop(server);
    if r.interrupted {
        return Err(interrupted(&which, &r, log).into());
    }
    print_table(&[("scenario", &r)])?;
    print_saturation(&robot, &[("scenario", &r)])?;
    print_rejected(&r, &sc, cfg.sim.dt)?;
    if args.common.noise_n > 0.0 {
        outln!(
            "sensor noise {} N per load cell: the balancer's input is off the true centre of pressure by {:.1} mm RMS",
            args.common.noise_n,
            r.sensed_error_rms * 1e3
        )?;
    }
    if !r.footprints.is_empty() {
        outln!(
            "each step: where the swing sole landed relative to the stance sole (x forward, y left, \
             mm; yaw deg), commanded (to the planned stance sole) and achieved (to the simulated \
             one), and the distance between the two"
        )?;
    }
    for f in &r.footprints {
        let c = f.stance_commanded.relative(&f.commanded);
        let a = f.stance_achieved.relative(&f.achieved);
        outln!(
            "  step {:>3} {:<5} commanded ({:+7.1}, {:+7.1} mm, {:+6.1} deg) achieved ({:+7.1}, {:+7.1} mm, {:+6.1} deg)  error {:.1} mm {:.2} deg",
            f.index,
            format!("{:?}", f.foot),
            c.x * 1e3,
            c.y * 1e3,
            c.yaw.to_degrees(),
            a.x * 1e3,
            a.y * 1e3,
            a.yaw.to_degrees(),
            f.position_error() * 1e3,
            f.yaw_error().to_degrees()
        )?;
    }
    if let Some(l) = log {
        outln!("log: {} ({} messages)", l.display(), r.log_messages)?;
        let title = format!(
            "{}: {} on the simulated robot, {}",
            robot.model.name,
            scenario.display(),
            outcome(&cfg, &r)
        );
        picture(&robot, l, &title)?;
    }
    if r.steps == 0 && !r.rejected.is_empty() {
        bail!(
            "{}: no step played: the generator refused all {} footprint(s) (above)",
            scenario.display(),
            r.rejected.len()
        );
    }
    super::check_cut(r.cut, scenario, cfg.max_s, args.max_s.is_some())
}

//! `gaitmix demo` and `gaitmix sim SCENARIO.toml`: the closed loop of Figure 8 on the simulated
//! robot, logged to MCAP.

use std::path::{Path, PathBuf};

use super::interrupt::{interrupted, stop_on_signals};
use super::progress::Progress;
pub use super::sim_args::{ScenarioArgs, SimArgs};
use super::sim_args::{config, library};
use super::table::{print_rejected, print_saturation, print_table};
use anyhow::{Context, bail};
use gaitmix::core::load::LoadedRobot;
use gaitmix::core::rng::SplitMix64;
use gaitmix::mixer::scenario::Scenario;
use gaitmix::sim::closed_loop::{Live, LoopConfig, Push, run_live};
use gaitmix::sim::report::Report;

/// The demo walk (examples/demo.toml), built in.
pub const DEMO: &str = include_str!("../../examples/demo.toml");

/// Default limit of a `sim` run, s.
pub(crate) const DEFAULT_MAX_S: f64 = 300.0;
/// Largest `--max-s` of `sim`, s (a day).
pub(crate) const MAX_MAX_S: f64 = 86_400.0;

/// Arguments of `gaitmix demo`.
#[derive(clap::Args)]
pub struct DemoArgs {
    #[command(flatten)]
    common: SimArgs,
    /// Only the main run (skip the balancer-off and push comparisons).
    #[arg(long)]
    quick: bool,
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

/// Refuses a log (or its picture beside it, [`picture`]) that would be written over one of the
/// run's inputs (the robot, its library, `others`), or a log that its own picture would replace
/// (`--log walk.svg`), before the run starts.
fn refuse_outputs_over_inputs(
    common: &SimArgs,
    robot: &LoadedRobot,
    log: &Path,
    others: &[&Path],
) -> anyhow::Result<()> {
    let read = super::inputs(
        common.robot.as_deref(),
        Some(robot),
        common.library.as_deref(),
        others,
    );
    super::refuse_input(log, &read)?;
    let svg = log.with_extension("svg");
    if svg == log {
        bail!(
            "--log {}: its picture would be written over it ({}); give the log another extension, .mcap",
            log.display(),
            svg.display()
        );
    }
    super::refuse_input(&svg, &read)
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
        name.push_str(&gaitmix::output::file_name_part(&robot.to_lowercase()));
    }
    if let Some(lib) = args.library.as_ref().and_then(|l| l.file_name()) {
        name.push('-');
        name.push_str(&gaitmix::output::file_name_part(&lib.to_string_lossy()));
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
    refuse_outputs_over_inputs(&args.common, &robot, &log, &[])?;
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
    if let Some(l) = log {
        refuse_outputs_over_inputs(&args.common, &robot, l, &[scenario])?;
    }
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
    super::check_cut(r.cut, scenario, cfg.max_s, args.max_s.is_some())?;
    super::check_refused(r.rejected.len(), scenario)
}

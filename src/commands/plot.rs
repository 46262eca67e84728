//! `gaitmix plot LOG.mcap`: a picture of a simulated walk from its MCAP log.

use std::path::PathBuf;

use anyhow::Context;
use gaitmix::core::load::LoadedRobot;
use gaitmix::sim::log::LogEnd;

/// Arguments of `gaitmix plot`.
#[derive(clap::Args)]
pub struct Args {
    /// An MCAP log written by `gaitmix demo` or `gaitmix sim --log`.
    log: PathBuf,
    /// The SVG to write; the log's name with `.svg` when omitted.
    #[arg(long, short)]
    out: Option<PathBuf>,
    /// The robot's robot.toml (for the sole size); the built-in H6 when omitted.
    #[arg(long)]
    robot: Option<PathBuf>,
}

/// Length and width of the robot's sole rectangle, m.
pub fn sole_size(robot: &LoadedRobot) -> [f64; 2] {
    let s = &robot.model.params.sole;
    [s.front + s.back, s.inner + s.outer]
}

/// `gaitmix plot`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let robot = super::load_robot(args.robot.as_deref())?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| args.log.with_extension("svg"));
    let title = format!("{}: {}", robot.model.name, args.log.display());
    let (trace, text) = gaitmix::plot::plot_log(&args.log, sole_size(&robot), &title)
        .with_context(|| format!("plotting {}", args.log.display()))?;
    if trace.end == LogEnd::Truncated {
        eprintln!(
            "warning: {} ends without its summary and footer (a killed run, or a cut file): \
             drawn up to its last complete record, t = {:.3} s; `gaitmix log recover` writes a \
             complete copy",
            args.log.display(),
            trace.zmp.last().map_or(0.0, |z| z.0)
        );
    }
    gaitmix::output::write_file(&out, text.as_bytes())
        .with_context(|| format!("writing {}", out.display()))?;
    outln!(
        "picture: {} ({} footprints)",
        out.display(),
        trace.steps.len()
    )?;
    Ok(())
}

//! `gaitmix plot LOG.mcap`: a picture of a simulated walk from its MCAP log.

use std::path::PathBuf;

use anyhow::Context;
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

/// `gaitmix plot`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let robot = super::load_robot(args.robot.as_deref())?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| args.log.with_extension("svg"));
    super::refuse_input(
        &out,
        &super::inputs(args.robot.as_deref(), Some(&robot), None, &[&args.log]),
    )?;
    let title = format!("{}: {}", robot.model.name, args.log.display());
    let (trace, text) = gaitmix::plot::plot_log(&args.log, &robot.model, &title)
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

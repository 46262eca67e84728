//! `gaitmix run SCENARIO.toml`: the step-sequence runner. Plays a scenario through the walking
//! pattern generator and the sequence manager, prints a table per step and the whole-body ZMP
//! figures, and optionally exports the motion as CSV.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use gaitmix::core::pose::BodyReference;
use gaitmix::export::csv;

use gaitmix::mixer::mix::Mix;
use gaitmix::mixer::play::{Walk, play};
use gaitmix::mixer::scenario::Scenario;
use gaitmix::mixer::walker::Walker;
use gaitmix::patterns::wholebody::{evaluate, joint_vectors};

/// Arguments of `gaitmix run`.
#[derive(clap::Args)]
pub struct Args {
    /// The scenario (footprints or joystick timeline; see docs/walking.md).
    scenario: PathBuf,
    /// Export the whole-body motion at 1 ms as CSV (the format is in docs/walking.md).
    #[arg(long)]
    export: Option<PathBuf>,
    /// The robot's robot.toml; the built-in H6 when omitted.
    #[arg(long)]
    robot: Option<PathBuf>,
    /// A pattern-library folder; the built-in H6 library when omitted.
    #[arg(long)]
    library: Option<PathBuf>,
    /// Longest walk to play, s (at most 1800: the whole-body evaluation keeps every 1 ms
    /// sample, about 6 MB a second). Default: 600 s, and a scenario that may be longer is
    /// refused; with --max-s a longer walk is cut there, with a warning.
    #[arg(long)]
    max_s: Option<f64>,
}

/// What the columns of the step table mean (printed under it).
pub const RUN_LEGEND: &str = "\
kind: the step's group (* an automatic stopping step); fwd mm / side mm / turn deg: its footprint, the swing sole
  relative to the stance sole (forward, outward from the neutral stance, turn); weights: #pattern:weight of the mixture
avg mm / max mm: mean and largest whole-body ZMP error of the step (Eq. (2) at 1 ms through IK, against its reference ZMP)";

/// Default limit of a walk, s.
const DEFAULT_MAX_S: f64 = 600.0;
/// Largest `--max-s`, s.
const MAX_MAX_S: f64 = 1800.0;

fn weights(m: &Mix) -> String {
    (0..m.n)
        .map(|k| format!("#{}:{:.3}", m.idx[k], m.w[k]))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Runs the scenario.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let robot = super::load_robot(args.robot.as_deref())?;
    if let Some(export) = &args.export {
        let read = super::inputs(
            args.robot.as_deref(),
            Some(&robot),
            args.library.as_deref(),
            &[&args.scenario],
        );
        super::refuse_input(export, &read)?;
    }
    let scenario = Scenario::read(&args.scenario)
        .with_context(|| format!("scenario {}", args.scenario.display()))?;
    let max_s = super::time_limit(
        &scenario,
        &args.scenario,
        &robot.model.params,
        args.max_s,
        DEFAULT_MAX_S,
        MAX_MAX_S,
    )?;
    let lib_bytes =
        gaitmix::robots::library(args.library.as_deref()).context("reading the pattern library")?;
    let paces = gaitmix::robots::paces(args.library.as_deref())
        .context("reading the pattern library's pace families")?;
    let paces: Vec<&[u8]> = paces.iter().map(|p| p.as_ref()).collect();
    super::warn_unpaced(args.scenario.display(), scenario.cadence, paces.len());
    let mut walker = Walker::from_paces(&lib_bytes, &paces, &robot.model, scenario.first)?;
    walker.set_cadence(scenario.cadence);
    let dt = walker.dt();
    let walk = play(&mut walker, scenario.script(), (max_s / dt) as usize);
    super::check_cut(walk.cut, &args.scenario, max_s, args.max_s.is_some())?;
    if walk.played.is_empty() {
        return no_step(&scenario, &walk, dt, &args.scenario, args.export.as_deref());
    }
    let samples: Vec<BodyReference> = walk.ticks.iter().map(|t| t.sample).collect();
    let eval = evaluate(&robot.model, &samples, dt).context("whole-body evaluation of the walk")?;
    outln!(
        "{:>3} {:<5} {:<11} {:>8} {:>8} {:>8}  {:<40} {:<32} {:>8} {:>8}",
        "#",
        "foot",
        "kind",
        "fwd mm",
        "side mm",
        "turn deg",
        "x-z / turning weights",
        "y-z weights",
        "avg mm",
        "max mm"
    )?;
    for (i, p) in walk.played.iter().enumerate() {
        let s = &p.step;
        let range = p.first_tick.max(1)..p.end_tick.min(samples.len() - 1);
        let n = range.len().max(1) as f64;
        let avg = eval.error[range.clone()].iter().sum::<f64>() / n;
        let max = eval.error[range.clone()]
            .iter()
            .cloned()
            .fold(0.0, f64::max);
        let kind = format!("{:?}{}", s.kind, if p.automatic { "*" } else { "" });
        let ym = if s.y_mix == s.x_mix {
            "(same)".to_string()
        } else {
            weights(&s.y_mix)
        };
        outln!(
            "{:>3} {:<5} {:<11} {:>8.1} {:>8.1} {:>8.1}  {:<40} {:<32} {:>8.4} {:>8.4}",
            i + 1,
            format!("{:?}", s.swing),
            kind,
            s.footprint.forward * 1e3,
            s.footprint.sideward * 1e3,
            s.footprint.turn.to_degrees() + 0.0,
            weights(&s.x_mix),
            ym,
            avg * 1e3,
            max * 1e3
        )?;
    }
    print_refusals(&scenario, &walk, dt)?;
    outln!("{RUN_LEGEND}")?;
    outln!(
        "walk: {} steps, {:.3} s; whole-body ZMP error over {} samples: average {:.6} mm (x {:.6}, y {:.6}), max {:.6} mm; min ZMP margin {:.1} mm",
        walk.played.len(),
        walk.ticks.len() as f64 * dt,
        samples.len().saturating_sub(2),
        eval.avg * 1e3,
        eval.avg_x * 1e3,
        eval.avg_y * 1e3,
        eval.max * 1e3,
        eval.min_zmp_margin * 1e3
    )?;
    if let Some(path) = &args.export {
        let q = joint_vectors(&robot.model, &samples)?;
        let text = csv(&robot, &walk.ticks, &q);
        gaitmix::output::write_file(path, text.as_bytes())
            .with_context(|| format!("writing {}", path.display()))?;
        outln!("exported {} rows to {}", walk.ticks.len(), path.display())?;
    }
    super::check_refused(walk.rejected.len(), &args.scenario)
}

/// The footprints the generator refused or clamped.
fn print_refusals(scenario: &Scenario, walk: &Walk, dt: f64) -> anyhow::Result<()> {
    for r in &walk.rejected {
        if scenario.is_timeline() {
            outln!("rejected footprint at t = {:.3} s {r}", r.at as f64 * dt)?;
        } else {
            outln!("rejected footprint {} {r}", r.at + 1)?;
        }
    }
    for (i, from, to) in &walk.clamped {
        outln!(
            "clamped footprint {}: ({:.1}, {:.1}, {:.1}) -> ({:.1}, {:.1}, {:.1})",
            i + 1,
            from.forward * 1e3,
            from.sideward * 1e3,
            from.turn.to_degrees(),
            to.forward * 1e3,
            to.sideward * 1e3,
            to.turn.to_degrees()
        )?;
    }
    Ok(())
}

/// A walk without a step: the generator refused every footprint (an error), or the timeline
/// commands none (all its inputs in the dead zone; an error only with --export, since there is
/// no walk to export).
fn no_step(
    scenario: &Scenario,
    walk: &Walk,
    dt: f64,
    path: &Path,
    export: Option<&Path>,
) -> anyhow::Result<()> {
    print_refusals(scenario, walk, dt)?;
    if !walk.rejected.is_empty() {
        bail!(
            "{}: no step played: the generator refused all {} footprint(s) (above)",
            path.display(),
            walk.rejected.len()
        );
    }
    if let Some(out) = export {
        bail!(
            "{}: no step played: the scenario commands none (every input is in the dead zone); \
             nothing to export to {}",
            path.display(),
            out.display()
        );
    }
    outln!("walk: no step played: the scenario commands none (every input is in the dead zone)")?;
    Ok(())
}

//! `gaitmix verify`: the paper's mixture checks beside ours, and a sweep of the footprint domain.

use std::path::PathBuf;

use anyhow::Context;
use gaitmix::core::model::Side;
use gaitmix::patterns::verify::{
    ANGLE_RATIO, CELL_AVG_MM, CELL_MAX_MM, PACE_RATIO, PACE_STEP_S, check_within_bounds,
    paper_checks, sweeps_paced,
};

/// Arguments of `gaitmix verify`.
#[derive(clap::Args)]
pub struct Args {
    /// The robot's robot.toml; the built-in H6 when omitted.
    #[arg(long)]
    robot: Option<PathBuf>,
    /// A pattern-library folder; the built-in H6 library when omitted.
    #[arg(long)]
    library: Option<PathBuf>,
    /// Grid points per axis of each sweep (2 to 100).
    #[arg(long, default_value_t = 10)]
    grid: usize,
    /// Degrees between the turning angles of the turning-angle sweeps (1 to 45; the library's
    /// largest angle is always swept).
    #[arg(long, default_value_t = 1)]
    angle_step: usize,
    /// Also draw the sweeps as heat maps of each cell's mean error to this SVG.
    #[arg(long)]
    svg: Option<PathBuf>,
}

/// Largest `--grid`: 100 × 100 cells a sweep is minutes of whole-body evaluation already.
const MAX_GRID: usize = 100;

/// Largest `--angle-step`, degrees.
const MAX_ANGLE_STEP: usize = 45;

/// Runs the checks; fails when a bound is missed.
pub fn run(args: &Args) -> anyhow::Result<()> {
    if !(2..=MAX_GRID).contains(&args.grid) {
        anyhow::bail!(
            "--grid {}: must be in [2, {MAX_GRID}] points per axis (a sweep needs both ends of \
             its range)",
            args.grid
        );
    }
    if !(1..=MAX_ANGLE_STEP).contains(&args.angle_step) {
        anyhow::bail!(
            "--angle-step {}: must be in [1, {MAX_ANGLE_STEP}] degrees",
            args.angle_step
        );
    }
    let robot = super::load_robot(args.robot.as_deref())?;
    if let Some(svg) = &args.svg {
        let read = super::inputs(
            args.robot.as_deref(),
            Some(&robot),
            args.library.as_deref(),
            &[],
        );
        super::refuse_input(svg, &read)?;
    }
    let lib =
        gaitmix::robots::library(args.library.as_deref()).context("reading the pattern library")?;
    let paces = gaitmix::robots::paces(args.library.as_deref())
        .context("reading the pattern library's pace families")?;
    let paces: Vec<&[u8]> = paces.iter().map(|p| p.as_ref()).collect();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let [fwd, perp] = paper_checks(&robot.model, &lib, Side::Left)?;
    let [fwd_r, perp_r] = paper_checks(&robot.model, &lib, Side::Right)?;
    let mut ok = true;
    outln!(
        "{:<58} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "check",
        "paper mm",
        "avg mm",
        "avg x",
        "avg y",
        "max mm",
        "margin mm"
    )?;
    for (name, paper, e) in [
        (
            "forward mixture, 60 mm behind -> 90 mm ahead (X1=-180, X2=180)",
            0.6,
            &fwd,
        ),
        (
            "perpendicular: the same with sideward 0 -> 100 mm",
            0.4,
            &perp,
        ),
        ("right foot: the forward mixture", 0.6, &fwd_r),
        ("right foot: the perpendicular mixture", 0.4, &perp_r),
    ] {
        let pass = check_within_bounds(e);
        ok &= pass;
        outln!(
            "{:<58} {:>9.2} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>9.1} {}",
            name,
            paper,
            e.avg * 1e3,
            e.avg_x * 1e3,
            e.avg_y * 1e3,
            e.max * 1e3,
            e.min_zmp_margin * 1e3,
            if pass { "ok" } else { "FAIL" }
        )?;
    }
    outln!(
        "(the paper's figures are averages; it does not say how they were measured)\n\
         avg / max mm: mean and largest whole-body ZMP error of the mixed step (Eq. (2) at 1 ms \
         through IK, against the mixed reference ZMP; avg x / y: per axis); margin mm: smallest \
         distance of that ZMP inside the support polygon\n"
    )?;
    let all = sweeps_paced(
        &robot.model,
        &lib,
        &paces,
        args.grid,
        args.angle_step,
        threads,
    )?;
    outln!(
        "{:<44} {:>6} {:>5} {:>9} {:>9} {:>9}  worst cell (its coordinates, mm)",
        "sweep",
        "cells",
        "skip",
        "avg mm",
        "max mm",
        "margin mm"
    )?;
    let mut worst: Option<(f64, String)> = None;
    for s in &all {
        let avg = s.cells.iter().map(|c| c.eval.avg).sum::<f64>() / s.cells.len().max(1) as f64;
        let max = s.cells.iter().map(|c| c.eval.max).fold(0.0, f64::max);
        let margin = s
            .cells
            .iter()
            .map(|c| c.eval.min_zmp_margin)
            .fold(f64::INFINITY, f64::min);
        let bad = s.cells.iter().filter(|c| !c.within_bounds()).count();
        ok &= bad == 0 && !s.cells.is_empty();
        let w = s.worst();
        if let Some(c) = w
            && worst.as_ref().is_none_or(|(v, _)| c.eval.avg > *v)
        {
            worst = Some((c.eval.avg, format!("{} {}", s.name, c.label)));
        }
        outln!(
            "{:<44} {:>6} {:>5} {:>9.4} {:>9.4} {:>9.1}  {} avg {:.4} max {:.4}{}",
            s.name,
            s.cells.len(),
            s.skipped,
            avg * 1e3,
            max * 1e3,
            margin * 1e3,
            w.map_or("-".to_string(), |c| c.label.clone()),
            w.map_or(0.0, |c| c.eval.avg * 1e3),
            w.map_or(0.0, |c| c.eval.max * 1e3),
            if bad > 0 {
                format!(
                    "  FAIL: {bad} cells beyond avg {CELL_AVG_MM} / max {CELL_MAX_MM} mm or outside"
                )
            } else {
                String::new()
            }
        )?;
    }
    outln!(
        "(a sweep's coordinates: x1, x2 the swing sole's forward offset from the stance sole at \
         lift-off and at landing; y1, y2 its outward offset from the neutral stance; skip: grid \
         points outside the domain the patterns cover)"
    )?;
    if let Some((v, name)) = worst {
        outln!("\nworst cell: {name}, average {:.4} mm", v * 1e3)?;
    }
    // Both feet: the right foot's steps are as good as the left's, within 2x.
    let foot_figures = |foot: Side| {
        let cells: Vec<f64> = all
            .iter()
            .filter(|s| s.foot == foot && s.angles == [false, false] && !s.pace)
            .flat_map(|s| s.cells.iter().map(|c| c.eval.avg))
            .collect();
        let mean = cells.iter().sum::<f64>() / cells.len().max(1) as f64;
        (mean, cells.iter().copied().fold(0.0, f64::max))
    };
    let (l, r) = (foot_figures(Side::Left), foot_figures(Side::Right));
    let ratio = if l.0 > 0.0 { r.0 / l.0 } else { 1.0 };
    let feet_ok = ratio <= 2.0;
    ok &= feet_ok;
    outln!(
        "both feet: cell averages left {:.4} mm (worst {:.4}), right {:.4} mm (worst {:.4}); right / left {:.2} {}",
        l.0 * 1e3,
        l.1 * 1e3,
        r.0 * 1e3,
        r.1 * 1e3,
        ratio,
        if feet_ok { "ok" } else { "FAIL (more than 2x)" }
    )?;
    // Turning by any angle (beyond Section 6.2): every cell within 2x of the worst at the library's angles.
    let lib_deg = {
        let w = gaitmix::mixer::Walker::from_library(&lib, &robot.model, Side::Left)?;
        w.generator().patterns.corners.angles.map(f64::to_degrees)
    };
    outln!(
        "\nturning angles every {} deg (left foot; corners: 0, {:.0} and {:.0} deg)",
        args.angle_step,
        lib_deg[0],
        lib_deg[1]
    )?;
    ratio_header()?;
    for s in &all {
        let Some(f) = s.angle_figures(lib_deg) else {
            continue;
        };
        let pass = f.corners > 0 && f.ratio() <= ANGLE_RATIO;
        ok &= pass;
        ratio_row(&s.name, &f, pass, ANGLE_RATIO)?;
    }
    // A step time per step (beyond the paper): every cell within 2x of the worst at a family's own.
    let w = gaitmix::mixer::Walker::from_paces(&lib, &paces, &robot.model, Side::Left)?;
    let p = &w.generator().patterns;
    let family_s: Vec<f64> = p.paces.step_samples[..p.paces.count]
        .iter()
        .map(|&n| n as f64 * p.lib.sample_period)
        .collect();
    if family_s.len() > 1 {
        let names: Vec<String> = family_s.iter().map(|t| format!("{:.0}", t * 1e3)).collect();
        outln!(
            "\nstep times every {:.0} ms (left foot; corners: the pace families at {} ms)",
            PACE_STEP_S * 1e3,
            names.join(", ")
        )?;
        ratio_header()?;
        for s in &all {
            let Some(f) = s.pace_figures(&family_s) else {
                continue;
            };
            let pass = f.corners > 0 && f.mixed > 0 && f.ratio() <= PACE_RATIO;
            ok &= pass;
            ratio_row(&s.name, &f, pass, PACE_RATIO)?;
        }
        // The cells of one sweep as a table: step time down, the footprint coordinate across.
        for s in all.iter().filter(|s| s.pace) {
            let mut cols: Vec<f64> = s.grid.iter().map(|g| g[1]).collect();
            cols.sort_by(f64::total_cmp);
            cols.dedup();
            let deg = s.angles[1];
            let unit = if deg { "deg" } else { "mm" };
            let head: Vec<String> = cols.iter().map(|v| format!("{:>7.1}", v * 1e3)).collect();
            outln!("\n{} (mean error, mm; columns {unit})", s.name)?;
            outln!("{:>8} {}", "T ms", head.join(" "))?;
            for t in &family_s_and_mixed(s) {
                let row: Vec<String> = cols
                    .iter()
                    .map(|v| {
                        s.cells
                            .iter()
                            .find(|c| c.at == [*t, *v])
                            .map_or(format!("{:>7}", "-"), |c| {
                                format!("{:>7.4}", c.eval.avg * 1e3)
                            })
                    })
                    .collect();
                let mark = if family_s.iter().any(|f| (f - t).abs() < 1e-9) {
                    "*"
                } else {
                    " "
                };
                outln!("{:>7.0}{mark} {}", t * 1e3, row.join(" "))?;
            }
        }
        outln!("(*: a pace family's own step time, a corner of the mixture)")?;
    }
    if let Some(path) = &args.svg {
        let title = format!(
            "{}: whole-body ZMP error of mixed steps over the footprint domain (gaitmix verify, {} x {} grid, mm)",
            robot.model.name, args.grid, args.grid
        );
        let text = gaitmix::plot::sweep_svg(&all, &title)?;
        gaitmix::output::write_file(path, text.as_bytes())
            .with_context(|| format!("writing {}", path.display()))?;
        outln!("picture: {}", path.display())?;
    }
    if !ok {
        anyhow::bail!("some checks miss their bounds");
    }
    outln!("all checks within bounds")?;
    Ok(())
}

/// The header of the 2x tables (rows: [`ratio_row`]).
fn ratio_header() -> anyhow::Result<()> {
    outln!(
        "{:<46} {:>7} {:>14} {:>7} {:>14} {:>7}",
        "sweep",
        "corners",
        "corner max avg",
        "mixed",
        "mixed max avg",
        "ratio"
    )?;
    Ok(())
}

/// One row of the 2x tables: a sweep's corner and mixed cells, their worst means, the ratio and
/// whether it is within `bound`.
fn ratio_row(
    name: &str,
    f: &gaitmix::patterns::verify::AngleFigures,
    pass: bool,
    bound: f64,
) -> anyhow::Result<()> {
    outln!(
        "{:<46} {:>7} {:>11.4} mm {:>7} {:>11.4} mm {:>7.2} {}",
        name,
        f.corners,
        f.corner_worst * 1e3,
        f.mixed,
        f.mixed_worst * 1e3,
        f.ratio(),
        if f.mixed == 0 {
            "no cell between the corners at this step".to_string()
        } else if pass {
            "ok".to_string()
        } else {
            format!("FAIL (more than {bound}x)")
        }
    )?;
    Ok(())
}

/// The step times of a step-time sweep, ascending.
fn family_s_and_mixed(s: &gaitmix::patterns::verify::Sweep) -> Vec<f64> {
    let mut t: Vec<f64> = s.grid.iter().map(|g| g[0]).collect();
    t.sort_by(f64::total_cmp);
    t.dedup();
    t
}

//! The footprint-domain sweeps of `gaitmix verify` as heat maps: one panel per sweep, its axes
//! named in words, one perceptual colour scale for all, the turning sweeps one row per turning
//! angle and direction.
//!
//! The sweeps' coordinates are those of the pattern catalogue (`gaitmix_patterns::catalogue`):
//! `x1`, `x2` the swing sole's forward offset from the stance sole at lift-off and at landing,
//! `y1`, `y2` its outward offset from the neutral stance then.

use gaitmix_patterns::verify::Sweep;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::viridis::viridis;
use super::{LABEL_PX, PlotError, TICK_PX, draw_err};

/// Panels per row.
const COLS: usize = 6;
/// Size of one panel, px.
const PANEL: (u32, u32) = (280, 290);
/// Height of the header (title and the key to the axes), px.
const HEADER_H: u32 = 84;
/// Bands of the colour bar.
pub const COLOUR_STEPS: usize = 64;
/// Colour of a grid point outside the domain the patterns cover.
const SKIPPED: RGBColor = RGBColor(215, 215, 215);

/// The axis title of a sweep coordinate (`x1`, `x2`, `y1`, `y2` in mm; the turning angles `θ1`,
/// `θ2` of the turning-angle sweeps in degrees; the normal step time `T` of the step-time
/// sweeps in ms), in words.
pub fn axis_title(symbol: &str) -> Option<&'static str> {
    Some(match symbol {
        "T" => "normal step time, ms",
        "θ1" => "turning angle of the step before, deg",
        "θ2" => "turning angle of this step, deg",
        "x1" => "forward offset at lift-off, mm",
        "x2" => "forward offset at landing, mm",
        "y1" => "outward offset at lift-off, mm",
        "y2" => "outward offset at landing, mm",
        _ => return None,
    })
}

/// The two coordinates a sweep's name gives in its first parentheses (`forward (x1, x2)`).
fn axes_of(name: &str) -> [&str; 2] {
    let inner = name
        .split_once('(')
        .and_then(|(_, r)| r.split_once(')'))
        .map_or("", |(a, _)| a);
    let mut it = inner
        .split(',')
        .map(|a| a.trim().trim_end_matches(" deg").trim());
    [it.next().unwrap_or(""), it.next().unwrap_or("")]
}

/// Where a sweep goes and what its panel says: (row key, row label, panel title). The foot is
/// named in the row label only.
fn describe(name: &str) -> (String, String, String) {
    let (pre, rest) = match name.strip_prefix("right foot: ") {
        Some(r) => ("right foot: ", r),
        None => ("", name),
    };
    if let Some(what) = rest.strip_prefix("pace: ") {
        // The step-time sweeps: `pace: forward (T, x2)`.
        let kind = what.split_once(" (").map_or(what, |(k, _)| k);
        let title = match kind {
            "forward" => "forward steps (x1 = -x2)",
            "sideward" => "sideward steps (y1 = 0)",
            "start" => "start step (from rest)",
            "turning" => "regular turning at any angle",
            k => k,
        };
        return (
            format!("{pre}pace"),
            format!("{pre}any step time"),
            title.to_string(),
        );
    }
    if let Some(any) = rest.strip_prefix("turning angle ") {
        // The 1° sweeps of any turning angle: `turning angle fwd left: change (θ1, θ2) deg`.
        let (head, phase) = any.split_once(": ").unwrap_or((any, ""));
        let mut words = head.split_whitespace();
        let walking = match words.next().unwrap_or("") {
            "fwd" => "walking forward",
            "bwd" => "walking backward",
            d => d,
        };
        let way = words.next().unwrap_or("");
        let title = match phase.split_once(" (").map_or(phase, |(p, _)| p) {
            "change" => "from one angle to another",
            "start" => "start of turning",
            "end" => "end of turning",
            p => p,
        };
        return (
            format!("{pre}turning angle {head}"),
            format!("{pre}any angle, turning {way}, {walking}"),
            title.to_string(),
        );
    }
    if let Some(turn) = rest.strip_prefix("turn ") {
        let (head, phase) = turn.split_once(": ").unwrap_or((turn, ""));
        let words: Vec<&str> = head.split_whitespace().collect();
        let (angle, dir, role) = (
            words.first().copied().unwrap_or("?"),
            words.get(1).copied().unwrap_or(""),
            words.get(2).copied().unwrap_or(""),
        );
        let walking = match dir {
            "fwd" => "walking forward",
            "bwd" => "walking backward",
            d => d,
        };
        let phase = match phase.split_once(" (").map_or(phase, |(p, _)| p) {
            "start" => "start of turning",
            "end" => "end of turning",
            "regular" => "regular turning",
            p => p,
        };
        return (
            format!("{pre}turn {angle} {dir}"),
            format!("{pre}{angle}° turns, {walking}"),
            format!("{role} foot swings: {phase}"),
        );
    }
    let kind = rest.split_once(" (").map_or(rest, |(k, _)| k);
    let title = match kind {
        "forward" => "forward and backward steps".to_string(),
        "sideward" => "sideward steps".to_string(),
        "combined" => "forward + sideward (x1 = -x2/2, y1 = 0)".to_string(),
        "start" => "start step (from rest)".to_string(),
        "stop" => "stop step (to rest)".to_string(),
        k => k.to_string(),
    };
    (
        format!("{pre}straight"),
        format!("{pre}straight steps"),
        title,
    )
}

/// One row of panels: its key, its label, and each sweep with its panel's title.
type Row<'a> = (String, String, Vec<(&'a Sweep, String)>);

/// Draws the footprint-domain sweeps of `gaitmix verify` as heat maps of each cell's mean
/// whole-body ZMP error, one panel per sweep on one colour scale; the single-case sweeps
/// (regular turning) are written beside their row. Grid points outside the domain are grey.
pub fn sweep_svg(sweeps: &[Sweep], title: &str) -> Result<String, PlotError> {
    let grids: Vec<&Sweep> = sweeps.iter().filter(|s| s.grid.len() > 1).collect();
    let singles: Vec<&Sweep> = sweeps.iter().filter(|s| s.grid.len() <= 1).collect();
    if grids.is_empty() {
        return Err(PlotError::NoSweep);
    }
    let top = grids
        .iter()
        .flat_map(|s| s.cells.iter().map(|c| c.eval.avg))
        .fold(0.0, f64::max)
        .max(1e-6);
    // Rows: the sweeps grouped by row key in order of first appearance, at most COLS a row.
    let mut rows: Vec<Row> = Vec::new();
    for s in &grids {
        let (key, label, panel) = describe(&s.name);
        match rows.iter_mut().find(|r| r.0 == key && r.2.len() < COLS) {
            Some(r) => r.2.push((s, panel)),
            None => rows.push((key, label, vec![(s, panel)])),
        }
    }
    // The colour bar goes in the first row with a free panel, or a row of its own.
    let bar_row = match rows.iter().position(|r| r.2.len() < COLS) {
        Some(i) => i,
        None => {
            rows.push((String::new(), String::new(), Vec::new()));
            rows.len() - 1
        }
    };
    let (pw, ph) = PANEL;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(
            &mut out,
            (pw * COLS as u32, ph * rows.len() as u32 + HEADER_H),
        )
        .into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let (header, body) = root.split_vertically(HEADER_H);
        let text = |size: u32| TextStyle::from(("sans-serif", size).into_font());
        header
            .draw_text(title, &text(22), (12, 8))
            .map_err(draw_err)?;
        header
            .draw_text(
                "Each cell: one mixed step, its mean whole-body ZMP error (Eq. (2) at 1 ms through IK, \
                 against the mixed reference), mm. Axes: the swing sole's forward offset from the stance \
                 sole,",
                &text(LABEL_PX),
                (12, 38),
            )
            .map_err(draw_err)?;
        header
            .draw_text(
                "or its outward (sideward) offset from the neutral stance, at lift-off (x1, y1) or at \
                 landing (x2, y2); θ1, θ2 the turning angles of the step before and of this one, \
                 deg; T the normal step time, ms. Grey: outside the domain the patterns cover.",
                &text(LABEL_PX),
                (12, 60),
            )
            .map_err(draw_err)?;
        let row_areas = body.split_evenly((rows.len(), 1));
        for (k, ((key, label, panels), row)) in rows.iter().zip(&row_areas).enumerate() {
            let cells = row.split_evenly((1, COLS));
            for ((s, panel), area) in panels.iter().zip(&cells) {
                heat_panel(area, s, panel, top)?;
            }
            let free = &cells[panels.len().min(COLS - 1)..];
            if k == bar_row {
                if let Some(area) = cells.get(COLS - 1) {
                    colour_bar(area, top)?;
                }
            } else if !panels.is_empty() && !free.is_empty() {
                // The row's name and its single-case sweeps, in the free panels.
                let mut lines = vec![label.clone()];
                for s in singles.iter().filter(|s| describe(&s.name).0 == *key) {
                    let (_, _, what) = describe(&s.name);
                    let avg = s.cells.iter().map(|c| c.eval.avg).fold(0.0, f64::max);
                    lines.push(format!("{what}: {:.4} mm (one step)", avg * 1e3));
                }
                for (i, line) in lines.iter().enumerate() {
                    let size = if i == 0 { 21 } else { LABEL_PX };
                    free[0]
                        .draw_text(line, &text(size), (14, 40 + 30 * i as i32))
                        .map_err(draw_err)?;
                }
            }
        }
        root.present().map_err(draw_err)?;
    }
    Ok(out)
}

/// One sweep's heat map.
fn heat_panel(
    area: &DrawingArea<SVGBackend, Shift>,
    s: &Sweep,
    caption: &str,
    top: f64,
) -> Result<(), PlotError> {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &s.grid {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k] * 1e3);
            hi[k] = hi[k].max(p[k] * 1e3);
        }
    }
    // Cell size from the grid spacing along each axis.
    let n = (s.grid.len() as f64).sqrt().round().max(2.0);
    let half = [0, 1].map(|k| ((hi[k] - lo[k]) / (n - 1.0)).max(1.0) / 2.0);
    let [ax, ay] = axes_of(&s.name);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", LABEL_PX))
        .margin(8)
        .x_label_area_size(50)
        .y_label_area_size(66)
        .build_cartesian_2d(
            (lo[0] - half[0])..(hi[0] + half[0]),
            (lo[1] - half[1])..(hi[1] + half[1]),
        )
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(4)
        .y_labels(4)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .x_desc(axis_title(ax).unwrap_or(ax))
        .y_desc(axis_title(ay).unwrap_or(ay))
        .label_style(("sans-serif", TICK_PX))
        .axis_desc_style(("sans-serif", TICK_PX))
        .draw()
        .map_err(draw_err)?;
    let value = |p: &[f64; 2]| {
        s.cells
            .iter()
            .find(|c| c.at == *p)
            .map(|c| c.eval.avg / top)
    };
    chart
        .draw_series(s.grid.iter().map(|p| {
            let (x, y) = (p[0] * 1e3, p[1] * 1e3);
            let corners = [(x - half[0], y - half[1]), (x + half[0], y + half[1])];
            match value(p) {
                Some(v) => Rectangle::new(corners, viridis(v).filled()),
                None => Rectangle::new(corners, SKIPPED.filled()),
            }
        }))
        .map_err(draw_err)?;
    Ok(())
}

/// The colour scale, in mm.
fn colour_bar(area: &DrawingArea<SVGBackend, Shift>, top: f64) -> Result<(), PlotError> {
    let mut chart = ChartBuilder::on(area)
        .caption("colour scale", ("sans-serif", LABEL_PX))
        .margin(8)
        .x_label_area_size(50)
        .y_label_area_size(66)
        .build_cartesian_2d(0.0..1.0, 0.0..top * 1e3)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(6)
        .y_desc("mean whole-body ZMP error, mm")
        .label_style(("sans-serif", TICK_PX))
        .axis_desc_style(("sans-serif", TICK_PX))
        .draw()
        .map_err(draw_err)?;
    let steps = COLOUR_STEPS;
    chart
        .draw_series((0..steps).map(|i| {
            let (a, b) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
            Rectangle::new(
                [(0.05, a * top * 1e3), (0.4, b * top * 1e3)],
                viridis((a + b) / 2.0).filled(),
            )
        }))
        .map_err(draw_err)?;
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(0.55, 0.0), (0.9, 0.08 * top * 1e3)],
            SKIPPED.filled(),
        )))
        .map_err(draw_err)?;
    chart
        .draw_series(std::iter::once(Text::new(
            "grey: skipped",
            (0.45, 0.1 * top * 1e3),
            TextStyle::from(("sans-serif", TICK_PX).into_font())
                .pos(Pos::new(HPos::Left, VPos::Bottom)),
        )))
        .map_err(draw_err)?;
    Ok(())
}

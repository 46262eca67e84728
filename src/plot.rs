//! Pictures, as SVG.
//!
//! - A simulated walk, drawn from its MCAP log ([`svg`]): the top view (commanded and achieved
//!   footprints, torso path, reference ZMP) above the reference and measured ZMP over time. It
//!   reads only the log (`/step_events`, `/torso_pose`, `/zmp`), so it draws any run, a killed
//!   one too (up to its last flushed step): `gaitmix plot demo.mcap` writes `demo.svg`.
//! - The footprint-domain sweeps of `gaitmix verify` as heat maps ([`sweep_svg`]).

use std::collections::BTreeMap;
use std::path::Path;

use gaitmix_patterns::verify::Sweep;
use gaitmix_sim::log::{
    LogEnd, LogError, PoseInFrameMsg, StepEventMsg, TOPIC_STEP_EVENTS, TOPIC_TORSO_POSE, TOPIC_ZMP,
    ZmpMsg, read_log, read_topic,
};
use plotters::prelude::*;

/// Why a log cannot be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The file is not a readable MCAP log.
    #[error(transparent)]
    Log(#[from] LogError),
    /// The log holds no ZMP or torso samples.
    #[error("the log holds no walk to draw (no {0} messages)")]
    Empty(&'static str),
    /// The log's coordinates span more than [`MAX_SPAN`] metres (or seconds): not a walk.
    #[error("coordinates span {0:e}, more than a walk can (at most {MAX_SPAN:e})")]
    OutOfRange(f64),
    /// No sweep has more than one cell.
    #[error("no sweep with a grid of cells to draw")]
    NoSweep,
    /// Drawing or writing the picture failed.
    #[error("drawing: {0}")]
    Draw(String),
}

/// What a log holds for the picture.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkTrace {
    /// Time (s), reference ZMP (x, y) and measured ZMP, per logged frame.
    pub zmp: Vec<(f64, [f64; 2], Option<[f64; 2]>)>,
    /// Torso position (x, y) per logged frame.
    pub torso: Vec<[f64; 2]>,
    /// Per step (by index): commanded landing and, once landed, the achieved one (x, y, yaw).
    pub steps: Vec<([f64; 3], Option<[f64; 3]>)>,
    /// Whether the log was complete, or ended without its footer (a killed run: the walk is
    /// drawn up to the last record read).
    pub end: LogEnd,
}

impl WalkTrace {
    /// Reads the walk out of an MCAP log written by `gaitmix_sim::log::McapLog`.
    pub fn from_mcap(bytes: &[u8]) -> Result<Self, PlotError> {
        let log = read_log(bytes)?;
        let messages: Vec<(String, u64, Vec<u8>)> = log
            .messages
            .iter()
            .map(|m| (log.topic(m).to_string(), m.log_time, m.data.clone()))
            .collect();
        let zmp: Vec<(u64, ZmpMsg)> = read_topic(&messages, TOPIC_ZMP)?;
        let torso: Vec<(u64, PoseInFrameMsg)> = read_topic(&messages, TOPIC_TORSO_POSE)?;
        let events: Vec<(u64, StepEventMsg)> = read_topic(&messages, TOPIC_STEP_EVENTS)?;
        if zmp.is_empty() {
            return Err(PlotError::Empty(TOPIC_ZMP));
        }
        if torso.is_empty() {
            return Err(PlotError::Empty(TOPIC_TORSO_POSE));
        }
        let mut steps: BTreeMap<usize, ([f64; 3], Option<[f64; 3]>)> = BTreeMap::new();
        for (_, m) in events {
            let c = m.commanded;
            let e = steps.entry(m.index).or_insert(([c.x, c.y, c.yaw], None));
            e.0 = [c.x, c.y, c.yaw];
            if let Some(a) = m.achieved {
                e.1 = Some([a.x, a.y, a.yaw]);
            }
        }
        Ok(WalkTrace {
            zmp: zmp
                .iter()
                .map(|(ns, m)| {
                    (
                        *ns as f64 * 1e-9,
                        [m.reference.x, m.reference.y],
                        m.measured.map(|p| [p.x, p.y]),
                    )
                })
                .collect(),
            torso: torso
                .iter()
                .map(|(_, m)| [m.pose.position.x, m.pose.position.y])
                .collect(),
            steps: steps.into_values().collect(),
            end: log.end,
        })
    }
}

/// Corners of a sole rectangle (length, width) at a landing (x, y, yaw), closed.
fn sole_outline(p: &[f64; 3], sole: [f64; 2]) -> Vec<(f64, f64)> {
    let (s, c) = p[2].sin_cos();
    let (hl, hw) = (sole[0] / 2.0, sole[1] / 2.0);
    [(hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw), (hl, hw)]
        .iter()
        .map(|(u, v)| (p[0] + c * u - s * v, p[1] + s * u + c * v))
        .collect()
}

/// Colour of the measured ZMP.
const ORANGE: RGBColor = RGBColor(240, 150, 0);

/// A legend entry: a short line in `color`.
fn legend_line(color: RGBColor) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color)
}

fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// Largest extent of a picture's axes (m, or s of time): a log beyond it is refused, rather
/// than asking the plotting library for an axis it cannot tick.
pub const MAX_SPAN: f64 = 1e6;

fn check_span(lo: f64, hi: f64) -> Result<(), PlotError> {
    let span = hi - lo;
    if span.is_finite() && span <= MAX_SPAN && lo.abs() <= MAX_SPAN && hi.abs() <= MAX_SPAN {
        Ok(())
    } else {
        Err(PlotError::OutOfRange(span))
    }
}

/// Width of the picture, px.
const WIDTH: u32 = 1200;

/// Draws `trace` as SVG text. `sole` is the sole rectangle (length, width, m); `title` heads it.
pub fn svg(trace: &WalkTrace, sole: [f64; 2], title: &str) -> Result<String, PlotError> {
    // Extent of the top view, equal scale on both axes.
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    let mut grow = |x: f64, y: f64| {
        if x.is_finite() && y.is_finite() {
            lo = [lo[0].min(x), lo[1].min(y)];
            hi = [hi[0].max(x), hi[1].max(y)];
        }
    };
    for p in &trace.torso {
        grow(p[0], p[1]);
    }
    for (c, a) in &trace.steps {
        for q in sole_outline(c, sole)
            .into_iter()
            .chain(a.iter().flat_map(|a| sole_outline(a, sole)))
        {
            grow(q.0, q.1);
        }
    }
    if lo[0] > hi[0] {
        (lo, hi) = ([-1.0; 2], [1.0; 2]);
    }
    check_span(lo[0], hi[0])?;
    check_span(lo[1], hi[1])?;
    let pad = 0.15;
    let (x0, x1) = (lo[0] - pad, hi[0] + pad);
    let (y0, y1) = (lo[1] - pad, hi[1] + pad);
    let plot_w = f64::from(WIDTH) - 80.0;
    let top_h = ((y1 - y0) / (x1 - x0) * plot_w).clamp(200.0, 900.0) as u32 + 90;
    let time_h = 460u32;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (WIDTH, top_h + time_h)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let (top, bottom) = root.split_vertically(top_h);

        let mut chart = ChartBuilder::on(&top)
            .caption(title, ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("world x, m")
            .y_desc("world y, m")
            .light_line_style(WHITE)
            .draw()
            .map_err(draw_err)?;
        let blue = RGBColor(40, 90, 200);
        let green = RGBColor(20, 150, 60);
        chart
            .draw_series(
                trace
                    .steps
                    .iter()
                    .map(|(c, _)| Polygon::new(sole_outline(c, sole), blue.mix(0.12).filled())),
            )
            .map_err(draw_err)?
            .label("commanded footprint")
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 4), (x + 20, y + 4)], blue.mix(0.3).filled())
            });
        chart
            .draw_series(trace.steps.iter().filter_map(|(_, a)| {
                a.map(|a| PathElement::new(sole_outline(&a, sole), green.stroke_width(1)))
            }))
            .map_err(draw_err)?
            .label("achieved (simulated sole)")
            .legend(legend_line(green));
        chart
            .draw_series(LineSeries::new(
                trace.zmp.iter().map(|z| (z.1[0], z.1[1])),
                RED.stroke_width(1),
            ))
            .map_err(draw_err)?
            .label("reference ZMP")
            .legend(legend_line(RED));
        chart
            .draw_series(LineSeries::new(
                trace.torso.iter().map(|p| (p[0], p[1])),
                BLACK.stroke_width(1),
            ))
            .map_err(draw_err)?
            .label("torso")
            .legend(legend_line(BLACK));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(draw_err)?;

        // The ZMP over time, reference and measured, one panel per world axis.
        let (px, py) = bottom.split_vertically(time_h / 2);
        time_panel(&px, trace, 0, "ZMP world x, m")?;
        time_panel(&py, trace, 1, "ZMP world y, m")?;
        root.present().map_err(draw_err)?;
    }
    Ok(out)
}

/// One time panel: the reference and measured ZMP along world axis `axis`.
fn time_panel(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    trace: &WalkTrace,
    axis: usize,
    label: &str,
) -> Result<(), PlotError> {
    let t_end = trace.zmp.last().map_or(1.0, |z| z.0).max(1e-3);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for z in &trace.zmp {
        for v in std::iter::once(z.1[axis]).chain(z.2.map(|m| m[axis])) {
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    if lo > hi {
        (lo, hi) = (-1.0, 1.0);
    }
    check_span(lo, hi)?;
    check_span(0.0, t_end)?;
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(50)
        .build_cartesian_2d(0.0..t_end, (lo - 0.02)..(hi + 0.02))
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc("time, s")
        .y_desc(label)
        .light_line_style(WHITE)
        .draw()
        .map_err(draw_err)?;
    chart
        .draw_series(LineSeries::new(
            trace.zmp.iter().filter_map(|z| z.2.map(|m| (z.0, m[axis]))),
            ORANGE.stroke_width(1),
        ))
        .map_err(draw_err)?
        .label("measured (sole sensors)")
        .legend(legend_line(ORANGE));
    chart
        .draw_series(LineSeries::new(
            trace.zmp.iter().map(|z| (z.0, z.1[axis])),
            RED.stroke_width(1),
        ))
        .map_err(draw_err)?
        .label("reference")
        .legend(legend_line(RED));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(draw_err)?;
    Ok(())
}

/// Reads the MCAP log at `log` and draws its picture: the walk read ([`WalkTrace::end`] says
/// whether the log was complete) and the SVG text, for the caller to write.
pub fn plot_log(log: &Path, sole: [f64; 2], title: &str) -> Result<(WalkTrace, String), PlotError> {
    let bytes = std::fs::read(log).map_err(|e| PlotError::Log(LogError::Io(e)))?;
    let trace = WalkTrace::from_mcap(&bytes)?;
    let text = svg(&trace, sole, title)?;
    Ok((trace, text))
}

/// Colour of `v` in [0, 1] on a blue (low) to red (high) scale.
fn heat(v: f64) -> HSLColor {
    HSLColor(0.66 * (1.0 - v.clamp(0.0, 1.0)), 0.85, 0.5)
}

/// Panels of the sweep picture per row.
const SWEEP_COLS: usize = 6;

/// Draws the footprint-domain sweeps of `gaitmix verify` as heat maps of each cell's mean
/// whole-body ZMP error, one panel per sweep on one colour scale (the single-case sweeps, such as
/// regular turning, are named in the title instead). Skipped grid points are grey.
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
    let single_max = singles
        .iter()
        .flat_map(|s| s.cells.iter().map(|c| c.eval.avg))
        .fold(0.0, f64::max);
    let panels = grids.len() + 1; // + the colour bar
    let rows = panels.div_ceil(SWEEP_COLS);
    let (pw, ph) = (260u32, 230u32);
    let mut out = String::new();
    {
        let root =
            SVGBackend::with_string(&mut out, (pw * SWEEP_COLS as u32, ph * rows as u32 + 60))
                .into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let caption = if singles.is_empty() {
            title.to_string()
        } else {
            format!(
                "{title}; the {} single-case sweeps (regular turning): mean <= {:.3} mm",
                singles.len(),
                single_max * 1e3
            )
        };
        let root = root
            .titled(&caption, ("sans-serif", 16))
            .map_err(draw_err)?;
        let areas = root.split_evenly((rows, SWEEP_COLS));
        for (s, area) in grids.iter().zip(&areas) {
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
            let mut chart = ChartBuilder::on(area)
                .caption(&s.name, ("sans-serif", 12))
                .margin(6)
                .x_label_area_size(22)
                .y_label_area_size(34)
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
                .label_style(("sans-serif", 10))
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
                        Some(v) => Rectangle::new(corners, heat(v).filled()),
                        None => Rectangle::new(corners, RGBColor(225, 225, 225).filled()),
                    }
                }))
                .map_err(draw_err)?;
        }
        // The colour bar in the next free panel.
        if let Some(area) = areas.get(grids.len()) {
            let mut chart = ChartBuilder::on(area)
                .caption(
                    "mean ZMP error per cell, mm (grey: skipped)",
                    ("sans-serif", 12),
                )
                .margin(6)
                .x_label_area_size(22)
                .y_label_area_size(34)
                .build_cartesian_2d(0.0..1.0, 0.0..top * 1e3)
                .map_err(draw_err)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .disable_x_axis()
                .y_labels(6)
                .label_style(("sans-serif", 10))
                .draw()
                .map_err(draw_err)?;
            let steps = 50;
            chart
                .draw_series((0..steps).map(|i| {
                    let (a, b) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
                    Rectangle::new(
                        [(0.3, a * top * 1e3), (0.7, b * top * 1e3)],
                        heat((a + b) / 2.0).filled(),
                    )
                }))
                .map_err(draw_err)?;
        }
        root.present().map_err(draw_err)?;
    }
    Ok(out)
}

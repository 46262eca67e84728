//! The picture of a simulated walk: top views of consecutive steps, a side view of the robot at
//! a few instants, the ZMP over time.

use std::ops::Range;
use std::path::Path;

use gaitmix_core::model::{RobotModel, Side};
use gaitmix_sim::log::LogError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::palette::{CONTEXT, foot_color};
use super::trace::{StepTrace, WalkTrace};
use super::{LABEL_PX, PlotError, TICK_PX, check_span, draw_err, legend_line, sole_size};

/// Most steps in one top-view panel: more overlap into a tangle where a walk turns back.
pub const STEPS_PER_PANEL: usize = 12;

/// Width of the picture, px.
const WIDTH: u32 = 1200;
/// Height of each ZMP-over-time panel, px.
const TIME_H: u32 = 240;

/// Colour of the reference ZMP.
const ZMP_REF: RGBColor = RGBColor(140, 40, 170);
/// Colour of the measured ZMP.
const ZMP_MEASURED: RGBColor = RGBColor(20, 150, 60);

/// The steps of each top-view panel: `n` steps cut into the fewest runs of consecutive steps
/// of at most [`STEPS_PER_PANEL`], their lengths within one of each other (45 steps: 12, 11,
/// 11, 11). One empty panel for a walk without steps.
pub fn panels(n: usize) -> Vec<Range<usize>> {
    if n == 0 {
        return std::iter::once(0..0).collect();
    }
    let k = n.div_ceil(STEPS_PER_PANEL);
    let (base, longer) = (n / k, n % k);
    let mut start = 0;
    (0..k)
        .map(|i| {
            let len = base + usize::from(i < longer);
            start += len;
            start - len..start
        })
        .collect()
}

/// The time span of each panel, s: from its first step's start (0 for the first) to the next
/// panel's (the log's end for the last), so that the spans tile the walk.
fn spans(trace: &WalkTrace, panels: &[Range<usize>]) -> Vec<(f64, f64)> {
    let end = trace.end_s();
    panels
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let t0 = if k == 0 {
                0.0
            } else {
                trace.steps.get(r.start).map_or(0.0, |s| s.start_s)
            };
            let t1 = panels
                .get(k + 1)
                .and_then(|n| trace.steps.get(n.start))
                .map_or(end, |s| s.start_s);
            (t0, t1.max(t0))
        })
        .collect()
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

/// A box that grows to hold points.
struct Extent {
    lo: [f64; 2],
    hi: [f64; 2],
}

impl Extent {
    fn new() -> Self {
        Extent {
            lo: [f64::INFINITY; 2],
            hi: [f64::NEG_INFINITY; 2],
        }
    }

    fn grow(&mut self, x: f64, y: f64) {
        if x.is_finite() && y.is_finite() {
            self.lo = [self.lo[0].min(x), self.lo[1].min(y)];
            self.hi = [self.hi[0].max(x), self.hi[1].max(y)];
        }
    }

    /// The box padded by `pad` and widened along one axis so that it fills `w × h` pixels at
    /// one scale on both axes.
    fn fit(&self, pad: f64, w: f64, h: f64) -> Result<(Range<f64>, Range<f64>), PlotError> {
        let (lo, hi) = if self.lo[0] > self.hi[0] {
            ([-1.0; 2], [1.0; 2])
        } else {
            (self.lo, self.hi)
        };
        check_span(lo[0], hi[0])?;
        check_span(lo[1], hi[1])?;
        let (dx, dy) = (hi[0] - lo[0] + 2.0 * pad, hi[1] - lo[1] + 2.0 * pad);
        let scale = (dx / w.max(1.0)).max(dy / h.max(1.0));
        let (cx, cy) = ((lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0);
        let (hx, hy) = (scale * w / 2.0, scale * h / 2.0);
        Ok(((cx - hx)..(cx + hx), (cy - hy)..(cy + hy)))
    }
}

/// Label areas and margins of a top-view panel, px: (margin, x label area, y label area,
/// caption).
const TOP_FRAME: (u32, u32, u32, u32) = (10, 48, 70, 30);

/// The plotting area of a top-view panel `w × h` px.
fn top_plot_px(w: u32, h: u32) -> (f64, f64) {
    let (m, xl, yl, cap) = TOP_FRAME;
    (
        f64::from(w.saturating_sub(2 * m + yl)),
        f64::from(h.saturating_sub(2 * m + xl + cap)),
    )
}

/// The extent of a panel: its footprints (and the context ones), the torso in its time span.
fn panel_extent(
    trace: &WalkTrace,
    steps: &[&StepTrace],
    span: (f64, f64),
    sole: [f64; 2],
) -> Extent {
    let mut e = Extent::new();
    for s in steps {
        for q in sole_outline(&s.commanded, sole)
            .into_iter()
            .chain(s.achieved.iter().flat_map(|a| sole_outline(a, sole)))
        {
            e.grow(q.0, q.1);
        }
    }
    for p in trace
        .torso
        .iter()
        .filter(|p| p.t >= span.0 && p.t <= span.1)
    {
        e.grow(p.position[0], p.position[1]);
    }
    e
}

/// Draws `trace` as SVG text for the robot `model` (its sole size; its kinematics for the side
/// view). `title` heads it.
pub fn svg(trace: &WalkTrace, model: &RobotModel, title: &str) -> Result<String, PlotError> {
    let sole = sole_size(model);
    let parts = panels(trace.steps.len());
    let spans = spans(trace, &parts);
    check_span(0.0, trace.end_s())?;
    let cols = if parts.len() > 1 { 2 } else { 1 };
    let rows = parts.len().div_ceil(cols) as u32;
    let pw = WIDTH / cols as u32;
    // The steps each panel shows: its own, and the two before it (the feet it starts from).
    let shown: Vec<Vec<&StepTrace>> = parts
        .iter()
        .map(|r| {
            trace.steps[r.start.saturating_sub(2)..r.end]
                .iter()
                .collect()
        })
        .collect();
    // One panel height for all, from the tallest panel at the panels' width.
    let extents: Vec<Extent> = shown
        .iter()
        .zip(&spans)
        .map(|(s, span)| panel_extent(trace, s, *span, sole))
        .collect();
    let (plot_w, _) = top_plot_px(pw, 1000);
    let mut aspect = 0.3f64;
    for e in &extents {
        if e.lo[0] <= e.hi[0] {
            let (dx, dy) = (e.hi[0] - e.lo[0] + 0.24, e.hi[1] - e.lo[1] + 0.24);
            if dx.is_finite() && dy.is_finite() && dx > 0.0 {
                aspect = aspect.max(dy / dx);
            }
        }
    }
    let (m, xl, _, cap) = TOP_FRAME;
    let ph = ((aspect * plot_w).clamp(220.0, 640.0) as u32) + 2 * m + xl + cap;
    let figures = super::side::figures(trace, model, super::side::INSTANTS);
    let side_h = if figures.is_some() {
        super::side::HEIGHT
    } else {
        0
    };
    let title_h = 44;
    let top_h = ph * rows;
    let mut out = String::new();
    {
        let root =
            SVGBackend::with_string(&mut out, (WIDTH, title_h + top_h + side_h + 2 * TIME_H))
                .into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let root = root.titled(title, ("sans-serif", 24)).map_err(draw_err)?;
        let (top, rest) = root.split_vertically(top_h);
        let (side, time) = rest.split_vertically(side_h);
        let areas = top.split_evenly((rows as usize, cols));
        for (k, ((r, area), (ext, span))) in parts
            .iter()
            .zip(&areas)
            .zip(extents.iter().zip(&spans))
            .enumerate()
        {
            let caption = match (trace.steps.get(r.start), r.end.checked_sub(1)) {
                (Some(a), Some(b)) if !r.is_empty() => format!(
                    "steps {}-{}, t = {:.1}-{:.1} s",
                    a.index, trace.steps[b].index, span.0, span.1
                ),
                _ => format!("no step, t = {:.1}-{:.1} s", span.0, span.1),
            };
            let context = &trace.steps[r.start.saturating_sub(2)..r.start];
            top_panel(
                area,
                trace,
                (&trace.steps[r.clone()], context),
                ext,
                *span,
                sole,
                &caption,
                k == 0,
            )?;
        }
        if let Some(f) = &figures {
            super::side::draw(&side, f)?;
        }
        let (px, py) = time.split_vertically(TIME_H);
        let bands: Vec<((f64, f64), String)> = if parts.len() > 1 {
            parts
                .iter()
                .zip(&spans)
                .filter_map(|(r, span)| {
                    let (a, b) = (trace.steps.get(r.start)?, trace.steps.get(r.end - 1)?);
                    Some((*span, format!("steps {}-{}", a.index, b.index)))
                })
                .collect()
        } else {
            Vec::new()
        };
        time_panel(&px, trace, 0, "ZMP world x, m", &bands)?;
        time_panel(&py, trace, 1, "ZMP world y, m", &bands)?;
        root.present().map_err(draw_err)?;
    }
    Ok(out)
}

/// One top view: the panel's own steps (filled commanded footprints, achieved outlines, step
/// numbers), the `context` steps before them in grey, the torso and reference ZMP of its span.
#[allow(clippy::too_many_arguments)] // one call site; a struct would only rename them
fn top_panel(
    area: &DrawingArea<SVGBackend, Shift>,
    trace: &WalkTrace,
    (own, context): (&[StepTrace], &[StepTrace]),
    extent: &Extent,
    span: (f64, f64),
    sole: [f64; 2],
    caption: &str,
    legend: bool,
) -> Result<(), PlotError> {
    let (w, h) = area.dim_in_pixel();
    let (pw, ph) = top_plot_px(w, h);
    let (xr, yr) = extent.fit(0.12, pw, ph)?;
    let (m, xl, yl, _) = TOP_FRAME;
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", LABEL_PX))
        .margin(m)
        .x_label_area_size(xl)
        .y_label_area_size(yl)
        .build_cartesian_2d(xr, yr)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc("world x, m")
        .y_desc("world y, m")
        .label_style(("sans-serif", TICK_PX))
        .axis_desc_style(("sans-serif", LABEL_PX))
        .light_line_style(WHITE)
        .draw()
        .map_err(draw_err)?;
    let number = |s: &StepTrace, color: RGBColor| {
        Text::new(
            s.index.to_string(),
            (s.commanded[0], s.commanded[1]),
            ("sans-serif", TICK_PX)
                .into_font()
                .color(&color)
                .pos(Pos::new(HPos::Center, VPos::Center)),
        )
    };
    chart
        .draw_series(
            context
                .iter()
                .map(|s| PathElement::new(sole_outline(&s.commanded, sole), CONTEXT)),
        )
        .map_err(draw_err)?;
    chart
        .draw_series(context.iter().map(|s| number(s, CONTEXT)))
        .map_err(draw_err)?;
    for (foot, name) in [(Side::Left, "left"), (Side::Right, "right")] {
        let color = foot_color(Some(foot));
        let series =
            chart
                .draw_series(own.iter().filter(|s| s.foot == Some(foot)).map(|s| {
                    Polygon::new(sole_outline(&s.commanded, sole), color.mix(0.22).filled())
                }))
                .map_err(draw_err)?;
        if legend {
            series
                .label(format!("{name} foot: commanded (filled), landed (outline)"))
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 20, y + 5)], color.mix(0.5).filled())
                });
        }
    }
    chart
        .draw_series(
            own.iter().filter(|s| s.foot.is_none()).map(|s| {
                Polygon::new(sole_outline(&s.commanded, sole), CONTEXT.mix(0.22).filled())
            }),
        )
        .map_err(draw_err)?;
    chart
        .draw_series(own.iter().filter_map(|s| {
            s.achieved.map(|a| {
                PathElement::new(sole_outline(&a, sole), foot_color(s.foot).stroke_width(2))
            })
        }))
        .map_err(draw_err)?;
    let in_span = |t: f64| t >= span.0 && t <= span.1;
    let zmp = chart
        .draw_series(LineSeries::new(
            trace
                .zmp
                .iter()
                .filter(|z| in_span(z.0))
                .map(|z| (z.1[0], z.1[1])),
            ZMP_REF.stroke_width(1),
        ))
        .map_err(draw_err)?;
    if legend {
        zmp.label("reference ZMP").legend(legend_line(ZMP_REF));
    }
    let torso = chart
        .draw_series(LineSeries::new(
            trace
                .torso
                .iter()
                .filter(|p| in_span(p.t))
                .map(|p| (p.position[0], p.position[1])),
            BLACK.stroke_width(1),
        ))
        .map_err(draw_err)?;
    if legend {
        torso.label("torso").legend(legend_line(BLACK));
    }
    chart
        .draw_series(own.iter().map(|s| number(s, BLACK)))
        .map_err(draw_err)?;
    if legend {
        chart
            .configure_series_labels()
            .label_font(("sans-serif", TICK_PX))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(draw_err)?;
    }
    Ok(())
}

/// One time panel: the reference and measured ZMP along world axis `axis`, the top views' time
/// spans shaded in turn and named.
fn time_panel(
    area: &DrawingArea<SVGBackend, Shift>,
    trace: &WalkTrace,
    axis: usize,
    label: &str,
    bands: &[((f64, f64), String)],
) -> Result<(), PlotError> {
    let t_end = trace.end_s().max(1e-3);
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
    let (lo, hi) = (lo - 0.02, hi + 0.02 + 0.12 * (hi - lo));
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_end, lo..hi)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc("time, s")
        .y_desc(label)
        .label_style(("sans-serif", TICK_PX))
        .axis_desc_style(("sans-serif", LABEL_PX))
        .light_line_style(WHITE)
        .draw()
        .map_err(draw_err)?;
    chart
        .draw_series(bands.iter().enumerate().filter(|(k, _)| k % 2 == 1).map(
            |(_, ((t0, t1), _))| Rectangle::new([(*t0, lo), (*t1, hi)], BLACK.mix(0.06).filled()),
        ))
        .map_err(draw_err)?;
    if axis == 0 {
        chart
            .draw_series(bands.iter().map(|((t0, _), name)| {
                Text::new(
                    name.clone(),
                    (*t0 + 0.01 * t_end, hi),
                    TextStyle::from(("sans-serif", TICK_PX).into_font())
                        .pos(Pos::new(HPos::Left, VPos::Top)),
                )
            }))
            .map_err(draw_err)?;
    }
    chart
        .draw_series(LineSeries::new(
            trace.zmp.iter().filter_map(|z| z.2.map(|m| (z.0, m[axis]))),
            ZMP_MEASURED.stroke_width(1),
        ))
        .map_err(draw_err)?
        .label("measured ZMP (sole sensors)")
        .legend(legend_line(ZMP_MEASURED));
    chart
        .draw_series(LineSeries::new(
            trace.zmp.iter().map(|z| (z.0, z.1[axis])),
            ZMP_REF.stroke_width(1),
        ))
        .map_err(draw_err)?
        .label("reference ZMP")
        .legend(legend_line(ZMP_REF));
    // One legend, in the first panel, below the band names.
    if axis == 0 {
        chart
            .configure_series_labels()
            .label_font(("sans-serif", TICK_PX))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::Coordinate(70, 28))
            .draw()
            .map_err(draw_err)?;
    }
    Ok(())
}

/// Reads the MCAP log at `log` and draws its picture for `model`: the walk read
/// ([`WalkTrace::end`] says whether the log was complete) and the SVG text, for the caller to
/// write.
pub fn plot_log(
    log: &Path,
    model: &RobotModel,
    title: &str,
) -> Result<(WalkTrace, String), PlotError> {
    let bytes = gaitmix_core::load::read_at_most(log, gaitmix_sim::log::MAX_LOG_BYTES)
        .map_err(|e| PlotError::Log(LogError::Io(e)))?;
    let trace = WalkTrace::from_mcap(&bytes)?;
    let text = svg(&trace, model, title)?;
    Ok((trace, text))
}

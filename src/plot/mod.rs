//! Pictures, as SVG.
//!
//! - A simulated walk, drawn from its MCAP log ([`svg`]): top views of the footprints (numbered,
//!   left and right feet in their own colours, commanded filled and achieved outlined), the torso
//!   path and the reference ZMP, a long walk split into panels of consecutive steps; a side view
//!   of the robot at a few instants (stick figures by forward kinematics from the logged joint
//!   angles); the reference and measured ZMP over time, with the panels' time spans shaded. It
//!   reads only the log (`/step_events`, `/torso_pose`, `/zmp`, `/joint_states`), so it draws any
//!   run, a killed one too (up to its last flushed step): `gaitmix plot demo.mcap` writes
//!   `demo.svg`.
//! - The footprint-domain sweeps of `gaitmix verify` as heat maps ([`sweep_svg`]), on a
//!   perceptual colour scale ([`viridis`]).

mod palette;
mod side;
mod sweep;
mod trace;
mod viridis;
mod walk;

use gaitmix_core::model::RobotModel;
use gaitmix_sim::log::LogError;
use plotters::prelude::*;

pub use sweep::{COLOUR_STEPS, axis_title, sweep_svg};
pub use trace::{StepTrace, TorsoSample, WalkTrace};
pub use viridis::viridis;
pub use walk::{STEPS_PER_PANEL, panels, plot_log, svg};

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

/// Largest extent of a picture's axes (m, or s of time): a log beyond it is refused, rather
/// than asking the plotting library for an axis it cannot tick.
pub const MAX_SPAN: f64 = 1e6;

/// Font size asked of plotters for tick labels and step numbers. Its SVG backend writes
/// `font-size` as the size asked divided by 1.24, so this is 12.1 px in the picture: the
/// smallest text of every picture, at least [`MIN_TEXT_PX`].
pub(crate) const TICK_PX: u32 = 15;
/// Font size asked for axis titles and panel captions (13.7 px in the picture).
pub(crate) const LABEL_PX: u32 = 17;
/// The smallest `font-size` any picture holds, px.
pub const MIN_TEXT_PX: f64 = 12.0;

fn check_span(lo: f64, hi: f64) -> Result<(), PlotError> {
    let span = hi - lo;
    if span.is_finite() && span <= MAX_SPAN && lo.abs() <= MAX_SPAN && hi.abs() <= MAX_SPAN {
        Ok(())
    } else {
        Err(PlotError::OutOfRange(span))
    }
}

fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// A legend entry: a short line in `color`.
fn legend_line(color: RGBColor) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
}

/// Length and width of the robot's sole rectangle, m.
pub fn sole_size(model: &RobotModel) -> [f64; 2] {
    let s = &model.params.sole;
    [s.front + s.back, s.inner + s.outer]
}

//! The colours of the feet, the same in every picture: the left foot's, the right foot's, and
//! the grey of footprints shown for context.

use gaitmix_core::model::Side;
use plotters::style::RGBColor;

/// Colour of the left foot's footprints and leg.
pub(crate) const LEFT: RGBColor = RGBColor(31, 119, 180);
/// Colour of the right foot's footprints and leg.
pub(crate) const RIGHT: RGBColor = RGBColor(230, 120, 0);
/// Colour of footprints shown for context (the end of the previous panel).
pub(crate) const CONTEXT: RGBColor = RGBColor(150, 150, 150);

/// Colour of a foot (grey when the log names neither).
pub(crate) fn foot_color(foot: Option<Side>) -> RGBColor {
    match foot {
        Some(Side::Left) => LEFT,
        Some(Side::Right) => RIGHT,
        None => CONTEXT,
    }
}

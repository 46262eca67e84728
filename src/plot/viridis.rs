//! A perceptual colour scale: dark violet (low) through blue and green to yellow (high), its
//! lightness rising steadily, so equal steps of value read as equal steps of colour, in grey
//! print too, and for the common colour-vision deficiencies.

use plotters::style::RGBColor;

/// Nine colours at equal steps of the viridis scale (its published anchor values, sRGB).
const ANCHORS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (72, 40, 120),
    (62, 73, 137),
    (49, 104, 142),
    (38, 130, 142),
    (31, 158, 137),
    (53, 183, 121),
    (110, 206, 88),
    (253, 231, 37),
];

/// Colour of `v` in [0, 1] (clamped; NaN reads as 0), linear between the anchors.
pub fn viridis(v: f64) -> RGBColor {
    let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    let x = v * (ANCHORS.len() - 1) as f64;
    let i = (x.floor() as usize).min(ANCHORS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |p: u8, q: u8| (f64::from(p) + (f64::from(q) - f64::from(p)) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ends are the scale's ends, and lightness (Rec. 709 luma) rises at every step.
    #[test]
    fn the_scale_runs_dark_to_light() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        let luma = |c: RGBColor| {
            0.2126 * f64::from(c.0) + 0.7152 * f64::from(c.1) + 0.0722 * f64::from(c.2)
        };
        let mut last = -1.0;
        for k in 0..=100 {
            let l = luma(viridis(k as f64 / 100.0));
            assert!(l > last, "luma falls at {k}: {l} after {last}");
            last = l;
        }
    }
}

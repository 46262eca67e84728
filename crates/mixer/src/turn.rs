//! Turning by any angle up to the library's largest (beyond Section 6.2): the turning
//! segments of the library's two angles `θ₁ < θ₂` (H6: 10° and 20°) mixed with each other and
//! with the straight patterns, keeping the start / regular / end structure of Section 6.2.
//!
//! The straight walk is the turning walk of angle 0: its regular step is the normal step
//! `(−s, 0) → (s, 0)` of the turning stride `s` ([`Corners::turn_stride`]), its start of turning
//! the normal step from the start area to `(s, 0)`, its end of turning the normal step from
//! `(−s, 0)` to the end area (the perpendicular superposition of Section 5.2, [`straight`]). So
//! every phase has corners at the angles `g = (0, θ₁, θ₂)` and a step at angle `θ` mixes the two
//! around it, linearly (the weights [`bracket`]):
//!
//! - start of turning to `θ`: the start-of-turning mixtures (bilinear over the start area, as at
//!   a library angle) of the two corner angles;
//! - end of turning from `θ`: the same with the end-of-turning mixtures over the end area;
//! - a turning step from the angle `θ` of the previous step to a new angle `θ'` (regular turning
//!   when `θ' = θ`): bilinear over `(θ, θ')` in the cell of `g × g` around it, like Eq. (11) over
//!   `(x₁, x₂)`. Its corners `Q(gᵢ, gⱼ)` are the regular segments where `i = j`, and elsewhere
//!   the superposition `Q(gᵢ, 0) + Q(0, gⱼ) − Q(0, 0)`: the end of turning from `gᵢ` to `(s, 0)`
//!   plus the start of turning from `(−s, 0)` to `gⱼ`, minus the straight step they share. It
//!   starts on `gᵢ`'s regular footprint and ends on `gⱼ`'s with weights summing to one, so its
//!   boundaries satisfy Eqs. (3)–(6) like a pattern's.
//!
//! At a library angle every weight is 0 or 1 and the mixture is exactly that of Section 6.2.
//! Between them one thing is not linear: a step that starts where the previous one landed at a
//! mixed angle starts at the mixture of the corner footprints, which differs from the inverse of
//! the mixed landing by second-order terms (under a millimetre for H6). The step's
//! [`Correction`](crate::step::Correction) carries that difference and fades it out, so the
//! steps still connect to rounding.

use crate::mix::{Corners, Mix, Quads, TurnSet, bilinear_into, normal_x_into};

/// The two corner angles around `theta` (rad, in `[0, θ₂]`) as (index into `(0, θ₁, θ₂)`,
/// weight), weights summing to one; a single term (the other of weight 0) at a corner angle.
pub fn bracket(c: &Corners, theta: f64) -> [(usize, f64); 2] {
    let g = [0.0, c.angles[0], c.angles[1]];
    let t = theta.clamp(0.0, g[2]);
    if let Some(k) = g.iter().position(|&a| a == t) {
        return [(k, 1.0), (k, 0.0)];
    }
    let k = if t < g[1] { 0 } else { 1 };
    let l = (t - g[k]) / (g[k + 1] - g[k]);
    [(k, 1.0 - l), (k + 1, l)]
}

/// True when `theta` (rad) is one of the angles the library has patterns for (0 included):
/// a step from there needs no correction.
pub fn is_corner(c: &Corners, theta: f64) -> bool {
    theta == 0.0 || theta == c.angles[0] || theta == c.angles[1]
}

/// The normal step `(x₁, y₁) → (x₂, y₂)` as one mixture: `x-z mix + y-z mix − in-place`
/// (Section 5.2, see [`crate::step::Step::base`]). `None` outside the domain of Eq. (11).
pub fn straight(c: &Corners, x1: f64, y1: f64, x2: f64, y2: f64) -> Option<Mix> {
    let mut m = Mix::empty();
    straight_into(&mut m, c, x1, y1, x2, y2).then_some(m)
}

/// [`straight`] written into `m`; `false` outside the domain of Eq. (11) (`m` then holds no
/// mixture to use).
pub fn straight_into(m: &mut Mix, c: &Corners, x1: f64, y1: f64, x2: f64, y2: f64) -> bool {
    if !normal_x_into(m, c, x1, x2) {
        return false;
    }
    let mut y = Mix::empty();
    bilinear_into(&mut y, c.normal_y, y1 / c.y, y2 / c.y);
    m.add(&y, 1.0).is_ok() && m.add_term(c.normal_x[0], -1.0).is_ok()
}

/// [`Quads`] of every turning type and foot role of the swing foot's `corners`:
/// `[backward][outer]`. They depend on the library alone (the segments and the turning
/// stride), not on a footprint, so the generator has [`crate::mix::Patterns`] make them once
/// and every turning step adds two to four of them instead of building them again.
pub fn quads(corners: &Corners) -> [[Quads; 2]; 2] {
    let mut t = [[[[None; 3]; 3]; 2]; 2];
    for (b, by_role) in t.iter_mut().enumerate() {
        for (o, q) in by_role.iter_mut().enumerate() {
            let seg = Segments {
                corners,
                sets: [corners.turn[0][b][o], corners.turn[1][b][o]],
                backward: b == 1,
                quads: None,
            };
            for (i, row) in q.iter_mut().enumerate() {
                for (j, cell) in row.iter_mut().enumerate() {
                    *cell = seg.q(i, j);
                }
            }
        }
    }
    t
}

/// The turning segments of one turning type and foot role, with the grid they stand on.
#[derive(Clone, Copy, Debug)]
pub struct Segments<'c> {
    /// The corners of the swing foot's patterns.
    pub corners: &'c Corners,
    /// The turning sets of the two library angles (`[θ₁, θ₂]`) for this type and role.
    pub sets: [TurnSet; 2],
    /// Backward turning walk.
    pub backward: bool,
    /// The corners `Q(gᵢ, gⱼ)` of these segments made beforehand ([`quads`]); `None` builds
    /// each one when a step needs it (the same mixture).
    pub quads: Option<&'c Quads>,
}

impl Segments<'_> {
    /// The turning walk's stride along its path, signed: negative for a backward walk.
    pub fn stride(&self) -> f64 {
        let s = self.corners.turn_stride;
        if self.backward { -s } else { s }
    }

    /// Start of turning from `(x₁, y₁)` to corner angle `k` of `(0, θ₁, θ₂)`, into `m`.
    fn start_at(&self, m: &mut Mix, k: usize, x1: f64, y1: f64) -> bool {
        let c = self.corners;
        match k {
            0 => straight_into(m, c, x1, y1, self.stride(), 0.0),
            _ => {
                bilinear_into(m, self.sets[k - 1].start, x1.abs() / c.x, y1 / c.y);
                true
            }
        }
    }

    /// End of turning from corner angle `k` to `(x₂, y₂)`, into `m`.
    fn end_at(&self, m: &mut Mix, k: usize, x2: f64, y2: f64) -> bool {
        let c = self.corners;
        match k {
            0 => straight_into(m, c, -self.stride(), 0.0, x2, y2),
            _ => {
                bilinear_into(m, self.sets[k - 1].end, x2.abs() / c.x, y2 / c.y);
                true
            }
        }
    }

    /// The corner `Q(gᵢ, gⱼ)` of a turning step from angle `gᵢ` to `gⱼ` (module docs).
    pub fn q(&self, i: usize, j: usize) -> Option<Mix> {
        let s = self.stride();
        if i == j {
            return match i {
                0 => straight(self.corners, -s, 0.0, s, 0.0),
                _ => Some(Mix::single(self.sets[i - 1].regular)),
            };
        }
        let (mut m, mut t) = (Mix::empty(), Mix::empty());
        if !(self.end_at(&mut m, i, s, 0.0) && self.start_at(&mut t, j, -s, 0.0)) {
            return None;
        }
        m.add(&t, 1.0).ok()?;
        m.add(&self.q(0, 0)?, -1.0).ok()?;
        Some(m)
    }

    /// The point of the start area (forward walk: `x₁ ∈ [−X, 0]`, backward: `[0, X]`;
    /// `y₁ ∈ [0, Y]`) nearest to `(x₁, y₁)`.
    pub fn start_area(&self, x1: f64, y1: f64) -> (f64, f64) {
        let c = self.corners;
        let x = if self.backward {
            x1.clamp(0.0, c.x)
        } else {
            x1.clamp(-c.x, 0.0)
        };
        (x, y1.clamp(0.0, c.y))
    }

    /// The point of the end area (forward walk: `x₂ ∈ [0, X]`, backward: `[−X, 0]`;
    /// `y₂ ∈ [0, Y]`) nearest to `(x₂, y₂)`.
    pub fn end_area(&self, x2: f64, y2: f64) -> (f64, f64) {
        let c = self.corners;
        let x = if self.backward {
            x2.clamp(-c.x, 0.0)
        } else {
            x2.clamp(0.0, c.x)
        };
        (x, y2.clamp(0.0, c.y))
    }

    /// Start of turning from the start area `(x₁, y₁)` to the turning angle `theta` (rad).
    pub fn start(&self, x1: f64, y1: f64, theta: f64) -> Option<Mix> {
        let mut m = Mix::empty();
        self.start_into(&mut m, x1, y1, theta).then_some(m)
    }

    /// [`start`](Self::start) written into `m`; `false` where it is `None` (`m` then holds
    /// no mixture to use).
    pub fn start_into(&self, m: &mut Mix, x1: f64, y1: f64, theta: f64) -> bool {
        m.clear();
        let mut t = Mix::empty();
        for (k, w) in bracket(self.corners, theta) {
            if w != 0.0 && !(self.start_at(&mut t, k, x1, y1) && m.add(&t, w).is_ok()) {
                return false;
            }
        }
        true
    }

    /// End of turning from the turning angle `theta` to the end area `(x₂, y₂)`.
    pub fn end(&self, theta: f64, x2: f64, y2: f64) -> Option<Mix> {
        let mut m = Mix::empty();
        self.end_into(&mut m, theta, x2, y2).then_some(m)
    }

    /// [`end`](Self::end) written into `m`; `false` where it is `None`.
    pub fn end_into(&self, m: &mut Mix, theta: f64, x2: f64, y2: f64) -> bool {
        m.clear();
        let mut t = Mix::empty();
        for (k, w) in bracket(self.corners, theta) {
            if w != 0.0 && !(self.end_at(&mut t, k, x2, y2) && m.add(&t, w).is_ok()) {
                return false;
            }
        }
        true
    }

    /// A turning step from the angle `from` to the angle `to` (regular turning when equal).
    pub fn turning(&self, from: f64, to: f64) -> Option<Mix> {
        let mut m = Mix::empty();
        self.turning_into(&mut m, from, to).then_some(m)
    }

    /// [`turning`](Self::turning) written into `m`; `false` where it is `None`.
    pub fn turning_into(&self, m: &mut Mix, from: f64, to: f64) -> bool {
        m.clear();
        for (i, wi) in bracket(self.corners, from) {
            for (j, wj) in bracket(self.corners, to) {
                if wi * wj == 0.0 {
                    continue;
                }
                let made;
                let q = match self.quads {
                    Some(t) => match t[i][j].as_ref() {
                        Some(q) => q,
                        None => return false,
                    },
                    None => match self.q(i, j) {
                        Some(q) => {
                            made = q;
                            &made
                        }
                        None => return false,
                    },
                };
                if m.add(q, wi * wj).is_err() {
                    return false;
                }
            }
        }
        true
    }
}

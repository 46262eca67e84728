//! The support polygon: the convex hull of the sole rectangles in contact, on the ground plane,
//! and the signed margin of a point (the ZMP) to its edge.
//!
//! Invariant: vertices are counter-clockwise with no three collinear; at most 8 (two rectangles).

use nalgebra::{Isometry3, Point3, Vector2};

use crate::model::{Side, SoleRect};

/// Maximum vertex count: the hull of two rectangles.
pub const MAX_VERTICES: usize = 8;

/// Why a support polygon could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SupportError {
    /// No sole was given.
    NoContact,
    /// A sole pose is NaN or infinite.
    NotFinite,
    /// The soles span no area (degenerate rectangle).
    Degenerate,
}

impl core::fmt::Display for SupportError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SupportError::NoContact => write!(f, "no sole in contact"),
            SupportError::NotFinite => write!(f, "a sole pose is not finite"),
            SupportError::Degenerate => write!(f, "the support polygon has no area"),
        }
    }
}

impl core::error::Error for SupportError {}

/// A convex support polygon on the ground plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SupportPolygon {
    vertices: [Vector2<f64>; MAX_VERTICES],
    n: usize,
}

/// The four ground-plane corners of a sole rectangle of the `side` foot at `sole` (sole frame,
/// world), counter-clockwise.
pub fn sole_corners(rect: &SoleRect, side: Side, sole: &Isometry3<f64>) -> [Vector2<f64>; 4] {
    // Outward is +y for the left foot, −y for the right.
    let (left, right) = match side {
        Side::Left => (rect.outer, rect.inner),
        Side::Right => (rect.inner, rect.outer),
    };
    let local = [
        (-rect.back, -right),
        (rect.front, -right),
        (rect.front, left),
        (-rect.back, left),
    ];
    local.map(|(x, y)| {
        let p = sole * Point3::new(x, y, 0.0);
        Vector2::new(p.x, p.y)
    })
}

/// The edges of a [`SupportPolygon`], counter-clockwise, each with its direction and its length:
/// what [`SupportEdges::margin`] needs of the polygon, computed once for the margins of many
/// points (a pattern's support polygons stay the same while its torso is corrected).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SupportEdges {
    /// Each edge's first vertex.
    a: [Vector2<f64>; MAX_VERTICES],
    /// Each edge's second vertex.
    b: [Vector2<f64>; MAX_VERTICES],
    /// `b − a`.
    e: [Vector2<f64>; MAX_VERTICES],
    /// `|b − a|`.
    len: [f64; MAX_VERTICES],
    /// Edge count.
    n: usize,
}

impl SupportEdges {
    /// Signed distance from `p` to the polygon's edge, m: positive inside (distance to the nearest
    /// edge), negative outside (minus the distance to the polygon).
    ///
    /// The distances to the edges' lines come first; only a point outside one of them needs its
    /// distances to the edges themselves (the nearest point of each segment), which decide the
    /// margin there.
    pub fn margin(&self, p: &Vector2<f64>) -> f64 {
        let n = self.n;
        let mut inside = f64::INFINITY;
        let mut is_inside = true;
        for i in 0..n {
            let signed = cross(&self.a[i], &self.b[i], p) / self.len[i];
            if signed < 0.0 {
                is_inside = false;
            }
            inside = inside.min(signed);
        }
        if is_inside {
            return inside;
        }
        let mut outside = f64::INFINITY;
        for i in 0..n {
            let (a, e, len) = (self.a[i], self.e[i], self.len[i]);
            let t = ((p - a).dot(&e) / (len * len)).clamp(0.0, 1.0);
            outside = outside.min((p - (a + e * t)).norm());
        }
        -outside
    }
}

fn cross(o: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

impl SupportPolygon {
    /// The hull of the given soles (one for single support, two for double support).
    pub fn from_soles(
        rect: &SoleRect,
        soles: &[(Side, Isometry3<f64>)],
    ) -> Result<Self, SupportError> {
        if soles.is_empty() || soles.len() > 2 {
            return Err(SupportError::NoContact);
        }
        let mut pts = [Vector2::zeros(); MAX_VERTICES];
        let mut n = 0;
        for (side, pose) in soles {
            let finite = pose
                .translation
                .vector
                .iter()
                .chain(pose.rotation.coords.iter())
                .all(|v| v.is_finite());
            if !finite {
                return Err(SupportError::NotFinite);
            }
            for c in sole_corners(rect, *side, pose) {
                pts[n] = c;
                n += 1;
            }
        }
        Self::hull(&mut pts[..n])
    }

    /// Convex hull of up to [`MAX_VERTICES`] points (Andrew's monotone chain), in place.
    pub fn hull(pts: &mut [Vector2<f64>]) -> Result<Self, SupportError> {
        if pts.len() > MAX_VERTICES {
            return Err(SupportError::Degenerate);
        }
        if !pts.iter().all(|p| p.x.is_finite() && p.y.is_finite()) {
            return Err(SupportError::NotFinite);
        }
        // Insertion sort by (x, y): at most 8 points, no allocation.
        for i in 1..pts.len() {
            let mut j = i;
            while j > 0 && (pts[j - 1].x, pts[j - 1].y) > (pts[j].x, pts[j].y) {
                pts.swap(j - 1, j);
                j -= 1;
            }
        }
        let mut h = [Vector2::zeros(); 2 * MAX_VERTICES];
        let mut k = 0;
        for p in pts.iter() {
            while k >= 2 && cross(&h[k - 2], &h[k - 1], p) <= 0.0 {
                k -= 1;
            }
            h[k] = *p;
            k += 1;
        }
        let lower = k + 1;
        for p in pts.iter().rev().skip(1) {
            while k >= lower && cross(&h[k - 2], &h[k - 1], p) <= 0.0 {
                k -= 1;
            }
            h[k] = *p;
            k += 1;
        }
        let n = k.saturating_sub(1);
        if n < 3 {
            return Err(SupportError::Degenerate);
        }
        let mut vertices = [Vector2::zeros(); MAX_VERTICES];
        vertices[..n].copy_from_slice(&h[..n]);
        Ok(SupportPolygon { vertices, n })
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> &[Vector2<f64>] {
        &self.vertices[..self.n]
    }

    /// Signed distance from `p` to the polygon's edge, m: positive inside (distance to the nearest
    /// edge), negative outside (minus the distance to the polygon). The same as
    /// [`SupportEdges::margin`] of [`SupportPolygon::edges`].
    pub fn margin(&self, p: &Vector2<f64>) -> f64 {
        self.edges().margin(p)
    }

    /// The edges with their lengths, for the margins of many points to one polygon
    /// ([`SupportEdges::margin`]).
    pub fn edges(&self) -> SupportEdges {
        let v = self.vertices();
        let mut edges = SupportEdges {
            a: [Vector2::zeros(); MAX_VERTICES],
            b: [Vector2::zeros(); MAX_VERTICES],
            e: [Vector2::zeros(); MAX_VERTICES],
            len: [0.0; MAX_VERTICES],
            n: v.len(),
        };
        for i in 0..v.len() {
            let (a, b) = (v[i], v[(i + 1) % v.len()]);
            edges.a[i] = a;
            edges.b[i] = b;
            edges.e[i] = b - a;
            edges.len[i] = edges.e[i].norm();
        }
        edges
    }
    /// True when `p` is inside or on the edge.
    pub fn contains(&self, p: &Vector2<f64>) -> bool {
        self.margin(p) >= 0.0
    }
}

//! Support polygon of H6's soles in the neutral stance and the ZMP margin to its edge.

use gaitmix_core::model::Side;
use gaitmix_core::posture::neutral_sole;
use gaitmix_core::support::{SupportError, SupportPolygon};
use gaitmix_robots::h6::robot as default_robot;
use nalgebra::{Isometry3, Vector2};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12
}

#[test]
fn double_support_margins_in_the_neutral_stance() {
    let robot = default_robot().expect("H6 loads");
    let m = &robot.model;
    let rect = m.params.sole;
    // 220 x 140 mm soles, centres 176 mm apart.
    assert!(close(rect.front + rect.back, 0.220) && close(rect.inner + rect.outer, 0.140));
    assert!(close(m.params.stance_width, 0.176));
    let soles = [
        (Side::Left, neutral_sole(m, Side::Left)),
        (Side::Right, neutral_sole(m, Side::Right)),
    ];
    let poly = SupportPolygon::from_soles(&rect, &soles).expect("polygon");
    // The hull of two aligned rectangles is the rectangle x ±110, y ±158 mm.
    let v = poly.vertices();
    assert_eq!(v.len(), 4, "vertices {v:?}");
    for c in v {
        assert!(
            close(c.x.abs(), 0.110) && close(c.y.abs(), 0.158),
            "vertex {c}"
        );
    }
    // Centre between the feet: min(110 to front/back, 88 + 70 = 158 to the sides) = 110 mm.
    let centre = poly.margin(&Vector2::zeros());
    assert!(close(centre, 0.110), "margin at the centre {centre}");
    // 10 mm outside the outer edge of either foot: −10 mm.
    for s in [1.0, -1.0] {
        let out = poly.margin(&Vector2::new(0.0, s * 0.168));
        assert!(close(out, -0.010), "margin outside the side edge {out}");
    }
    // 10 mm ahead of the toes, 20 mm behind the heels.
    assert!(close(poly.margin(&Vector2::new(0.120, 0.05)), -0.010));
    assert!(close(poly.margin(&Vector2::new(-0.130, -0.05)), -0.020));
    // Outside a corner: Euclidean distance to the corner (3-4-5 mm).
    assert!(close(poly.margin(&Vector2::new(0.113, 0.162)), -0.005));
    // Inside, nearer the side edge than the front: 5 mm from the left edge.
    assert!(close(poly.margin(&Vector2::new(0.0, 0.153)), 0.005));
    assert!(
        poly.contains(&Vector2::new(0.110, 0.158)) && !poly.contains(&Vector2::new(0.0, 0.1581))
    );
}

#[test]
fn single_support_margin_at_the_sole_centre_is_70_mm() {
    let robot = default_robot().expect("H6 loads");
    let m = &robot.model;
    let rect = m.params.sole;
    for side in Side::BOTH {
        let sole = neutral_sole(m, side);
        let poly = SupportPolygon::from_soles(&rect, &[(side, sole)]).expect("polygon");
        assert_eq!(poly.vertices().len(), 4);
        let c = Vector2::new(sole.translation.vector.x, sole.translation.vector.y);
        let margin = poly.margin(&c);
        assert!(
            close(margin, 0.070),
            "{side:?}: margin at the sole centre {margin}"
        );
        // The point between the feet is outside a single sole by 88 − 70 = 18 mm.
        let between = poly.margin(&Vector2::zeros());
        assert!(
            close(between, -0.018),
            "{side:?}: margin between the feet {between}"
        );
    }
}

#[test]
fn rotated_sole_and_errors() {
    let robot = default_robot().expect("H6 loads");
    let rect = robot.model.params.sole;
    // A sole turned 90°: its long side now lies along y, so the centre margin is still 70 mm
    // and a point 100 mm to its left (inside the turned 110 mm half length) has margin 10 mm.
    let sole = Isometry3::rotation(nalgebra::Vector3::z() * std::f64::consts::FRAC_PI_2);
    let poly = SupportPolygon::from_soles(&rect, &[(Side::Left, sole)]).expect("polygon");
    assert!(close(poly.margin(&Vector2::zeros()), 0.070));
    assert!(close(poly.margin(&Vector2::new(0.0, 0.100)), 0.010));
    assert_eq!(
        SupportPolygon::from_soles(&rect, &[]),
        Err(SupportError::NoContact)
    );
    let nan = Isometry3::translation(f64::NAN, 0.0, 0.0);
    assert_eq!(
        SupportPolygon::from_soles(&rect, &[(Side::Left, nan)]),
        Err(SupportError::NotFinite)
    );
}

/// The margin of a point to a support polygon (`SupportPolygon::margin`, and the edges computed
/// once, `SupportEdges::margin`) is, to the bit, the distance to its edges as it was computed
/// edge by edge (line distances and segment distances together), for random soles in single
/// and double support and random points inside and outside.
#[test]
fn the_margin_from_the_edges_is_the_edge_by_edge_margin_bit_for_bit() {
    use nalgebra::{Translation3, UnitQuaternion};
    fn reference(v: &[Vector2<f64>], p: &Vector2<f64>) -> f64 {
        let cross = |o: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>| {
            (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
        };
        let mut inside = f64::INFINITY;
        let mut outside = f64::INFINITY;
        let mut is_inside = true;
        for i in 0..v.len() {
            let (a, b) = (v[i], v[(i + 1) % v.len()]);
            let e = b - a;
            let len = e.norm();
            let signed = cross(&a, &b, p) / len;
            if signed < 0.0 {
                is_inside = false;
            }
            inside = inside.min(signed);
            let t = ((p - a).dot(&e) / (len * len)).clamp(0.0, 1.0);
            outside = outside.min((p - (a + e * t)).norm());
        }
        if is_inside { inside } else { -outside }
    }
    let robot = default_robot().expect("H6 loads");
    let rect = robot.model.params.sole;
    let mut rng = gaitmix_core::rng::SplitMix64::new(3);
    let (mut inside, mut outside) = (0, 0);
    for _ in 0..2000 {
        let mut sole = |side: Side| {
            let iso = Isometry3::from_parts(
                Translation3::new(rng.range(-0.2, 0.2), rng.range(-0.3, 0.3), 0.0),
                UnitQuaternion::from_euler_angles(0.0, 0.0, rng.range(-0.8, 0.8)),
            );
            (side, iso)
        };
        let soles = [sole(Side::Left), sole(Side::Right)];
        let n = 1 + rng.below(2) as usize;
        let Ok(poly) = SupportPolygon::from_soles(&rect, &soles[..n]) else {
            continue;
        };
        let edges = poly.edges();
        for _ in 0..20 {
            let p = Vector2::new(rng.range(-0.4, 0.4), rng.range(-0.5, 0.5));
            let want = reference(poly.vertices(), &p);
            assert_eq!(poly.margin(&p).to_bits(), want.to_bits());
            assert_eq!(edges.margin(&p).to_bits(), want.to_bits());
            if want >= 0.0 {
                inside += 1;
            } else {
                outside += 1;
            }
        }
    }
    assert!(
        inside > 1000 && outside > 1000,
        "{inside} inside, {outside} outside"
    );
}

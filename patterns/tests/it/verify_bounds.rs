//! The acceptance of `gaitmix verify`: the paper's two mixture checks and the sweep of the whole
//! footprint domain, whole-body ZMP at 1 ms through IK, within the bounds of `verify`.

use gaitmix_core::model::Side;
use gaitmix_patterns::verify::{
    ANGLE_RATIO, CELL_AVG_MM, CELL_MAX_MM, CHECK_AVG_MM, CHECK_MAX_MM, Cell, PACE_RATIO, Sweep,
    paper_checks, step_time_sweeps, sweeps_at, sweeps_where,
};
use gaitmix_robots::h6::LIBRARY as H6_LIBRARY;

/// A swept cell within verify's bounds: mean and largest whole-body ZMP error, and the ZMP
/// inside the support polygon.
pub(super) fn assert_cell(sweep: &str, c: &Cell) {
    assert!(
        c.eval.avg * 1e3 <= CELL_AVG_MM
            && c.eval.max * 1e3 <= CELL_MAX_MM
            && c.eval.min_zmp_margin > 0.0,
        "{sweep} {}: average {:.4} mm, max {:.4} mm, margin {:.1} mm",
        c.label,
        c.eval.avg * 1e3,
        c.eval.max * 1e3,
        c.eval.min_zmp_margin * 1e3
    );
}

#[test]
fn the_paper_checks_and_every_swept_cell_are_within_bounds() {
    let all = check(H6_LIBRARY, 1, Feet::Both);
    let grid_points: usize = all
        .iter()
        .filter(|s| s.grid.len() > 1)
        .map(|s| s.grid.len())
        .sum();
    // The footprint sweeps on the 10 x 10 grid (six of them turning with any footprint), and
    // the twelve turning-angle sweeps at 1 deg over 0..20 deg (21 x 21) whatever the grid.
    assert_eq!(grid_points, 2 * (5 + 4 * 2 * 2 + 6) * 100 + 12 * 21 * 21);
    for s in &all {
        assert_eq!(s.grid.len(), s.cells.len() + s.skipped, "{}", s.name);
    }
}

/// The compact library (`gaitmix patterns compact`, stride 5) meets the same bounds, its
/// turning-angle sweeps every 5 deg (compacting thins the samples in time, not the angles the
/// mixture is made of: the 1 deg sweeps of the full library above cover those). Its footprint
/// sweeps are the left foot's: compacting thins both feet's patterns alike (H6 has one set,
/// mirrored for the right foot), the paper's checks below still run on both feet and must
/// agree, and the right foot's mirrored steps are swept whole on the full library above.
#[test]
fn the_compact_library_passes_the_same_checks() {
    let compact = gaitmix_patterns::library::compact(H6_LIBRARY, 5).expect("compacts");
    let all = check(&compact, 5, Feet::Left);
    let angle_points: usize = all
        .iter()
        .filter(|s| s.angles != [false, false])
        .map(|s| s.grid.len())
        .sum();
    assert_eq!(angle_points, 12 * 5 * 5);
}

/// Which feet's footprint sweeps [`check`] runs.
#[derive(Clone, Copy, PartialEq)]
enum Feet {
    Both,
    Left,
}

/// The paper checks and the sweeps of `lib` (turning-angle sweeps every `angle_step_deg`),
/// each against its bounds.
fn check(lib: &[u8], angle_step_deg: usize, feet: Feet) -> Vec<Sweep> {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let [fwd, perp] = paper_checks(&robot.model, lib, Side::Left).expect("checks run");
    // H6 is its own mirror image: its right-foot steps mirror the left-foot patterns exactly.
    let [fwd_r, perp_r] = paper_checks(&robot.model, lib, Side::Right).expect("checks run");
    assert!((fwd_r.avg - fwd.avg).abs() < 1e-9 && (perp_r.avg - perp.avg).abs() < 1e-9);
    // Forward mixture (paper: 0.6 mm) and perpendicular mixture (paper: 0.4 mm): average
    // <= 0.6 mm, max <= 1.5 mm, ZMP inside the support polygon.
    for (name, e) in [("forward", &fwd), ("perpendicular", &perp)] {
        println!(
            "{name}: avg {:.4} mm (x {:.4}, y {:.4}), max {:.4} mm",
            e.avg * 1e3,
            e.avg_x * 1e3,
            e.avg_y * 1e3,
            e.max * 1e3
        );
        assert!(
            e.avg * 1e3 <= CHECK_AVG_MM && e.max * 1e3 <= CHECK_MAX_MM && e.min_zmp_margin > 0.0,
            "{name}: average {:.4} mm, max {:.4} mm, margin {:.1} mm",
            e.avg * 1e3,
            e.max * 1e3,
            e.min_zmp_margin * 1e3
        );
    }
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let all = match feet {
        Feet::Both => sweeps_at(&robot.model, lib, 10, angle_step_deg, threads),
        Feet::Left => sweeps_where(&robot.model, lib, &[], 10, angle_step_deg, threads, &|n| {
            !n.starts_with("right foot: ")
        }),
    }
    .expect("sweeps run");
    // Forward, sideward, combined, start, stop, each turning type x foot x phase, and turning
    // to any footprint at three angles both ways; both feet; and the turning-angle sweeps
    // (change, start, end x walking direction x turning direction), of left-foot steps.
    let per_foot = 5 + 4 * 2 * 3 + 6;
    let right = if feet == Feet::Both { per_foot } else { 0 };
    assert_eq!(all.len(), per_foot + right + 12);
    assert_eq!(all.iter().filter(|s| s.foot == Side::Right).count(), right);
    // The library's two turning angles (H6: 10 and 20 deg), the corners of the angle mixture.
    let w = gaitmix_mixer::Walker::from_library(lib, &robot.model, Side::Left).expect("walker");
    let lib_deg = w.generator().patterns.corners.angles.map(f64::to_degrees);
    let mut angle_sweeps = 0;
    for s in &all {
        assert!(!s.cells.is_empty(), "{}: no cell", s.name);
        if let Some(f) = s.angle_figures(lib_deg) {
            // Any angle: every cell between the library's angles within 2x of the worst cell at
            // them.
            angle_sweeps += 1;
            assert_eq!(s.foot, Side::Left);
            assert!(f.corners > 0 && f.mixed > 0, "{}: {f:?}", s.name);
            assert!(
                f.ratio() <= ANGLE_RATIO,
                "{}: mixed cells {:.4} mm, corners {:.4} mm",
                s.name,
                f.mixed_worst * 1e3,
                f.corner_worst * 1e3
            );
        } else if s.name.ends_with("regular") {
            assert_eq!(s.cells.len(), 1);
        } else if s
            .name
            .trim_start_matches("right foot: ")
            .starts_with("forward")
        {
            // The same-sign corners beyond the covered triangles are outside the domain.
            assert!(s.cells.len() >= 80, "{}: {} cells", s.name, s.cells.len());
        } else {
            assert_eq!(s.cells.len(), 100, "{}: 10 x 10 cells", s.name);
        }
        for c in &s.cells {
            assert_cell(&s.name, c);
        }
    }
    assert_eq!(angle_sweeps, 12);
    all
}

/// A step time per step: the step-time sweeps (every 50 ms over H6's pace families,
/// 0.6 to 1.4 s: forward, sideward, start and turning steps) have every cell between the
/// families within 2x of the worst cell at a family's own step time, and inside the bounds of
/// every swept cell.
#[test]
fn step_time_sweeps_are_within_2x_of_the_pace_families() {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let paces = gaitmix_robots::h6::PACES;
    let all = step_time_sweeps(&robot.model, H6_LIBRARY, paces, threads).expect("sweeps run");
    assert_eq!(all.len(), 4);
    let family_s = [0.6, 0.8, 1.0, 1.1, 1.4];
    for s in &all {
        // 0.6 to 1.4 s every 50 ms: 17 step times (5 of them the families') x 17 footprint
        // points.
        assert_eq!(s.grid.len(), 289, "{}", s.name);
        assert_eq!(s.skipped, 0, "{}: cells outside the domain", s.name);
        let f = s.pace_figures(&family_s).expect("a step-time sweep");
        println!(
            "{}: corners {} worst {:.4} mm, mixed {} worst {:.4} mm, ratio {:.2}",
            s.name,
            f.corners,
            f.corner_worst * 1e3,
            f.mixed,
            f.mixed_worst * 1e3,
            f.ratio()
        );
        assert_eq!((f.corners, f.mixed), (85, 204), "{}", s.name);
        assert!(
            f.ratio() <= PACE_RATIO,
            "{}: ratio {:.2}",
            s.name,
            f.ratio()
        );
        for c in &s.cells {
            assert_cell(&s.name, c);
        }
    }
}

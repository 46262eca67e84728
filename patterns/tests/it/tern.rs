//! Tern, the robot nothing in the project was tuned for: its robot.toml (`gaitmix robot init` +
//! its `[patterns]` section) builds at once, the build gives the committed bytes of its library and of its pace
//! families, the paper's checks and the sweeps pass on both feet with the right foot's steps as
//! good as the left's (within 2x), and the grid shrinks to what the robot can do when robot.toml
//! asks for more.

use gaitmix_core::model::Side;
use gaitmix_patterns::build::Settings;
use gaitmix_patterns::fit::{FitError, GridAxis, build_fitted};
use gaitmix_patterns::verify::{CHECK_AVG_MM, CHECK_MAX_MM, paper_checks, sweeps_at};

#[test]
fn terns_library_builds_at_once_and_gives_the_committed_bytes() {
    let robot = gaitmix_robots::tern::robot().expect("Tern");
    let m = &robot.model;
    let t0 = std::time::Instant::now();
    let f =
        build_fitted(m, &Settings::for_robot(&robot), 2, false, &|_, _, _, _| {}).expect("builds");
    println!(
        "Tern: {} patterns in {:.2} s",
        f.library.patterns.len(),
        t0.elapsed().as_secs_f64()
    );
    assert_eq!(f.attempts, 1, "{:?}", f.shrinks);
    assert!(f.shrinks.is_empty() && f.misses.is_empty());
    // Both feet: 93 left-foot and 93 right-foot patterns.
    assert_eq!(f.library.patterns.len(), 186);
    assert_eq!(
        f.library
            .patterns
            .iter()
            .filter(|b| b.spec.foot == Side::Right)
            .count(),
        93
    );
    // The CoM is 10 mm to the left: the torso stands 12.5 mm to the right at rest.
    assert!(
        (f.library.constants.y_t + 0.0125).abs() < 0.002,
        "y_T {}",
        f.library.constants.y_t
    );
    let full = gaitmix_patterns::library::encode(
        &f.library.patterns,
        m.hash(),
        m.params.sample_period,
        &f.library.constants,
    );
    let compact = gaitmix_patterns::library::compact(&full, 5).expect("compacts");
    assert!(
        compact == gaitmix_robots::tern::LIBRARY,
        "the rebuilt library differs from patterns/tern/library.gmp (rebuild: gaitmix build-patterns --robot models/tern/robot.toml --out DIR && gaitmix patterns compact DIR --out patterns/tern)"
    );
    // The pace families (981, 1199, 1308 and 1526 ms) in the same build, each compacted at the
    // stride `patterns compact` gives it (the nearest to 5 that fits its steps: 3, 11, 4, 7).
    let shipped = gaitmix_robots::tern::PACES;
    assert_eq!(f.library.paces.len(), shipped.len());
    let mut strides = Vec::new();
    for (pace, shipped) in f.library.paces.iter().zip(shipped) {
        let full = gaitmix_patterns::library::encode(
            &pace.patterns,
            m.hash(),
            m.params.sample_period,
            &f.library.constants,
        );
        let stride = gaitmix_patterns::library::stride_for(&full, 5).expect("a stride fits");
        strides.push(stride);
        let compact = gaitmix_patterns::library::compact(&full, stride).expect("compacts");
        assert!(
            compact == *shipped,
            "the rebuilt {} differs from the shipped one (rebuild as above)",
            gaitmix_patterns::build::pace_file(pace.step_time)
        );
    }
    assert_eq!(strides, [3, 11, 4, 7]);
}

#[test]
fn terns_steps_pass_the_checks_on_both_feet() {
    let robot = gaitmix_robots::tern::robot().expect("Tern");
    let lib = gaitmix_robots::tern::LIBRARY;
    for foot in Side::BOTH {
        for e in paper_checks(&robot.model, lib, foot).expect("checks run") {
            assert!(
                e.avg * 1e3 <= CHECK_AVG_MM && e.max * 1e3 <= CHECK_MAX_MM,
                "{foot:?}: {:.4} / {:.4} mm",
                e.avg * 1e3,
                e.max * 1e3
            );
            assert!(e.min_zmp_margin > 0.0);
        }
    }
    // The turning-angle sweeps every 5 deg (the 1 deg sweeps are H6's acceptance, in
    // verify_bounds.rs).
    let all = sweeps_at(&robot.model, lib, 6, 5, 2).expect("sweeps");
    let mut mean = [0.0; 2];
    let mut n = [0usize; 2];
    // Every cell, turning to any footprint over the whole domain included: Tern's turning
    // stride (136 mm, models/tern/robot.toml) keeps the 160 mm strides within the bounds (with
    // 88 mm the 15-20 deg steps there reached 1.20 / 4.03 mm).
    for s in &all {
        for c in &s.cells {
            super::verify_bounds::assert_cell(&s.name, c);
            // The feet compared on the sweeps both have (the 1 deg turning-angle sweeps
            // are of left-foot steps only).
            if s.angles == [false, false] {
                mean[s.foot.index()] += c.eval.avg;
                n[s.foot.index()] += 1;
            }
        }
    }
    let (l, r) = (mean[0] / n[0] as f64, mean[1] / n[1] as f64);
    println!(
        "Tern: cell averages left {:.4} mm, right {:.4} mm",
        l * 1e3,
        r * 1e3
    );
    assert!(n[0] > 300 && n[0] == n[1]);
    assert!(r <= 2.0 * l, "right {r} vs left {l}");
}

#[test]
fn the_grid_shrinks_to_what_tern_can_do() {
    let robot = gaitmix_robots::tern::robot().expect("Tern");
    let mut s = Settings::for_robot(&robot);
    // The fit of the nominal family alone: the grid is fitted over every family at once, and
    // the sideward corner stops at the nominal steps' joints.
    s.step_time_count = 0;
    // 53 mm of side step needs more than Tern's 15 degrees of ankle roll (less its 1 degree margin).
    s.grid.y = 0.053;
    let f = build_fitted(&robot.model, &s, 2, false, &|_, _, _, _| {}).expect("fits");
    assert!(!f.shrinks.is_empty());
    assert!(
        f.shrinks.iter().all(|x| x.axis == GridAxis::Sideward),
        "{:?}",
        f.shrinks
    );
    assert!(
        f.grid.y < 0.053 && f.grid.y >= 0.044,
        "fitted to {}",
        f.grid.y
    );
    assert!(
        f.shrinks[0].reason.contains("joint"),
        "{}",
        f.shrinks[0].reason
    );
    assert_eq!(
        (f.grid.x, f.grid.turn_stride),
        (s.grid.x, s.grid.turn_stride)
    );
}

#[test]
fn a_margin_no_grid_can_give_is_an_error_that_names_the_fix() {
    let robot = gaitmix_robots::tern::robot().expect("Tern");
    let mut s = Settings::for_robot(&robot);
    s.step_time_count = 0;
    // Tern's sole is 52 mm wide: no ZMP can stay 30 mm inside it, however short the steps.
    s.zmp_margin = 0.030;
    match build_fitted(&robot.model, &s, 2, false, &|_, _, _, _| {}) {
        Err(FitError::NotTheGrid { reason, fix, .. }) => {
            assert!(reason.contains("30.0 mm required"), "{reason}");
            assert!(fix.contains("zmp_margin_mm"), "{fix}");
        }
        other => panic!("expected NotTheGrid, got {other:?}"),
    }
}

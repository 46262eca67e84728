//! How well the closed loop on the simulated H6 tracks the reference ZMP, on three walks: the
//! forward walk, the whole footprint range (160 mm strides, 140 mm side steps, 10 and 20 degree
//! turns forward and backward) and the demo timeline. The ZMP figures are unfiltered: each foot's
//! exact centre of pressure placed on its planned sole, against the reference.
//!
//! The bounds are the figures measured when the controller got its load-cell input (2026-12-16:
//! mean 12.3 / 14.9 / 14.9 mm, 95th percentile 30.0 / 37.3 / 35.6 mm), plus 15 % for the
//! simulation's sensitivity to its last bits across machines; a change that does worse fails.
//! And the noise of the load cells reaches the balancer's input; and a timeline of turns of any
//! angle and changing strides walks without a fall.

use gaitmix_mixer::Cadence;
use gaitmix_mixer::scenario::Scenario;
use gaitmix_robots::h6::LIBRARY as H6_LIBRARY;
use gaitmix_sim::closed_loop::{LoopConfig, run};
use gaitmix_sim::report::Report;
use gaitmix_sim::sensors::SensorNoise;

fn walk(file: &str, cfg: impl FnOnce(&mut LoopConfig)) -> Report {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let path = format!("{}/../../examples/{file}", env!("CARGO_MANIFEST_DIR"));
    let sc = Scenario::read(std::path::Path::new(&path)).expect("scenario");
    let mut c = LoopConfig {
        first: sc.first,
        paces: gaitmix_robots::h6::PACES
            .iter()
            .map(|p| std::borrow::Cow::Borrowed(*p))
            .collect(),
        cadence: sc.cadence,
        ..LoopConfig::for_robot(&robot)
    };
    cfg(&mut c);
    run(&robot, H6_LIBRARY, sc.script(), &c, None, &mut |_| {}).expect("runs")
}

/// The walk held: no fall, not cut, nothing refused, footprints within 10 mm and 2 degrees of
/// the command, the ZMP's mean and 95th percentile within the bounds, no IK failure.
pub(super) fn check(name: &str, r: &Report, mean_mm: f64, p95_mm: f64) {
    println!(
        "{name}: {} steps, fell {}, footprint {:.2} mm / {:.3} deg, ZMP mean {:.1} mm, p95 {:.1} mm, inside {:.4}",
        r.steps,
        r.fell,
        r.max_footprint_error() * 1e3,
        r.max_footprint_yaw_error().to_degrees(),
        r.zmp_error_avg * 1e3,
        r.zmp_error_p95 * 1e3,
        r.zmp_inside
    );
    assert!(!r.fell, "{name}: fell at {:?}", r.fell_at);
    assert!(!r.cut, "{name}: cut at its time limit");
    assert!(r.rejected.is_empty(), "{name}: {:?}", r.rejected);
    // Footprints within 10 mm and 2 degrees of the command, relative to the stance sole.
    assert!(r.max_footprint_error() <= 0.010, "{name}: footprint");
    assert!(
        r.max_footprint_yaw_error() <= 2f64.to_radians(),
        "{name}: yaw"
    );
    assert!(
        r.zmp_error_avg * 1e3 <= mean_mm,
        "{name}: ZMP mean {:.2} mm > {mean_mm} mm",
        r.zmp_error_avg * 1e3
    );
    assert!(
        r.zmp_error_p95 * 1e3 <= p95_mm,
        "{name}: ZMP p95 {:.2} mm > {p95_mm} mm",
        r.zmp_error_p95 * 1e3
    );
    assert_eq!(r.ik_failures, 0, "{name}: {:?}", r.first_ik_failure);
}

#[test]
fn the_forward_walk_tracks_the_reference_zmp() {
    let r = walk("forward.toml", |_| {});
    check("forward", &r, 12.3 * 1.15, 30.0 * 1.15);
}

#[test]
fn the_whole_footprint_range_tracks_the_reference_zmp() {
    let r = walk("full_range.toml", |_| {});
    assert!(r.steps >= 33, "{:?}", r.kinds);
    check("full range", &r, 14.9 * 1.15, 37.3 * 1.15);
}

#[test]
fn the_demo_timeline_tracks_the_reference_zmp() {
    let r = walk("demo.toml", |_| {});
    check("demo", &r, 14.9 * 1.15, 35.6 * 1.15);
}

/// Turning by any angle (beyond Section 6.2): a timeline that changes the turn (6° to 19°, both ways,
/// forward and backward) and the stride every three steps, at the fixed step time of `[walk]`,
/// walks without a fall, its footprints within the bounds of `check`, its ZMP no worse than the
/// walk of the library's angles (`full_range.toml`'s bounds; measured 2026-12-16: 15.7 / 33.1
/// mm). Returns the report for the paced walk's comparison.
fn turns_at_the_fixed_pace() -> Report {
    let r = walk("turns_and_pace.toml", |c| c.cadence = Cadence::Fixed);
    let mut angles: Vec<i64> = r
        .commanded
        .iter()
        .map(|f| (f.turn.to_degrees() * 1e3).round() as i64)
        .filter(|&a| a != 0 && a % 10_000 != 0)
        .collect();
    angles.sort_unstable();
    angles.dedup();
    println!("turns between the library's angles, mdeg: {angles:?}");
    assert!(angles.len() >= 6, "{angles:?}");
    assert!(r.steps >= 30, "{:?}", r.kinds);
    check("turns and pace", &r, 14.9 * 1.15, 37.3 * 1.15);
    r
}

#[test]
fn a_timeline_of_changing_angle_and_stride_walks_without_a_fall() {
    turns_at_the_fixed_pace();
}

/// A step time per step (beyond the paper): the same timeline with `cadence = "natural"` (as the file
/// says), the step time falling with the stride over H6's pace families (0.6 to 1.4 s), walks
/// without a fall, its footprints within the bounds of `check`, with steps of at least five
/// durations, some between the families; quicker steps are harder to track, so its ZMP is held
/// to the fixed-pace walk's plus the 15 % of the simulation's sensitivity (measured 2026-12-16:
/// 17.4 / 37.5 mm against 15.7 / 33.1 mm).
#[test]
fn a_timeline_of_changing_angle_and_pace_walks_without_a_fall() {
    let fixed = turns_at_the_fixed_pace();
    let r = walk("turns_and_pace.toml", |c| {
        assert_eq!(c.cadence, Cadence::Natural)
    });
    let mut durations: Vec<usize> = r.step_samples.clone();
    durations.sort_unstable();
    durations.dedup();
    println!("step samples: {durations:?}");
    assert!(durations.len() >= 5, "{durations:?}");
    assert!(
        durations.iter().any(|&n| n > 801 && n < 1001),
        "no step between the families: {durations:?}"
    );
    check(
        "turns and pace, natural cadence",
        &r,
        fixed.zmp_error_avg * 1e3 * 1.15,
        fixed.zmp_error_p95 * 1e3 * 1.15,
    );
}

#[test]
fn the_balancer_sees_the_load_cells_noise() {
    // Without noise the load cells' split of the contact forces keeps the centre of pressure (to
    // a micrometre: the truth's wrench is taken in the sole frame, which tilts by a fraction of
    // a milliradian).
    let clean = walk("forward.toml", |_| {});
    assert!(
        clean.sensed_error_rms < 1e-6,
        "noise-free cells off the truth by {} m",
        clean.sensed_error_rms
    );
    // With 2 N of noise on each cell: in single support on one foot (F = m g = 539.5 N) the
    // centre of pressure moves by sum(n_i (s_i - c)) / F, RMS sigma sqrt(sum |s_i - c|^2) / F;
    // H6's 12 cells about the sole centre give sqrt(sum |s_i - c|^2) = 0.304 m, so 1.13 mm.
    // Double support (24 cells) and the loaded-foot threshold at touchdown add to it.
    let sigma = 2.0;
    let noisy = walk("forward.toml", |c| {
        c.sim.noise = Some(SensorNoise {
            seed: 3,
            force_std: sigma,
        })
    });
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let leg = robot.model.leg(gaitmix_core::model::Side::Left);
    let spread: f64 = leg.sensors[..leg.n_sensors]
        .iter()
        .map(|p| {
            let s = leg.sole.inverse() * nalgebra::Point3::from(*p);
            s.x * s.x + s.y * s.y
        })
        .sum::<f64>()
        .sqrt();
    assert!((spread - 0.304).abs() < 0.001, "spread {spread}");
    let single_support = sigma * spread / (robot.model.total_mass() * gaitmix_core::GRAVITY);
    println!(
        "sensed - true centre of pressure: {:.2} mm RMS (single-support prediction {:.2} mm)",
        noisy.sensed_error_rms * 1e3,
        single_support * 1e3
    );
    assert!(noisy.sensed_error_rms >= single_support);
    assert!(noisy.sensed_error_rms <= 3.0 * single_support);
    // The walk with noisy sensors is still a good walk.
    check(
        "forward, noisy load cells",
        &noisy,
        12.3 * 1.15,
        30.0 * 1.15,
    );
}

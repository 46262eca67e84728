//! The run table `sim`, `demo`, teleop and the robot node print, and the lines under it.

use gaitmix::core::load::LoadedRobot;
use gaitmix::mixer::scenario::Scenario;
use gaitmix::sim::report::Report;

/// What the columns of the run table mean (printed under it, and in docs/simulation.md).
pub const TABLE_LEGEND: &str = "\
steps:           steps played; fell: when the robot fell, s of simulated time (torso below 80 % of its height or tilted over 15 deg), or no
fp mm / fp deg:  largest footprint error: the landed swing sole relative to the landed stance sole, against the commanded footprint
drift mm/deg:    largest distance (and yaw) of a landing from where it was planned in the world: the slip of all steps so far
ZMP mean/p95 mm: closed loop: |measured centre of pressure - reference ZMP| over the ticks in contact, mean and 95th percentile,
                 each foot's exact centre of pressure on its planned sole (not `verify`'s whole-body error of the mixed pattern itself, 0.26 mm)
in 10mm %:       share of the ticks in contact whose centre of pressure lies 10 mm or more inside the support polygon
min h mm:        lowest torso height; tilt deg: largest torso tilt
RTF:             real-time factor: simulated seconds per wall-clock second (logging included)";

pub(crate) fn print_table(rows: &[(&str, &Report)]) -> anyhow::Result<()> {
    outln!(
        "{:<26} {:>5} {:>5} {:>6} {:>6} {:>12} {:>11} {:>10} {:>9} {:>8} {:>8} {:>6}",
        "run",
        "steps",
        "fell",
        "fp mm",
        "fp deg",
        "drift mm/deg",
        "ZMP mean mm",
        "ZMP p95 mm",
        "in 10mm %",
        "min h mm",
        "tilt deg",
        "RTF"
    )?;
    for (name, r) in rows {
        let fell = match r.fell_at {
            Some(t) if r.fell => format!("{t:.1}s"),
            _ => "no".to_string(),
        };
        outln!(
            "{:<26} {:>5} {:>5} {:>6.1} {:>6.2} {:>12} {:>11.1} {:>10.1} {:>9.2} {:>8.0} {:>8.2} {:>6.1}",
            name,
            r.steps,
            fell,
            r.max_footprint_error() * 1e3,
            r.max_footprint_yaw_error().to_degrees(),
            format!(
                "{:.1}/{:.2}",
                r.max_world_drift() * 1e3,
                r.max_world_yaw_drift().to_degrees()
            ),
            r.zmp_error_avg * 1e3,
            r.zmp_error_p95 * 1e3,
            r.zmp_inside * 100.0,
            r.min_torso_height * 1e3,
            r.max_tilt.to_degrees(),
            r.real_time_factor()
        )?;
    }
    outln!("{TABLE_LEGEND}")?;
    Ok(())
}

/// Each run's servo steps at the actuator limits (the URDF efforts times `[servo]
/// torque_scale`, the URDF velocity limits), with the three joints that spent the most there.
pub(crate) fn print_saturation(
    robot: &LoadedRobot,
    rows: &[(&str, &Report)],
) -> anyhow::Result<()> {
    for (name, r) in rows {
        let s = &r.saturation;
        outln!(
            "servo limits, {name}: joint-steps at the torque limit {}, at the velocity limit {} (of {} steps); worst: {}",
            s.torque_total(),
            s.velocity_total(),
            s.ticks,
            s.summary(&robot.joint_names, 3)
        )?;
    }
    Ok(())
}

/// The footprints the generator refused: by scenario index (footprints) or time (joystick).
pub(crate) fn print_rejected(r: &Report, sc: &Scenario, dt: f64) -> anyhow::Result<()> {
    for x in &r.rejected {
        if sc.is_timeline() {
            outln!("rejected footprint at t = {:.3} s {x}", x.at as f64 * dt)?;
        } else {
            outln!("rejected footprint {} {x}", x.at + 1)?;
        }
    }
    Ok(())
}

//! The foot compliance (gaitmix_core::compliance): off, it passes the planned soles through
//! exactly; each mechanism moves the sole the way its law says, by the amount it says.

use gaitmix_core::compliance::{ComplianceParams, FootCompliance, planned_cop};
use gaitmix_core::model::Side;
use gaitmix_core::pose::{BodyReference, LevelPose};
use gaitmix_core::sole::FootPressure;

const DT: f64 = 0.001;

/// Double support: the left sole at (0, 0.088), the right at (0.1, -0.088), the reference ZMP
/// at `zmp`.
fn reference(zmp: [f64; 2]) -> BodyReference {
    BodyReference {
        torso: LevelPose::new(0.05, 0.0, 0.49, 0.0),
        left: LevelPose::new(0.0, 0.088, 0.0, 0.0),
        right: LevelPose::new(0.1, -0.088, 0.0, 0.0),
        zmp,
        single_support: false,
    }
}

fn pressure(cop: [f64; 2], normal: f64) -> Option<FootPressure> {
    Some(FootPressure { cop, normal })
}

#[test]
fn off_the_soles_are_the_planned_soles() {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let r = reference([0.05, 0.0]);
    let feet = [
        pressure([0.03, 0.02], 300.0),
        pressure([-0.05, 0.01], 240.0),
    ];
    for enabled in [true, false] {
        let mut c = FootCompliance::default();
        for _ in 0..1000 {
            c.update(
                &robot.model,
                &ComplianceParams::default(),
                enabled,
                &r,
                &feet,
                DT,
            );
        }
        let soles = c.soles(&r);
        assert_eq!(soles[0], r.left.iso());
        assert_eq!(soles[1], r.right.iso());
    }
}

#[test]
fn the_planned_share_is_the_reference_zmp_clamped_into_the_shrunk_sole() {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    // Inside the left sole: the reference itself, in the sole frame.
    let p = planned_cop(&robot.model, Side::Left, &reference([0.03, 0.1]), 0.02);
    assert!(
        (p[0] - 0.03).abs() < 1e-15 && (p[1] - 0.012).abs() < 1e-15,
        "{p:?}"
    );
    // Between the feet: the nearest point 20 mm inside the sole's edge (H6: 110 mm ahead, 70 mm
    // inwards), for each sole.
    let r = reference([0.05, 0.0]);
    let l = planned_cop(&robot.model, Side::Left, &r, 0.02);
    assert!(
        (l[0] - 0.05).abs() < 1e-15 && (l[1] + 0.05).abs() < 1e-15,
        "{l:?}"
    );
    let rr = planned_cop(&robot.model, Side::Right, &r, 0.02);
    assert!(
        (rr[0] + 0.05).abs() < 1e-15 && (rr[1] - 0.05).abs() < 1e-15,
        "{rr:?}"
    );
    // A margin wider than the sole: its centre line.
    let c = planned_cop(&robot.model, Side::Left, &r, 0.5);
    assert_eq!(c, [0.0, 0.0]);
}

#[test]
fn the_ankle_tilts_the_sole_against_its_centre_of_pressure_error() {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let p = ComplianceParams {
        ankle_gain: 1e-3,
        ..ComplianceParams::default()
    };
    // Single support on the left sole, the reference ZMP at its centre; the measured centre of
    // pressure 10 mm ahead and 5 mm to the left of it, under 500 N.
    let mut r = reference([0.0, 0.088]);
    r.right.z = 0.02;
    r.single_support = true;
    let feet = [pressure([0.01, 0.005], 500.0), None];
    let mut c = FootCompliance::default();
    c.update(&robot.model, &p, true, &r, &feet, DT);
    // One period from zero: θ = dt g (M − M_planned): roll from F c_y, pitch from −F c_x.
    let [roll, pitch] = c.tilt[0];
    assert!(
        (roll - DT * 1e-3 * 500.0 * 0.005).abs() < 1e-15,
        "roll {roll}"
    );
    assert!(
        (pitch + DT * 1e-3 * 500.0 * 0.01).abs() < 1e-15,
        "pitch {pitch}"
    );
    // Toe up (negative pitch) and the left edge up (positive roll): the sole's x axis points
    // up, its y axis up.
    let sole = c.soles(&r)[0];
    let x = sole.rotation * nalgebra::Vector3::x();
    let y = sole.rotation * nalgebra::Vector3::y();
    assert!(x.z > 0.0 && y.z > 0.0, "{x:?} {y:?}");
    // The sole centre stays where it was planned.
    assert!((sole.translation.vector - r.left.iso().translation.vector).norm() < 1e-15);
    // Held error: the tilt settles at g M τ_a within its limit; the unloaded foot stays flat.
    for _ in 0..5000 {
        c.update(&robot.model, &p, true, &r, &feet, DT);
    }
    let settled = 1e-3 * 500.0 * 0.01 * p.ankle_leak;
    assert!((c.tilt[0][1] + settled).abs() < 1e-6, "{:?}", c.tilt);
    assert_eq!(c.tilt[1], [0.0, 0.0]);
    // Unloaded, it leaks back: e^-1 after τ_a.
    let before = c.tilt[0][1];
    for _ in 0..(p.ankle_leak / DT).round() as usize {
        c.update(&robot.model, &p, true, &r, &[None, None], DT);
    }
    let ratio = c.tilt[0][1] / before;
    assert!((ratio - (-1f64).exp()).abs() < 0.01, "{ratio}");
    // A tilt beyond the limit is clamped.
    let big = [pressure([0.1, 0.0], 20_000.0), None];
    for _ in 0..10_000 {
        c.update(&robot.model, &p, true, &r, &big, DT);
    }
    assert!((c.tilt[0][1] + p.ankle_max).abs() < 1e-15, "{:?}", c.tilt);
}

#[test]
fn an_early_touchdown_holds_the_swing_sole_where_it_touched() {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let p = ComplianceParams {
        landing_hold: true,
        ..ComplianceParams::default()
    };
    let mut c = FootCompliance::default();
    let mut r = reference([0.0, 0.088]);
    // The right sole descends from 5 mm to the ground in 50 ms, then stays there.
    let z = |k: usize| (0.005 * (1.0 - k as f64 / 50.0)).max(0.0);
    let mut touched_at = None;
    for k in 0..400 {
        r.right.z = z(k);
        // Loaded from 1 mm above its reference's touchdown on (the floor is 1 mm higher).
        let loaded = r.right.z <= 0.001;
        let right = if loaded {
            pressure([0.0, 0.0], 40.0)
        } else {
            None
        };
        let feet = [pressure([0.0, 0.0], 500.0), right];
        c.update(&robot.model, &p, true, &r, &feet, DT);
        let commanded = c.soles(&r)[1].translation.vector.z;
        if loaded && touched_at.is_none() {
            touched_at = Some(k);
        }
        match touched_at {
            // Before the contact: the reference.
            None => assert_eq!(commanded, r.right.z),
            // While the reference descends: held at the first loaded height.
            Some(t) if r.right.z > 0.0 => {
                assert!((commanded - z(t)).abs() < 1e-15, "{k}: {commanded}")
            }
            _ => {}
        }
    }
    // After the reference's touchdown (tick 50) the hold returns with τ_r = 50 ms: after 350
    // ms, e^-7 of the held 1 mm is left.
    let left = c.lift[1];
    assert!(left > 0.0 && left < 0.001 * (-6.5f64).exp(), "{left}");
    // A foot loaded while its reference rises (a late lift-off) is not held.
    let mut c = FootCompliance::default();
    for k in 0..50 {
        r.right.z = 0.0001 * k as f64;
        let feet = [pressure([0.0, 0.0], 500.0), pressure([0.0, 0.0], 40.0)];
        c.update(&robot.model, &p, true, &r, &feet, DT);
        assert_eq!(c.lift[1], 0.0);
    }
}

#[test]
fn the_foot_that_carries_more_than_its_share_is_lifted() {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let p = ComplianceParams {
        force_gain: 1e-5,
        ..ComplianceParams::default()
    };
    // Both feet loaded at their sole centres, the reference ZMP a quarter of the way from the
    // left sole to the right: the left's share is 3/4.
    let r = reference([0.025, 0.044]);
    let share_left = 0.75;
    for (left, lifted) in [(500.0, true), (300.0, false)] {
        let total = 540.0;
        let feet = [
            pressure([0.0, 0.0], left),
            pressure([0.0, 0.0], total - left),
        ];
        let mut c = FootCompliance::default();
        c.update(&robot.model, &p, true, &r, &feet, DT);
        let error = (2.0 * left - total) - (2.0 * share_left - 1.0) * total;
        let expected = DT * 1e-5 * error;
        assert!(
            (c.height_difference - expected).abs() < 1e-15,
            "{} vs {expected}",
            c.height_difference
        );
        assert_eq!(c.height_difference > 0.0, lifted);
        let soles = c.soles(&r);
        let dz = soles[0].translation.vector.z - soles[1].translation.vector.z;
        assert!((dz - c.height_difference).abs() < 1e-15);
        // Held (the forces do not answer here), it settles at K_f e τ_f.
        for _ in 0..10_000 {
            c.update(&robot.model, &p, true, &r, &feet, DT);
        }
        let settled = 1e-5 * error * p.force_leak;
        assert!(
            (c.height_difference - settled).abs() < 1e-3 * settled.abs(),
            "{} vs {settled}",
            c.height_difference
        );
    }
    // One foot loaded: it only leaks.
    let mut c = FootCompliance::default();
    c.update(
        &robot.model,
        &p,
        true,
        &r,
        &[pressure([0.0, 0.0], 540.0), None],
        DT,
    );
    assert_eq!(c.height_difference, 0.0);
}

#[test]
fn the_compliance_keys_load_in_si_units_and_default_to_off() {
    use gaitmix_core::load::load_robot_from_str;
    use gaitmix_robots::h6::{ROBOT_TOML, URDF};
    let h6 = load_robot_from_str(ROBOT_TOML, URDF).expect("H6");
    let b = h6.balancer.expect("[balancer]");
    assert_eq!(b.compliance, ComplianceParams::default());
    let text = ROBOT_TOML.replacen(
        "leak_s = 0.5",
        "leak_s = 0.5\nankle_gain = 2e-4\nankle_leak_ms = 80\nankle_max_deg = 3\n\
         ankle_margin_mm = 15\nlanding_hold = true\nlanding_release_ms = 40\n\
         force_gain = 3e-6\nforce_leak_ms = 150\nforce_max_mm = 4",
        1,
    );
    let c = load_robot_from_str(&text, URDF)
        .expect("loads")
        .balancer
        .expect("[balancer]")
        .compliance;
    assert_eq!(c.ankle_gain, 2e-4);
    assert!((c.ankle_leak - 0.08).abs() < 1e-15);
    assert!((c.ankle_max - 3f64.to_radians()).abs() < 1e-15);
    assert!((c.ankle_margin - 0.015).abs() < 1e-15);
    assert!(c.landing_hold);
    assert!((c.landing_release - 0.04).abs() < 1e-15);
    assert_eq!(c.force_gain, 3e-6);
    assert!((c.force_leak - 0.15).abs() < 1e-15);
    assert!((c.force_max - 0.004).abs() < 1e-15);
}

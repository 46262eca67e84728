//! Reshaped patterns at the ends of H6's pace range (`patterns/src/build.rs`, *Reshaping*):
//! where the paper's design (Section 4.1: ZMP at the stance centre in single support, two
//! bumps in the double supports) misses a bound at 0.6 or 1.4 s, the built pattern meets it,
//! the ZMP moving on the stance sole the way the cart-table says it must.

use gaitmix_core::model::RobotModel;
use gaitmix_patterns::build::{
    Built, Constants, Models, Settings, build_pattern, derive_constants, solve_design,
};
use gaitmix_patterns::design::{self, Spec};
use gaitmix_patterns::fit::{MAX_AVG_ERROR, MAX_ERROR};

/// H6's pattern `name` of its pace family at `ms`, with the model, constants and settings the
/// library is built with.
fn paced_spec(ms: f64, name: &str) -> (RobotModel, Constants, Settings, Spec) {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let model = robot.model.clone();
    let settings = Settings::for_robot(&robot);
    let k = derive_constants(&model, &settings.grid).expect("constants");
    let specs = Models::of(&model)
        .expect("models")
        .catalogue(&settings.grid);
    let (t, f) = settings
        .other_paces(&model)
        .into_iter()
        .find(|(t, _)| (t * 1e3 - ms).abs() < 1e-6)
        .expect("a pace family of H6");
    let spec = gaitmix_patterns::catalogue::paced(&specs, f, t * 1e3)
        .into_iter()
        .find(|s| s.name == format!("{ms:.0}ms.{name}"))
        .expect("the pattern");
    (model, k, settings, spec)
}

/// The paper's design of `spec`, built as it is.
fn paper(model: &RobotModel, k: &Constants, s: &Settings, spec: &Spec) -> Option<Built> {
    let p = &model.params;
    let d = design::design(spec, p.sample_period, p.torso_height, p.swing_height);
    solve_design(model, k, spec, s, &d).ok()
}

/// The bounds every pattern of a library keeps (`gaitmix_patterns::fit::quality`).
fn assert_within_bounds(b: &Built, s: &Settings) {
    let e = &b.eval;
    assert!(
        e.min_zmp_margin >= s.zmp_margin,
        "{}: ZMP {:.2} mm inside",
        b.spec.name,
        e.min_zmp_margin * 1e3
    );
    assert!(
        e.min_joint_margin >= s.joint_margin,
        "{}: joint margin {:.3} deg",
        b.spec.name,
        e.min_joint_margin.to_degrees()
    );
    assert!(
        e.avg <= MAX_AVG_ERROR && e.max <= MAX_ERROR,
        "{}: ZMP error {:.4} / {:.4} mm",
        b.spec.name,
        e.avg * 1e3,
        e.max * 1e3
    );
}

/// 0.6 s, a forward step from 180 mm behind to beside the stance foot: the same stride between
/// the same boundary velocities (Eq. (5)) in 60 % of the time. The paper's bumps, 60 ms long,
/// put the ZMP outside the soles; reshaped, the ZMP rolls along the stance sole from behind its
/// centre (pushing the torso on) to ahead of it (braking it to the end state of rest forwards).
#[test]
fn a_quick_step_rolls_its_zmp_heel_to_toe_inside_the_soles() {
    let (model, k, s, spec) = paced_spec(600.0, "normal.x(-180,+0)");
    let p = paper(&model, &k, &s, &spec).expect("the paper's design builds");
    assert!(
        p.eval.min_zmp_margin < 0.0,
        "the paper's design keeps {:.1} mm",
        p.eval.min_zmp_margin * 1e3
    );
    let b = build_pattern(&model, &k, &spec, &s).expect("builds");
    assert_within_bounds(&b, &s);
    let dt = model.params.sample_period;
    let lift = (spec.timing.ds0 / dt).round() as usize + 1;
    let land = ((spec.timing.ds0 + spec.timing.ss) / dt).round() as usize - 1;
    let zmp_x = &b.motion.zmp[0];
    println!(
        "600 ms normal.x(-180,+0): paper {:.1} mm, reshaped {:.1} mm inside; single-support ZMP x {:.1} -> {:.1} mm",
        p.eval.min_zmp_margin * 1e3,
        b.eval.min_zmp_margin * 1e3,
        zmp_x[lift] * 1e3,
        zmp_x[land] * 1e3
    );
    assert!(zmp_x[lift] < 0.0 && zmp_x[land] > 0.0);
    // At the nominal 1.0 s the same step is the paper's design, as it was.
    let nominal = Models::of(&model)
        .expect("models")
        .catalogue(&s.grid)
        .into_iter()
        .find(|n| n.name == "normal.x(-180,+0)")
        .expect("the pattern");
    assert_eq!(
        build_pattern(&model, &k, &nominal, &s).ok(),
        paper(&model, &k, &s, &nominal)
    );
}

/// 1.4 s, stepping in place with both feet 140 mm out: the torso comes in with Eq. (6)'s
/// lateral velocity and coasts over the stance foot for 1.12 s, so the paper's design asks the
/// swing hip for more roll than its limit leaves; reshaped, the single-support ZMP sits inward
/// on the stance sole (towards the swing foot), which turns the torso back sooner.
#[test]
fn a_slow_wide_step_moves_its_zmp_inward_and_keeps_the_joint_margin() {
    let (model, k, s, spec) = paced_spec(1400.0, "normal.y(+140,+140)");
    let p = paper(&model, &k, &s, &spec);
    assert!(
        p.as_ref()
            .is_none_or(|p| p.eval.min_joint_margin < s.joint_margin),
        "the paper's design keeps {:?} deg",
        p.map(|p| p.eval.min_joint_margin.to_degrees())
    );
    let b = build_pattern(&model, &k, &spec, &s).expect("builds");
    assert_within_bounds(&b, &s);
    let mid = b.motion.len() / 2;
    let shift = b.motion.zmp[1][mid];
    println!(
        "1400 ms normal.y(+140,+140): single-support ZMP {:.2} mm inward, joint margin {:.3} deg",
        shift * 1e3,
        b.eval.min_joint_margin.to_degrees()
    );
    // Inward (+y for the right stance sole) and on the sole with the ZMP margin.
    assert!(shift > 0.0 && shift <= model.params.sole.inner - s.zmp_margin);
}

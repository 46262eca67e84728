//! What the pattern builder shares between evaluations and builds gives what a fresh one gives,
//! bit for bit: one `wholebody::Evaluator` evaluating motion after motion (its soles, support
//! polygons and torso orientations kept by their bits), its ZMP-only passes (`track_motion`)
//! with the figures of the last (`figures_of`), and a spec that builds the same pattern as an
//! earlier one taking that build (`build::build_specs`).

use gaitmix_core::model::RobotModel;
use gaitmix_patterns::build::{Models, Settings, build_pattern, build_specs, derive_constants};
use gaitmix_patterns::wholebody::{Evaluator, Motion, evaluate};

/// Every bit of a value (`{:?}` of an `f64` is the shortest text that reads back to its bits,
/// and tells −0 from +0).
fn bits<T: std::fmt::Debug>(v: &T) -> String {
    format!("{v:?}")
}

fn h6() -> (RobotModel, Settings) {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let settings = Settings::for_robot(&robot);
    (robot.model, settings)
}

/// One evaluator over motions that change their torso, their ZMP, their soles and their length
/// (and a motion whose legs cannot reach) gives, motion after motion, what a fresh evaluator
/// gives; a ZMP-only pass with the figures of the last gives the full evaluation.
#[test]
fn one_evaluator_for_many_motions_gives_what_a_fresh_one_gives() {
    let (model, settings) = h6();
    let k = derive_constants(&model, &settings.grid).expect("constants");
    let specs = Models::of(&model)
        .expect("models")
        .catalogue(&settings.grid);
    let spec = specs
        .iter()
        .find(|s| s.name == "normal.x(+180,+0)")
        .expect("the pattern");
    let built = build_pattern(&model, &k, spec, &settings).expect("builds");
    let base = built.motion;
    let n = base.len();
    let wave = |m: &Motion, f: &dyn Fn(usize) -> f64, c: usize| {
        let mut m = m.clone();
        let ch = match c {
            0 | 1 => &mut m.torso[c],
            4 | 5 => &mut m.swing[c - 4],
            _ => &mut m.zmp[c - 8],
        };
        for (i, v) in ch.iter_mut().enumerate() {
            *v += f(i);
        }
        m
    };
    let torso = wave(&base, &|i| 1e-3 * (i as f64 * 0.01).sin(), 0);
    let zmp = wave(&torso, &|i| 2e-3 * (i as f64 * 0.02).cos(), 9);
    let soles = wave(&zmp, &|i| 5e-3 * (i as f64 / n as f64), 4);
    let mut short = soles.clone();
    for c in short
        .torso
        .iter_mut()
        .chain(&mut short.swing)
        .chain(&mut short.zmp)
    {
        c.truncate(n * 2 / 3);
    }
    let reach = wave(&base, &|i| if i == n / 2 { 0.5 } else { 0.0 }, 1);
    let motions = [&base, &torso, &zmp, &soles, &short, &reach, &base, &soles];
    let mut ev = Evaluator::new(&model);
    let mut failed = 0;
    for (j, m) in motions.into_iter().enumerate() {
        for (acc, rest) in [
            ([[0.0; 2]; 2], [false, false]),
            ([[0.3, -0.2], [0.1, 0.4]], [false, true]),
            ([[0.0; 2]; 2], [true, true]),
        ] {
            let fresh = Evaluator::new(&model).evaluate_motion(m, &acc, rest);
            assert_eq!(
                bits(&ev.evaluate_motion(m, &acc, rest)),
                bits(&fresh),
                "motion {j}"
            );
            failed += usize::from(fresh.is_err());
            let tracked = ev.track_motion(m, &acc, rest);
            assert_eq!(tracked.is_ok(), fresh.is_ok(), "motion {j}");
            if let (Ok(t), Ok(e)) = (tracked, &fresh) {
                assert_eq!(t.avg.to_bits(), e.avg.to_bits(), "motion {j}");
                assert_eq!(bits(&ev.motion_zmp()), bits(&e.zmp), "motion {j}");
                assert_eq!(bits(&ev.figures_of(&t)), bits(e), "motion {j}");
            }
        }
        // The same samples as body references, without the ghosts.
        let refs = m.references();
        let fresh = evaluate(&model, &refs, m.dt);
        assert_eq!(bits(&ev.evaluate(&refs, m.dt)), bits(&fresh), "motion {j}");
    }
    // The torso half a metre aside: no leg reaches.
    assert_eq!(failed, 3);
}

/// Stepping in place is in the forward and the sideward family alike: built together, the
/// sideward one takes the forward one's build under its own name, and that is its own build.
#[test]
fn a_spec_that_builds_the_same_pattern_takes_that_build() {
    let (model, settings) = h6();
    let k = derive_constants(&model, &settings.grid).expect("constants");
    let models = Models::of(&model).expect("models");
    let specs = models.catalogue(&settings.grid);
    let pick = |name: &str| {
        specs
            .iter()
            .find(|s| s.name == name)
            .cloned()
            .expect("the pattern")
    };
    let pair = [pick("normal.x(+0,+0)"), pick("normal.y(+0,+0)")];
    assert_ne!(pair[0].family, pair[1].family);
    let built = build_specs(&models, &k, &pair, &settings, 1, &|_, _, _| {});
    for (spec, b) in pair.iter().zip(&built) {
        let alone = build_pattern(&model, &k, spec, &settings);
        assert_eq!(bits(b), bits(&alone), "{}", spec.name);
        assert_eq!(b.as_ref().map(|b| &b.spec.name), Ok(&spec.name));
    }
}

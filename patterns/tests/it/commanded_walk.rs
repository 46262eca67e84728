//! Walking control by footprint specification over the whole step domain: the seeded random
//! walk of `examples/random_walk.toml` (`python3 scripts/random_walk.py`: 200 footprints drawn
//! from H6's limits, forward -160..160 mm with consecutive strides at most 160 mm apart, sideward
//! 0..140 mm, half of the steps turning by -20..20 deg, half side-stepping, in random order) is
//! played at 1 ms by the sequence manager. Every footprint must be taken (none refused) and
//! landed as commanded, the steps must connect (the bounds of the mixer's connection tests), and
//! the walk's whole-body ZMP (Eq. (2) through IK, at 1 ms) must follow its reference as the
//! paper's mixtures do: mean at most 0.6 mm (the paper's forward figure) and at most 3 mm
//! anywhere (the bound of every cell of `verify`). And the same with a step time per step,
//! 600..1400 ms (`examples/random_paced_walk.toml`), and on Tern over its own limits and step
//! times.

use gaitmix_core::model::Side;
use gaitmix_core::pose::{BodyReference, GroundPose};
use gaitmix_mixer::footprint::Footprint;
use gaitmix_mixer::scenario::{Commands, Scenario};
use gaitmix_mixer::step::{Step, StepKind};
use gaitmix_mixer::walker::Walker;
use gaitmix_patterns::wholebody::evaluate;
use gaitmix_robots::h6::LIBRARY as H6_LIBRARY;

/// How close a landing must be to its command: 0.5 mm, 0.1 deg.
const POS_TOL: f64 = 0.5e-3;
const YAW_TOL: f64 = 0.1 * std::f64::consts::PI / 180.0;

/// The walk's footprints and their step times (s; empty: the nominal one).
fn footprints(file: &str) -> (Side, Vec<Footprint>, Vec<Option<f64>>) {
    let path = format!("{}/../examples/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("the example");
    let s = Scenario::parse(&text).expect("a valid scenario");
    match s.commands {
        Commands::Footprints(f) => (s.first, f, s.step_times),
        Commands::Timeline(_) => panic!("{file} is a list of footprints"),
    }
}

/// The world pose where `fp` puts the swing sole of `step`.
fn commanded_landing(step: &Step, fp: &Footprint, w0: f64) -> GroundPose {
    let m = match step.swing {
        Side::Left => 1.0,
        Side::Right => -1.0,
    };
    step.stance
        .compose(fp.forward, m * (w0 + fp.sideward), fp.turn)
}

fn yaw_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * std::f64::consts::PI);
    d.min(2.0 * std::f64::consts::PI - d)
}

#[test]
fn a_random_walk_over_the_whole_domain_lands_every_footprint_as_commanded() {
    walk(
        h6(),
        H6_LIBRARY,
        gaitmix_robots::h6::PACES,
        "random_walk.toml",
    );
}

/// The same over H6's step times: each step at its own `step_ms`, 600..1400 ms, mixed from the
/// pace families (`examples/random_paced_walk.toml`, `scripts/random_walk.py --step-ms 600
/// 1400`), each step lasting its step time to the millisecond.
#[test]
fn a_random_walk_at_any_step_time_lands_every_footprint_as_commanded() {
    walk(
        h6(),
        H6_LIBRARY,
        gaitmix_robots::h6::PACES,
        "random_paced_walk.toml",
    );
}

/// Tern's walk of the same kind over its own limits and step times (forward -160..160 mm,
/// sideward 0..44 mm, 990..1520 ms inside its pace families' 981..1526 ms;
/// `examples/tern_random_paced_walk.toml`), on its library and pace families, both feet built.
#[test]
fn terns_random_walk_at_any_step_time_lands_every_footprint_as_commanded() {
    walk(
        gaitmix_robots::tern::robot().expect("Tern"),
        gaitmix_robots::tern::LIBRARY,
        gaitmix_robots::tern::PACES,
        "tern_random_paced_walk.toml",
    );
}

fn h6() -> gaitmix_core::load::LoadedRobot {
    gaitmix_robots::h6::robot().expect("H6")
}

fn walk(robot: gaitmix_core::load::LoadedRobot, lib: &[u8], paces: &[&[u8]], file: &str) {
    let (first, fps, times) = footprints(file);
    let mut w = Walker::from_paces(lib, paces, &robot.model, first).expect("walker");
    let turning = fps.iter().filter(|f| f.turn != 0.0).count();
    println!("{} footprints, {turning} turning", fps.len());
    assert_eq!((fps.len(), turning), (200, 100));
    let w0 = w.patterns().corners.w0;
    let dt = w.patterns().lib.sample_period;

    let mut samples: Vec<BodyReference> = Vec::new();
    let mut played: Vec<(usize, Step)> = Vec::new();
    let mut next = 0;
    let mut rest = 0;
    for _ in 0..2_000_000usize {
        let t = w.tick();
        if t.step_started {
            played.push((samples.len(), w.current().expect("a step plays")));
        }
        samples.push(t.sample);
        if t.request_next && w.queued() == 0 && next < fps.len() {
            let pace = times.get(next).copied().flatten();
            if let Err(e) = w.command_paced(&fps[next], pace) {
                panic!("footprint {next} {:?} refused: {e}", fps[next]);
            }
            next += 1;
        }
        if next == fps.len() && t.kind.is_none() {
            rest += 1;
            if rest > 200 {
                break;
            }
        }
    }
    assert_eq!(next, fps.len(), "the walk did not take every footprint");
    // Played: the commanded steps, then the automatic stopping steps.
    assert!(played.len() >= fps.len());
    let p = w.patterns();
    let (mut worst_pos, mut worst_yaw) = (0.0f64, 0.0f64);
    for (k, fp) in fps.iter().enumerate() {
        let (_, step) = &played[k];
        let expect = *fp;
        if let Some(t) = times.get(k).copied().flatten() {
            // A normal step of its step time (a start step keeps its group's share of it: H6
            // 1.2 / 1.0 s, Tern 1.3 / 1.09 s).
            let pr = &robot.model.params;
            let share = if k == 0 {
                pr.start_step / pr.normal_step
            } else {
                1.0
            };
            let d = step.duration(dt);
            assert!(
                (d - share * t).abs() <= dt + 1e-9,
                "step {k}: {d} s, commanded {t} s"
            );
        }
        // What the generator reports and where the swing sole really is at the step's end.
        let f = step.footprint;
        let d = (f.forward - expect.forward)
            .abs()
            .max((f.sideward - expect.sideward).abs());
        assert!(
            d <= POS_TOL && (f.turn - expect.turn).abs() <= YAW_TOL,
            "step {k} ({:?}): played {f:?}, commanded {expect:?}",
            step.kind
        );
        let want = commanded_landing(step, &expect, w0);
        let last = step.sample(p, step.samples - 1);
        let sole = match step.swing {
            Side::Left => last.left,
            Side::Right => last.right,
        };
        let pos = (sole.x - want.x).hypot(sole.y - want.y);
        let yaw = yaw_diff(sole.yaw, want.yaw);
        worst_pos = worst_pos.max(pos);
        worst_yaw = worst_yaw.max(yaw);
        assert!(
            pos <= POS_TOL && yaw <= YAW_TOL,
            "step {k} ({:?}) lands {:.3} mm, {:.4} deg off its command",
            step.kind,
            pos * 1e3,
            yaw.to_degrees()
        );
    }
    println!(
        "landings: worst {:.2e} mm, {:.2e} deg off the commands",
        worst_pos * 1e3,
        worst_yaw.to_degrees()
    );
    let kinds = |k: StepKind| played.iter().filter(|(_, s)| s.kind == k).count();
    let counts = StepKind::ALL.map(|k| format!("{k:?} {}", kinds(k)));
    println!("kinds: {}", counts.join(", "));

    // The steps connect: positions 1e-6 m, torso velocity 1e-4 m/s, the reference ZMP 1 mm
    // across each boundary (the bounds of the mixer's connection tests).
    let (mut jp, mut jv, mut jz) = (0.0f64, 0.0f64, 0.0f64);
    for pair in played.windows(2) {
        let ((_, a), (t, b)) = (&pair[0], &pair[1]);
        let (last, prev) = (a.sample(p, a.samples - 1), a.sample(p, a.samples - 2));
        let (first, second) = (b.sample(p, 0), b.sample(p, 1));
        let d = |u: &gaitmix_core::pose::LevelPose, v: &gaitmix_core::pose::LevelPose| {
            (u.x - v.x)
                .abs()
                .max((u.y - v.y).abs())
                .max((u.z - v.z).abs())
        };
        let pos = d(&last.torso, &first.torso)
            .max(d(&last.left, &first.left))
            .max(d(&last.right, &first.right));
        let vel = (((last.torso.x - prev.torso.x) - (second.torso.x - first.torso.x)) / dt)
            .abs()
            .max((((last.torso.y - prev.torso.y) - (second.torso.y - first.torso.y)) / dt).abs());
        let z = samples[*t - 1].zmp;
        let zmp = (z[0] - samples[*t].zmp[0]).hypot(z[1] - samples[*t].zmp[1]);
        assert!(
            pos <= 1e-6 && vel <= 1e-4 && zmp <= 1e-3,
            "boundary {:?} -> {:?} at tick {t}: position {pos:.2e} m, velocity {vel:.2e} m/s, ZMP {:.3} mm",
            a.kind,
            b.kind,
            zmp * 1e3
        );
        jp = jp.max(pos);
        jv = jv.max(vel);
        jz = jz.max(zmp);
    }
    println!(
        "boundaries: worst position {jp:.2e} m, velocity {jv:.2e} m/s, reference ZMP {:.4} mm",
        jz * 1e3
    );

    // The whole-body ZMP of the walk against its reference.
    let e = evaluate(&robot.model, &samples, dt).expect("the walk evaluates on the whole body");
    println!(
        "whole-body ZMP error over {} samples: mean {:.4} mm, max {:.4} mm; min ZMP margin {:.1} mm",
        samples.len(),
        e.avg * 1e3,
        e.max * 1e3,
        e.min_zmp_margin * 1e3
    );
    assert!(e.avg * 1e3 <= 0.6, "mean {:.4} mm", e.avg * 1e3);
    assert!(e.max * 1e3 <= 3.0, "max {:.4} mm", e.max * 1e3);
}

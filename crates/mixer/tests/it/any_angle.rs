//! Turning by any angle (beyond Section 6.2, `gaitmix_mixer::turn`): chains of turning steps whose angle
//! changes every step connect (torso, both soles: 1e-6 m; torso velocity 1e-4 m/s, the bounds
//! of `connection.rs`), their weights sum to one, a library angle mixes exactly the Section 6.2
//! segments, and a turn beyond the library's range is a typed refusal that changes nothing.

use gaitmix_core::model::Side;
use gaitmix_core::pose::{BodyReference, LevelPose as Pose};
use gaitmix_mixer::footprint::{Footprint, StepError};
use gaitmix_mixer::generator::{GenState, Generator, Mode};
use gaitmix_mixer::mix::Mix;
use gaitmix_mixer::step::{Step, StepKind};
use proptest::prelude::*;

use super::props::base_walker as walker;

fn max_axis(a: &Pose, b: &Pose) -> f64 {
    (a.x - b.x)
        .abs()
        .max((a.y - b.y).abs())
        .max((a.z - b.z).abs())
}

/// Position jump (torso, soles, m) and torso velocity jump (m/s) from the end of `a` to the
/// start of `b`, velocities as first differences on each side (as `connection.rs` takes them).
pub(crate) fn joint(g: &Generator, a: &Step, b: &Step) -> (f64, f64) {
    let p = &g.patterns;
    let dt = p.lib.sample_period;
    let n = a.samples - 1;
    let (last, prev): (BodyReference, BodyReference) = (a.sample(p, n), a.sample(p, n - 1));
    let (first, second) = (b.sample(p, 0), b.sample(p, 1));
    let pos = max_axis(&last.torso, &first.torso)
        .max(max_axis(&last.left, &first.left))
        .max(max_axis(&last.right, &first.right));
    let vel = (((last.torso.x - prev.torso.x) - (second.torso.x - first.torso.x)) / dt)
        .abs()
        .max((((last.torso.y - prev.torso.y) - (second.torso.y - first.torso.y)) / dt).abs());
    (pos, vel)
}

fn sum(m: &Mix) -> f64 {
    m.w[..m.n].iter().sum()
}

fn weights_sum_to_one(s: &Step) -> bool {
    let total = match s.base {
        Some(_) => sum(&s.x_mix) + sum(&s.y_mix) - 1.0,
        None => sum(&s.x_mix),
    };
    (total - 1.0).abs() < 1e-12
}

/// The steps of `fps` from rest (a start step first), then the stopping steps.
fn chain(first: Side, fps: &[Footprint]) -> Result<(Generator<'static>, Vec<Step>), StepError> {
    let mut g = walker(first).generator().clone();
    let mut steps = vec![g.next_step(&Footprint::from_mm_deg(0.0, 0.0, 0.0))?];
    for fp in fps {
        steps.push(g.next_step(fp)?);
    }
    let stop = g.stopping();
    steps.extend(stop.steps.iter().flatten().copied());
    Ok((g, steps))
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::with_cases(2000) })]

    /// A forward or backward turning walk whose angle is drawn anew every step (one direction),
    /// then the stopping steps: every boundary connects and every mixture sums to one.
    #[test]
    fn turning_walks_of_changing_angle_connect(
        right_first in any::<bool>(),
        left in any::<bool>(),
        backward in any::<bool>(),
        angles in prop::collection::vec(0.01f64..20.0, 1..6),
        end_mm in 0.0f64..160.0,
        side_mm in 0.0f64..140.0,
    ) {
        let first = if right_first { Side::Right } else { Side::Left };
        let sign = if left { 1.0 } else { -1.0 };
        let dir = if backward { -1.0 } else { 1.0 };
        let mut fps: Vec<Footprint> = angles
            .iter()
            .map(|a| Footprint::from_mm_deg(dir * 50.0, 0.0, sign * a))
            .collect();
        fps.push(Footprint::from_mm_deg(dir * end_mm, side_mm, 0.0));
        let (g, steps) = chain(first, &fps).map_err(|e| TestCaseError::fail(format!("{e}")))?;
        for s in &steps {
            prop_assert!(weights_sum_to_one(s), "{:?}: weights {:?}", s.kind, s.x_mix);
        }
        for (i, pair) in steps.windows(2).enumerate() {
            let (pos, vel) = joint(&g, &pair[0], &pair[1]);
            prop_assert!(pos <= 1e-6, "boundary {} {:?} -> {:?}: position {pos:.3e} m", i + 1, pair[0].kind, pair[1].kind);
            prop_assert!(vel <= 1e-4, "boundary {} {:?} -> {:?}: velocity {vel:.3e} m/s", i + 1, pair[0].kind, pair[1].kind);
        }
        // Each turning step lands on the turn commanded; within 1e-6 rad of a library angle the
        // generator takes the library angle itself (its segments unmixed).
        let lib = g.patterns.corners.angles.map(f64::to_degrees);
        for (s, a) in steps[1..].iter().zip(&angles) {
            let want = lib
                .into_iter()
                .find(|l| (l - a).abs().to_radians() < 1e-6)
                .unwrap_or(*a);
            prop_assert!((s.footprint.turn.abs().to_degrees() - want).abs() < 1e-9, "{:?} turn {} vs {a}", s.kind, s.footprint.turn.to_degrees());
        }
    }
}

/// Every angle from 1° to 20° at 1° as a start of turning, three regular steps and an end of
/// turning, on both feet and both ways: connected, and a library angle gives the Section 6.2
/// mixture (the regular step is one pattern, the start and end ones four corners at most).
#[test]
fn every_degree_connects_and_library_angles_are_section_6_2() {
    let mut worst = (0.0f64, 0.0f64);
    for first in [Side::Left, Side::Right] {
        for sign in [1.0, -1.0] {
            for deg in 1..=20 {
                let t = sign * deg as f64;
                // The turning walk's own footprints (Section 6.2): no displacement.
                let (g, steps) = own_chain(first, t, 4, Footprint::from_mm_deg(90.0, 40.0, 0.0));
                let kinds: Vec<StepKind> = steps.iter().map(|s| s.kind).collect();
                assert_eq!(
                    &kinds[..7],
                    [
                        StepKind::Start,
                        StepKind::StartTurn,
                        StepKind::RegularTurn,
                        StepKind::RegularTurn,
                        StepKind::RegularTurn,
                        StepKind::EndTurn,
                        StepKind::Stop
                    ]
                );
                for pair in steps.windows(2) {
                    let (p, v) = joint(&g, &pair[0], &pair[1]);
                    worst = (worst.0.max(p), worst.1.max(v));
                }
                if deg == 10 || deg == 20 {
                    assert_eq!(
                        steps[2].x_mix.n, 1,
                        "{deg} deg: regular turning is one pattern"
                    );
                    assert!(steps[2].correction.is_none() && steps[5].correction.is_none());
                    assert!(steps[1].x_mix.n <= 4 && steps[5].x_mix.n <= 4);
                } else {
                    // Between the library's angles every step after the first turning one
                    // starts off the inverse of a mixed landing and carries its correction.
                    assert!(steps[2..6].iter().all(|s| s.correction.is_some()));
                }
            }
        }
    }
    println!(
        "worst over 1..20 deg: position {:.3e} m, velocity {:.3e} m/s",
        worst.0, worst.1
    );
    assert!(worst.0 <= 1e-6 && worst.1 <= 1e-4, "{worst:?}");
}

/// The steps from rest (a start step in place first) of `n` turning steps at `deg` each on
/// the turning walk's own footprint, then `last` and the stopping steps.
fn own_chain(first: Side, deg: f64, n: usize, last: Footprint) -> (Generator<'static>, Vec<Step>) {
    let mut g = walker(first).generator().clone();
    let mut steps = vec![
        g.next_step(&Footprint::from_mm_deg(0.0, 0.0, 0.0))
            .expect("start"),
    ];
    for _ in 0..n {
        let fp = g
            .turning_walk_footprint(g.state(), deg.to_radians(), false)
            .expect("an angle of the range");
        steps.push(g.next_step(&fp).expect("the turning walk's own footprint"));
    }
    steps.push(g.next_step(&last).expect("end of turning"));
    let stop = g.stopping();
    steps.extend(stop.steps.iter().flatten().copied());
    (g, steps)
}

/// A turn commanded while turning the same way changes the angle on that step: no end of
/// turning, no straight step in between.
#[test]
fn a_new_angle_while_turning_needs_no_straight_step() {
    let fps = [
        Footprint::from_mm_deg(60.0, 0.0, 10.0),
        Footprint::from_mm_deg(60.0, 0.0, 20.0),
        Footprint::from_mm_deg(60.0, 0.0, 4.5),
    ];
    let (_, steps) = chain(Side::Left, &fps).expect("accepted");
    assert_eq!(steps[1].kind, StepKind::StartTurn);
    for (s, deg) in steps[2..4].iter().zip([20.0, 4.5]) {
        assert_eq!(s.kind, StepKind::RegularTurn);
        assert!((s.footprint.turn.to_degrees() - deg).abs() < 1e-9);
    }
}

/// A turn beyond ±20° or NaN is a typed refusal; the state and the stopping step are unchanged.
#[test]
fn turns_beyond_the_range_are_refused_and_change_nothing() {
    let mut w = walker(Side::Left);
    w.command(&Footprint::from_mm_deg(0.0, 0.0, 0.0))
        .expect("start");
    w.command(&Footprint::from_mm_deg(60.0, 0.0, 13.0))
        .expect("13 deg");
    let before: GenState = *w.state();
    let stop_before = w.generator().stopping();
    for t in [20.5, -25.0, 90.0] {
        match w.command(&Footprint::from_mm_deg(60.0, 0.0, t)) {
            Err(StepError::UnsupportedTurn {
                requested_deg,
                limit_deg,
            }) => {
                assert!((requested_deg - t).abs() < 1e-9);
                assert!((limit_deg - 20.0).abs() < 1e-9);
            }
            other => panic!("{t} deg: {other:?}"),
        }
    }
    let nan = Footprint {
        forward: 0.06,
        sideward: 0.0,
        turn: f64::NAN,
    };
    assert_eq!(w.command(&nan), Err(StepError::NotFinite));
    assert_eq!(*w.state(), before);
    assert_eq!(w.generator().stopping(), stop_before);
    assert!(matches!(before.mode, Mode::Turning { .. }));
    // Clamping brings the turn into the range instead.
    let (c, how) = w
        .generator()
        .clamp(&Footprint::from_mm_deg(60.0, 0.0, -35.0));
    assert!((c.turn.to_degrees() + 20.0).abs() < 1e-12 && how.turn_from.is_some());
}

/// The turning corners `Q(gᵢ, gⱼ)` made once when the library loads (`turn::quads`, both feet,
/// forward and backward, inner and outer foot): each starts on the regular footprint of
/// `gᵢ` and ends on that of `gⱼ` (the straight walk's `(∓s, w₀)` at angle 0, the regular
/// segment's own at a library angle), its weights summing to one (module docs of
/// `gaitmix_mixer::turn`).
#[test]
fn turning_corners_made_at_load_start_and_end_on_the_regular_footprints() {
    let w = walker(Side::Left);
    let p = &w.generator().patterns;
    let mut checked = 0;
    for swing in [Side::Left, Side::Right] {
        let c = p.corners_for(swing);
        let made = p.quads_for(swing).expect("the generator makes them");
        for (b, by_role) in made.iter().enumerate() {
            let s = if b == 1 {
                -c.turn_stride
            } else {
                c.turn_stride
            };
            for (o, quads) in by_role.iter().enumerate() {
                let regular = |k: usize| {
                    if k == 0 {
                        let start = gaitmix_core::pose::GroundPose {
                            x: -s,
                            y: c.w0,
                            yaw: 0.0,
                        };
                        (start, gaitmix_core::pose::GroundPose { x: s, ..start })
                    } else {
                        let info = p
                            .info(c.turn[k - 1][b][o].regular)
                            .expect("regular segment");
                        (info.start, info.end)
                    }
                };
                for (i, row) in quads.iter().enumerate() {
                    for (j, q) in row.iter().enumerate() {
                        let q = q.as_ref().expect("H6 makes every turning corner");
                        assert!(
                            (sum(q) - 1.0).abs() < 1e-12,
                            "Q({i}, {j}) weights {}",
                            sum(q)
                        );
                        let (a, e) = gaitmix_mixer::generator::ends(p, q);
                        let (want_a, want_e) = (regular(i).0, regular(j).1);
                        for (got, want, at) in [(a, want_a, "start"), (e, want_e, "end")] {
                            let d = (got.x - want.x)
                                .abs()
                                .max((got.y - want.y).abs())
                                .max((got.yaw - want.yaw).abs());
                            assert!(
                                d < 1e-9,
                                "{swing:?} b{b} o{o} Q({i}, {j}) {at}: {got:?} against {want:?}"
                            );
                        }
                        checked += 1;
                    }
                }
            }
        }
    }
    assert_eq!(checked, 2 * 2 * 2 * 9);
}

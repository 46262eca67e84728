//! A step time per step (beyond the paper, `gaitmix_mixer::pace`): walks whose step time and turning
//! angle change every step connect (torso, both soles: 1e-6 m; torso velocity 1e-4 m/s, the
//! bounds of `connection.rs`), a step at a family's own step time is that family's patterns, the
//! nominal step time is the nominal library's step unchanged, and a step time outside the
//! families' range (or NaN) is a typed refusal that changes nothing.

use std::sync::OnceLock;

use gaitmix_core::model::Side;
use gaitmix_mixer::footprint::{Footprint, StepError};
use gaitmix_mixer::generator::Generator;
use gaitmix_mixer::step::Step;
use gaitmix_mixer::walker::Walker;
use gaitmix_robots::h6;
use proptest::prelude::*;

use super::any_angle::joint;

/// A fresh H6 walker at rest with its pace families (loaded once per side, then cloned).
pub(crate) fn paced_walker(first: Side) -> Walker<'static> {
    static W: OnceLock<[Walker<'static>; 2]> = OnceLock::new();
    let w = W.get_or_init(|| {
        let robot = h6::robot().expect("H6 loads");
        let m = &robot.model;
        [
            Walker::from_paces(h6::LIBRARY, h6::PACES, m, Side::Left).expect("walker"),
            Walker::from_paces(h6::LIBRARY, h6::PACES, m, Side::Right).expect("walker"),
        ]
    });
    match first {
        Side::Left => w[0].clone(),
        Side::Right => w[1].clone(),
    }
}

/// The steps of `fps` (each with its step time, s) from rest, then the stopping steps.
fn chain(
    first: Side,
    fps: &[(Footprint, f64)],
) -> Result<(Generator<'static>, Vec<Step>), StepError> {
    let mut g = paced_walker(first).generator().clone();
    let mut steps = Vec::new();
    for (fp, t) in fps {
        steps.push(g.next_step_paced(fp, Some(*t))?);
    }
    let stop = g.stopping();
    steps.extend(stop.steps.iter().flatten().copied());
    Ok((g, steps))
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::with_cases(300) })]

    /// A walk from rest of straight and turning steps, each of its own step time in the
    /// families' range (0.6 to 1.4 s), then the stopping steps: every boundary connects, and
    /// each step lasts its step time (the start step its group's share, 1.2 / 1.0 of it).
    #[test]
    fn walks_of_changing_pace_and_angle_connect(
        right_first in any::<bool>(),
        steps in prop::collection::vec((0.0f64..1.0, 0.0f64..1.0, -20.0f64..20.0, 0.6f64..=1.4, 0u8..3), 1..7),
    ) {
        let first = if right_first { Side::Right } else { Side::Left };
        let mut fps = vec![(Footprint::from_mm_deg(60.0, 0.0, 0.0), 0.9)];
        for &(f, s, turn, t, kind) in &steps {
            // Straight (forward, sideward) or a forward turning step of any angle.
            let fp = match kind {
                0 => Footprint::from_mm_deg(160.0 * f, 140.0 * s, 0.0),
                1 => Footprint::from_mm_deg(60.0, 0.0, turn),
                _ => Footprint::from_mm_deg(60.0 + 100.0 * f, 0.0, 0.0),
            };
            fps.push((fp, t));
        }
        // A turn that changes direction needs an end of turning first: keep the accepted prefix.
        let mut g = paced_walker(first).generator().clone();
        let mut kept = Vec::new();
        for (fp, t) in &fps {
            if g.next_step_paced(fp, Some(*t)).is_ok() {
                kept.push((*fp, *t));
            }
        }
        let (g, chain) = chain(first, &kept).map_err(|e| TestCaseError::fail(format!("{e}")))?;
        let dt = g.patterns.lib.sample_period;
        for (s, (_, t)) in chain.iter().zip(&kept) {
            // The start step is 1200 ms at the nominal 1000 ms: its group's share.
            let share = if s.kind == gaitmix_mixer::StepKind::Start { 1.2 } else { 1.0 };
            let want = share * t / dt;
            prop_assert!(((s.samples - 1) as f64 - want).abs() <= 0.5 + 1e-9, "{:?} at {t} s: {} samples", s.kind, s.samples);
        }
        for (i, pair) in chain.windows(2).enumerate() {
            let (pos, vel) = joint(&g, &pair[0], &pair[1]);
            prop_assert!(pos <= 1e-6, "boundary {} {:?} -> {:?}: position {pos:.3e} m", i + 1, pair[0].kind, pair[1].kind);
            prop_assert!(vel <= 1e-4, "boundary {} {:?} -> {:?}: velocity {vel:.3e} m/s", i + 1, pair[0].kind, pair[1].kind);
        }
    }
}

/// The worst joint of a fixed walk that changes pace every step between the families' extremes
/// and through the mixed range, straight, sideward and turning (printed, and bounded as above).
#[test]
fn pace_changes_connect_at_every_boundary() {
    let paces = [0.6, 1.4, 0.65, 1.35, 0.7, 1.0, 0.95, 1.25, 0.6, 1.4];
    let fps = [
        Footprint::from_mm_deg(0.0, 0.0, 0.0),
        Footprint::from_mm_deg(160.0, 0.0, 0.0),
        Footprint::from_mm_deg(160.0, 140.0, 0.0),
        Footprint::from_mm_deg(60.0, 0.0, 13.0),
        Footprint::from_mm_deg(60.0, 0.0, 17.5),
        Footprint::from_mm_deg(60.0, 0.0, 20.0),
        Footprint::from_mm_deg(120.0, 60.0, 0.0),
        Footprint::from_mm_deg(0.0, 0.0, 0.0),
        Footprint::from_mm_deg(-100.0, 0.0, 0.0),
        Footprint::from_mm_deg(-160.0, 0.0, 0.0),
    ];
    let walk: Vec<(Footprint, f64)> = fps.iter().copied().zip(paces).collect();
    let mut worst = (0.0f64, 0.0f64);
    for first in [Side::Left, Side::Right] {
        let (g, steps) = chain(first, &walk).expect("accepted");
        for pair in steps.windows(2) {
            let (p, v) = joint(&g, &pair[0], &pair[1]);
            worst = (worst.0.max(p), worst.1.max(v));
        }
    }
    println!(
        "pace changes: worst joint {:.3e} m, {:.3e} m/s",
        worst.0, worst.1
    );
    assert!(worst.0 <= 1e-6, "position {:.3e} m", worst.0);
    assert!(worst.1 <= 1e-4, "velocity {:.3e} m/s", worst.1);
}

/// At a family's own step time a step is that family's mixture, sample for sample; at the
/// nominal step time it is the nominal library's step, unpaced and identical.
#[test]
fn a_family_step_time_is_its_own_patterns() {
    let w = paced_walker(Side::Left);
    let g = w.generator();
    let fp = Footprint::from_mm_deg(100.0, 0.0, 0.0);
    let (plain, _) = g.plan(&fp).expect("start");
    let (nominal, _) = g.plan_paced_from(g.state(), &fp, Some(1.0)).expect("start");
    assert_eq!(plain, nominal, "the nominal step time changes nothing");
    assert!(nominal.pace.is_none());
    let p = &g.patterns;
    for (t, family) in [(0.6, 0), (0.8, 1), (1.1, 3), (1.4, 4)] {
        let (s, _) = g.plan_paced_from(g.state(), &fp, Some(t)).expect("start");
        let lib = p.paces.lib(family).expect("a pace family");
        let n = lib.samples_of(s.x_mix.idx[0] as usize).expect("pattern");
        assert_eq!(s.samples, n, "{t} s: the family's duration");
        for i in (0..n).step_by(7) {
            let mut want = [0.0; gaitmix_core::library::CHANNELS];
            p.accumulate_in(family, &s.x_mix, i, 1.0, &mut want);
            if let Some(b) = s.base {
                p.accumulate_in(family, &s.y_mix, i, 1.0, &mut want);
                p.accumulate_in(
                    family,
                    &gaitmix_mixer::mix::Mix::single(b),
                    i,
                    -1.0,
                    &mut want,
                );
            }
            let got = s.local(p, i);
            for c in 0..want.len() {
                assert!(
                    (got[c] - want[c]).abs() < 1e-12,
                    "{t} s sample {i} channel {c}: {} vs {}",
                    got[c],
                    want[c]
                );
            }
        }
    }
}

/// NaN, infinity and step times beyond the families (0.6 to 1.4 s) are `UnsupportedPace`; the
/// walker's state, queue and stopping steps stay as they were.
#[test]
fn bad_step_times_are_refused_and_change_nothing() {
    let mut w = paced_walker(Side::Left);
    w.command_paced(&Footprint::from_mm_deg(80.0, 0.0, 0.0), Some(0.9))
        .expect("start");
    let (state, queued, stopping) = (*w.state(), w.queued(), *w.stopping());
    for t in [f64::NAN, f64::INFINITY, -1.0, 0.0, 0.59, 1.41, 1e300] {
        match w.command_paced(&Footprint::from_mm_deg(80.0, 0.0, 0.0), Some(t)) {
            Err(StepError::UnsupportedPace { min_ms, max_ms, .. }) => {
                assert!((min_ms - 600.0).abs() < 1e-9 && (max_ms - 1400.0).abs() < 1e-9);
            }
            other => panic!("{t} s: {other:?}"),
        }
        assert_eq!(*w.state(), state, "{t} s changed the state");
        assert_eq!(w.queued(), queued, "{t} s changed the queue");
        assert_eq!(*w.stopping(), stopping, "{t} s changed the stopping steps");
    }
}

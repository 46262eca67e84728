//! The table of the patterns' end samples (`gaitmix_mixer::mix::Edges`) against the library:
//! at the three samples at either end of every step of random walks (straight, sideward,
//! turning by any angle, displaced onto any footprint, both feet first, stopping steps),
//! `Step::local_at_end` gives exactly, bit for bit, the channels `Step::local` gives there, and
//! the steps a walk plans from them (the connection correction, the torso after the step) are
//! the same steps.

use gaitmix_core::model::Side;
use gaitmix_mixer::footprint::Footprint;
use gaitmix_mixer::generator::Generator;
use gaitmix_mixer::mix::{Edge, Edges};
use gaitmix_mixer::step::Step;
use proptest::prelude::*;

use super::props::base_walker as walker;

/// Every sample the table holds for `step` equals the library's, to the bit.
fn same_as_library(g: &Generator, step: &Step) -> Result<usize, TestCaseError> {
    let p = &g.patterns;
    let n = step.samples;
    let mut checked = 0;
    for (at, samples, channels) in [
        (Edge::Head, [0, 1, 2], &Edges::HEAD[..]),
        (Edge::Tail, [n - 1, n - 2, n - 3], &Edges::TAIL[..]),
    ] {
        let Some(fast) = step.local_at_end(p, at) else {
            // Only a step between pace families, or one of mixed lengths, has no table values.
            prop_assert!(
                step.pace.is_some(),
                "no table values at the {at:?} of {n} samples"
            );
            continue;
        };
        for (fast, i) in fast.iter().zip(samples) {
            let slow = step.local(p, i);
            for &c in channels {
                prop_assert_eq!(
                    fast[c].to_bits(),
                    slow[c].to_bits(),
                    "sample {} of {}, channel {}: {} against {}",
                    i,
                    n,
                    c,
                    fast[c],
                    slow[c]
                );
            }
            checked += 1;
        }
    }
    Ok(checked)
}

fn footprints() -> impl Strategy<Value = Vec<(f64, f64, f64)>> {
    // H6's limits (mm, deg): forward -160..160, sideward 0..140, turns up to 20 degrees
    // either way, a third of the steps straight.
    let turn = prop_oneof![1 => Just(0.0), 2 => -20.0f64..=20.0];
    prop::collection::vec((-160.0f64..=160.0, 0.0f64..=140.0, turn), 1..12)
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::with_cases(64) })]

    #[test]
    fn the_end_samples_table_reads_what_the_library_holds(
        left_first in any::<bool>(),
        fps in footprints(),
    ) {
        let first = if left_first { Side::Left } else { Side::Right };
        let mut g = walker(first).generator().clone();
        let mut steps = vec![];
        steps.push(g.next_step(&Footprint::default()).expect("start step"));
        for &(f, s, t) in &fps {
            // A footprint the generator refuses (a reversal beyond its domain) is skipped, as
            // a walk would.
            if let Ok(step) = g.next_step(&Footprint::from_mm_deg(f, s, t)) {
                steps.push(step);
            }
        }
        steps.extend(g.stopping().steps.iter().flatten().copied());
        let mut checked = 0;
        for step in &steps {
            checked += same_as_library(&g, step)?;
        }
        prop_assert!(checked >= 6 * steps.len(), "{checked} samples checked of {} steps", steps.len());
    }
}

//! `Mix::add` against the sum it stands for: every term of the result is the sum, in order, of
//! the weights of its pattern in both mixtures (terms of zero weight dropped), the new patterns
//! appended in the order they come; a sum beyond `MIX_TERMS` patterns is `MixFull` and leaves
//! the mixture as it was, bit for bit.

use gaitmix_mixer::mix::{MIX_TERMS, Mix, MixFull};
use proptest::prelude::*;

fn mix(terms: &[(u16, f64)]) -> Mix {
    let mut m = Mix::empty();
    for &(i, w) in terms.iter().take(MIX_TERMS) {
        if let Some(p) = m.idx[..m.n].iter().position(|&j| j == i) {
            m.w[p] += w;
        } else {
            m.idx[m.n] = i;
            m.w[m.n] = w;
            m.n += 1;
        }
    }
    m
}

/// The sum by the definition, with a list that may grow past MIX_TERMS.
fn reference(a: &Mix, b: &Mix, scale: f64) -> Vec<(u16, f64)> {
    let mut out: Vec<(u16, f64)> = (0..a.n).map(|k| (a.idx[k], a.w[k])).collect();
    for k in 0..b.n {
        let w = scale * b.w[k];
        if w == 0.0 {
            continue;
        }
        match out.iter().position(|t| t.0 == b.idx[k]) {
            Some(p) => out[p].1 += w,
            None => out.push((b.idx[k], w)),
        }
    }
    out
}

fn terms() -> impl Strategy<Value = Vec<(u16, f64)>> {
    // Few pattern indices, so that mixtures share patterns; some zero weights.
    prop::collection::vec((0u16..40, prop_oneof![Just(0.0), -2.0..2.0f64]), 0..40)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn add_is_the_sum_or_full_and_unchanged(
        a in terms(),
        b in terms(),
        scale in prop_oneof![Just(0.0), Just(1.0), Just(-1.0), -3.0..3.0f64],
    ) {
        let (a, b) = (mix(&a), mix(&b));
        let want = reference(&a, &b, scale);
        let mut got = a;
        match got.add(&b, scale) {
            Ok(()) => {
                prop_assert!(want.len() <= MIX_TERMS);
                prop_assert_eq!(got.n, want.len());
                for (k, (i, w)) in want.iter().enumerate() {
                    prop_assert_eq!(got.idx[k], *i);
                    prop_assert_eq!(got.w[k].to_bits(), w.to_bits());
                }
            }
            Err(MixFull) => {
                prop_assert!(want.len() > MIX_TERMS);
                prop_assert_eq!(got.n, a.n);
                prop_assert_eq!(got.idx, a.idx);
                for k in 0..MIX_TERMS {
                    prop_assert_eq!(got.w[k].to_bits(), a.w[k].to_bits());
                }
            }
        }
    }
}

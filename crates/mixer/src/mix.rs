//! The pattern set of a library, indexed by corner, and the mixture weights.
//!
//! - Sideward steps, Eq. (9) generalised to both boundaries: bilinear over the four corners
//!   `(y₁, y₂) ∈ {0, Y}²`.
//! - Forward steps, Eq. (11): bilinear over `(0,0), (X₁,0), (0,X₂), (X₁,X₂)` in the quadrant
//!   that starts behind and ends ahead (`X₁ = −X`, `X₂ = X`) and in the mirror quadrant that starts
//!   ahead and ends behind; in the two quadrants that start and end on the same side, linear over
//!   the triangle `(0,0), (±X,0), (0,±X)`, valid for `|x₁| + |x₂| ≤ X`.
//! - Start and stop steps: linear over `x₂ ∈ {−X, 0, X}` (start) or `x₁` (stop), and over
//!   `{0, Y}` sideward.
//! - Turning: bilinear over the start area `(x₁, y₁)` (start of turning) or the end area
//!   `(x₂, y₂)` (end of turning); regular turning is one pattern. Any turning angle between the
//!   library's: see [`crate::turn`].
//!
//! Weights always sum to one, so the mixed motion satisfies Eqs. (3)–(6) whenever its corners do.

use gaitmix_core::library::{Family, Group, PatternInfo, PatternLibrary};
use gaitmix_core::model::Side;
use gaitmix_core::pose::GroundPose;

use crate::pace::{PaceError, PaceSet};

/// Largest number of patterns a library may hold for the mixer (H6: 93; a robot that needs
/// right-foot patterns of its own: 186).
pub const MAX_PATTERNS: usize = 256;

/// Most terms of a [`Mix`]: four for the paper's mixtures (Eqs. (9), (11)); up to fifteen for
/// a turning step between the library's angles ([`crate::turn`]), and up to eight more for the
/// displacement that lands it on any commanded footprint ([`crate::generator`]).
pub const MIX_TERMS: usize = 32;

/// Terms of a mixture [`Mix::add`] places by a search rather than a table of every index.
const SMALL_ADD: usize = 6;

/// The corners `Q(gᵢ, gⱼ)` of the turning steps of one turning type and foot role, `[i][j]`
/// over the angles `(0, θ₁, θ₂)` (`crate::turn`); `None` where the library cannot make one.
pub type Quads = [[Option<Mix>; 3]; 3];

/// A linear combination of at most [`MIX_TERMS`] patterns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mix {
    /// Number of terms used.
    pub n: usize,
    /// Pattern indices.
    pub idx: [u16; MIX_TERMS],
    /// Weights (sum 1; a superposition may hold negative ones).
    pub w: [f64; MIX_TERMS],
}

impl Mix {
    /// One pattern with weight 1.
    pub fn single(i: u16) -> Mix {
        let mut m = Mix::empty();
        m.idx[0] = i;
        m.w[0] = 1.0;
        m.n = 1;
        m
    }

    /// No terms (weights sum to zero): the start of a sum built with [`Mix::add`].
    pub fn empty() -> Mix {
        Mix {
            n: 0,
            idx: [0; MIX_TERMS],
            w: [0.0; MIX_TERMS],
        }
    }

    /// Sum of the weights.
    pub fn weight_sum(&self) -> f64 {
        self.w[..self.n].iter().sum()
    }

    /// Adds `scale ×` every term of `other`, merging terms of the same pattern and dropping
    /// terms of zero weight. `Err(())` when the sum would need more than [`MIX_TERMS`] terms
    /// (`self` is then unchanged).
    pub fn add(&mut self, other: &Mix, scale: f64) -> Result<(), MixFull> {
        if other.n <= SMALL_ADD {
            return self.add_small(other, scale);
        }
        // First where each term of `other` goes (no weights): a sum beyond MIX_TERMS is
        // refused before any weight changes, the new indices taken back. A byte per pattern
        // index says where the sum holds it (`NOT_HELD`: nowhere), so no term is searched
        // for and marking one is a store.
        const NOT_HELD: u8 = u8::MAX;
        let mut at = [NOT_HELD; MAX_PATTERNS];
        let n0 = self.n.min(MIX_TERMS);
        // Backwards, so that the first of any repeated index is the one kept, as a search
        // would find it.
        for (k, &i) in self.idx[..n0].iter().enumerate().rev() {
            if let Some(a) = at.get_mut(usize::from(i)) {
                *a = k as u8;
            }
        }
        let mut n = n0;
        let mut slot = [0u8; MIX_TERMS];
        let terms = other.n.min(MIX_TERMS);
        let others = other.idx[..terms].iter().zip(&other.w[..terms]);
        for ((&i, &w), slot) in others.zip(&mut slot) {
            if scale * w == 0.0 {
                continue;
            }
            let at = at.get_mut(usize::from(i));
            let held = match &at {
                Some(a) if **a != NOT_HELD => Some(usize::from(**a)),
                Some(_) => None,
                // An index beyond any library's: found by a search.
                None => self.idx[..n].iter().position(|&j| j == i),
            };
            *slot = match held {
                Some(p) => p as u8,
                None => self.push(i, n0, &mut n)?,
            };
            if let Some(a) = at {
                *a = *slot;
            }
        }
        self.add_weights(other, &slot[..terms], scale, n0, n);
        Ok(())
    }

    /// [`add`](Self::add) by a search through the terms: for a few terms, quicker than the
    /// table `add` fills first. The same sums in the same order.
    fn add_small(&mut self, other: &Mix, scale: f64) -> Result<(), MixFull> {
        let n0 = self.n.min(MIX_TERMS);
        let mut n = n0;
        let mut slot = [0u8; SMALL_ADD];
        let terms = other.n.min(SMALL_ADD);
        let others = other.idx[..terms].iter().zip(&other.w[..terms]);
        for ((&i, &w), slot) in others.zip(&mut slot) {
            if scale * w == 0.0 {
                continue;
            }
            *slot = match self.idx[..n].iter().position(|&j| j == i) {
                Some(p) => p as u8,
                None => self.push(i, n0, &mut n)?,
            };
        }
        self.add_weights(other, &slot[..terms], scale, n0, n);
        Ok(())
    }

    /// Places pattern `i` as term `n` (written in place: the unused tail of `idx` and `w` is
    /// zero, as every constructor leaves it, which is also where a new term's weight starts).
    /// A full mixture takes back the terms placed from `n0` on and refuses.
    fn push(&mut self, i: u16, n0: usize, n: &mut usize) -> Result<u8, MixFull> {
        if *n >= MIX_TERMS {
            self.idx[n0..MIX_TERMS].fill(0);
            return Err(MixFull);
        }
        self.idx[*n] = i;
        *n += 1;
        Ok((*n - 1) as u8)
    }

    /// The weights of a sum whose terms are placed (`slot[k]`: where term `k` of `other` goes,
    /// `n` terms in all): term by term in `other`'s order, so to the same sums; a new term
    /// starts at 0, and 0 + w is w to the bit.
    fn add_weights(&mut self, other: &Mix, slot: &[u8], scale: f64, n0: usize, n: usize) {
        self.w[n0..n].fill(0.0);
        for (&w, &slot) in other.w.iter().zip(slot) {
            let w = scale * w;
            if w != 0.0 {
                self.w[usize::from(slot)] += w;
            }
        }
        self.n = n;
    }

    /// [`add`](Self::add) of the single pattern `i` at weight `w` (the same sum as adding
    /// `Mix::single(i)` scaled by `w`, without making it).
    pub fn add_term(&mut self, i: u16, w: f64) -> Result<(), MixFull> {
        if w == 0.0 {
            return Ok(());
        }
        let mut n = self.n.min(MIX_TERMS);
        let p = match self.idx[..n].iter().position(|&j| j == i) {
            Some(p) => p,
            None => usize::from(self.push(i, n, &mut n)?),
        };
        // A new term's weight starts at the zero of the unused tail.
        self.w[p] += w;
        self.n = n;
        Ok(())
    }

    /// Back to no terms, the unused tail zero as [`Mix::empty`] leaves it.
    pub fn clear(&mut self) {
        let n = self.n.min(MIX_TERMS);
        self.idx[..n].fill(0);
        self.w[..n].fill(0.0);
        self.n = 0;
    }

    /// The terms `terms` in place of this mixture's, zero weights dropped (all zero: the
    /// first pattern alone, at weight 1).
    fn set(&mut self, terms: &[(u16, f64)]) {
        self.clear();
        for &(i, w) in terms {
            // Drop zero terms: fewer reads per sample, same motion.
            if w != 0.0 && self.n < MIX_TERMS {
                self.idx[self.n] = i;
                self.w[self.n] = w;
                self.n += 1;
            }
        }
        if self.n == 0
            && let Some(&(i, _)) = terms.first()
        {
            // All weight on one corner that happened to be listed with 0: keep the first.
            self.idx[0] = i;
            self.w[0] = 1.0;
            self.n = 1;
        }
    }
}

/// A sum of mixtures that needs more than [`MIX_TERMS`] terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MixFull;

/// Why a library cannot serve the mixer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IndexError {
    /// More patterns than [`MAX_PATTERNS`].
    TooManyPatterns,
    /// The right-foot patterns stand on another grid than the left-foot ones.
    FeetDiffer,
    /// A corner pattern the mixer needs is missing (Table 1 or Section 6.2).
    MissingPattern(&'static str),
    /// Turning segments of more than two turning angles (the mixer takes two, Section 6.2).
    MoreTurningAngles,
    /// Turning segments of fewer than two turning angles (the mixer needs two, Section 6.2).
    FewerTurningAngles(usize),
}

impl core::fmt::Display for IndexError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            IndexError::TooManyPatterns => {
                write!(f, "the library holds more than {MAX_PATTERNS} patterns")
            }
            IndexError::MissingPattern(p) => write!(f, "the library lacks the {p} pattern(s)"),
            IndexError::FeetDiffer => write!(
                f,
                "the right-foot patterns stand on another grid than the left-foot ones"
            ),
            IndexError::MoreTurningAngles => write!(
                f,
                "the library holds turning segments of more than two turning angles"
            ),
            IndexError::FewerTurningAngles(n) => write!(
                f,
                "the library holds turning segments of {n} turning angle(s); the mixer needs two (Section 6.2)"
            ),
        }
    }
}

impl core::error::Error for IndexError {}

/// The turning segments of one type and one foot role.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurnSet {
    /// Start of turning at the start-area corners `(0,0), (∓X,0), (0,Y), (∓X,Y)`.
    pub start: [u16; 4],
    /// Regular turning.
    pub regular: u16,
    /// End of turning at the end-area corners `(0,0), (±X,0), (0,Y), (±X,Y)`.
    pub end: [u16; 4],
}

/// Corner indices of every pattern family.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corners {
    /// Forward corner `X`, m.
    pub x: f64,
    /// Sideward corner `Y`, m.
    pub y: f64,
    /// Neutral stance width `w₀`, m.
    pub w0: f64,
    /// Turn angles of the turning types, rad (index 0, 1).
    pub angles: [f64; 2],
    /// Start x-z at `x₂ = −X, 0, X`.
    pub start_x: [u16; 3],
    /// Normal x-z at `(0,0), (−X,0), (0,X), (−X,X), (X,0), (0,−X), (X,−X)`.
    pub normal_x: [u16; 7],
    /// Stop x-z at `x₁ = −X, 0, X`.
    pub stop_x: [u16; 3],
    /// Start y-z at `y₂ = 0, Y`.
    pub start_y: [u16; 2],
    /// Normal y-z at `(0,0), (Y,0), (0,Y), (Y,Y)`.
    pub normal_y: [u16; 4],
    /// Stop y-z at `y₁ = 0, Y`.
    pub stop_y: [u16; 2],
    /// Turning: `[angle index][backward][outer]`.
    pub turn: [[[TurnSet; 2]; 2]; 2],
    /// Stride of the turning walk along its path, m (robot.toml `[patterns] turn_stride_mm`),
    /// recovered from the regular turning segment of the smaller angle: the straight walk
    /// (`(−s, 0) → (s, 0)`) is the turning walk of angle 0 ([`crate::turn`]).
    pub turn_stride: f64,
}

/// A library with its table read once and its corners indexed.
#[derive(Clone, Debug)]
pub struct Patterns<'a> {
    /// The library.
    pub lib: PatternLibrary<'a>,
    infos: [Option<PatternInfo>; MAX_PATTERNS],
    /// The samples at each pattern's two ends that planning a step reads ([`Edges`]).
    edges: [Edges; MAX_PATTERNS],
    /// The turning corners of the left-foot and the right-foot patterns, `[foot][backward]
    /// [outer]`, once [`Patterns::make_quads`] has made them.
    quads: Option<[[[Quads; 2]; 2]; 2]>,
    /// Corner indices of the left-foot patterns (every right-foot step mirrors them, unless the
    /// library has right-foot patterns of its own).
    pub corners: Corners,
    /// Corner indices of the right-foot patterns, for a library that has them (a robot that is
    /// not its own mirror image).
    pub right: Option<Corners>,
    /// The normal steps' last sample with the swing sole on the ground before lift-off and
    /// first one after touchdown (from the in-place x-z pattern; every normal-timed pattern,
    /// turning segments included, shares the timing of robot.toml `[walk]`).
    pub swing_window: [usize; 2],
    /// The same for the stop steps (from the stop pattern in place).
    pub stop_window: [usize; 2],
    /// Samples of the nominal library's stop steps, less one.
    pub stop_samples: usize,
    /// The pace families: this library (the nominal one) and any others added with
    /// [`Patterns::add_pace`] ([`crate::pace`]).
    pub paces: PaceSet<'a>,
}

/// The samples at a pattern's two ends that planning a step reads, copied out of the library
/// once: the connection correction takes the torso's position and rate and the swing sole's
/// position at a step's start, and the next step's torso state comes from the torso at its end
/// (one-sided second-order rates, three samples each, [`crate::generator`]). Sums over a
/// mixture's terms read these few values instead of whole samples of every pattern.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Edges {
    /// Samples 0, 1 and 2 (the last one held in a shorter pattern) of [`Edges::HEAD`].
    pub head: [[f64; 4]; 3],
    /// Samples `n − 1`, `n − 2` and `n − 3` of [`Edges::TAIL`] (`n` the pattern's samples; the
    /// first held in a shorter pattern).
    pub tail: [[f64; 2]; 3],
    /// The pattern's samples (0: no pattern at this index).
    pub samples: usize,
    /// The swing sole at the pattern's start and end, relative to the stance sole
    /// ([`PatternInfo`]'s `start` and `end`).
    pub ends: [GroundPose; 2],
}

impl Edges {
    /// The channels of [`Edges::head`]: the torso's and the swing sole's horizontal position.
    pub const HEAD: [usize; 4] = [
        gaitmix_core::library::channel::TORSO_X,
        gaitmix_core::library::channel::TORSO_Y,
        gaitmix_core::library::channel::SWING_X,
        gaitmix_core::library::channel::SWING_Y,
    ];
    /// The channels of [`Edges::tail`]: the torso's horizontal position.
    pub const TAIL: [usize; 2] = [
        gaitmix_core::library::channel::TORSO_X,
        gaitmix_core::library::channel::TORSO_Y,
    ];

    fn of(lib: &PatternLibrary, info: &PatternInfo) -> Edges {
        let last = info.samples.saturating_sub(1);
        let mut e = Edges {
            samples: info.samples,
            ends: [info.start, info.end],
            ..Edges::default()
        };
        for k in 0..3 {
            if let Some(v) = lib.sample(info, k.min(last)) {
                e.head[k] = Self::HEAD.map(|c| v[c]);
            }
            if let Some(v) = lib.sample(info, last.saturating_sub(k)) {
                e.tail[k] = Self::TAIL.map(|c| v[c]);
            }
        }
        e
    }
}

/// Which end of a step [`Patterns::accumulate_edge`] reads: samples 0, 1, 2, or the last
/// three backwards (`n − 1`, `n − 2`, `n − 3`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Edge {
    /// Samples 0, 1 and 2 of the step.
    Head,
    /// Samples `n − 1`, `n − 2` and `n − 3` of a step of `n` samples.
    Tail,
}

/// `out[k][channels[c]] += w × rows[k][c]` over the terms `(rows, w)` of a mixture, in their
/// order: the same products added in the same order as term by term into `out`, but summed in
/// `W` columns gathered from `out` (in registers; scattered through `out` each sum waits on
/// the store before it) and written back at the end. One end of [`Patterns::accumulate_edge`].
fn sum_rows<'e, const W: usize>(
    out: &mut [[f64; gaitmix_core::library::CHANNELS]; 3],
    channels: &[usize; W],
    terms: impl Iterator<Item = (&'e [[f64; W]; 3], f64)>,
) {
    let mut acc = out.map(|o| channels.map(|c| o[c]));
    for (rows, w) in terms {
        for (a, row) in acc.iter_mut().zip(rows) {
            for (a, &x) in a.iter_mut().zip(row) {
                *a += w * x;
            }
        }
    }
    for (o, a) in out.iter_mut().zip(&acc) {
        for (&c, &x) in channels.iter().zip(a) {
            o[c] = x;
        }
    }
}

const TOL: f64 = 1e-9;

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() < TOL
}

impl<'a> Patterns<'a> {
    /// Indexes a validated library.
    pub fn new(lib: PatternLibrary<'a>) -> Result<Self, IndexError> {
        if lib.len() > MAX_PATTERNS {
            return Err(IndexError::TooManyPatterns);
        }
        let mut infos = [None; MAX_PATTERNS];
        for (i, slot) in infos.iter_mut().enumerate().take(lib.len()) {
            *slot = lib.info(i);
        }
        let mut edges = [Edges::default(); MAX_PATTERNS];
        for (e, info) in edges.iter_mut().zip(&infos) {
            if let Some(info) = info {
                *e = Edges::of(&lib, info);
            }
        }
        let corners = index(&infos, Side::Left)?;
        let right = if infos.iter().flatten().any(|p| p.foot == Side::Right) {
            let r = index(&infos, Side::Right)?;
            // One grid for both feet: the steps of one foot connect to the other's.
            if !(near(r.x, corners.x)
                && near(r.y, corners.y)
                && near(r.w0, corners.w0)
                && near(r.angles[0], corners.angles[0])
                && near(r.angles[1], corners.angles[1]))
            {
                return Err(IndexError::FeetDiffer);
            }
            Some(r)
        } else {
            None
        };
        let stop = infos[corners.stop_x[1] as usize].as_ref();
        let stop_window = stop.map_or([0, 0], |p| swing_window(&lib, p));
        let stop_samples = stop.map_or(0, |p| p.samples.saturating_sub(1));
        let swing_window = infos[corners.normal_x[0] as usize]
            .as_ref()
            .map_or([0, 0], |p| swing_window(&lib, p));
        let step_samples = infos[corners.normal_x[0] as usize]
            .as_ref()
            .map_or(0, |p| p.samples.saturating_sub(1));
        Ok(Patterns {
            lib,
            infos,
            edges,
            quads: None,
            corners,
            right,
            swing_window,
            stop_window,
            stop_samples,
            paces: PaceSet::single(step_samples),
        })
    }

    /// Adds a pace family: the same catalogue as this library's on the same grid, with the same
    /// model, sample period and boundary constants, every phase scaled to another normal step
    /// time (`gaitmix build-patterns` writes them as `pace-<ms>ms.gmp`). Nothing changes on error.
    pub fn add_pace(&mut self, lib: PatternLibrary<'a>) -> Result<(), PaceError> {
        let nominal = &self.lib;
        if lib.len() != nominal.len() {
            return Err(PaceError::Differs("pattern count"));
        }
        if lib.model_hash != nominal.model_hash {
            return Err(PaceError::Differs("model hash"));
        }
        if lib.sample_period != nominal.sample_period {
            return Err(PaceError::Differs("sample period"));
        }
        if lib.constants != nominal.constants {
            return Err(PaceError::Differs("boundary constants"));
        }
        let s_nom = self.paces.step_samples[self.paces.nominal];
        let s = lib
            .samples_of(self.corners.normal_x[0] as usize)
            .ok_or(PaceError::Differs("pattern count"))?
            .saturating_sub(1);
        if s < 3 {
            return Err(PaceError::Differs("step time"));
        }
        for (i, mine) in self.infos.iter().enumerate().take(nominal.len()) {
            let (Some(a), Some(b)) = (mine, lib.info(i)) else {
                return Err(PaceError::Differs("pattern table"));
            };
            let same = a.family == b.family
                && a.group == b.group
                && a.turn_phase == b.turn_phase
                && a.foot == b.foot
                && a.start == b.start
                && a.end == b.end;
            if !same {
                return Err(PaceError::Differs("pattern table"));
            }
            // Every phase scaled by the same factor: (n_f − 1) / (n − 1) = s / s_nom exactly.
            if (b.samples - 1) * s_nom != (a.samples - 1) * s {
                return Err(PaceError::Differs("timing (not every phase scaled alike)"));
            }
        }
        self.paces.insert(lib, s)
    }

    /// Samples of the patterns of mixture `m` in pace family `f`.
    pub fn family_samples(&self, f: usize, m: &Mix) -> usize {
        match self.paces.lib(f) {
            None => self.samples(m),
            Some(lib) => lib.samples_of(m.idx[0] as usize).unwrap_or(0),
        }
    }

    /// [`accumulate`](Self::accumulate) from pace family `f` (the nominal one: this library).
    pub fn accumulate_in(
        &self,
        f: usize,
        m: &Mix,
        sample: usize,
        scale: f64,
        out: &mut [f64; gaitmix_core::library::CHANNELS],
    ) {
        let Some(lib) = self.paces.lib(f) else {
            return self.accumulate(m, sample, scale, out);
        };
        for k in 0..m.n {
            let i = m.idx[k] as usize;
            if let Some(n) = lib.samples_of(i)
                && let Some(v) = lib.sample_at(i, sample.min(n.saturating_sub(1)))
            {
                let w = scale * m.w[k];
                for (o, x) in out.iter_mut().zip(v) {
                    *o += w * x;
                }
            }
        }
    }

    /// The corner indices of the patterns a `swing`-foot step mixes.
    pub fn corners_for(&self, swing: Side) -> &Corners {
        match (swing, &self.right) {
            (Side::Right, Some(r)) => r,
            _ => &self.corners,
        }
    }

    /// Makes the turning corners of both feet's patterns with `make` (the generator passes
    /// the turning walk's own construction) and keeps them with these patterns, so that they
    /// always stand on this library's corners.
    pub fn make_quads(&mut self, make: fn(&Corners) -> [[Quads; 2]; 2]) {
        let left = make(&self.corners);
        let right = self.right.as_ref().map_or(left, make);
        self.quads = Some([left, right]);
    }

    /// The turning corners of the swing foot's patterns, `[backward][outer]`, from the same
    /// corners as [`Self::corners_for`]; `None` until [`Self::make_quads`].
    pub fn quads_for(&self, swing: Side) -> Option<&[[Quads; 2]; 2]> {
        let q = self.quads.as_ref()?;
        match (swing, &self.right) {
            (Side::Right, Some(_)) => Some(&q[1]),
            _ => Some(&q[0]),
        }
    }

    /// Table entry of pattern `i`.
    pub fn info(&self, i: u16) -> Option<&PatternInfo> {
        self.infos.get(i as usize).and_then(|p| p.as_ref())
    }

    /// Adds `scale ×` the mixed channels of `sample` to `out` (one read of each pattern's
    /// sample; the last sample of shorter patterns is held).
    pub fn accumulate(
        &self,
        m: &Mix,
        sample: usize,
        scale: f64,
        out: &mut [f64; gaitmix_core::library::CHANNELS],
    ) {
        for k in 0..m.n {
            if let Some(info) = self.info(m.idx[k])
                && let Some(v) = self.lib.sample(info, sample.min(info.samples - 1))
            {
                let w = scale * m.w[k];
                for (o, x) in out.iter_mut().zip(v) {
                    *o += w * x;
                }
            }
        }
    }

    /// [`accumulate`](Self::accumulate) at the three samples at one end of a step of
    /// `samples` samples (`out[k]`: sample `k`, or `n − 1 − k` at the tail), from the
    /// [`Edges`] table, in one pass over the terms: only the channels the table holds
    /// ([`Edges::HEAD`] or [`Edges::TAIL`]) change, each by the same products added in the
    /// same order as `accumulate`'s, so to the same bits. `false`, with `out` unchanged, when
    /// the table cannot answer: at the tail, a term whose pattern is not `samples` long.
    pub fn accumulate_edge(
        &self,
        m: &Mix,
        at: Edge,
        samples: usize,
        scale: f64,
        out: &mut [[f64; gaitmix_core::library::CHANNELS]; 3],
    ) -> bool {
        let terms = m.n.min(MIX_TERMS);
        // Only the table is read (not the patterns' infos): a plan's few lines of memory.
        if at == Edge::Tail
            && m.idx[..terms]
                .iter()
                .any(|&i| self.edges(i).is_some_and(|e| e.samples != samples))
        {
            return false;
        }
        let live = m.idx[..terms]
            .iter()
            .zip(&m.w[..terms])
            .filter_map(|(&i, &w)| Some((self.edges(i)?, scale * w)));
        match at {
            Edge::Head => sum_rows(out, &Edges::HEAD, live.map(|(e, w)| (&e.head, w))),
            Edge::Tail => sum_rows(out, &Edges::TAIL, live.map(|(e, w)| (&e.tail, w))),
        }
        true
    }

    /// The [`Edges`] of pattern `i`; `None` where the library has no pattern.
    pub fn edges(&self, i: u16) -> Option<&Edges> {
        self.edges.get(usize::from(i)).filter(|e| e.samples > 0)
    }

    /// Samples of a mix (all terms of a mix share the group's step time).
    pub fn samples(&self, m: &Mix) -> usize {
        self.info(m.idx[0]).map_or(0, |p| p.samples)
    }
}

/// The last sample before the swing sole leaves the ground and the first after it lands.
fn swing_window(lib: &PatternLibrary, p: &PatternInfo) -> [usize; 2] {
    let z = |i: usize| {
        lib.value(p, i, gaitmix_core::library::channel::SWING_Z)
            .unwrap_or(0.0)
    };
    let first = (0..p.samples).find(|&i| z(i) > 0.0).unwrap_or(0);
    let last = (0..p.samples).rev().find(|&i| z(i) > 0.0).unwrap_or(0);
    [
        first.saturating_sub(1),
        (last + 1).min(p.samples.saturating_sub(1)),
    ]
}

/// The corner indices of the patterns for one swing foot.
fn index(infos: &[Option<PatternInfo>; MAX_PATTERNS], foot: Side) -> Result<Corners, IndexError> {
    let all = || {
        infos
            .iter()
            .enumerate()
            .filter_map(|(i, p)| p.filter(|p| p.foot == foot).map(|p| (i as u16, p)))
    };
    // Grid sizes from the library itself.
    let w0 = all()
        .find(|(_, p)| p.family == Family::Sagittal)
        .map(|(_, p)| p.start.y)
        .ok_or(IndexError::MissingPattern("x-z"))?;
    let x = all()
        .filter(|(_, p)| p.family == Family::Sagittal)
        .map(|(_, p)| p.end.x.abs())
        .fold(0.0, f64::max);
    let y = all()
        .filter(|(_, p)| p.family == Family::Lateral)
        .map(|(_, p)| p.end.y - w0)
        .fold(0.0, f64::max);
    if !(x > 0.0 && y > 0.0) {
        return Err(IndexError::MissingPattern("corner"));
    }
    let find =
        |fam: Family, g: Group, x1: f64, x2: f64, what: &'static str| -> Result<u16, IndexError> {
            all()
                .find(|(_, p)| {
                    p.family == fam
                        && p.group == g
                        && match fam {
                            Family::Sagittal => near(p.start.x, x1) && near(p.end.x, x2),
                            _ => near(p.start.y - w0, x1) && near(p.end.y - w0, x2),
                        }
                })
                .map(|(i, _)| i)
                .ok_or(IndexError::MissingPattern(what))
        };
    use Family::{Lateral as L, Sagittal as S};
    use Group::{Normal as N, Start as St, Stop as Sp};
    let start_x = [
        find(S, St, 0.0, -x, "start x-z")?,
        find(S, St, 0.0, 0.0, "start x-z")?,
        find(S, St, 0.0, x, "start x-z")?,
    ];
    let normal_x = [
        find(S, N, 0.0, 0.0, "normal x-z")?,
        find(S, N, -x, 0.0, "normal x-z")?,
        find(S, N, 0.0, x, "normal x-z")?,
        find(S, N, -x, x, "normal x-z")?,
        find(S, N, x, 0.0, "normal x-z")?,
        find(S, N, 0.0, -x, "normal x-z")?,
        find(S, N, x, -x, "normal x-z")?,
    ];
    let stop_x = [
        find(S, Sp, -x, 0.0, "stop x-z")?,
        find(S, Sp, 0.0, 0.0, "stop x-z")?,
        find(S, Sp, x, 0.0, "stop x-z")?,
    ];
    let start_y = [
        find(L, St, 0.0, 0.0, "start y-z")?,
        find(L, St, 0.0, y, "start y-z")?,
    ];
    let normal_y = [
        find(L, N, 0.0, 0.0, "normal y-z")?,
        find(L, N, y, 0.0, "normal y-z")?,
        find(L, N, 0.0, y, "normal y-z")?,
        find(L, N, y, y, "normal y-z")?,
    ];
    let stop_y = [
        find(L, Sp, 0.0, 0.0, "stop y-z")?,
        find(L, Sp, y, 0.0, "stop y-z")?,
    ];
    // Turning types: the two angles present.
    let mut angles = [0.0f64; 2];
    let mut n_angles = 0;
    for t in all().filter_map(|(_, p)| p.family.turn()) {
        if !angles[..n_angles].iter().any(|a| near(*a, t.angle)) {
            if n_angles == 2 {
                return Err(IndexError::MoreTurningAngles);
            }
            angles[n_angles] = t.angle;
            n_angles += 1;
        }
    }
    if n_angles != 2 {
        return Err(IndexError::FewerTurningAngles(n_angles));
    }
    if angles[0] > angles[1] {
        angles.swap(0, 1);
    }
    if !(angles[0] > 0.0) {
        return Err(IndexError::MissingPattern(
            "turning segment of a positive angle",
        ));
    }
    let empty = TurnSet {
        start: [0; 4],
        regular: 0,
        end: [0; 4],
    };
    let mut turn = [[[empty; 2]; 2]; 2];
    for (ai, &angle) in angles.iter().enumerate() {
        for (bi, backward) in [false, true].into_iter().enumerate() {
            for (oi, outer) in [false, true].into_iter().enumerate() {
                let of = |phase: u8| {
                    all().filter(move |(_, p)| {
                        p.family.turn().is_some_and(|t| {
                            near(t.angle, angle) && t.backward == backward && t.outer == outer
                        }) && p.turn_phase == phase
                    })
                };
                let d = if backward { -x } else { x };
                let corner = |phase: u8, cx: f64, cy: f64| -> Result<u16, IndexError> {
                    of(phase)
                        .find(|(_, p)| {
                            let f = if phase == 0 { p.start } else { p.end };
                            near(f.x, cx) && near(f.y - w0, cy)
                        })
                        .map(|(i, _)| i)
                        .ok_or(IndexError::MissingPattern("turning corner"))
                };
                let regular = of(1)
                    .map(|(i, _)| i)
                    .next()
                    .ok_or(IndexError::MissingPattern("regular turning"))?;
                turn[ai][bi][oi] = TurnSet {
                    start: [
                        corner(0, 0.0, 0.0)?,
                        corner(0, -d, 0.0)?,
                        corner(0, 0.0, y)?,
                        corner(0, -d, y)?,
                    ],
                    regular,
                    end: [
                        corner(2, 0.0, 0.0)?,
                        corner(2, d, 0.0)?,
                        corner(2, 0.0, y)?,
                        corner(2, d, y)?,
                    ],
                };
            }
        }
    }
    // The regular footprint of the inner foot is ((R − w₀/2) sin θ, …) on a path of radius
    // R = s/θ (`gaitmix_patterns::catalogue::turning`): s = θ (x / sin θ + w₀/2).
    let e = infos
        .get(turn[0][0][0].regular as usize)
        .copied()
        .flatten()
        .map_or(GroundPose::default(), |p| p.end);
    let turn_stride = angles[0] * (e.x / libm::sin(angles[0]) + w0 / 2.0);
    if !(turn_stride > 0.0 && turn_stride < x) {
        return Err(IndexError::MissingPattern(
            "regular turning inside the grid",
        ));
    }
    Ok(Corners {
        x,
        y,
        w0,
        angles,
        turn_stride,
        start_x,
        normal_x,
        stop_x,
        start_y,
        normal_y,
        stop_y,
        turn,
    })
}

/// Linear weights over `{−X, 0, X}` at `v ∈ [−X, X]`.
pub fn lin3(idx: [u16; 3], v: f64, x: f64) -> Mix {
    let mut m = Mix::empty();
    lin3_into(&mut m, idx, v, x);
    m
}

/// [`lin3`] written into `m`.
pub fn lin3_into(m: &mut Mix, idx: [u16; 3], v: f64, x: f64) {
    if v <= 0.0 {
        let a = -v / x;
        m.set(&[(idx[1], 1.0 - a), (idx[0], a)]);
    } else {
        let a = v / x;
        m.set(&[(idx[1], 1.0 - a), (idx[2], a)]);
    }
}

/// Linear weights over `{0, Y}` at `v ∈ [0, Y]`.
pub fn lin2(idx: [u16; 2], v: f64, y: f64) -> Mix {
    let mut m = Mix::empty();
    lin2_into(&mut m, idx, v, y);
    m
}

/// [`lin2`] written into `m`.
pub fn lin2_into(m: &mut Mix, idx: [u16; 2], v: f64, y: f64) {
    let a = v / y;
    m.set(&[(idx[0], 1.0 - a), (idx[1], a)]);
}

/// Bilinear weights over corners `(0,0), (1,0), (0,1), (1,1)` at `(a, b) ∈ [0,1]²`.
pub fn bilinear(idx: [u16; 4], a: f64, b: f64) -> Mix {
    let mut m = Mix::empty();
    bilinear_into(&mut m, idx, a, b);
    m
}

/// [`bilinear`] written into `m`.
pub fn bilinear_into(m: &mut Mix, idx: [u16; 4], a: f64, b: f64) {
    m.set(&[
        (idx[0], (1.0 - a) * (1.0 - b)),
        (idx[1], a * (1.0 - b)),
        (idx[2], (1.0 - a) * b),
        (idx[3], a * b),
    ]);
}

/// Eq. (11) over the whole `(x₁, x₂)` domain (see the module docs). `None` outside the
/// triangles of the same-sign quadrants.
pub fn normal_x(c: &Corners, x1: f64, x2: f64) -> Option<Mix> {
    let mut m = Mix::empty();
    normal_x_into(&mut m, c, x1, x2).then_some(m)
}

/// [`normal_x`] written into `m`; `false`, with `m` unchanged, outside its domain.
pub fn normal_x_into(m: &mut Mix, c: &Corners, x1: f64, x2: f64) -> bool {
    let n = &c.normal_x;
    let x = c.x;
    if x1 <= 0.0 && x2 >= 0.0 {
        // Eq. (11): D4 (0,0), D3 (X₁,0), D5 (0,X₂), D6 (X₁,X₂).
        bilinear_into(m, [n[0], n[1], n[2], n[3]], -x1 / x, x2 / x);
    } else if x1 >= 0.0 && x2 <= 0.0 {
        bilinear_into(m, [n[0], n[4], n[5], n[6]], x1 / x, -x2 / x);
    } else if x1 < 0.0 && x2 < 0.0 {
        let (a, b) = (-x1 / x, -x2 / x);
        if a + b > 1.0 + 1e-12 {
            return false;
        }
        m.set(&[(n[0], 1.0 - a - b), (n[1], a), (n[5], b)]);
    } else {
        let (a, b) = (x1 / x, x2 / x);
        if a + b > 1.0 + 1e-12 {
            return false;
        }
        m.set(&[(n[0], 1.0 - a - b), (n[4], a), (n[2], b)]);
    }
    true
}

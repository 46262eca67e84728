//! A step time per step (beyond the paper): pace families of the same catalogue built
//! for several normal step times (robot.toml `[patterns] step_times_ms`), mixed at equal phase.
//!
//! **Time normalisation.** A step of duration `T` between the families `T_lo ≤ T ≤ T_hi` takes
//! at its sample `i` (phase `s = i / (N − 1)`, `N − 1 = T / Δt`) the same mixture of patterns in
//! both families, each at its own sample `u_f = s (n_f − 1)` (cubic Lagrange interpolation over
//! the four stored samples around it), and mixes the two with `(1 − a, a)`.
//!
//! **Connection.** Eqs. (3)-(6) fix the torso's boundary position *and velocity* from the
//! footprints alone: the boundary velocity `K_x |x_l − x_r|` (Eq. (5)), `K_y |y_l − y_r| + V_y`
//! (Eq. (6)) does not depend on the step time, and every family is built with the same constants
//! and the same boundary yaw rates. At a boundary the mixed motion's velocity is
//! `Σ w_f v_f (n_f − 1) / (N − 1) = v (Σ w_f (n_f − 1)) / (N − 1)`; the weight `a` is chosen so
//! that `Σ w_f (n_f − 1) = N − 1` exactly for the step's whole number of samples, so the velocity
//! is `v` itself and steps of any durations connect as steps of one duration do: no correction.
//!
//! **Reference ZMP.** Time scaling multiplies each family's accelerations by `r_f² =
//! ((n_f − 1) / (N − 1))²`, which a mixture of the families' reference ZMPs does not see; the
//! step adds the cart-table ZMP of the difference (ref. \[7\]), `−(z_c / g) Σ w_f ẍ_f (r_f² − 1)`
//! with `ẍ_f` the torso's acceleration in the family's own time (the interpolant's second
//! derivative), so the reference stays the ZMP of the mixed motion. It is zero at a family's own
//! step time.
//!
//! Allocation-free and panic-free: the families are up to [`MAX_PACES`] validated libraries.

use gaitmix_core::library::{CHANNELS, MAX_PACES, PatternLibrary, channel};

/// How the step planner chooses the step time ([`crate::planner::plan_pace`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Cadence {
    /// Every step at the nominal library's step time (robot.toml `[walk] normal_step_ms`).
    #[default]
    Fixed,
    /// The step time falls with the input's speed over the pace families' range: longer and
    /// quicker steps together.
    Natural,
}

/// The pace families of a library: the nominal one (the library [`crate::Patterns`] indexes)
/// and the others, by normal step time, ascending.
#[derive(Clone, Copy, Debug)]
pub struct PaceSet<'a> {
    /// Normal step samples minus one (the step time in sample periods) of each family, ascending.
    pub step_samples: [usize; MAX_PACES],
    /// How many families (at least one: the nominal).
    pub count: usize,
    /// Which family is the nominal library (`Patterns::lib`).
    pub nominal: usize,
    /// The other families' libraries (`None` at the nominal slot).
    libs: [Option<PatternLibrary<'a>>; MAX_PACES],
}

/// Why a pace family cannot be mixed with the nominal library.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PaceError {
    /// More than [`MAX_PACES`] families.
    TooManyFamilies,
    /// A family differs from the nominal library in what must be the same: its pattern table
    /// (families, groups, footprints), its model, sample period or boundary constants.
    Differs(&'static str),
    /// Two families of the same step time.
    SameStepTime,
}

impl core::fmt::Display for PaceError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            PaceError::TooManyFamilies => write!(f, "more than {MAX_PACES} pace families"),
            PaceError::Differs(what) => write!(
                f,
                "a pace family differs from the nominal library in its {what}: rebuild them together (`gaitmix build-patterns`)"
            ),
            PaceError::SameStepTime => write!(f, "two pace families of the same step time"),
        }
    }
}

impl core::error::Error for PaceError {}

/// How a step mixes two pace families: `(1 − a)` of family `lo`, `a` of family `hi`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaceMix {
    /// The shorter family's index in the [`PaceSet`].
    pub lo: u8,
    /// The longer family's index (`= lo` at a family's own step time).
    pub hi: u8,
    /// Weight of `hi`, in `[0, 1]`.
    pub a: f64,
    /// `z_c / (g Δt²)`: the cart-table ZMP per unit of second difference (see the module docs).
    pub zmp_k: f64,
}

impl<'a> PaceSet<'a> {
    /// One family: the nominal library, `step_samples` its normal step's samples minus one.
    pub fn single(step_samples: usize) -> Self {
        let mut s = [0; MAX_PACES];
        s[0] = step_samples;
        PaceSet {
            step_samples: s,
            count: 1,
            nominal: 0,
            libs: [None; MAX_PACES],
        }
    }

    /// Adds family `lib` of `step_samples` (normal step samples minus one), keeping the order.
    pub(crate) fn insert(
        &mut self,
        lib: PatternLibrary<'a>,
        step_samples: usize,
    ) -> Result<(), PaceError> {
        if self.count >= MAX_PACES {
            return Err(PaceError::TooManyFamilies);
        }
        if self.step_samples[..self.count].contains(&step_samples) {
            return Err(PaceError::SameStepTime);
        }
        let at = self.step_samples[..self.count]
            .iter()
            .position(|&s| s > step_samples)
            .unwrap_or(self.count);
        for k in (at..self.count).rev() {
            self.step_samples[k + 1] = self.step_samples[k];
            self.libs[k + 1] = self.libs[k];
        }
        self.step_samples[at] = step_samples;
        self.libs[at] = Some(lib);
        if self.nominal >= at {
            self.nominal += 1;
        }
        self.count += 1;
        Ok(())
    }

    /// The library of family `f` (`None` for the nominal one: `Patterns::lib`).
    pub fn lib(&self, f: usize) -> Option<&PatternLibrary<'a>> {
        self.libs.get(f).and_then(|l| l.as_ref())
    }

    /// The shortest and the longest normal step time, in sample periods.
    pub fn range(&self) -> (usize, usize) {
        (self.step_samples[0], self.step_samples[self.count - 1])
    }

    /// The two neighbouring families of a normal step time of `t` sample periods (inside
    /// [`range`](Self::range)) and the weight of the longer, linear in `t`.
    pub fn bracket(&self, t: f64) -> (usize, usize, f64) {
        let s = &self.step_samples[..self.count];
        for k in 0..s.len() {
            if t <= s[k] as f64 {
                if k == 0 || t == s[k] as f64 {
                    return (k, k, 0.0);
                }
                let (lo, hi) = (s[k - 1] as f64, s[k] as f64);
                return (k - 1, k, (t - lo) / (hi - lo));
            }
        }
        (s.len() - 1, s.len() - 1, 0.0)
    }
}

/// Cubic Lagrange weights of the four samples `b .. b + 3` at `b + t`, `t ∈ [0, 3]`.
pub fn lagrange(t: f64) -> [f64; 4] {
    let (t1, t2, t3) = (t - 1.0, t - 2.0, t - 3.0);
    [
        -t1 * t2 * t3 / 6.0,
        t * t2 * t3 / 2.0,
        -t * t1 * t3 / 2.0,
        t * t1 * t2 / 6.0,
    ]
}

/// The interpolation stencil of fractional sample `u` in a pattern of `n` samples (`n ≥ 4`):
/// the first of its four samples and the position inside it, `u − b ∈ [0, 3]`.
pub fn stencil(u: f64, n: usize) -> (usize, f64) {
    let last = n.saturating_sub(4);
    let j = libm::floor(u).max(0.0) as usize;
    let b = j.saturating_sub(1).min(last);
    (b, u - b as f64)
}

/// Adds `w ×` a family's channels at fractional sample `u` to `out` from its four samples `raw`
/// (the stencil's, [`stencil`]) at `t`, and the reference ZMP's cart-table term for an
/// acceleration scaled by `r2 = r_f²` ([`PaceMix::zmp_k`] per second difference).
pub fn add_interpolated(
    raw: &[[f64; CHANNELS]; 4],
    t: f64,
    w: f64,
    r2: f64,
    zmp_k: f64,
    out: &mut [f64; CHANNELS],
) {
    let l = lagrange(t);
    for (c, o) in out.iter_mut().enumerate() {
        *o += w * (l[0] * raw[0][c] + l[1] * raw[1][c] + l[2] * raw[2][c] + l[3] * raw[3][c]);
    }
    // The cubic's second derivative is linear between its centred second differences at
    // samples b + 1 and b + 2 (exact for a cubic).
    for (tc, zc) in [
        (channel::TORSO_X, channel::ZMP_X),
        (channel::TORSO_Y, channel::ZMP_Y),
    ] {
        let d1 = raw[0][tc] - 2.0 * raw[1][tc] + raw[2][tc];
        let d2 = raw[1][tc] - 2.0 * raw[2][tc] + raw[3][tc];
        let acc = d1 + (t - 1.0) * (d2 - d1);
        out[zc] -= w * zmp_k * acc * (r2 - 1.0);
    }
}

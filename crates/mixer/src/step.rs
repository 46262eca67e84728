//! A mixed step, ready to play: the mixtures, the foot that swings, and where the step stands in
//! the world. Sampling it mixes the library's channels, mirrors right-foot steps (Section 6.2)
//! and places the result on the stance sole.

use gaitmix_core::library::{CHANNELS, channel};
use gaitmix_core::model::Side;

use gaitmix_core::pose::{BodyReference, GroundPose};

use crate::footprint::Footprint;
use crate::mix::{Edge, Mix, Patterns};
use crate::pace::{PaceMix, add_interpolated, stencil};

/// What a step is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepKind {
    /// First step, from rest.
    Start,
    /// Continuous walking.
    Normal,
    /// Last step, to rest.
    Stop,
    /// Start of turning (Section 6.2).
    StartTurn,
    /// Regular turning.
    RegularTurn,
    /// End of turning.
    EndTurn,
}

impl StepKind {
    /// Every kind, in the order above.
    pub const ALL: [StepKind; 6] = [
        StepKind::Start,
        StepKind::Normal,
        StepKind::Stop,
        StepKind::StartTurn,
        StepKind::RegularTurn,
        StepKind::EndTurn,
    ];
}

/// A mixed step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// Kind.
    pub kind: StepKind,
    /// The swing foot.
    pub swing: Side,
    /// World pose of the stance sole.
    pub stance: GroundPose,
    /// Sine and cosine of the stance sole's yaw (computed once per step).
    pub stance_sc: [f64; 2],
    /// Mixture for the x channels (torso x, swing x, ZMP x) and the shared vertical and
    /// rotational channels.
    pub x_mix: Mix,
    /// Mixture of the y-z patterns (sideward), for the perpendicular mixture of Section 5.2.
    /// Equal to `x_mix` for turning steps.
    pub y_mix: Mix,
    /// The in-place pattern of the group (`None` for turning steps). With it, every channel is
    /// `x_mix + y_mix − base`: the x-z mixture, plus what the sideward motion changes relative to
    /// stepping in place (and vice versa). The paper takes x from the x-z mixture and y from the
    /// y-z mixture only, which neglects the (small) coupling of the two through the legs' IK;
    /// the superposition keeps it, is exact at every pattern corner of both families, and is
    /// still a linear combination with weights summing to one, so Eqs. (3)–(6) hold.
    pub base: Option<u16>,
    /// Samples, both boundaries included.
    pub samples: usize,
    /// The swing sole at the start, relative to the stance sole (left-step frame: y outward).
    pub start: GroundPose,
    /// The swing sole at the end, relative to the stance sole (left-step frame).
    pub end: GroundPose,
    /// The footprint this step realises, in the command's convention.
    pub footprint: Footprint,
    /// The connection correction of a step that starts off the library's corners: from a
    /// turning angle between the library's ([`crate::turn`]) or after a step displaced onto its
    /// commanded footprint ([`crate::generator`]); `None` for every other step.
    pub correction: Option<Correction>,
    /// The mixture of two pace families of a step at another step time than the nominal
    /// library's ([`crate::pace`]); `None`: the nominal library's own timing.
    pub pace: Option<PaceMix>,
}

/// What a step that starts from a turning angle between the library's adds to its mixture so
/// that it starts exactly where the previous step ended (left-step frame of the step).
///
/// The torso gets `c(t) = δp·q(s) + δv·T·p(s)` with `s = t/T` over the step's duration `T`,
/// `q(s) = 1 − 10s³ + 15s⁴ − 6s⁵` and `p(s) = s − 6s³ + 8s⁴ − 3s⁵` (quintic Hermite: `c(0) = δp`,
/// `ċ(0) = δv`, `c̈(0) = 0`, and `c`, `ċ`, `c̈` zero at the end): the step ends as its mixture
/// does. The reference ZMP gets `c − (z_c/g) c̈`, the cart-table ZMP of the added motion
/// (ref. \[7\]), so the reference stays consistent with the torso. The swing sole keeps `δf`
/// while it stands (the previous step put it there) and loses it as `q` between lift-off and
/// touchdown, so it lands on the mixture's footprint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Correction {
    /// Torso position offset at the start, m (x, y).
    pub torso: [f64; 2],
    /// Torso velocity offset at the start times the step's duration, m (x, y).
    pub torso_vt: [f64; 2],
    /// Swing sole position offset at the start, m (x, y).
    pub swing: [f64; 2],
    /// `z_c / (g T²)`, dimensionless per sample normalisation (see the type's docs).
    pub zmp_k: f64,
    /// Last sample with the swing sole on the ground before lift-off.
    pub lift: usize,
    /// First sample with the swing sole on the ground after touchdown.
    pub land: usize,
}

/// The quintic fade `q(s)` of [`Correction`] and its second derivative.
fn fade(s: f64) -> (f64, f64) {
    let s = s.clamp(0.0, 1.0);
    let s2 = s * s;
    let s3 = s2 * s;
    (
        1.0 - 10.0 * s3 + 15.0 * s3 * s - 6.0 * s3 * s2,
        -60.0 * s + 180.0 * s2 - 120.0 * s3,
    )
}

/// The quintic `p(s)` of [`Correction`] and its second derivative.
fn ramp(s: f64) -> (f64, f64) {
    let s = s.clamp(0.0, 1.0);
    let s2 = s * s;
    let s3 = s2 * s;
    (
        s - 6.0 * s3 + 8.0 * s3 * s - 3.0 * s3 * s2,
        -36.0 * s + 96.0 * s2 - 60.0 * s3,
    )
}

impl Correction {
    /// Adds the correction at sample `i` of a step of `samples` samples to its channels.
    pub fn apply(&self, i: usize, samples: usize, v: &mut [f64; CHANNELS]) {
        let n = samples.saturating_sub(1).max(1) as f64;
        let s = i as f64 / n;
        let (q, q2) = fade(s);
        let (p, p2) = ramp(s);
        let tx = [channel::TORSO_X, channel::TORSO_Y];
        let zx = [channel::ZMP_X, channel::ZMP_Y];
        let sx = [channel::SWING_X, channel::SWING_Y];
        let f = if i <= self.lift {
            1.0
        } else if i >= self.land {
            0.0
        } else {
            fade((i - self.lift) as f64 / (self.land - self.lift) as f64).0
        };
        for a in 0..2 {
            let c = self.torso[a] * q + self.torso_vt[a] * p;
            let c2 = self.torso[a] * q2 + self.torso_vt[a] * p2;
            v[tx[a]] += c;
            v[zx[a]] += c - self.zmp_k * c2;
            v[sx[a]] += self.swing[a] * f;
        }
    }
}

impl Step {
    /// The mixed channels of sample `i` in the step's own frame (stance sole, left-step frame).
    pub fn local(&self, p: &Patterns, i: usize) -> [f64; CHANNELS] {
        let mut v = match &self.pace {
            None => self.family(p, p.paces.nominal, i),
            Some(m) => self.paced(p, m, i),
        };
        if let Some(c) = &self.correction {
            c.apply(i, self.samples, &mut v);
        }
        v
    }

    /// [`local`](Self::local) at the three samples at one end of the step (samples 0, 1, 2,
    /// or `n − 1`, `n − 2`, `n − 3` at the tail), read from the patterns'
    /// [`Edges`](crate::mix::Edges) table instead of the library: the torso's and the swing
    /// sole's horizontal channels at the start, the torso's at the end (every other channel
    /// 0), the same sums in the same order as `local`'s and so the same values to the bit.
    /// Planning a step reads only these (the connection correction at the start, the torso
    /// state at the end). `None` where the table does not hold them: a step between pace
    /// families, one shorter than three samples, or patterns of another length than the step.
    pub fn local_at_end(&self, p: &Patterns, at: Edge) -> Option<[[f64; CHANNELS]; 3]> {
        let n = self.samples;
        if self.pace.is_some() || n < 3 {
            return None;
        }
        let mut v = [[0.0; CHANNELS]; 3];
        let mut ok = p.accumulate_edge(&self.x_mix, at, n, 1.0, &mut v);
        if let Some(b) = self.base {
            ok = ok
                && p.accumulate_edge(&self.y_mix, at, n, 1.0, &mut v)
                && p.accumulate_edge(&Mix::single(b), at, n, -1.0, &mut v);
        }
        if !ok {
            return None;
        }
        if let Some(c) = &self.correction {
            for (k, v) in v.iter_mut().enumerate() {
                let i = match at {
                    Edge::Head => k,
                    Edge::Tail => n - 1 - k,
                };
                c.apply(i, n, v);
            }
        }
        Some(v)
    }

    /// The mixed channels of sample `i` of pace family `f`, without the correction.
    fn family(&self, p: &Patterns, f: usize, i: usize) -> [f64; CHANNELS] {
        let mut v = [0.0; CHANNELS];
        p.accumulate_in(f, &self.x_mix, i, 1.0, &mut v);
        if let Some(b) = self.base {
            p.accumulate_in(f, &self.y_mix, i, 1.0, &mut v);
            p.accumulate_in(f, &Mix::single(b), i, -1.0, &mut v);
        }
        v
    }

    /// Sample `i` of a step between two pace families: each at the same phase of its own
    /// duration, mixed (see [`crate::pace`]).
    fn paced(&self, p: &Patterns, m: &PaceMix, i: usize) -> [f64; CHANNELS] {
        let mut v = [0.0; CHANNELS];
        let n1 = self.samples.saturating_sub(1).max(1);
        for (f, w) in [(m.lo, 1.0 - m.a), (m.hi, m.a)] {
            let f = usize::from(f);
            if w == 0.0 {
                continue;
            }
            let nf = p.family_samples(f, &self.x_mix);
            if nf == self.samples || nf < 4 {
                // A family at the step's own duration: its samples as they are.
                let x = self.family(p, f, i);
                for (o, x) in v.iter_mut().zip(x) {
                    *o += w * x;
                }
                continue;
            }
            // Phase i / (N − 1) of the step, in the family's samples (exact at both ends).
            let u = (i * (nf - 1)) as f64 / n1 as f64;
            let (b, t) = stencil(u, nf);
            let raw = [
                self.family(p, f, b),
                self.family(p, f, b + 1),
                self.family(p, f, b + 2),
                self.family(p, f, b + 3),
            ];
            let r = (nf - 1) as f64 / n1 as f64;
            add_interpolated(&raw, t, w, r * r, m.zmp_k, &mut v);
        }
        v
    }

    /// Sample `i` (`0 ..= samples − 1`) in the world.
    pub fn sample(&self, p: &Patterns, i: usize) -> BodyReference {
        let v = self.local(p, i);
        // Right-foot steps are the mirror images of left-foot patterns (y → −y, yaw → −yaw).
        let m = match self.swing {
            Side::Left => 1.0,
            Side::Right => -1.0,
        };
        let s = &self.stance;
        let sc = self.stance_sc;
        let place = |x: f64, y: f64, z: f64, yaw: f64| {
            let w = s.compose_sc(sc, x, m * y, m * yaw);
            w.at_height(z)
        };
        let torso = place(
            v[channel::TORSO_X],
            v[channel::TORSO_Y],
            v[channel::TORSO_Z],
            v[channel::TORSO_YAW],
        );
        let swing = place(
            v[channel::SWING_X],
            v[channel::SWING_Y],
            v[channel::SWING_Z],
            v[channel::SWING_YAW],
        );
        let stance = s.at_height(0.0);
        let z = s.compose_sc(sc, v[channel::ZMP_X], m * v[channel::ZMP_Y], 0.0);
        let (left, right) = match self.swing {
            Side::Left => (swing, stance),
            Side::Right => (stance, swing),
        };
        BodyReference {
            torso,
            left,
            right,
            zmp: [z.x, z.y],
            single_support: v[channel::SWING_Z] > 0.0,
        }
    }

    /// The first sample at or after `from` where the swing sole is back on the ground after
    /// being in the air (its height channel, read every `stride` samples, then sample by sample
    /// back to the exact one); `None` when it does not touch down again before the step ends.
    pub fn touchdown(&self, p: &Patterns, from: usize, stride: usize) -> Option<usize> {
        let air = |i: usize| self.local(p, i)[channel::SWING_Z] > 0.0;
        let last = self.samples.checked_sub(1)?;
        let stride = stride.max(1);
        let mut lifted = false;
        let mut i = from;
        while i <= last {
            let up = air(i);
            if lifted && !up {
                // Back sample by sample to the first one on the ground.
                let mut k = i;
                while k > from && !air(k - 1) {
                    k -= 1;
                }
                return Some(k);
            }
            lifted |= up;
            i += stride;
        }
        None
    }

    /// Duration, s.
    pub fn duration(&self, dt: f64) -> f64 {
        (self.samples - 1) as f64 * dt
    }

    /// World pose where the swing sole lands.
    pub fn landing(&self) -> GroundPose {
        let m = match self.swing {
            Side::Left => 1.0,
            Side::Right => -1.0,
        };
        self.stance
            .compose(self.end.x, m * self.end.y, m * self.end.yaw)
    }
}

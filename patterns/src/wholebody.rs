//! The whole-body evaluation of a motion, the one copy every part of gaitmix uses (the pattern
//! builder's correction loop, `gaitmix run`, `gaitmix verify`, the tests): legs by IK at every
//! sample, the links by forward kinematics, the whole-body ZMP of Eq. (1)–(2) at every interior
//! sample, against the motion's reference ZMP, with the margins the library reports. The links
//! outside the legs hold their nominal angles and so move as one rigid body with the torso:
//! they are summed as that body (`gaitmix_core::kinematics::lumped_outside_legs`).
//!
//! A motion is a sequence of [`BodyReference`]s at a fixed period: the planned torso and soles
//! and the reference ZMP, as the sequence manager sends them. The legs' IK starts each sample
//! from the previous sample's solution ([`Seed::Current`]), which keeps a numerical solver on one
//! branch; the joints outside the legs hold their nominal angles. A sole counts as on the ground
//! at `z ≤` [`gaitmix_core::pose::ON_GROUND_M`].
//!
//! A pattern is stored as channels in its stance-sole frame ([`Motion`]); [`evaluate_motion`]
//! evaluates one with ghost samples beyond both ends ([`with_ghosts`]), so its boundary samples
//! are evaluated too.

use gaitmix_core::kinematics::{
    FkError, JointCache, LinkPoses, forward_kinematics_of, lumped_outside_legs, mass_carriers,
};
use gaitmix_core::model::{JointKind, RobotModel, Side};
use gaitmix_core::pose::{BodyReference, LevelPose};
use gaitmix_core::posture::{LegsError, Seed, fill_nominal, solve_legs};
use gaitmix_core::support::SupportPolygon;
use gaitmix_core::zmp::{ZmpError, ZmpTrack};
use nalgebra::{Isometry3, Vector2};

/// Link poses of a model of the default capacity.
pub type Poses = LinkPoses<{ gaitmix_core::DEFAULT_CAPACITY }>;

/// Why a motion cannot be evaluated.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum EvalError {
    /// A sample has no leg solution.
    #[error("sample {sample}: {error}")]
    Legs {
        /// Sample index.
        sample: usize,
        /// Which leg, and why.
        error: LegsError,
    },
    /// Forward kinematics failed at a sample.
    #[error("sample {sample}: forward kinematics: {error}")]
    Fk {
        /// Sample index.
        sample: usize,
        /// Why.
        error: FkError,
    },
    /// The whole-body ZMP does not exist at a sample.
    #[error("sample {sample}: {error}")]
    Zmp {
        /// Sample index.
        sample: usize,
        /// Why.
        error: ZmpError,
    },
}

/// Whole-body figures of a motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Whole-body ZMP (x, y) of every sample; the first and the last copy the reference.
    pub zmp: Vec<[f64; 2]>,
    /// Euclidean ground-plane error of every sample, m (0 at both ends).
    pub error: Vec<f64>,
    /// Mean Euclidean error over the interior samples, m.
    pub avg: f64,
    /// Mean |error x| over the interior samples, m.
    pub avg_x: f64,
    /// Mean |error y| over the interior samples, m.
    pub avg_y: f64,
    /// Largest Euclidean error, m.
    pub max: f64,
    /// Smallest margin of the whole-body ZMP to the edge of the support polygon of the soles on
    /// the ground, m (negative: outside; −∞ at a sample with no sole on the ground).
    pub min_zmp_margin: f64,
    /// Smallest margin of any leg joint to its limit over every sample, rad.
    pub min_joint_margin: f64,
    /// The joint vector of every sample.
    pub q: Vec<Vec<f64>>,
}

/// The joint vector of every sample: legs by IK, the other joints nominal.
pub fn joint_vectors(
    model: &RobotModel,
    samples: &[BodyReference],
) -> Result<Vec<Vec<f64>>, EvalError> {
    let mut q = vec![0.0; model.n_q()];
    fill_nominal(model, &mut q);
    let mut seed = Seed::KneeBent;
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(samples.len());
    for (i, s) in samples.iter().enumerate() {
        let soles = [s.left.iso(), s.right.iso()];
        // The numerical IK starts from the last two solutions extrapolated (the joints outside
        // the legs stay exactly nominal: 2a - a = a): the seed is off by the joints'
        // acceleration times dt² rather than their velocity times dt, and about half the
        // solves converge in one Newton step instead of two.
        if let [.., a, b] = out.as_slice() {
            for (v, (a, b)) in q.iter_mut().zip(a.iter().zip(b)) {
                *v = 2.0 * b - a;
            }
        }
        solve_legs(model, &s.torso.iso(), [&soles[0], &soles[1]], seed, &mut q)
            .map_err(|error| EvalError::Legs { sample: i, error })?;
        seed = Seed::Current;
        out.push(q.clone());
    }
    Ok(out)
}

/// Evaluates `samples` taken every `dt` seconds.
pub fn evaluate(
    model: &RobotModel,
    samples: &[BodyReference],
    dt: f64,
) -> Result<Evaluation, EvalError> {
    let q = joint_vectors(model, samples)?;
    let n = samples.len();
    let mut zmp: Vec<[f64; 2]> = samples.iter().map(|s| s.zmp).collect();
    let mut error = vec![0.0; n];
    let (mut sum, mut sx, mut sy, mut max) = (0.0, 0.0, 0.0, 0.0f64);
    let mut min_margin = f64::INFINITY;
    // The link poses sample after sample into the ZMP's sliding window (bit for bit
    // `zmp_of_poses` of each three samples). Errors come as from the poses of every sample
    // first, then the ZMP: a forward-kinematics failure anywhere before the first sample
    // without a ZMP.
    let mut track = ZmpTrack::new(dt);
    let mut zmp_error: Option<EvalError> = None;
    let mut lp = Poses::default();
    // The joints outside the legs hold their nominal angles: those links are one rigid body
    // with the torso, summed once (`lumped_outside_legs`). Only the links the ZMP sums over
    // (and those on their way from the torso) are posed: the window reads no other.
    let bodies = lumped_outside_legs(model);
    let needed = mass_carriers(&bodies);
    let mut joints = JointCache::default();
    for (k, (s, qk)) in samples.iter().zip(&q).enumerate() {
        forward_kinematics_of(&bodies, &s.torso.iso(), qk, &needed, &mut joints, &mut lp)
            .map_err(|error| EvalError::Fk { sample: k, error })?;
        if zmp_error.is_some() {
            continue;
        }
        let p = match &mut track {
            Ok(track) => match track.push(&bodies, &lp.poses[..]) {
                None => continue,
                Some(p) => p,
            },
            // A bad period: no ZMP at the first interior sample (if there is one).
            Err(e) => {
                if n >= 3 {
                    zmp_error = Some(EvalError::Zmp {
                        sample: 1,
                        error: *e,
                    });
                }
                continue;
            }
        };
        let i = k - 1;
        let p = match p {
            Ok(p) => p,
            Err(error) => {
                zmp_error = Some(EvalError::Zmp { sample: i, error });
                continue;
            }
        };
        zmp[i] = [p.x, p.y];
        let s = &samples[i];
        let (ex, ey) = (p.x - s.zmp[0], p.y - s.zmp[1]);
        let e = (ex * ex + ey * ey).sqrt();
        error[i] = e;
        sum += e;
        sx += ex.abs();
        sy += ey.abs();
        max = max.max(e);
        min_margin = min_margin.min(support_margin(model, s, p));
    }
    if let Some(e) = zmp_error {
        return Err(e);
    }
    let m = n.saturating_sub(2).max(1) as f64;
    Ok(Evaluation {
        zmp,
        error,
        avg: sum / m,
        avg_x: sx / m,
        avg_y: sy / m,
        max,
        min_zmp_margin: min_margin,
        min_joint_margin: joint_margin(model, &q),
        q,
    })
}

/// Margin of `p` to the support polygon of the soles of `s` on the ground, m (−∞ with none).
pub(crate) fn support_margin(model: &RobotModel, s: &BodyReference, p: Vector2<f64>) -> f64 {
    let mut soles: [(Side, Isometry3<f64>); 2] = [(Side::Left, Isometry3::identity()); 2];
    let mut k = 0;
    for side in Side::BOTH {
        if s.on_ground(side) {
            let sole = s.sole(side);
            soles[k] = (side, LevelPose { z: 0.0, ..*sole }.iso());
            k += 1;
        }
    }
    SupportPolygon::from_soles(&model.params.sole, &soles[..k])
        .map_or(f64::NEG_INFINITY, |poly| poly.margin(&p))
}

/// Smallest distance of any leg joint to a limit over the joint vectors `q`, rad (the other
/// joints hold the nominal posture, which the loader checks against their limits).
fn joint_margin(model: &RobotModel, q: &[Vec<f64>]) -> f64 {
    let mut min = f64::INFINITY;
    let legs = Side::BOTH.iter().flat_map(|s| model.leg(*s).links);
    for l in legs.map(|i| model.link(i)) {
        if let (Some(k), JointKind::Revolute { lower, upper, .. }) = (l.q_index, l.joint) {
            for qi in q {
                min = min.min((qi[k] - lower).min(upper - qi[k]));
            }
        }
    }
    min
}

/// The ten channels of a pattern, one value per sample, in the stance-sole frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// Sample period, s.
    pub dt: f64,
    /// Torso x, y, z (m) and yaw (rad).
    pub torso: [Vec<f64>; 4],
    /// Swing (left) sole x, y, z (m) and yaw (rad); the stance (right) sole is the origin.
    pub swing: [Vec<f64>; 4],
    /// Reference ZMP x, y, m.
    pub zmp: [Vec<f64>; 2],
}

/// Number of channels in [`Motion::channels`] order.
pub const CHANNELS: usize = 10;

impl Motion {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.torso[0].len()
    }

    /// True when the motion has no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The channels in storage order: torso x, y, z, yaw, swing x, y, z, yaw, ZMP x, y.
    pub fn channels(&self) -> [&Vec<f64>; CHANNELS] {
        [
            &self.torso[0],
            &self.torso[1],
            &self.torso[2],
            &self.torso[3],
            &self.swing[0],
            &self.swing[1],
            &self.swing[2],
            &self.swing[3],
            &self.zmp[0],
            &self.zmp[1],
        ]
    }

    /// Sample `i` as a body reference in the stance-sole frame: the left sole swings, the right
    /// sole is the origin.
    pub fn reference(&self, i: usize) -> BodyReference {
        let swing_z = self.swing[2][i];
        BodyReference {
            torso: LevelPose::new(
                self.torso[0][i],
                self.torso[1][i],
                self.torso[2][i],
                self.torso[3][i],
            ),
            left: LevelPose::new(
                self.swing[0][i],
                self.swing[1][i],
                swing_z,
                self.swing[3][i],
            ),
            right: LevelPose::default(),
            zmp: [self.zmp[0][i], self.zmp[1][i]],
            single_support: swing_z > gaitmix_core::pose::ON_GROUND_M,
        }
    }

    /// Every sample as a body reference ([`Motion::reference`]).
    pub fn references(&self) -> Vec<BodyReference> {
        (0..self.len()).map(|i| self.reference(i)).collect()
    }
}

/// The motion extended by one ghost sample at each end: the continuation of a connecting
/// boundary with the boundary velocity and the extra accelerations `acc[start|end][axis]`
/// (`x_{−1} = 2 x_0 − x_1 + Δt² a`), or standing still at a rest boundary.
pub fn with_ghosts(m: &Motion, acc: &[[f64; 2]; 2], rest: [bool; 2]) -> Motion {
    let n = m.len();
    let dt2 = m.dt * m.dt;
    let ext = |c: &Vec<f64>, axis: Option<usize>| -> Vec<f64> {
        let a = |b: usize| axis.map_or(0.0, |k| acc[b][k]);
        let first = if rest[0] {
            c[0]
        } else {
            2.0 * c[0] - c[1] + dt2 * a(0)
        };
        let last = if rest[1] {
            c[n - 1]
        } else {
            2.0 * c[n - 1] - c[n - 2] + dt2 * a(1)
        };
        let mut v = Vec::with_capacity(n + 2);
        v.push(first);
        v.extend_from_slice(c);
        v.push(last);
        v
    };
    Motion {
        dt: m.dt,
        torso: [
            ext(&m.torso[0], Some(0)),
            ext(&m.torso[1], Some(1)),
            ext(&m.torso[2], None),
            ext(&m.torso[3], None),
        ],
        swing: [
            ext(&m.swing[0], None),
            ext(&m.swing[1], None),
            ext(&m.swing[2], None),
            ext(&m.swing[3], None),
        ],
        zmp: [ext(&m.zmp[0], None), ext(&m.zmp[1], None)],
    }
}

/// Evaluates a pattern at every sample, the two boundary samples included (through
/// [`with_ghosts`]; the joint margin counts the ghost samples too).
pub fn evaluate_motion(
    model: &RobotModel,
    motion: &Motion,
    acc: &[[f64; 2]; 2],
    rest: [bool; 2],
) -> Result<Evaluation, EvalError> {
    let g = with_ghosts(motion, acc, rest);
    let mut e = evaluate(model, &g.references(), g.dt)?;
    // Without the ghosts: sample i of the motion is sample i + 1 of the evaluation.
    let n = motion.len();
    e.zmp = e.zmp[1..=n].to_vec();
    e.error = e.error[1..=n].to_vec();
    e.q = e.q[1..=n].to_vec();
    Ok(e)
}

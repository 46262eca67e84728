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
    FkError, JointCache, LinkList, LinkPoses, forward_kinematics_along, lumped_outside_legs,
    mass_carriers,
};
use gaitmix_core::model::{JointKind, RobotModel, Side};
use gaitmix_core::pose::{BodyReference, LevelPose};
use gaitmix_core::posture::{LegsError, Seed, fill_nominal, solve_legs};
use gaitmix_core::support::{SupportEdges, SupportPolygon};
use gaitmix_core::zmp::{ZmpError, ZmpTrack};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector2};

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
    let mut ev = Evaluator::new(model);
    ev.prepare(samples.len());
    for (k, s) in samples.iter().enumerate() {
        let torso = ev.torso_iso(k, &s.torso);
        ev.solve_joints(k, s, &torso)?;
    }
    Ok(ev.rows(0..samples.len()))
}

/// Evaluates `samples` taken every `dt` seconds.
pub fn evaluate(
    model: &RobotModel,
    samples: &[BodyReference],
    dt: f64,
) -> Result<Evaluation, EvalError> {
    Evaluator::new(model).evaluate(samples, dt)
}

/// The sums over the interior samples of one evaluation ([`Evaluator::run`]).
#[derive(Clone, Copy, Debug)]
struct Sums {
    /// Σ Euclidean error.
    sum: f64,
    /// Σ |error x|.
    sx: f64,
    /// Σ |error y|.
    sy: f64,
    /// Largest Euclidean error.
    max: f64,
}

/// What [`Evaluator::track_motion`] found.
#[derive(Clone, Copy, Debug)]
pub struct Tracked {
    /// Mean Euclidean error over the interior samples, m ([`Evaluation::avg`]).
    pub avg: f64,
    /// The sums of the errors.
    sums: Sums,
}

/// The exact bits of the soles of a sample (left, right): equal bits are the same soles, whose
/// isometries, support polygon and IK targets are the same to the bit.
fn sole_bits(s: &BodyReference) -> [u64; 8] {
    let (l, r) = (&s.left, &s.right);
    [l.x, l.y, l.z, l.yaw, r.x, r.y, r.z, r.yaw].map(f64::to_bits)
}

/// What an [`Evaluator`] keeps of the soles of one sample between evaluations: the soles do not
/// move while the correction loop moves the torso, nor while the reshaping searches move the ZMP.
#[derive(Clone, Copy, Debug)]
struct SoleSlot {
    /// The soles' bits ([`sole_bits`]) this slot holds.
    key: [u64; 8],
    /// Their poses (`LevelPose::iso`), left and right.
    iso: [Isometry3<f64>; 2],
}

/// The whole-body evaluation of motions of one robot, with what stays the same from one
/// evaluation to the next computed once: the lumped model of the bodies the ZMP sums over
/// ([`lumped_outside_legs`]), and, per sample, the soles' poses and support polygons and the
/// torso's orientation (the correction loop of the pattern builder moves only the torso's
/// x and y). Each is kept with the exact bits of the pose it was computed from and computed
/// again for any other: an evaluation gives to the bit what [`evaluate`] gives. The buffers of
/// the joint vectors and the ZMP are reused, so an evaluation allocates nothing of its own.
#[derive(Clone, Debug)]
pub struct Evaluator<'m> {
    model: &'m RobotModel,
    /// The links outside the legs summed as one rigid body with the torso.
    bodies: RobotModel,
    /// A leg is solved numerically, from a seed (the other, analytic solver takes none).
    seeded: bool,
    /// The links the ZMP reads and those on their way from the torso ([`mass_carriers`]).
    needed: LinkList<{ gaitmix_core::DEFAULT_CAPACITY }>,
    /// Transforms of the joints at their last angles ([`JointCache`]).
    joints: JointCache<{ gaitmix_core::DEFAULT_CAPACITY }>,
    /// Link poses of the current sample.
    lp: Poses,
    /// The ZMP's sliding window, restarted for each motion.
    track: ZmpTrack<{ gaitmix_core::DEFAULT_CAPACITY }>,
    /// The working joint vector (the last solution).
    work: Vec<f64>,
    /// Joint vectors of the samples, `n_q` each, one after the other.
    q: Vec<f64>,
    /// Whole-body ZMP of every sample (the ends copy the reference).
    zmp: Vec<[f64; 2]>,
    /// Euclidean error of every sample.
    error: Vec<f64>,
    /// Per sample: the torso's yaw bits and its orientation.
    torso: Vec<Option<(u64, UnitQuaternion<f64>)>>,
    /// Per sample: the soles.
    soles: Vec<Option<SoleSlot>>,
    /// Per sample: the edges of the support polygon of the soles of its slot once a margin
    /// asked for them; `Some(None)`: no polygon (no sole on the ground, or a degenerate one).
    /// Apart from the slots, which every sample reads.
    support: Vec<Option<Option<SupportEdges>>>,
    /// Body references of a motion with its ghost samples ([`Evaluator::evaluate_motion`]).
    refs: Vec<BodyReference>,
}

impl<'m> Evaluator<'m> {
    /// An evaluator for motions of `model`.
    pub fn new(model: &'m RobotModel) -> Self {
        let bodies = lumped_outside_legs(model);
        let needed = LinkList::of(&bodies, &mass_carriers(&bodies));
        Evaluator {
            model,
            seeded: Side::BOTH.iter().any(|&s| model.leg(s).analytic.is_none()),
            bodies,
            needed,
            joints: JointCache::default(),
            lp: Poses::default(),
            track: ZmpTrack::default(),
            work: Vec::new(),
            q: Vec::new(),
            zmp: Vec::new(),
            error: Vec::new(),
            torso: Vec::new(),
            soles: Vec::new(),
            support: Vec::new(),
            refs: Vec::new(),
        }
    }

    /// The model it evaluates motions of.
    pub fn model(&self) -> &'m RobotModel {
        self.model
    }

    /// Evaluates `samples` taken every `dt` seconds ([`evaluate`]).
    pub fn evaluate(
        &mut self,
        samples: &[BodyReference],
        dt: f64,
    ) -> Result<Evaluation, EvalError> {
        let sums = self.run(samples, dt)?;
        Ok(self.figures(samples, sums, 0..samples.len()))
    }

    /// Evaluates a pattern at every sample, the two boundary samples included
    /// ([`evaluate_motion`]).
    pub fn evaluate_motion(
        &mut self,
        motion: &Motion,
        acc: &[[f64; 2]; 2],
        rest: [bool; 2],
    ) -> Result<Evaluation, EvalError> {
        let refs = self.ghost_references(motion, acc, rest);
        let r = self
            .run(&refs, motion.dt)
            .map(|sums| self.figures(&refs, sums, 1..motion.len() + 1));
        self.refs = refs;
        r
    }

    /// The whole-body ZMP of `motion` as [`Evaluator::evaluate_motion`] evaluates it, without the
    /// figures only a final evaluation needs (the margins, the joint vectors): the ZMP of every
    /// sample in [`Evaluator::motion_zmp`], the mean error in [`Tracked::avg`], the rest of
    /// [`Evaluator::evaluate_motion`]'s answer from [`Evaluator::figures_of`].
    pub fn track_motion(
        &mut self,
        motion: &Motion,
        acc: &[[f64; 2]; 2],
        rest: [bool; 2],
    ) -> Result<Tracked, EvalError> {
        let refs = self.ghost_references(motion, acc, rest);
        let r = self.run(&refs, motion.dt).map(|sums| {
            let m = refs.len().saturating_sub(2).max(1) as f64;
            Tracked {
                avg: sums.sum / m,
                sums,
            }
        });
        self.refs = refs;
        r
    }

    /// The whole-body ZMP of every sample of the motion the last [`Evaluator::track_motion`]
    /// evaluated ([`Evaluation::zmp`] of [`Evaluator::evaluate_motion`]).
    pub fn motion_zmp(&self) -> &[[f64; 2]] {
        let n = self.zmp.len().saturating_sub(2);
        &self.zmp[1.min(self.zmp.len())..1 + n]
    }

    /// [`Evaluator::evaluate_motion`] of the motion of `t`, which must be the last
    /// [`Evaluator::track_motion`] (nothing evaluated since).
    pub fn figures_of(&mut self, t: &Tracked) -> Evaluation {
        let refs = core::mem::take(&mut self.refs);
        let n = refs.len().saturating_sub(2);
        let e = self.figures(&refs, t.sums, 1..1 + n);
        self.refs = refs;
        e
    }

    /// Margin of `p` to the support polygon of the soles of `s` on the ground, m (−∞ with none),
    /// the polygon kept for sample `k`.
    pub fn support_margin(&mut self, k: usize, s: &BodyReference, p: Vector2<f64>) -> f64 {
        let model = self.model;
        self.sole_slot(k, s);
        let edges = self.support[k]
            .get_or_insert_with(|| support_polygon(model, s).map(|poly| poly.edges()));
        edges.as_ref().map_or(f64::NEG_INFINITY, |e| e.margin(&p))
    }

    /// The body references of `motion` with its ghost samples ([`with_ghosts`]), in the buffer
    /// of the last ones.
    fn ghost_references(
        &mut self,
        motion: &Motion,
        acc: &[[f64; 2]; 2],
        rest: [bool; 2],
    ) -> Vec<BodyReference> {
        let mut refs = core::mem::take(&mut self.refs);
        refs.clear();
        let n = motion.len();
        if n < 2 {
            // `with_ghosts` needs two samples; the general path says why not.
            refs.extend(with_ghosts(motion, acc, rest).references());
            return refs;
        }
        let dt2 = motion.dt * motion.dt;
        let channels = motion.channels();
        let mut ends = [[0.0; 2]; CHANNELS];
        for (c, (ch, end)) in channels.iter().zip(ends.iter_mut()).enumerate() {
            // The torso's x and y take the extra boundary accelerations.
            let axis = (c < 2).then_some(c);
            *end = ghost_ends(ch, dt2, acc, rest, axis);
        }
        refs.reserve(n + 2);
        for k in 0..n + 2 {
            let v = |c: usize| match k {
                0 => ends[c][0],
                _ if k == n + 1 => ends[c][1],
                _ => channels[c][k - 1],
            };
            refs.push(reference_of(core::array::from_fn(v)));
        }
        refs
    }

    /// Sizes the per-sample buffers for `n` samples and starts the joint vector from the
    /// nominal posture.
    fn prepare(&mut self, n: usize) {
        let nq = self.model.n_q();
        self.work.clear();
        self.work.resize(nq, 0.0);
        fill_nominal(self.model, &mut self.work);
        // Every row is written before it is read (a sample's IK before its poses).
        if self.q.len() < n * nq {
            self.q.resize(n * nq, 0.0);
        }
        if self.torso.len() < n {
            self.torso.resize(n, None);
        }
        if self.soles.len() < n {
            self.soles.resize(n, None);
            self.support.resize(n, None);
        }
    }

    /// The torso pose of sample `k` (`LevelPose::iso`), its orientation from the slot of `k`
    /// when the yaw is the one it holds.
    fn torso_iso(&mut self, k: usize, t: &LevelPose) -> Isometry3<f64> {
        let bits = t.yaw.to_bits();
        let rot = match self.torso[k] {
            Some((b, r)) if b == bits => r,
            _ => {
                let r = UnitQuaternion::from_euler_angles(0.0, 0.0, t.yaw);
                self.torso[k] = Some((bits, r));
                r
            }
        };
        Isometry3::from_parts(Translation3::new(t.x, t.y, t.z), rot)
    }

    /// The slot of sample `k` for the soles of `s`, filled again (and its support polygon
    /// forgotten) when it holds other soles.
    fn sole_slot(&mut self, k: usize, s: &BodyReference) -> &SoleSlot {
        let key = sole_bits(s);
        let slot = &mut self.soles[k];
        // Word by word, with no early exit (comparing the arrays calls memcmp).
        let same = |sl: &SoleSlot| sl.key.iter().zip(&key).fold(0, |d, (a, b)| d | (a ^ b)) == 0;
        if slot.as_ref().is_none_or(|sl| !same(sl)) {
            self.support[k] = None;
            *slot = None;
        }
        slot.get_or_insert_with(|| SoleSlot {
            key,
            iso: [s.left.iso(), s.right.iso()],
        })
    }

    /// The legs of sample `k` by IK with the torso at `torso`, into the joint vector of `k`
    /// (after [`Evaluator::prepare`], the samples in order).
    fn solve_joints(
        &mut self,
        k: usize,
        s: &BodyReference,
        torso: &Isometry3<f64>,
    ) -> Result<(), EvalError> {
        let nq = self.model.n_q();
        let soles = self.sole_slot(k, s).iso;
        // The numerical IK starts from the last two solutions extrapolated (the joints outside
        // the legs stay exactly nominal: 2a - a = a): the seed is off by the joints'
        // acceleration times dt² rather than their velocity times dt, and about half the
        // solves converge in one Newton step instead of two. The analytic IK reads no seed,
        // and the legs' angles it writes are all that would differ.
        if k >= 2 && self.seeded {
            let (a, b) = (
                &self.q[(k - 2) * nq..(k - 1) * nq],
                &self.q[(k - 1) * nq..k * nq],
            );
            for (v, (a, b)) in self.work.iter_mut().zip(a.iter().zip(b)) {
                *v = 2.0 * b - a;
            }
        }
        let seed = if k == 0 {
            Seed::KneeBent
        } else {
            Seed::Current
        };
        solve_legs(
            self.model,
            torso,
            [&soles[0], &soles[1]],
            seed,
            &mut self.work,
        )
        .map_err(|error| EvalError::Legs { sample: k, error })?;
        self.q[k * nq..(k + 1) * nq].copy_from_slice(&self.work);
        Ok(())
    }

    /// The joint vectors of the samples `range` as vectors.
    fn rows(&self, range: core::ops::Range<usize>) -> Vec<Vec<f64>> {
        let nq = self.model.n_q();
        range
            .map(|k| self.q[k * nq..(k + 1) * nq].to_vec())
            .collect()
    }

    /// One pass over `samples`: the legs by IK, the link poses, the whole-body ZMP into
    /// `zmp` and its error into `error`, the sums of the errors.
    ///
    /// The errors are those of [`evaluate`] as it has always reported them: an IK failure
    /// anywhere first, then a forward-kinematics failure anywhere, then the first sample
    /// without a ZMP; each sample's IK, poses and ZMP are computed in one go, so a failure of
    /// the poses or the ZMP lets the IK of the later samples go on (to find a failure there).
    fn run(&mut self, samples: &[BodyReference], dt: f64) -> Result<Sums, EvalError> {
        let n = samples.len();
        self.prepare(n);
        let nq = self.model.n_q();
        self.zmp.clear();
        self.zmp.extend(samples.iter().map(|s| s.zmp));
        self.error.clear();
        self.error.resize(n, 0.0);
        let mut sums = Sums {
            sum: 0.0,
            sx: 0.0,
            sy: 0.0,
            max: 0.0,
        };
        // The link poses sample after sample into the ZMP's sliding window (bit for bit
        // `zmp_of_poses` of each three samples).
        let started = self.track.restart(dt);
        let mut fk_error: Option<EvalError> = None;
        let mut zmp_error: Option<EvalError> = None;
        for (k, s) in samples.iter().enumerate() {
            let torso = self.torso_iso(k, &s.torso);
            self.solve_joints(k, s, &torso)?;
            if fk_error.is_some() {
                continue;
            }
            // The joints outside the legs hold their nominal angles: those links are one rigid
            // body with the torso, summed once (`lumped_outside_legs`). Only the links the ZMP
            // sums over (and those on their way from the torso) are posed: the window reads no
            // other.
            let qk = &self.q[k * nq..(k + 1) * nq];
            if let Err(error) = forward_kinematics_along(
                &self.bodies,
                &self.needed,
                &torso,
                qk,
                &mut self.joints,
                &mut self.lp,
            ) {
                fk_error = Some(EvalError::Fk { sample: k, error });
                continue;
            }
            if zmp_error.is_some() {
                continue;
            }
            let p = match &started {
                Ok(()) => match self.track.push(&self.bodies, &self.lp.poses[..]) {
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
            self.zmp[i] = [p.x, p.y];
            let s = &samples[i];
            let (ex, ey) = (p.x - s.zmp[0], p.y - s.zmp[1]);
            let e = (ex * ex + ey * ey).sqrt();
            self.error[i] = e;
            sums.sum += e;
            sums.sx += ex.abs();
            sums.sy += ey.abs();
            sums.max = sums.max.max(e);
        }
        if let Some(e) = fk_error.or(zmp_error) {
            return Err(e);
        }
        Ok(sums)
    }

    /// The figures of the last [`Evaluator::run`] over `samples`, its vectors cut to `keep`.
    fn figures(
        &mut self,
        samples: &[BodyReference],
        sums: Sums,
        keep: core::ops::Range<usize>,
    ) -> Evaluation {
        let n = samples.len();
        let mut min_margin = f64::INFINITY;
        for (i, s) in samples.iter().enumerate().take(n.saturating_sub(1)).skip(1) {
            let p = Vector2::new(self.zmp[i][0], self.zmp[i][1]);
            min_margin = min_margin.min(self.support_margin(i, s, p));
        }
        let m = n.saturating_sub(2).max(1) as f64;
        Evaluation {
            zmp: self.zmp[keep.clone()].to_vec(),
            error: self.error[keep.clone()].to_vec(),
            avg: sums.sum / m,
            avg_x: sums.sx / m,
            avg_y: sums.sy / m,
            max: sums.max,
            min_zmp_margin: min_margin,
            min_joint_margin: joint_margin(self.model, &self.q, n),
            q: self.rows(keep),
        }
    }
}

/// The support polygon of the soles of `s` on the ground (`None`: none on the ground, or no
/// area).
fn support_polygon(model: &RobotModel, s: &BodyReference) -> Option<SupportPolygon> {
    let mut soles: [(Side, Isometry3<f64>); 2] = [(Side::Left, Isometry3::identity()); 2];
    let mut k = 0;
    for side in Side::BOTH {
        if s.on_ground(side) {
            let sole = s.sole(side);
            soles[k] = (side, LevelPose { z: 0.0, ..*sole }.iso());
            k += 1;
        }
    }
    SupportPolygon::from_soles(&model.params.sole, &soles[..k]).ok()
}

/// Smallest distance of any leg joint to a limit over the `n` joint vectors `q` (one after the
/// other), rad (the other joints hold the nominal posture, which the loader checks against their
/// limits).
fn joint_margin(model: &RobotModel, q: &[f64], n: usize) -> f64 {
    let nq = model.n_q();
    let mut min = f64::INFINITY;
    let legs = Side::BOTH.iter().flat_map(|s| model.leg(*s).links);
    for l in legs.map(|i| model.link(i)) {
        if let (Some(k), JointKind::Revolute { lower, upper, .. }) = (l.q_index, l.joint) {
            for qi in q.chunks_exact(nq.max(1)).take(n) {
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
        reference_of(self.channels().map(|c| c[i]))
    }

    /// Every sample as a body reference ([`Motion::reference`]).
    pub fn references(&self) -> Vec<BodyReference> {
        (0..self.len()).map(|i| self.reference(i)).collect()
    }
}

/// One sample's ten channels (in [`Motion::channels`] order) as a body reference in the
/// stance-sole frame: the left sole swings, the right sole is the origin.
pub(crate) fn reference_of(v: [f64; CHANNELS]) -> BodyReference {
    let swing_z = v[6];
    BodyReference {
        torso: LevelPose::new(v[0], v[1], v[2], v[3]),
        left: LevelPose::new(v[4], v[5], swing_z, v[7]),
        right: LevelPose::default(),
        zmp: [v[8], v[9]],
        single_support: swing_z > gaitmix_core::pose::ON_GROUND_M,
    }
}

/// The ghost samples of channel `c` before its first and after its last sample ([`with_ghosts`]):
/// with the extra accelerations of `axis` (`None`: none), `dt2` the period squared.
fn ghost_ends(
    c: &[f64],
    dt2: f64,
    acc: &[[f64; 2]; 2],
    rest: [bool; 2],
    axis: Option<usize>,
) -> [f64; 2] {
    let n = c.len();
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
    [first, last]
}

/// The motion extended by one ghost sample at each end: the continuation of a connecting
/// boundary with the boundary velocity and the extra accelerations `acc[start|end][axis]`
/// (`x_{−1} = 2 x_0 − x_1 + Δt² a`), or standing still at a rest boundary.
pub fn with_ghosts(m: &Motion, acc: &[[f64; 2]; 2], rest: [bool; 2]) -> Motion {
    let dt2 = m.dt * m.dt;
    let ext = |c: &Vec<f64>, axis: Option<usize>| -> Vec<f64> {
        let [first, last] = ghost_ends(c, dt2, acc, rest, axis);
        let mut v = Vec::with_capacity(c.len() + 2);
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
    Evaluator::new(model).evaluate_motion(motion, acc, rest)
}

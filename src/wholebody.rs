//! Whole-body evaluation of a played motion: the samples the sequence manager sends to the
//! robot, legs by IK, every link by forward kinematics, the ZMP of Eq. (1)-(2) at every interior
//! sample, against the reference ZMP of the mixed motion.

use gaitmix_core::ik::{IkError, leg_ik};
use gaitmix_core::kinematics::{LinkPoses, forward_kinematics};
use gaitmix_core::model::{RobotModel, Side};
use gaitmix_core::posture::{KNEE_BENT_SEED, fill_nominal, set_leg};
use gaitmix_core::support::SupportPolygon;
use gaitmix_core::zmp::zmp_of_poses;
use gaitmix_mixer::step::{Pose, StepSample};
pub use gaitmix_patterns::wholebody::EvalError;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector2};

/// Isometry of a level pose.
pub fn iso(p: &Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p.x, p.y, p.z),
        UnitQuaternion::from_euler_angles(0.0, 0.0, p.yaw),
    )
}

/// Joint vectors of every sample (legs by IK, other joints nominal).
pub fn joint_vectors(
    model: &RobotModel,
    samples: &[StepSample],
) -> Result<Vec<Vec<f64>>, EvalError> {
    let mut q = vec![0.0; model.n_q()];
    fill_nominal(model, &mut q);
    let mut out = Vec::with_capacity(samples.len());
    for (i, s) in samples.iter().enumerate() {
        let torso = iso(&s.torso);
        for (side, sole) in [(Side::Left, &s.left), (Side::Right, &s.right)] {
            let (lq, _) =
                leg_ik(model, side, &torso, &iso(sole), &KNEE_BENT_SEED).map_err(|error| {
                    EvalError::Ik {
                        sample: i,
                        side,
                        error,
                    }
                })?;
            set_leg(model, side, &lq, &mut q);
        }
        out.push(q.clone());
    }
    Ok(out)
}

/// Whole-body figures of a played motion.
#[derive(Clone, Debug, PartialEq)]
pub struct WbEval {
    /// Whole-body ZMP of each interior sample (index 1 .. n-1; the ends copy the reference).
    pub zmp: Vec<[f64; 2]>,
    /// Per-sample Euclidean error, m (0 at the ends).
    pub error: Vec<f64>,
    /// Mean Euclidean error over the interior samples, m.
    pub avg: f64,
    /// Mean |error x|, m.
    pub avg_x: f64,
    /// Mean |error y|, m.
    pub avg_y: f64,
    /// Largest Euclidean error, m.
    pub max: f64,
    /// Smallest margin of the whole-body ZMP to the support polygon, m.
    pub min_margin: f64,
}

/// Evaluates samples taken every `dt` seconds.
pub fn evaluate(model: &RobotModel, samples: &[StepSample], dt: f64) -> Result<WbEval, EvalError> {
    let qs = joint_vectors(model, samples)?;
    let mut poses: Vec<LinkPoses<{ gaitmix_core::DEFAULT_CAPACITY }>> =
        Vec::with_capacity(samples.len());
    for (i, (s, q)) in samples.iter().zip(&qs).enumerate() {
        let mut lp = LinkPoses::default();
        forward_kinematics(model, &iso(&s.torso), q, &mut lp).map_err(|_| EvalError::Ik {
            sample: i,
            side: Side::Left,
            error: IkError::NotFinite,
        })?;
        poses.push(lp);
    }
    evaluate_poses(model, samples, &poses, dt)
}

/// [`evaluate`] from precomputed link poses.
pub fn evaluate_poses(
    model: &RobotModel,
    samples: &[StepSample],
    poses: &[LinkPoses<{ gaitmix_core::DEFAULT_CAPACITY }>],
    dt: f64,
) -> Result<WbEval, EvalError> {
    let n = samples.len();
    let mut zmp: Vec<[f64; 2]> = samples.iter().map(|s| s.zmp).collect();
    let mut error = vec![0.0; n];
    let (mut sum, mut sx, mut sy, mut max, mut min_margin) = (0.0, 0.0, 0.0, 0.0f64, f64::INFINITY);
    let rect = model.params.sole;
    for i in 1..n.saturating_sub(1) {
        let p = zmp_of_poses(
            model,
            [
                &poses[i - 1].poses[..],
                &poses[i].poses[..],
                &poses[i + 1].poses[..],
            ],
            dt,
        )
        .map_err(|error| EvalError::Zmp { sample: i, error })?;
        zmp[i] = [p.x, p.y];
        let (ex, ey) = (p.x - samples[i].zmp[0], p.y - samples[i].zmp[1]);
        let e = (ex * ex + ey * ey).sqrt();
        error[i] = e;
        sum += e;
        sx += ex.abs();
        sy += ey.abs();
        max = max.max(e);
        let s = &samples[i];
        let mut soles = Vec::with_capacity(2);
        if s.left.z <= 0.0 {
            soles.push((Side::Left, iso(&Pose { z: 0.0, ..s.left })));
        }
        if s.right.z <= 0.0 {
            soles.push((Side::Right, iso(&Pose { z: 0.0, ..s.right })));
        }
        if let Ok(poly) = SupportPolygon::from_soles(&rect, &soles) {
            min_margin = min_margin.min(poly.margin(&Vector2::new(p.x, p.y)));
        } else {
            min_margin = f64::NEG_INFINITY;
        }
    }
    let m = n.saturating_sub(2).max(1) as f64;
    Ok(WbEval {
        zmp,
        error,
        avg: sum / m,
        avg_x: sx / m,
        avg_y: sy / m,
        max,
        min_margin,
    })
}

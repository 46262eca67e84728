//! The whole-body evaluation of a pattern: legs by IK, every link by forward kinematics, the
//! whole-body ZMP of Eq. (1)–(2) at every interior sample, and the margins the library reports.

use gaitmix_core::ik::{IkError, leg_ik};
use gaitmix_core::kinematics::{LinkPoses, forward_kinematics};
use gaitmix_core::model::{JointKind, RobotModel, Side};
use gaitmix_core::posture::{KNEE_BENT_SEED, fill_nominal, set_leg};
use gaitmix_core::support::SupportPolygon;
use gaitmix_core::zmp::{ZmpError, zmp_of_poses};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector2};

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

    /// Torso pose at sample `i`.
    pub fn torso_pose(&self, i: usize) -> Isometry3<f64> {
        pose(
            self.torso[0][i],
            self.torso[1][i],
            self.torso[2][i],
            self.torso[3][i],
        )
    }

    /// Swing sole pose at sample `i`.
    pub fn swing_pose(&self, i: usize) -> Isometry3<f64> {
        pose(
            self.swing[0][i],
            self.swing[1][i],
            self.swing[2][i],
            self.swing[3][i],
        )
    }
}

/// Pose from position and yaw.
pub fn pose(x: f64, y: f64, z: f64, yaw: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
    )
}

/// Why a motion cannot be evaluated.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum EvalError {
    /// A sample has no leg solution.
    #[error("sample {sample}: {side:?} leg: {error}")]
    Ik {
        /// Sample index.
        sample: usize,
        /// Which leg.
        side: Side,
        /// Why.
        error: IkError,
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
    /// Whole-body ZMP x, y at each sample.
    pub zmp: [Vec<f64>; 2],
    /// Mean Euclidean ZMP error over the interior samples, m.
    pub avg_error: f64,
    /// Largest Euclidean ZMP error, m.
    pub max_error: f64,
    /// Smallest margin of the whole-body ZMP to the support polygon's edge, m.
    pub min_zmp_margin: f64,
    /// Smallest margin of any joint to its limit, rad.
    pub min_joint_margin: f64,
    /// The joint vector at every sample.
    pub q: Vec<Vec<f64>>,
}

/// Solves both legs at every sample and returns the link poses and joint vectors.
pub fn link_poses(
    model: &RobotModel,
    m: &Motion,
) -> Result<
    (
        Vec<LinkPoses<{ gaitmix_core::DEFAULT_CAPACITY }>>,
        Vec<Vec<f64>>,
    ),
    EvalError,
> {
    let n = m.len();
    let mut poses = Vec::with_capacity(n);
    let mut qs = Vec::with_capacity(n);
    let mut q = vec![0.0; model.n_q()];
    fill_nominal(model, &mut q);
    let mut seeds = [KNEE_BENT_SEED; 2];
    for i in 0..n {
        let torso = m.torso_pose(i);
        for side in Side::BOTH {
            let sole = match side {
                Side::Left => m.swing_pose(i),
                Side::Right => Isometry3::identity(),
            };
            let (leg_q, _) =
                leg_ik(model, side, &torso, &sole, &seeds[side.index()]).map_err(|error| {
                    EvalError::Ik {
                        sample: i,
                        side,
                        error,
                    }
                })?;
            seeds[side.index()] = leg_q;
            set_leg(model, side, &leg_q, &mut q);
        }
        let mut lp = LinkPoses::default();
        // The joint vector and the torso pose are finite here (IK checked them).
        if forward_kinematics(model, &torso, &q, &mut lp).is_err() {
            return Err(EvalError::Ik {
                sample: i,
                side: Side::Left,
                error: IkError::NotFinite,
            });
        }
        poses.push(lp);
        qs.push(q.clone());
    }
    Ok((poses, qs))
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

/// Evaluates a motion on the whole-body model at every sample, the two boundary samples
/// included (through [`with_ghosts`]).
pub fn evaluate(
    model: &RobotModel,
    motion: &Motion,
    acc: &[[f64; 2]; 2],
    rest: [bool; 2],
) -> Result<Evaluation, EvalError> {
    let g = with_ghosts(motion, acc, rest);
    let mut e = evaluate_interior(model, &g)?;
    for z in e.zmp.iter_mut() {
        z.remove(0);
        z.pop();
    }
    e.q.remove(0);
    e.q.pop();
    Ok(e)
}

/// Evaluates the interior samples of a motion (the ends copy the reference).
pub fn evaluate_interior(model: &RobotModel, m: &Motion) -> Result<Evaluation, EvalError> {
    let n = m.len();
    let (poses, q) = link_poses(model, m)?;
    let mut zmp = [m.zmp[0].clone(), m.zmp[1].clone()];
    let (mut sum, mut max) = (0.0, 0.0f64);
    let mut min_margin = f64::INFINITY;
    let rect = model.params.sole;
    for i in 1..n - 1 {
        let p = zmp_of_poses(
            model,
            [
                &poses[i - 1].poses[..],
                &poses[i].poses[..],
                &poses[i + 1].poses[..],
            ],
            m.dt,
        )
        .map_err(|error| EvalError::Zmp { sample: i, error })?;
        zmp[0][i] = p.x;
        zmp[1][i] = p.y;
        let e = ((p.x - m.zmp[0][i]).powi(2) + (p.y - m.zmp[1][i]).powi(2)).sqrt();
        sum += e;
        max = max.max(e);
        let swing = m.swing_pose(i);
        let stance = (Side::Right, Isometry3::identity());
        let polygon = if m.swing[2][i] > 1e-9 {
            SupportPolygon::from_soles(&rect, &[stance])
        } else {
            SupportPolygon::from_soles(&rect, &[stance, (Side::Left, swing)])
        };
        if let Ok(poly) = polygon {
            min_margin = min_margin.min(poly.margin(&Vector2::new(p.x, p.y)));
        }
    }
    let mut min_joint = f64::INFINITY;
    for l in model.links() {
        if let (Some(k), JointKind::Revolute { lower, upper, .. }) = (l.q_index, l.joint) {
            for qi in &q {
                min_joint = min_joint.min((qi[k] - lower).min(upper - qi[k]));
            }
        }
    }
    Ok(Evaluation {
        zmp,
        avg_error: sum / (n - 2) as f64,
        max_error: max,
        min_zmp_margin: min_margin,
        min_joint_margin: min_joint,
        q,
    })
}

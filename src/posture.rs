//! The nominal walking posture of a robot: torso at its nominal height, soles flat under the hips
//! at the neutral stance width, legs from the analytic (or numerical) IK.

use gaitmix_core::ik::{IkError, leg_ik};
use gaitmix_core::model::{RobotModel, Side};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

/// Torso pose of the nominal posture: at the origin in x, y, at the nominal height, upright.
pub fn nominal_torso(model: &RobotModel) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(0.0, 0.0, model.params.torso_height),
        UnitQuaternion::identity(),
    )
}

/// Sole pose of the `side` foot in the neutral stance (on the ground, half the stance width out).
pub fn neutral_sole(model: &RobotModel, side: Side) -> Isometry3<f64> {
    let y = side.sign() * model.params.stance_width / 2.0;
    Isometry3::from_parts(Translation3::new(0.0, y, 0.0), UnitQuaternion::identity())
}

/// The joint vector of the nominal posture (legs solved, every other joint at zero).
pub fn nominal_q(model: &RobotModel) -> Result<Vec<f64>, IkError> {
    let mut q = vec![0.0; model.n_q()];
    let torso = nominal_torso(model);
    let seed = [0.0, 0.0, -0.4, 0.8, -0.4, 0.0];
    for side in Side::BOTH {
        let (leg_q, _) = leg_ik(model, side, &torso, &neutral_sole(model, side), &seed)?;
        for (k, &li) in model.leg(side).links.iter().enumerate() {
            if let Some(i) = model.link(li).q_index {
                q[i] = leg_q[k];
            }
        }
    }
    Ok(q)
}

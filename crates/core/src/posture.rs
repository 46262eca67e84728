//! The nominal walking posture: torso upright at the nominal height, soles flat on the ground at
//! the neutral stance, legs from IK, every other joint at its configured nominal angle.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use crate::ik::{IkError, leg_ik};
use crate::model::{Model, Side};

/// A bent-knee seed for the numerical IK (hip pitch, knee, ankle pitch), rad.
pub const KNEE_BENT_SEED: [f64; 6] = [0.0, 0.0, -0.4, 0.8, -0.4, 0.0];

/// Torso pose of the nominal posture: above the origin at the nominal height, upright.
pub fn nominal_torso<const N: usize>(model: &Model<N>) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(0.0, 0.0, model.params.torso_height),
        UnitQuaternion::identity(),
    )
}

/// Sole pose of the `side` foot in the neutral stance: on the ground, half the stance width out.
pub fn neutral_sole<const N: usize>(model: &Model<N>, side: Side) -> Isometry3<f64> {
    let y = side.sign() * model.params.stance_width / 2.0;
    Isometry3::from_parts(Translation3::new(0.0, y, 0.0), UnitQuaternion::identity())
}

/// Writes every joint's nominal angle into `q` (at least `n_q` long; extra entries untouched).
pub fn fill_nominal<const N: usize>(model: &Model<N>, q: &mut [f64]) {
    for l in model.links() {
        if let Some(i) = l.q_index
            && let Some(v) = q.get_mut(i)
        {
            *v = l.nominal;
        }
    }
}

/// Writes the six angles of the `side` leg into the joint vector `q`.
pub fn set_leg<const N: usize>(model: &Model<N>, side: Side, leg_q: &[f64; 6], q: &mut [f64]) {
    for (k, &li) in model.leg(side).links.iter().enumerate() {
        if let Some(i) = model.link(li).q_index
            && let Some(v) = q.get_mut(i)
        {
            *v = leg_q[k];
        }
    }
}

/// The six angles of the `side` leg, read from the joint vector `q`.
pub fn get_leg<const N: usize>(model: &Model<N>, side: Side, q: &[f64]) -> [f64; 6] {
    let mut out = [0.0; 6];
    for (k, &li) in model.leg(side).links.iter().enumerate() {
        if let Some(i) = model.link(li).q_index {
            out[k] = q.get(i).copied().unwrap_or(0.0);
        }
    }
    out
}

/// The joint vector of the nominal posture, written into `q`.
pub fn nominal_q<const N: usize>(model: &Model<N>, q: &mut [f64]) -> Result<(), IkError> {
    fill_nominal(model, q);
    let torso = nominal_torso(model);
    for side in Side::BOTH {
        let (leg_q, _) = leg_ik(
            model,
            side,
            &torso,
            &neutral_sole(model, side),
            &KNEE_BENT_SEED,
        )?;
        set_leg(model, side, &leg_q, q);
    }
    Ok(())
}

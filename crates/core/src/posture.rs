//! The nominal walking posture: torso upright at the nominal height, soles flat on the ground at
//! the neutral stance, legs from IK, every other joint at its configured nominal angle.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use crate::ik::{IkError, leg_ik};
use crate::model::{Model, Side};

/// Where the numerical IK of a leg starts (the analytic solver needs no seed).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Seed {
    /// [`KNEE_BENT_SEED`]: for a pose with no history.
    KneeBent,
    /// The leg's angles already in the joint vector: the previous solution of a motion, which
    /// keeps the numerical solver on one branch from sample to sample.
    Current,
}

/// Why both legs could not be solved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegsError {
    /// The leg that has no solution (the left one is tried first).
    pub side: Side,
    /// Why.
    pub error: IkError,
}

impl core::fmt::Display for LegsError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let side = match self.side {
            Side::Left => "left",
            Side::Right => "right",
        };
        write!(f, "{side} leg: {}", self.error)
    }
}

impl core::error::Error for LegsError {}

/// Both legs by IK: the joint angles that put the soles at `soles` (left, right; world) under
/// the torso at `torso` (world), written into the joint vector `q` (other joints untouched).
/// Both legs are solved before either is written: on an error `q` is unchanged.
pub fn solve_legs<const N: usize>(
    model: &Model<N>,
    torso: &Isometry3<f64>,
    soles: [&Isometry3<f64>; 2],
    seed: Seed,
    q: &mut [f64],
) -> Result<[[f64; 6]; 2], LegsError> {
    let mut legs = [[0.0; 6]; 2];
    for side in Side::BOTH {
        // The analytic solver takes no seed: the leg's angles are not read for it.
        let s = match seed {
            Seed::Current if model.leg(side).analytic.is_none() => get_leg(model, side, q),
            _ => KNEE_BENT_SEED,
        };
        legs[side.index()] = leg_ik(model, side, torso, soles[side.index()], &s)
            .map_err(|error| LegsError { side, error })?
            .0;
    }
    for side in Side::BOTH {
        set_leg(model, side, &legs[side.index()], q);
    }
    Ok(legs)
}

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
pub fn nominal_q<const N: usize>(model: &Model<N>, q: &mut [f64]) -> Result<(), LegsError> {
    fill_nominal(model, q);
    let soles = [
        neutral_sole(model, Side::Left),
        neutral_sole(model, Side::Right),
    ];
    solve_legs(
        model,
        &nominal_torso(model),
        [&soles[0], &soles[1]],
        Seed::KneeBent,
        q,
    )
    .map(|_| ())
}

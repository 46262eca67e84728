//! Python's side of gaitmix's values: poses and landings as tuples, feet by name.

use gaitmix_core::model::Side;
use gaitmix_core::pose::LevelPose;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A level pose: x, y, z m, yaw rad.
pub(crate) type Pose4 = (f64, f64, f64, f64);
/// A landing on the ground: x m, y m, yaw rad.
pub(crate) type Ground = (f64, f64, f64);
/// One step of a `SimReport`: foot, commanded and achieved landing.
pub(crate) type Landing = (String, Ground, Ground);
/// A push: start s, duration s, force x, y, z N.
pub(crate) type PushArgs = (f64, f64, f64, f64, f64);

pub(crate) fn pose4(p: &LevelPose) -> Pose4 {
    (p.x, p.y, p.z, p.yaw)
}

pub(crate) fn level(p: Pose4) -> LevelPose {
    LevelPose::new(p.0, p.1, p.2, p.3)
}

pub(crate) fn side_name(s: Side) -> &'static str {
    match s {
        Side::Left => "left",
        Side::Right => "right",
    }
}

/// The foot named `first`, "left" or "right".
pub(crate) fn first_foot(first: &str) -> PyResult<Side> {
    match first {
        "left" => Ok(Side::Left),
        "right" => Ok(Side::Right),
        other => Err(PyValueError::new_err(format!(
            "first must be \"left\" or \"right\", not {other:?}"
        ))),
    }
}

//! The built-in default robot (H6, `models/h6/`) and loading robots by path.

use std::path::Path;

use gaitmix_core::load::{LoadError, LoadedRobot, load_robot, load_robot_from_str};

/// The default robot's `robot.toml`, built into the binary.
pub const H6_ROBOT_TOML: &str = include_str!("../models/h6/robot.toml");
/// The default robot's URDF, built into the binary.
pub const H6_URDF: &str = include_str!("../models/h6/h6.urdf");

/// The built-in H6 model and configuration.
pub fn default_robot() -> Result<LoadedRobot, LoadError> {
    let mut r = load_robot_from_str(H6_ROBOT_TOML, H6_URDF)?;
    r.urdf_path = "models/h6/h6.urdf (built in)".into();
    Ok(r)
}

/// The robot of `robot.toml` at `path`, or the built-in H6 when `path` is `None`.
pub fn load(path: Option<&Path>) -> Result<LoadedRobot, LoadError> {
    match path {
        Some(p) => load_robot(p),
        None => default_robot(),
    }
}

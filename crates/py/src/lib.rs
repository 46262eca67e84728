//! # gaitmix for Python
//!
//! PyO3 bindings of the online part of gaitmix: load a robot (the built-in H6 or any
//! `robot.toml`), give the walking pattern generator one footprint at a time, and read the
//! sequence manager's 1 ms output (torso, both soles, reference ZMP) as objects or as one NumPy
//! array. Built with maturin (`crates/py/pyproject.toml`); typed by `gaitmix.pyi`.
//!
//! ```python
//! import gaitmix
//! w = gaitmix.Walker()                      # H6 and its shipped pattern library
//! w.command(90.0)                           # start step: 90 mm forward
//! ticks = w.ticks(1500)                     # (1500, len(gaitmix.TICK_COLUMNS)) float64
//! ```
//!
//! Errors are Python exceptions: `StepError` for a refused footprint (the walker is unchanged),
//! `LibraryError` for a library that is corrupted or built for another robot, `RobotError` for a
//! robot that does not load, `IkError` for a pose the legs cannot reach (all `ValueError`), and
//! `SimError` (`RuntimeError`) for a simulation that cannot be built or logged.
//!
//! `gaitmix.simulate` runs the closed loop on the simulated robot.

use pyo3::prelude::*;

mod controller;
mod convert;
mod errors;
mod export;
mod mujoco;
mod robot;
mod scenario;
mod sim;
mod walker;

use controller::{ControlStatusPy, Controller};
use errors::{IkError, LibraryError, RobotError, ScenarioError, SimError, StepError};
use robot::Robot;
use scenario::Scenario;
use sim::{SimReport, simulate};
use walker::{MAX_TICKS, Step, TICK_COLUMNS, Tick, Walker};

/// gaitmix: online humanoid walking control by footprint specification.
#[pymodule(name = "gaitmix")]
fn gaitmix_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<Robot>()?;
    m.add_class::<Walker>()?;
    m.add_class::<Step>()?;
    m.add_class::<Tick>()?;
    m.add_class::<SimReport>()?;
    m.add_class::<Controller>()?;
    m.add_class::<Scenario>()?;
    m.add_class::<ControlStatusPy>()?;
    m.add_class::<mujoco::MujocoLoop>()?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(export::export_resolved_urdf, m)?)?;
    m.add("StepError", py.get_type::<StepError>())?;
    m.add("LibraryError", py.get_type::<LibraryError>())?;
    m.add("RobotError", py.get_type::<RobotError>())?;
    m.add("IkError", py.get_type::<IkError>())?;
    m.add("SimError", py.get_type::<SimError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("TICK_COLUMNS", TICK_COLUMNS.to_vec())?;
    m.add("MAX_TICKS", MAX_TICKS)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

//! The Python exceptions of the module: `StepError`, `LibraryError`, `RobotError`, `IkError`
//! (all `ValueError`) and `SimError` (`RuntimeError`).

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};

create_exception!(
    gaitmix,
    StepError,
    PyValueError,
    "The walking pattern generator refused a footprint; the walker is unchanged."
);
create_exception!(
    gaitmix,
    LibraryError,
    PyValueError,
    "A pattern library is unreadable, corrupted, or built for another robot."
);
create_exception!(
    gaitmix,
    RobotError,
    PyValueError,
    "A robot (URDF + robot.toml) does not load."
);
create_exception!(
    gaitmix,
    SimError,
    PyRuntimeError,
    "A simulation could not be built or its log not written."
);
create_exception!(
    gaitmix,
    IkError,
    PyValueError,
    "A leg cannot reach the pose asked for."
);

create_exception!(
    gaitmix,
    ScenarioError,
    PyValueError,
    "A scenario file is unreadable or invalid."
);

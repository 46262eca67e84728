//! `gaitmix.export_resolved_urdf`: a copy of a URDF whose meshes are binary STL files on
//! absolute paths, for MuJoCo's URDF import (`gaitmix_core::urdf_export::export_resolved`).

use std::path::PathBuf;

use gaitmix_core::urdf_export::export_resolved;
use pyo3::prelude::*;

use crate::errors::Error;

/// Writes into `out_dir` a copy of the URDF at `urdf` whose every `<mesh filename>` (visual and
/// collision) is the absolute path of a binary STL in `out_dir/meshes/` (COLLADA, OBJ and ASCII
/// STL converted, binary STL copied; `scale` attributes kept, the STL in the source's units);
/// returns the written URDF's path. `RobotError` for a URDF or a mesh that cannot be read,
/// `OSError` for a file that cannot be read or written. Releases the GIL while it runs.
#[pyfunction]
pub(crate) fn export_resolved_urdf(
    py: Python<'_>,
    urdf: PathBuf,
    out_dir: PathBuf,
) -> PyResult<String> {
    let written = py
        .detach(|| export_resolved(&urdf, &out_dir))
        .map_err(Error::Export)?;
    Ok(written
        .into_os_string()
        .into_string()
        .map_err(|p| Error::NotUtf8(PathBuf::from(p)))?)
}

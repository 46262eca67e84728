//! `gaitmix.Robot`: a robot's model and configuration, the built-in H6 or any `robot.toml`, and
//! the pattern libraries the walkers borrow.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

use gaitmix_core::library::{PatternLibrary, checksum};
use gaitmix_core::load::LoadedRobot;
use gaitmix_core::posture::{Seed, fill_nominal, solve_legs};
use gaitmix_robots::h6::LIBRARY as H6_LIBRARY;
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::{Pose4, level};
use crate::errors::Error;

/// The given robot, or the built-in H6.
pub(crate) fn robot_or_h6(robot: Option<&Robot>) -> PyResult<Arc<LoadedRobot>> {
    match robot {
        Some(r) => Ok(Arc::clone(&r.inner)),
        None => Ok(Arc::new(gaitmix_robots::h6::robot().map_err(Error::Load)?)),
    }
}

/// Library bytes for the life of the process: the built-in H6 library, or a file read once per
/// distinct content (a walker borrows its library; Python objects cannot carry the borrow).
pub(crate) fn library_bytes(path: Option<&Path>) -> PyResult<&'static [u8]> {
    let Some(path) = path else {
        return Ok(H6_LIBRARY);
    };
    let file = if path.is_dir() {
        path.join("library.gmp")
    } else {
        path.to_path_buf()
    };
    let bytes = gaitmix_core::load::read_at_most(&file, gaitmix_robots::MAX_LIBRARY_BYTES)
        .map_err(|source| Error::ReadLibrary {
            path: file.clone(),
            source,
        })?;
    // Refuse what is not a library before keeping anything.
    PatternLibrary::parse(&bytes).map_err(|source| Error::Library { path: file, source })?;
    keep(bytes)
}

/// The pace families beside a library (`pace-<ms>ms.gmp`), for the life of the process: the
/// built-in H6 library's, or those of the folder `path` (none beside a library file).
pub(crate) fn pace_bytes(path: Option<&Path>) -> PyResult<Vec<&'static [u8]>> {
    let Some(path) = path else {
        return Ok(gaitmix_robots::h6::PACES.to_vec());
    };
    let paces = gaitmix_robots::paces(Some(path)).map_err(Error::Paces)?;
    paces.into_iter().map(|p| keep(p.into_owned())).collect()
}

/// `bytes` kept for the life of the process, once per distinct content.
fn keep(bytes: Vec<u8>) -> PyResult<&'static [u8]> {
    /// Kept contents by (length, checksum).
    type Cache = Mutex<HashMap<(usize, u64), Vec<&'static [u8]>>>;
    static CACHE: OnceLock<Cache> = OnceLock::new();
    let key = (bytes.len(), checksum(&bytes));
    let mut cache = CACHE
        .get_or_init(|| Mutex::new(HashMap::new()))
        .lock()
        .map_err(|_| Error::CachePoisoned)?;
    let kept = cache.entry(key).or_default();
    // The key is only a hash: compare the bytes, and keep another copy on a collision.
    if let Some(same) = kept.iter().find(|k| ***k == bytes[..]) {
        return Ok(*same);
    }
    let leaked: &'static [u8] = Box::leak(bytes.into_boxed_slice());
    kept.push(leaked);
    Ok(leaked)
}

/// A robot: its URDF model and `robot.toml` configuration.
#[pyclass(module = "gaitmix", frozen)]
pub(crate) struct Robot {
    pub(crate) inner: Arc<LoadedRobot>,
}

#[pymethods]
impl Robot {
    /// The robot of `robot.toml` at `path`, or the built-in H6 when `path` is None.
    #[new]
    #[pyo3(signature = (path=None))]
    fn new(path: Option<PathBuf>) -> PyResult<Self> {
        let r = gaitmix_robots::load(path.as_deref()).map_err(Error::Load)?;
        Ok(Robot { inner: Arc::new(r) })
    }

    /// Name from robot.toml.
    #[getter]
    fn name(&self) -> String {
        self.inner.model.name.to_string()
    }

    /// Total mass, kg.
    #[getter]
    fn mass(&self) -> f64 {
        self.inner.model.total_mass()
    }

    /// Names of the URDF's movable joints, in joint-vector order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.inner.joint_names.clone()
    }

    /// Nominal torso height of the walking posture, m.
    #[getter]
    fn torso_height(&self) -> f64 {
        self.inner.model.params.torso_height
    }

    /// Step limits of robot.toml: forward, backward and sideward in mm, supported turns in degrees.
    #[getter]
    fn limits(&self) -> (f64, f64, f64, Vec<f64>) {
        let p = &self.inner.model.params;
        (
            p.forward_limit * 1e3,
            p.backward_limit * 1e3,
            p.sideward_limit * 1e3,
            p.turn_angles.iter().map(|t| t.to_degrees()).collect(),
        )
    }

    /// A turning step's reach of robot.toml (`limits.turn_forward_mm`, `turn_sideward_mm`):
    /// forward and backward, sideward in mm; the straight limits when the keys are absent.
    #[getter]
    fn turn_limits(&self) -> (f64, f64) {
        let p = &self.inner.model.params;
        (p.turn_forward_limit * 1e3, p.turn_sideward_limit * 1e3)
    }

    /// The joint vector (rad, in `joint_names` order) that puts the soles at `left` and `right`
    /// under the torso at `torso`, each `(x, y, z, yaw)` in m and rad; the joints outside the legs
    /// at the nominal posture. Raises `IkError` when a leg cannot reach.
    fn legs_ik<'py>(
        &self,
        py: Python<'py>,
        torso: Pose4,
        left: Pose4,
        right: Pose4,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let m = &self.inner.model;
        let mut q = vec![0.0; m.n_q()];
        fill_nominal(m, &mut q);
        let soles = [level(left).iso(), level(right).iso()];
        solve_legs(
            m,
            &level(torso).iso(),
            [&soles[0], &soles[1]],
            Seed::KneeBent,
            &mut q,
        )
        .map_err(Error::Legs)?;
        Ok(PyArray1::from_vec(py, q))
    }

    /// The linear inverted pendulum's bound on stepping to catch a push (`gaitmix robot
    /// push-bound`, `gaitmix_mixer::push_bound`) for a push of `push_s` s starting `phase_s` s
    /// into a normal step, towards `direction_deg` (0 forwards, 90 to the left): the first
    /// touchdown after the push, s; how far a step reaches that way, m; and the most stepping
    /// adds to the push the balancer alone holds, N. Raises ValueError for a number that is not
    /// finite or a push outside [0.001, 10] s (the CLI's `--push-s`).
    #[pyo3(signature = (phase_s, direction_deg, push_s=0.1))]
    fn push_bound(
        &self,
        phase_s: f64,
        direction_deg: f64,
        push_s: f64,
    ) -> PyResult<(f64, f64, f64)> {
        if !(phase_s.is_finite() && direction_deg.is_finite() && (1e-3..=10.0).contains(&push_s)) {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "push_bound({phase_s}, {direction_deg}, push_s={push_s}): the numbers must be finite and push_s in [0.001, 10] s"
            )));
        }
        let rb = gaitmix_mixer::push_bound::RobotBound::new(&self.inner, push_s)
            .map_err(Error::Bound)?;
        let dir = direction_deg.to_radians();
        Ok((
            rb.touchdown(phase_s),
            rb.reach(dir),
            rb.extra_force(phase_s, dir),
        ))
    }

    fn __repr__(&self) -> String {
        let m = &self.inner.model;
        format!(
            "Robot(name={:?}, mass={:.3} kg, joints={})",
            m.name.as_str(),
            m.total_mass(),
            m.n_q()
        )
    }
}

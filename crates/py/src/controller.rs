//! `gaitmix.Controller`: the robot side of Figure 8 as one call per 1 ms tick
//! ([`gaitmix_core::controller::Controller::step`]), for a simulator or robot driven from
//! Python: the sequence manager's body reference and the sensor readings in, joint targets and
//! their rates out. The computation runs with the GIL released.

use std::sync::Arc;

use gaitmix_core::DEFAULT_CAPACITY;
use gaitmix_core::controller::{
    ControlStatus, Controller as RsController, ControllerParams, SensorReadings,
};
use gaitmix_core::load::LoadedRobot;
use gaitmix_core::model::MAX_SENSORS;
use gaitmix_core::pose::{BodyReference, LevelPose};
use gaitmix_core::sole::FootSensing;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors::Error;
use crate::robot::{Robot, robot_or_h6};
use crate::walker::Tick;

/// The body reference from a `Tick`, or from 14 numbers: torso, left sole, right sole (each x,
/// y, z, yaw) and the reference ZMP (x, y), world frame, m and rad.
fn body_reference(obj: &Bound<'_, PyAny>) -> PyResult<BodyReference> {
    if let Ok(t) = obj.cast::<Tick>() {
        return Ok(t.get().reference());
    }
    let v: Vec<f64> = obj.extract().map_err(|_| {
        PyValueError::new_err(
            "reference: a Tick, or 14 numbers (torso, left, right as x, y, z, yaw; zmp x, y)",
        )
    })?;
    if v.len() != 14 || v.iter().any(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "reference: 14 finite numbers (torso, left, right as x, y, z, yaw; zmp x, y), got {}",
            v.len()
        )));
    }
    let p = |k: usize| LevelPose::new(v[k], v[k + 1], v[k + 2], v[k + 3]);
    Ok(BodyReference {
        torso: p(0),
        left: p(4),
        right: p(8),
        zmp: [v[12], v[13]],
        single_support: v[6] > gaitmix_core::pose::ON_GROUND_M
            || v[10] > gaitmix_core::pose::ON_GROUND_M,
    })
}

/// One foot's reading: a 6-vector wrench (fx, fy, fz, mx, my, mz at the sole frame, in the sole
/// frame), or the load-cell forces in robot.toml's `sensor_frames` order, or None.
fn foot(
    name: &str,
    wrench: Option<PyReadonlyArray1<'_, f64>>,
    cells: Option<PyReadonlyArray1<'_, f64>>,
    n_sensors: usize,
) -> PyResult<FootSensing> {
    match (wrench, cells) {
        (Some(_), Some(_)) => Err(PyValueError::new_err(format!(
            "{name}: give a wrench or load cells, not both"
        ))),
        (Some(w), None) => {
            let w = w.as_slice()?;
            if w.len() != 6 || w.iter().any(|v| !v.is_finite()) {
                return Err(PyValueError::new_err(format!(
                    "{name}_wrench: 6 finite numbers (fx, fy, fz, mx, my, mz), got {:?}",
                    w
                )));
            }
            Ok(FootSensing::Wrench {
                force: [w[0], w[1], w[2]],
                moment: [w[3], w[4], w[5]],
            })
        }
        (None, Some(c)) => {
            let c = c.as_slice()?;
            if c.len() != n_sensors || c.iter().any(|v| !v.is_finite()) {
                return Err(PyValueError::new_err(format!(
                    "{name}_cells: {n_sensors} finite forces (the foot's sensor_frames), got {}{}",
                    c.len(),
                    if c.len() == n_sensors {
                        ", not all finite"
                    } else {
                        ""
                    }
                )));
            }
            let mut f = [0.0; MAX_SENSORS];
            f[..c.len()].copy_from_slice(c);
            Ok(FootSensing::LoadCells(f))
        }
        (None, None) => Ok(FootSensing::None),
    }
}

/// A joint vector from Python (`name` in messages): `n` finite angles in `Robot.joint_names`
/// order.
fn joint_vector(name: &str, v: &[f64], n: usize) -> PyResult<Vec<f64>> {
    if v.len() != n || v.iter().any(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name}: {n} finite joint angles (Robot.joint_names order), got {}{}",
            v.len(),
            if v.len() == n { ", not all finite" } else { "" }
        )));
    }
    Ok(v.to_vec())
}

/// What `Controller.step` returns: the joint targets, their rates and the status.
type StepResult<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    ControlStatusPy,
);

/// What one `Controller.step` reports besides the joint targets.
#[pyclass(module = "gaitmix", name = "ControlStatus", frozen, get_all)]
pub(crate) struct ControlStatusPy {
    /// The measured ZMP (x, y) on the planned soles, unfiltered, or None with no foot loaded.
    zmp_measured: Option<(f64, f64)>,
    /// The same after the balancer's low-pass filter.
    zmp_filtered: Option<(f64, f64)>,
    /// The torso offset the balancer applied (x, y), m.
    offset: (f64, f64),
    /// The foot compliance's ankle tilts, ((roll, pitch) left, (roll, pitch) right), rad.
    tilt: ((f64, f64), (f64, f64)),
    /// The heights the foot compliance added to the planned soles (left, right), m.
    lift: (f64, f64),
    /// None when both legs were solved; otherwise why a leg was not (its targets kept their
    /// last angles).
    ik_error: Option<String>,
}

impl ControlStatusPy {
    fn from_rs(s: &ControlStatus) -> Self {
        let xy = |p: [f64; 2]| (p[0], p[1]);
        ControlStatusPy {
            zmp_measured: s.zmp_measured.map(xy),
            zmp_filtered: s.zmp_filtered.map(xy),
            offset: xy(s.offset),
            tilt: (xy(s.tilt[0]), xy(s.tilt[1])),
            lift: xy(s.lift),
            ik_error: s.legs.err().map(|e| e.to_string()),
        }
    }
}

#[pymethods]
impl ControlStatusPy {
    fn __repr__(&self) -> String {
        format!(
            "ControlStatus(zmp_measured={:?}, offset=({:.4}, {:.4}), ik_error={:?})",
            self.zmp_measured, self.offset.0, self.offset.1, self.ik_error
        )
    }
}

/// The robot side of the paper's Figure 8 for one robot: the measured ZMP from the feet's force
/// sensors, the online balancer, both legs' IK, one call per control period.
#[pyclass(module = "gaitmix")]
pub(crate) struct Controller {
    robot: Arc<LoadedRobot>,
    params: ControllerParams,
    inner: RsController<DEFAULT_CAPACITY>,
    targets: Vec<f64>,
    rates: Vec<f64>,
}

impl Controller {
    /// One control period on readings already assembled (the MuJoCo loop stepped from Rust,
    /// `crate::mujoco`): what `step` does after converting its arguments.
    pub(crate) fn step_with(
        &mut self,
        r: &BodyReference,
        readings: SensorReadings<'_>,
    ) -> ControlStatus {
        let m = &self.robot.model;
        self.inner.step(
            m,
            &self.params,
            r,
            &readings,
            &mut self.targets,
            &mut self.rates,
        )
    }

    /// The robot's nominal torso height, m (the pendulum height of push stepping).
    pub(crate) fn torso_height(&self) -> f64 {
        self.robot.model.params.torso_height
    }

    /// The joint targets and rates of the last period.
    pub(crate) fn targets_and_rates(&self) -> (&[f64], &[f64]) {
        (&self.targets, &self.rates)
    }
}

#[pymethods]
impl Controller {
    /// A controller for `robot` (the built-in H6 when None) whose servo holds `q0` (joint
    /// vector, rad, in `Robot.joint_names` order; the nominal posture when None), running every
    /// `dt` seconds, with the balancer of robot.toml (`balancer=False`: switched off).
    #[new]
    #[pyo3(signature = (robot=None, q0=None, dt=0.001, balancer=true))]
    fn new(
        robot: Option<&Robot>,
        q0: Option<PyReadonlyArray1<'_, f64>>,
        dt: f64,
        balancer: bool,
    ) -> PyResult<Self> {
        let robot = robot_or_h6(robot)?;
        let m = &robot.model;
        if !(dt.is_finite() && dt > 0.0 && dt <= 1.0) {
            return Err(PyValueError::new_err("dt must be in (0, 1] s"));
        }
        let q0: Vec<f64> = match q0 {
            Some(a) => joint_vector("q0", a.as_slice()?, m.n_q())?,
            None => {
                let mut q = vec![0.0; m.n_q()];
                gaitmix_core::posture::nominal_q(m, &mut q).map_err(Error::Legs)?;
                q
            }
        };
        let mut b = robot.balancer.unwrap_or_default();
        b.enabled = balancer;
        let params = ControllerParams::for_model(m, b, dt);
        Ok(Controller {
            inner: RsController::new(&q0),
            rates: vec![0.0; q0.len()],
            targets: q0,
            params,
            robot,
        })
    }

    /// One control period. `reference`: the sequence manager's output (a `Tick`, or 14
    /// numbers: torso, left, right as x, y, z, yaw, then the ZMP x, y). Each foot gives either a
    /// wrench (`*_wrench`: fx, fy, fz N, mx, my, mz N m of the ground on the foot at its sole
    /// frame, in the sole frame) or its load cells (`*_cells`: robot.toml's `sensor_frames`
    /// order, N), read after the robot's last step. `torso_quat` (w, x, y, z) and `torso_rate`
    /// (rad/s, world) are the IMU's, `q` the measured joint angles (optional). Returns
    /// `(targets, rates, status)`: the joint targets (rad) and their rates (rad/s) in joint
    /// order, and a `ControlStatus`.
    #[pyo3(signature = (
        reference, left_wrench=None, right_wrench=None, *, left_cells=None, right_cells=None,
        torso_quat=None, torso_rate=None, q=None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        reference: &Bound<'py, PyAny>,
        left_wrench: Option<PyReadonlyArray1<'py, f64>>,
        right_wrench: Option<PyReadonlyArray1<'py, f64>>,
        left_cells: Option<PyReadonlyArray1<'py, f64>>,
        right_cells: Option<PyReadonlyArray1<'py, f64>>,
        torso_quat: Option<(f64, f64, f64, f64)>,
        torso_rate: Option<(f64, f64, f64)>,
        q: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<StepResult<'py>> {
        let r = body_reference(reference)?;
        let m = &self.robot.model;
        let feet = [
            foot(
                "left",
                left_wrench,
                left_cells,
                m.leg(gaitmix_core::model::Side::Left).n_sensors,
            )?,
            foot(
                "right",
                right_wrench,
                right_cells,
                m.leg(gaitmix_core::model::Side::Right).n_sensors,
            )?,
        ];
        let rot = match torso_quat {
            Some((w, x, y, z)) => {
                let q = Quaternion::new(w, x, y, z);
                // A unit quaternion to rounding (an IMU's output), normalised here.
                if !(q.coords.iter().all(|v| v.is_finite()) && (q.norm() - 1.0).abs() <= 1e-3) {
                    return Err(PyValueError::new_err(format!(
                        "torso_quat: a finite unit quaternion (w, x, y, z), got ({w}, {x}, {y}, {z})"
                    )));
                }
                UnitQuaternion::from_quaternion(q)
            }
            None => UnitQuaternion::identity(),
        };
        let rate = match torso_rate {
            Some((x, y, z)) if [x, y, z].iter().all(|v| v.is_finite()) => Vector3::new(x, y, z),
            Some(v) => {
                return Err(PyValueError::new_err(format!(
                    "torso_rate: 3 finite numbers (rad/s), got {v:?}"
                )));
            }
            None => Vector3::zeros(),
        };
        let q_meas: Vec<f64> = match q {
            Some(a) => joint_vector("q", a.as_slice()?, m.n_q())?,
            None => Vec::new(),
        };
        let status = py.detach(|| {
            let readings = SensorReadings {
                feet,
                torso_rotation: rot,
                torso_rate: rate,
                q: &q_meas,
            };
            self.step_with(&r, readings)
        });
        Ok((
            PyArray1::from_slice(py, &self.targets),
            PyArray1::from_slice(py, &self.rates),
            ControlStatusPy::from_rs(&status),
        ))
    }

    /// The control period, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.params.dt
    }

    /// The balancer's current torso offset (x, y), m.
    #[getter]
    fn offset(&self) -> (f64, f64) {
        let o = self.inner.balancer().offset;
        (o[0], o[1])
    }

    /// The joint targets last computed (rad, joint order).
    #[getter]
    fn targets<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.targets)
    }
}

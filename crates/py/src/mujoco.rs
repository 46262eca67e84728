//! `gaitmix.MujocoLoop`: the MuJoCo closed loop of `examples/mujoco_h6.py` (`walk`) stepped from
//! Rust, tick by tick the same work as its Python loop (`walk(..., engine="python")`, kept as
//! the reference the tests compare with): the walker and the controller of this crate, MuJoCo's
//! own `mj_step`, `mj_getState` and `mj_setState` from the `libmujoco` the `mujoco` Python
//! package has loaded, and MuJoCo's arrays (qpos, ctrl, sensordata, ...) read and written in
//! place through the NumPy views the package gives, without a copy. Per tick no Python runs, so
//! the loop costs MuJoCo's physics plus the controller.
//!
//! What each tick does, as the Python loop does it: the step bookkeeping (the footprint each
//! step landed, relative to the stance sole), `Controller.step` on the sensor readings
//! `sensor_delay` ticks old, the servo setpoints, the pushes of the scenario, the servos'
//! velocity clamp and the torque clamp over up to `CLAMP_PASSES` physics steps
//! (`MujocoRobot.step`), each foot's wrench in its sole frame (`MujocoRobot.foot_wrench`), the
//! centre of pressure on the planned soles, and the figures of `WalkReport`.

use std::ffi::{CString, c_int, c_void};

use gaitmix_core::controller::SensorReadings;
use gaitmix_core::pose::BodyReference;
use gaitmix_core::sole::FootSensing;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::controller::Controller;
use crate::walker::{Captured, Tick, Walker};
use gaitmix_mixer::capture::{CaptureParams, PushStepping};

type StepFn = unsafe extern "C" fn(*const c_void, *mut c_void);
type GetStateFn = unsafe extern "C" fn(*const c_void, *const c_void, *mut f64, c_int);
type SetStateFn = unsafe extern "C" fn(*const c_void, *mut c_void, *const f64, c_int);

/// One of MuJoCo's arrays, by the address of its first element and its length; the NumPy view
/// it came from is kept alive beside it ([`MujocoLoop::keep`]).
#[derive(Clone, Copy)]
struct Buf {
    ptr: *mut f64,
    len: usize,
}

impl Buf {
    fn of(name: &str, a: &Bound<'_, PyAny>) -> PyResult<Self> {
        let a = a
            .cast::<PyArrayDyn<f64>>()
            .map_err(|_| PyValueError::new_err(format!("{name}: a float64 NumPy array")))?;
        if !a.is_c_contiguous() {
            return Err(PyValueError::new_err(format!(
                "{name}: a C-contiguous array"
            )));
        }
        Ok(Buf {
            ptr: a.data(),
            len: a.len(),
        })
    }

    fn get(&self, i: usize) -> f64 {
        assert!(i < self.len, "index within MuJoCo's array");
        // SAFETY: `i` is within the array MuJoCo allocated for the model's lifetime, which the
        // kept view holds; the GIL is held, so no Python code touches it meanwhile.
        unsafe { *self.ptr.add(i) }
    }

    fn set(&self, i: usize, v: f64) {
        assert!(i < self.len, "index within MuJoCo's array");
        // SAFETY: as in `get`.
        unsafe { *self.ptr.add(i) = v }
    }

    fn vec3(&self, at: usize) -> [f64; 3] {
        [self.get(at), self.get(at + 1), self.get(at + 2)]
    }

    /// The 3 x 3 row-major matrix at `at` (MuJoCo's `xmat` layout).
    fn mat3(&self, at: usize) -> [[f64; 3]; 3] {
        [self.vec3(at), self.vec3(at + 3), self.vec3(at + 6)]
    }
}

/// `a × b`, the products and differences of `np.cross`.
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `rᵀ v` for a row-major `r`.
fn transpose_times(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| r[0][i] * v[0] + r[1][i] * v[1] + r[2][i] * v[2])
}

/// `r v` for a row-major `r`.
fn times(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2])
}

/// `pose` (x, y, yaw) seen from `base`.
fn relative(base: (f64, f64, f64), pose: (f64, f64, f64)) -> (f64, f64, f64) {
    let (c, s) = (base.2.cos(), base.2.sin());
    let (dx, dy) = (pose.0 - base.0, pose.1 - base.1);
    let d = pose.2 - base.2;
    (c * dx + s * dy, -s * dx + c * dy, d.sin().atan2(d.cos()))
}

/// The body reference and what the loop reads of one tick.
struct TickView {
    reference: BodyReference,
    started: bool,
    at_rest: bool,
    stopping: bool,
}

impl TickView {
    fn of(t: &Tick) -> Self {
        TickView {
            reference: t.reference(),
            started: t.step_started,
            at_rest: t.kind.is_none(),
            stopping: t.stopping,
        }
    }
}

/// What the sensors read after a step: both feet's wrenches, the torso's quaternion (w, x, y,
/// z) and rate, the joint angles.
#[derive(Clone)]
struct Reading {
    wrenches: [[f64; 6]; 2],
    quat: [f64; 4],
    rate: [f64; 3],
    q: Vec<f64>,
}

/// The step playing: its index, swing foot, kind, stance side (0 left, 1 right), the planned
/// stance sole (x, y, yaw) and the swing sole's planned landing.
struct Current {
    index: usize,
    foot: String,
    kind: String,
    stance: usize,
    planned_stance: (f64, f64, f64),
    landing: (f64, f64, f64),
}

/// The MuJoCo model and data of a `MujocoRobot`, its servos and sensors, stepped from Rust.
#[pyclass(module = "gaitmix", unsendable)]
pub(crate) struct MujocoLoop {
    step: StepFn,
    get_state: GetStateFn,
    set_state: SetStateFn,
    model: *const c_void,
    data: *mut c_void,
    /// The model, the data and every array view read here: held, never read, so that the
    /// memory the pointers above point into lives as long as the loop.
    #[allow(dead_code)]
    keep: Vec<Py<PyAny>>,
    qpos: Buf,
    qvel: Buf,
    ctrl: Buf,
    qfrc_applied: Buf,
    xfrc_applied: Buf,
    sensordata: Buf,
    site_xpos: Buf,
    site_xmat: Buf,
    xpos: Buf,
    xmat: Buf,
    xipos: Buf,
    biasprm: Buf,
    /// Per servo (gaitmix joint order): qpos, dof and ctrl addresses, actuator index.
    qpos_adr: Vec<usize>,
    dof_adr: Vec<usize>,
    ctrl_adr: Vec<usize>,
    acts: Vec<usize>,
    kp: Vec<f64>,
    kd: Vec<f64>,
    den: Vec<f64>,
    bias: Vec<[f64; 2]>,
    effort: Vec<f64>,
    velocity_limit: Vec<f64>,
    /// Where each foot's contact sensor starts in `sensordata` (10 values: found, force,
    /// torque, point), its sole site, the torso body, the free joint's qpos and dof addresses.
    sensor_adr: [usize; 2],
    sole_site: [usize; 2],
    torso: usize,
    free_qpos: usize,
    free_dof: usize,
    torque_limit: bool,
    clamp_passes: usize,
    state_sig: c_int,
    state: Vec<f64>,
    any_held: bool,
    // The servos' state after each step, as `MujocoRobot` keeps it.
    targets: Vec<f64>,
    rates: Vec<f64>,
    torque: Vec<f64>,
    demanded: Vec<f64>,
    signs: Vec<f64>,
    next_signs: Vec<f64>,
    velocity_clamped: Vec<bool>,
}

/// The `libmujoco` functions the loop calls, from the library the `mujoco` package loaded.
fn mujoco_functions(path: &str) -> PyResult<(StepFn, GetStateFn, SetStateFn)> {
    let c = CString::new(path).map_err(|_| PyValueError::new_err("libmujoco: a path"))?;
    // SAFETY: dlopen of a library already loaded in this process (RTLD_NOLOAD: no new copy, no
    // initialisers run), looked up by name; the handle is never closed, so the symbols stay.
    let handle = unsafe { libc::dlopen(c.as_ptr(), libc::RTLD_NOW | libc::RTLD_NOLOAD) };
    if handle.is_null() {
        return Err(PyRuntimeError::new_err(format!(
            "{path}: not loaded in this process (import mujoco first)"
        )));
    }
    let sym = |name: &str| -> PyResult<*mut c_void> {
        let n = CString::new(name).map_err(|_| PyValueError::new_err("symbol"))?;
        // SAFETY: a symbol lookup in a live handle.
        let p = unsafe { libc::dlsym(handle, n.as_ptr()) };
        if p.is_null() {
            Err(PyRuntimeError::new_err(format!("{path}: no {name}")))
        } else {
            Ok(p)
        }
    };
    let (s, g, t) = (sym("mj_step")?, sym("mj_getState")?, sym("mj_setState")?);
    // SAFETY: MuJoCo's C API declares these signatures (mujoco.h: mj_step(const mjModel*,
    // mjData*), mj_getState(const mjModel*, const mjData*, mjtNum*, int), mj_setState(const
    // mjModel*, mjData*, const mjtNum*, int)); mjtNum is double.
    unsafe {
        Ok((
            std::mem::transmute::<*mut c_void, StepFn>(s),
            std::mem::transmute::<*mut c_void, GetStateFn>(g),
            std::mem::transmute::<*mut c_void, SetStateFn>(t),
        ))
    }
}

/// `d[name]`, an error naming it when missing.
fn item<'py>(d: &Bound<'py, PyDict>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    d.get_item(name)?
        .ok_or_else(|| PyValueError::new_err(format!("no {name}")))
}

fn indices(name: &str, v: Vec<i64>) -> PyResult<Vec<usize>> {
    v.into_iter()
        .map(|i| usize::try_from(i).map_err(|_| PyValueError::new_err(format!("{name}: {i}"))))
        .collect()
}

impl MujocoLoop {
    fn call_step(&self) {
        // SAFETY: the model and data of a live MjModel / MjData (kept in `keep`), the GIL held.
        unsafe { (self.step)(self.model, self.data) }
    }

    /// The servos' PD law at the present state, N m.
    fn pd(&self, out: &mut [f64]) {
        for (j, o) in out.iter_mut().enumerate() {
            *o = self.kp[j] * (self.ctrl.get(self.ctrl_adr[j]) - self.qpos.get(self.qpos_adr[j]))
                + self.kd[j]
                    * (self.ctrl.get(self.ctrl_adr[j] + 1) - self.qvel.get(self.dof_adr[j]));
        }
    }

    /// The servos with a sign apply `sign * effort` this step (their PD gains zeroed), the
    /// others their PD law (`MujocoRobot._clamp`).
    fn clamp(&mut self, signs: &[f64]) {
        let any = signs.iter().any(|s| *s != 0.0);
        if !(self.any_held || any) {
            return;
        }
        for (j, s) in signs.iter().enumerate() {
            let a = self.acts[j] * 10;
            let held = *s != 0.0;
            self.biasprm
                .set(a + 1, if held { 0.0 } else { self.bias[j][0] });
            self.biasprm
                .set(a + 2, if held { 0.0 } else { self.bias[j][1] });
            self.qfrc_applied.set(self.dof_adr[j], s * self.effort[j]);
        }
        self.any_held = any;
    }

    /// One physics step of the servos within their limits (`MujocoRobot.step`).
    fn physics(&mut self) {
        let n = self.kp.len();
        for j in 0..n {
            let err = self.targets[j] - self.qpos.get(self.qpos_adr[j]);
            let command = (self.kp[j] * err + self.kd[j] * self.rates[j]) / self.den[j];
            let limit = self.velocity_limit[j];
            let over = command.abs() > limit && self.kd[j] > 0.0;
            self.velocity_clamped[j] = over;
            let rate = if over {
                (self.den[j] * command.clamp(-limit, limit) - self.kp[j] * err) / self.kd[j]
            } else {
                self.rates[j]
            };
            self.ctrl.set(self.ctrl_adr[j] + 1, rate);
        }
        // The passes' buffers, kept in the loop (no allocation per tick): the signs of this pass,
        // the next pass's, and the PD law (which becomes the applied torque).
        let mut signs = std::mem::take(&mut self.signs);
        let mut next = std::mem::take(&mut self.next_signs);
        let mut law = std::mem::take(&mut self.torque);
        signs.fill(0.0);
        if !self.torque_limit {
            self.call_step();
            self.pd(&mut law);
            self.demanded.copy_from_slice(&law);
        } else {
            // SAFETY: `state` holds mj_stateSize(model, sig) numbers (checked at construction).
            unsafe {
                (self.get_state)(
                    self.model,
                    self.data,
                    self.state.as_mut_ptr(),
                    self.state_sig,
                )
            };
            for attempt in 0..self.clamp_passes {
                if attempt > 0 {
                    // SAFETY: as above.
                    unsafe {
                        (self.set_state)(self.model, self.data, self.state.as_ptr(), self.state_sig)
                    };
                }
                self.clamp(&signs);
                self.call_step();
                self.pd(&mut law);
                if attempt == 0 {
                    self.demanded.copy_from_slice(&law);
                }
                for j in 0..n {
                    let s = signs[j];
                    next[j] = if s != 0.0 {
                        if s * law[j] < self.effort[j] { 0.0 } else { s }
                    } else if law[j].abs() > self.effort[j] {
                        law[j].signum()
                    } else {
                        s
                    };
                }
                if next == signs || attempt == self.clamp_passes - 1 {
                    break;
                }
                std::mem::swap(&mut signs, &mut next);
            }
            for j in 0..n {
                if signs[j] != 0.0 {
                    law[j] = signs[j] * self.effort[j];
                }
            }
        }
        self.torque = law;
        self.signs = signs;
        self.next_signs = next;
    }

    /// The sole frame of foot `side`: origin and row-major rotation.
    fn sole_frame(&self, side: usize) -> ([f64; 3], [[f64; 3]; 3]) {
        let s = self.sole_site[side];
        (self.site_xpos.vec3(3 * s), self.site_xmat.mat3(9 * s))
    }

    fn sole_pose(&self, side: usize) -> (f64, f64, f64) {
        let (p, r) = self.sole_frame(side);
        (p[0], p[1], r[1][0].atan2(r[0][0]))
    }

    /// The ground's wrench on foot `side` at its sole frame, in the sole frame
    /// (`MujocoRobot.foot_wrench`).
    fn foot_wrench(&self, side: usize) -> [f64; 6] {
        let a = self.sensor_adr[side];
        if self.sensordata.get(a) <= 0.0 {
            return [0.0; 6];
        }
        let v = |i: usize| self.sensordata.get(a + i);
        let force = [-v(1), -v(2), -v(3)];
        let torque = [-v(4), -v(5), -v(6)];
        let point = [v(7), v(8), v(9)];
        let (origin, r) = self.sole_frame(side);
        let c = cross(sub(point, origin), force);
        let moment = [torque[0] + c[0], torque[1] + c[1], torque[2] + c[2]];
        let f = transpose_times(&r, force);
        let m = transpose_times(&r, moment);
        [f[0], f[1], f[2], m[0], m[1], m[2]]
    }

    fn torso_rotation(&self) -> [[f64; 3]; 3] {
        self.xmat.mat3(9 * self.torso)
    }

    fn reading(&self, wrenches: [[f64; 6]; 2]) -> Reading {
        let f = self.free_qpos;
        let w = self.free_dof;
        Reading {
            wrenches,
            quat: [0, 1, 2, 3].map(|i| self.qpos.get(f + 3 + i)),
            rate: times(&self.torso_rotation(), self.qvel.vec3(w + 3)),
            q: self.qpos_adr.iter().map(|&i| self.qpos.get(i)).collect(),
        }
    }

    /// The scenario's pushes active at `t` on the torso, as one wrench at its centre of mass
    /// (`MujocoRobot.push`).
    fn push(&self, pushes: &[Push], t: f64) {
        let mut wrench = [0.0; 6];
        let com = self.xipos.vec3(3 * self.torso);
        for p in pushes.iter().filter(|p| p.start <= t && t < p.end) {
            for (w, f) in wrench.iter_mut().zip(p.force) {
                *w += f;
            }
            if let Some(point) = p.point {
                let o = self.xpos.vec3(3 * self.torso);
                let r = times(&self.torso_rotation(), point);
                let at = [o[0] + r[0], o[1] + r[1], o[2] + r[2]];
                let c = cross(sub(at, com), p.force);
                for (w, c) in wrench[3..].iter_mut().zip(c) {
                    *w += c;
                }
            }
        }
        for (i, v) in wrench.iter().enumerate() {
            self.xfrc_applied.set(6 * self.torso + i, *v);
        }
    }
}

/// A step's landing as `walk` books it: index, swing foot, kind, commanded and achieved (x m,
/// y m, yaw rad) relative to the stance sole.
type FootprintRow = (usize, String, String, (f64, f64, f64), (f64, f64, f64));

/// A push as `walk` passes it: start s, end s, force N, point m or None.
type PushArg = (f64, f64, (f64, f64, f64), Option<(f64, f64, f64)>);

/// A push of the scenario: from `start` to `end` s, `force` N (world), at `point` m in the
/// torso link's frame or at its centre of mass.
struct Push {
    start: f64,
    end: f64,
    force: [f64; 3],
    point: Option<[f64; 3]>,
}

/// The measured ZMP on the planned soles (`cop_on_planned_soles`), None when no foot is loaded.
fn cop_on_planned_soles(
    r: &BodyReference,
    w: &[[f64; 6]; 2],
    threshold: f64,
) -> Option<(f64, f64)> {
    let (mut x, mut y, mut total) = (0.0, 0.0, 0.0);
    for (sole, w) in [r.left, r.right].iter().zip(w) {
        let fz = w[2];
        // A NaN force is no load, as in the Python loop's `not fz > threshold`.
        if fz.is_nan() || fz <= threshold {
            continue;
        }
        let (cx, cy) = (-w[4] / fz, w[3] / fz);
        let (c, s) = (sole.yaw.cos(), sole.yaw.sin());
        x += fz * (sole.x + c * cx - s * cy);
        y += fz * (sole.y + s * cx + c * cy);
        total += fz;
    }
    (total > 0.0).then(|| (x / total, y / total))
}

#[pymethods]
impl MujocoLoop {
    /// The loop over a `MujocoRobot`'s model and data: `libmujoco`, the path of the library
    /// the `mujoco` package loaded; `model`, `data`, its `MjModel` and `MjData`; `arrays`, a dict
    /// of their NumPy views (qpos, qvel, ctrl, qfrc_applied, xfrc_applied, sensordata,
    /// site_xpos, site_xmat, xpos, xmat, xipos, actuator_biasprm); `servos`, a dict of the
    /// per-servo addresses and constants (qpos, dof, ctrl, acts, kp, kd, den, bias, effort,
    /// velocity_limit); `sites`, a dict of sensor_adr, sole_site, torso, free_qpos, free_dof;
    /// `torque_limit`, `clamp_passes`, `state_sig` and `state_size` as `MujocoRobot` has them.
    #[new]
    #[pyo3(signature = (libmujoco, model, data, arrays, servos, sites, torque_limit, clamp_passes, state_sig, state_size))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        libmujoco: &str,
        model: &Bound<'_, PyAny>,
        data: &Bound<'_, PyAny>,
        arrays: &Bound<'_, PyDict>,
        servos: &Bound<'_, PyDict>,
        sites: &Bound<'_, PyDict>,
        torque_limit: bool,
        clamp_passes: usize,
        state_sig: c_int,
        state_size: usize,
    ) -> PyResult<Self> {
        let (step, get_state, set_state) = mujoco_functions(libmujoco)?;
        let address =
            |o: &Bound<'_, PyAny>| -> PyResult<usize> { o.getattr("_address")?.extract() };
        let mut keep: Vec<Py<PyAny>> = vec![model.clone().unbind(), data.clone().unbind()];
        let mut buf = |name: &str| -> PyResult<Buf> {
            let a = arrays
                .get_item(name)?
                .ok_or_else(|| PyValueError::new_err(format!("arrays: no {name}")))?;
            let b = Buf::of(name, &a)?;
            keep.push(a.unbind());
            Ok(b)
        };
        let (qpos, qvel, ctrl) = (buf("qpos")?, buf("qvel")?, buf("ctrl")?);
        let (qfrc_applied, xfrc_applied) = (buf("qfrc_applied")?, buf("xfrc_applied")?);
        let (sensordata, site_xpos, site_xmat) =
            (buf("sensordata")?, buf("site_xpos")?, buf("site_xmat")?);
        let (xpos, xmat, xipos) = (buf("xpos")?, buf("xmat")?, buf("xipos")?);
        let biasprm = buf("actuator_biasprm")?;
        // mjNBIAS: MuJoCo's actuators carry 10 bias parameters each (the PD gains at 1 and 2).
        let (_, bias_cols): (usize, usize) = item(arrays, "actuator_biasprm")?
            .getattr("shape")?
            .extract()?;
        if bias_cols != 10 {
            return Err(PyValueError::new_err(format!(
                "actuator_biasprm: 10 columns (mjNBIAS), got {bias_cols}"
            )));
        }
        let ints = |d: &Bound<'_, PyDict>, name: &str| -> PyResult<Vec<usize>> {
            indices(name, item(d, name)?.extract()?)
        };
        let floats = |name: &str| -> PyResult<Vec<f64>> { item(servos, name)?.extract() };
        let kp = floats("kp")?;
        let n = kp.len();
        let bias: Vec<[f64; 2]> = item(servos, "bias")?.extract()?;
        let s = LoopShape {
            qpos_adr: ints(servos, "qpos")?,
            dof_adr: ints(servos, "dof")?,
            ctrl_adr: ints(servos, "ctrl")?,
            acts: ints(servos, "acts")?,
        };
        let (kd, den, effort, velocity_limit) = (
            floats("kd")?,
            floats("den")?,
            floats("effort")?,
            floats("velocity_limit")?,
        );
        let lens = [
            s.qpos_adr.len(),
            s.dof_adr.len(),
            s.ctrl_adr.len(),
            s.acts.len(),
            kd.len(),
            den.len(),
            bias.len(),
            effort.len(),
            velocity_limit.len(),
        ];
        if lens.iter().any(|&l| l != n) {
            return Err(PyValueError::new_err(format!(
                "servos: {n} of each, got {lens:?}"
            )));
        }
        let two = |name: &str| -> PyResult<[usize; 2]> {
            let v = ints(sites, name)?;
            v.try_into()
                .map_err(|_| PyValueError::new_err(format!("sites: {name}, two")))
        };
        let one = |name: &str| -> PyResult<usize> { item(sites, name)?.extract() };
        let l = MujocoLoop {
            step,
            get_state,
            set_state,
            model: address(model)? as *const c_void,
            data: address(data)? as *mut c_void,
            keep,
            qpos,
            qvel,
            ctrl,
            qfrc_applied,
            xfrc_applied,
            sensordata,
            site_xpos,
            site_xmat,
            xpos,
            xmat,
            xipos,
            biasprm,
            qpos_adr: s.qpos_adr,
            dof_adr: s.dof_adr,
            ctrl_adr: s.ctrl_adr,
            acts: s.acts,
            kp,
            kd,
            den,
            bias,
            effort,
            velocity_limit,
            sensor_adr: two("sensor_adr")?,
            sole_site: two("sole_site")?,
            torso: one("torso")?,
            free_qpos: one("free_qpos")?,
            free_dof: one("free_dof")?,
            torque_limit,
            clamp_passes: clamp_passes.max(1),
            state_sig,
            state: vec![0.0; state_size],
            any_held: true,
            targets: vec![0.0; n],
            rates: vec![0.0; n],
            torque: vec![0.0; n],
            demanded: vec![0.0; n],
            signs: vec![0.0; n],
            next_signs: vec![0.0; n],
            velocity_clamped: vec![false; n],
        };
        // Every address the loop reads, checked once against the arrays' lengths.
        let fits = |b: &Buf, last: usize| last < b.len;
        let ok = l.qpos_adr.iter().all(|&i| fits(&l.qpos, i))
            && l.dof_adr
                .iter()
                .all(|&i| fits(&l.qvel, i) && fits(&l.qfrc_applied, i))
            && l.ctrl_adr.iter().all(|&i| fits(&l.ctrl, i + 1))
            && l.acts.iter().all(|&a| fits(&l.biasprm, a * 10 + 2))
            && l.sensor_adr.iter().all(|&a| fits(&l.sensordata, a + 9))
            && l.sole_site
                .iter()
                .all(|&s| fits(&l.site_xpos, 3 * s + 2) && fits(&l.site_xmat, 9 * s + 8))
            && fits(&l.xpos, 3 * l.torso + 2)
            && fits(&l.xipos, 3 * l.torso + 2)
            && fits(&l.xmat, 9 * l.torso + 8)
            && fits(&l.xfrc_applied, 6 * l.torso + 5)
            && fits(&l.qpos, l.free_qpos + 6)
            && fits(&l.qvel, l.free_dof + 5);
        if !ok {
            return Err(PyValueError::new_err(
                "MujocoLoop: an address beyond MuJoCo's arrays",
            ));
        }
        Ok(l)
    }

    /// Plays the walk: `first`, the walker's first tick (already taken, for the rest pose);
    /// then up to `max_ticks` ticks of the loop (see the module's header). `delay`: the
    /// sensors' delay, ticks; `threshold`: a loaded foot's normal force, N; `fall_height`, m,
    /// and `fall_tilt_deg`: a fall; `pushes`: (start s, end s, (fx, fy, fz) N, point m or None);
    /// `progress(t)` every 1000 ticks. Returns a dict of the walk's figures (the fields of
    /// `WalkReport` and the raw per-tick errors), and with `log` its `rows`, one per tick: the
    /// tick's index, the planned support (0 both feet, 1 left, 2 right), then LOG_COLUMNS from
    /// the reference ZMP on (NaN for a measured ZMP without a loaded foot).
    /// With `push_stepping` the step planner moves the next footprints to catch a push, from
    /// the capture point of the torso's lean as the controller read it, exactly as `gaitmix
    /// sim --push-stepping` does (`gaitmix_mixer::capture::PushStepping`, its default
    /// parameters at the robot's torso height); the dict's `captured` lists each move: (tick
    /// time s, the footprint asked, the footprint made, each (forward mm, sideward mm, turn
    /// deg)).
    #[pyo3(signature = (walker, controller, first, max_ticks, delay, threshold, fall_height, fall_tilt_deg, pushes, progress=None, log=false, push_stepping=false))]
    #[allow(clippy::too_many_arguments)]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        walker: &mut Walker,
        controller: &mut Controller,
        first: &Tick,
        max_ticks: usize,
        delay: usize,
        threshold: f64,
        fall_height: f64,
        fall_tilt_deg: f64,
        pushes: Vec<PushArg>,
        progress: Option<Bound<'py, PyAny>>,
        log: bool,
        push_stepping: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let pushes: Vec<Push> = pushes
            .into_iter()
            .map(|(start, end, f, p)| Push {
                start,
                end,
                force: [f.0, f.1, f.2],
                point: p.map(|p| [p.0, p.1, p.2]),
            })
            .collect();
        // The scenario's own bounds on each push (its start, duration, force and point).
        for (i, p) in pushes.iter().enumerate() {
            let same = gaitmix_mixer::scenario::Push {
                t: p.start,
                duration: p.end - p.start,
                force: p.force,
                point: p.point,
            };
            if let Some((key, value, why)) = same.out_of_range() {
                return Err(PyValueError::new_err(format!(
                    "pushes[{i}]: {key} {value} {why}"
                )));
            }
        }
        let dt = walker.dt;
        let n = self.kp.len();
        let mut readings: std::collections::VecDeque<Reading> =
            std::collections::VecDeque::with_capacity(delay + 2);
        readings.push_back(self.reading([[0.0; 6]; 2]));
        let mut current: Option<Current> = None;
        let mut footprints: Vec<FootprintRow> = Vec::new();
        let mut kinds: Vec<String> = Vec::new();
        let mut errors: Vec<f64> = Vec::new();
        let mut rows: Vec<[f64; 14]> = Vec::new();
        let (mut steps, mut ik_failures) = (0usize, 0usize);
        let (mut min_h, mut max_tilt, mut max_offset) = (f64::INFINITY, 0.0f64, 0.0f64);
        let (mut max_torque, mut max_demanded, mut max_velocity) = (0.0f64, 0.0f64, 0.0f64);
        let mut torque_ticks = vec![0u64; n];
        let mut velocity_ticks = vec![0u64; n];
        let (mut fell, mut fell_at, mut cut, mut sim_s) = (false, None, true, 0.0);
        let mut tick = TickView::of(first);
        let mut stepping = push_stepping.then(|| {
            PushStepping::new(CaptureParams {
                enabled: true,
                height: controller.torso_height(),
                ..CaptureParams::default()
            })
        });
        let mut captured: Vec<Captured> = Vec::new();
        let mut rs_tick = None;
        for k in 0..max_ticks {
            if k > 0 {
                let t = walker.next_stepping(stepping.as_ref(), &mut captured);
                tick = TickView::of(&Tick::from_rs(&t));
                rs_tick = Some(t);
            }
            // A step ended: where the swing sole landed, relative to the stance sole.
            if tick.started || (tick.at_rest && current.is_some()) {
                if let Some(c) = current.take() {
                    footprints.push((
                        c.index,
                        c.foot,
                        c.kind,
                        relative(c.planned_stance, c.landing),
                        relative(self.sole_pose(c.stance), self.sole_pose(1 - c.stance)),
                    ));
                }
                if tick.started
                    && let Some(step) = walker.current_step()
                {
                    steps += 1;
                    kinds.push(format!(
                        "{}{}",
                        step.kind,
                        if tick.stopping { "*" } else { "" }
                    ));
                    let stance = if step.foot == "left" { 1 } else { 0 };
                    let sole = [tick.reference.left, tick.reference.right][stance];
                    current = Some(Current {
                        index: steps,
                        foot: step.foot.clone(),
                        kind: step.kind.clone(),
                        stance,
                        planned_stance: (sole.x, sole.y, sole.yaw),
                        landing: step.landing,
                    });
                }
            }
            // Push stepping within the step being played (after the bookkeeping, which has
            // just booked a step that starts on this tick): the step moved, its landing too.
            if let (Some(st), Some(t)) = (stepping.as_mut(), rs_tick.as_ref())
                && let Some((asked, made)) = walker.capture_on_tick(st, t)
            {
                captured.push((k as f64 * dt, asked, made));
                if let (Some(c), Some(step)) = (current.as_mut(), walker.current_step()) {
                    c.landing = step.landing;
                }
            }
            let sensed = readings
                .front()
                .cloned()
                .unwrap_or_else(|| self.reading([[0.0; 6]; 2]));
            let feet = sensed.wrenches.map(|w| FootSensing::Wrench {
                force: [w[0], w[1], w[2]],
                moment: [w[3], w[4], w[5]],
            });
            let [qw, qx, qy, qz] = sensed.quat;
            let sensors = SensorReadings {
                feet,
                torso_rotation: UnitQuaternion::from_quaternion(Quaternion::new(qw, qx, qy, qz)),
                torso_rate: Vector3::new(sensed.rate[0], sensed.rate[1], sensed.rate[2]),
                q: &sensed.q,
            };
            let lean = sensors.lean();
            let status = controller.step_with(&tick.reference, sensors);
            if let Some(st) = stepping.as_mut() {
                st.observe(Some(lean));
            }
            if status.legs.is_err() {
                ik_failures += 1;
            }
            // The servos' setpoints (`MujocoRobot.command`).
            {
                let (t, r) = controller.targets_and_rates();
                self.targets.copy_from_slice(t);
                self.rates.copy_from_slice(r);
            }
            for j in 0..n {
                self.ctrl.set(self.ctrl_adr[j], self.targets[j]);
                self.ctrl.set(self.ctrl_adr[j] + 1, self.rates[j]);
            }
            if !pushes.is_empty() {
                self.push(&pushes, k as f64 * dt);
            }
            self.physics();
            let wrenches = [self.foot_wrench(0), self.foot_wrench(1)];
            readings.push_back(self.reading(wrenches));
            while readings.len() > delay + 1 {
                readings.pop_front();
            }
            // Ground truth against this tick's reference.
            let zmp = cop_on_planned_soles(&tick.reference, &wrenches, threshold);
            if let Some(z) = zmp {
                errors.push((z.0 - tick.reference.zmp[0]).hypot(z.1 - tick.reference.zmp[1]));
            }
            let h = self.xpos.get(3 * self.torso + 2);
            let tilt = self.torso_rotation()[2][2]
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees();
            min_h = min_h.min(h);
            max_tilt = max_tilt.max(tilt);
            max_offset = max_offset.max(status.offset[0].hypot(status.offset[1]));
            for j in 0..n {
                let qd = self.qvel.get(self.dof_adr[j]).abs();
                max_torque = max_torque.max(self.torque[j].abs() / self.effort[j]);
                max_demanded = max_demanded.max(self.demanded[j].abs() / self.effort[j]);
                max_velocity = max_velocity.max(qd / self.velocity_limit[j]);
                if self.signs[j] != 0.0 || self.torque[j].abs() >= self.effort[j] {
                    torque_ticks[j] += 1;
                }
                if self.velocity_clamped[j] || qd >= self.velocity_limit[j] {
                    velocity_ticks[j] += 1;
                }
            }
            sim_s = (k + 1) as f64 * dt;
            if log {
                let r = &tick.reference;
                let support = if r.left.z > 0.0 {
                    2.0
                } else if r.right.z > 0.0 {
                    1.0
                } else {
                    0.0
                };
                let o = self.xpos.vec3(3 * self.torso);
                let (zx, zy) = zmp.unwrap_or((f64::NAN, f64::NAN));
                rows.push([
                    k as f64,
                    support,
                    r.zmp[0],
                    r.zmp[1],
                    zx,
                    zy,
                    status.offset[0],
                    status.offset[1],
                    wrenches[0][2],
                    wrenches[1][2],
                    o[0],
                    o[1],
                    o[2],
                    tilt,
                ]);
            }
            if k % 1000 == 0
                && let Some(p) = &progress
            {
                p.call1((k as f64 * dt,))?;
            }
            if h < fall_height || tilt > fall_tilt_deg {
                fell = true;
                fell_at = Some(k as f64 * dt);
                cut = false;
                break;
            }
            if walker.is_finished() && current.is_none() {
                cut = false;
                break;
            }
        }
        let out = PyDict::new(py);
        out.set_item("footprints", footprints)?;
        out.set_item("steps", steps)?;
        out.set_item("kinds", kinds)?;
        out.set_item("fell", fell)?;
        out.set_item("fell_at", fell_at)?;
        out.set_item("cut", cut)?;
        out.set_item("errors", PyArray1::from_vec(py, errors))?;
        out.set_item("ik_failures", ik_failures)?;
        let fp = |f: &gaitmix_mixer::footprint::Footprint| {
            (f.forward * 1e3, f.sideward * 1e3, f.turn.to_degrees())
        };
        let moves: Vec<_> = captured
            .iter()
            .map(|(t, asked, made)| (*t, fp(asked), fp(made)))
            .collect();
        out.set_item("captured", moves)?;
        for (key, v) in [
            ("min_torso_height", min_h),
            ("max_tilt_deg", max_tilt),
            ("max_offset", max_offset),
            ("max_torque_ratio", max_torque),
            ("max_demanded_ratio", max_demanded),
            ("max_velocity_ratio", max_velocity),
            ("sim_s", sim_s),
        ] {
            out.set_item(key, v)?;
        }
        out.set_item("torque_ticks", torque_ticks)?;
        out.set_item("velocity_ticks", velocity_ticks)?;
        if log {
            let flat: Vec<f64> = rows.iter().flatten().copied().collect();
            let a = PyArray1::from_vec(py, flat).reshape([rows.len(), 14])?;
            out.set_item("rows", a)?;
        }
        Ok(out)
    }
}

/// The per-servo addresses of a loop, read together.
struct LoopShape {
    qpos_adr: Vec<usize>,
    dof_adr: Vec<usize>,
    ctrl_adr: Vec<usize>,
    acts: Vec<usize>,
}

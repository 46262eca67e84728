//! `gaitmix.simulate`: the closed loop of Figure 8 on the simulated robot, and its `SimReport`.

use std::path::PathBuf;

use gaitmix_core::load::LoadedRobot;
use gaitmix_mixer::footprint::Footprint;
use gaitmix_mixer::main_planner::{Script, TimedInput};
use gaitmix_mixer::planner::Input;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert::{Landing, PushArgs, first_foot, side_name};
use crate::errors::Error;
use crate::robot::{Robot, library_bytes, robot_or_h6};
use crate::scenario::Scenario;

/// The outcome of a closed-loop run on the simulated robot.
#[pyclass(module = "gaitmix", frozen, get_all)]
pub(crate) struct SimReport {
    /// Steps played.
    steps: usize,
    /// Kinds of the steps played, in order (`*` marks an automatic stopping step).
    kinds: Vec<String>,
    /// True when the torso fell below 80 % of its nominal height or tilted beyond 15 degrees.
    fell: bool,
    /// When it fell, s.
    fell_at: Option<f64>,
    /// Share of the ticks with ground contact whose centre of pressure lies at least 10 mm inside
    /// the support polygon.
    zmp_inside: f64,
    /// Mean |centre of pressure - reference ZMP|, m, unfiltered (each foot's exact centre of
    /// pressure placed on its planned sole).
    zmp_error_avg: f64,
    /// 95th percentile of the same, m.
    zmp_error_p95: f64,
    /// RMS of |load-cell centre of pressure - exact one|, m: the sensor noise the balancer sees.
    sensed_error_rms: f64,
    /// Largest footprint error (landed swing sole relative to the stance sole), m.
    max_footprint_error: f64,
    /// Largest footprint yaw error, rad.
    max_footprint_yaw_error: f64,
    /// Largest drift of a landing in the world, m.
    max_world_drift: f64,
    /// Lowest torso height, m.
    min_torso_height: f64,
    /// Largest torso tilt, rad.
    max_tilt: f64,
    /// Simulated time, s.
    sim_s: f64,
    /// Wall-clock time, s.
    wall_s: f64,
    /// Simulated over wall-clock time.
    real_time_factor: f64,
    /// Per step: foot, commanded and achieved landing in the world (x m, y m, yaw rad).
    footprints: Vec<Landing>,
    /// Refused footprints: index (footprints) or tick (inputs), (forward mm, sideward mm,
    /// turn deg), reason.
    rejected: Vec<(usize, (f64, f64, f64), String)>,
    /// Messages written to the log.
    log_messages: u64,
    /// Steps moved to catch a push (`push_stepping`): (time asked s, (forward mm, sideward mm,
    /// turn deg) as asked, as stepped).
    captured: Vec<(f64, MmDeg, MmDeg)>,
    /// Largest capture point deviation estimated from the torso's lean and rate, m.
    max_capture_deviation: f64,
    /// Per joint (`Robot.joint_names` order): (name, physics steps whose servo torque was at the
    /// joint's torque limit, steps at its velocity limit). Joints held welded count nothing.
    saturated_ticks: Vec<(String, u64, u64)>,
    /// Largest |servo torque| / torque limit over all joints and steps.
    max_torque_ratio: f64,
}

#[pymethods]
impl SimReport {
    fn __repr__(&self) -> String {
        format!(
            "SimReport(steps={}, fell={}, zmp_inside={:.4}, max_footprint_error={:.2} mm, real_time_factor={:.2})",
            self.steps,
            if self.fell { "True" } else { "False" },
            self.zmp_inside,
            self.max_footprint_error * 1e3,
            self.real_time_factor
        )
    }
}

/// Longest closed-loop run `simulate` accepts, s.
const MAX_SIM_S: f64 = 3600.0;

/// Runs footprints or a joystick timeline on the simulated robot in the closed loop of the
/// paper's Figure 8 (rapier3d, PD servo, sole sensors, online balancer), releasing the GIL.
#[pyfunction]
#[pyo3(signature = (
    footprints=None, inputs=None, *, scenario=None, robot=None, library=None, first="left", balancer=true,
    log=None, servo_all=false, noise_n=0.0, seed=7, pushes=None, max_s=300.0,
    push_stepping=false, capture_gain=1.0, capture_threshold=0.02, capture_growth=12.0,
    capture_mid_step=true, capture_quick=true, capture_lateral=0.0, capture_lateral_mid_step=1.0,
    friction=1.0, sensor_delay_ms=0, mass_error=0.0, com_error_mm=0.0
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn simulate(
    py: Python<'_>,
    footprints: Option<Vec<(f64, f64, f64)>>,
    inputs: Option<Vec<(f64, f64, f64, f64)>>,
    scenario: Option<&Scenario>,
    robot: Option<&Robot>,
    library: Option<PathBuf>,
    first: &str,
    balancer: bool,
    log: Option<PathBuf>,
    servo_all: bool,
    noise_n: f64,
    seed: u64,
    pushes: Option<Vec<PushArgs>>,
    max_s: f64,
    push_stepping: bool,
    capture_gain: f64,
    capture_threshold: f64,
    capture_growth: f64,
    capture_mid_step: bool,
    capture_quick: bool,
    capture_lateral: f64,
    capture_lateral_mid_step: f64,
    friction: f64,
    sensor_delay_ms: usize,
    mass_error: f64,
    com_error_mm: f64,
) -> PyResult<SimReport> {
    use gaitmix_sim::closed_loop::{LoopConfig, Push, run};
    let (list, timeline): (Vec<Footprint>, Vec<TimedInput>) = match (footprints, inputs, scenario) {
        (None, None, Some(_)) => (Vec::new(), Vec::new()),
        (Some(f), None, None) => (
            f.iter()
                .map(|&(x, y, t)| Footprint::from_mm_deg(x, y, t))
                .collect(),
            Vec::new(),
        ),
        (None, Some(i), None) => (
            Vec::new(),
            i.iter()
                .map(|&(t, forward, sideward, turn)| TimedInput {
                    t,
                    input: Input {
                        forward,
                        sideward,
                        turn,
                    },
                })
                .collect(),
        ),
        _ => {
            return Err(PyValueError::new_err(
                "give one of footprints=[(forward_mm, sideward_mm, turn_deg), ...], inputs=[(t_s, forward, sideward, turn), ...] or scenario=Scenario",
            ));
        }
    };
    if timeline.iter().any(|i| !i.t.is_finite()) {
        return Err(PyValueError::new_err("input times must be finite"));
    }
    for (k, i) in timeline.iter().enumerate() {
        i.input.check().map_err(|source| Error::Input {
            at: format!("inputs[{k}]"),
            source,
        })?;
    }
    if timeline.windows(2).any(|w| w[1].t < w[0].t) {
        return Err(PyValueError::new_err(
            "input times must be in increasing order",
        ));
    }
    let script = if let Some(sc) = scenario {
        sc.inner.script()
    } else if timeline.is_empty() {
        Script::Footprints {
            list: &list,
            clamp: false,
            step_times: &[],
        }
    } else {
        Script::Timeline(&timeline)
    };
    if !(max_s.is_finite() && max_s > 0.0 && max_s <= MAX_SIM_S) {
        return Err(PyValueError::new_err(format!(
            "max_s must be in (0, {MAX_SIM_S}] s"
        )));
    }
    if !(noise_n.is_finite() && noise_n >= 0.0) {
        return Err(PyValueError::new_err("noise_n must be finite and >= 0"));
    }
    let pushes: Vec<Push> = pushes
        .unwrap_or_default()
        .into_iter()
        .map(|(t, duration, fx, fy, fz)| Push::at_com(t, duration, [fx, fy, fz]))
        .collect();
    for (i, p) in pushes.iter().enumerate() {
        if let Some((key, value, why)) = p.out_of_range() {
            return Err(PyValueError::new_err(format!(
                "pushes[{i}]: {key} {value} {why}"
            )));
        }
    }
    let robot = robot_or_h6(robot)?;
    let lib = library_bytes(library.as_deref())?;
    let mut cfg = LoopConfig::for_robot(&robot);
    cfg.first = match scenario {
        Some(sc) => sc.inner.first,
        None => first_foot(first)?,
    };
    // A scenario's cadence, on the library's pace families (a step time per step).
    if let Some(sc) = scenario {
        cfg.cadence = sc.inner.cadence;
    }
    cfg.paces = gaitmix_robots::paces(library.as_deref()).map_err(Error::Paces)?;
    cfg.balancer.enabled = balancer;
    cfg.sim.weld_upper_body = !servo_all;
    if noise_n > 0.0 {
        cfg.sim.noise = Some(gaitmix_sim::sensors::SensorNoise {
            seed,
            force_std: noise_n,
        });
    }
    // The scenario's own pushes, then those given here.
    cfg.pushes = match scenario {
        Some(sc) => sc.inner.pushes.iter().copied().chain(pushes).collect(),
        None => pushes,
    };
    cfg.max_s = max_s;
    if !(capture_gain.is_finite() && (0.0..=10.0).contains(&capture_gain)) {
        return Err(PyValueError::new_err("capture_gain must be in [0, 10]"));
    }
    if !(capture_threshold.is_finite() && (0.0..=1.0).contains(&capture_threshold)) {
        return Err(PyValueError::new_err(
            "capture_threshold must be in [0, 1] m",
        ));
    }
    cfg.capture.enabled = push_stepping;
    cfg.capture.gain = capture_gain;
    cfg.capture.threshold = capture_threshold;
    if !(capture_growth.is_finite() && (1.0..=100.0).contains(&capture_growth)) {
        return Err(PyValueError::new_err("capture_growth must be in [1, 100]"));
    }
    cfg.capture.max_growth = capture_growth;
    cfg.capture.mid_step = capture_mid_step;
    cfg.capture.quick = capture_quick;
    if !(capture_lateral.is_finite() && (0.0..=1.0).contains(&capture_lateral)) {
        return Err(PyValueError::new_err("capture_lateral must be in [0, 1]"));
    }
    cfg.capture.lateral = capture_lateral;
    if !(capture_lateral_mid_step.is_finite() && (0.0..=1.0).contains(&capture_lateral_mid_step)) {
        return Err(PyValueError::new_err(
            "capture_lateral_mid_step must be in [0, 1]",
        ));
    }
    cfg.capture.lateral_mid_step = capture_lateral_mid_step;
    if !(friction.is_finite() && friction > 0.0) {
        return Err(PyValueError::new_err("friction must be finite and > 0"));
    }
    cfg.sim.friction = friction;
    if sensor_delay_ms > 1000 {
        return Err(PyValueError::new_err(
            "sensor_delay_ms must be in [0, 1000]",
        ));
    }
    // Whole ticks of the sample period (1 ms).
    cfg.sim.sensor_delay = (sensor_delay_ms as f64 * 1e-3 / cfg.sim.dt).round() as usize;
    if !(mass_error.is_finite() && (0.0..1.0).contains(&mass_error)) {
        return Err(PyValueError::new_err("mass_error must be in [0, 1)"));
    }
    if !(com_error_mm.is_finite() && com_error_mm >= 0.0) {
        return Err(PyValueError::new_err(
            "com_error_mm must be finite and >= 0",
        ));
    }
    if mass_error > 0.0 || com_error_mm > 0.0 {
        cfg.sim.model_error = Some(gaitmix_sim::world::ModelError {
            seed,
            mass: mass_error,
            com: com_error_mm * 1e-3,
        });
    }
    let robot: &LoadedRobot = &robot;
    let result = py.detach(|| run(robot, lib, script, &cfg, log.as_deref(), &mut |_| {}));
    let r = result.map_err(Error::Loop)?;
    Ok(SimReport {
        steps: r.steps,
        kinds: r.kinds.clone(),
        fell: r.fell,
        fell_at: r.fell_at,
        zmp_inside: r.zmp_inside,
        zmp_error_avg: r.zmp_error_avg,
        zmp_error_p95: r.zmp_error_p95,
        sensed_error_rms: r.sensed_error_rms,
        max_footprint_error: r.max_footprint_error(),
        max_footprint_yaw_error: r.max_footprint_yaw_error(),
        max_world_drift: r.max_world_drift(),
        min_torso_height: r.min_torso_height,
        max_tilt: r.max_tilt,
        sim_s: r.sim_s,
        wall_s: r.wall_s,
        real_time_factor: r.real_time_factor(),
        footprints: r
            .footprints
            .iter()
            .map(|f| {
                (
                    side_name(f.foot).to_string(),
                    (f.commanded.x, f.commanded.y, f.commanded.yaw),
                    (f.achieved.x, f.achieved.y, f.achieved.yaw),
                )
            })
            .collect(),
        rejected: r
            .rejected
            .iter()
            .map(|x| {
                (
                    x.at,
                    (
                        x.footprint.forward * 1e3,
                        x.footprint.sideward * 1e3,
                        x.footprint.turn.to_degrees(),
                    ),
                    x.error.to_string(),
                )
            })
            .collect(),
        log_messages: r.log_messages,
        captured: r
            .captured
            .iter()
            .map(|(t, a, b)| (*t, mm_deg(a), mm_deg(b)))
            .collect(),
        max_capture_deviation: r.max_capture_deviation,
        saturated_ticks: robot
            .joint_names
            .iter()
            .enumerate()
            .map(|(k, n)| {
                let s = &r.saturation;
                let at = |v: &[u64]| v.get(k).copied().unwrap_or(0);
                (n.clone(), at(&s.torque_ticks), at(&s.velocity_ticks))
            })
            .collect(),
        max_torque_ratio: r
            .saturation
            .max_torque_ratio
            .iter()
            .copied()
            .fold(0.0, f64::max),
    })
}

/// A footprint in the units of scenario files: (forward mm, sideward mm, turn deg).
type MmDeg = (f64, f64, f64);

/// A footprint as a [`MmDeg`].
fn mm_deg(f: &Footprint) -> MmDeg {
    (f.forward * 1e3, f.sideward * 1e3, f.turn.to_degrees())
}

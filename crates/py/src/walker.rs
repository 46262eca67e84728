//! `gaitmix.Walker`: the walking pattern generator and the sequence manager of one robot, with
//! its `Step` and `Tick` values.

use std::path::PathBuf;
use std::sync::Arc;

use gaitmix_mixer::capture::{Capturing, PushStepping};
use gaitmix_mixer::footprint::Footprint;
use gaitmix_mixer::main_planner::{MainPlanner, PlannerEvent};
use gaitmix_mixer::planner::Input;
use gaitmix_mixer::scenario::Scenario as RsScenario;
use gaitmix_mixer::sequence::Tick as RsTick;
use gaitmix_mixer::step::Step as RsStep;
use gaitmix_mixer::walker::Walker as RsWalker;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert::{Pose4, first_foot, pose4, side_name};
use crate::errors::Error;
use crate::robot::{Robot, library_bytes, robot_or_h6};
use crate::scenario::Scenario;

/// Columns of [`Walker::ticks`], in order.
pub(crate) const TICK_COLUMNS: [&str; 18] = [
    "t",
    "torso_x",
    "torso_y",
    "torso_z",
    "torso_yaw",
    "left_x",
    "left_y",
    "left_z",
    "left_yaw",
    "right_x",
    "right_y",
    "right_z",
    "right_yaw",
    "zmp_x",
    "zmp_y",
    "step_started",
    "request_next",
    "stopping",
];

/// Most ticks [`Walker::ticks`] takes at once: one hour at 1 ms.
pub(crate) const MAX_TICKS: usize = 3_600_000;

/// One mixed step, as the generator planned it.
#[pyclass(module = "gaitmix", frozen, get_all)]
#[derive(Clone)]
pub(crate) struct Step {
    /// "Start", "Normal", "Stop", "StartTurn", "RegularTurn" or "EndTurn".
    pub(crate) kind: String,
    /// The swing foot, "left" or "right".
    pub(crate) foot: String,
    /// The footprint it realises: forward mm, sideward mm (outward from the neutral stance), turn
    /// degrees.
    footprint: (f64, f64, f64),
    /// Where the swing sole lands in the world: x m, y m, yaw rad.
    pub(crate) landing: (f64, f64, f64),
    /// 1 ms samples, both boundaries included.
    samples: usize,
    /// Duration, s.
    duration: f64,
}

impl Step {
    fn from_rs(s: &RsStep, dt: f64) -> Self {
        let l = s.landing();
        Step {
            kind: format!("{:?}", s.kind),
            foot: side_name(s.swing).to_string(),
            footprint: (
                s.footprint.forward * 1e3,
                s.footprint.sideward * 1e3,
                s.footprint.turn.to_degrees(),
            ),
            landing: (l.x, l.y, l.yaw),
            samples: s.samples,
            duration: s.duration(dt),
        }
    }
}

#[pymethods]
impl Step {
    fn __repr__(&self) -> String {
        format!(
            "Step(kind={:?}, foot={:?}, footprint=({:.1} mm, {:.1} mm, {:.1} deg), duration={:.3} s)",
            self.kind,
            self.foot,
            self.footprint.0,
            self.footprint.1,
            self.footprint.2,
            self.duration
        )
    }
}

/// One output of the sequence manager.
#[pyclass(module = "gaitmix", frozen, get_all)]
pub(crate) struct Tick {
    /// Time since the walker was created, s.
    t: f64,
    /// Torso (x, y, z, yaw), m and rad, world frame.
    torso: Pose4,
    /// Left sole (x, y, z, yaw).
    left: Pose4,
    /// Right sole (x, y, z, yaw).
    right: Pose4,
    /// Reference ZMP (x, y), m.
    zmp: (f64, f64),
    /// Kind of the step playing, None at rest.
    pub(crate) kind: Option<String>,
    /// Sample index inside the step.
    index: usize,
    /// True on a step's first sample.
    pub(crate) step_started: bool,
    /// True when the walker wants the next footprint (100 ms before the end, or at rest).
    request_next: bool,
    /// True while an automatic stopping step plays.
    pub(crate) stopping: bool,
}

impl Tick {
    /// The body reference this tick carries.
    pub(crate) fn reference(&self) -> gaitmix_core::pose::BodyReference {
        let p = |v: Pose4| gaitmix_core::pose::LevelPose::new(v.0, v.1, v.2, v.3);
        gaitmix_core::pose::BodyReference {
            torso: p(self.torso),
            left: p(self.left),
            right: p(self.right),
            zmp: [self.zmp.0, self.zmp.1],
            single_support: self.left.2 > gaitmix_core::pose::ON_GROUND_M
                || self.right.2 > gaitmix_core::pose::ON_GROUND_M,
        }
    }

    pub(crate) fn from_rs(t: &RsTick) -> Self {
        let s = &t.sample;
        Tick {
            t: t.t,
            torso: pose4(&s.torso),
            left: pose4(&s.left),
            right: pose4(&s.right),
            zmp: (s.zmp[0], s.zmp[1]),
            kind: t.kind.map(|k| format!("{k:?}")),
            index: t.index,
            step_started: t.step_started,
            request_next: t.request_next,
            stopping: t.stopping,
        }
    }
}

#[pymethods]
impl Tick {
    fn __repr__(&self) -> String {
        format!(
            "Tick(t={:.3}, kind={:?}, torso=({:.4}, {:.4}, {:.4}, {:.4}), zmp=({:.4}, {:.4}))",
            self.t,
            self.kind,
            self.torso.0,
            self.torso.1,
            self.torso.2,
            self.torso.3,
            self.zmp.0,
            self.zmp.1
        )
    }
}

/// A scenario being played: the scenario, the main planner's position in it, what it refused.
struct Playing {
    scenario: Arc<RsScenario>,
    planner: MainPlanner,
    rejected: Vec<RejectedPy>,
    clamped: usize,
    last: Option<RsTick>,
}

/// A refused footprint: index in the scenario (footprints) or tick (timeline), (forward mm,
/// sideward mm, turn deg), reason.
type RejectedPy = (usize, (f64, f64, f64), String);

/// The walking pattern generator and the sequence manager of one robot.
#[pyclass(module = "gaitmix")]
pub(crate) struct Walker {
    walker: RsWalker<'static>,
    pub(crate) dt: f64,
    playing: Option<Playing>,
    ticks: usize,
}

impl Walker {
    /// The step playing, None at rest (`Walker.current`).
    pub(crate) fn current_step(&self) -> Option<Step> {
        self.walker.current().map(|s| Step::from_rs(&s, self.dt))
    }

    /// With a scenario: it has been played and the walker rests (`Walker.finished`).
    pub(crate) fn is_finished(&self) -> bool {
        self.playing.as_ref().is_some_and(|p| {
            p.last
                .is_some_and(|t| p.planner.finished(&p.scenario.script(), &self.walker, &t))
        })
    }

    /// The next output, the main planner of a scenario answering the sequence manager.
    pub(crate) fn next(&mut self) -> RsTick {
        self.next_stepping(None, &mut Vec::new())
    }

    /// [`next`](Self::next) with push stepping ([`PushStepping`], as `gaitmix sim` runs it):
    /// when the task asks for a moved footprint the main planner's answer goes through
    /// [`Capturing`]; each move made, (tick time s, footprint asked, footprint made), is added
    /// to `captured`.
    pub(crate) fn next_stepping(
        &mut self,
        stepping: Option<&PushStepping>,
        captured: &mut Vec<Captured>,
    ) -> RsTick {
        let t = self.walker.tick();
        let k = self.ticks;
        self.ticks += 1;
        if let Some(p) = &mut self.playing {
            let script = p.scenario.script();
            let (rejected, clamped) = (&mut p.rejected, &mut p.clamped);
            let mut on_event = |e| match e {
                PlannerEvent::Rejected(r) => rejected.push((
                    r.at,
                    (
                        r.footprint.forward * 1e3,
                        r.footprint.sideward * 1e3,
                        r.footprint.turn.to_degrees(),
                    ),
                    r.error.to_string(),
                )),
                PlannerEvent::Clamped { .. } => *clamped += 1,
                PlannerEvent::Queued(_) => {}
            };
            let shift = stepping.and_then(|s| s.next_shift(&self.walker, &t).map(|d| (s, d)));
            match shift {
                Some((s, shift)) => {
                    let mut sink = Capturing::new(&mut self.walker, &s.params, shift);
                    p.planner.answer(&script, &mut sink, &t, k, &mut on_event);
                    if let Some((asked, made)) = sink.moved {
                        captured.push((k as f64 * self.dt, asked, made));
                    }
                }
                None => p
                    .planner
                    .on_tick(&script, &mut self.walker, &t, k, &mut on_event),
            }
            p.last = Some(t);
        }
        t
    }

    /// Push stepping within the step being played, after the tick's step bookkeeping
    /// ([`PushStepping::on_tick`]): the footprint as it was and as it now is, when it moved.
    pub(crate) fn capture_on_tick(
        &mut self,
        stepping: &mut PushStepping,
        tick: &RsTick,
    ) -> Option<(Footprint, Footprint)> {
        stepping.on_tick(&mut self.walker, tick)
    }
}

/// A footprint moved by push stepping: tick time s, the footprint asked, the footprint made.
pub(crate) type Captured = (f64, Footprint, Footprint);

#[pymethods]
impl Walker {
    /// A walker at rest. `robot`: a `Robot` (the built-in H6 when None); `library`: a pattern
    /// library folder or file (the built-in H6 library when None); `first`: the foot that swings
    /// first, "left" or "right". With a `scenario`, every tick also runs the main planner on it
    /// (the scenario's first foot is taken), as `gaitmix run` and `gaitmix sim` do.
    #[new]
    #[pyo3(signature = (robot=None, library=None, first="left", scenario=None))]
    fn new(
        robot: Option<&Robot>,
        library: Option<PathBuf>,
        first: &str,
        scenario: Option<&Scenario>,
    ) -> PyResult<Self> {
        let side = match scenario {
            Some(s) => s.inner.first,
            None => first_foot(first)?,
        };
        let robot = robot_or_h6(robot)?;
        let lib = library_bytes(library.as_deref())?;
        let paces = crate::robot::pace_bytes(library.as_deref())?;
        let w = RsWalker::from_paces(lib, &paces, &robot.model, side).map_err(Error::Walker)?;
        let dt = w.dt();
        let playing = scenario.map(|s| Playing {
            planner: MainPlanner::new(&s.inner.script()),
            scenario: Arc::clone(&s.inner),
            rejected: Vec::new(),
            clamped: 0,
            last: None,
        });
        Ok(Walker {
            walker: w,
            dt,
            playing,
            ticks: 0,
        })
    }

    /// With a scenario: True once it has been played and the walker rests (False before, and
    /// without a scenario).
    #[getter]
    fn finished(&self) -> bool {
        self.is_finished()
    }

    /// With a scenario: the footprints the generator refused so far, as (index or tick,
    /// (forward mm, sideward mm, turn deg), reason).
    #[getter]
    fn rejected(&self) -> Vec<RejectedPy> {
        self.playing
            .as_ref()
            .map_or(Vec::new(), |p| p.rejected.clone())
    }

    /// Queues the step to the footprint of the swing sole relative to the stance sole: forward
    /// mm, sideward mm outward from the neutral stance, turn degrees (+ left). With `clamp`, an
    /// out-of-range footprint is brought inside the limits first. `step_ms`: the step's normal
    /// step time, mixed from the library's pace families (None: the nominal one). Raises
    /// `StepError` when the generator refuses it; the walker is then unchanged.
    #[pyo3(signature = (forward_mm, sideward_mm=0.0, turn_deg=0.0, clamp=false, step_ms=None))]
    fn command(
        &mut self,
        forward_mm: f64,
        sideward_mm: f64,
        turn_deg: f64,
        clamp: bool,
        step_ms: Option<f64>,
    ) -> PyResult<Step> {
        let mut fp = Footprint::from_mm_deg(forward_mm, sideward_mm, turn_deg);
        if clamp {
            fp = self.walker.clamp(&fp).0;
        }
        let s = self
            .walker
            .command_paced(&fp, step_ms.map(|ms| ms / 1e3))
            .map_err(Error::Step)?;
        Ok(Step::from_rs(&s, self.dt))
    }

    /// The step planner: the footprint (forward mm, sideward mm, turn degrees) for a joystick
    /// input (each component in [-1, 1], else ValueError) after the last queued step, or None
    /// for no step.
    #[pyo3(signature = (forward, sideward=0.0, turn=0.0))]
    fn plan(&self, forward: f64, sideward: f64, turn: f64) -> PyResult<Option<(f64, f64, f64)>> {
        let input = Input {
            forward,
            sideward,
            turn,
        };
        input.check().map_err(|source| Error::Input {
            at: "plan".into(),
            source,
        })?;
        Ok(self
            .walker
            .plan(&input)
            .map(|f| (f.forward * 1e3, f.sideward * 1e3, f.turn.to_degrees())))
    }

    /// The next 1 ms output.
    fn tick(&mut self) -> Tick {
        Tick::from_rs(&self.next())
    }

    /// The next `n` outputs as an `(n, len(TICK_COLUMNS))` float64 array (flags as 0 or 1);
    /// `n` at most `MAX_TICKS` (one hour at 1 ms).
    fn ticks<'py>(&mut self, py: Python<'py>, n: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        if n > MAX_TICKS {
            return Err(PyValueError::new_err(format!(
                "ticks: n = {n} is more than MAX_TICKS = {MAX_TICKS}; take them in parts"
            )));
        }
        let mut a = Array2::<f64>::zeros((n, TICK_COLUMNS.len()));
        let b = |v: bool| if v { 1.0 } else { 0.0 };
        for mut row in a.rows_mut() {
            let t = self.next();
            let s = &t.sample;
            let values = [
                t.t,
                s.torso.x,
                s.torso.y,
                s.torso.z,
                s.torso.yaw,
                s.left.x,
                s.left.y,
                s.left.z,
                s.left.yaw,
                s.right.x,
                s.right.y,
                s.right.z,
                s.right.yaw,
                s.zmp[0],
                s.zmp[1],
                b(t.step_started),
                b(t.request_next),
                b(t.stopping),
            ];
            for (cell, v) in row.iter_mut().zip(values) {
                *cell = v;
            }
        }
        Ok(a.into_pyarray(py))
    }

    /// Steps queued after the one playing.
    #[getter]
    fn queued(&self) -> usize {
        self.walker.queued()
    }

    /// The step playing, None at rest.
    #[getter]
    fn current(&self) -> Option<Step> {
        self.current_step()
    }

    /// The stopping steps ready to play if no footprint comes (empty at rest).
    #[getter]
    fn stopping(&self) -> Vec<Step> {
        self.walker
            .stopping()
            .steps
            .iter()
            .flatten()
            .map(|s| Step::from_rs(s, self.dt))
            .collect()
    }

    /// The generator's mode after the last queued step: "rest", "walking" or "turning".
    #[getter]
    fn mode(&self) -> &'static str {
        match self.walker.state().mode {
            gaitmix_mixer::generator::Mode::Rest => "rest",
            gaitmix_mixer::generator::Mode::Walking => "walking",
            gaitmix_mixer::generator::Mode::Turning { .. } => "turning",
        }
    }

    /// Sample period, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.dt
    }
}

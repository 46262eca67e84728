//! `gaitmix.Scenario`: a scenario file (footprints or a joystick timeline), parsed and validated
//! by the same code as `gaitmix run` and `gaitmix sim`; a `Walker` given one plays it with the
//! one main planner of the project.

use std::path::PathBuf;
use std::sync::Arc;

use gaitmix_mixer::scenario::{Commands, Scenario as RsScenario};
use pyo3::prelude::*;

use crate::convert::side_name;
use crate::errors::Error;

/// A validated scenario.
#[pyclass(module = "gaitmix", frozen)]
pub(crate) struct Scenario {
    pub(crate) inner: Arc<RsScenario>,
}

#[pymethods]
impl Scenario {
    /// Reads and validates the scenario file at `path`; raises `ScenarioError`.
    #[staticmethod]
    fn read(path: PathBuf) -> PyResult<Self> {
        RsScenario::read(&path)
            .map(|s| Scenario { inner: Arc::new(s) })
            .map_err(|e| Error::Scenario(e).into())
    }

    /// Parses and validates a scenario from its TOML text; raises `ScenarioError`.
    #[staticmethod]
    fn parse(text: &str) -> PyResult<Self> {
        RsScenario::parse(text)
            .map(|s| Scenario { inner: Arc::new(s) })
            .map_err(|e| Error::Scenario(e).into())
    }

    /// The foot that swings first, "left" or "right".
    #[getter]
    fn first(&self) -> &'static str {
        side_name(self.inner.first)
    }

    /// True when out-of-range footprints are clamped instead of refused.
    #[getter]
    fn clamp(&self) -> bool {
        self.inner.clamp
    }

    /// The footprints (forward mm, sideward mm, turn degrees), or None for a timeline.
    #[getter]
    fn footprints(&self) -> Option<Vec<(f64, f64, f64)>> {
        match &self.inner.commands {
            Commands::Footprints(v) => Some(
                v.iter()
                    .map(|f| (f.forward * 1e3, f.sideward * 1e3, f.turn.to_degrees()))
                    .collect(),
            ),
            Commands::Timeline(_) => None,
        }
    }

    /// The timeline (t s, forward, sideward, turn), or None for footprints.
    #[getter]
    fn timeline(&self) -> Option<Vec<(f64, f64, f64, f64)>> {
        match &self.inner.commands {
            Commands::Timeline(v) => Some(
                v.iter()
                    .map(|i| (i.t, i.input.forward, i.input.sideward, i.input.turn))
                    .collect(),
            ),
            Commands::Footprints(_) => None,
        }
    }

    /// The normal step time of each footprint (`[[step]] step_ms`), ms, None where a step takes
    /// the nominal one; None for a timeline.
    #[getter]
    fn step_ms(&self) -> Option<Vec<Option<f64>>> {
        match &self.inner.commands {
            Commands::Footprints(v) => Some(
                (0..v.len())
                    .map(|i| {
                        self.inner
                            .step_times
                            .get(i)
                            .copied()
                            .flatten()
                            .map(|t| t * 1e3)
                    })
                    .collect(),
            ),
            Commands::Timeline(_) => None,
        }
    }

    /// The pushes on the torso (`[[push]]`): (t s, duration s, (fx, fy, fz) N, point in the
    /// torso link's frame in mm or None for its centre of mass), in file order.
    #[getter]
    #[allow(clippy::type_complexity)]
    fn pushes(&self) -> Vec<(f64, f64, (f64, f64, f64), Option<(f64, f64, f64)>)> {
        self.inner
            .pushes
            .iter()
            .map(|p| {
                let [fx, fy, fz] = p.force;
                let point = p.point.map(|[x, y, z]| (x * 1e3, y * 1e3, z * 1e3));
                (p.t, p.duration, (fx, fy, fz), point)
            })
            .collect()
    }

    /// A rough duration, s: the timeline's last time or each footprint's `step_ms` (1.1 s
    /// where it has none), plus 4 s.
    #[getter]
    fn expected_duration(&self) -> f64 {
        self.inner.expected_duration()
    }

    fn __repr__(&self) -> String {
        match &self.inner.commands {
            Commands::Footprints(v) => format!("Scenario({} footprints)", v.len()),
            Commands::Timeline(v) => format!("Scenario(timeline of {} inputs)", v.len()),
        }
    }
}

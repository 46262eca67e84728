//! What a walk's MCAP log holds for its picture ([`WalkTrace`]).

use std::collections::BTreeMap;

use gaitmix_core::model::Side;
use gaitmix_sim::log::{
    LogEnd, PoseInFrameMsg, StepEventMsg, TOPIC_JOINT_STATES, TOPIC_STEP_EVENTS, TOPIC_TORSO_POSE,
    TOPIC_ZMP, ZmpMsg, read_log, read_topic,
};

use super::PlotError;

/// One step of the walk, from its `/step_events`.
#[derive(Debug, Clone, PartialEq)]
pub struct StepTrace {
    /// Step index (1-based, in play order).
    pub index: usize,
    /// The swing foot (`None` when the log names neither).
    pub foot: Option<Side>,
    /// When the step began, s (its first event).
    pub start_s: f64,
    /// When it landed, s (its event with the achieved landing).
    pub land_s: Option<f64>,
    /// Commanded landing of the swing sole, world x, y (m), yaw (rad).
    pub commanded: [f64; 3],
    /// Achieved landing (the simulated sole), once landed.
    pub achieved: Option<[f64; 3]>,
}

/// The torso's pose at one logged frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsoSample {
    /// Time, s.
    pub t: f64,
    /// Position, world, m.
    pub position: [f64; 3],
    /// Orientation quaternion (x, y, z, w).
    pub orientation: [f64; 4],
}

/// What a log holds for the picture.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkTrace {
    /// Time (s), reference ZMP (x, y) and measured ZMP, per logged frame.
    pub zmp: Vec<(f64, [f64; 2], Option<[f64; 2]>)>,
    /// The torso per logged frame.
    pub torso: Vec<TorsoSample>,
    /// Per step, in index order.
    pub steps: Vec<StepTrace>,
    /// Names of the joints of [`Self::joints`] (empty when the log has no readable joint states:
    /// the picture then has no side view).
    pub joint_names: Vec<String>,
    /// Time (s) and measured joint angles (rad; NaN where the log holds `null`) per frame.
    pub joints: Vec<(f64, Vec<f64>)>,
    /// Whether the log was complete, or ended without its footer (a killed run: the walk is
    /// drawn up to the last record read).
    pub end: LogEnd,
}

/// The fields of a `/joint_states` message the picture reads.
#[derive(serde::Deserialize)]
struct JointStates {
    name: Vec<String>,
    position: Vec<Option<f64>>,
}

impl WalkTrace {
    /// Reads the walk out of an MCAP log written by `gaitmix_sim::log::McapLog`.
    pub fn from_mcap(bytes: &[u8]) -> Result<Self, PlotError> {
        let log = read_log(bytes)?;
        let messages: Vec<(String, u64, Vec<u8>)> = log
            .messages
            .iter()
            .map(|m| (log.topic(m).to_string(), m.log_time, m.data.clone()))
            .collect();
        let zmp: Vec<(u64, ZmpMsg)> = read_topic(&messages, TOPIC_ZMP)?;
        let torso: Vec<(u64, PoseInFrameMsg)> = read_topic(&messages, TOPIC_TORSO_POSE)?;
        let events: Vec<(u64, StepEventMsg)> = read_topic(&messages, TOPIC_STEP_EVENTS)?;
        if zmp.is_empty() {
            return Err(PlotError::Empty(TOPIC_ZMP));
        }
        if torso.is_empty() {
            return Err(PlotError::Empty(TOPIC_TORSO_POSE));
        }
        let s = |ns: u64| ns as f64 * 1e-9;
        let mut steps: BTreeMap<usize, StepTrace> = BTreeMap::new();
        for (ns, m) in events {
            let c = [m.commanded.x, m.commanded.y, m.commanded.yaw];
            let e = steps.entry(m.index).or_insert(StepTrace {
                index: m.index,
                foot: match m.foot.as_ref() {
                    "left" => Some(Side::Left),
                    "right" => Some(Side::Right),
                    _ => None,
                },
                start_s: s(ns),
                land_s: None,
                commanded: c,
                achieved: None,
            });
            e.commanded = c;
            if let Some(a) = m.achieved {
                e.achieved = Some([a.x, a.y, a.yaw]);
                e.land_s = Some(s(ns));
            }
        }
        // Joint states are optional to the picture: a log without them (or in another schema)
        // is drawn without its side view.
        let (joint_names, joints) = match read_topic::<JointStates>(&messages, TOPIC_JOINT_STATES) {
            Ok(js) if !js.is_empty() => {
                let names = js[0].1.name.clone();
                let frames = js
                    .into_iter()
                    .filter(|(_, m)| m.name == names)
                    .map(|(ns, m)| {
                        let q = m.position.iter().map(|v| v.unwrap_or(f64::NAN)).collect();
                        (s(ns), q)
                    })
                    .collect();
                (names, frames)
            }
            _ => (Vec::new(), Vec::new()),
        };
        Ok(WalkTrace {
            zmp: zmp
                .iter()
                .map(|(ns, m)| {
                    (
                        s(*ns),
                        [m.reference.x, m.reference.y],
                        m.measured.map(|p| [p.x, p.y]),
                    )
                })
                .collect(),
            torso: torso
                .iter()
                .map(|(ns, m)| {
                    let (p, q) = (&m.pose.position, &m.pose.orientation);
                    TorsoSample {
                        t: s(*ns),
                        position: [p.x, p.y, p.z],
                        orientation: [q.x, q.y, q.z, q.w],
                    }
                })
                .collect(),
            steps: steps.into_values().collect(),
            joint_names,
            joints,
            end: log.end,
        })
    }

    /// Time of the last logged frame, s.
    pub fn end_s(&self) -> f64 {
        self.zmp.last().map_or(0.0, |z| z.0)
    }
}

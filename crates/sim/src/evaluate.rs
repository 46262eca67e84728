//! What a closed loop measures on every tick, and the log frame it writes, shared by the
//! one-process loop ([`crate::closed_loop`]) and the robot and logger nodes of the process split:
//! the ZMP against the reference (each foot's exact centre of pressure placed on its planned
//! sole), what the load cells make of it, torso height and tilt, the support polygon of the loaded
//! soles and whether the centre of pressure lies inside it.

use gaitmix_core::model::{RobotModel, Side};
use gaitmix_core::pose::BodyReference;
use gaitmix_core::sole::cop_on_planned_soles;
use gaitmix_core::support::SupportPolygon;
use nalgebra::{Isometry3, Vector2, Vector3};

use crate::log::{Frame, LogError, McapLog, Pose3};
use crate::report::{Report, ZMP_INSIDE_MARGIN_M, percentile};
use crate::sensors::Sensors;

/// A rigid pose as the log's [`Pose3`] (the same `f64`s).
pub fn pose3(iso: &Isometry3<f64>) -> Pose3 {
    let t = iso.translation.vector;
    let q = iso.rotation.coords;
    Pose3 {
        position: [t.x, t.y, t.z],
        orientation: [q.x, q.y, q.z, q.w],
    }
}

/// What [`Evaluator::tick`] found on one tick.
#[derive(Clone, Debug)]
pub struct TickEval {
    /// Torso pose after the step.
    pub torso: Isometry3<f64>,
    /// Torso height, m.
    pub height: f64,
    /// Torso tilt from the vertical, rad.
    pub tilt: f64,
    /// Support polygon of the soles that carry weight (`None` without).
    pub polygon: Option<SupportPolygon>,
}

impl TickEval {
    /// True when the robot has fallen: the torso below 80 % of `nominal_height` or tilted beyond
    /// 15°.
    pub fn fell(&self, nominal_height: f64) -> bool {
        self.height < 0.8 * nominal_height || self.tilt > 15f64.to_radians()
    }

    /// The support polygon's vertices (world x, y), for the log.
    pub fn polygon_points(&self) -> Vec<[f64; 2]> {
        self.polygon.as_ref().map_or(Vec::new(), |p| {
            p.vertices().iter().map(|v| [v.x, v.y]).collect()
        })
    }
}

/// The running figures of a closed loop.
#[derive(Clone, Debug, Default)]
pub struct Evaluator {
    zmp_errors: Vec<f64>,
    inside: usize,
    contact_ticks: usize,
    sensed_sq: f64,
    sensed_n: usize,
}

impl Evaluator {
    /// Nothing measured yet.
    pub fn new() -> Self {
        Evaluator::default()
    }

    /// One tick, after the physics step: `s` the tick's reference, `sensors` read after the step,
    /// `poses` the links after the step, `contact_threshold_n` the controller's. Updates the
    /// report's torso figures.
    pub fn tick(
        &mut self,
        m: &RobotModel,
        contact_threshold_n: f64,
        s: &BodyReference,
        sensors: &Sensors,
        poses: &[Isometry3<f64>],
        report: &mut Report,
    ) -> TickEval {
        // Ground truth against the reference, relative to the feet: each foot's exact centre of
        // pressure placed on its planned sole.
        let truth = cop_on_planned_soles(m, s, &sensors.truth, contact_threshold_n);
        // What the load cells say of the same instant, against the truth (noise shows here).
        let sensed = cop_on_planned_soles(m, s, &sensors.cells, contact_threshold_n);
        if let (Some(a), Some(b)) = (truth, sensed) {
            self.sensed_sq += (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
            self.sensed_n += 1;
        }
        let torso = poses[m.torso()];
        let h = torso.translation.vector.z;
        let up = torso.rotation * Vector3::z();
        let tilt = up.z.clamp(-1.0, 1.0).acos();
        report.min_torso_height = report.min_torso_height.min(h);
        report.max_tilt = report.max_tilt.max(tilt);
        // Support polygon of the soles that carry weight.
        let mut soles = Vec::with_capacity(2);
        for side in Side::BOTH {
            if sensors.soles[side.index()].total > 0.02 * m.total_mass() * gaitmix_core::GRAVITY {
                soles.push((side, poses[m.leg(side).foot()] * m.leg(side).sole));
            }
        }
        let polygon = SupportPolygon::from_soles(&m.params.sole, &soles).ok();
        if let Some(z) = truth {
            self.zmp_errors
                .push((z[0] - s.zmp[0]).hypot(z[1] - s.zmp[1]));
        }
        // Inside the support polygon of the actual soles by the stated margin, in the world.
        if let (Some(z), Some(poly)) = (sensors.cop_world, polygon.as_ref()) {
            self.contact_ticks += 1;
            if poly.margin(&Vector2::new(z[0], z[1])) >= ZMP_INSIDE_MARGIN_M {
                self.inside += 1;
            }
        }
        TickEval {
            torso,
            height: h,
            tilt,
            polygon,
        }
    }

    /// The ZMP figures of the whole run into `report`.
    pub fn finish(mut self, report: &mut Report) {
        report.zmp_inside = if self.contact_ticks > 0 {
            self.inside as f64 / self.contact_ticks as f64
        } else {
            0.0
        };
        if self.sensed_n > 0 {
            report.sensed_error_rms = (self.sensed_sq / self.sensed_n as f64).sqrt();
        }
        if !self.zmp_errors.is_empty() {
            report.zmp_error_avg =
                self.zmp_errors.iter().sum::<f64>() / self.zmp_errors.len() as f64;
            report.zmp_error_p95 = percentile(&mut self.zmp_errors, 0.95);
        }
    }
}

/// What one log frame holds, as plain values (the robot node sends exactly these to the logger).
#[derive(Clone, Copy, Debug)]
pub struct FrameParts<'a> {
    /// Sim time, s.
    pub t: f64,
    /// World pose of every link, model order.
    pub links: &'a [Pose3],
    /// Measured joint angles, rad.
    pub joint_angles: &'a [f64],
    /// Joint targets, rad.
    pub joint_targets: &'a [f64],
    /// Torso pose.
    pub torso: Pose3,
    /// Reference ZMP, world x, y.
    pub zmp_reference: [f64; 2],
    /// Measured ZMP (exact centre of pressure), world x, y.
    pub zmp_measured: Option<[f64; 2]>,
    /// Support polygon vertices, world x, y.
    pub polygon: &'a [[f64; 2]],
}

/// Writes one frame: the link names of `link_names` beside `parts.links`.
pub fn write_frame<W: std::io::Write + std::io::Seek>(
    lg: &mut McapLog<W>,
    link_names: &[String],
    joint_names: &[String],
    parts: &FrameParts,
) -> Result<(), LogError> {
    let links: Vec<(&str, Pose3)> = link_names
        .iter()
        .zip(parts.links)
        .map(|(n, p)| (n.as_str(), *p))
        .collect();
    lg.frame(&Frame {
        t: parts.t,
        links: &links,
        joint_names,
        joint_angles: parts.joint_angles,
        joint_targets: parts.joint_targets,
        torso: parts.torso,
        zmp_reference: parts.zmp_reference,
        zmp_measured: parts.zmp_measured,
        support_polygon: parts.polygon,
    })
}

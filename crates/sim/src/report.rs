//! What a closed-loop run measured: every step's commanded and achieved footprint, the ZMP
//! figures, the torso's lowest height and largest tilt, falls, timing.

use gaitmix_core::model::Side;
use gaitmix_core::pose::GroundPose;
use gaitmix_mixer::footprint::{Footprint, Rejected};

/// One step's commanded and achieved footprint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootprintRecord {
    /// Step index (1-based, in play order).
    pub index: usize,
    /// Which foot landed.
    pub foot: Side,
    /// Commanded landing (world x, y, yaw).
    pub commanded: GroundPose,
    /// Achieved landing (the simulated sole when the step ended).
    pub achieved: GroundPose,
    /// Planned stance sole of the step (world).
    pub stance_commanded: GroundPose,
    /// Simulated stance sole when the step ended (world).
    pub stance_achieved: GroundPose,
}

impl FootprintRecord {
    /// Footprint error, m: the landed swing sole relative to the stance sole, against the
    /// commanded footprint relative to the planned stance sole (the footprint as the walking
    /// pattern generator takes it).
    pub fn position_error(&self) -> f64 {
        let c = self.stance_commanded.relative(&self.commanded);
        let a = self.stance_achieved.relative(&self.achieved);
        (c.x - a.x).hypot(c.y - a.y)
    }

    /// Footprint yaw error, rad (relative to the stance sole, as [`Self::position_error`]).
    pub fn yaw_error(&self) -> f64 {
        let c = self.stance_commanded.relative(&self.commanded);
        let a = self.stance_achieved.relative(&self.achieved);
        gaitmix_core::math::wrap_angle(c.yaw - a.yaw).abs()
    }

    /// Drift of the landing in the world, m (accumulated slip of all steps so far).
    pub fn world_error(&self) -> f64 {
        (self.commanded.x - self.achieved.x).hypot(self.commanded.y - self.achieved.y)
    }

    /// Yaw drift of the landing in the world, rad.
    pub fn world_yaw_error(&self) -> f64 {
        gaitmix_core::math::wrap_angle(self.commanded.yaw - self.achieved.yaw).abs()
    }
}

/// The outcome of a run.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Report {
    /// Steps played.
    pub steps: usize,
    /// Kinds of the steps played, in order (`*` marks an automatic stopping step).
    pub kinds: Vec<String>,
    /// The footprint of every step played (relative to its stance sole, as commanded).
    pub commanded: Vec<Footprint>,
    /// Footprints the walking pattern generator refused (the walk went on without them).
    pub rejected: Vec<Rejected>,
    /// Footprints clamped into the limits (scenario `clamp = true`): (script index, requested,
    /// realised).
    pub clamped: Vec<(usize, Footprint, Footprint)>,
    /// Balancer cycles whose legs had no IK solution (the targets kept their previous legs).
    pub ik_failures: u64,
    /// The first of them: time, s, and which leg and why.
    pub first_ik_failure: Option<(f64, gaitmix_core::posture::LegsError)>,
    /// True when the run reached its time limit before the script was played.
    pub cut: bool,
    /// True when the run was stopped by its [`StopFlag`](crate::closed_loop::StopFlag) (a
    /// signal) before the script was played; the log is finished all the same.
    pub interrupted: bool,
    /// True when the torso fell below 80 % of its nominal height or tilted beyond 15°.
    pub fell: bool,
    /// When it fell, s.
    pub fell_at: Option<f64>,
    /// Footprints of every step.
    pub footprints: Vec<FootprintRecord>,
    /// Share of the ticks with ground contact whose measured ZMP is inside the support polygon.
    pub zmp_inside: f64,
    /// Mean |measured − reference| ZMP over ticks with contact, m.
    pub zmp_error_avg: f64,
    /// Simulated time, s.
    pub sim_s: f64,
    /// Wall-clock time, s.
    pub wall_s: f64,
    /// Lowest torso height, m.
    pub min_torso_height: f64,
    /// Largest torso tilt, rad.
    pub max_tilt: f64,
    /// Messages written to the log.
    pub log_messages: u64,
}

impl Report {
    /// Largest footprint position error, m.
    pub fn max_footprint_error(&self) -> f64 {
        self.footprints
            .iter()
            .map(|f| f.position_error())
            .fold(0.0, f64::max)
    }

    /// Largest drift of a landing in the world, m.
    pub fn max_world_drift(&self) -> f64 {
        self.footprints
            .iter()
            .map(|f| f.world_error())
            .fold(0.0, f64::max)
    }

    /// Largest yaw drift of a landing in the world, rad.
    pub fn max_world_yaw_drift(&self) -> f64 {
        self.footprints
            .iter()
            .map(|f| f.world_yaw_error())
            .fold(0.0, f64::max)
    }

    /// Largest footprint yaw error, rad.
    pub fn max_footprint_yaw_error(&self) -> f64 {
        self.footprints
            .iter()
            .map(|f| f.yaw_error())
            .fold(0.0, f64::max)
    }

    /// Real-time factor: simulated seconds per wall-clock second.
    pub fn real_time_factor(&self) -> f64 {
        if self.wall_s > 0.0 {
            self.sim_s / self.wall_s
        } else {
            0.0
        }
    }
}

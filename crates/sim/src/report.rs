//! What a closed-loop run measured: every step's commanded and achieved footprint, the ZMP
//! figures, the torso's lowest height and largest tilt, falls, the servos' ticks at their
//! actuator limits, timing.

use gaitmix_core::model::Side;
use gaitmix_core::pose::GroundPose;
use gaitmix_mixer::footprint::{Footprint, Rejected};

/// The margin inside the support polygon that [`Report::zmp_inside`] asks of the centre of
/// pressure, m (10 mm: a centre of pressure at the edge of a sole is one about to tip it).
pub const ZMP_INSIDE_MARGIN_M: f64 = 0.010;

/// The `q`-quantile (0..1) of `v` (sorted in place; nearest rank); 0 for an empty slice.
pub fn percentile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let rank = (q.clamp(0.0, 1.0) * v.len() as f64).ceil() as usize;
    v[rank.clamp(1, v.len()) - 1]
}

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

/// How often each joint's servo ran at its actuator limits ([`crate::servo`]), per joint of the
/// joint vector (joints the simulation welds count nothing).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Saturation {
    /// Physics steps counted.
    pub ticks: u64,
    /// Steps whose servo torque was at the joint's torque limit (the URDF effort times
    /// `[servo] torque_scale`).
    pub torque_ticks: Vec<u64>,
    /// Steps at the velocity limit: the servo's velocity command clamped to the URDF velocity
    /// limit, or the joint's rate at or beyond it.
    pub velocity_ticks: Vec<u64>,
    /// Largest |servo torque| / torque limit.
    pub max_torque_ratio: Vec<f64>,
    /// Largest |joint rate| / velocity limit (0 for a joint without one).
    pub max_velocity_ratio: Vec<f64>,
}

impl Saturation {
    /// Nothing counted yet, for `n` joints.
    pub fn new(n: usize) -> Self {
        Saturation {
            ticks: 0,
            torque_ticks: vec![0; n],
            velocity_ticks: vec![0; n],
            max_torque_ratio: vec![0.0; n],
            max_velocity_ratio: vec![0.0; n],
        }
    }

    /// The joints (joint-vector indices) that spent any step at a limit, the most such steps
    /// first (torque and velocity steps together; ties by index), at most `n`.
    pub fn worst(&self, n: usize) -> Vec<usize> {
        let total = |k: usize| self.torque_ticks[k] + self.velocity_ticks[k];
        let mut v: Vec<usize> = (0..self.torque_ticks.len())
            .filter(|&k| total(k) > 0)
            .collect();
        v.sort_by(|&a, &b| total(b).cmp(&total(a)).then(a.cmp(&b)));
        v.truncate(n);
        v
    }

    /// Steps at the torque limit, all joints together.
    pub fn torque_total(&self) -> u64 {
        self.torque_ticks.iter().sum()
    }

    /// Steps at the velocity limit, all joints together.
    pub fn velocity_total(&self) -> u64 {
        self.velocity_ticks.iter().sum()
    }

    /// One line naming the `n` worst joints (`names` in joint-vector order): "LLEG_KNEE_P 120
    /// torque / 3 velocity, ..." or "none".
    pub fn summary(&self, names: &[String], n: usize) -> String {
        let worst = self.worst(n);
        if worst.is_empty() {
            return "none".to_string();
        }
        worst
            .iter()
            .map(|&k| {
                let name = names.get(k).map_or("?", |s| s.as_str());
                format!(
                    "{name} {} torque / {} velocity",
                    self.torque_ticks[k], self.velocity_ticks[k]
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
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
    /// The samples of every step played, both boundaries included (its duration: a step time
    /// per step, `gaitmix_mixer::pace`).
    pub step_samples: Vec<usize>,
    /// Footprints the walking pattern generator refused (the walk went on without them).
    pub rejected: Vec<Rejected>,
    /// Footprints clamped into the limits (scenario `clamp = true`): (script index, requested,
    /// realised).
    pub clamped: Vec<(usize, Footprint, Footprint)>,
    /// Steps moved to catch a push ([`LoopConfig::capture`](crate::closed_loop::LoopConfig)):
    /// (time asked, s; the footprint as the script or the step planner gave it; as stepped).
    pub captured: Vec<(f64, Footprint, Footprint)>,
    /// Largest capture point deviation estimated from the torso's lean and rate
    /// ([`gaitmix_mixer::capture::capture_deviation`]), m, before a fall (with or without
    /// capture stepping).
    pub max_capture_deviation: f64,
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
    /// Share of the ticks with ground contact whose centre of pressure (exact, world) lies inside
    /// the support polygon of the loaded soles by at least [`ZMP_INSIDE_MARGIN_M`].
    pub zmp_inside: f64,
    /// Mean |measured − reference| ZMP over the ticks with contact, m, unfiltered: each foot's
    /// exact centre of pressure placed on its planned sole, against the reference ZMP.
    pub zmp_error_avg: f64,
    /// 95th percentile of the same, m.
    pub zmp_error_p95: f64,
    /// RMS over the ticks with contact of |load-cell centre of pressure − exact centre of
    /// pressure| (both on the planned soles), m: what sensor noise puts into the balancer's input
    /// (0 without noise: the cells' split keeps the centre of pressure).
    pub sensed_error_rms: f64,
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
    /// The servos' steps at their torque and velocity limits, per joint.
    pub saturation: Saturation,
}

impl Report {
    /// The report of a run about to start: nothing measured yet, the lowest torso height at
    /// infinity, cut (by the time limit) until the run says how it ended.
    pub fn starting() -> Self {
        Report {
            min_torso_height: f64::INFINITY,
            cut: true,
            ..Report::default()
        }
    }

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

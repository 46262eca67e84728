//! The loop of Figure 8 in one process: main planner (a scripted joystick timeline or a list of
//! footprints) → step planner → walking pattern generator → sequence manager → online balancer →
//! motor servo → simulated robot → sensors, every 1 ms. Each module talks to the next through
//! plain values (footprints, steps, 1 ms samples, joint targets, sensor readings), so the
//! boundaries can later be cut into processes.

use std::path::Path;
use std::time::Instant;

use gaitmix_core::balancer::{Balancer, BalancerParams};
use gaitmix_core::ik::leg_ik;
use gaitmix_core::library::PatternLibrary;
use gaitmix_core::load::LoadedRobot;
use gaitmix_core::model::Side;
use gaitmix_core::posture::{KNEE_BENT_SEED, fill_nominal, set_leg};
use gaitmix_core::support::SupportPolygon;
use gaitmix_mixer::footprint::{Footprint, Pose2, Rejected};
use gaitmix_mixer::generator::Generator;
use gaitmix_mixer::mix::Patterns;
use gaitmix_mixer::planner::{Input, plan_step};
use gaitmix_mixer::sequence::Walker;
use gaitmix_mixer::step::{Pose, Step};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector2, Vector3};

use crate::log::{Frame, McapLog, Pose3, StepEvent};
use crate::world::{Sim, SimConfig};

/// What drives the walk.
#[derive(Clone, Debug, PartialEq)]
pub enum Commands {
    /// One footprint per step.
    Footprints(Vec<Footprint>),
    /// A joystick timeline: input vectors from their time on (s).
    Inputs(Vec<(f64, Input)>),
}

/// A push on the torso.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Push {
    /// Start, s.
    pub t: f64,
    /// Duration, s.
    pub duration: f64,
    /// Force, N, world frame.
    pub force: [f64; 3],
}

/// Settings of a closed-loop run.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopConfig {
    /// Simulation.
    pub sim: SimConfig,
    /// Balancer.
    pub balancer: BalancerParams,
    /// Pushes on the torso.
    pub pushes: Vec<Push>,
    /// Log a frame every this many ticks.
    pub log_every: usize,
    /// Longest run, s.
    pub max_s: f64,
    /// Which foot swings first.
    pub first: Side,
    /// Time constant of the measured ZMP's low-pass filter, s.
    pub zmp_filter_s: f64,
}

impl LoopConfig {
    /// The defaults with the robot's own `[servo]` and `[balancer]` sections.
    pub fn for_robot(robot: &LoadedRobot) -> Self {
        LoopConfig {
            sim: SimConfig::for_robot(robot),
            balancer: robot.balancer.unwrap_or_default(),
            ..LoopConfig::default()
        }
    }
}

impl Default for LoopConfig {
    fn default() -> Self {
        LoopConfig {
            sim: SimConfig::default(),
            balancer: BalancerParams::default(),
            pushes: Vec::new(),
            log_every: 20,
            max_s: 300.0,
            first: Side::Left,
            zmp_filter_s: 0.02,
        }
    }
}

/// Why a run could not happen (a fall is a result, not an error).
#[derive(Debug, thiserror::Error)]
pub enum LoopError {
    /// The pattern library does not fit the robot or the mixer.
    #[error("pattern library: {0}")]
    Library(String),
    /// The simulation could not be built.
    #[error(transparent)]
    Sim(#[from] crate::world::SimError),
    /// The log could not be written.
    #[error(transparent)]
    Log(#[from] crate::log::LogError),
    /// The initial posture has no IK solution.
    #[error("initial posture: {0}")]
    Posture(gaitmix_core::ik::IkError),
}

/// One step's commanded and achieved footprint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootprintRecord {
    /// Step index (1-based, in play order).
    pub index: usize,
    /// Which foot landed.
    pub foot: Side,
    /// Commanded landing (world x, y, yaw).
    pub commanded: Pose2,
    /// Achieved landing (the simulated sole when the step ended).
    pub achieved: Pose2,
    /// Planned stance sole of the step (world).
    pub stance_commanded: Pose2,
    /// Simulated stance sole when the step ended (world).
    pub stance_achieved: Pose2,
}

fn relative(stance: &Pose2, p: &Pose2) -> Pose2 {
    let (x, y) = stance.to_local(p.x, p.y);
    Pose2 {
        x,
        y,
        yaw: gaitmix_core::math::wrap_angle(p.yaw - stance.yaw),
    }
}

impl FootprintRecord {
    /// Footprint error, m: the landed swing sole relative to the stance sole, against the
    /// commanded footprint relative to the planned stance sole (the footprint as the walking
    /// pattern generator takes it).
    pub fn position_error(&self) -> f64 {
        let c = relative(&self.stance_commanded, &self.commanded);
        let a = relative(&self.stance_achieved, &self.achieved);
        (c.x - a.x).hypot(c.y - a.y)
    }

    /// Footprint yaw error, rad (relative to the stance sole, as [`Self::position_error`]).
    pub fn yaw_error(&self) -> f64 {
        let c = relative(&self.stance_commanded, &self.commanded);
        let a = relative(&self.stance_achieved, &self.achieved);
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

fn level(p: &Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p.x, p.y, p.z),
        UnitQuaternion::from_euler_angles(0.0, 0.0, p.yaw),
    )
}

fn pose3(iso: &Isometry3<f64>) -> Pose3 {
    let t = iso.translation.vector;
    let q = iso.rotation.coords;
    Pose3 {
        position: [t.x, t.y, t.z],
        orientation: [q.x, q.y, q.z, q.w],
    }
}

fn sole_pose2(iso: &Isometry3<f64>) -> Pose2 {
    let (_, _, yaw) = iso.rotation.euler_angles();
    Pose2 {
        x: iso.translation.vector.x,
        y: iso.translation.vector.y,
        yaw,
    }
}

/// Runs the closed loop. `log`: an MCAP file to write; `progress` is called every simulated
/// second with the time.
pub fn run(
    robot: &LoadedRobot,
    library: &[u8],
    commands: &Commands,
    cfg: &LoopConfig,
    log: Option<&Path>,
    progress: &mut dyn FnMut(f64),
) -> Result<Report, LoopError> {
    let m = &robot.model;
    let lib = PatternLibrary::parse_for(library, m.hash())
        .map_err(|e| LoopError::Library(e.to_string()))?;
    let patterns = Patterns::new(lib).map_err(|e| LoopError::Library(e.to_string()))?;
    let dt = lib.sample_period;
    let generator = Generator::new(patterns, &m.params, cfg.first, Pose2::default());
    let mut walker = Walker::new(generator, 0.1);
    // The robot starts in the walker's rest pose.
    let first = walker.tick();
    let mut q = vec![0.0; m.n_q()];
    fill_nominal(m, &mut q);
    let torso0 = level(&first.sample.torso);
    for (side, sole) in [
        (Side::Left, &first.sample.left),
        (Side::Right, &first.sample.right),
    ] {
        let (lq, _) =
            leg_ik(m, side, &torso0, &level(sole), &KNEE_BENT_SEED).map_err(LoopError::Posture)?;
        set_leg(m, side, &lq, &mut q);
    }
    let mut sim = Sim::new(robot, &cfg.sim, &torso0, &q)?;
    let mut logger = match log {
        Some(p) => Some(McapLog::create(p, m.name.as_str(), &robot.urdf_text)?),
        None => None,
    };
    let names: Vec<String> = m.links().map(|l| l.name.to_string()).collect();
    let mut balancer = Balancer::default();
    let mut report = Report {
        min_torso_height: f64::INFINITY,
        ..Report::default()
    };
    let nominal_h = m.params.torso_height;
    let t0 = Instant::now();
    let max_ticks = (cfg.max_s / dt) as usize;
    let mut next_fp = 0usize;
    let mut measured: Option<[f64; 2]> = None;
    let mut current: Option<(usize, Step)> = None;
    let (mut inside, mut contact_ticks, mut zmp_err_sum) = (0usize, 0usize, 0.0);
    let last_input_t = match commands {
        Commands::Inputs(v) => v.iter().map(|(t, _)| *t).fold(0.0, f64::max),
        Commands::Footprints(_) => 0.0,
    };
    let mut tick = first;
    for k in 0..max_ticks {
        if k > 0 {
            tick = walker.tick();
        }
        let t = k as f64 * dt;
        // Main planner + step planner + walking pattern generator, when the sequence manager asks.
        if tick.request_next && walker.queued() == 0 {
            match commands {
                Commands::Footprints(list) => {
                    while next_fp < list.len() {
                        let footprint = list[next_fp];
                        next_fp += 1;
                        match walker.command(&footprint) {
                            Ok(_) => break,
                            Err(error) => report.rejected.push(Rejected {
                                at: next_fp - 1,
                                footprint,
                                error,
                            }),
                        }
                    }
                }
                Commands::Inputs(list) => {
                    let input = list
                        .iter()
                        .rev()
                        .find(|(ti, _)| *ti <= t)
                        .map_or(Input::default(), |(_, i)| *i);
                    let state = *walker.state();
                    if let Some(fp) = plan_step(&walker.generator, &state, &input)
                        && let Err(error) = walker.command(&fp)
                    {
                        report.rejected.push(Rejected {
                            at: k,
                            footprint: fp,
                            error,
                        });
                    }
                }
            }
        }
        // Step bookkeeping: footprints achieved at the end of each step, events in the log.
        if tick.step_started || (tick.kind.is_none() && current.is_some()) {
            let poses = sim.link_poses();
            if let Some((idx, step)) = current.take() {
                let side = step.swing;
                let sole = poses[m.leg(side).foot()] * m.leg(side).sole;
                let stance = poses[m.leg(side.other()).foot()] * m.leg(side.other()).sole;
                let rec = FootprintRecord {
                    index: idx,
                    foot: side,
                    commanded: step.landing(),
                    achieved: sole_pose2(&sole),
                    stance_commanded: step.stance,
                    stance_achieved: sole_pose2(&stance),
                };
                if let Some(lg) = logger.as_mut() {
                    let c = rec.commanded;
                    let a = rec.achieved;
                    lg.step_event(&StepEvent {
                        t,
                        index: idx,
                        kind: &format!("{:?}", step.kind),
                        foot: if side == Side::Left { "left" } else { "right" },
                        commanded: [c.x, c.y, c.yaw],
                        achieved: Some([a.x, a.y, a.yaw]),
                    })?;
                }
                report.footprints.push(rec);
            }
            if tick.step_started
                && let Some(step) = walker.current()
            {
                report.steps += 1;
                report.kinds.push(format!(
                    "{:?}{}",
                    step.kind,
                    if tick.stopping { "*" } else { "" }
                ));
                report.commanded.push(step.footprint);
                if let Some(lg) = logger.as_mut() {
                    let c = step.landing();
                    lg.step_event(&StepEvent {
                        t,
                        index: report.steps,
                        kind: &format!("{:?}", step.kind),
                        foot: if step.swing == Side::Left {
                            "left"
                        } else {
                            "right"
                        },
                        commanded: [c.x, c.y, c.yaw],
                        achieved: None,
                    })?;
                    lg.flush_step()?;
                }
                current = Some((report.steps, step));
            }
        }
        // Online balancer: torso correction from the measured ZMP, then the legs' IK.
        let s = &tick.sample;
        let _ = balancer.step(
            m,
            &cfg.balancer,
            &level(&s.torso),
            [&level(&s.left), &level(&s.right)],
            s.zmp,
            measured,
            dt,
            &mut q,
        );
        // Motor servo and the robot.
        sim.set_targets(&q);
        for p in &cfg.pushes {
            if t >= p.t && t < p.t + p.duration {
                sim.push_torso(&Vector3::new(p.force[0], p.force[1], p.force[2]));
            }
        }
        sim.step();
        let sensors = sim.sensors(robot);
        // The balancer reads the measured ZMP through a first-order low-pass filter (the sole
        // contacts of a rigid simulation chatter between the corners of the sole).
        measured = match (sensors.zmp, measured) {
            (Some(z), Some(prev)) => {
                let a = dt / (cfg.zmp_filter_s + dt);
                Some([
                    prev[0] + a * (z[0] - prev[0]),
                    prev[1] + a * (z[1] - prev[1]),
                ])
            }
            (z, _) => z,
        };
        let poses = sim.link_poses();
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
        if let (Some(z), Some(poly)) = (measured, polygon.as_ref()) {
            contact_ticks += 1;
            if poly.contains(&Vector2::new(z[0], z[1])) {
                inside += 1;
            }
            zmp_err_sum += (z[0] - s.zmp[0]).hypot(z[1] - s.zmp[1]);
        }
        if let Some(lg) = logger.as_mut()
            && k % cfg.log_every.max(1) == 0
        {
            let links: Vec<(&str, Pose3)> = names
                .iter()
                .zip(&poses)
                .map(|(n, p)| (n.as_str(), pose3(p)))
                .collect();
            let poly: Vec<[f64; 2]> = polygon.as_ref().map_or(Vec::new(), |p| {
                p.vertices().iter().map(|v| [v.x, v.y]).collect()
            });
            lg.frame(&Frame {
                t,
                links: &links,
                joint_names: &robot.joint_names,
                joint_angles: &sensors.q,
                joint_targets: &q,
                torso: pose3(&torso),
                zmp_reference: s.zmp,
                zmp_measured: measured,
                support_polygon: &poly,
            })?;
        }
        if k % 1000 == 0 {
            progress(t);
        }
        report.sim_s = t + dt;
        if h < 0.8 * nominal_h || tilt > 15f64.to_radians() {
            report.fell = true;
            report.fell_at = Some(t);
            break;
        }
        // Done: all commands given, the walker at rest.
        let done = match commands {
            Commands::Footprints(list) => next_fp >= list.len(),
            Commands::Inputs(_) => t > last_input_t,
        };
        if done && tick.kind.is_none() && walker.queued() == 0 && current.is_none() {
            break;
        }
    }
    report.wall_s = t0.elapsed().as_secs_f64();
    report.zmp_inside = if contact_ticks > 0 {
        inside as f64 / contact_ticks as f64
    } else {
        0.0
    };
    report.zmp_error_avg = if contact_ticks > 0 {
        zmp_err_sum / contact_ticks as f64
    } else {
        0.0
    };
    if let Some(lg) = logger {
        report.log_messages = lg.message_count();
        lg.finish()?;
    }
    Ok(report)
}

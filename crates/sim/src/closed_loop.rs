//! The loop of Figure 8 in one process: main planner (a scripted joystick timeline or a list of
//! footprints, [`gaitmix_mixer::MainPlanner`]) → step planner → walking pattern generator →
//! sequence manager ([`gaitmix_mixer::Walker`]) → online balancer
//! ([`gaitmix_core::balancer::Balancer`]) → motor servo ([`crate::servo`]) → simulated robot
//! ([`crate::world`]) → sensors ([`crate::sensors`]), every 1 ms. Each module talks to the next
//! through plain values (footprints, steps, body references, joint targets, sensor readings), so
//! the boundaries can be cut into processes.

use std::path::Path;
use std::time::Instant;

use gaitmix_core::balancer::BalancerParams;
use gaitmix_core::controller::{Controller, ControllerParams, SensorReadings};
use gaitmix_core::load::LoadedRobot;
use gaitmix_core::model::Side;
use gaitmix_core::pose::GroundPose;
use gaitmix_core::posture::{LegsError, Seed, fill_nominal, solve_legs};
use gaitmix_core::sole::cop_on_planned_soles;
use gaitmix_core::support::SupportPolygon;
use gaitmix_mixer::main_planner::{MainPlanner, PlannerEvent, Script};
use gaitmix_mixer::step::Step;
use gaitmix_mixer::walker::Walker;
use nalgebra::{Isometry3, Vector2, Vector3};

use crate::log::{Frame, McapLog, Pose3, StepEvent};
use crate::report::{FootprintRecord, Report, ZMP_INSIDE_MARGIN_M, percentile};
pub use crate::stop::StopFlag;
use crate::world::{Sim, SimConfig};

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
    /// Raised (by a signal handler, another thread) to end the run early: the loop checks it
    /// every tick, finishes the log and returns a [`Report`] with `interrupted` set.
    pub stop: StopFlag,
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
            stop: StopFlag::default(),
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
    Posture(LegsError),
}

fn pose3(iso: &Isometry3<f64>) -> Pose3 {
    let t = iso.translation.vector;
    let q = iso.rotation.coords;
    Pose3 {
        position: [t.x, t.y, t.z],
        orientation: [q.x, q.y, q.z, q.w],
    }
}

/// Runs the closed loop of `script` on the simulated `robot` with the pattern library
/// `library`. `log`: an MCAP file to write; `progress` is called every simulated second with
/// the time.
pub fn run(
    robot: &LoadedRobot,
    library: &[u8],
    script: Script<'_>,
    cfg: &LoopConfig,
    log: Option<&Path>,
    progress: &mut dyn FnMut(f64),
) -> Result<Report, LoopError> {
    let m = &robot.model;
    let mut walker = Walker::from_library(library, m, cfg.first)
        .map_err(|e| LoopError::Library(e.to_string()))?;
    let dt = walker.dt();
    let mut planner = MainPlanner::new(&script);
    // The robot starts in the walker's rest pose.
    let first = walker.tick();
    let mut q = vec![0.0; m.n_q()];
    fill_nominal(m, &mut q);
    let torso0 = first.sample.torso.iso();
    let soles0 = [first.sample.left.iso(), first.sample.right.iso()];
    solve_legs(m, &torso0, [&soles0[0], &soles0[1]], Seed::KneeBent, &mut q)
        .map_err(LoopError::Posture)?;
    let mut sim = Sim::new(robot, &cfg.sim, &torso0, &q)?;
    let mut logger = match log {
        Some(p) => Some(McapLog::create(p, m.name.as_str(), &robot.urdf_text)?),
        None => None,
    };
    let names: Vec<String> = m.links().map(|l| l.name.to_string()).collect();
    let params = ControllerParams::for_model(m, cfg.balancer, dt);
    let mut controller: Controller<{ gaitmix_core::DEFAULT_CAPACITY }> = Controller::new(&q);
    let mut rates = vec![0.0; m.n_q()];
    // What the sensors read after the last physics step (nothing before the first).
    let mut readings: Option<crate::sensors::Sensors> = None;
    let mut zmp_errors: Vec<f64> = Vec::new();
    let mut report = Report {
        min_torso_height: f64::INFINITY,
        cut: true,
        ..Report::default()
    };
    let nominal_h = m.params.torso_height;
    let t0 = Instant::now();
    let max_ticks = (cfg.max_s / dt) as usize;
    let mut current: Option<(usize, Step)> = None;
    let (mut inside, mut contact_ticks) = (0usize, 0usize);
    let (mut sensed_sq, mut sensed_n) = (0.0, 0usize);
    let mut tick = first;
    for k in 0..max_ticks {
        if k > 0 {
            tick = walker.tick();
        }
        let t = k as f64 * dt;
        // Main planner + step planner + walking pattern generator, when the sequence manager asks.
        planner.on_tick(&script, &mut walker, &tick, k, &mut |e| match e {
            PlannerEvent::Rejected(r) => report.rejected.push(r),
            PlannerEvent::Clamped { at, from, to } => report.clamped.push((at, from, to)),
            PlannerEvent::Queued(_) => {}
        });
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
                    achieved: GroundPose::of_isometry(&sole),
                    stance_commanded: step.stance,
                    stance_achieved: GroundPose::of_isometry(&stance),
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
        // The controller: the measured ZMP from the load cells read after the last step, the
        // balancer's torso correction, both legs' IK into the joint targets.
        let s = &tick.sample;
        let sensor_readings = match &readings {
            Some(r) => SensorReadings {
                feet: r.cells,
                torso_rotation: r.torso_rotation,
                torso_rate: r.torso_rate,
                q: &r.q,
            },
            None => SensorReadings::NONE,
        };
        let status = controller.step(m, &params, s, &sensor_readings, &mut q, &mut rates);
        if let Err(e) = status.legs {
            report.ik_failures += 1;
            report.first_ik_failure.get_or_insert((t, e));
        }
        // Motor servo and the robot.
        sim.command(&q, &rates);
        for p in &cfg.pushes {
            if t >= p.t && t < p.t + p.duration {
                sim.push_torso(&Vector3::new(p.force[0], p.force[1], p.force[2]));
            }
        }
        sim.step();
        let sensors = sim.sensors(robot);
        // Ground truth against the reference, relative to the feet: each foot's exact centre of
        // pressure placed on its planned sole.
        let truth = cop_on_planned_soles(m, s, &sensors.truth, params.contact_threshold_n);
        // What the load cells say of the same instant, against the truth (noise shows here).
        let sensed = cop_on_planned_soles(m, s, &sensors.cells, params.contact_threshold_n);
        if let (Some(a), Some(b)) = (truth, sensed) {
            sensed_sq += (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
            sensed_n += 1;
        }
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
        if let Some(z) = truth {
            zmp_errors.push((z[0] - s.zmp[0]).hypot(z[1] - s.zmp[1]));
        }
        // Inside the support polygon of the actual soles by the stated margin, in the world.
        if let (Some(z), Some(poly)) = (sensors.cop_world, polygon.as_ref()) {
            contact_ticks += 1;
            if poly.margin(&Vector2::new(z[0], z[1])) >= ZMP_INSIDE_MARGIN_M {
                inside += 1;
            }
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
                zmp_measured: sensors.cop_world,
                support_polygon: &poly,
            })?;
        }
        readings = Some(sensors);
        if k % 1000 == 0 {
            progress(t);
        }
        report.sim_s = t + dt;
        if h < 0.8 * nominal_h || tilt > 15f64.to_radians() {
            report.fell = true;
            report.fell_at = Some(t);
            report.cut = false;
            break;
        }
        if cfg.stop.is_raised() {
            report.interrupted = true;
            report.cut = false;
            break;
        }
        // Done: the script played, the walker at rest.
        if planner.finished(&script, &walker, &tick) && current.is_none() {
            report.cut = false;
            break;
        }
    }
    report.wall_s = t0.elapsed().as_secs_f64();
    report.zmp_inside = if contact_ticks > 0 {
        inside as f64 / contact_ticks as f64
    } else {
        0.0
    };
    if sensed_n > 0 {
        report.sensed_error_rms = (sensed_sq / sensed_n as f64).sqrt();
    }
    if !zmp_errors.is_empty() {
        report.zmp_error_avg = zmp_errors.iter().sum::<f64>() / zmp_errors.len() as f64;
        report.zmp_error_p95 = percentile(&mut zmp_errors, 0.95);
    }
    if let Some(lg) = logger {
        report.log_messages = lg.message_count();
        lg.finish()?;
    }
    Ok(report)
}

//! The loop of Figure 8 in one process: main planner (a scripted joystick timeline or a list of
//! footprints, [`gaitmix_mixer::MainPlanner`]) → step planner → walking pattern generator →
//! sequence manager ([`gaitmix_mixer::Walker`]) → online balancer
//! ([`gaitmix_core::balancer::Balancer`]) → motor servo ([`crate::servo`]) → simulated robot
//! ([`crate::world`]) → sensors ([`crate::sensors`]), every 1 ms. Each module talks to the next
//! through plain values (footprints, steps, body references, joint targets, sensor readings), so
//! the boundaries can be cut into processes. The robot's side of each tick is [`crate::plant`],
//! which the robot node of the process split (`gaitmix node robot`) runs too.
//!
//! Driven live ([`run_live`], [`Live`]): an [`InputSource`] (a keyboard, a gamepad, scripted
//! events) takes the place of the script's timeline, the log's messages also go to a [`Tee`]
//! (the live view), and the loop can keep to the wall clock.

use std::path::Path;
use std::time::{Duration, Instant};

use gaitmix_core::controller::{Controller, ControllerParams};
use gaitmix_core::load::LoadedRobot;
use gaitmix_mixer::capture::{Capturing, PushStepping};
use gaitmix_mixer::main_planner::{MainPlanner, PlannerEvent, Script, TimedInput};
use gaitmix_mixer::planner::Input;
use gaitmix_mixer::walker::Walker;

use crate::book::log_book_event;
pub use crate::config::LoopConfig;
pub use crate::error::LoopError;
use crate::evaluate::write_frame;
use crate::log::{McapLog, Tee};
use crate::plant::{Plant, initial_posture};
use crate::report::Report;
pub use crate::stop::StopFlag;
pub use gaitmix_mixer::scenario::Push;

/// The joystick of a run driven live: the main planner's input vector, read every tick, in
/// place of a script's timeline (what the paper's Figure 9 experiment does by hand).
pub trait InputSource {
    /// The input in force at sim time `t` (s), or `None` once the driver has ended the drive:
    /// the walker then stops, and the run ends when the robot stands.
    fn input(&mut self, t: f64) -> Option<Input>;
}

/// The live parts of a run ([`run_live`]); the default has none, as [`run`].
#[derive(Default)]
pub struct Live<'a> {
    /// Every log message also goes here (the live view), with or without a log file.
    pub tee: Option<Box<dyn Tee>>,
    /// The main planner's input; with it the script is not played.
    pub input: Option<&'a mut dyn InputSource>,
    /// Keep to the wall clock: tick `k` does not end before `(k + 1) dt` of wall time.
    pub real_time: bool,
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
    run_live(robot, library, script, cfg, log, Live::default(), progress)
}

/// [`run`] with its [`Live`] parts: a tee for the log's messages, an input source that drives
/// the main planner instead of `script` (the run then ends when the source has ended and the
/// robot stands, or at `cfg.max_s`), and real time.
pub fn run_live(
    robot: &LoadedRobot,
    library: &[u8],
    script: Script<'_>,
    cfg: &LoopConfig,
    log: Option<&Path>,
    mut live: Live<'_>,
    progress: &mut dyn FnMut(f64),
) -> Result<Report, LoopError> {
    let m = &robot.model;
    let paces: Vec<&[u8]> = cfg.paces.iter().map(|p| p.as_ref()).collect();
    let mut walker = Walker::from_paces(library, &paces, m, cfg.first)?;
    walker.set_cadence(cfg.cadence);
    let dt = walker.dt();
    let mut planner = MainPlanner::new(&script);
    // Driven live: the input in force, and whether the source has ended the drive.
    let mut held = Input::default();
    let mut ended = false;
    // The robot starts in the walker's rest pose.
    let first = walker.tick();
    let mut q = initial_posture(robot, &first.sample).map_err(LoopError::Posture)?;
    let params = ControllerParams::for_model(m, cfg.balancer, dt);
    let mut plant = Plant::new(robot, cfg, &first.sample, &q, params.contact_threshold_n)?;
    let mut logger = match (log, live.tee.take()) {
        (None, None) => None,
        (path, tee) => Some(McapLog::for_robot(path, robot, tee)?),
    };
    let names: Vec<String> = m.links().map(|l| l.name.to_string()).collect();
    let mut controller: Controller<{ gaitmix_core::DEFAULT_CAPACITY }> = Controller::new(&q);
    let mut rates = vec![0.0; m.n_q()];
    let mut report = Report::starting();
    let nominal_h = m.params.torso_height;
    let mut stepping = PushStepping::new(cfg.capture);
    let t0 = Instant::now();
    let max_ticks = (cfg.max_s / dt) as usize;
    let mut tick = first;
    for k in 0..max_ticks {
        if k > 0 {
            tick = walker.tick();
        }
        let t = k as f64 * dt;
        // A live source's input as a timeline of one entry, in force from the start.
        let now;
        let script = match live.input.as_mut() {
            Some(source) => {
                if !ended {
                    match source.input(t) {
                        Some(input) => held = input,
                        None => (ended, held) = (true, Input::default()),
                    }
                }
                now = [TimedInput {
                    t: 0.0,
                    input: held,
                }];
                Script::Timeline(&now)
            }
            None => script,
        };
        let (refused_before, state_before) = (report.rejected.len(), *walker.state());
        // Main planner + step planner + walking pattern generator, when the sequence manager
        // asks; the footprint moved to catch a push when the capture point says so.
        let mut on_event = |e| match e {
            PlannerEvent::Rejected(r) => report.rejected.push(r),
            PlannerEvent::Clamped { at, from, to } => report.clamped.push((at, from, to)),
            PlannerEvent::Queued(_) => {}
        };
        // Push stepping decides on the lean the controller read on the tick before (what a
        // sequence manager one tick ahead of the robot has).
        match stepping.next_shift(&walker, &tick) {
            Some(shift) => {
                let mut sink = Capturing::new(&mut walker, &cfg.capture, shift);
                planner.answer(&script, &mut sink, &tick, k, &mut on_event);
                if let Some((asked, made)) = sink.moved {
                    report.captured.push((t, asked, made));
                }
            }
            None => planner.on_tick(&script, &mut walker, &tick, k, &mut on_event),
        }
        // Refused footprints on /step_events: where they would have landed and why.
        if let Some(lg) = logger.as_mut() {
            for r in &report.rejected[refused_before..] {
                let at = walker.generator().landing_for(&state_before, &r.footprint);
                let foot = crate::book::foot_name(state_before.swing);
                let reason = r.error.to_string();
                lg.refused_event(t, r.at, foot, [at.x, at.y, at.yaw], &reason)?;
            }
        }
        // Step bookkeeping: footprints achieved at the end of each step, events in the log.
        let events = plant.book(
            tick.step_started,
            tick.kind.is_none(),
            walker.current(),
            tick.stopping,
            &mut report,
        );
        if let Some(lg) = logger.as_mut() {
            for e in events.iter().flatten() {
                log_book_event(lg, t, e)?;
            }
        }
        // Stepping to catch a push, within the step it hits: the step being played moved (after
        // the bookkeeping, which has just booked a step that starts on this tick).
        if let Some(d) = stepping.deviation() {
            report.max_capture_deviation = report.max_capture_deviation.max(d[0].hypot(d[1]));
        }
        if let Some((asked, made)) = stepping.on_tick(&mut walker, &tick) {
            report.captured.push((t, asked, made));
            // The log's step event again, with the footprint it now lands on.
            if let Some(e) = plant.retarget(walker.current()) {
                report.record(&e);
                if let Some(lg) = logger.as_mut() {
                    log_book_event(lg, t, &e)?;
                }
            }
        }
        // The controller: the measured ZMP from the load cells read after the last step, the
        // balancer's torso correction, both legs' IK into the joint targets.
        let s = &tick.sample;
        let readings = plant.readings();
        let status = controller.step(m, &params, s, &readings, &mut q, &mut rates);
        stepping.observe(plant.last_sensors().map(|_| readings.lean()));
        if let Err(e) = status.legs {
            report.ik_failures += 1;
            report.first_ik_failure.get_or_insert((t, e));
        }
        // Motor servo and the robot, then the sensors and the tick's figures.
        plant.actuate(t, &q, &rates);
        let eval = plant.sense(s, &mut report);
        if let Some(lg) = logger.as_mut()
            && k % cfg.log_every.max(1) == 0
        {
            let polygon = eval.polygon_points();
            write_frame(
                lg,
                &names,
                &robot.joint_names,
                &plant.frame_parts(t, &q, s, &eval, &polygon),
            )?;
        }
        plant.end_tick();
        if k % 1000 == 0 {
            progress(t);
        }
        report.sim_s = t + dt;
        if eval.fell(nominal_h) {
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
        // Done: the script played (a live source ended), the walker at rest.
        let played = live.input.is_none() || ended;
        if played && planner.finished(&script, &walker, &tick) && !plant.in_step() {
            report.cut = false;
            break;
        }
        if live.real_time {
            let due = t0 + Duration::from_secs_f64(t + dt);
            if let Some(ahead) = due.checked_duration_since(Instant::now()) {
                std::thread::sleep(ahead);
            }
        }
    }
    report.wall_s = t0.elapsed().as_secs_f64();
    plant.finish(&mut report);
    if let Some(lg) = logger {
        report.log_messages = lg.message_count();
        lg.close()?;
    }
    Ok(report)
}

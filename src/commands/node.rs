//! `gaitmix node MODULE SCENARIO`: one module of Figure 8 as its own process, over the iceoryx2
//! topics of a namespace (crates/ipc). Every process of a run takes the same scenario, namespace
//! and mode; `gaitmix launch` starts them all.

use std::path::PathBuf;
use std::time::Duration;

use anyhow::Context;
use gaitmix::mixer::scenario::Scenario;
use gaitmix_ipc::{Ipc, Namespace};
use gaitmix_nodes::robot::{End, RobotOptions, RobotSummary};
use gaitmix_nodes::{NodeOptions, Timing};

use super::sim_args::SimArgs;

/// The modules.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Module {
    /// The main planner: answers command queries from the scenario.
    MainPlanner,
    /// The step planner and the walking pattern generator.
    Generator,
    /// The sequence manager: the body reference every 1 ms, step requests.
    SequenceManager,
    /// The online balancer: joint targets from sensors and the reference.
    Balancer,
    /// The simulated robot (servo, rapier, sensors): the 1 ms clock.
    Robot,
    /// The MCAP logger (needs --log).
    Logger,
}

impl Module {
    /// Every module, in the order `launch` starts them (the robot, the clock, last).
    pub const ALL: [Module; 6] = [
        Module::Logger,
        Module::MainPlanner,
        Module::Generator,
        Module::SequenceManager,
        Module::Balancer,
        Module::Robot,
    ];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Module::MainPlanner => "main-planner",
            Module::Generator => "generator",
            Module::SequenceManager => "sequence-manager",
            Module::Balancer => "balancer",
            Module::Robot => "robot",
            Module::Logger => "logger",
        }
    }
}

/// What every node and `launch` take besides the simulation's options.
#[derive(clap::Args, Clone, Debug)]
pub struct RunArgs {
    /// The run's namespace: services `gaitmix/<ns>/<topic>`, files `gx_<ns>_*` (default: the
    /// robot's name).
    #[arg(long)]
    pub ns: Option<String>,
    /// Real time: the robot ticks on a 1 ms timerfd; on a tick whose targets come late its own
    /// controller drives the legs. Default: lockstep (deterministic, as `gaitmix sim`).
    #[arg(long)]
    pub realtime: bool,
    /// Robot: end the run after standing this long with no command source, s.
    #[arg(long, default_value_t = 1.0)]
    pub hold_s: f64,
    /// Robot, real time: the targets' deadline after the start of a tick, µs.
    #[arg(long, default_value_t = 500)]
    pub deadline_us: u64,
    /// Robot: run the controller in the robot's process (no balancer node).
    #[arg(long)]
    pub inprocess_balancer: bool,
    /// Robot: the longest run, s (at most 86400). Default: 300 s, and a scenario that may be
    /// longer, or a timeline that never stops the walk, is refused (as `gaitmix sim` does); with
    /// --max-s the run is cut there.
    #[arg(long)]
    pub max_s: Option<f64>,
    /// Robot: write the run's figures as JSON here.
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// How long a wait for a peer goes before the peer's liveness is checked, ms.
    #[arg(long, default_value_t = 20)]
    pub liveness_ms: u64,
    /// Lockstep: how long a wait for a live peer's answer goes before the peer is taken for
    /// hung (alive but not answering, or only with messages that are refused), s. Real time
    /// waits end at the tick's deadline (`--deadline-us`).
    #[arg(long, default_value_t = gaitmix_nodes::GIVE_UP.as_secs_f64())]
    pub peer_timeout_s: f64,
    /// No status lines.
    #[arg(long)]
    pub quiet: bool,
    /// Run each node under SCHED_FIFO at this priority, memory locked (needs root or
    /// CAP_SYS_NICE).
    #[arg(long)]
    pub rt_priority: Option<i32>,
}

/// Arguments of `gaitmix node`.
#[derive(clap::Args)]
pub struct Args {
    /// Which module.
    #[arg(value_enum)]
    module: Module,
    /// The scenario (the `gaitmix run` format).
    scenario: PathBuf,
    #[command(flatten)]
    common: SimArgs,
    #[command(flatten)]
    run: RunArgs,
    /// Robot: wait for a logger before the first tick.
    #[arg(long)]
    wait_for_logger: bool,
    /// Give up when no other module of the namespace has started within this long, s (a node
    /// started alone, or in the wrong namespace): the node ends, its files removed, with an
    /// error naming the namespace. `gaitmix launch` starts them together.
    #[arg(long, default_value_t = 60.0)]
    wait_peers_s: f64,
}

/// Set when [`watch_for_peers`] gave up: the node was asked to stop because it stood alone.
static ALONE: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Watches, from a thread of its own, for another module of `ns` than `module`: once one is
/// alive the watch ends (every wait for a peer has its own deadline from then on); when none
/// is within `limit`, asks the node to stop, as SIGTERM would, and marks it [`ALONE`].
fn watch_for_peers(
    ns: Namespace,
    module: &'static str,
    limit: Duration,
    done: std::sync::Arc<std::sync::atomic::AtomicBool>,
) -> std::thread::JoinHandle<()> {
    let watcher = format!("{module}-watch");
    let t0 = std::time::Instant::now();
    std::thread::spawn(move || {
        // An inspector: it lists the namespace's nodes and removes nothing of theirs.
        let Ok(ipc) = Ipc::inspector(&ns, &watcher) else {
            return;
        };
        loop {
            let others = ipc.peers().is_ok_and(|p| {
                p.alive
                    .iter()
                    .any(|m| m != module && !m.ends_with("-watch"))
            });
            if others
                || gaitmix_ipc::signal::stop_requested()
                || done.load(std::sync::atomic::Ordering::SeqCst)
            {
                return;
            }
            if t0.elapsed() >= limit {
                ALONE.store(true, std::sync::atomic::Ordering::SeqCst);
                gaitmix_ipc::signal::request_stop();
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    })
}

/// The namespace of a run: `--ns`, or the robot's name made a valid namespace.
pub fn namespace(ns: Option<&str>, robot_name: &str) -> anyhow::Result<Namespace> {
    let name = match ns {
        Some(n) => n.to_string(),
        None => robot_name
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
            .collect(),
    };
    Namespace::new(&name).map_err(Into::into)
}

/// A run's time limit over processes, as `gaitmix sim` sets it ([`super::time_limit`]): `launch`
/// checks it before any node starts and gives it to each.
pub(super) fn time_limit(
    sc: &Scenario,
    path: &std::path::Path,
    params: &gaitmix::core::model::RobotParams,
    given: Option<f64>,
) -> anyhow::Result<f64> {
    super::time_limit(
        sc,
        path,
        params,
        given,
        super::sim::DEFAULT_MAX_S,
        super::sim::MAX_MAX_S,
    )
}

/// A node whose loops make no progress this long is stuck
/// ([`gaitmix_ipc::signal::exit_if_stuck`]): four times the default peer timeout, and well
/// beyond the longest single call of a healthy node (loading a library, writing a report).
const STUCK: Duration = Duration::from_secs(20);

/// `gaitmix node`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    gaitmix_ipc::signal::install();
    // The robot survives a truncated run file (its pages then read as zeros) to end its run
    // standing, with its report; every other node ends by the signal.
    gaitmix_ipc::signal::contain_memory_faults(args.module.name(), args.module == Module::Robot);
    gaitmix_ipc::signal::exit_if_stuck_after_stop(Duration::from_secs(10));
    // Every wait of a node has a timeout and marks progress on each round: only a call that
    // never returns (the transport spinning on a corrupted file of the run) stops its loops,
    // and then the node ends and `launch` ends the run naming it.
    gaitmix_ipc::signal::exit_if_stuck(STUCK);
    let robot = gaitmix::robots::load(args.common.robot.as_deref()).context("loading the robot")?;
    let lib = super::sim_args::library(&args.common)?;
    let sc = Scenario::read(&args.scenario)?;
    let mut opts = NodeOptions::new(namespace(
        args.run.ns.as_deref(),
        robot.model.name.as_str(),
    )?);
    opts.timing = if args.run.realtime {
        Timing::RealTime
    } else {
        Timing::Lockstep
    };
    opts.liveness = Duration::from_millis(args.run.liveness_ms.max(1));
    let pt = args.run.peer_timeout_s;
    if !(pt.is_finite() && (0.01..=86_400.0).contains(&pt)) {
        anyhow::bail!("--peer-timeout-s {pt} must be a time in [0.01, 86400] s");
    }
    opts.peer_timeout = Duration::from_secs_f64(pt);
    if args.run.quiet {
        opts.status_every = None;
    }
    // A node ends on its own signals (gaitmix_ipc::signal), not on the closed loop's stop flag.
    let mut cfg = super::sim_args::config(
        &robot,
        &sc,
        &args.common,
        &gaitmix::sim::closed_loop::StopFlag::new(),
    )?;
    cfg.max_s = time_limit(&sc, &args.scenario, &robot.model.params, args.run.max_s)?;
    // The pace families, for every module that plans or reads steps.
    let pace_bytes = cfg.paces.clone();
    let paces: Vec<&[u8]> = pace_bytes.iter().map(|p| p.as_ref()).collect();
    if let Some(p) = args.run.rt_priority {
        gaitmix_ipc::clock::realtime(p).context("real-time scheduling")?;
    }
    let name = args.module.name();
    if !(args.wait_peers_s.is_finite() && args.wait_peers_s > 0.0 && args.wait_peers_s <= 86_400.0)
    {
        anyhow::bail!(
            "--wait-peers-s {} must be a time in (0, 86400] s",
            args.wait_peers_s
        );
    }
    let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let watch = watch_for_peers(
        opts.ns.clone(),
        name,
        Duration::from_secs_f64(args.wait_peers_s),
        done.clone(),
    );
    // iceoryx2 panics on some corrupted structures of the run's shared memory (its dynamic
    // config of another messaging pattern, seen when a port closes): the node ends with one line
    // saying so, not with the panic's kilobytes of debug output, and its files are handled below
    // as on any other end.
    std::panic::set_hook(Box::new(move |info| {
        let text = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        let text: String = text.chars().take(160).collect();
        let place = info
            .location()
            .map_or(String::new(), |l| format!(" at {}:{}", l.file(), l.line()));
        gaitmix_ipc::say!("[{name}] panicked{place}: {text}…");
    }));
    let ran = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        run_module(args, name, &robot, &lib, &sc, &opts, cfg, &paces)
    }))
    .unwrap_or_else(|_| {
        Err(anyhow::anyhow!(
            "{name}: a panic inside the transport, most likely the run's shared memory corrupted by another process"
        ))
    });
    // The watch's own node ends before the process does (a thread cut off at exit would leave
    // its files, as a killed node's).
    done.store(true, std::sync::atomic::Ordering::SeqCst);
    let _ = watch.join();
    // The last node of a run started by hand removes the run's files, as `launch` does after
    // its children; while another module lives, its files are its own.
    // Not over an empty (truncated) file of the run: iceoryx2 0.10 would wait forever to open
    // it for the new node (docs/processes.md); launch removes the files then.
    let last = opts.ns.empty_file().is_none()
        && Ipc::inspector(&opts.ns, &format!("{name}-watch"))
            .and_then(|ipc| ipc.peers())
            .is_ok_and(|p| p.alive.iter().all(|m| m.ends_with("-watch")));
    if last {
        opts.ns.purge_files();
    }
    // Alone, whatever the module made of the stop (the robot: its sequence manager never came)
    // is the consequence; standing alone is the error.
    if ALONE.load(std::sync::atomic::Ordering::SeqCst) {
        anyhow::bail!(
            "no other module of namespace {} started within {} s (--wait-peers-s): start them all with `gaitmix launch`, or each with `gaitmix node MODULE --ns {}`",
            opts.ns.as_str(),
            args.wait_peers_s,
            opts.ns.as_str()
        );
    }
    ran
}

/// One module's node, to its end.
#[allow(clippy::too_many_arguments)]
fn run_module(
    args: &Args,
    name: &'static str,
    robot: &gaitmix::core::load::LoadedRobot,
    lib: &[u8],
    sc: &Scenario,
    opts: &NodeOptions,
    cfg: gaitmix::sim::closed_loop::LoopConfig,
    paces: &[&[u8]],
) -> anyhow::Result<()> {
    match args.module {
        Module::MainPlanner => {
            let c = gaitmix_nodes::main_planner::MainPlannerNode::new(opts, sc.script())?.run()?;
            gaitmix_ipc::say!(
                "[{name}] done: {} queries answered, {} refused",
                c.handled,
                c.refused
            );
        }
        Module::Generator => {
            let c = gaitmix_nodes::generator::GeneratorNode::new(
                opts,
                robot,
                lib,
                paces,
                sc.cadence,
                cfg.capture,
            )?
            .run()?;
            gaitmix_ipc::say!(
                "[{name}] done: {} requests answered, {} refused",
                c.handled,
                c.refused
            );
        }
        Module::SequenceManager => {
            let mut n = gaitmix_nodes::sequence::SequenceNode::new(
                opts,
                robot,
                lib,
                paces,
                sc.first,
                cfg.capture,
            )?;
            let c = n.run()?;
            gaitmix_ipc::say!(
                "[{name}] done: {} steps queued, {} requests unanswered, {} refused",
                n.queued,
                n.unanswered,
                c.refused
            );
        }
        Module::Balancer => {
            let dt = gaitmix::mixer::Walker::from_library(lib, &robot.model, sc.first)
                .map_err(|e| anyhow::anyhow!("{e}"))?
                .dt();
            match gaitmix_nodes::balancer::BalancerNode::new(opts, robot, cfg.balancer, dt)? {
                Some(mut n) => {
                    let c = n.run()?;
                    gaitmix_ipc::say!(
                        "[{name}] done: {} ticks answered, {} refused, {} IK failures",
                        c.handled,
                        c.refused,
                        n.ik_failures
                    );
                }
                None => gaitmix_ipc::say!("[{name}] stopped before the run began"),
            }
        }
        Module::Robot => {
            let dt = cfg.sim.dt;
            let mut ro = RobotOptions::new(cfg);
            ro.wait_for_logger = args.wait_for_logger;
            ro.hold_s = args.run.hold_s;
            ro.deadline = Duration::from_micros(args.run.deadline_us);
            ro.inprocess_balancer = args.run.inprocess_balancer;
            let mut node = gaitmix_nodes::robot::RobotNode::new(opts, robot, lib, paces, ro)?;
            let summary = node.run()?;
            // The report before the node's ports close: over corrupted shared memory, closing
            // them can panic inside iceoryx2.
            if let Some(p) = &args.run.report {
                gaitmix::output::write_file(p, report_json(&summary).to_string().as_bytes())
                    .with_context(|| format!("writing {}", p.display()))?;
            }
            print_summary(&summary, sc, &args.run, dt)?;
            if summary.end == End::SharedMemoryLost {
                // Its ports are on pages of zeros: closing them is not safe, nor needed (the
                // process ends, and launch removes the run's files).
                std::mem::forget(node);
            } else {
                drop(node);
            }
            if summary.end == End::SharedMemoryLost {
                anyhow::bail!(
                    "a file of the run's shared memory was truncated under the robot: the run ended at t = {:.2} s, standing = {}",
                    summary.ticks as f64 * dt,
                    summary.report.fell_at.is_none()
                );
            }
            if summary.end == End::Hung {
                anyhow::bail!(
                    "the sequence manager is alive but did not answer (--peer-timeout-s {} s, twice in a row): taken for hung",
                    args.run.peer_timeout_s
                );
            }
            if summary.end == End::Fell {
                anyhow::bail!(
                    "the robot fell at t = {:.2} s",
                    summary.report.fell_at.unwrap_or(0.0)
                );
            }
            super::check_refused(summary.report.rejected.len(), &args.scenario)?;
        }
        Module::Logger => {
            // The live view, when asked for, is fed by the logger: it sees every message the log
            // gets, in the same schemas.
            let path = args.common.log.as_deref();
            if path.is_none() && !super::live::asked(&args.common) {
                anyhow::bail!("the logger needs --log FILE, --live or both");
            }
            let server = super::live::serve(&args.common, robot)?;
            let tee = super::live::parts(server.as_ref()).tee;
            let mut n = gaitmix_nodes::logger::LoggerNode::with_tee(opts, robot, path, tee)?;
            let file = n
                .path()
                .map_or("the live view".to_string(), |p| p.display().to_string());
            let messages = n.run()?;
            drop(server);
            gaitmix_ipc::say!("[{name}] done: {file} ({messages} messages)");
        }
    }
    Ok(())
}

fn print_summary(s: &RobotSummary, sc: &Scenario, run: &RunArgs, dt: f64) -> anyhow::Result<()> {
    super::table::print_table(&[("scenario (processes)", &s.report)])?;
    super::table::print_rejected(&s.report, sc, dt)?;
    outln!("steps: {}", s.report.kinds.join(" "))?;
    println!(
        "ended: {:?} after {} ticks; targets held {} (late {}), timer overruns {}, references missing {}, refused {}",
        s.end, s.ticks, s.held, s.late, s.overruns, s.reference_missing, s.refused
    );
    if let Some(t) = s.balancer_lost_at {
        outln!("the balancer was lost at t = {t:.3} s: the robot's own controller drove the legs")?;
    }
    let l = &s.latency;
    outln!(
        "sensors -> targets round trip{} over {} ticks: p50 {:.1} us, p99 {:.1} us, p99.9 {:.1} us, max {:.1} us",
        if run.inprocess_balancer {
            " (controller in process)"
        } else {
            ""
        },
        l.n,
        l.p50_ns as f64 / 1e3,
        l.p99_ns as f64 / 1e3,
        l.p999_ns as f64 / 1e3,
        l.max_ns as f64 / 1e3
    )?;
    Ok(())
}

/// The robot's summary as JSON (for tests and the latency benchmark).
pub fn report_json(s: &RobotSummary) -> serde_json::Value {
    let r = &s.report;
    serde_json::json!({
        "end": format!("{:?}", s.end),
        "ticks": s.ticks,
        "steps": r.steps,
        "kinds": r.kinds,
        "fell": r.fell,
        "max_tilt_deg": r.max_tilt.to_degrees(),
        "min_torso_height_m": r.min_torso_height,
        "sim_s": r.sim_s,
        "wall_s": r.wall_s,
        "max_footprint_error_mm": r.max_footprint_error() * 1e3,
        "zmp_error_avg_mm": r.zmp_error_avg * 1e3,
        "rejected": r.rejected.len(),
        "clamped": r.clamped.len(),
        "ik_failures": r.ik_failures,
        "held": s.held,
        "late": s.late,
        "overruns": s.overruns,
        "reference_missing": s.reference_missing,
        "refused": s.refused,
        "balancer_lost_at": s.balancer_lost_at,
        "frames": s.frames,
        "events": s.events,
        "latency": {
            "n": s.latency.n,
            "p50_us": s.latency.p50_ns as f64 / 1e3,
            "p99_us": s.latency.p99_ns as f64 / 1e3,
            "p999_us": s.latency.p999_ns as f64 / 1e3,
            "max_us": s.latency.max_ns as f64 / 1e3,
        },
    })
}

//! `gaitmix launch SCENARIO`: every module of Figure 8 as its own child process (`gaitmix node
//! …`) in one namespace. It shows which run and which ended how, stops them in order on Ctrl-C or
//! SIGTERM (the robot first: it ends the run, and the others end with it; the logger last), and
//! exits non-zero when one of them failed. A node that dies does not stop the others: the robot
//! comes to rest on its stopping step, as a real robot would.

use std::os::unix::process::CommandExt;
use std::path::PathBuf;
use std::process::{Child, Command, ExitStatus};
use std::time::{Duration, Instant};

use anyhow::Context;
use gaitmix_ipc::Ipc;

use super::node::{Module, RunArgs, namespace};
use super::sim_args::SimArgs;

/// Arguments of `gaitmix launch`.
#[derive(clap::Args)]
pub struct Args {
    /// The scenario (the `gaitmix run` format).
    scenario: PathBuf,
    #[command(flatten)]
    common: SimArgs,
    #[command(flatten)]
    run: RunArgs,
    /// Write `module pid` lines here once every child has started (for fault tests).
    #[arg(long)]
    pids: Option<PathBuf>,
}

struct Running {
    module: Module,
    child: Child,
    status: Option<ExitStatus>,
    /// Stopped by launch itself (not a failure).
    stopped: bool,
    /// Since when its process has been stopped (SIGSTOP, a debugger's stop), if it is.
    stopped_since: Option<Instant>,
    /// Taken for frozen and killed (a failure).
    frozen: bool,
}

/// How long a node may stay stopped before launch takes it for frozen: longer than a debugger's
/// breakpoint glance or a short SIGSTOP the run survives, short enough that a node frozen for
/// good ends the run within a few seconds.
const FROZEN: Duration = Duration::from_secs(2);

/// The process is stopped (state `T` or `t` in /proc/PID/stat): it runs no code until SIGCONT.
fn is_stopped(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .ok()
        .and_then(|s| {
            s.rsplit_once(')')
                .map(|(_, rest)| rest.trim_start().starts_with(['T', 't']))
        })
        .unwrap_or(false)
}

fn describe(s: &ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    match (s.code(), s.signal()) {
        (Some(gaitmix_ipc::signal::STUCK_EXIT), _) => format!(
            "exit code {} (stuck: its loops made no progress)",
            gaitmix_ipc::signal::STUCK_EXIT
        ),
        (Some(c), _) => format!("exit code {c}"),
        (None, Some(sig)) => {
            let name = match sig {
                libc::SIGBUS => " (SIGBUS: a mapped shared-memory file truncated under it)",
                libc::SIGSEGV => " (SIGSEGV)",
                libc::SIGKILL => " (SIGKILL)",
                libc::SIGTERM => " (SIGTERM)",
                _ => "",
            };
            format!("killed by signal {sig}{name}")
        }
        _ => "ended".to_string(),
    }
}

/// Ended by a memory fault (SIGBUS, SIGSEGV), an abort, a Rust panic (exit code 101) or its
/// stuck-loop watchdog ([`gaitmix_ipc::signal::STUCK_EXIT`]).
fn crashed(s: &ExitStatus) -> bool {
    use std::os::unix::process::ExitStatusExt;
    matches!(
        s.signal(),
        Some(libc::SIGBUS | libc::SIGSEGV | libc::SIGABRT)
    ) || matches!(s.code(), Some(101 | gaitmix_ipc::signal::STUCK_EXIT))
}

fn sigterm(child: &Child) {
    // SAFETY: a plain kill(2) of our own child's pid.
    unsafe {
        libc::kill(child.id() as libc::pid_t, libc::SIGTERM);
    }
}

/// `gaitmix launch`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    gaitmix_ipc::signal::install();
    let robot = gaitmix::robots::load(args.common.robot.as_deref()).context("loading the robot")?;
    let ns = namespace(args.run.ns.as_deref(), robot.model.name.as_str())?;
    // The run's time limit, checked here as `sim` checks it (a NaN, a zero, a timeline that
    // never stops the walk are refused before any node starts), and given to every node. The
    // inputs are checked before the namespace is touched: a refused launch leaves no file in
    // /dev/shm.
    let sc = gaitmix::mixer::scenario::Scenario::read(&args.scenario)
        .with_context(|| format!("scenario {}", args.scenario.display()))?;
    let max_s = super::node::time_limit(&sc, &args.scenario, &robot.model.params, args.run.max_s)?;
    // No output over an input: the log (and its picture), the report, the pid file.
    let read = super::inputs(
        args.common.robot.as_deref(),
        Some(&robot),
        args.common.library.as_deref(),
        &[&args.scenario],
    );
    for out in [
        args.common.log.as_ref(),
        args.run.report.as_ref(),
        args.pids.as_ref(),
    ]
    .into_iter()
    .flatten()
    {
        super::refuse_input(out, &read)?;
    }
    // A run of this namespace must not be alive; the files of a killed one are removed here.
    // Files no process maps are left over whatever they hold (a killed run's, or garbage that
    // iceoryx2 would wait on forever): removed before iceoryx2 reads any of them.
    if !ns.in_use() {
        let stale = ns.purge_files();
        if stale > 0 {
            gaitmix_ipc::say!(
                "[launch] removed {stale} files of namespace {} that no process uses (an earlier run's)",
                ns.as_str()
            );
        }
    }
    {
        let ipc = Ipc::inspector(&ns, "launch")?;
        let peers = ipc.peers()?;
        let others: Vec<&String> = peers.alive.iter().filter(|m| *m != "launch").collect();
        if !others.is_empty() {
            anyhow::bail!(
                "namespace {} is in use (live nodes: {others:?}); pass another --ns",
                ns.as_str()
            );
        }
        if !peers.dead.is_empty() {
            gaitmix_ipc::say!("[launch] cleaned up after a killed run: {:?}", peers.dead);
        }
    }
    let exe = std::env::current_exe().context("finding the gaitmix binary")?;
    let mut base: Vec<String> = vec![
        args.scenario.display().to_string(),
        "--ns".into(),
        ns.as_str().into(),
        "--hold-s".into(),
        args.run.hold_s.to_string(),
        "--deadline-us".into(),
        args.run.deadline_us.to_string(),
        "--max-s".into(),
        max_s.to_string(),
        "--liveness-ms".into(),
        args.run.liveness_ms.to_string(),
        "--peer-timeout-s".into(),
        args.run.peer_timeout_s.to_string(),
    ];
    // A run watched live plays at the speed it walks (as `sim --live` does); the logger node
    // serves the view.
    let live = super::live::asked(&args.common);
    for (flag, on) in [
        ("--realtime", args.run.realtime || live),
        ("--quiet", args.run.quiet),
        ("--inprocess-balancer", args.run.inprocess_balancer),
    ] {
        if on {
            base.push(flag.into());
        }
    }
    if let Some(p) = args.run.rt_priority {
        base.extend(["--rt-priority".to_string(), p.to_string()]);
    }
    base.extend(args.common.forwarded());
    let mut children: Vec<Running> = Vec::new();
    for module in Module::ALL {
        let logger = args.common.log.is_some() || live;
        if module == Module::Logger && !logger {
            continue;
        }
        if module == Module::Balancer && args.run.inprocess_balancer {
            continue;
        }
        let mut cmd = Command::new(&exe);
        cmd.arg("node").arg(module.name()).args(&base);
        // Its own process group: a terminal's Ctrl-C reaches launch only, which stops the nodes
        // in order.
        cmd.process_group(0);
        // A node outlives no launch: when launch dies (SIGKILL included), the kernel sends each
        // node SIGTERM, on which it stops as it does when launch ends the run.
        let parent = std::process::id() as libc::pid_t;
        // SAFETY: between fork and exec only async-signal-safe calls (prctl, getppid).
        unsafe {
            cmd.pre_exec(move || {
                if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                // Launch died before the prctl: nobody will send the signal.
                if libc::getppid() != parent {
                    return Err(std::io::Error::other(
                        "gaitmix launch ended before its node started",
                    ));
                }
                Ok(())
            });
        }
        if let Some(log) = &args.common.log {
            cmd.arg("--log").arg(log);
        }
        if module == Module::Logger {
            cmd.args(super::live::forwarded(&args.common));
        }
        if module == Module::Robot {
            if logger {
                cmd.arg("--wait-for-logger");
            }
            if let Some(r) = &args.run.report {
                cmd.arg("--report").arg(r);
            }
        }
        let child = cmd
            .spawn()
            .with_context(|| format!("starting {}", module.name()))?;
        gaitmix_ipc::say!("[launch] {} started (pid {})", module.name(), child.id());
        children.push(Running {
            module,
            child,
            status: None,
            stopped: false,
            stopped_since: None,
            frozen: false,
        });
    }
    if let Some(p) = &args.pids {
        let text: String = children
            .iter()
            .map(|c| format!("{} {}\n", c.module.name(), c.child.id()))
            .collect();
        gaitmix::output::write_file(p, text.as_bytes())
            .with_context(|| format!("writing {}", p.display()))?;
    }
    let mut robot_done: Option<Instant> = None;
    let mut stopping = false;
    loop {
        // A node that crashed on a memory fault or a panic (the run's shared memory corrupted
        // under it, as far as gaitmix knows) ends the run as a frozen one does: the other
        // nodes' view of the run is not to be trusted either. A node killed from outside
        // (SIGKILL) is a fault the run rides out (the stopping step, the robot's own
        // controller).
        let mut froze = None;
        for c in children.iter_mut().filter(|c| c.status.is_none()) {
            if let Some(s) = c.child.try_wait()? {
                gaitmix_ipc::say!("[launch] {} ended: {}", c.module.name(), describe(&s));
                c.status = Some(s);
                if c.module == Module::Robot {
                    robot_done = Some(Instant::now());
                }
                if crashed(&s) {
                    froze = Some(c.module);
                }
            }
        }
        if children.iter().all(|c| c.status.is_some()) {
            break;
        }
        // A node stopped for FROZEN answers nobody: killed, and the run ended as on Ctrl-C (the
        // robot first; when the robot is the frozen one, every other node at once).
        for c in children
            .iter_mut()
            .filter(|c| c.status.is_none() && !c.frozen)
        {
            if !is_stopped(c.child.id()) {
                c.stopped_since = None;
                continue;
            }
            let since = *c.stopped_since.get_or_insert_with(Instant::now);
            if since.elapsed() >= FROZEN {
                gaitmix_ipc::say!(
                    "[launch] {} has been stopped for {} s (SIGSTOP or a debugger): frozen, killing it and ending the run",
                    c.module.name(),
                    FROZEN.as_secs()
                );
                let _ = c.child.kill();
                c.frozen = true;
                froze = Some(c.module);
            }
        }
        if let Some(m) = froze
            && !stopping
        {
            stopping = true;
            for c in children
                .iter_mut()
                .filter(|c| c.status.is_none() && !c.frozen)
            {
                if m == Module::Robot || c.module == Module::Robot {
                    sigterm(&c.child);
                    c.stopped = true;
                }
            }
            robot_done.get_or_insert_with(Instant::now);
        }
        if gaitmix_ipc::signal::stop_requested() && !stopping {
            // In order: the robot (the clock) ends the run; the others end with it.
            stopping = true;
            gaitmix_ipc::say!("[launch] stopping");
            for c in &mut children {
                if c.status.is_none() && c.module == Module::Robot {
                    sigterm(&c.child);
                    c.stopped = true;
                }
            }
            robot_done.get_or_insert_with(Instant::now);
        }
        // After the run, the nodes end by themselves; a straggler is stopped, logger last (a
        // second after the robot when one froze: a node waiting on it in lockstep never ends).
        let grace = if children.iter().any(|c| c.frozen) {
            Duration::from_secs(1)
        } else {
            Duration::from_secs(5)
        };
        if let Some(t) = robot_done
            && t.elapsed() > grace
        {
            let order = [
                Module::MainPlanner,
                Module::Generator,
                Module::SequenceManager,
                Module::Balancer,
                Module::Logger,
            ];
            let next = order.iter().find_map(|m| {
                children
                    .iter()
                    .position(|c| c.module == *m && c.status.is_none() && !c.stopped)
            });
            if let Some(i) = next {
                let c = &mut children[i];
                gaitmix_ipc::say!("[launch] {} did not end: stopping it", c.module.name());
                sigterm(&c.child);
                c.stopped = true;
            } else if t.elapsed() > Duration::from_secs(15) {
                for c in children.iter_mut().filter(|c| c.status.is_none()) {
                    let _ = c.child.kill();
                }
            }
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    // Every process of the run has ended: its files can go.
    let purged = ns.purge_files();
    if purged > 0 && !args.run.quiet {
        gaitmix_ipc::say!(
            "[launch] removed {purged} shared-memory files of {}",
            ns.as_str()
        );
    }
    // The robot's own exit code for a walk that went on without some footprints: the run
    // itself ended well.
    let refused = |c: &Running| {
        c.module == Module::Robot
            && c.status
                .is_some_and(|s| s.code() == Some(i32::from(super::SomeRefused::EXIT_CODE)))
    };
    let failed: Vec<String> = children
        .iter()
        .filter(|c| {
            c.frozen || (!c.stopped && c.status.is_some_and(|s| !s.success()) && !refused(c))
        })
        .map(|c| {
            if c.frozen {
                format!(
                    "{} (frozen: stopped for {} s, killed)",
                    c.module.name(),
                    FROZEN.as_secs()
                )
            } else {
                format!(
                    "{} ({})",
                    c.module.name(),
                    c.status.map(|s| describe(&s)).unwrap_or_default()
                )
            }
        })
        .collect();
    if !failed.is_empty() {
        anyhow::bail!("failed: {}", failed.join(", "));
    }
    // Stopped by Ctrl-C or SIGTERM: the run did not end by itself, so the exit code says so
    // (128 + the signal), as `sim` and `demo` do; the logger finished the log before it ended.
    if let Some(sig) = gaitmix_ipc::signal::signal_received() {
        let log = match (
            &args.common.log,
            children.iter().find(|c| c.module == Module::Logger),
        ) {
            (Some(l), Some(c)) if c.status.is_some_and(|s| s.success()) => {
                format!("; the log {} is complete", l.display())
            }
            (Some(l), _) => format!("; the logger did not finish {}", l.display()),
            (None, _) => String::new(),
        };
        return Err(super::interrupt::Interrupted::of_processes(sig, log).into());
    }
    if children.iter().any(refused) {
        // The robot node printed the refusals; the count is in its report.
        return Err(super::SomeRefused {
            scenario: args.scenario.display().to_string(),
            what: "footprints".to_string(),
        }
        .into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::process::ExitStatusExt;

    /// A wait status as waitpid gives it: an exit code in the second byte, a signal in the first.
    fn exited(code: i32) -> ExitStatus {
        ExitStatus::from_raw(code << 8)
    }

    #[test]
    fn a_node_ended_by_its_watchdog_ends_the_run_like_a_crash_and_is_named_stuck() {
        let stuck = exited(gaitmix_ipc::signal::STUCK_EXIT);
        assert!(crashed(&stuck));
        assert_eq!(
            describe(&stuck),
            "exit code 4 (stuck: its loops made no progress)"
        );
        // A panic and the memory faults too; a clean end, an error exit and a kill from
        // outside do not end the run.
        assert!(crashed(&exited(101)));
        assert!(crashed(&ExitStatus::from_raw(libc::SIGBUS)));
        assert!(crashed(&ExitStatus::from_raw(libc::SIGSEGV)));
        for s in [exited(0), exited(1), ExitStatus::from_raw(libc::SIGKILL)] {
            assert!(!crashed(&s), "{s:?}");
        }
    }
}

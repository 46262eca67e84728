//! `--live` and `--teleop` of `gaitmix sim` / `demo`: starts the live view's server and the
//! keyboard (or gamepad) reader, and drives the closed loop with them. Without the `live`
//! feature the options do not exist and [`serve`] gives no server.

use gaitmix::core::load::LoadedRobot;
use gaitmix::sim::closed_loop::Live;

#[cfg(feature = "live")]
use super::sim_args::ScenarioArgs;
use super::sim_args::SimArgs;

/// Default limit of a drive by hand, s (an hour; `--max-s` sets another, at most a day).
#[cfg(feature = "live")]
const TELEOP_MAX_S: f64 = 3600.0;
/// Largest `--max-s` of a drive, s (a day).
#[cfg(feature = "live")]
const TELEOP_MAX_MAX_S: f64 = 86_400.0;

/// The live view of a run, kept alive for its length.
#[cfg(feature = "live")]
pub(crate) type Server = gaitmix::live::LiveServer;
/// No live view without the `live` feature.
#[cfg(not(feature = "live"))]
pub(crate) type Server = ();

/// Starts the live view when `--live` asks for one: prints its address, and with
/// `--wait-client` blocks until a Foxglove client subscribes.
#[cfg(feature = "live")]
pub(crate) fn serve(args: &SimArgs, robot: &LoadedRobot) -> anyhow::Result<Option<Server>> {
    match args.live.as_deref() {
        Some(addr) => Ok(Some(serve_on(addr, args.wait_client, robot)?)),
        None => Ok(None),
    }
}

/// The live view on `addr`, announced; with `wait`, once a client has subscribed.
#[cfg(feature = "live")]
fn serve_on(addr: &str, wait: bool, robot: &LoadedRobot) -> anyhow::Result<Server> {
    let server = gaitmix::live::serve(addr, robot)?;
    outln!(
        "live view: {} (Foxglove: Open connection, Foxglove WebSocket; layout docs/foxglove-layout.json)",
        server.url()
    )?;
    if wait {
        outln!("waiting for a Foxglove client to subscribe ...")?;
        server.wait_for_subscriber();
    }
    Ok(server)
}

/// Whether `--live` was given.
#[cfg(feature = "live")]
pub(crate) fn asked(args: &SimArgs) -> bool {
    args.live.is_some()
}

/// Without the `live` feature there is no `--live`.
#[cfg(not(feature = "live"))]
pub(crate) fn asked(_args: &SimArgs) -> bool {
    false
}

/// The live view's options as `gaitmix launch` passes them to the logger node.
#[cfg(feature = "live")]
pub(crate) fn forwarded(args: &SimArgs) -> Vec<String> {
    let mut v = Vec::new();
    if let Some(addr) = &args.live {
        v.push(format!("--live={addr}"));
        if args.wait_client {
            v.push("--wait-client".to_string());
        }
    }
    v
}

/// Without the `live` feature there is nothing to pass.
#[cfg(not(feature = "live"))]
pub(crate) fn forwarded(_args: &SimArgs) -> Vec<String> {
    Vec::new()
}

/// Without the `live` feature there is no `--live`.
#[cfg(not(feature = "live"))]
pub(crate) fn serve(_args: &SimArgs, _robot: &LoadedRobot) -> anyhow::Result<Option<Server>> {
    Ok(None)
}

/// The live parts of a run with `server`: its tee, and the wall clock (a run watched live
/// plays at the speed it walks).
pub(crate) fn parts(server: Option<&Server>) -> Live<'static> {
    #[cfg(feature = "live")]
    return Live {
        tee: server.map(Server::tee),
        input: None,
        real_time: server.is_some(),
    };
    #[cfg(not(feature = "live"))]
    {
        let _ = server;
        Live::default()
    }
}

/// `gaitmix sim --teleop`: the robot driven from the keyboard in real time, watched live; the
/// run ends when Esc (or X, Ctrl-C) has stopped the walker and the robot stands.
#[cfg(feature = "live")]
pub(crate) fn teleop(args: &ScenarioArgs) -> anyhow::Result<()> {
    use gaitmix::core::model::Side;
    use gaitmix::live::{ChannelEvents, DEFAULT_ADDR};
    use gaitmix::mixer::scenario::{Commands, Scenario};

    let robot = super::load_robot(args.common.robot.as_deref())?;
    let lib = super::sim_args::library(&args.common)?;
    // No script: the keyboard is the timeline.
    let sc = Scenario {
        first: Side::Left,
        clamp: false,
        cadence: gaitmix::mixer::Cadence::Fixed,
        commands: Commands::Timeline(Vec::new()),
        step_times: Vec::new(),
        pushes: Vec::new(),
    };
    let (stop, which) = super::interrupt::stop_on_signals()?;
    let mut cfg = super::sim_args::config(&robot, &sc, &args.common, &stop)?;
    cfg.max_s = match args.max_s {
        Some(s) if s.is_finite() && s > 0.0 && s <= TELEOP_MAX_MAX_S => s,
        Some(s) => {
            anyhow::bail!("--max-s {s}: must be a number of seconds in (0, {TELEOP_MAX_MAX_S}]")
        }
        None => TELEOP_MAX_S,
    };
    let addr = args.common.live.as_deref().unwrap_or(DEFAULT_ADDR);
    let server = serve_on(addr, args.common.wait_client, &robot)?;
    let (reader, rx) = reader(args)?;
    let mut source = ChannelEvents::new(rx);
    let log = args.common.log.as_deref();
    let live = Live {
        tee: Some(server.tee()),
        input: Some(&mut source),
        real_time: true,
    };
    let r = gaitmix::sim::closed_loop::run_live(
        &robot,
        &lib,
        sc.script(),
        &cfg,
        log,
        live,
        &mut |_| {},
    );
    // The terminal back to normal before anything is printed.
    drop(reader);
    let r = r?;
    if r.interrupted {
        return Err(super::interrupt::interrupted(&which, &r, log).into());
    }
    super::table::print_table(&[("teleop", &r)])?;
    outln!("steps: {}", r.kinds.join(" "))?;
    if let Some(l) = log {
        outln!("log: {} ({} messages)", l.display(), r.log_messages)?;
    }
    Ok(())
}

/// The reader of `--teleop`'s events, kept for the drive's length, and its events.
#[cfg(feature = "live")]
fn reader(
    args: &ScenarioArgs,
) -> anyhow::Result<(
    Box<dyn std::any::Any>,
    std::sync::mpsc::Receiver<gaitmix::live::InputEvent>,
)> {
    use gaitmix::live::keyboard;
    #[cfg(feature = "gamepad")]
    if args.gamepad {
        outln!(
            "gamepad: left stick walks, right stick turns, D-pad taps, South stops, Start ends"
        )?;
        let (pad, rx) = gaitmix::live::gamepad::Gamepad::start()?;
        return Ok((Box::new(pad), rx));
    }
    let _ = args;
    outln!("keys: {}", keyboard::HELP)?;
    let (kb, rx) = keyboard::Keyboard::start()?;
    Ok((Box::new(kb), rx))
}

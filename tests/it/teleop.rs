//! Keyboard teleop: scripted key events, through the same mapping the terminal reader feeds
//! (`gaitmix::live::keyboard::event_of` → `Teleop`), drive the simulated H6 in the closed loop:
//! it steps sideways to the left, turns left, stops when told and ends standing; the MCAP log's
//! step events hold the commanded footprints that show it.

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use gaitmix::live::keyboard::event_of;
use gaitmix::live::{InputEvent, Key, ScriptedEvents, Teleop};
use gaitmix::mixer::main_planner::Script;
use gaitmix::sim::closed_loop::{Live, LoopConfig, run_live};
use gaitmix::sim::log::{
    LogEnd, StepEventMsg, TOPIC_STEP_EVENTS, read_log, read_messages_tolerant, read_topic,
};

/// A key as the terminal reports a press.
fn press(code: KeyCode) -> InputEvent {
    event_of(&KeyEvent::new(code, KeyModifiers::NONE)).expect("a teleop key")
}

#[test]
fn terminal_keys_map_to_teleop_keys() {
    use KeyCode::*;
    for (code, key) in [
        (Up, Key::Forward),
        (Char('w'), Key::Forward),
        (Down, Key::Backward),
        (Char('S'), Key::Backward),
        (Left, Key::Left),
        (Char('a'), Key::Left),
        (Right, Key::Right),
        (Char('d'), Key::Right),
        (Char('q'), Key::TurnLeft),
        (Char('e'), Key::TurnRight),
        (Char(' '), Key::Stop),
        (Esc, Key::Quit),
    ] {
        assert_eq!(press(code), InputEvent::KeyDown(key), "{code:?}");
    }
    let ctrl_c = KeyEvent::new(Char('c'), KeyModifiers::CONTROL);
    assert_eq!(event_of(&ctrl_c), Some(InputEvent::KeyDown(Key::Quit)));
    assert_eq!(
        event_of(&KeyEvent::new(Char('z'), KeyModifiers::NONE)),
        None
    );
}

#[test]
fn taps_move_the_joystick_by_steps_inside_its_range() {
    let mut t = Teleop::new();
    for _ in 0..6 {
        t.apply(InputEvent::KeyDown(Key::Forward));
    }
    let i = t.input().expect("not quit");
    assert_eq!(i.forward, 1.0);
    t.apply(InputEvent::KeyDown(Key::Backward));
    t.apply(InputEvent::KeyDown(Key::Right));
    t.apply(InputEvent::KeyDown(Key::TurnLeft));
    t.apply(InputEvent::KeyUp(Key::TurnLeft));
    let i = t.input().expect("not quit");
    assert_eq!((i.forward, i.sideward, i.turn), (0.75, -0.25, 0.5));
    t.apply(InputEvent::Axis(gaitmix::live::Axis::Turn, f64::NAN));
    assert_eq!(t.input().expect("not quit").turn, 0.0);
    t.apply(InputEvent::KeyDown(Key::Stop));
    assert!(t.input().expect("not quit").is_stop());
    t.apply(InputEvent::KeyDown(Key::Quit));
    assert_eq!(t.input(), None);
}

#[test]
fn scripted_keys_drive_the_robot_sideways_into_a_left_turn_and_to_a_standing_stop() {
    use KeyCode::*;
    let robot = gaitmix::robots::h6::robot().expect("H6");
    let lib = gaitmix::robots::library(None).expect("library");
    let cfg = LoopConfig {
        max_s: 60.0,
        ..LoopConfig::for_robot(&robot)
    };
    // Left twice (sideward 0.5), space; Q (turn 0.5: the smaller library angle), space; Esc.
    let keys = [
        (0.0, Left),
        (0.0, Char('a')),
        (5.0, Char(' ')),
        (8.0, Char('q')),
        (14.0, Char(' ')),
        (17.0, Esc),
    ];
    let mut source = ScriptedEvents::new(keys.iter().map(|&(t, k)| (t, press(k))).collect());
    let dir = std::env::temp_dir().join(format!("gaitmix-teleop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let log = dir.join("teleop.mcap");
    let live = Live {
        input: Some(&mut source),
        ..Live::default()
    };
    let r = run_live(
        &robot,
        &lib,
        Script::Timeline(&[]),
        &cfg,
        Some(&log),
        live,
        &mut |_| {},
    )
    .expect("runs");
    assert!(!r.fell, "fell at {:?}", r.fell_at);
    assert!(!r.cut, "the drive ended before the limit");
    assert!(r.sim_s > 17.0, "ended at {} s, before Esc", r.sim_s);

    let bytes = std::fs::read(&log).expect("log");
    assert_eq!(read_log(&bytes).expect("log").end, LogEnd::Complete);
    let msgs = read_messages_tolerant(&bytes).expect("messages");
    let events: Vec<(u64, StepEventMsg<'static>)> =
        read_topic(&msgs, TOPIC_STEP_EVENTS).expect("events");
    // Each step's start event: its commanded landing (world x, y, yaw) and kind.
    let starts: Vec<(f64, String, f64, f64, f64)> = events
        .iter()
        .filter(|(_, e)| e.achieved.is_none())
        .map(|(t, e)| {
            (
                *t as f64 * 1e-9,
                e.kind.to_string(),
                e.commanded.x,
                e.commanded.y,
                e.commanded.yaw,
            )
        })
        .collect();
    let before = |s: f64| starts.iter().filter(move |x| x.0 < s);
    let within = |a: f64, b: f64| starts.iter().filter(move |x| x.0 >= a && x.0 < b);

    // Sideways to the left: the commanded landings move to +y, not forward, not turning.
    let side: Vec<_> = before(5.0).collect();
    assert!(side.len() >= 3, "{} steps before 5 s", side.len());
    let dy = side.last().expect("steps").3 - side[0].3;
    assert!(dy > 0.1, "sideways {dy} m to the left");
    for s in &side {
        assert!(s.2.abs() < 0.02, "a sideways step lands at x = {} m", s.2);
        assert!(s.4.abs() < 1e-9, "a sideways step turns {} rad", s.4);
    }
    // The left turn: the commanded yaw grows by at least the smaller library angle (10 deg).
    let yaw_before = before(8.0).next_back().expect("a step before the turn").4;
    let turning: Vec<_> = within(8.0, 17.0).collect();
    assert!(turning.iter().any(|s| s.1.contains("Turn")), "{turning:?}");
    let yaw_after = turning.last().expect("turning steps").4;
    assert!(
        yaw_after - yaw_before >= 10f64.to_radians() - 1e-9,
        "turned {} deg",
        (yaw_after - yaw_before).to_degrees()
    );
    // Stopped when told, standing at the end: the last step is a stop, none after Esc.
    assert_eq!(starts.last().expect("steps").1, "Stop");
    assert!(
        within(17.1, f64::MAX).count() <= 1,
        "steps after Esc: {starts:?}"
    );
    println!(
        "teleop: {} steps, sideways {:+.3} m, turned {:+.1} deg, kinds {:?}, ended at {:.2} s",
        starts.len(),
        dy,
        (yaw_after - yaw_before).to_degrees(),
        starts.iter().map(|s| s.1.as_str()).collect::<Vec<_>>(),
        r.sim_s
    );
    let h = robot.model.params.torso_height;
    assert!(
        r.min_torso_height > 0.8 * h,
        "torso down to {} m",
        r.min_torso_height
    );
    let _ = std::fs::remove_dir_all(&dir);
}

//! Teleop by hand: input events (keys, pad axes) and the pure mapping from them to the main
//! planner's joystick input vector ([`Input`], each component in
//! [−1, 1], the paper's Figure 9 joystick).
//!
//! The readers (the terminal's keys in [`super::keyboard`], a gamepad in `super::gamepad`) only
//! turn what they read into [`InputEvent`]s; [`Teleop::apply`] decides what an event does, so a
//! test drives the robot with the same code through [`ScriptedEvents`].
//!
//! Keys work as taps on a joystick that stays where it was left: each press of a direction moves
//! its component by [`Teleop::STEP`] (a turn key by [`Teleop::TURN_STEP`]: one press is the
//! smaller library angle, two the larger), [`Key::Stop`] centres all three, [`Key::Quit`] ends
//! the drive (the walker stops and the run ends standing). Terminals rarely report key releases,
//! so a release changes nothing. An axis sets its component (clamped into [−1, 1]; NaN is 0).

use std::sync::mpsc::Receiver;

use gaitmix_mixer::planner::Input;
use gaitmix_sim::closed_loop::InputSource;

/// What a key or button means.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Key {
    /// Walk forward faster (or backward slower).
    Forward,
    /// Walk backward faster (or forward slower).
    Backward,
    /// Step to the left (+y).
    Left,
    /// Step to the right (−y).
    Right,
    /// Turn left (counter-clockwise seen from above).
    TurnLeft,
    /// Turn right.
    TurnRight,
    /// Centre the joystick: the walker stops.
    Stop,
    /// End the drive.
    Quit,
}

/// A continuous control of a pad.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// Forward (+) / backward (−).
    Forward,
    /// Left (+) / right (−).
    Sideward,
    /// Turn left (+) / right (−).
    Turn,
}

/// One event of a reader.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InputEvent {
    /// A key or button went down.
    KeyDown(Key),
    /// A key or button came up.
    KeyUp(Key),
    /// An axis moved to this value (nominally [−1, 1]).
    Axis(Axis, f64),
}

/// The joystick the events move.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Teleop {
    input: Input,
    quit: bool,
}

impl Teleop {
    /// Change of the forward or sideward component per key press.
    pub const STEP: f64 = 0.25;
    /// Change of the turn component per key press: 0.5 is the smaller library angle (the
    /// planner's turn zone [0.25, 0.75)), 1.0 the larger.
    pub const TURN_STEP: f64 = 0.5;

    /// Centred, not quit.
    pub fn new() -> Self {
        Teleop::default()
    }

    /// What `e` does to the joystick.
    pub fn apply(&mut self, e: InputEvent) {
        let i = &mut self.input;
        match e {
            InputEvent::KeyDown(k) => match k {
                Key::Forward => i.forward = nudge(i.forward, Self::STEP),
                Key::Backward => i.forward = nudge(i.forward, -Self::STEP),
                Key::Left => i.sideward = nudge(i.sideward, Self::STEP),
                Key::Right => i.sideward = nudge(i.sideward, -Self::STEP),
                Key::TurnLeft => i.turn = nudge(i.turn, Self::TURN_STEP),
                Key::TurnRight => i.turn = nudge(i.turn, -Self::TURN_STEP),
                Key::Stop => *i = Input::default(),
                Key::Quit => {
                    *i = Input::default();
                    self.quit = true;
                }
            },
            InputEvent::KeyUp(_) => {}
            InputEvent::Axis(a, v) => {
                let v = if v.is_finite() {
                    v.clamp(-1.0, 1.0)
                } else {
                    0.0
                };
                match a {
                    Axis::Forward => i.forward = v,
                    Axis::Sideward => i.sideward = v,
                    Axis::Turn => i.turn = v,
                }
            }
        }
    }

    /// The input vector in force, or `None` once [`Key::Quit`] came.
    pub fn input(&self) -> Option<Input> {
        (!self.quit).then_some(self.input)
    }
}

/// `v + d` inside [−1, 1], without the rounding drift of repeated sums (a multiple of `d`).
fn nudge(v: f64, d: f64) -> f64 {
    let n = (v / d.abs()).round() + d.signum();
    (n * d.abs()).clamp(-1.0, 1.0)
}

/// Events at given sim times (s), in order: a test's hand on the keys. Every event whose time
/// has come is applied before the tick reads the input.
#[derive(Clone, Debug, Default)]
pub struct ScriptedEvents {
    events: Vec<(f64, InputEvent)>,
    next: usize,
    teleop: Teleop,
}

impl ScriptedEvents {
    /// `events` as `(t_s, event)`, sorted by time here (stable: equal times keep their order).
    pub fn new(mut events: Vec<(f64, InputEvent)>) -> Self {
        events.sort_by(|a, b| a.0.total_cmp(&b.0));
        ScriptedEvents {
            events,
            next: 0,
            teleop: Teleop::new(),
        }
    }
}

impl InputSource for ScriptedEvents {
    fn input(&mut self, t: f64) -> Option<Input> {
        while let Some(&(at, e)) = self.events.get(self.next) {
            if at > t {
                break;
            }
            self.teleop.apply(e);
            self.next += 1;
        }
        self.teleop.input()
    }
}

/// Events from a reader thread (keyboard, gamepad), taken as they come.
#[derive(Debug)]
pub struct ChannelEvents {
    events: Receiver<InputEvent>,
    teleop: Teleop,
}

impl ChannelEvents {
    /// The events of `events`; a reader that hangs up ends the drive.
    pub fn new(events: Receiver<InputEvent>) -> Self {
        ChannelEvents {
            events,
            teleop: Teleop::new(),
        }
    }
}

impl InputSource for ChannelEvents {
    fn input(&mut self, _t: f64) -> Option<Input> {
        loop {
            match self.events.try_recv() {
                Ok(e) => self.teleop.apply(e),
                Err(std::sync::mpsc::TryRecvError::Empty) => break,
                Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                    self.teleop.apply(InputEvent::KeyDown(Key::Quit));
                    break;
                }
            }
        }
        self.teleop.input()
    }
}

//! A gamepad as [`InputEvent`]s (gilrs, feature `gamepad`): the left stick walks (up forward,
//! left to the left), the right stick's x turns, South (A / cross) stops, Start ends the drive;
//! the D-pad taps as the arrow keys do. [`event_of`] is the whole mapping; [`Gamepad`] reads the
//! pads on a thread of its own and sends the events on a channel.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::thread::JoinHandle;
use std::time::Duration;

use gilrs::{Axis as PadAxis, Button, EventType, Gilrs};

use super::teleop::{Axis, InputEvent, Key};

/// The teleop event of a gamepad event, if it means one. Stick axes are +1 up and right.
pub fn event_of(e: &EventType) -> Option<InputEvent> {
    let key = |b: &Button| match b {
        Button::DPadUp => Some(Key::Forward),
        Button::DPadDown => Some(Key::Backward),
        Button::DPadLeft => Some(Key::Left),
        Button::DPadRight => Some(Key::Right),
        Button::LeftTrigger => Some(Key::TurnLeft),
        Button::RightTrigger => Some(Key::TurnRight),
        Button::South => Some(Key::Stop),
        Button::Start => Some(Key::Quit),
        _ => None,
    };
    match e {
        EventType::ButtonPressed(b, _) => key(b).map(InputEvent::KeyDown),
        EventType::ButtonReleased(b, _) => key(b).map(InputEvent::KeyUp),
        EventType::AxisChanged(a, v, _) => {
            let v = f64::from(*v);
            match a {
                PadAxis::LeftStickY => Some(InputEvent::Axis(Axis::Forward, v)),
                PadAxis::LeftStickX => Some(InputEvent::Axis(Axis::Sideward, -v)),
                PadAxis::RightStickX => Some(InputEvent::Axis(Axis::Turn, -v)),
                _ => None,
            }
        }
        _ => None,
    }
}

/// Why no gamepad can be read.
#[derive(Debug, thiserror::Error)]
#[error("gamepad teleop: {0}")]
pub struct GamepadError(String);

/// The pads, read on a thread; stops reading when dropped.
pub struct Gamepad {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Gamepad {
    /// Opens the pads and starts reading them; the events come on the receiver.
    pub fn start() -> Result<(Gamepad, Receiver<InputEvent>), GamepadError> {
        // gilrs' context is not Send: made and read on the thread, its error sent back.
        let (tx, rx) = channel();
        let (ready_tx, ready_rx) = channel();
        let stop = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&stop);
        let thread = std::thread::spawn(move || match Gilrs::new() {
            Ok(g) => {
                let _ = ready_tx.send(Ok(()));
                read_pads(g, &tx, &flag);
            }
            Err(e) => {
                let _ = ready_tx.send(Err(e.to_string()));
            }
        });
        match ready_rx.recv() {
            Ok(Ok(())) => Ok((
                Gamepad {
                    stop,
                    thread: Some(thread),
                },
                rx,
            )),
            Ok(Err(e)) => Err(GamepadError(e)),
            Err(_) => Err(GamepadError("the reader thread ended".into())),
        }
    }
}

impl Drop for Gamepad {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Reads pad events until `stop` or a receiver gone; waits at most 50 ms per event to see `stop`.
fn read_pads(mut g: Gilrs, tx: &Sender<InputEvent>, stop: &AtomicBool) {
    while !stop.load(Ordering::Relaxed) {
        let Some(ev) = g.next_event_blocking(Some(Duration::from_millis(50))) else {
            continue;
        };
        if let Some(e) = event_of(&ev.event)
            && tx.send(e).is_err()
        {
            return;
        }
    }
}

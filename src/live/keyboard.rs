//! The terminal's keys as [`InputEvent`]s (crossterm): arrows or W/A/S/D walk, Q/E turn, space
//! stops, Esc, X or Ctrl-C end the drive. [`event_of`] is the whole mapping; [`Keyboard`] reads
//! the terminal in raw mode on a thread of its own and sends the events on a channel.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::thread::JoinHandle;
use std::time::Duration;

use crossterm::event::{self, Event, KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use super::teleop::{InputEvent, Key};

/// The keys, for the help line.
pub const HELP: &str = "arrows or W/S forward/backward, A/D or left/right sideways, Q/E turn left/right, space stop, Esc quit";

/// The teleop event of a terminal key event, if the key means one.
pub fn event_of(k: &KeyEvent) -> Option<InputEvent> {
    let ctrl_c = k.modifiers.contains(KeyModifiers::CONTROL)
        && matches!(k.code, KeyCode::Char('c') | KeyCode::Char('C'));
    let key = if ctrl_c {
        Key::Quit
    } else {
        match k.code {
            KeyCode::Up => Key::Forward,
            KeyCode::Down => Key::Backward,
            KeyCode::Left => Key::Left,
            KeyCode::Right => Key::Right,
            KeyCode::Esc => Key::Quit,
            KeyCode::Char(c) => match c.to_ascii_lowercase() {
                'w' => Key::Forward,
                's' => Key::Backward,
                'a' => Key::Left,
                'd' => Key::Right,
                'q' => Key::TurnLeft,
                'e' => Key::TurnRight,
                ' ' => Key::Stop,
                'x' => Key::Quit,
                _ => return None,
            },
            _ => return None,
        }
    };
    Some(match k.kind {
        KeyEventKind::Release => InputEvent::KeyUp(key),
        KeyEventKind::Press | KeyEventKind::Repeat => InputEvent::KeyDown(key),
    })
}

/// Why the keyboard cannot be read.
#[derive(Debug, thiserror::Error)]
#[error("keyboard teleop needs a terminal (raw mode): {0}")]
pub struct KeyboardError(#[from] std::io::Error);

/// The terminal in raw mode, read on a thread; restored when dropped.
pub struct Keyboard {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Keyboard {
    /// Puts the terminal in raw mode and starts reading it; the events come on the receiver.
    pub fn start() -> Result<(Keyboard, Receiver<InputEvent>), KeyboardError> {
        crossterm::terminal::enable_raw_mode()?;
        let (tx, rx) = channel();
        let stop = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&stop);
        let thread = std::thread::spawn(move || read_keys(&tx, &flag));
        Ok((
            Keyboard {
                stop,
                thread: Some(thread),
            },
            rx,
        ))
    }
}

impl Drop for Keyboard {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
        let _ = crossterm::terminal::disable_raw_mode();
    }
}

/// Reads keys until `stop`, a read error or a receiver gone; polls every 50 ms to see `stop`.
fn read_keys(tx: &Sender<InputEvent>, stop: &AtomicBool) {
    while !stop.load(Ordering::Relaxed) {
        match event::poll(Duration::from_millis(50)) {
            Ok(false) => continue,
            Ok(true) => {}
            Err(_) => return,
        }
        let Ok(Event::Key(k)) = event::read() else {
            continue;
        };
        if let Some(e) = event_of(&k)
            && tx.send(e).is_err()
        {
            return;
        }
    }
}

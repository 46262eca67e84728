//! Watch it walk and drive it: the live view and the teleop of `gaitmix sim --live` /
//! `--teleop` (feature `live`).
//!
//! | file | what |
//! |---|---|
//! | `server.rs` | [`LiveServer`]: a Foxglove WebSocket server publishing the log's messages ([`gaitmix_sim::log::Tee`]) |
//! | `teleop.rs` | input events and the pure mapping to the joystick input vector ([`Teleop`]), scripted and channel sources |
//! | `keyboard.rs` | the terminal's keys as events (crossterm) |
//! | `gamepad.rs` | a gamepad's sticks and buttons as events (gilrs, feature `gamepad`) |
//!
//! The closed loop takes both through [`gaitmix_sim::closed_loop::Live`]: the tee beside (or
//! instead of) the log file, the input source in place of the script's timeline, real time.

#[cfg(feature = "gamepad")]
pub mod gamepad;
pub mod keyboard;
pub mod server;
pub mod teleop;

pub use server::{DEFAULT_ADDR, LiveError, LiveServer};
pub use teleop::{Axis, ChannelEvents, InputEvent, Key, ScriptedEvents, Teleop};

use gaitmix_core::load::LoadedRobot;

/// A live server on `addr` for a run of `robot`: the log's channels and the robot's URDF.
pub fn serve(addr: &str, robot: &LoadedRobot) -> Result<LiveServer, LiveError> {
    LiveServer::start(addr, &gaitmix_sim::log::channel_schemas(), &robot.urdf_text)
}

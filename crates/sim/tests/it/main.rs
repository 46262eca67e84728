//! gaitmix-sim's integration tests, one binary: the simulated H6 standing and walking, the
//! demo walk, refused footprints in the closed loop, the MCAP log.

mod bad_log;
mod demo;
mod hardware;
mod log;
mod push;
mod rejections;
mod servo_limits;
mod sim;
mod tern;
mod zmp_tracking;

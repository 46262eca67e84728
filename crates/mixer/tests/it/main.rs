//! gaitmix-mixer's integration tests on H6, one binary: connection of mixed steps, property
//! tests of the generator and the walker, refused footprints, the sequence manager's timing,
//! scenario files. The allocation test is a binary of its own (`no_alloc.rs`): it counts the
//! allocations of the whole process.

mod any_angle;
mod bad_input;
mod both_feet;
mod capture;
mod connection;
mod edges;
mod mix_add;
mod pace;
mod props;
mod push_bound;
mod rejections;
mod scenario;
mod sequence_timing;
mod turn_reach;

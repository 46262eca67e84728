//! gaitmix-patterns' integration tests on H6, one binary: the built library against the paper's
//! conditions, adversarial libraries, the paper's checks and the sweeps, and what the builder
//! shares between evaluations against fresh ones.

mod commanded_walk;
mod evaluator;
mod library_fuzz;
mod pattern_library;
mod reshape;
mod tern;
mod verify_bounds;

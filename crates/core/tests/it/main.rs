//! gaitmix-core's integration tests, one binary (one link): the H6 model, the legs' IK, the
//! loader's errors, support polygons, the whole-body ZMP, the foot compliance.

mod bad_robot;
mod compliance;
mod h6_model;
mod ik_roundtrip;
mod load_errors;
mod mirror;
mod same_bits;
mod sole;
mod support;
mod urdf_export;
mod zmp;

//! The ROS crate's integration tests, one binary: each file one feature's
//! (the command line, the golden replay recomputed, the message mirror, hostile input, the cycle, the
//! parameters, the README's commands), compiled and linked once.

/// The model's hostile-input generators, shared with its own tests.
#[path = "../../../tests/model/common/hostile.rs"]
mod hostile;

mod cli;
mod golden_recompute;
mod msgs_mirror;
mod no_panic;
mod node_cycle;
mod node_params;
mod readme;

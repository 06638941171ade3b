//! formation_drag_ros: the ROS 2 floor of formation_drag, on the model
//! crate [`formation_drag`]. The node ([`node`]) subscribes to the poses and
//! heights of a formation and publishes, every cycle, each wing's drag ratio
//! and where to fly; [`bag`] reads and writes rosbag2 bags so that a replay
//! ([`node::replay`]) drives the node's own cycle on bag time; [`cli`] is the
//! `formation-drag` command, and `plot` draws its sweeps.
#![deny(missing_docs)]

pub mod bag;
pub(crate) mod bounded;
pub mod cli;
pub(crate) mod names;
pub mod node;
pub(crate) mod numbers;
pub(crate) mod plot;

/// The allocator of every binary: mimalloc keeps the memory it was given,
/// where glibc's returned the model's large matrices (a frame's are
/// several `n × n` of f64) to the kernel and took them back page by page,
/// each cycle.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

//! formation_drag_ros: the ROS 2 floor of formation_drag, on the model
//! crate [`formation_drag`]. The node ([`node`]) subscribes to the poses and
//! heights of a formation and publishes, every cycle, each wing's drag ratio
//! and where to fly; [`bag`] reads and writes rosbag2 bags so that a replay
//! ([`node::replay`]) drives the node's own cycle on bag time; [`cli`] is the
//! `formation-drag` command, and [`plot`] draws its sweeps.
pub mod bag;
pub mod bounded;
pub mod cli;
pub mod names;
pub mod node;
pub mod numbers;
pub mod plot;

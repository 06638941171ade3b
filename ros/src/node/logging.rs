//! One log filter for every binary (the node, `sim`, `echo`, `replay` and
//! the model commands), so that a healthy run prints no WARN or ERROR line:
//! our own messages at the level the binary chooses, and the DDS stack's
//! known noise off. `RUST_LOG` overrides it all.
//!
//! The noise, and why it is not ours to fix:
//! - `rustdds::discovery::discovery_db`: ros2-client's spinner reads
//!   `/clock` as `builtin_interfaces/msg/Time` while the node reads it as
//!   `rosgraph_msgs/msg/Clock` (the same bytes), and every discovery update
//!   logs the two type names as an error;
//! - `rustdds::network::udp_sender` warns of every sample larger than a
//!   datagram it fragments (the advice of five wings is 2–9 kB);
//! - `ros2_client::distributions` errs when `ROS_DISTRO` is not the distro
//!   it was built for (jazzy); the wire protocol is the same from Iron to
//!   Kilted (`tests/interop` runs against both);
//! - `ros2_client::node` errs at shutdown that its spinner already stopped.
//!
//! Every other RustDDS message at ERROR, and ros2-client's at WARN, still
//! shows.

/// The DDS stack's filter directives.
pub const DEPENDENCIES: &str = "rustdds=error,rustdds::discovery::discovery_db=off,rustdds::network::udp_sender=off,\
ros2_client=warn,ros2_client::distributions=off,ros2_client::node=off";

/// Logs to stderr at `ours` (`info`, `warn`, …) for this project, the
/// DDS stack filtered as [`DEPENDENCIES`] says, unless `RUST_LOG` is set.
pub fn init(ours: &str) {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(format!("{ours},{DEPENDENCIES}")));
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .init();
}

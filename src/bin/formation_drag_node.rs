//! `formation_drag_node`: the ROS 2 node. Takes the standard ROS command
//! line: `formation_drag_node --ros-args --params-file F -p name:=value
//! -r __ns:=/x -r __node:=name -r from:=to`, and `ROS_DOMAIN_ID`.

use formation_drag::node::args::RosArgs;
use formation_drag::node::cycle::NODE_NAME;
use formation_drag::node::ros::{Launch, run};

/// Our own info, and RustDDS's errors but for its discovery database's:
/// ros2-client's spinner reads `/clock` as `builtin_interfaces/msg/Time`
/// while the node reads it as `rosgraph_msgs/msg/Clock` (the same bytes),
/// and every discovery update then logs the two type names as an error.
/// ros2-client also logs an error when `ROS_DISTRO` is not the distro it
/// was built for (jazzy); the wire protocol is the same from Iron to
/// Kilted (`tests/interop` runs against both), so that check is off too.
/// Override with `RUST_LOG`.
const DEFAULT_LOG: &str =
    "info,rustdds=error,rustdds::discovery::discovery_db=off,ros2_client=warn,ros2_client::distributions=off";

fn main() -> std::process::ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(DEFAULT_LOG)),
        )
        .with_writer(std::io::stderr)
        .init();
    let started = RosArgs::parse(std::env::args().skip(1), NODE_NAME)
        .map_err(Into::into)
        .and_then(|args| {
            if let Some(extra) = args.rest.first() {
                eprintln!("formation_drag_node: ignoring argument `{extra}` (ROS arguments go after --ros-args)");
            }
            Launch::from_args(args)
        })
        .and_then(run);
    match started {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("formation_drag_node: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

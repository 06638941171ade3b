//! `formation_drag_node`: the ROS 2 node. Takes the standard ROS command
//! line: `formation_drag_node --ros-args --params-file F -p name:=value
//! -r __ns:=/x -r __node:=name -r from:=to`, and `ROS_DOMAIN_ID`.

use formation_drag_ros::node::args::RosArgs;
use formation_drag_ros::node::cycle::NODE_NAME;
use formation_drag_ros::node::ros::{Launch, run};

fn main() -> std::process::ExitCode {
    // Our own info; the DDS stack's noise off (`RUST_LOG` overrides).
    let rosout = formation_drag_ros::node::logging::init("info");
    let started = RosArgs::parse(std::env::args().skip(1), NODE_NAME)
        .map_err(Into::into)
        .and_then(|args| {
            if let Some(extra) = args.rest.first() {
                eprintln!("formation_drag_node: ignoring argument `{extra}` (ROS arguments go after --ros-args)");
            }
            Launch::from_args(args)
        })
        .and_then(|launch| run(launch, &rosout));
    match started {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("formation_drag_node: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

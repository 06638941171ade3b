//! `formation_drag_node`: the ROS 2 node. Takes the standard ROS command
//! line: `formation_drag_node --ros-args --params-file F -p name:=value
//! -r __ns:=/x -r __node:=name -r from:=to --log-level [logger:=]level`,
//! and `ROS_DOMAIN_ID`; `--help` prints the usage. Any other argument
//! before `--ros-args` is refused.

use formation_drag_ros::node::args::{NODE_USAGE, Naming, NodeCommand, RosArgs};
use formation_drag_ros::node::cycle::NODE_NAME;
use formation_drag_ros::node::ros::{Launch, run};

fn main() -> std::process::ExitCode {
    let started = RosArgs::parse(std::env::args().skip(1), NODE_NAME)
        .map_err(Into::into)
        .and_then(|args| match NodeCommand::from_rest(&args.rest)? {
            NodeCommand::Help => {
                print!("{NODE_USAGE}");
                Ok(())
            }
            NodeCommand::Run => {
                // Our own info, or what `--log-level` says; the DDS stack's
                // noise off (`RUST_LOG` overrides).
                let logger = Naming::new(&args, NODE_NAME).logger();
                let rosout = formation_drag_ros::node::logging::init("info", &args.log_levels, &logger);
                Launch::from_args(args).and_then(|launch| run(launch, &rosout))
            }
        });
    match started {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("formation_drag_node: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

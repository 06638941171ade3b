#!/usr/bin/env bash
# Runs formation_drag_node from the build tree (building it first), with
# the shipped parameters unless others are given; any further arguments go
# to the node as ROS arguments:
#
#   bash launch_scripts/run_node.sh                                  # config/formation_drag.yaml
#   bash launch_scripts/run_node.sh -p use_sim_time:=true -r __ns:=/sq
#   FORMATION_DRAG_PARAMS=my.yaml bash launch_scripts/run_node.sh
#
# It joins this host's network (domain $ROS_DOMAIN_ID); wrap it in
# launch_scripts/netns.sh for a private loopback-only one.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cargo build --release --bin formation_drag_node --manifest-path "$root/Cargo.toml"
exec "$root/target/release/formation_drag_node" --ros-args \
    --params-file "${FORMATION_DRAG_PARAMS:-$root/config/formation_drag.yaml}" "$@"

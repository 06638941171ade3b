#!/usr/bin/env bash
# Runs every test of formation_drag: the Rust unit and integration tests
# (release build: the validation cases solve 120-panel lattices), then the
# interop tests, which drive the release binaries against real rclpy peers
# (tests/interop/run.sh sets up their Python venv on first use), first ROS 2
# Jazzy (Fast DDS 2.14), then Kilted (Fast DDS 3.2).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --bins
cargo test --release --all-targets
bash tests/interop/run.sh
FORMATION_DRAG_ROS_DISTRO=kilted bash tests/interop/run.sh

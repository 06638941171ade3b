#!/usr/bin/env bash
# Runs every test of formation_drag: the Rust unit and integration tests
# (release build: the validation cases solve 120-panel lattices), then the
# interop tests, which drive the release binaries against real rclpy peers
# (tests/interop/run.sh sets up their Python venv on first use).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --bins
cargo test --release --all-targets
bash tests/interop/run.sh

#!/usr/bin/env bash
# Runs every test of formation_drag: the Rust unit and integration tests
# (release build: the validation cases solve 120-panel lattices).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release --all-targets

#!/usr/bin/env bash
# Runs every test of formation_drag: the formatting, the Rust unit,
# integration and doc tests (release build: the validation cases solve
# 120-panel lattices), clippy and rustdoc with warnings denied, the
# model's again on its generic kernels, a check of the aarch64 build, then the
# interop tests, which drive the release binaries against real rclpy peers
# (tests/interop/run.sh sets up their Python venv on first use), first ROS 2
# Jazzy (Fast DDS 2.14), then Kilted (Fast DDS 3.2).
#
# Everything is built once, as shipped: the default build has secure DDS
# (the `security` feature), and a secured binary runs unsecured unless
# ROS_SECURITY_ENABLE=true, so the whole interop suite runs on the binaries
# that the demo runs and the secure DDS tests (tests/interop/test_secure_*.py)
# use. The plain build (`--no-default-features`) is compiled and its security
# unit tests run too: only rustdds, ros2-client and the ROS crate's library
# build again for it.
set -euo pipefail
cd "$(dirname "$0")/.."
# The habits first, as they fail in seconds: the tree is formatted.
cargo fmt --all --check
cargo build --release --bins
cargo test --release --all-targets
# The doctests of the crates' entry points (the workspace's, so that the
# dependencies are the ones just built), then clippy and rustdoc with their
# warnings denied, on the same release profile so that rustdoc reuses the
# dependencies clippy checked.
cargo test --release --doc --workspace
cargo clippy --release --workspace --all-targets -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --release --no-deps --workspace --lib
cargo test --release -p formation_drag_ros --no-default-features --lib node::security
# The portable path: the model's tests on its generic kernels (no AVX2 or
# AVX-512 versions), what an aarch64 flight computer runs; and the model
# compiles for aarch64 (.ci/run installs the target; the whole workspace
# checks too, in 2–3 min more: add --workspace).
cargo test --release -p formation_drag --features generic-kernels --lib --tests
if rustup target list --installed 2>/dev/null | grep -qx aarch64-unknown-linux-gnu; then
    CC_aarch64_unknown_linux_gnu=aarch64-linux-gnu-gcc cargo check --release -p formation_drag --target aarch64-unknown-linux-gnu
else
    echo "test.sh: the aarch64-unknown-linux-gnu target is not installed: its cargo check is skipped" >&2
fi
bash tests/interop/run.sh
FORMATION_DRAG_ROS_DISTRO=kilted bash tests/interop/run.sh

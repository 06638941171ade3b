#!/usr/bin/env bash
# The quick start: builds formation_drag, then runs formation_drag_node on
# config/formation_drag.yaml, fed over real DDS by the built-in simulated
# V formation (`formation-drag sim`), and prints the advice live as it
# arrives on /drag_advice (`formation-drag echo`), trimmed in roll and with
# a drag polar, so that it predicts fuel. All three run in a
# private loopback-only network namespace, so no DDS traffic leaves the
# machine. Ctrl-C stops them. The build is the default one, which has secure
# DDS: docs/security.md runs the same three binaries secured, each with its
# enclave.
#
#   bash launch_scripts/demo.sh [SECONDS]     # default: until Ctrl-C
#   DEMO_YAML=1 bash launch_scripts/demo.sh   # the advice as YAML, like `ros2 topic echo`
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
cargo build --release --bins
duration=${1:-}

if [ "${FORMATION_DRAG_IN_NETNS:-}" != 1 ]; then
    export FORMATION_DRAG_IN_NETNS=1
    if "$root/launch_scripts/netns.sh" true 2>/dev/null; then
        exec "$root/launch_scripts/netns.sh" bash "$0" "$@"
    fi
    echo "demo: no private network namespace here (needs root or user namespaces);" \
        "running on this host's network, domain ${ROS_DOMAIN_ID:-0}" >&2
fi

bin=$root/target/release
pids=()
cleanup() { kill -INT "${pids[@]}" 2>/dev/null || true; wait 2>/dev/null || true; }
trap cleanup EXIT
# Trimmed in lift and roll, with a drag polar (C_D0 0.02, k 0.01): the
# trailers' predicted fuel saving is then their total drag's, ailerons paid.
"$bin/formation_drag_node" --ros-args --params-file "$root/config/formation_drag.yaml" \
    -p model.trim:=lift_and_roll -p wing.cd0:=0.02 -p wing.k_viscous:=0.01 &
pids+=($!)
"$bin/formation-drag" sim ${duration:+--duration "$duration"} &
pids+=($!)
args=()
[ "${DEMO_YAML:-0}" = 1 ] && args+=(--yaml)
if [ -n "$duration" ]; then
    timeout "$duration" "$bin/formation-drag" echo "${args[@]}" || true
else
    "$bin/formation-drag" echo "${args[@]}"
fi

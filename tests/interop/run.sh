#!/usr/bin/env bash
# Runs the interop tests: each tests/interop/test_*.py (or those named on the
# command line, by file or by a substring of the name) in its own
# loopback-only network namespace (launch_scripts/netns.sh), one after the
# other, with the ROS env of setup_ros_env.sh (set up first if needed; that
# is idempotent and quick once done).
#
#   bash tests/interop/run.sh                 # all
#   bash tests/interop/run.sh roundtrip sim   # the matching ones
#   FORMATION_DRAG_ROS_DISTRO=kilted bash tests/interop/run.sh   # vs. Kilted
#
# A test passes with exit 0, is skipped with exit 77, fails otherwise or
# after INTEROP_TIMEOUT seconds (default 180; a test's own
# `# interop-timeout: SECONDS` line may give it more). Each test's output is in
# target/interop-logs/NAME.log (target/interop-logs-kilted/ for Kilted) and is
# printed when it fails (or always with INTEROP_VERBOSE=1). A failed test is
# run once more (INTEROP_RETRIES=0: never); one that passes only then is
# listed as flaky. Ends with "interop: N passed, N failed[, N skipped]";
# exits 1 if any failed.
set -uo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
distro=${FORMATION_DRAG_ROS_DISTRO:-jazzy}
case $distro in
    jazzy) suffix= ;;
    kilted) suffix=-kilted ;;
    *) echo "interop: FORMATION_DRAG_ROS_DISTRO=$distro: jazzy or kilted"; exit 1 ;;
esac
export FORMATION_DRAG_ROS_DISTRO=$distro
venv=${FORMATION_DRAG_ROS_VENV:-$root/target/ros-venv$suffix}
logs=$root/target/interop-logs$suffix
timeout_s=${INTEROP_TIMEOUT:-180}

bash "$here/setup_ros_env.sh" || { echo "interop: setup_ros_env.sh failed"; exit 1; }
# shellcheck disable=SC1091
. "$venv/env.sh"
mkdir -p "$logs"

tests=()
for t in "$here"/test_*.py; do
    name=$(basename "$t" .py)
    if [ "$#" -eq 0 ]; then
        tests+=("$t")
    else
        for want in "$@"; do
            case "$name" in *"$(basename "$want" .py)"*) tests+=("$t"); break ;; esac
        done
    fi
done
[ "${#tests[@]}" -gt 0 ] || { echo "interop: no test matches $*"; exit 1; }

passed=0 failed=0 skipped=0 failures=() flaky=()
retries=${INTEROP_RETRIES:-1}
for t in "${tests[@]}"; do
    name=$(basename "$t" .py)
    log=$logs/$name.log
    start=$(date +%s%N)
    # A test that builds (test_colcon.py) may ask for more with a line
    # `# interop-timeout: SECONDS`; INTEROP_TIMEOUT, when larger, wins.
    own=$(sed -n 's/^# interop-timeout: \([0-9]*\)$/\1/p' "$t" | head -1)
    limit=$timeout_s
    [ -n "$own" ] && [ "$own" -gt "$limit" ] && limit=$own
    # A failed test runs again, up to INTEROP_RETRIES times (default 1): DDS
    # discovery between several participants in one namespace now and then
    # misses a match (seen on Kilted with two nodes, about 1 run in 4 of
    # test_node_diagnostics.py). A pass on a second try is no silent pass:
    # it is listed as flaky, with the first try's log.
    try=0
    while :; do
        timeout --kill-after=10 "$limit" \
            "$root/launch_scripts/netns.sh" python "$t" >"$log" 2>&1 </dev/null
        rc=$?
        { [ "$rc" -eq 0 ] || [ "$rc" -eq 77 ] || [ "$try" -ge "$retries" ]; } && break
        try=$((try + 1))
        cp "$log" "$log.try$try"
        echo "interop: RETRY $name (exit $rc): its log is $log.try$try"
        sed 's/^/    | /' "$log.try$try" | tail -5
    done
    [ "$try" -gt 0 ] && [ "$rc" -eq 0 ] && flaky+=("$name")
    ds=$((($(date +%s%N) - start) / 100000000))
    secs=$((ds / 10)).$((ds % 10))
    case $rc in
        0) passed=$((passed + 1)); status=PASS ;;
        77) skipped=$((skipped + 1)); status=SKIP ;;
        124|137) failed=$((failed + 1)); status="FAIL (timed out after $limit s)"; failures+=("$name") ;;
        *) failed=$((failed + 1)); status="FAIL (exit $rc)"; failures+=("$name") ;;
    esac
    echo "interop: $status $name (${secs} s)"
    if [ "$status" != PASS ] && [ "$status" != SKIP ] || [ "${INTEROP_VERBOSE:-0}" = 1 ]; then
        sed 's/^/    | /' "$log"
    elif [ "$status" = SKIP ]; then
        grep -m1 '^SKIP' "$log" | sed 's/^/    | /'
    fi
done

[ "${#flaky[@]}" -eq 0 ] || echo "interop: passed only on a second try (flaky): ${flaky[*]}"
[ "${#failures[@]}" -eq 0 ] || echo "interop: failed: ${failures[*]}"
summary="$passed passed, $failed failed"
[ "$skipped" -eq 0 ] || summary="$summary, $skipped skipped"
echo "interop: $summary"
[ "$failed" -eq 0 ]

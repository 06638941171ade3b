#!/bin/sh
# Run a command inside a private network namespace that has only a loopback
# interface, so DDS traffic (multicast discovery included) never leaves the
# machine and commands in different namespaces never see each other.
#
#   launch_scripts/netns.sh CMD [ARG...]
#
# The arguments reach CMD untouched (no re-splitting, no globbing); the exit
# status is CMD's. Inside, `lo` is up with the MULTICAST flag and a route for
# 224.0.0.0/4 (source 127.0.0.1), so SPDP multicast discovery (Fast DDS,
# RustDDS) works over loopback (IP_MULTICAST_LOOP is on by default). Without
# that route, joining a group on INADDR_ANY, as RustDDS does, fails with
# ENODEV in a fresh namespace (Fast DDS alone copes: it falls back to
# unicast to localhost).
#
# As root this uses `unshare --net`; otherwise `unshare --map-root-user
# --net` (needs unprivileged user namespaces).
#
# The namespace isolates the network only: /dev/shm is still shared, so Fast
# DDS's shared-memory transport could cross namespaces. The interop env file
# sets FASTDDS_BUILTIN_TRANSPORTS=UDPv4 to rule that out.
set -eu
if [ "$#" -eq 0 ]; then
    echo "usage: $0 CMD [ARG...]" >&2
    exit 2
fi
if [ "$(id -u)" -eq 0 ]; then
    userns=
else
    userns=--map-root-user
fi
# The inner script gets CMD and its arguments as its positional parameters
# ("$@" after `sh -c SCRIPT NAME`), so quoting survives exactly.
# shellcheck disable=SC2016
exec unshare $userns --net -- sh -c '
    set -e
    ip link set lo up
    ip link set lo multicast on
    ip route add 224.0.0.0/4 dev lo src 127.0.0.1
    exec "$@"
' netns "$@"

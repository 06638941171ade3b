#!/usr/bin/env bash
# Sets up real ROS 2 Jazzy (default) or Kilted peers for the interop tests,
# from PyPI wheels (no ROS install, no colcon, no ros2cli):
#
#   1. apt: cmake, a C/C++ compiler, make, iproute2, util-linux, Python
#      headers, each only if missing;
#   2. a venv with rclpy + the Fast DDS rmw + the message packages + the
#      ament/rosidl build wheels + rosbags (pins: requirements.txt and
#      constraints.txt beside this script; for Kilted requirements-kilted.txt
#      and constraints-kilted.txt);
#   3. rewrites the wheel builder's /opt/python/cp311-cp311 paths in the
#      exported CMake configs and ament index to this machine's;
#   4. builds msg/ (formation_drag_msgs) and tests/interop/tf2_msgs
#      (TFMessage, not on PyPI) with plain cmake into an install prefix;
#   5. writes $VENV/env.sh, which a test sources.
#
# Idempotent: a second run with nothing changed only checks stamps (~1 s).
# Environment:
#   FORMATION_DRAG_ROS_DISTRO jazzy (default; Fast DDS 2.14) or kilted
#                             (Fast DDS 3.2); each has its own venv and msgs
#   FORMATION_DRAG_ROS_VENV   venv directory   (default: target/ros-venv,
#                             for kilted target/ros-venv-kilted)
#   FORMATION_DRAG_ROS_MSGS   msg build root   (default: target/ros-msgs, for
#                             kilted target/ros-msgs-kilted; build/ and
#                             install/ under it)
#   FORMATION_DRAG_PYTHON     interpreter for the venv (default: python3;
#                             must be CPython 3.11, the wheels are cp311)
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
distro=${FORMATION_DRAG_ROS_DISTRO:-jazzy}
case $distro in
    # Jazzy keeps the unsuffixed names (the original layout).
    jazzy) suffix= Distro=Jazzy ;;
    kilted) suffix=-kilted Distro=Kilted ;;
    *) printf 'setup_ros_env: error: FORMATION_DRAG_ROS_DISTRO=%s: jazzy or kilted\n' "$distro" >&2; exit 1 ;;
esac
requirements=$here/requirements$suffix.txt
constraints=$here/constraints$suffix.txt
venv=${FORMATION_DRAG_ROS_VENV:-$root/target/ros-venv$suffix}
msgs=${FORMATION_DRAG_ROS_MSGS:-$root/target/ros-msgs$suffix}
python=${FORMATION_DRAG_PYTHON:-python3}
jobs=$(nproc 2>/dev/null || echo 2)
t0=$(date +%s)

log() { printf 'setup_ros_env: %s\n' "$*" >&2; }
die() { log "error: $*"; exit 1; }

# --- 1. system packages ------------------------------------------------------
need=()
command -v cmake >/dev/null || need+=(cmake)
command -v make >/dev/null || need+=(make)
command -v cc >/dev/null || need+=(gcc)
command -v c++ >/dev/null || need+=(g++)
command -v ip >/dev/null || need+=(iproute2)
command -v unshare >/dev/null || need+=(util-linux)
command -v "$python" >/dev/null || die "no $python (set FORMATION_DRAG_PYTHON)"
pyinc=$("$python" -c 'import sysconfig; print(sysconfig.get_config_var("INCLUDEPY"))')
[ -f "$pyinc/Python.h" ] || need+=(python3-dev)
if [ "${#need[@]}" -gt 0 ]; then
    log "apt-get install ${need[*]}"
    command -v apt-get >/dev/null || die "missing ${need[*]} and no apt-get"
    sudo=
    [ "$(id -u)" -eq 0 ] || sudo=sudo
    export DEBIAN_FRONTEND=noninteractive
    $sudo apt-get update -qq
    $sudo apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
[ -f "$pyinc/Python.h" ] || die "no Python.h in $pyinc for $python"
pyver=$("$python" -c 'import sys; print("%d.%d" % sys.version_info[:2])')
[ "$pyver" = 3.11 ] || die "$python is Python $pyver; the ROS $Distro wheels are cp311 only"

# --- 2. venv -------------------------------------------------------------------
# Both distros' wheels are named ros-rclpy etc.: one venv must never get both.
# An env.sh of the other distro still exported in this shell would point
# FORMATION_DRAG_ROS_VENV at its venv; refuse rather than reinstall over it.
if [ -f "$venv/env.sh" ]; then
    had=$(sed -n 's/^export ROS_DISTRO=//p' "$venv/env.sh")
    [ -z "$had" ] || [ "$had" = "$distro" ] ||
        die "$venv is a $had venv, not $distro (unset FORMATION_DRAG_ROS_VENV/FORMATION_DRAG_ROS_MSGS or use a fresh shell)"
fi
pip_stamp=$( (cat "$requirements" "$constraints"; "$python" -VV; echo "$venv") | sha256sum | cut -c1-16)
if [ ! -x "$venv/bin/python" ]; then
    log "creating venv $venv"
    "$python" -m venv "$venv"
fi
if [ "$(cat "$venv/.pip-stamp" 2>/dev/null)" != "$pip_stamp" ]; then
    log "pip install (${requirements##*/}, ${constraints##*/})"
    # The wheels' .pth re-execs python with LD_LIBRARY_PATH set; skip that
    # while pip runs.
    _ROS_WHEELS_BOOTSTRAP_COMPLETE=1 "$venv/bin/python" -m pip install -q \
        --disable-pip-version-check \
        -r "$requirements" -c "$constraints"
    rm -f "$venv/.paths-stamp"
    echo "$pip_stamp" >"$venv/.pip-stamp"
fi
site=$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')

# --- 3. path rewrites ----------------------------------------------------------
# The wheels were built under /opt/python/cp311-cp311 (manylinux). Their
# exported CMake targets (e.g. export_*__rosidl_generator_pyExport.cmake's
# INTERFACE_INCLUDE_DIRECTORIES) name that interpreter's include dir and its
# numpy, and the ament index's parent_prefix_path entries name the prefix.
# Rewrite, most specific first: include/python3.11 -> this Python's headers,
# lib/python3.11/site-packages -> the venv's site-packages (numpy lives there
# at the same relative path), the bare prefix -> the venv.
if [ "$(cat "$venv/.paths-stamp" 2>/dev/null)" != "$pip_stamp" ]; then
    files=$(grep -rlIE '/opt/python/cp3[0-9]+-cp3[0-9]+' \
        "$venv/share" "$venv/lib/cmake" 2>/dev/null || true)
    if [ -n "$files" ]; then
        log "rewriting /opt/python paths in $(echo "$files" | wc -l) files"
        echo "$files" | tr '\n' '\0' | xargs -0 sed -i -E \
            -e "s#/opt/python/cp3[0-9]+-cp3[0-9]+/include/python3\\.[0-9]+#$pyinc#g" \
            -e "s#/opt/python/cp3[0-9]+-cp3[0-9]+/lib/python3\\.[0-9]+/site-packages#$site#g" \
            -e "s#/opt/python/cp3[0-9]+-cp3[0-9]+#$venv#g"
    fi
    npinc=$(_ROS_WHEELS_BOOTSTRAP_COMPLETE=1 "$venv/bin/python" -c 'import numpy; print(numpy.get_include())')
    [ -d "$npinc" ] || die "numpy include dir $npinc missing"
    echo "$pip_stamp" >"$venv/.paths-stamp"
fi

# --- 5 (first, the build uses it). env file -------------------------------------
install=$msgs/install
libdirs=$install/lib:$venv/lib
for d in "$site"/ros_*.libs; do
    [ -d "$d" ] && libdirs=$libdirs:$d
done
cat >"$venv/env.sh" <<EOF
# Generated by tests/interop/setup_ros_env.sh: source it to run rclpy (ROS 2
# $Distro from PyPI wheels) with formation_drag_msgs. Sourcing twice is harmless.
export FORMATION_DRAG_ROS_VENV='$venv'
export FORMATION_DRAG_ROS_MSGS_PREFIX='$install'
export VIRTUAL_ENV='$venv'
case ":\$PATH:" in *":$venv/bin:"*) ;; *) export PATH='$venv/bin':"\$PATH" ;; esac
case ":\${PYTHONPATH:-}:" in *":$install/lib/python$pyver/site-packages:"*) ;;
  *) export PYTHONPATH='$install/lib/python$pyver/site-packages'"\${PYTHONPATH:+:\$PYTHONPATH}" ;; esac
case ":\${LD_LIBRARY_PATH:-}:" in *":$install/lib:"*) ;;
  *) export LD_LIBRARY_PATH='$libdirs'"\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}" ;; esac
# The ament index: our package first, then the wheels'.
export AMENT_PREFIX_PATH='$install:$venv'
export CMAKE_PREFIX_PATH='$install:$venv'
export ROS_DISTRO=$distro
export ROS_VERSION=2
export ROS_PYTHON_VERSION=3
export RMW_IMPLEMENTATION=rmw_fastrtps_cpp
# Fast DDS's shared-memory transport works across network namespaces
# (/dev/shm is shared): UDP only, so a test in its own netns sees only itself.
export FASTDDS_BUILTIN_TRANSPORTS="\${FASTDDS_BUILTIN_TRANSPORTS:-UDPv4}"
# LD_LIBRARY_PATH is complete: tell the wheels' .pth not to re-exec python.
export _ROS_WHEELS_BOOTSTRAP_COMPLETE=1
export RCUTILS_COLORIZED_OUTPUT=0
export PYTHONUNBUFFERED=1
EOF

# --- 4. build msg/ and tests/interop/tf2_msgs --------------------------------
# Both into one prefix: formation_drag_msgs (msg/), and tf2_msgs/msg/TFMessage
# (not on PyPI; tests/interop/tf2_msgs/README.md), which the /tf tests
# publish. The prefix is rebuilt whole when either changes.
msg_stamp=$( (for d in "$root/msg" "$here/tf2_msgs"; do (cd "$d" && find . -type f | LC_ALL=C sort | xargs cat); done
    echo "$pip_stamp $install") | sha256sum | cut -c1-16)
if [ "$(cat "$install/.msg-stamp" 2>/dev/null)" != "$msg_stamp" ]; then
    rm -rf "$msgs/build" "$install"
    for src in "$root/msg" "$here/tf2_msgs"; do
        name=$(sed -n 's#.*<name>\(.*\)</name>.*#\1#p' "$src/package.xml")
        log "building $name into $install"
        mkdir -p "$msgs/build/$name"
        (
            # shellcheck disable=SC1091
            . "$venv/env.sh"
            export AMENT_PREFIX_PATH=$venv CMAKE_PREFIX_PATH=$venv
            cd "$msgs/build/$name"
            cmake "$src" \
                -DCMAKE_INSTALL_PREFIX="$install" \
                -DCMAKE_BUILD_TYPE=Release \
                -DBUILD_TESTING=OFF \
                -DPython3_EXECUTABLE="$venv/bin/python" \
                -DPYTHON_EXECUTABLE="$venv/bin/python" >configure.log 2>&1 ||
                { tail -40 configure.log >&2; exit 1; }
            cmake --build . -j "$jobs" >build.log 2>&1 || { tail -40 build.log >&2; exit 1; }
            cmake --install . >install.log 2>&1 || { tail -40 install.log >&2; exit 1; }
        ) || die "$name build failed (logs in $msgs/build/$name)"
    done
    echo "$msg_stamp" >"$install/.msg-stamp"
fi

# --- smoke check -----------------------------------------------------------------
(
    # shellcheck disable=SC1091
    . "$venv/env.sh"
    python - <<'EOF'
import rclpy
from formation_drag_msgs.msg import FormationAdvice, WingAdvice
from tf2_msgs.msg import TFMessage
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import Range
from rosgraph_msgs.msg import Clock
from rclpy.type_support import check_for_type_support
for t in (FormationAdvice, WingAdvice, TFMessage, PoseStamped, Range, Clock):
    check_for_type_support(t)
import rosbags  # noqa: F401
EOF
) || die "smoke check failed: rclpy, formation_drag_msgs or tf2_msgs do not import"
log "ready in $(($(date +%s) - t0)) s: . $venv/env.sh"

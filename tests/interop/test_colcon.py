#!/usr/bin/env python3
# interop-timeout: 600
"""docs/ros_package.md's "As a ROS package", for real: a fresh colcon workspace
whose src/ links this whole repository; colcon (from PyPI, in the ROS venv)
builds formation_drag_msgs (ament_cmake) against the PyPI ROS wheels and
formation_drag_ros (ament_cargo: colcon-ros-cargo and cargo-ament-build);
then, with install/setup.bash sourced (and not the messages
tests/interop/setup_ros_env.sh built), an rclpy process:

- finds the installed package through ament_index_python, its executable
  as `ros2 run formation_drag_ros formation_drag_node` finds it
  (<prefix>/lib/<package>/<executable>), and the CLI beside it;
- finds share/formation_drag_ros/{package.xml,config,launch} and the
  package in the ament index;
- starts the installed node on the installed config, and decodes its
  drag_advice with the installed formation_drag_msgs;
- loads the installed launch file (against the stand-ins of
  test_launch_file.py: no launch wheels on PyPI), with and without
  launch_ros: its defaults are the share directory's, and the launch_ros
  Node it makes starts the installed node, whose advice arrives.

The Rust build is not redone: colcon-ros-cargo gives cargo
`--target-dir build/formation_drag_ros`, whose release/ is made a link to
this repository's target/release, so `--cargo-args --profile release` finds the
release build the other tests run (cargo checks it is fresh). The test
prints how long colcon took, for each package."""

import os
import subprocess
import sys
import tempfile
import time

from interop_common import ROOT, check, run

PACKAGE = 'formation_drag_ros'

SUBSCRIBER = r'''
import os, sys, types
root, install = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(root, 'tests', 'interop'))
import rclpy
import formation_drag_msgs.msg
from ament_index_python.packages import get_package_prefix, get_package_share_directory, get_packages_with_prefixes
from interop_common import check, wait_until
from node_common import Advice, Feeder, Node, flight_to_world
import test_launch_file

def under_install(path):
    return os.path.realpath(path).startswith(os.path.realpath(install) + os.sep)

where = os.path.dirname(formation_drag_msgs.msg.__file__)
check(under_install(where), f'formation_drag_msgs from {where}, not the colcon install')
check(under_install(get_packages_with_prefixes().get('formation_drag_ros', '/')),
      f'formation_drag_ros not in the ament index: {get_packages_with_prefixes()}')
# As ros2run's get_executable_path: <prefix>/lib/<package>/<executable>.
lib = os.path.join(get_package_prefix('formation_drag_ros'), 'lib', 'formation_drag_ros')
exe = os.path.join(lib, 'formation_drag_node')
check(os.access(exe, os.X_OK) and under_install(exe), f'ros2 run finds no {exe}')
check(os.access(os.path.join(lib, 'formation-drag'), os.X_OK), f'no formation-drag in {lib}: {os.listdir(lib)}')
share = get_package_share_directory('formation_drag_ros')
config = os.path.join(share, 'config', 'formation_drag.yaml')
launch_file = os.path.join(share, 'launch', 'formation_drag.launch.py')
for f in (config, launch_file, os.path.join(share, 'package.xml'), os.path.join(share, 'config', 'scenes')):
    check(os.path.exists(f) and under_install(f), f'{f} not installed')
check(open(config).read() == open(os.path.join(root, 'config', 'formation_drag.yaml')).read(), 'config differs')

rclpy.init()
node = rclpy.create_node('colcon_subscriber')
ids = ['lead', 'left1']
feeder = Feeder(node, ids)
ARGS = ['-p', 'aircraft_ids:=[lead, left1]', '-p', 'model.panels:=12']

def advised(cmd, what):
    advice = Advice(node)
    fd = Node(cmd=cmd)
    try:
        def fed():
            for n, i in enumerate(ids):
                feeder.pose(i, flight_to_world((0.0, 0.0, 20.0), 0.0, (11.0 * n, -8.0 * n, 0.0)))
            feeder.height('lead', 20.0)
            m = advice.last()
            return m is not None and len(m.wings) == 2 and all(w.drag_ratio == w.drag_ratio for w in m.wings)
        wait_until(fed, 60, f'an advice with every wing modelled ({what})', nodes=[node], describe=advice.describe)
    finally:
        code = fd.stop()
        node.destroy_subscription(advice.sub)
    check(code == 0, f'{what}: the node exited with {code}:\n{fd.output()}')
    return advice.last()

m = advised([exe, '--ros-args', '--params-file', config, *ARGS], 'ros2 run')
print(f'ros2 run: decoded {type(m).__name__} with {len(m.wings)} wings from {where}')

# The installed launch file, as `ros2 launch formation_drag_ros formation_drag.launch.py` loads it.
test_launch_file.stub_launch()
mod = test_launch_file.load_launch_file(launch_file)
ld = mod.generate_launch_description()
defaults = {e.name: e.default_value for e in ld.entities if hasattr(e, 'default_value')}
check(defaults['params_file'] == config, f"the installed launch file's params_file default {defaults['params_file']}")
opaque = next(e for e in ld.entities if hasattr(e, 'function'))
start = lambda: opaque.execute(types.SimpleNamespace(launch_configurations=defaults))[0]
plain = start()
check(plain.cmd[:4] == [exe, '--ros-args', '--params-file', config], f'without launch_ros: {plain.cmd}')
Node_ = test_launch_file.stub_launch_ros()
action = start()
check(isinstance(action, Node_) and action.package == 'formation_drag_ros', f'with launch_ros: {vars(action)}')
m = advised(action.cmd + ARGS, 'launch_ros Node')
print(f'launch_ros Node({action.package}, {action.executable}): {os.path.basename(action.cmd[0])} advised {len(m.wings)} wings')
node.destroy_node()
rclpy.shutdown()
'''


def test():
    with tempfile.TemporaryDirectory(prefix='fd_colcon_') as ws:
        os.makedirs(os.path.join(ws, 'src'))
        os.symlink(ROOT, os.path.join(ws, 'src', 'formation_drag'))
        # cargo --target-dir build/formation_drag_ros: its release/ is the
        # repository's, so the release build is reused, not redone (colcon's
        # own files stay in the workspace).
        os.makedirs(os.path.join(ws, 'build', PACKAGE))
        os.symlink(os.path.join(ROOT, 'target', 'release'), os.path.join(ws, 'build', PACKAGE, 'release'))
        # The wheels only: the package built by setup_ros_env.sh left out.
        theirs = os.environ['FORMATION_DRAG_ROS_MSGS_PREFIX']
        env = dict(os.environ)
        for k in ('AMENT_PREFIX_PATH', 'CMAKE_PREFIX_PATH', 'PYTHONPATH', 'LD_LIBRARY_PATH'):
            env[k] = os.pathsep.join(p for p in env.get(k, '').split(os.pathsep) if p and not p.startswith(theirs))
        env.pop('FORMATION_DRAG_NODE', None)
        t0 = time.monotonic()
        build = subprocess.run(['colcon', 'build', '--packages-up-to', PACKAGE, '--cargo-args', '--profile', 'release'],
                               cwd=ws, env=env, capture_output=True, text=True, timeout=900)
        took = time.monotonic() - t0
        check(build.returncode == 0, f'colcon build failed:\n{build.stdout[-3000:]}{build.stderr[-2000:]}')
        check('Summary: 2 packages finished' in build.stdout, f'colcon built: {build.stdout[-1500:]}')
        install = os.path.join(ws, 'install')
        sourced = subprocess.run(
            ['bash', '-c', f'. "{install}/setup.bash" && "{sys.executable}" -c "$0" "$1" "$2"',
             SUBSCRIBER, ROOT, install],
            env=env, capture_output=True, text=True, timeout=300)
        check(sourced.returncode == 0, f'the subscriber on the colcon install failed:\n{sourced.stdout}{sourced.stderr[-3000:]}')
        check('decoded FormationAdvice with 2 wings' in sourced.stdout and 'advised 2 wings' in sourced.stdout,
              f'subscriber said: {sourced.stdout}')
        each = '; '.join(line.split('<<< ')[1] for line in build.stdout.splitlines() if 'Finished <<<' in line)
        print(f'OK: colcon built formation_drag_msgs and {PACKAGE} in {took:.1f} s ({each}); {sourced.stdout.strip()}')


run(test)

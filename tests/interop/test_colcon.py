#!/usr/bin/env python3
"""The README's `colcon build --packages-select formation_drag_msgs`, for
real: colcon (from PyPI, in the ROS venv) builds msg/ in a fresh workspace
against the PyPI ROS wheels, and an rclpy subscriber that sources that
install (and not the one tests/interop/setup_ros_env.sh built) decodes the
node's drag_advice."""

import os
import subprocess
import sys
import tempfile

from interop_common import ROOT, check, run

SUBSCRIBER = r'''
import os, sys
sys.path.insert(0, os.path.join(sys.argv[1], 'tests', 'interop'))
import rclpy
import formation_drag_msgs.msg
from interop_common import wait_until
from node_common import Advice, Feeder, Node, flight_to_world, stopped_after
where = os.path.dirname(formation_drag_msgs.msg.__file__)
assert where.startswith(sys.argv[2]), f'formation_drag_msgs from {where}, not the colcon install'
rclpy.init()
node = rclpy.create_node('colcon_subscriber')
ids = ['lead', 'left1']
feeder, advice = Feeder(node, ids), Advice(node)
fd = Node('-p', 'aircraft_ids:=[lead, left1]', '-p', 'model.panels:=12')
with stopped_after(fd, node):
    def fed():
        for n, i in enumerate(ids):
            feeder.pose(i, flight_to_world((0.0, 0.0, 20.0), 0.0, (11.0 * n, -8.0 * n, 0.0)))
        feeder.height('lead', 20.0)
        return advice.last() is not None and all(w.drag_ratio == w.drag_ratio for w in advice.last().wings)
    wait_until(fed, 60, 'an advice with every wing modelled', nodes=[node], describe=advice.describe)
    m = advice.last()
    print(f'decoded {type(m).__name__} with {len(m.wings)} wings from {where}')
'''


def test():
    with tempfile.TemporaryDirectory(prefix='fd_colcon_') as ws:
        os.makedirs(os.path.join(ws, 'src'))
        os.symlink(os.path.join(ROOT, 'msg'), os.path.join(ws, 'src', 'formation_drag_msgs'))
        # The wheels only: the package built by setup_ros_env.sh left out.
        theirs = os.environ['FORMATION_DRAG_ROS_MSGS_PREFIX']
        env = dict(os.environ)
        for k in ('AMENT_PREFIX_PATH', 'CMAKE_PREFIX_PATH', 'PYTHONPATH', 'LD_LIBRARY_PATH'):
            env[k] = os.pathsep.join(p for p in env.get(k, '').split(os.pathsep) if p and not p.startswith(theirs))
        build = subprocess.run(['colcon', 'build', '--packages-select', 'formation_drag_msgs'],
                               cwd=ws, env=env, capture_output=True, text=True, timeout=900)
        check(build.returncode == 0, f'colcon build failed:\n{build.stdout[-3000:]}{build.stderr[-2000:]}')
        install = os.path.join(ws, 'install')
        sourced = subprocess.run(
            ['sh', '-c', f'. "{install}/local_setup.sh" && "{sys.executable}" -c "$0" "$1" "$2"',
             SUBSCRIBER, ROOT, install],
            env=env, capture_output=True, text=True, timeout=300)
        check(sourced.returncode == 0, f'the subscriber on the colcon install failed:\n{sourced.stdout}{sourced.stderr[-3000:]}')
        check('decoded FormationAdvice with 2 wings' in sourced.stdout, f'subscriber said: {sourced.stdout}')
        print(f'OK: colcon built formation_drag_msgs; {sourced.stdout.strip()}')


run(test)

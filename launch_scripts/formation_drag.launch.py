"""ROS 2 launch file for formation_drag_node (a Rust binary, not a ROS package).

  ros2 launch launch_scripts/formation_drag.launch.py
  ros2 launch launch_scripts/formation_drag.launch.py \\
      params_file:=/path/to/my.yaml namespace:=flight1 use_sim_time:=true

Runs

  formation_drag_node --ros-args --params-file PARAMS_FILE \\
      [-p use_sim_time:=true] [-r __ns:=/NAMESPACE] [--log-level LEVEL]

(the standard ROS arguments; each bracketed one only when asked for, so a
node that understands only --params-file still starts with the defaults).

Launch arguments:
  params_file   default: config/formation_drag.yaml of this repository
  namespace     default: none (topics as in the params file, e.g. /lead/pose)
  use_sim_time  true|false, default false (true: the node takes time from /clock)
  log_level     debug|info|warn|error|fatal, default: none (the node's)
  node          the executable; default: $FORMATION_DRAG_NODE, else this
                repository's target/release/formation_drag_node (from
                `cargo build --release`), else formation_drag_node on PATH

The node is started with launch.actions.ExecuteProcess: launch_ros's Node
needs a ROS package to find an executable in, and this node is a plain
binary (the ROS launch wheels are not on PyPI either, so only the `launch`
API that every ROS 2 install has is used).
"""

import os
import shutil

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess, OpaqueFunction
from launch.substitutions import LaunchConfiguration

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
DEFAULT_PARAMS = os.path.join(REPO, 'config', 'formation_drag.yaml')
EXECUTABLE = 'formation_drag_node'


def find_node(requested):
    """The node executable: `requested` (a path, or a name on PATH) when
    given, and nothing else; else $FORMATION_DRAG_NODE, else target/release
    of this repository, else formation_drag_node on PATH."""
    def runnable(path):
        return path if path and os.path.isfile(path) and os.access(path, os.X_OK) else None

    if requested:
        found = runnable(requested) or (None if os.sep in requested else shutil.which(requested))
        if not found:
            raise RuntimeError(f'node:={requested} not found or not executable')
        return found
    found = (runnable(os.environ.get('FORMATION_DRAG_NODE'))
             or runnable(os.path.join(REPO, 'target', 'release', EXECUTABLE))
             or shutil.which(EXECUTABLE))
    if not found:
        raise RuntimeError(
            f'{EXECUTABLE} not found: run `cargo build --release` in {REPO}, put it on '
            'PATH, set FORMATION_DRAG_NODE, or pass node:=/path/to/formation_drag_node')
    return found


def node_command(node, params_file, namespace, use_sim_time, log_level):
    """The command line that starts the node (arguments already resolved)."""
    use_sim_time = use_sim_time.strip().lower()
    if use_sim_time not in ('true', 'false'):
        raise RuntimeError(f"use_sim_time must be true or false, not '{use_sim_time}'")
    if not os.path.isfile(params_file):
        raise RuntimeError(f'params_file {params_file} does not exist')
    cmd = [find_node(node), '--ros-args', '--params-file', params_file]
    if use_sim_time == 'true':
        cmd += ['-p', 'use_sim_time:=true']
    namespace = namespace.strip().strip('/')
    if namespace:
        cmd += ['-r', f'__ns:=/{namespace}']
    if log_level:
        cmd += ['--log-level', log_level]
    return cmd


def _start_node(context, *args, **kwargs):
    def arg(name):
        return LaunchConfiguration(name).perform(context)

    cmd = node_command(arg('node'), arg('params_file'), arg('namespace'),
                       arg('use_sim_time'), arg('log_level'))
    return [ExecuteProcess(cmd=cmd, name=EXECUTABLE, output='screen',
                           sigterm_timeout='5', sigkill_timeout='5')]


def generate_launch_description():
    return LaunchDescription([
        DeclareLaunchArgument('params_file', default_value=DEFAULT_PARAMS,
                              description='ROS parameters file of formation_drag_node'),
        DeclareLaunchArgument('namespace', default_value='',
                              description='namespace of the node and its relative topics'),
        DeclareLaunchArgument('use_sim_time', default_value='false',
                              choices=['true', 'false'],
                              description='take time from /clock'),
        DeclareLaunchArgument('log_level', default_value='',
                              choices=['', 'debug', 'info', 'warn', 'error', 'fatal'],
                              description='rcl log level'),
        DeclareLaunchArgument('node', default_value='',
                              description='path of formation_drag_node (default: found)'),
        OpaqueFunction(function=_start_node),
    ])

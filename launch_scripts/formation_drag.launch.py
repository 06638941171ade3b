"""ROS 2 launch file for formation_drag_node.

  ros2 launch formation_drag_ros formation_drag.launch.py        # installed (colcon build)
  ros2 launch launch_scripts/formation_drag.launch.py            # from this repository
  ros2 launch formation_drag_ros formation_drag.launch.py \\
      params_file:=/path/to/my.yaml namespace:=flight1 use_sim_time:=true log_level:=debug

Runs

  formation_drag_node --ros-args --params-file PARAMS_FILE \\
      [-p use_sim_time:=true] [-r __ns:=/NAMESPACE] [--log-level LEVEL]

(the standard ROS arguments; each bracketed one only when asked for, so a
node that understands only --params-file still starts with the defaults).

Two ways, chosen when the launch description is made:
- the package formation_drag_ros is in the ament index (a colcon install,
  sourced) and launch_ros imports: launch_ros.actions.Node(package=
  'formation_drag_ros', executable='formation_drag_node'), found as
  `ros2 run` finds it, its params_file default the package's
  share/formation_drag_ros/config/formation_drag.yaml;
- otherwise (no install, no launch_ros, or node:= or $FORMATION_DRAG_NODE
  given) launch.actions.ExecuteProcess of a path, as before there was a
  package: the params_file default is the installed one when the package
  is installed, else this repository's config/formation_drag.yaml.

Launch arguments:
  params_file   default: see above
  namespace     default: none (topics as in the params file, e.g. /lead/pose)
  use_sim_time  true|false, default false (true: the node takes time from /clock)
  log_level     debug|info|warn|error|fatal, or LOGGER:=LEVEL (rcl's
                --log-level), default: none (the node's)
  node          the executable; default: $FORMATION_DRAG_NODE, else the
                installed package's lib/formation_drag_ros/formation_drag_node,
                else this repository's target/release/formation_drag_node
                (from `cargo build --release`), else formation_drag_node on PATH
"""

import os
import shutil

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess, OpaqueFunction
from launch.substitutions import LaunchConfiguration

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
PACKAGE = 'formation_drag_ros'
EXECUTABLE = 'formation_drag_node'
PARAMS = os.path.join('config', 'formation_drag.yaml')


def installed():
    """(share directory, executable) of the installed package, found through
    the ament index as `ros2 run` finds it; None when it is not installed
    (or ament_index_python is missing)."""
    try:
        from ament_index_python.packages import get_package_prefix, get_package_share_directory
        share, prefix = get_package_share_directory(PACKAGE), get_package_prefix(PACKAGE)
    except (ImportError, LookupError):   # PackageNotFoundError is a KeyError
        return None
    return share, os.path.join(prefix, 'lib', PACKAGE, EXECUTABLE)


def launch_ros_node():
    """launch_ros.actions.Node, or None when launch_ros does not import."""
    try:
        from launch_ros.actions import Node
    except ImportError:
        return None
    return Node


def default_params():
    found = installed()
    return os.path.join(found[0] if found else REPO, PARAMS)


def find_node(requested):
    """The node executable: `requested` (a path, or a name on PATH) when
    given, and nothing else; else $FORMATION_DRAG_NODE, else the installed
    package's, else target/release of this repository, else
    formation_drag_node on PATH."""
    def runnable(path):
        return path if path and os.path.isfile(path) and os.access(path, os.X_OK) else None

    if requested:
        found = runnable(requested) or (None if os.sep in requested else shutil.which(requested))
        if not found:
            raise RuntimeError(f'node:={requested} not found or not executable')
        return found
    package = installed()
    found = (runnable(os.environ.get('FORMATION_DRAG_NODE'))
             or runnable(package and package[1])
             or runnable(os.path.join(REPO, 'target', 'release', EXECUTABLE))
             or shutil.which(EXECUTABLE))
    if not found:
        raise RuntimeError(
            f'{EXECUTABLE} not found: run `cargo build --release` in {REPO}, put it on '
            'PATH, set FORMATION_DRAG_NODE, or pass node:=/path/to/formation_drag_node')
    return found


def checked(params_file, namespace, use_sim_time):
    """The launch arguments, checked: (params_file, namespace without its
    slashes, use_sim_time as a bool)."""
    use_sim_time = use_sim_time.strip().lower()
    if use_sim_time not in ('true', 'false'):
        raise RuntimeError(f"use_sim_time must be true or false, not '{use_sim_time}'")
    if not os.path.isfile(params_file):
        raise RuntimeError(f'params_file {params_file} does not exist')
    return params_file, namespace.strip().strip('/'), use_sim_time == 'true'


def node_command(node, params_file, namespace, use_sim_time, log_level):
    """The command line that starts the node (arguments already resolved)."""
    params_file, namespace, use_sim_time = checked(params_file, namespace, use_sim_time)
    cmd = [find_node(node), '--ros-args', '--params-file', params_file]
    if use_sim_time:
        cmd += ['-p', 'use_sim_time:=true']
    if namespace:
        cmd += ['-r', f'__ns:=/{namespace}']
    if log_level:
        cmd += ['--log-level', log_level]
    return cmd


def ros_node(node_class, params_file, namespace, use_sim_time, log_level):
    """launch_ros's Node of the installed package, with the same ROS
    arguments as node_command gives."""
    params_file, namespace, use_sim_time = checked(params_file, namespace, use_sim_time)
    parameters = [params_file] + ([{'use_sim_time': True}] if use_sim_time else [])
    return node_class(package=PACKAGE, executable=EXECUTABLE,
                      namespace=f'/{namespace}' if namespace else None,
                      parameters=parameters,
                      ros_arguments=['--log-level', log_level] if log_level else [],
                      output='screen', sigterm_timeout='5', sigkill_timeout='5')


def _start_node(context, *args, **kwargs):
    def arg(name):
        return LaunchConfiguration(name).perform(context)

    given = (arg('params_file'), arg('namespace'), arg('use_sim_time'), arg('log_level'))
    node_class = launch_ros_node()
    if node_class and installed() and not arg('node') and not os.environ.get('FORMATION_DRAG_NODE'):
        return [ros_node(node_class, *given)]
    cmd = node_command(arg('node'), *given)
    return [ExecuteProcess(cmd=cmd, name=EXECUTABLE, output='screen',
                           sigterm_timeout='5', sigkill_timeout='5')]


def generate_launch_description():
    return LaunchDescription([
        DeclareLaunchArgument('params_file', default_value=default_params(),
                              description='ROS parameters file of formation_drag_node'),
        DeclareLaunchArgument('namespace', default_value='',
                              description='namespace of the node and its relative topics'),
        DeclareLaunchArgument('use_sim_time', default_value='false',
                              choices=['true', 'false'],
                              description='take time from /clock'),
        DeclareLaunchArgument('log_level', default_value='',
                              description='rcl log level: debug, info, warn, error, fatal, '
                                          'or LOGGER:=LEVEL'),
        DeclareLaunchArgument('node', default_value='',
                              description='path of formation_drag_node (default: found)'),
        OpaqueFunction(function=_start_node),
    ])

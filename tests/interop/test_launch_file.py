#!/usr/bin/env python3
"""launch_scripts/formation_drag.launch.py loads and starts the node with
the right command line.

With the ROS `launch` package importable (a ROS install), the file is loaded
through launch's own PythonLaunchDescriptionSource and its arguments are
checked. The PyPI wheels have no `launch` nor `launch_ros`, so otherwise the
file is loaded against a minimal stand-in of the `launch` names it uses
(LaunchDescription, DeclareLaunchArgument, OpaqueFunction, ExecuteProcess,
LaunchConfiguration), its OpaqueFunction is run for several sets of launch
arguments, and the resulting command is executed with a fake
formation_drag_node that reports its argv: --ros-args --params-file FILE,
-p use_sim_time:=true only when asked, -r __ns:=/NS only with a namespace,
--log-level only with a log_level, errors for a bad use_sim_time, a missing
params file or a missing node.

Then as an installed package (a fake install prefix on AMENT_PREFIX_PATH,
holding the fake node in lib/formation_drag_ros and a params file in
share/formation_drag_ros/config): the defaults come from the share
directory; without launch_ros the installed executable is run; with a
stand-in of launch_ros's Node (which builds its command as launch_ros does:
the executable found in the package's lib directory through the ament
index, then --ros-args, the ros_arguments, the namespace remap and a
--params-file per parameter file or dict) the file asks for
Node(package='formation_drag_ros', executable='formation_drag_node') with
the same ROS arguments, and node:= still forces the ExecuteProcess path.
Neither needs DDS (test_colcon.py runs the real installed package).
"""

import importlib.util
import json
import os
import stat
import subprocess
import sys
import tempfile
import types

from interop_common import ROOT, check, fail, run

LAUNCH_FILE = os.path.join(ROOT, 'launch_scripts', 'formation_drag.launch.py')
ARGS = ['params_file', 'namespace', 'use_sim_time', 'log_level', 'node']


def stub_launch():
    """Install a minimal `launch` in sys.modules; returns the module."""
    launch = types.ModuleType('launch')
    actions = types.ModuleType('launch.actions')
    substitutions = types.ModuleType('launch.substitutions')

    class LaunchDescription:
        def __init__(self, entities=()):
            self.entities = list(entities)

    class DeclareLaunchArgument:
        def __init__(self, name, *, default_value=None, description=None, choices=None):
            self.name, self.default_value = name, default_value
            self.description, self.choices = description, choices

    class OpaqueFunction:
        def __init__(self, *, function, args=None, kwargs=None):
            self.function, self.args, self.kwargs = function, args or [], kwargs or {}

        def execute(self, context):
            return self.function(context, *self.args, **self.kwargs)

    class ExecuteProcess:
        def __init__(self, *, cmd, **kwargs):
            self.cmd, self.kwargs = cmd, kwargs

    class LaunchConfiguration:
        def __init__(self, name, default=None):
            self.name = name

        def perform(self, context):
            return context.launch_configurations[self.name]

    launch.LaunchDescription = LaunchDescription
    actions.DeclareLaunchArgument = DeclareLaunchArgument
    actions.OpaqueFunction = OpaqueFunction
    actions.ExecuteProcess = ExecuteProcess
    substitutions.LaunchConfiguration = LaunchConfiguration
    launch.actions, launch.substitutions = actions, substitutions
    sys.modules.update({'launch': launch, 'launch.actions': actions,
                        'launch.substitutions': substitutions})
    return launch


def stub_launch_ros():
    """Install a minimal `launch_ros` whose Node is an ExecuteProcess with
    launch_ros's command: [executable in the package's lib directory,
    --ros-args, *ros_arguments, -r __node:=NAME, -r __ns:=NS, --params-file
    per parameter entry (a dict written to a file under `/**`, as
    launch_ros writes it)]."""
    import yaml
    from ament_index_python.packages import get_package_prefix
    launch_ros = types.ModuleType('launch_ros')
    actions = types.ModuleType('launch_ros.actions')
    ExecuteProcess = sys.modules['launch.actions'].ExecuteProcess

    class Node(ExecuteProcess):
        def __init__(self, *, package, executable, name=None, namespace=None, parameters=(),
                     ros_arguments=(), arguments=(), **kwargs):
            self.package, self.executable, self.namespace = package, executable, namespace
            self.parameters, self.ros_arguments = list(parameters), list(ros_arguments)
            cmd = [os.path.join(get_package_prefix(package), 'lib', package, executable), *arguments,
                   '--ros-args', *ros_arguments]
            if name:
                cmd += ['-r', f'__node:={name}']
            if namespace:
                cmd += ['-r', f'__ns:={namespace}']
            for p in parameters:
                if isinstance(p, dict):
                    with tempfile.NamedTemporaryFile('w', prefix='launch_params_', delete=False) as f:
                        yaml.dump({'/**': {'ros__parameters': p}}, f, default_flow_style=False)
                    p = f.name
                cmd += ['--params-file', str(p)]
            super().__init__(cmd=cmd, **kwargs)

    actions.Node = Node
    launch_ros.actions = actions
    sys.modules.update({'launch_ros': launch_ros, 'launch_ros.actions': actions})
    return Node


def load_launch_file(path=LAUNCH_FILE):
    spec = importlib.util.spec_from_file_location('formation_drag_launch', path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def with_real_launch():
    from launch.launch_description_sources import PythonLaunchDescriptionSource
    from launch.actions import DeclareLaunchArgument

    ld = PythonLaunchDescriptionSource(LAUNCH_FILE).try_get_launch_description_without_context()
    check(ld is not None, 'launch could not load the file')
    names = [e.name for e in ld.entities if isinstance(e, DeclareLaunchArgument)]
    check(names == ARGS, f'launch arguments {names}, expected {ARGS}')
    print('loaded with the real launch package', file=sys.stderr)


def fake_node(directory):
    """An executable formation_drag_node in `directory` that prints its
    arguments as JSON."""
    os.makedirs(directory, exist_ok=True)
    fake = os.path.join(directory, 'formation_drag_node')
    with open(fake, 'w') as f:
        f.write(f'#!{sys.executable}\nimport json, sys\nprint(json.dumps(sys.argv[1:]))\n')
    os.chmod(fake, os.stat(fake).st_mode | stat.S_IXUSR)
    return fake


def argv_of(proc):
    """What the fake node printed for the process action `proc`."""
    check(all(isinstance(c, str) for c in proc.cmd), f'unresolved command {proc.cmd}')
    return json.loads(subprocess.run(proc.cmd, check=True, capture_output=True, text=True).stdout)


def installed_package(tmp):
    """A fake install prefix of formation_drag_ros on AMENT_PREFIX_PATH, and
    its launch file loaded: the defaults and both ways of starting."""
    prefix = os.path.join(tmp, 'install')
    share = os.path.join(prefix, 'share', 'formation_drag_ros')
    index = os.path.join(prefix, 'share', 'ament_index', 'resource_index', 'packages')
    os.makedirs(index)
    open(os.path.join(index, 'formation_drag_ros'), 'w').close()
    os.makedirs(os.path.join(share, 'config'))
    installed_params = os.path.join(share, 'config', 'formation_drag.yaml')
    with open(installed_params, 'w') as f:
        f.write('/**:\n  ros__parameters: {}\n')
    fake = fake_node(os.path.join(prefix, 'lib', 'formation_drag_ros'))
    os.environ['AMENT_PREFIX_PATH'] = prefix + os.pathsep + os.environ.get('AMENT_PREFIX_PATH', '')
    try:
        mod = load_launch_file()
        ld = mod.generate_launch_description()
        defaults = {e.name: e.default_value for e in ld.entities if hasattr(e, 'default_value')}
        check(defaults['params_file'] == installed_params, f"installed params_file default {defaults['params_file']}")
        opaque = next(e for e in ld.entities if hasattr(e, 'function'))

        def start(**overrides):
            context = types.SimpleNamespace(launch_configurations=dict(defaults, **overrides))
            procs = opaque.execute(context)
            check(len(procs) == 1, f'expected one action: {procs}')
            return procs[0]

        # No launch_ros: ExecuteProcess of the installed executable.
        sys.modules.pop('launch_ros', None)
        sys.modules.pop('launch_ros.actions', None)
        proc = start()
        check(proc.cmd[0] == fake, f'not the installed node: {proc.cmd}')
        check(argv_of(proc) == ['--ros-args', '--params-file', installed_params], f'{proc.cmd}')
        # launch_ros: its Node, of the package, with the same ROS arguments.
        Node = stub_launch_ros()
        proc = start(namespace='flight1', use_sim_time='true', log_level='formation_drag_node:=debug')
        check(isinstance(proc, Node), f'not a launch_ros Node: {proc}')
        check((proc.package, proc.executable) == ('formation_drag_ros', 'formation_drag_node'),
              f'Node({proc.package}, {proc.executable})')
        check(proc.namespace == '/flight1' and proc.parameters == [installed_params, {'use_sim_time': True}]
              and proc.ros_arguments == ['--log-level', 'formation_drag_node:=debug'], f'{vars(proc)}')
        argv = argv_of(proc)
        check(proc.cmd[0] == fake and argv[:5] == ['--ros-args', '--log-level', 'formation_drag_node:=debug',
                                                  '-r', '__ns:=/flight1'], f'{proc.cmd}')
        check(argv[5:7] == ['--params-file', installed_params] and argv[7] == '--params-file', f'{argv}')
        with open(argv[8]) as f:
            check(f.read().split() == ['/**:', 'ros__parameters:', 'use_sim_time:', 'true'], 'the dict params file')
        proc = start()
        check(isinstance(proc, Node) and argv_of(proc) == ['--ros-args', '--params-file', installed_params],
              f'defaults with launch_ros: {proc.cmd}')
        # node:= is a path: ExecuteProcess, launch_ros or not.
        other = fake_node(os.path.join(tmp, 'other'))
        proc = start(node=other)
        check(not isinstance(proc, Node) and proc.cmd[0] == other, f'node:= {proc.cmd}')
    finally:
        os.environ['AMENT_PREFIX_PATH'] = os.environ['AMENT_PREFIX_PATH'].split(os.pathsep, 1)[1]
        sys.modules.pop('launch_ros', None)
        sys.modules.pop('launch_ros.actions', None)
    print('installed: defaults from share/formation_drag_ros, ExecuteProcess without launch_ros, '
          'launch_ros Node with it', file=sys.stderr)


def with_stub(tmp):
    stub_launch()
    mod = load_launch_file()
    ld = mod.generate_launch_description()
    decls = [e for e in ld.entities if hasattr(e, 'default_value')]
    names = [d.name for d in decls]
    check(names == ARGS, f'launch arguments {names}, expected {ARGS}')
    defaults = {d.name: d.default_value for d in decls}
    check(defaults['params_file'] == os.path.join(ROOT, 'config', 'formation_drag.yaml'),
          f"params_file default {defaults['params_file']}")
    check(defaults['use_sim_time'] == 'false' and defaults['namespace'] == '', str(defaults))
    opaque = [e for e in ld.entities if hasattr(e, 'function')]
    check(len(opaque) == 1, 'expected one OpaqueFunction')

    # A fake node that prints its arguments, and a params file.
    fake = fake_node(tmp)
    params = os.path.join(tmp, 'my params.yaml')   # a space: no shell in between
    with open(params, 'w') as f:
        f.write('/**:\n  ros__parameters: {}\n')

    def start(**overrides):
        # Never the real node: every command this test runs must be the fake.
        context = types.SimpleNamespace(launch_configurations=dict(defaults, **overrides))
        procs = opaque[0].execute(context)
        check(len(procs) == 1 and hasattr(procs[0], 'cmd'), f'expected one process: {procs}')
        cmd = procs[0].cmd
        check(cmd[0] == fake, f'not the fake node: {cmd}')
        return cmd, argv_of(procs[0])

    cmd, argv = start(params_file=params, node=fake)
    check(argv == ['--ros-args', '--params-file', params], f'defaults: {argv}')
    _, argv = start(params_file=params, node=fake, namespace='/flight1/', use_sim_time='true',
                    log_level='debug')
    check(argv == ['--ros-args', '--params-file', params, '-p', 'use_sim_time:=true',
                   '-r', '__ns:=/flight1', '--log-level', 'debug'], f'all arguments: {argv}')

    # Found: $FORMATION_DRAG_NODE first, then target/release, then PATH (not
    # run: target/release may hold the real node).
    os.environ['FORMATION_DRAG_NODE'] = fake
    check(mod.find_node('') == fake, 'FORMATION_DRAG_NODE not used')
    del os.environ['FORMATION_DRAG_NODE']
    release = os.path.join(ROOT, 'target', 'release', 'formation_drag_node')
    os.environ['PATH'] = tmp + os.pathsep + os.environ['PATH']
    expected = release if os.access(release, os.X_OK) else fake
    check(mod.find_node('') == expected, f'found {mod.find_node("")}, expected {expected}')
    check(mod.find_node('formation_drag_node') == fake, 'node:=NAME is not looked up on PATH')

    for bad, why in ((dict(params_file=params, node=fake, use_sim_time='yes'), 'use_sim_time'),
                     (dict(params_file=os.path.join(tmp, 'none.yaml'), node=fake), 'params_file'),
                     (dict(params_file=params, node=os.path.join(tmp, 'nothing')), 'not found')):
        try:
            context = types.SimpleNamespace(launch_configurations=dict(defaults, **bad))
            opaque[0].execute(context)
        except RuntimeError as e:
            check(why in str(e), f'error for {bad}: {e}')
        else:
            fail(f'no error for {bad}')
    installed_package(tmp)
    print('note: no `launch` package (no wheel on PyPI); checked against a stand-in',
          file=sys.stderr)


def test():
    try:
        import launch  # noqa: F401
    except ImportError:
        with tempfile.TemporaryDirectory() as tmp:
            with_stub(tmp)
    else:
        with_real_launch()


if __name__ == '__main__':
    run(test)

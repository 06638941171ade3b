#!/usr/bin/env python3
"""launch_scripts/formation_drag.launch.py loads and starts the node with
the right command line.

With the ROS `launch` package importable (a ROS install), the file is loaded
through launch's own PythonLaunchDescriptionSource and its arguments are
checked. The PyPI wheels have no `launch`, so otherwise the file is loaded
against a minimal stand-in of the four `launch` names it uses
(LaunchDescription, DeclareLaunchArgument, OpaqueFunction, ExecuteProcess,
LaunchConfiguration), its OpaqueFunction is run for several sets of launch
arguments, and the resulting command is executed with a fake
formation_drag_node that reports its argv: --ros-args --params-file FILE,
-p use_sim_time:=true only when asked, -r __ns:=/NS only with a namespace,
errors for a bad use_sim_time, a missing params file or a missing node.
Neither needs DDS.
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


def load_launch_file():
    spec = importlib.util.spec_from_file_location('formation_drag_launch', LAUNCH_FILE)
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
    fake = os.path.join(tmp, 'formation_drag_node')
    with open(fake, 'w') as f:
        f.write(f'#!{sys.executable}\nimport json, sys\nprint(json.dumps(sys.argv[1:]))\n')
    os.chmod(fake, os.stat(fake).st_mode | stat.S_IXUSR)
    params = os.path.join(tmp, 'my params.yaml')   # a space: no shell in between
    with open(params, 'w') as f:
        f.write('/**:\n  ros__parameters: {}\n')

    def start(**overrides):
        # Never the real node: every command this test runs must be the fake.
        context = types.SimpleNamespace(launch_configurations=dict(defaults, **overrides))
        procs = opaque[0].execute(context)
        check(len(procs) == 1 and hasattr(procs[0], 'cmd'), f'expected one process: {procs}')
        cmd = procs[0].cmd
        check(all(isinstance(c, str) for c in cmd), f'unresolved command {cmd}')
        check(cmd[0] == fake, f'not the fake node: {cmd}')
        argv = json.loads(subprocess.run(cmd, check=True, capture_output=True,
                                         text=True).stdout)
        return cmd, argv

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

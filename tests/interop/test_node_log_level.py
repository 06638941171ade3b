#!/usr/bin/env python3
"""`--log-level`, as rcl takes it: a bare level sets every logger's, and
`LOGGER:=LEVEL` one logger's, the node's logger being named as rcl names it
(`formation_drag_node`, `flight1.formation_drag_node` in /flight1). Seen
where a ROS user sees the log: on stderr and on /rosout (an rclpy reader).

The node logs each cycle's time at DEBUG and its start-up line at INFO:
- no --log-level: the start-up line, no cycle line;
- its own logger at debug: cycle lines, on /rosout at DEBUG too;
- warn, and another logger at debug: neither line (another node's logger
  is not this one's);
- in a namespace, its logger by the namespaced name: cycle lines;
- an unknown level: refused at start, naming it;
- through the launch file's `log_level` (launch_scripts/formation_drag.launch.py,
  loaded as tests/interop/test_launch_file.py loads it): `debug` and
  `formation_drag_node:=debug` both give cycle lines.
"""

import subprocess
import sys
import types

import rclpy
from rcl_interfaces.msg import Log
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from interop_common import check, run, wait_until
from node_common import CONFIG, NODE, Advice, Node

START = 'on domain'
CYCLE = 'cycle at'


class Run:
    """One node run: started with `ros_args` after the config (or as `cmd`,
    a whole command), stopped once it has published `advice` advice
    messages."""

    def __init__(self, reader, *ros_args, cmd=None, topic='drag_advice', advice=3):
        reader.logs.clear()
        self.advice = Advice(reader.node, topic)
        self.fd = Node('-p', 'aircraft_ids:=[lead, left1]', '-p', 'model.panels:=12', *ros_args, cmd=cmd)
        try:
            wait_until(lambda: len(self.advice.msgs) >= advice, 60, f'{advice} advice messages',
                       nodes=[reader.node])
        finally:
            code = self.fd.stop()
            reader.node.destroy_subscription(self.advice.sub)
        check(code == 0, f'the node exited with {code}:\n{self.fd.output()}')
        self.stderr = self.fd.output()
        # What reached /rosout before the node stopped.
        self.rosout = [m for m in reader.logs if m.name.endswith('formation_drag_node')]

    def has(self, text):
        return text in self.stderr


class Reader:
    def __init__(self):
        self.node = rclpy.create_node('log_level_reader')
        self.logs = []
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL, history=HistoryPolicy.KEEP_LAST)
        self.node.create_subscription(Log, '/rosout', self.logs.append, qos)


def launch_command(**arguments):
    """The command the launch file runs for these launch arguments (the
    real node, through its ExecuteProcess path: no launch_ros here)."""
    sys.modules.pop('launch', None)
    import test_launch_file
    test_launch_file.stub_launch()
    mod = test_launch_file.load_launch_file()
    ld = mod.generate_launch_description()
    defaults = {e.name: e.default_value for e in ld.entities if hasattr(e, 'default_value')}
    opaque = next(e for e in ld.entities if hasattr(e, 'function'))
    context = types.SimpleNamespace(launch_configurations=dict(defaults, node=NODE, **arguments))
    (proc,) = opaque.execute(context)
    return proc.cmd


def test():
    bad = subprocess.run([NODE, '--ros-args', '--params-file', CONFIG, '--log-level', 'loud'],
                         capture_output=True, text=True, timeout=60)
    check(bad.returncode != 0 and '--log-level loud' in bad.stderr, f'an unknown level: {bad.stderr}')

    rclpy.init()
    reader = Reader()
    try:
        plain = Run(reader)
        check(plain.has(START) and not plain.has(CYCLE), f'no --log-level:\n{plain.stderr[-2000:]}')

        debug = Run(reader, '--log-level', 'formation_drag_node:=debug')
        check(debug.has(START) and debug.has(CYCLE) and 'DEBUG' in debug.stderr,
              f'its logger at debug:\n{debug.stderr[-2000:]}')
        wait_until(lambda: any(m.level == Log.DEBUG and CYCLE in m.msg for m in reader.logs), 10,
                   'a DEBUG cycle line on /rosout', nodes=[reader.node])

        quiet = Run(reader, '--log-level', 'warn', '--log-level', 'other_node:=debug')
        check(not quiet.has(START) and not quiet.has(CYCLE),
              f'warn, another logger at debug:\n{quiet.stderr[-2000:]}')
        check(not any(START in m.msg or CYCLE in m.msg for m in quiet.rosout),
              f'/rosout at warn: {[m.msg for m in quiet.rosout]}')

        spaced = Run(reader, '-r', '__ns:=/flight1', '--log-level', 'flight1.formation_drag_node:=debug',
                     topic='/flight1/drag_advice')
        check(spaced.has(CYCLE), f'flight1.formation_drag_node:=debug:\n{spaced.stderr[-2000:]}')

        for level in ('debug', 'formation_drag_node:=debug'):
            cmd = launch_command(log_level=level)
            check(cmd[-2:] == ['--log-level', level], f'the launch file\'s command: {cmd}')
            launched = Run(reader, cmd=cmd)
            check(launched.has(CYCLE), f'launch file, log_level:={level}:\n{launched.stderr[-2000:]}')
        cmd = launch_command(log_level='')
        check('--log-level' not in cmd, f'no log_level, no --log-level: {cmd}')
    finally:
        reader.node.destroy_node()
        rclpy.shutdown()
    print('OK: --log-level global, per logger and namespaced, on stderr and /rosout, and through the '
          'launch file\'s log_level')


run(test)

#!/usr/bin/env python3
"""The node's log reaches /rosout as rclpy's does (rcl_interfaces/msg/Log,
named after the node), where `ros2 topic echo /rosout` and rqt_console read
it: its start-up line at INFO, and the line of a parameter set at run time;
nothing of the DDS stack's own logging."""

import rclpy
from rcl_interfaces.msg import Log, Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from interop_common import check, run, wait_until
from node_common import Node, stopped_after

FQN = '/formation_drag_node'


def test():
    rclpy.init()
    node = rclpy.create_node('rosout_reader')
    logs = []
    # rcl's /rosout QoS: reliable, transient local, a deep history.
    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL, history=HistoryPolicy.KEEP_LAST)
    node.create_subscription(Log, '/rosout', logs.append, qos)
    set_ = node.create_client(SetParameters, f'{FQN}/set_parameters')
    fd = Node('-p', 'aircraft_ids:=[lead, left1]')
    ours = lambda: [m for m in logs if m.name == 'formation_drag_node']
    describe = lambda: f'{[(m.name, m.level, m.msg[:60]) for m in logs]}'
    with stopped_after(fd, node):
        wait_until(lambda: any('on domain' in m.msg for m in ours()), 30,
                   'the start-up line on /rosout', nodes=[node], describe=describe)
        start = next(m for m in ours() if 'on domain' in m.msg)
        check(start.level == Log.INFO and '2 aircraft, leader lead' in start.msg, f'start-up line {start}')
        check(start.file.endswith('.rs') and start.line > 0, f'source of the start-up line: {start.file}:{start.line}')
        wait_until(lambda: set_.service_is_ready(), 30, 'the set_parameters service', nodes=[node])
        v = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=4.0)
        future = set_.call_async(SetParameters.Request(parameters=[Parameter(name='rate_hz', value=v)]))
        wait_until(future.done, 30, 'the set_parameters reply', nodes=[node])
        check(future.result().results[0].successful, f'rate_hz 4: {future.result()}')
        wait_until(lambda: any('parameter rate_hz set to' in m.msg for m in ours()), 30,
                   'the parameter line on /rosout', nodes=[node], describe=describe)
        others = [m for m in ours() if not m.msg or 'rustdds' in m.msg.lower()]
        check(not others, f'empty or DDS-stack lines on /rosout: {others}')
    print(f'OK: {len(ours())} lines of the node on /rosout, start-up and parameter lines among them')


run(test)

#!/usr/bin/env python3
"""Parameter replies larger than a datagram reach an rclpy client, and so do
the later ones, on a path of Ethernet's MTU (1500: the namespace's
loopback is lowered to it, so that RustDDS fragments any reply above about
1.3 kB, as on a real network).

The regression of the RustDDS bug patched in vendor/rustdds (see
vendor/README.md): a fragmented service reply went out one byte malformed,
Fast DDS never rebuilt it, and that client never got a reply again.
Unpatched, the DescribeParameters reply below (every parameter's
description, several kB) never arrives."""

import subprocess

import rclpy
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import DescribeParameters, ListParameters, SetParameters

from interop_common import check, run, wait_until
from node_common import Node, stopped_after

FQN = '/formation_drag_node'


def call(node, client, request, what, timeout=15):
    wait_until(lambda: client.service_is_ready(), 30, f'the {what} service', nodes=[node])
    future = client.call_async(request)
    wait_until(future.done, timeout, f'the {what} reply', nodes=[node])
    return future.result()


def test():
    subprocess.run(['ip', 'link', 'set', 'lo', 'mtu', '1500'], check=True)
    rclpy.init()
    node = rclpy.create_node('large_replies')
    lst = node.create_client(ListParameters, f'{FQN}/list_parameters')
    describe = node.create_client(DescribeParameters, f'{FQN}/describe_parameters')
    set_ = node.create_client(SetParameters, f'{FQN}/set_parameters')
    fd = Node('-p', 'aircraft_ids:=[lead, left1, right1, left2, right2]')
    with stopped_after(fd, node):
        names = call(node, lst, ListParameters.Request(), 'list_parameters').result.names
        check(len(names) > 40, f'{len(names)} parameters listed')
        # Twice on the same client: the second reply is the one a
        # malformed first would have held back.
        for attempt in (1, 2):
            r = call(node, describe, DescribeParameters.Request(names=list(names)), 'describe_parameters')
            size = sum(len(d.name) + len(d.description) + len(d.additional_constraints) for d in r.descriptors)
            check(len(r.descriptors) == len(names) and size > 1500,
                  f'attempt {attempt}: {len(r.descriptors)} descriptors, {size} bytes of text')
        v = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=4.0)
        r = call(node, set_, SetParameters.Request(parameters=[Parameter(name='rate_hz', value=v)]), 'set_parameters')
        check(r.results[0].successful, f'the small request after the large replies: {r.results[0].reason}')
    print(f'OK: {len(names)} parameters described twice ({size} bytes of text) and one set, at MTU 1500')


run(test)

#!/usr/bin/env python3
"""Time that jumps is handled as tf2's buffer handles it (issue 23, item 2):

1. under use_sim_time, a /clock that goes back (a bag played again, from
   2000 s back to 1000 s) clears the input history with one warning, and
   the node advises again on the new time (it used to refuse every input
   as "stamped ahead of the node's clock" for ever);
2. use_sim_time set false while no /clock runs re-arms the tick loop at
   once: advice on wall time follows, with no other parameter changed (it
   used to stay silent), with one warning of the change of source.
"""

import time

import rclpy
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters

from interop_common import check, run, wait_until
from node_common import GOOD, Advice, Feeder, Node, SimClock, call, flight_to_world, stopped_after

IDS = ['lead', 'left1']
LEAD = (0.0, 0.0, 50.0)
WORLD = {'lead': LEAD, 'left1': flight_to_world(LEAD, 0.0, (11.0, -8.0, 0.0))}
ARGS = ('-p', 'aircraft_ids:=[lead, left1]', '-p', 'model.panels:=12', '-p', 'rate_hz:=10.0',
        '-p', 'use_sim_time:=true', '-p', 'stale_timeout_s:=0.5')


def stamp_s(m):
    return m.header.stamp.sec + m.header.stamp.nanosec * 1e-9


def good(m):
    return m is not None and all(w.status in GOOD for w in m.wings)


def clock_back():
    rclpy.init()
    node = rclpy.create_node('time_jump_test')
    feeder = Feeder(node, IDS)
    clock = SimClock(node, feeder, WORLD, t=2000.0)
    advice = Advice(node)
    fd = Node(*ARGS)

    def tick():
        clock.tick()
        time.sleep(0.01)

    def advised_after(t0):
        def ok():
            tick()
            m = advice.last()
            return good(m) and t0 <= stamp_s(m) < t0 + 100
        return ok

    with stopped_after(fd, node):
        wait_until(lambda: feeder.matched() and clock.pub.get_subscription_count() > 0, 30,
                   'the node to subscribe to the poses and /clock', nodes=[node])
        wait_until(advised_after(2000.0), 60, 'advice at 2000 s of sim time', nodes=[node],
                   describe=advice.describe)
        clock.t = 1000.0   # the bag played again
        wait_until(advised_after(1000.0), 20, 'advice at 1000 s after /clock went back', nodes=[node],
                   describe=advice.describe)
        warnings = fd.output().count('/clock went back')
        check(warnings == 1, f'{warnings} warnings of /clock going back:\n{fd.output()}')


def source_change():
    rclpy.init()
    node = rclpy.create_node('time_source_test')
    set_ = node.create_client(SetParameters, '/formation_drag_node/set_parameters')
    feeder = Feeder(node, IDS)
    advice = Advice(node)
    fd = Node(*ARGS)

    def feed():
        for i in IDS:
            feeder.pose(i, WORLD[i])
        feeder.height('lead', 20.0)

    with stopped_after(fd, node):
        wait_until(lambda: feeder.matched() and advice.sub.get_publisher_count() > 0, 30,
                   'the node and this peer to match', nodes=[node])
        # Sim time and no /clock: no cycle, whatever arrives.
        end = time.monotonic() + 1.0
        while time.monotonic() < end:
            feed()
            rclpy.spin_once(node, timeout_sec=0.05)
        check(not advice.msgs, f'{len(advice.msgs)} advice messages under sim time with no /clock')
        off = ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=False)
        r = call(node, set_, SetParameters.Request(parameters=[Parameter(name='use_sim_time', value=off)]),
                 'set_parameters')
        check(r.results[0].successful, f'use_sim_time false refused: {r.results[0].reason}')

        def advised():
            feed()
            return len(advice.msgs) >= 3 and good(advice.last())
        wait_until(advised, 10, 'advice on wall time after use_sim_time false', nodes=[node],
                   describe=advice.describe)
        check(abs(stamp_s(advice.last()) - time.time()) < 5.0, f'advice stamped {stamp_s(advice.last())}')
        warnings = fd.output().count('the time source changed')
        check(warnings == 1, f'{warnings} warnings of the time source changing:\n{fd.output()}')


def test():
    clock_back()
    source_change()


run(test)

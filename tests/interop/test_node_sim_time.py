#!/usr/bin/env python3
"""use_sim_time: the node follows /clock (rosgraph_msgs/msg/Clock, as
rosbag2 and simulators publish it), not the wall clock.

An rclpy peer publishes /clock from 1000 s in steps of 0.05 s and poses
stamped with it. The node (rate 10 Hz of sim time) must stamp each advice
with the newest pose's sim stamp, measure input ages in sim time (small,
although the wall clock is 1.8e9 s), cycle about once per 0.1 s of sim time,
and not cycle at all while the clock stands still.
"""

import time

import rclpy

from interop_common import check, run, wait_until
from node_common import GOOD, Advice, Feeder, Node, SimClock, flight_to_world, stopped_after, wing

IDS = ['lead', 'left1']


def test():
    rclpy.init()
    node = rclpy.create_node('sim_time_test')
    feeder = Feeder(node, IDS)
    advice = Advice(node)
    fd = Node('-p', 'aircraft_ids:=[lead, left1]', '-p', 'model.panels:=12', '-p', 'rate_hz:=10.0',
              '-p', 'use_sim_time:=true', '-p', 'stale_timeout_s:=0.3')
    world = {'lead': (0.0, 0.0, 50.0), 'left1': flight_to_world((0.0, 0.0, 50.0), 0.0, (11.0, -8.0, 0.0))}
    clock = SimClock(node, feeder, world)
    tick = clock.tick

    def spin_for(seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.01)

    with stopped_after(fd, node):
        wait_until(lambda: feeder.matched() and clock.pub.get_subscription_count() > 0, 30,
                   'the node to subscribe to the poses and /clock', nodes=[node])

        def good():
            tick()
            time.sleep(0.01)
            m = advice.last()
            return m is not None and all(w.status in GOOD for w in m.wings)
        wait_until(good, 60, 'advice on sim time', nodes=[node], describe=advice.describe)
        start = len(advice.msgs)
        t0 = clock.t
        for _ in range(40):   # 2 s of sim time, at about real time
            tick()
            spin_for(0.05)
        wait_until(lambda: len(advice.msgs) >= start + 15, 20, '15 more cycles', nodes=[node])
        msgs = advice.msgs[start:]
        stamps = [m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in msgs]
        check(all(t0 - 0.5 < s <= clock.t + 1e-9 for s in stamps), f'stamps {stamps} not in sim time')
        check(all(b >= a for a, b in zip(stamps, stamps[1:])), f'stamps go back: {stamps}')
        check(15 <= len(msgs) <= 25, f'{len(msgs)} cycles over 2 s of sim time at 10 Hz')
        ages = [wing(m, 'left1').input_age for m in msgs]
        check(all(0 <= a < 0.3 for a in ages), f'input ages in sim time: {ages}')

        # The clock stops: once the cycles in flight have arrived (1 s), no
        # more in the next 1.5 s.
        spin_for(1.0)
        held = len(advice.msgs)
        spin_for(1.5)
        check(len(advice.msgs) <= held + 1, f'{len(advice.msgs) - held} cycles while the clock stood still')
        check(fd.alive(), 'the node died')


run(test)

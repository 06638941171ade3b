#!/usr/bin/env python3
"""End-to-end latency of formation_drag_node: from an rclpy pose publish to
the advice that used it arriving in rclpy, for 5 aircraft at 20 Hz on the
default configuration (config/formation_drag.yaml, 40 strips per wing,
ground effect). Not a test (no timed assertions): run it to measure.

    bash tests/interop/setup_ros_env.sh && . target/ros-venv/env.sh
    launch_scripts/netns.sh python3 tests/interop/measure_latency.py [SECONDS]

Each advice's header stamp is the newest pose stamp it used; the poses are
stamped with the wall clock at publishing, so latency = arrival time −
stamp, which includes the wait for the node's next tick (up to one period),
the cycle (model and optimiser) and DDS both ways. Prints the median and
p99, and the cycle times the node reported.
"""

import math
import statistics
import sys
import time

import rclpy

from interop_common import wait_until
from node_common import GOOD, Advice, Feeder, Node, flight_to_world

IDS = ['lead', 'left1', 'right1', 'left2', 'right2']


def main():
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 30.0
    rclpy.init()
    node = rclpy.create_node('latency')
    feeder = Feeder(node, IDS)
    advice = Advice(node)
    arrivals = []
    advice.sub.callback = lambda m: (advice.msgs.append(m), arrivals.append(time.time()))
    fd = Node()
    try:
        wait_until(feeder.matched, 30, 'the node to subscribe', nodes=[node])
        start = time.monotonic()
        k = 0

        def publish():
            nonlocal k
            t = time.monotonic() - start
            for n, i in enumerate(IDS):
                row = (n + 1) // 2
                side = -1 if n % 2 == 1 else 1
                drift = 0.5 * math.sin(0.2 * t + n)
                o = (11.0 * row, side * (8.0 * row + drift), 0.2 * drift) if n else (0, 0, 0)
                feeder.pose(i, flight_to_world((50.0 * t, 0.0, 20.0), 0.0, o))
            feeder.height('lead', 20.0)
            k += 1

        next_at = time.monotonic()
        warm_up = None
        while time.monotonic() - start < seconds:
            if time.monotonic() >= next_at:
                publish()
                next_at += 0.05
            rclpy.spin_once(node, timeout_sec=0.002)
            m = advice.last()
            if warm_up is None and m is not None and all(w.status in GOOD for w in m.wings):
                warm_up = len(advice.msgs)
        msgs = list(zip(advice.msgs, arrivals))[warm_up or 0:]
        # Every advice that modelled every aircraft, converged or not.
        lat = sorted(a - (m.header.stamp.sec + m.header.stamp.nanosec * 1e-9) for m, a in msgs
                     if all(math.isfinite(w.drag_ratio) for w in m.wings))
        cyc = sorted(m.cycle_time for m, _ in msgs)
        if not lat:
            print('no advice with every aircraft modelled')
            return 1
        p = lambda v, q: v[min(len(v) - 1, int(q * len(v)))]
        print(f'{len(lat)} advice messages over {seconds:.0f} s ({len(lat) / seconds:.1f} Hz) from {k} pose sets')
        print(f'latency pose publish -> advice arrival: median {1e3 * statistics.median(lat):.1f} ms, '
              f'p99 {1e3 * p(lat, 0.99):.1f} ms, max {1e3 * lat[-1]:.1f} ms')
        print(f'cycle time: median {1e3 * statistics.median(cyc):.1f} ms, p99 {1e3 * p(cyc, 0.99):.1f} ms')
    finally:
        fd.stop()
        node.destroy_node()
        rclpy.shutdown()
    return 0


sys.exit(main())

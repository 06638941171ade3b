#!/usr/bin/env python3
"""SIGINT during a long cycle ends the node promptly (issue 23, item 9):
a formation of 10 aircraft × 350 strips, whose every cycle takes seconds
(the issue measured 3.9–8.6 s to exit), is fed until a cycle with every
aircraft is under way, then sent SIGINT. The node must exit 0, say that it
abandoned the cycle in flight, and exit within 3 s: a bound three times the
1 s aimed at, under the issue's fastest exit before the fix. The node warns
at start that this size cannot hold its rate. The exit time is printed
(the figure is in docs/node.md, "Pauses, signals, stalls").
"""

import signal
import time

import rclpy

from interop_common import check, run, wait_until
from node_common import Feeder, Node, flight_to_world, ids_of, v_offset

IDS = ids_of(10)
LEAD = (0.0, 0.0, 60.0)
WORLD = {i: flight_to_world(LEAD, 0.0, v_offset(n)) for n, i in enumerate(IDS)}
BOUND_S = 3.0


def test():
    rclpy.init()
    node = rclpy.create_node('shutdown_test')
    feeder = Feeder(node, IDS)
    fd = Node('-p', f"aircraft_ids:=[{', '.join(IDS)}]", '-p', 'model.panels:=350', '-p', 'rate_hz:=2.0',
              '-p', 'stale_timeout_s:=30.0')
    try:
        wait_until(feeder.matched, 60, 'the node to subscribe to every pose', nodes=[node])

        def feed():
            for i in IDS:
                feeder.pose(i, WORLD[i])
            feeder.height('lead', 20.0)
        # Four periods of poses: a cycle with every aircraft has started
        # (cycles begin on each tick once the last ended).
        end = time.monotonic() + 2.0
        while time.monotonic() < end:
            feed()
            rclpy.spin_once(node, timeout_sec=0.05)
        check(fd.alive(), f'the node died:\n{fd.output()}')
        t0 = time.monotonic()
        fd.proc.send_signal(signal.SIGINT)
        try:
            code = fd.proc.wait(timeout=60)
        except Exception:
            fd.proc.kill()
            raise
        took = time.monotonic() - t0
        print(f'exit {took:.3f} s after SIGINT (10 aircraft × 350 strips)')
        log = fd.output()
        check(code == 0, f'the node exited with {code}:\n{log}')
        check('cycle in flight abandoned' in log, f'the signal did not land in a cycle:\n{log}')
        check('cannot be held' in log, f'no start-up warning that the rate cannot be held:\n{log}')
        check(took <= BOUND_S, f'the node took {took:.3f} s to exit after SIGINT (bound {BOUND_S} s)')
    finally:
        fd.stop()
        node.destroy_node()
        rclpy.shutdown()


run(test)

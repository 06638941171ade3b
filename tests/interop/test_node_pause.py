#!/usr/bin/env python3
"""A paused node comes back: after SIGSTOP then SIGCONT (0.3 s, then 3 s)
and after a tracer's attach (gdb, 1 s), the node publishes advice again,
to the subscriber it had and to a new one.

A stop and a continue, or a ptrace attach, make every blocking epoll_wait
of the process return EINTR; RustDDS's event loop used to end on it
(`dp_event_loop poll failed: … Interrupted system call`), and the node,
alive, never published again (issue 23, item 1).
"""

import os
import shutil
import signal
import subprocess
import time

import rclpy

from interop_common import check, run, wait_until
from node_common import GOOD, Advice, Feeder, Node, flight_to_world, stopped_after

IDS = ['lead', 'left1']
LEAD = (0.0, 0.0, 50.0)
WORLD = {'lead': LEAD, 'left1': flight_to_world(LEAD, 0.0, (11.0, -8.0, 0.0))}


def test():
    rclpy.init()
    node = rclpy.create_node('pause_test')
    feeder = Feeder(node, IDS)
    advice = Advice(node)
    fd = Node('-p', 'aircraft_ids:=[lead, left1]', '-p', 'model.panels:=12', '-p', 'rate_hz:=10.0')
    pid = fd.proc.pid

    def feed():
        for i in IDS:
            feeder.pose(i, WORLD[i])
        feeder.height('lead', 20.0)

    def advised(sub, after):
        """Feeds the poses and waits for 3 good advice messages on `sub`
        beyond its first `after`."""
        def good():
            feed()
            fresh = sub.msgs[after:]
            return len(fresh) >= 3 and all(w.status in GOOD for w in fresh[-1].wings)
        return good

    with stopped_after(fd, node):
        wait_until(lambda: feeder.matched() and advice.sub.get_publisher_count() > 0, 30,
                   'the node and this peer to match', nodes=[node])
        wait_until(advised(advice, 0), 60, 'advice before any pause', nodes=[node], describe=advice.describe)

        def pause(what, stop, resume):
            stop()
            resume()
            check(fd.alive(), f'the node died after {what}:\n{fd.output()}')
            n = len(advice.msgs)
            wait_until(advised(advice, n), 20, f'advice again after {what}', nodes=[node],
                       describe=advice.describe)
            fresh = Advice(node)
            wait_until(lambda: fresh.sub.get_publisher_count() > 0, 20, f'a new subscriber to match after {what}',
                       nodes=[node])
            wait_until(advised(fresh, 0), 20, f'advice to a new subscriber after {what}', nodes=[node],
                       describe=fresh.describe)
            node.destroy_subscription(fresh.sub)

        for seconds in (0.3, 3.0):
            # The pause itself is a fixed time: nothing waits on DDS in it.
            pause(f'SIGSTOP for {seconds} s then SIGCONT',
                  lambda: os.kill(pid, signal.SIGSTOP),
                  lambda: (time.sleep(seconds), os.kill(pid, signal.SIGCONT)))

        gdb = shutil.which('gdb')
        check(gdb is not None, 'gdb is not installed (.ci/run installs it)')
        pause('gdb attached for 1 s',
              lambda: None,
              lambda: subprocess.run([gdb, '-q', '-batch', '-p', str(pid), '-ex', 'shell sleep 1'],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=60))
        log = fd.output()
        check('Interrupted system call' not in log, f'the node logged an interrupted call:\n{log}')


run(test)

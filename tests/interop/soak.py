#!/usr/bin/env python3
"""Soak of formation_drag_node: COUNT aircraft (default 10) in a drifting
V publishing poses at RATE Hz (default 100) and the lead's height at 10 Hz,
for SECONDS (default 600), on the default configuration. Not a test and not
in CI (no timed assertions): run it to measure, and put the figures in
docs/speed.md ("Soak").

    bash tests/interop/setup_ros_env.sh && . target/ros-venv/env.sh
    launch_scripts/netns.sh python3 tests/interop/soak.py [SECONDS [COUNT [RATE]]]

Every 10 s it prints the node's RSS, the advice rate over those 10 s, the
largest gap between two advice messages, the ticks the node reported
skipped, and the restarts of the cycle so far (the node's log lines that
say a cycle or an optimiser step panicked and was restarted); at the end,
the totals, the RSS growth after the first minute, and whether the node
is still alive.
"""

import math
import sys
import time

import rclpy

from interop_common import wait_until
from node_common import Advice, Feeder, Node, flight_to_world, ids_of, script_args, stopped_after, v_offset

WINDOW = 10.0


def rss_mib(pid):
    with open(f'/proc/{pid}/status') as f:
        return next(int(line.split()[1]) for line in f if line.startswith('VmRSS')) / 1024


def main():
    seconds, count, rate = script_args(600.0, 10, 100.0)
    ids = ids_of(count)
    rclpy.init()
    node = rclpy.create_node('soak')
    feeder = Feeder(node, ids)
    advice = Advice(node)
    arrivals = []
    advice.sub.callback = lambda m: (arrivals.append((time.monotonic(), m.skipped_ticks)))
    fd = Node('-p', f"aircraft_ids:=[{', '.join(ids)}]")
    rows = []
    with stopped_after(fd, node):
        wait_until(feeder.matched, 30, 'the node to subscribe', nodes=[node])
        start = time.monotonic()
        next_pose, next_height, next_report, k = start, start, start + WINDOW, 0
        print(f'{count} aircraft, poses at {rate:g} Hz, {seconds:g} s')
        print('    t s   RSS MiB   advice Hz   max gap ms   skipped   restarts')
        while time.monotonic() - start < seconds and fd.alive():
            now = time.monotonic()
            if now >= next_pose:
                t = now - start
                for n, i in enumerate(ids):
                    feeder.pose(i, flight_to_world((50.0 * t, 0.0, 20.0), 0.0,
                                                   v_offset(n, 0.5 * math.sin(0.2 * t + n))))
                k += 1
                next_pose += 1.0 / rate
            if now >= next_height:
                feeder.height('lead', 20.0)
                next_height += 0.1
            if now >= next_report:
                window = [a for a in arrivals if a[0] >= next_report - WINDOW]
                times = [a for a, _ in window]
                gaps = [b - a for a, b in zip(times, times[1:])]
                restarts = fd.output().count('panicked')
                rows.append((now - start, rss_mib(fd.proc.pid), len(window) / WINDOW,
                             max(gaps, default=math.inf), sum(s for _, s in window), restarts))
                print('{:7.0f} {:9.1f} {:11.2f} {:12.1f} {:9d} {:10d}'.format(
                    rows[-1][0], rows[-1][1], rows[-1][2], 1e3 * rows[-1][3], rows[-1][4], rows[-1][5]),
                    flush=True)
                next_report += WINDOW
            rclpy.spin_once(node, timeout_sec=0.0005)
        alive = fd.alive()
        late = [r for r in rows if r[0] > 60.0] or rows
        print(f'{k} pose sets ({k * count} poses) published in {time.monotonic() - start:.0f} s; '
              f'{len(arrivals)} advice messages ({len(arrivals) / max(1e-9, time.monotonic() - start):.2f} Hz)')
        if rows:
            print(f'RSS {rows[0][1]:.1f} MiB at {rows[0][0]:.0f} s, {late[0][1]:.1f} after the first minute, '
                  f'{rows[-1][1]:.1f} at the end; largest gap {1e3 * max(r[3] for r in rows):.1f} ms; '
                  f'restarts {rows[-1][5]}; node {"alive" if alive else "DEAD"}')
    return 0


sys.exit(main())

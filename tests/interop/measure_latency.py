#!/usr/bin/env python3
"""End-to-end latency and rate of formation_drag_node: from an rclpy pose
publish to the advice that used it arriving in rclpy, for COUNT aircraft
(default 5) in a drifting V at 20 Hz on the default configuration
(config/formation_drag.yaml, PANELS strips per wing, default 40, ground
effect), drifting by DRIFT m (default 0.5). Halfway through, every
trailer steps 0.1 span (1 m) to starboard, and the time until every
trailer's recommendation is settled again for poses after the step is
measured (with DRIFT 0, so that there is an optimum to settle on). Not a test (no timed assertions): run it
to measure.

    bash tests/interop/setup_ros_env.sh && . target/ros-venv/env.sh
    launch_scripts/netns.sh python3 tests/interop/measure_latency.py [SECONDS [COUNT [PANELS [DRIFT]]]]

Each advice's header stamp is the newest pose stamp it used; the poses are
stamped with the wall clock at publishing, so latency = arrival time −
stamp, which includes the wait for the node's next tick (up to one period),
the cycle (model and optimiser) and DDS both ways. Prints the median and
p99, the cycle times the node reported, when the first advice (and the
first with every trailer settled) arrived after the node subscribed, and the
node's core use over the run by thread: the cycle ("fd cycle" and its
pool's "fd cycle N"), the optimiser beside it ("fd optimiser", "fd
optimiser N") and the rest (DDS, tokio), from /proc's per-thread CPU times.
"""

import math
import os
import statistics
import sys
import time

import rclpy

from interop_common import wait_until
from node_common import GOOD, Advice, Feeder, Node, flight_to_world, ids_of, script_args, stopped_after, v_offset

SETTLED = (0, 1, 2)  # ok, at_bound, trust_region


def thread_cpu(pid):
    """CPU seconds (user + system) of each of the process's threads, by
    the group its name puts it in: cycle, optimiser or other."""
    tick = os.sysconf('SC_CLK_TCK')
    groups = {'cycle': 0.0, 'optimiser': 0.0, 'other': 0.0}
    for tid in os.listdir(f'/proc/{pid}/task'):
        try:
            with open(f'/proc/{pid}/task/{tid}/stat') as f:
                stat = f.read()
        except FileNotFoundError:  # the thread ended
            continue
        name = stat[stat.index('(') + 1:stat.rindex(')')]
        fields = stat[stat.rindex(')') + 2:].split()
        cpu = (int(fields[11]) + int(fields[12])) / tick  # utime, stime
        group = ('optimiser' if name.startswith('fd optimiser')
                 else 'cycle' if name.startswith('fd cycle') else 'other')
        groups[group] += cpu
    return groups


def main():
    seconds, count, panels, amplitude = script_args(30.0, 5, 40, 0.5)
    IDS = ids_of(count)
    rclpy.init()
    node = rclpy.create_node('latency')
    feeder = Feeder(node, IDS)
    advice = Advice(node)
    arrivals = []
    advice.sub.callback = lambda m: (advice.msgs.append(m), arrivals.append(time.time()))
    fd = Node('-p', f"aircraft_ids:=[{', '.join(IDS)}]", '-p', f'model.panels:={panels}')
    launched = time.monotonic()
    with stopped_after(fd, node):
        wait_until(feeder.matched, 60, 'the node to subscribe', nodes=[node])
        start = time.monotonic()
        subscribed = start - launched
        matched = None
        k = 0

        def publish():
            nonlocal k
            t = time.monotonic() - start
            for n, i in enumerate(IDS):
                x, y, z = v_offset(n, amplitude * math.sin(0.2 * t + n))
                o = (x, y + (1.0 if n and t >= seconds / 2 else 0.0), z)
                feeder.pose(i, flight_to_world((50.0 * t, 0.0, 20.0), 0.0, o))
            feeder.height('lead', 20.0)
            k += 1

        start_wall = time.time() - (time.monotonic() - start)
        cpu_before, cpu_from = thread_cpu(fd.proc.pid), time.monotonic()
        next_at = time.monotonic()
        warm_up = None
        while time.monotonic() - start < seconds:
            if time.monotonic() >= next_at:
                publish()
                next_at += 0.05
            rclpy.spin_once(node, timeout_sec=0.002)
            if matched is None and advice.sub.get_publisher_count() > 0:
                matched = time.monotonic() - start
            m = advice.last()
            if warm_up is None and m is not None and all(w.status in GOOD for w in m.wings):
                warm_up = len(advice.msgs)
        cpu_after, cpu_wall = thread_cpu(fd.proc.pid), time.monotonic() - cpu_from
        msgs = list(zip(advice.msgs, arrivals))[warm_up or 0:]
        stamp = lambda t: t.sec + t.nanosec * 1e-9
        gaps = [b - a for (_, a), (_, b) in zip(msgs, msgs[1:])]
        # The step: the first advice whose recommendation is of poses after
        # it and settled for every trailer.
        step_at = min((stamp(m.header.stamp) for m, _ in msgs
                       if stamp(m.header.stamp) >= start_wall + seconds / 2), default=None)
        settled = [a for m, a in msgs if step_at is not None and stamp(m.recommendation_stamp) >= step_at
                   and all(w.status in SETTLED for w in m.wings[1:])]
        # Every advice that modelled every aircraft, converged or not.
        lat = sorted(a - (m.header.stamp.sec + m.header.stamp.nanosec * 1e-9) for m, a in msgs
                     if all(math.isfinite(w.drag_ratio) for w in m.wings))
        cyc = sorted(m.cycle_time for m, _ in msgs)
        if not lat:
            print('no advice with every aircraft modelled')
            return 1
        p = lambda v, q: v[min(len(v) - 1, int(q * len(v)))]
        span = msgs[-1][1] - msgs[0][1] if len(msgs) > 1 else float('nan')
        first = arrivals[0] - start_wall if arrivals else float('nan')
        print(f'the node subscribed to every pose {subscribed:.2f} s after its start; its advice publisher '
              f'matched {matched if matched is not None else float("nan"):.2f} s after that')
        print(f'first advice {first:.2f} s after the node subscribed, '
              f'first with every trailer settled {arrivals[warm_up - 1] - start_wall if warm_up else float("nan"):.2f} s')
        print(f'{len(lat)} advice messages over the {span:.1f} s after the first settled one '
              f'({(len(msgs) - 1) / span:.2f} Hz) from {k} pose sets')
        print(f'latency pose publish -> advice arrival: median {1e3 * statistics.median(lat):.1f} ms, '
              f'p99 {1e3 * p(lat, 0.99):.1f} ms, max {1e3 * lat[-1]:.1f} ms')
        print(f'cycle time: median {1e3 * statistics.median(cyc):.1f} ms, p99 {1e3 * p(cyc, 0.99):.1f} ms')
        ages = sorted(m.recommendation_age for m, _ in msgs if math.isfinite(m.recommendation_age))
        if ages:
            print(f'recommendation age: median {1e3 * statistics.median(ages):.1f} ms, '
                  f'p90 {1e3 * p(ages, 0.90):.1f} ms, p99 {1e3 * p(ages, 0.99):.1f} ms')
        print(f'largest gap between advice messages {1e3 * max(gaps, default=0):.1f} ms, '
              f'skipped ticks {sum(m.skipped_ticks for m, _ in msgs)}')
        if settled:
            print(f'settled {settled[0] - step_at:.2f} s after a 0.1-span step')
        else:
            print('not settled after the step')
        used = {g: (cpu_after[g] - cpu_before[g]) / cpu_wall for g in cpu_after}
        print(f'cores used over {cpu_wall:.1f} s (of {os.cpu_count()}): cycle {used["cycle"]:.2f}, '
              f'optimiser {used["optimiser"]:.2f}, other {used["other"]:.2f}')
        with open(f'/proc/{fd.proc.pid}/status') as f:
            hwm = next((line.split()[1] for line in f if line.startswith('VmHWM')), '?')
        print(f'node peak RSS {int(hwm) / 1024:.0f} MiB' if hwm != '?' else 'node peak RSS unknown')
    return 0


sys.exit(main())

#!/usr/bin/env python3
"""/diagnostics as diagnostic_updater publishes them, from two instances in
one graph.

Two nodes follow one sim clock (/clock from 1000 s in steps of 0.05 s, the
next step once both have cycled on the last) and the same two aircraft's
poses, cycling at 20 Hz: `-r __node:=fd_a` with
the default period (diagnostic_updater.period 1 s), `-r __node:=fd_b` with
0.5 s (and its advice on a topic of its own). What /diagnostics must carry:
- each status named `<the node's name after remapping>: <task>`, so the
  two instances are told apart: fd_a's and fd_b's `cycle`, `lead inputs`,
  `left1 inputs`, none under the default name;
- hardware_id the aircraft's id (the cycle's: the leader's);
- one message per period of sim time, not one per cycle: stamped with the
  sim clock of the cycle that published it, on the period's boundaries,
  exactly one period apart (6 s: 6 from fd_a, 12 from fd_b), while the
  advice comes every cycle (120).

fd_b starts only once this test's participant has matched fd_a's pose
readers. Started within a few milliseconds of each other, the two nodes
were now and then never matched by this already running Fast DDS
participant (8 of about 30 runs on Kilted; CI saw it on Jazzy too): a wire
capture showed it acknowledging every SEDP sample of both and matching no
endpoint of either, for as long as the test waited, while a Fast DDS
participant created after the failure saw both nodes and all their
endpoints within 4 s. Staggered, 0 of 30 runs failed on Kilted, 0 of 12 on
Jazzy. docs/ros_package.md lists this under known
issues; what this test checks is the diagnostics, not that race.
"""

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import QoSProfile, ReliabilityPolicy

from interop_common import check, run, wait_until
from node_common import GOOD, Advice, Feeder, Node, StepClock, flight_to_world, stopped_after

IDS = ['lead', 'left1']
STEP_NS = 50_000_000
PERIODS = {'fd_a': 1.0, 'fd_b': 0.5}


def secs(stamp):
    return stamp.sec + stamp.nanosec * 1e-9


def test():
    rclpy.init()
    node = rclpy.create_node('diagnostics_test')
    feeder = Feeder(node, IDS)
    advice = {'fd_a': Advice(node), 'fd_b': Advice(node, 'drag_advice_b')}
    diags = []
    node.create_subscription(DiagnosticArray, '/diagnostics', diags.append,
                             QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
    common = ['-p', 'aircraft_ids:=[lead, left1]', '-p', 'model.panels:=12', '-p', 'rate_hz:=20.0',
              '-p', 'use_sim_time:=true', '-p', 'publish_markers:=false']
    a = Node('-r', '__node:=fd_a', *common)
    b = None
    world = {'lead': (0.0, 0.0, 50.0), 'left1': flight_to_world((0.0, 0.0, 50.0), 0.0, (11.0, -8.0, 0.0))}
    steps = StepClock(node, feeder, world, STEP_NS)

    def subscriptions():
        return (f'subscriptions: { {t: p.get_subscription_count() for t, p in feeder.pose_pub.items()} }, '
                f'clock {steps.pub.get_subscription_count()}; nodes seen: {node.get_node_names()}; '
                f'fd_a:\n{a.output()}' + (f'\nfd_b:\n{b.output()}' if b else ''))

    def matched(count):
        return (all(p.get_subscription_count() >= count for p in feeder.pose_pub.values())
                and steps.pub.get_subscription_count() >= count)

    def tick():
        """The next clock step; waits until both nodes cycled on it."""
        before = {n: len(x.msgs) for n, x in advice.items()}
        stamp = steps.step(node, lambda: all(len(x.msgs) > before[n] for n, x in advice.items()),
                           'both nodes to cycle on the next clock step',
                           lambda: f'advice {before} then { {n: len(x.msgs) for n, x in advice.items()} }; '
                                   f'fd_a:\n{a.output()}\nfd_b:\n{b.output()}')
        return secs(stamp)

    try:
        with stopped_after(a, node):
            wait_until(lambda: matched(1), 30, 'fd_a to subscribe to the poses and /clock', nodes=[node],
                       describe=subscriptions)
            b = Node('-r', '__node:=fd_b', *common, '-p', 'diagnostic_updater.period:=0.5',
                     '-p', 'topics.advice:=drag_advice_b', '-p', 'topics.drag_ratio:=drag_ratio_b',
                     '-p', 'topics.recommended_offset:=recommended_offset_b',
                     '-p', 'topics.formation_setpoint:=formation_setpoint_b')
            wait_until(lambda: matched(2), 30, 'both nodes to subscribe to the poses and /clock', nodes=[node],
                       describe=subscriptions)

            steps.warm_up(node, lambda: all(x.last() is not None and all(w.status in GOOD for w in x.last().wings)
                                            for x in advice.values()),
                          'advice from both nodes on sim time', describe=advice['fd_a'].describe)
            t0 = tick()
            start = len(advice['fd_a'].msgs)
            for _ in range(120):   # 6 s of sim time, one cycle per step
                t1 = tick()
            wait_until(lambda: any(secs(d.header.stamp) >= t1 - 0.5 for d in diags), 30,
                       'the last /diagnostics', nodes=[node])
            check(len(advice['fd_a'].msgs) - start == 120, 'fd_a did not cycle once per clock step')

            by_node = {}
            for d in diags:
                names = {s.name.split(': ', 1)[0] for s in d.status}
                check(len(names) == 1, f'one message, several nodes: {[s.name for s in d.status]}')
                by_node.setdefault(names.pop(), []).append(d)
            check(sorted(by_node) == ['fd_a', 'fd_b'], f'/diagnostics from {sorted(by_node)}, want fd_a and fd_b')
            for name, period in PERIODS.items():
                msgs = [d for d in by_node[name] if t0 < secs(d.header.stamp) <= t1 + 1e-9]
                tasks = {s.name: s.hardware_id for s in msgs[-1].status}
                want = {f'{name}: cycle': 'lead', f'{name}: lead inputs': 'lead', f'{name}: left1 inputs': 'left1'}
                check(tasks == want, f'{name}: statuses (name: hardware_id) {tasks}, want {want}')
                stamps = [secs(d.header.stamp) for d in msgs]
                gaps = [y - x for x, y in zip(stamps, stamps[1:])]
                check(all(abs(g - period) < 1e-6 for g in gaps),
                      f'{name}: /diagnostics at {stamps} (sim s), want one every {period} s')
                check(all(abs(s / period - round(s / period)) < 1e-6 for s in stamps),
                      f'{name}: /diagnostics at {stamps}: not on the boundaries of {period} s')
                check(len(msgs) == round(6 / period), f'{name}: {len(msgs)} messages in 6 s at one per {period} s')
            check(b.alive(), f'fd_b died:\n{b.output()}')
    finally:
        code = b.stop() if b else 0
    check(code == 0, f'fd_b exited with {code} on SIGINT:\n{b.output()}')


run(test)

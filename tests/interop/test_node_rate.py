#!/usr/bin/env python3
"""The node holds its rate whatever the optimiser does (the margins are
wide: these machines are noisy; the figures belong to measure_latency.py):

1. the shipped configuration (5 aircraft × 40 strips at 20 Hz): drag ratios
   at ≥ 0.75 × rate_hz and no gap over 0.5 s between advice messages;
2. an optimisation made slow on purpose (3 aircraft × 240 strips, whose
   every optimiser step takes several periods): the ratios keep coming at
   ≥ 0.75 × rate_hz while the recommendation is older than a period, and
   they are the library's (`formation-drag solve` on the advice's model);
3. ten aircraft in a V 8 m apart per rank, the outer ranks beyond
   dy_range (the formation that once got no advice at all): every aircraft
   gets its ratio and every trailer a recommendation, the outer ones
   advised back towards their range.
"""

import contextlib
import math

import rclpy
from std_msgs.msg import Float64

from interop_common import check, run, wait_until
from node_common import GOOD, STATUS, Advice, Feeder, Node, close, flight_to_world, ids_of, library, scene_yaml, v_offset

LEAD = (0.0, 0.0, 60.0)
HEIGHT = 20.0


@contextlib.contextmanager
def running(fd):
    """Runs the block, then stops `fd` (a Node); if the block passed,
    checks that the node exited cleanly."""
    try:
        yield
    finally:
        code = fd.stop()
    check(code == 0, f'the node exited with {code} on SIGINT:\n{fd.output()}')


def v_offsets(ids, lateral=8.0):
    return {i: v_offset(n, lateral=lateral) for n, i in enumerate(ids)}


def feed_all(feeder, offsets):
    for i, o in offsets.items():
        feeder.pose(i, flight_to_world(LEAD, 0.0, o))
    feeder.height('lead', HEIGHT)


def watch(node, feeder, advice, offsets, seconds, rate):
    """Feeds the poses at 20 Hz for `seconds` after the first advice with
    every ratio; returns the advice received then and their arrival
    times (node clock, s)."""
    arrivals = []
    advice.sub.callback = lambda m: (advice.msgs.append(m), arrivals.append(node.get_clock().now().nanoseconds * 1e-9))

    def modelled():
        feed_all(feeder, offsets)
        m = advice.last()
        return m is not None and all(math.isfinite(w.drag_ratio) for w in m.wings)
    wait_until(modelled, 90, 'an advice with every drag ratio', nodes=[node], describe=advice.describe)
    first = len(advice.msgs)
    t0 = node.get_clock().now().nanoseconds * 1e-9
    next_feed = t0

    def done():
        nonlocal next_feed
        t = node.get_clock().now().nanoseconds * 1e-9
        if t >= next_feed:
            feed_all(feeder, offsets)
            next_feed += 0.05
        return t - t0 >= seconds
    wait_until(done, seconds + 30, f'{seconds} s of advice', nodes=[node])
    msgs, times = advice.msgs[first:], arrivals[first:]
    check(len(msgs) >= 0.75 * rate * seconds,
          f'{len(msgs)} advice messages in {seconds} s at rate_hz {rate} (want ≥ {0.75 * rate * seconds:.0f})')
    gaps = [b - a for a, b in zip(times, times[1:])]
    check(max(gaps, default=0.0) <= 0.5, f'a gap of {max(gaps):.3f} s between advice messages')
    check(all(math.isfinite(w.drag_ratio) for m in msgs for w in m.wings), 'an advice without every ratio')
    return msgs


def shipped(node):
    ids = ids_of(5)
    feeder, advice = Feeder(node, ids), Advice(node)
    ratios = []
    node.create_subscription(Float64, 'left1/drag_ratio', ratios.append, 10)
    fd = Node('-p', 'stale_timeout_s:=1.0')
    with running(fd):
        wait_until(feeder.matched, 30, 'the node to subscribe', nodes=[node])
        msgs = watch(node, feeder, advice, v_offsets(ids), 5.0, 20.0)
        check(len(ratios) >= 0.75 * 20 * 5, f'{len(ratios)} left1/drag_ratio messages in 5 s')
        print(f'shipped: {len(msgs)} advice messages in 5 s, skipped ticks {sum(m.skipped_ticks for m in msgs)}')


def slow_optimiser(node):
    ids = ids_of(3)
    offsets = {'lead': (0.0, 0.0, 0.0), 'left1': (11.0, -8.0, 0.0), 'right1': (11.0, 8.5, -0.3)}
    feeder, advice = Feeder(node, ids), Advice(node)
    fd = Node('-p', 'aircraft_ids:=[lead, left1, right1]', '-p', 'model.panels:=240', '-p', 'rate_hz:=5.0',
              '-p', 'stale_timeout_s:=2.0', '-p', 'optimizer.iterations_per_cycle:=3')
    with running(fd):
        wait_until(feeder.matched, 30, 'the node to subscribe', nodes=[node])
        msgs = watch(node, feeder, advice, offsets, 6.0, 5.0)
        # Recommendations older than a period once the optimiser has
        # given one: it is slower than the cycles, which did not wait.
        old = [m for m in msgs if math.isfinite(m.recommendation_age) and m.recommendation_age > 0.2]
        check(old, 'the optimiser kept up with every cycle: it was not slow enough to test this')
        print(f'slow optimiser: {len(msgs)} advice messages in 6 s, {len(old)} with a recommendation older '
              f'than a period, cycle time median {sorted(m.cycle_time for m in msgs)[len(msgs) // 2]:.3f} s')
        # The ratios are the library's, on the advice's model.
        now = library('solve', scene_yaml(offsets, 240, 0.25, HEIGHT))
        for k, w in enumerate(msgs[-1].wings):
            close(w.drag_ratio, now['aircraft'][k]['cd_ratio'], 1e-6, f'{w.id} drag ratio')


def ten_aircraft(node):
    ids = ids_of(10)
    offsets = v_offsets(ids)
    feeder, advice = Feeder(node, ids), Advice(node)
    fd = Node('-p', f"aircraft_ids:=[{', '.join(ids)}]", '-p', 'model.panels:=12', '-p', 'rate_hz:=10.0',
              '-p', 'stale_timeout_s:=2.0')
    with running(fd):
        wait_until(feeder.matched, 30, 'the node to subscribe', nodes=[node])
        watch(node, feeder, advice, offsets, 3.0, 10.0)

        def advised():
            feed_all(feeder, offsets)
            m = advice.last()
            return m is not None and all(w.status in GOOD for w in m.wings)
        wait_until(advised, 60, 'every trailer advised', nodes=[node], describe=advice.describe)
        m = advice.last()
        for w in m.wings[1:]:
            check(math.isfinite(w.recommended_dy) and math.isfinite(w.recommended_dz), f'{w.id}: {w}')
        # Rank 3 and beyond sit beyond dy_range (±2 spans of 10 m): advised
        # back towards it, one trust radius (2.5 m) at a time.
        for w in m.wings[5:]:
            check(w.status == STATUS.index('trust_region') and abs(abs(w.correction_dy) - 2.5) < 1e-6,
                  f'{w.id} at dy {w.dy}: {STATUS[w.status]} correction {w.correction_dy}')
        print('ten aircraft: ' + '; '.join(f'{w.id} {STATUS[w.status]}' for w in m.wings))


def test():
    rclpy.init()
    try:
        for case in (shipped, slow_optimiser, ten_aircraft):
            node = rclpy.create_node(f'rate_test_{case.__name__}')
            try:
                case(node)
            finally:
                node.destroy_node()
    finally:
        rclpy.shutdown()


run(test)

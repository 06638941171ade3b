#!/usr/bin/env python3
"""The leader's altimeter (sensor_msgs/msg/Range) as REP 117 reads it.

Two aircraft fly fixed poses; the leader's altimeter (min_range 2 m,
max_range 100 m) reads, in turn:
- 20 m: the leader's height is 20 m;
- -inf (closer than the sensor measures): the height is clamped to
  min_range, 2 m, /diagnostics warns (WARN, naming the clamp, with
  altitude_clamped_m 2) and the log says it once, however many arrive;
- 150 m, finite above max_range: discarded and flagged (the leader's
  message names max_range and ground effect left out; height NaN);
- +inf (no return): out of ground effect, nothing refused (height NaN,
  an empty message);
- 20 m again: 20 m.
"""

import math

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.qos import QoSProfile, ReliabilityPolicy

from interop_common import check, run, wait_until
from node_common import GOOD, STATUS, Advice, Feeder, Node, flight_to_world, stopped_after, wing

IDS = ['lead', 'left1']
LEAD = (0.0, 0.0, 60.0)
MIN, MAX = 2.0, 100.0
CLAMP_LOG = 'reads -inf (closer than its sensor measures)'


def test():
    rclpy.init()
    node = rclpy.create_node('rep117_test')
    feeder = Feeder(node, IDS)
    advice = Advice(node)
    diags = []
    node.create_subscription(DiagnosticArray, '/diagnostics', diags.append,
                             QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE))
    fd = Node('-p', 'aircraft_ids:=[lead, left1]', '-p', 'model.panels:=12', '-p', 'rate_hz:=10.0',
              '-p', 'diagnostic_updater.period:=0.1')
    world = {'lead': LEAD, 'left1': flight_to_world(LEAD, 0.0, (11.0, -8.0, 0.0))}
    reading = [20.0]

    def publish():
        for i in IDS:
            feeder.pose(i, world[i])
        from sensor_msgs.msg import Range
        m = Range()
        m.header.stamp = node.get_clock().now().to_msg()
        m.header.frame_id = 'lead/altimeter'
        m.radiation_type = Range.INFRARED
        m.min_range, m.max_range, m.range = MIN, MAX, reading[0]
        feeder.range_pub['lead'].publish(m)

    def wait_for(what, cond):
        return wing(advice.wait_for(node, publish, what, cond), 'lead')

    def lead_inputs():
        for d in reversed(diags):
            for s in d.status:
                if s.name == 'formation_drag_node: lead inputs':
                    return s
        return None

    with stopped_after(fd, node):
        wait_until(feeder.matched, 30, 'the node to subscribe', nodes=[node])
        w = wait_for('the leader at 20 m', lambda m: wing(m, 'lead').height == 20.0
                     and all(x.status in GOOD for x in m.wings))

        reading[0] = -math.inf
        w = wait_for('the -inf reading clamped to min_range', lambda m: wing(m, 'lead').height == MIN)
        check(w.status == 5 and w.message == '', f'lead {w.status} {w.message!r}: a clamped height is taken')
        diags.clear()

        def clamp_said():
            publish()
            s = lead_inputs()
            return s is not None and s.level == DiagnosticStatus.WARN and 'clamped to min_range 2' in s.message
        wait_until(clamp_said, 30, '/diagnostics to warn of the clamp', nodes=[node],
                   describe=lambda: repr(lead_inputs()))
        kv = {v.key: v.value for v in lead_inputs().values}
        check(kv.get('altitude_clamped_m') == '2', f'lead inputs values {kv}')
        check(lead_inputs().hardware_id == 'lead', f'hardware_id {lead_inputs().hardware_id!r}')
        said = fd.output().count(CLAMP_LOG)
        check(said == 1, f'the clamp is logged {said} times, want once:\n{fd.output()}')

        reading[0] = 150.0
        w = wait_for('the reading above max_range discarded', lambda m: 'above max_range' in wing(m, 'lead').message)
        check('discarded' in w.message and 'ground effect left out' in w.message and math.isnan(w.height),
              f'lead {w.message!r} height {w.height}')

        reading[0] = math.inf
        w = wait_for('+inf: no return', lambda m: wing(m, 'lead').message == '' and math.isnan(wing(m, 'lead').height))
        check(w.status == 5, f'lead status {w.status} at +inf')
        check(wing(advice.last(), 'left1').status in GOOD | {STATUS.index('settling')}, advice.describe())

        reading[0] = 20.0
        wait_for('20 m again', lambda m: wing(m, 'lead').height == 20.0)
        check(fd.output().count(CLAMP_LOG) == 1, 'the clamp is logged more than once')
        check(fd.alive(), 'the node died')


run(test)

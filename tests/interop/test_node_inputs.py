#!/usr/bin/env python3
"""Bad and missing inputs are flagged, and the node keeps running.

Three aircraft fly fixed poses; then, one at a time:
- right1 stops publishing: after stale_timeout_s it is STALE, left out of
  the model (NaN ratio), and /diagnostics marks its inputs STALE, while the
  others still get advice;
- left1 publishes a NaN pose, a zero quaternion, a pose in an unknown
  frame: each is INVALID_INPUT with the reason, and the model goes on
  without it;
- the leader's altimeter reads a negative range: the leader's message says
  the altitude was refused and ground effect left out (height NaN);
and after good inputs again everything is modelled once more.
"""

import math

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import Quaternion
from rclpy.qos import QoSProfile, ReliabilityPolicy

from interop_common import check, run, wait_until
from node_common import GOOD, Advice, Feeder, Node, STATUS, flight_to_world, stopped_after, wing

IDS = ['lead', 'left1', 'right1']
OFFSETS = {'lead': (0.0, 0.0, 0.0), 'left1': (11.0, -8.0, 0.0), 'right1': (11.0, 8.0, 0.0)}
LEAD = (0.0, 0.0, 60.0)
STALE_S = 1.0


def test():
    rclpy.init()
    node = rclpy.create_node('inputs_test')
    feeder = Feeder(node, IDS)
    advice = Advice(node)
    diags = []
    node.create_subscription(DiagnosticArray, '/diagnostics', diags.append,
                             QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE))
    fd = Node('-p', 'aircraft_ids:=[lead, left1, right1]', '-p', 'model.panels:=12', '-p', 'rate_hz:=10.0',
              '-p', f'stale_timeout_s:={STALE_S}')
    world = {i: flight_to_world(LEAD, 0.0, OFFSETS[i]) for i in IDS}
    bad = {}  # aircraft -> what to publish instead of its good pose

    def publish(skip=()):
        for i in IDS:
            if i in skip:
                continue
            if i in bad:
                bad[i]()
            else:
                feeder.pose(i, world[i])
        if 'range' in bad:
            feeder.height('lead', -3.0)
        else:
            feeder.height('lead', 20.0)

    def wait_for(what, cond, skip=()):
        def ok():
            publish(skip)
            m = advice.last()
            return m is not None and cond(m)
        wait_until(ok, 30, what, nodes=[node], describe=advice.describe)
        return advice.last()

    with stopped_after(fd, node):
        wait_until(feeder.matched, 30, 'the node to subscribe', nodes=[node])
        wait_for('every aircraft modelled', lambda m: all(w.status in GOOD for w in m.wings))

        m = wait_for('right1 stale', lambda m: wing(m, 'right1').status == STATUS.index('stale'), skip=['right1'])
        check(math.isnan(wing(m, 'right1').drag_ratio), 'a stale aircraft has a drag ratio')
        check('old' in wing(m, 'right1').message, wing(m, 'right1').message)
        check(wing(m, 'left1').status in GOOD, f'left1 {advice.describe()}')

        def diag_stale():
            publish(skip=['right1'])
            return diags and any(s.hardware_id == 'right1' and s.level == DiagnosticStatus.STALE
                                 for s in diags[-1].status)
        wait_until(diag_stale, 30, '/diagnostics to mark right1 STALE', nodes=[node])

        invalid = STATUS.index('invalid_input')
        for name, publish_bad, reason in [
            ('NaN position', lambda: feeder.pose('left1', (math.nan, 0.0, 60.0)), 'not finite'),
            ('zero quaternion', lambda: feeder.pose('left1', world['left1'], quaternion=Quaternion(x=0.0, y=0.0, z=0.0, w=0.0)), 'zero length'),
            ('unknown frame', lambda: feeder.pose('left1', world['left1'], frame='map'), 'frame `map`'),
        ]:
            bad['left1'] = publish_bad
            m = wait_for(f'left1 flagged for a {name}', lambda m: wing(m, 'left1').status == invalid
                         and reason in wing(m, 'left1').message)
            # Modelled: a drag ratio, and advice that may still be settling
            # for the formation without left1 (settling, or waiting for its first).
            modelled = GOOD | {STATUS.index('settling'), STATUS.index('waiting')}
            check(wing(m, 'right1').status in modelled and wing(m, 'lead').status in GOOD
                  and math.isfinite(wing(m, 'right1').drag_ratio),
                  f'the others must still be modelled: {advice.describe()}')
            check(math.isnan(wing(m, 'left1').drag_ratio), f'{name}: left1 still modelled')
        del bad['left1']

        bad['range'] = True
        m = wait_for('the negative range refused', lambda m: 'altitude refused' in wing(m, 'lead').message)
        check('below min_range' in wing(m, 'lead').message and 'ground effect left out' in wing(m, 'lead').message,
              wing(m, 'lead').message)
        check(math.isnan(wing(m, 'lead').height), f"height {wing(m, 'lead').height}")
        del bad['range']

        m = wait_for('recovery', lambda m: all(w.status in GOOD for w in m.wings)
                     and not math.isnan(wing(m, 'lead').height))
        check(fd.alive(), 'the node died')


run(test)

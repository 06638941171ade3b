#!/usr/bin/env python3
"""Inputs valid one by one and impossible together are flagged live.

Three aircraft fly fixed poses from one rclpy publisher each; then:
- a second publisher sends left1's poses too, 3 m to the side (two
  sources for one id: they once gave a 13 km/s track and offsets between
  and beyond both, status ok): left1 is INVALID_INPUT, its message naming a
  second publisher (the node tells DDS writers apart by their GID), and
  the others are still modelled; once the second stops, left1 is modelled
  again;
- left1 rolled 180° (once modelled upright, status ok): INVALID_INPUT,
  with its bank beyond max_bank_deg;
and after good inputs again everything is modelled once more.
"""

import math

import rclpy
from geometry_msgs.msg import Quaternion

from interop_common import check, run, wait_until
from node_common import GOOD, Advice, Feeder, Node, STATUS, flight_to_world, stopped_after, wing

IDS = ['lead', 'left1', 'right1']
OFFSETS = {'lead': (0.0, 0.0, 0.0), 'left1': (11.0, -8.0, 0.0), 'right1': (11.0, 8.0, 0.0)}
LEAD = (0.0, 0.0, 60.0)


def test():
    rclpy.init()
    node = rclpy.create_node('two_sources_test')
    feeder = Feeder(node, IDS)
    second = Feeder(node, ['left1'])
    advice = Advice(node)
    fd = Node('-p', 'aircraft_ids:=[lead, left1, right1]', '-p', 'model.panels:=12', '-p', 'rate_hz:=10.0',
              '-p', 'stale_timeout_s:=1.0')
    world = {i: flight_to_world(LEAD, 0.0, OFFSETS[i]) for i in IDS}
    aside = (world['left1'][0], world['left1'][1] + 3.0, world['left1'][2])
    state = {'second': False, 'rolled': False}

    def publish():
        for i in IDS:
            if i == 'left1' and state['rolled']:
                feeder.pose(i, world[i], quaternion=Quaternion(x=1.0, y=0.0, z=0.0, w=0.0))
            else:
                feeder.pose(i, world[i])
            if i == 'left1' and state['second']:
                second.pose(i, aside)
        feeder.height('lead', 20.0)

    def wait_for(what, cond):
        return advice.wait_for(node, publish, what, cond)

    invalid = STATUS.index('invalid_input')
    modelled = GOOD | {STATUS.index('settling'), STATUS.index('waiting')}
    with stopped_after(fd, node):
        wait_until(lambda: feeder.matched() and second.matched(), 30, 'the node to subscribe', nodes=[node])
        wait_for('every aircraft modelled', lambda m: all(w.status in GOOD for w in m.wings))

        state['second'] = True
        m = wait_for('left1 flagged for two sources', lambda m: wing(m, 'left1').status == invalid
                     and 'second publisher' in wing(m, 'left1').message)
        check(math.isnan(wing(m, 'left1').drag_ratio), f'left1 still modelled: {advice.describe()}')
        check(wing(m, 'right1').status in modelled and math.isfinite(wing(m, 'right1').drag_ratio),
              f'the others must still be modelled: {advice.describe()}')
        state['second'] = False
        wait_for('left1 modelled once the second publisher stops', lambda m: wing(m, 'left1').status in GOOD)

        state['rolled'] = True
        m = wait_for('left1 flagged rolled 180°', lambda m: wing(m, 'left1').status == invalid
                     and 'max_bank_deg' in wing(m, 'left1').message)
        check(math.isnan(wing(m, 'left1').drag_ratio), f'a rolled left1 still modelled: {advice.describe()}')
        state['rolled'] = False
        wait_for('recovery', lambda m: all(w.status in GOOD for w in m.wings))
        check(fd.alive(), 'the node died')


run(test)

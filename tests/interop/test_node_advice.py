#!/usr/bin/env python3
"""rclpy poses → formation_drag_node → rclpy subscribers, over real DDS.

Three aircraft hold fixed poses in ENU `world`, flying a heading of 30°,
the leader's altimeter reading 20 m. The node's advice (decoded with the
Python bindings generated from msg/) must equal the library's answer for
the same geometry, computed here independently of the node: the offsets in
the leader's flight-path frame by Python's own trigonometry, the drag
ratios by `formation-drag solve` and the recommendation by
`formation-drag optimize` on a scene written from them. The standard-type
mirrors (<id>/drag_ratio, <id>/recommended_offset), /diagnostics and the
RViz markers must carry the same numbers.
"""

import math

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Vector3Stamped
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64
from visualization_msgs.msg import MarkerArray

from interop_common import check, run, wait_until
from node_common import GOOD, Advice, Feeder, Node, close, flight_to_world, library, scene_yaml, stopped_after, wing

IDS = ['lead', 'left1', 'right1']
OFFSETS = {'lead': (0.0, 0.0, 0.0), 'left1': (11.0, -8.2, 0.3), 'right1': (11.6, 7.9, -0.2)}
YAW = math.radians(30.0)
LEAD = (1000.0, -250.0, 120.0)
HEIGHT = 20.0
PANELS = 16


def test():
    rclpy.init()
    node = rclpy.create_node('advice_test')
    rel = QoSProfile(depth=20, reliability=ReliabilityPolicy.RELIABLE)
    feeder = Feeder(node, IDS)
    advice = Advice(node)
    ratios, offsets, diags, markers = [], [], [], []
    node.create_subscription(Float64, 'left1/drag_ratio', ratios.append, rel)
    node.create_subscription(Vector3Stamped, 'right1/recommended_offset', offsets.append, rel)
    node.create_subscription(DiagnosticArray, '/diagnostics', diags.append, rel)
    node.create_subscription(MarkerArray, 'drag_markers', markers.append, rel)
    fd = Node('-p', 'aircraft_ids:=[lead, left1, right1]', '-p', f'model.panels:={PANELS}',
              '-p', 'rate_hz:=5.0', '-p', 'stale_timeout_s:=2.0')
    with stopped_after(fd, node):
        wait_until(feeder.matched, 30, 'the node to subscribe to every pose', nodes=[node])
        world = {i: flight_to_world(LEAD, YAW, OFFSETS[i]) for i in IDS}

        def publish():
            for i in IDS:
                feeder.pose(i, world[i], YAW)
            feeder.height('lead', HEIGHT)

        def good():
            publish()
            m = advice.last()
            return m is not None and all(w.status in GOOD for w in m.wings)
        wait_until(good, 60, 'an advice with every aircraft modelled', nodes=[node], describe=advice.describe)
        msg = advice.last()
        check(fd.alive(), 'the node exited')

        now = library('solve', scene_yaml(OFFSETS, PANELS, 0.25, HEIGHT))
        opt = library('optimize', scene_yaml(OFFSETS, PANELS, 0.0, HEIGHT))
        check(msg.leader_id == 'lead' and [w.id for w in msg.wings] == IDS, f'wings {[w.id for w in msg.wings]}')
        check(msg.header.frame_id == 'lead/flight_path', msg.header.frame_id)
        for k, i in enumerate(IDS):
            w = wing(msg, i)
            for got, want, axis in zip((w.dx, w.dy, w.dz), OFFSETS[i], 'xyz'):
                close(got, want, 1e-6, f'{i} d{axis}')
            close(w.drag_ratio, now['aircraft'][k]['cd_ratio'], 1e-6, f'{i} drag ratio')
            close(w.cl, now['aircraft'][k]['cl'], 1e-6, f'{i} C_L')
            close(w.alpha_deg, now['surfaces'][k]['alpha_deg'], 1e-5, f'{i} trimmed alpha')
            close(w.height, HEIGHT + OFFSETS[i][2], 1e-6, f'{i} height')
        for t in opt['trailers']:
            w = wing(msg, t['id'])
            close(w.recommended_dy, t['recommended'][0], 1e-4, f"{t['id']} recommended dy")
            close(w.recommended_dz, t['recommended'][1], 1e-4, f"{t['id']} recommended dz")
            close(w.predicted_drag_ratio, t['cd_ratio_recommended'], 1e-6, f"{t['id']} predicted ratio")
            close(w.correction_dy, w.recommended_dy - w.dy, 1e-9, f"{t['id']} correction dy")
        close(msg.formation_drag_ratio, now['total_cd_ratio'], 1e-6, 'formation ratio')
        check(msg.cycle_time > 0, f'cycle_time {msg.cycle_time}')

        def mirrors():
            publish()
            return ratios and offsets and diags and markers
        wait_until(mirrors, 30, 'the drag ratio, offset, diagnostics and marker topics', nodes=[node])
        close(ratios[-1].data, wing(msg, 'left1').drag_ratio, 1e-6, 'left1/drag_ratio')
        close(offsets[-1].vector.y, wing(msg, 'right1').recommended_dy, 1e-4, 'right1/recommended_offset y')
        check(offsets[-1].header.frame_id == 'lead/flight_path', offsets[-1].header.frame_id)
        names = [s.name for s in diags[-1].status]
        check('formation_drag_node: cycle' in names and 'formation_drag_node: left1 inputs' in names, names)
        check(any(m.ns == 'wings' for m in markers[-1].markers), 'no wing markers')


run(test)

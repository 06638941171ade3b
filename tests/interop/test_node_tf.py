#!/usr/bin/env python3
"""tf2: poses in any frame /tf and /tf_static connect to world_frame, and
the leader's flight-path frame broadcast on /tf.

An rclpy peer publishes tf2_msgs/msg/TFMessage (built by setup_ros_env.sh
from tests/interop/tf2_msgs): on /tf_static (transient local, as tf2's
static broadcaster) earth -> lead/map (1000, 2000, 0) and earth -> left1/map
(900, 2050, 5) turned 90°, as MAVROS puts two vehicles' maps under one
earth; on /tf earth -> right1/odom (1100, 1900, 10) turned -0.4 rad, a
dynamic frame, sampled around each pose's stamp. With world_frame earth,
each aircraft's pose is published in its own frame, where Python's
trigonometry puts the V (11 m aft, 8 m out) of a leader heading 0.3 rad.
What must hold:
- every aircraft is modelled, at the offsets of the V (1e-6 m): the three
  frames were brought into earth;
- /tf carries earth -> lead/flight_path: the leader's earth position, its
  x axis aft and y starboard, stamped as the advice;
- a pose in a frame no transform reaches (`nowhere`) is refused:
  invalid_input, the advice's message and /diagnostics (ERROR) naming the
  frame; and taken again once it is in a connected frame.
"""

import math

import rclpy
from rclpy.duration import Duration
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import TransformStamped
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from tf2_msgs.msg import TFMessage

from interop_common import check, run, wait_until
from node_common import (GOOD, STATUS, Advice, Feeder, Node, flight_to_world, ns, stopped_after, wing,
                         yaw_quaternion)

IDS = ['lead', 'left1', 'right1']
LEAD_EARTH, YAW = (1050.0, 2000.0, 60.0), 0.3
OFFSETS = {'lead': (0.0, 0.0, 0.0), 'left1': (11.0, -8.0, 0.0), 'right1': (11.0, 8.0, 0.0)}
# Each aircraft's frame: its origin in earth and its turn about z.
FRAMES = {'lead': ('lead/map', (1000.0, 2000.0, 0.0), 0.0), 'left1': ('left1/map', (900.0, 2050.0, 5.0), math.pi / 2),
          'right1': ('right1/odom', (1100.0, 1900.0, 10.0), -0.4)}


def transform(parent, child, origin, yaw, stamp):
    t = TransformStamped()
    t.header.frame_id, t.child_frame_id = parent, child
    t.header.stamp = stamp
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = origin
    t.transform.rotation = yaw_quaternion(yaw)
    return t


def in_frame(aircraft, p):
    """An earth position in the aircraft's frame: R(-yaw)(p - origin)."""
    _, o, yaw = FRAMES[aircraft]
    dx, dy = p[0] - o[0], p[1] - o[1]
    c, s = math.cos(yaw), math.sin(yaw)
    return (c * dx + s * dy, -s * dx + c * dy, p[2] - o[2])


def test():
    from builtin_interfaces.msg import Time
    rclpy.init()
    node = rclpy.create_node('tf_test')
    feeder = Feeder(node, IDS)
    advice = Advice(node)
    rel = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    static = node.create_publisher(TFMessage, '/tf_static', QoSProfile(
        depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL))
    dynamic = node.create_publisher(TFMessage, '/tf', rel)
    tf_seen, diags = [], []
    node.create_subscription(TFMessage, '/tf', tf_seen.append, rel)
    node.create_subscription(DiagnosticArray, '/diagnostics', diags.append, rel)
    zero = Time(sec=0, nanosec=0)
    static.publish(TFMessage(transforms=[transform('earth', *FRAMES[i], zero) for i in ('lead', 'left1')]))
    fd = Node('-p', 'aircraft_ids:=[lead, left1, right1]', '-p', 'model.panels:=12', '-p', 'rate_hz:=10.0',
              '-p', 'world_frame:=earth', '-p', 'diagnostic_updater.period:=0.1')
    earth = {i: flight_to_world(LEAD_EARTH, YAW, OFFSETS[i]) for i in IDS}
    frame_of = {i: FRAMES[i][0] for i in IDS}

    def publish():
        now = node.get_clock().now()
        stamp = now.to_msg()
        # right1/odom sampled half a second either side of the poses' stamp.
        around = [(now + Duration(seconds=d)).to_msg() for d in (-0.5, 0.5)]
        _, o, yaw = FRAMES['right1']
        dynamic.publish(TFMessage(transforms=[transform('earth', 'right1/odom', o, yaw, s) for s in around]))
        for i in IDS:
            f = frame_of[i]
            p = in_frame(i, earth[i]) if f == FRAMES[i][0] else earth[i]
            feeder.pose(i, p, yaw=YAW - FRAMES[i][2], frame=f, stamp=stamp)
        feeder.height('lead', 20.0, stamp=stamp)

    def wait_for(what, cond):
        return advice.wait_for(node, publish, what, cond)

    def at_the_v(m):
        return all(w.status in GOOD | {STATUS.index('settling'), STATUS.index('waiting')}
                   and all(abs(a - b) < 1e-6 for a, b in zip((w.dx, w.dy, w.dz), OFFSETS[w.id])) for w in m.wings)

    with stopped_after(fd, node):
        wait_until(lambda: feeder.matched() and dynamic.get_subscription_count() > 0, 30,
                   'the node to subscribe to the poses and /tf', nodes=[node])
        m = wait_for('every aircraft at the V through its frame', at_the_v)

        def broadcast():
            publish()
            return any(t.child_frame_id == 'lead/flight_path' for msg in tf_seen for t in msg.transforms)
        wait_until(broadcast, 30, 'earth -> lead/flight_path on /tf', nodes=[node])
        t = [t for msg in tf_seen for t in msg.transforms if t.child_frame_id == 'lead/flight_path'][-1]
        check(t.header.frame_id == 'earth', f'flight_path parent {t.header.frame_id!r}')
        v = t.transform.translation
        check(all(abs(a - b) < 1e-6 for a, b in zip((v.x, v.y, v.z), LEAD_EARTH)), f'flight_path origin {v}')
        q = t.transform.rotation
        aft = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
        check(abs(math.remainder(aft - (YAW + math.pi), 2 * math.pi)) < 1e-9 and abs(q.x) < 1e-12
              and abs(q.y) < 1e-12, f'flight_path rotation {q}: x must point aft (yaw {YAW} + pi)')
        check(any(ns(t.header.stamp) == ns(a.header.stamp) for a in advice.msgs if a.header.stamp.sec),
              'the flight_path transform is not stamped as any advice')

        frame_of['right1'] = 'nowhere'
        invalid = STATUS.index('invalid_input')
        m = wait_for('right1 refused in `nowhere`', lambda m: wing(m, 'right1').status == invalid)
        w = wing(m, 'right1')
        check('frame `nowhere` to `earth`' in w.message and math.isnan(w.drag_ratio), f'right1: {w.message!r}')

        def diagnosed():
            publish()
            for d in reversed(diags):
                for s in d.status:
                    if s.name.endswith(': right1 inputs'):
                        return s.level == DiagnosticStatus.ERROR and '`nowhere`' in s.message
            return False
        wait_until(diagnosed, 30, '/diagnostics to name the frame `nowhere`', nodes=[node])

        frame_of['right1'] = FRAMES['right1'][0]
        wait_for('right1 back in right1/odom', at_the_v)
        check(fd.alive(), 'the node died')


run(test)

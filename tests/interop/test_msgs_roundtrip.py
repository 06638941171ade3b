#!/usr/bin/env python3
"""formation_drag_msgs/msg/FormationAdvice crosses DDS between two processes
with every field intact: a child process publishes one advice with two
WingAdvice entries (NaN, inf, unicode, the extremes of uint8/uint32), this
process subscribes and compares field by field.

Both sides are rclpy on Fast DDS, reliable keep-last-10. Both wait for
matching (each side's own count of matched endpoints: the subscriber tells
the publisher on its stdin when it has matched), then one sample is
published and awaited; nothing sleeps for a fixed time.
"""

import math
import subprocess
import sys
import time

from interop_common import check, fail, finish, run, wait_until

TOPIC = 'roundtrip/drag_advice'


def build_advice():
    from formation_drag_msgs.msg import FormationAdvice, WingAdvice

    m = FormationAdvice()
    m.header.stamp.sec = 1_700_000_000
    m.header.stamp.nanosec = 123_456_789
    m.header.frame_id = 'lead/flight_path'
    m.leader_id = 'lead'
    m.objective = FormationAdvice.OBJECTIVE_OWN
    lead = WingAdvice(id='lead', status=WingAdvice.STATUS_LEADER, message='',
                      drag_ratio=0.9877, cl=0.42223, alpha_deg=5.0,
                      roll_moment=-6.876e-17, height=math.nan, input_age=0.012,
                      dx=0.0, dy=0.0, dz=0.0,
                      recommended_dy=math.nan, recommended_dz=math.nan,
                      correction_dy=math.nan, correction_dz=math.nan,
                      predicted_drag_ratio=math.nan)
    left = WingAdvice(id='left1', status=WingAdvice.STATUS_AT_BOUND,
                      message='dy bound reached: −8.0 m ≤ dy, «ÿ»',
                      drag_ratio=0.8223, cl=0.42223, alpha_deg=4.686,
                      roll_moment=-5.794e-3, height=20.0, input_age=0.05,
                      dx=11.0, dy=-8.0, dz=0.25,
                      recommended_dy=-8.9, recommended_dz=-1e-300,
                      correction_dy=-0.9, correction_dz=-0.25,
                      predicted_drag_ratio=math.inf)
    m.wings = [lead, left]
    m.formation_drag_ratio = 0.8774
    m.predicted_formation_drag_ratio = -math.inf
    m.evaluations = 2**32 - 1
    m.cycle_time = 1.5e-3
    return m


def same(a, b, path='advice'):
    """Fail on the first field that differs (NaN equals NaN)."""
    if hasattr(a, 'get_fields_and_field_types'):
        check(type(a) is type(b), f'{path}: type {type(b).__name__} != {type(a).__name__}')
        for f in a.get_fields_and_field_types():
            same(getattr(a, f), getattr(b, f), f'{path}.{f}')
    elif isinstance(a, (list, tuple)):
        check(len(a) == len(b), f'{path}: {len(b)} entries, expected {len(a)}')
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f'{path}[{i}]')
    elif isinstance(a, float):
        ok = (math.isnan(a) and math.isnan(b)) or a == b
        check(ok, f'{path}: got {b!r}, expected {a!r}')
    else:
        check(a == b, f'{path}: got {b!r}, expected {a!r}')


def publisher():
    import rclpy
    from formation_drag_msgs.msg import FormationAdvice

    rclpy.init()
    node = rclpy.create_node('roundtrip_pub')
    pub = node.create_publisher(FormationAdvice, TOPIC, 10)
    waited = wait_until(lambda: pub.get_subscription_count() > 0, 20.0,
                        f'a subscription on {TOPIC}', nodes=[node])
    print(f'publisher matched after {waited:.2f} s', file=sys.stderr)
    # Publish only once the subscriber has matched us too (it says so on our
    # stdin): a reliable sample written before the reader knows the writer is
    # dropped by the reader and resent only on the next heartbeat (Fast DDS:
    # 3 s).
    check(sys.stdin.readline().strip() == 'go', 'no go from the subscriber')
    pub.publish(build_advice())
    # Stay until the subscriber has it (it closes our stdin). Not
    # wait_for_all_acked(): Fast DDS readers acknowledge on the writer's
    # periodic heartbeat, 3 s later.
    sys.stdin.read()
    node.destroy_node()
    rclpy.shutdown()


def test():
    import rclpy
    from formation_drag_msgs.msg import FormationAdvice

    rclpy.init()
    node = rclpy.create_node('roundtrip_sub')
    got = []
    sub = node.create_subscription(FormationAdvice, TOPIC, got.append, 10)
    child = subprocess.Popen([sys.executable, __file__, '--publisher'], stdin=subprocess.PIPE,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        waited = wait_until(lambda: sub.get_publisher_count() > 0, 20.0,
                            f'a matched publisher on {TOPIC}', nodes=[node],
                            describe=lambda: f'publisher process exit: {child.poll()}')
        print(f'subscriber matched after {waited:.2f} s', file=sys.stderr)
        child.stdin.write('go\n')
        child.stdin.flush()
        t0 = time.monotonic()
        wait_until(lambda: got, 30.0, f'the advice on {TOPIC}', nodes=[node],
                   describe=lambda: f'publishers on the topic: {node.count_publishers(TOPIC)}, '
                                    f'publisher process exit: {child.poll()}')
        print(f'received {time.monotonic() - t0:.3f} s after go', file=sys.stderr)
    finally:
        # communicate() closes the child's stdin: that tells it we are done.
        rc, out, err = finish(child, 30.0, 'the publisher process')
    check(rc == 0, f'publisher process failed ({rc}):\n{out}{err}')
    sys.stderr.write(''.join('publisher process: ' + l for l in (out + err).splitlines(True)))
    check(len(got) == 1, f'{len(got)} messages received, expected 1')
    same(build_advice(), got[0])
    wing = got[0].wings[1]
    check(wing.message == 'dy bound reached: −8.0 m ≤ dy, «ÿ»', f'unicode: {wing.message!r}')
    check(got[0].evaluations == 4294967295, 'uint32 max')
    print(f'received on {sub.topic_name}: {len(got[0].wings)} wings, all fields equal',
          file=sys.stderr)
    node.destroy_node()
    rclpy.shutdown()


if __name__ == '__main__':
    if sys.argv[1:] == ['--publisher']:
        run(publisher)
    run(test)

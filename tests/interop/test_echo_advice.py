#!/usr/bin/env python3
"""launch_scripts/echo_advice.py --once prints a published FormationAdvice
as `ros2 topic echo` does, then `---`, and exits 0; with --timeout and no
publisher it exits 1 saying so.

The expected text is written out literally below (block style, sequences of
messages as `- ` items at the parent's indent, '' for empty strings, .nan
for NaN): it is what rosidl_runtime_py.message_to_yaml prints for this
message.
"""

import math
import sys

import yaml

from interop_common import check, finish, run, start_script, wait_until

EXPECTED = """\
header:
  stamp:
    sec: 1700000000
    nanosec: 5
  frame_id: lead/flight_path
leader_id: lead
objective: 0
wings:
- id: lead
  status: 5
  message: ''
  drag_ratio: 0.9877
  cl: 0.42223
  alpha_deg: 5.0
  roll_moment: 0.0
  height: .nan
  input_age: 0.01
  dx: 0.0
  dy: 0.0
  dz: 0.0
  recommended_dy: .nan
  recommended_dz: .nan
  correction_dy: .nan
  correction_dz: .nan
  predicted_drag_ratio: .nan
  aileron_deg: 0.0
  total_drag_ratio: 0.99
  predicted_total_drag_ratio: 0.99
  predicted_fuel_saving: 0.01
  sweet_spot_angle: .nan
  sweet_spot_90_long: .nan
  sweet_spot_90_short: .nan
  sweet_spot_50_long: .nan
  sweet_spot_50_short: .nan
- id: left1
  status: 2
  message: 'trust region: fly 1.5 m, then re-advise'
  drag_ratio: 0.8223
  cl: 0.42223
  alpha_deg: 4.686
  roll_moment: -0.005794
  height: 20.0
  input_age: 0.05
  dx: 11.0
  dy: -8.0
  dz: 0.0
  recommended_dy: -9.5
  recommended_dz: 0.0
  correction_dy: -1.5
  correction_dz: 0.0
  predicted_drag_ratio: 0.79
  aileron_deg: 1.25
  total_drag_ratio: 0.93
  predicted_total_drag_ratio: 0.91
  predicted_fuel_saving: 0.09
  sweet_spot_angle: 0.05
  sweet_spot_90_long: 0.8
  sweet_spot_90_short: 0.4
  sweet_spot_50_long: 1.8
  sweet_spot_50_short: 0.9
formation_drag_ratio: 0.8774
predicted_formation_drag_ratio: 0.85
formation_total_drag_ratio: 0.96
predicted_formation_total_drag_ratio: 0.95
evaluations: 12
cycle_time: 0.0015
recommendation_stamp:
  sec: 1699999999
  nanosec: 500000005
recommendation_age: 0.5
skipped_ticks: 1
---
"""


def advice():
    from formation_drag_msgs.msg import FormationAdvice, WingAdvice

    m = FormationAdvice(leader_id='lead', objective=FormationAdvice.OBJECTIVE_FORMATION,
                        formation_drag_ratio=0.8774, predicted_formation_drag_ratio=0.85,
                        formation_total_drag_ratio=0.96, predicted_formation_total_drag_ratio=0.95,
                        evaluations=12, cycle_time=0.0015, recommendation_age=0.5, skipped_ticks=1)
    m.header.stamp.sec = 1700000000
    m.header.stamp.nanosec = 5
    m.recommendation_stamp.sec = 1699999999
    m.recommendation_stamp.nanosec = 500000005
    m.header.frame_id = 'lead/flight_path'
    nan = math.nan
    m.wings = [
        WingAdvice(id='lead', status=WingAdvice.STATUS_LEADER, drag_ratio=0.9877, cl=0.42223,
                   alpha_deg=5.0, height=nan, input_age=0.01, recommended_dy=nan,
                   recommended_dz=nan, correction_dy=nan, correction_dz=nan,
                   predicted_drag_ratio=nan, total_drag_ratio=0.99, predicted_total_drag_ratio=0.99,
                   predicted_fuel_saving=0.01, sweet_spot_angle=nan, sweet_spot_90_long=nan,
                   sweet_spot_90_short=nan, sweet_spot_50_long=nan, sweet_spot_50_short=nan),
        WingAdvice(id='left1', status=WingAdvice.STATUS_TRUST_REGION,
                   message='trust region: fly 1.5 m, then re-advise', drag_ratio=0.8223,
                   cl=0.42223, alpha_deg=4.686, roll_moment=-5.794e-3, height=20.0,
                   input_age=0.05, dx=11.0, dy=-8.0, recommended_dy=-9.5, correction_dy=-1.5,
                   predicted_drag_ratio=0.79, aileron_deg=1.25, total_drag_ratio=0.93,
                   predicted_total_drag_ratio=0.91, predicted_fuel_saving=0.09, sweet_spot_angle=0.05,
                   sweet_spot_90_long=0.8, sweet_spot_90_short=0.4, sweet_spot_50_long=1.8,
                   sweet_spot_50_short=0.9),
    ]
    return m


def test():
    import rclpy
    from formation_drag_msgs.msg import FormationAdvice

    rclpy.init()
    node = rclpy.create_node('advice_pub')
    pub = node.create_publisher(FormationAdvice, 'drag_advice', 10)
    msg = advice()
    echo = start_script('echo_advice.py', '--once', '--timeout', 30)
    try:
        wait_until(lambda: pub.get_subscription_count() > 0, 20.0,
                   'echo_advice.py to subscribe to /drag_advice', nodes=[node],
                   describe=lambda: f'echo exit {echo.poll()}')
        # Publish at 5 Hz until echo exits: the first sample may reach a
        # reader that has not matched us yet (it is then resent only on the
        # next heartbeat, 3 s later).
        timer = node.create_timer(0.2, lambda: pub.publish(msg))
        pub.publish(msg)
        wait_until(lambda: echo.poll() is not None, 30.0, 'echo_advice.py --once to exit',
                   nodes=[node])
        node.destroy_timer(timer)
    finally:
        rc, out, err = finish(echo, 10.0, 'echo_advice.py')
    check(rc == 0, f'echo_advice.py exited {rc}:\n{out}{err}')
    if out != EXPECTED:
        import difflib
        diff = ''.join(difflib.unified_diff(EXPECTED.splitlines(True), out.splitlines(True),
                                            'expected', 'echo_advice.py'))
        check(False, f'output differs:\n{diff}')
    doc = yaml.safe_load(out.split('---\n')[0])
    check(doc['wings'][1]['dy'] == -8.0 and math.isnan(doc['wings'][0]['height']),
          f'YAML does not load back: {doc}')
    print('echo --once output matches ros2 topic echo', file=sys.stderr)

    # No publisher on another topic: exits 1 after the timeout, saying so.
    echo = start_script('echo_advice.py', '--once', '--timeout', 1, '--topic', 'nobody')
    rc, out, err = finish(echo, 20.0, 'echo_advice.py --timeout 1')
    check(rc == 1 and out == '' and '0 message(s) on /nobody' in err,
          f'with no publisher: exit {rc}, stdout {out!r}, stderr {err!r}')

    node.destroy_node()
    rclpy.shutdown()


if __name__ == '__main__':
    run(test)

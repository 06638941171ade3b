#!/usr/bin/env python3
"""`<id>/formation_setpoint`: where a trailer is advised to fly, as a
geometry_msgs/msg/PoseStamped an autopilot can take.

Three aircraft fly fixed poses, the leader at (100, -50, 60) heading 0.6
rad (ENU yaw), the trailers well off their optimum, on a sim clock stepped
50 ms at a time (one cycle each), and fly to where they are advised after
each: the recommendation is a trust-region step (not settled) until they
are near the optimum, then settles there. For every cycle, in order:
- a trailer whose recommendation is settled (status ok or at_bound) has
  one setpoint, published with the advice: frame `world`, stamped with
  the poses it was computed for (the advice's stamp), at the world
  position of its offset (dx now, recommended dy and dz; x aft, y
  starboard, z up from the leader) by Python's trigonometry, level and
  heading with the leader;
- a trailer that is not settled (trust_region, settling, waiting) has none;
- the leader never has one;
and both kinds of cycle occur. Setpoints and advice are matched by stamp:
under load the subscription may miss an advice whose setpoint arrives.
"""

import math

import rclpy
from geometry_msgs.msg import PoseStamped
from rclpy.qos import QoSProfile, ReliabilityPolicy

from interop_common import check, run, wait_until
from node_common import STATUS, Advice, Feeder, Node, StepClock, flight_to_world, ns, stopped_after, wing

IDS = ['lead', 'left1', 'right1']
LEAD, YAW = (100.0, -50.0, 60.0), 0.6
OFFSETS = {'lead': (0.0, 0.0, 0.0), 'left1': (11.0, -13.0, 1.0), 'right1': (11.0, 13.0, -1.0)}
SETTLED = {STATUS.index('ok'), STATUS.index('at_bound')}
UNSETTLED = {STATUS.index('trust_region'), STATUS.index('settling'), STATUS.index('waiting'),
             STATUS.index('not_converged')}
CYCLES = 80



def test():
    rclpy.init()
    node = rclpy.create_node('setpoint_test')
    feeder = Feeder(node, IDS)
    advice = Advice(node)
    setpoints = {i: [] for i in IDS}
    rel = QoSProfile(depth=200, reliability=ReliabilityPolicy.RELIABLE)
    for i in IDS:
        node.create_subscription(PoseStamped, f'{i}/formation_setpoint', setpoints[i].append, rel)
    fd = Node('-p', 'aircraft_ids:=[lead, left1, right1]', '-p', 'model.panels:=12', '-p', 'rate_hz:=20.0',
              '-p', 'use_sim_time:=true', '-p', 'optimizer.iterations_per_cycle:=2')
    world = {i: flight_to_world(LEAD, YAW, OFFSETS[i]) for i in IDS}
    steps = StepClock(node, feeder, world, yaw=YAW)

    with stopped_after(fd, node):
        wait_until(lambda: feeder.matched() and steps.pub.get_subscription_count() > 0
                   and all(node.count_publishers(f'/{i}/formation_setpoint') > 0 for i in IDS), 30,
                   'the node to subscribe and advertise its setpoints', nodes=[node])
        steps.warm_up(node, lambda: advice.last() is not None, 'the first advice on sim time')
        start = len(advice.msgs)
        for _ in range(CYCLES):
            before = len(advice.msgs)
            steps.step(node, lambda: len(advice.msgs) > before, 'the cycle of the next clock step')
            # The trailers fly to where they are advised (a trust-region
            # step at a time), until the recommendation settles there.
            for i in IDS[1:]:
                w = wing(advice.last(), i)
                if math.isfinite(w.recommended_dy) and math.isfinite(w.recommended_dz):
                    world[i] = flight_to_world(LEAD, YAW, (w.dx, w.recommended_dy, w.recommended_dz))
        cycles = advice.msgs[start:]
        first = ns(cycles[0].header.stamp)
        # Per trailer, what each received advice says, by its stamp: the
        # settled ones with where they put it, the others None. (Under load
        # the subscription may miss an advice whose setpoint it receives;
        # matching by stamp, not by position in the lists, says that apart
        # from a wrong setpoint.)
        want = {i: {} for i in IDS}
        kinds = set()
        for m in cycles:
            for j, w in enumerate(m.wings):
                check(w.id == IDS[j], f'wing {j} is {w.id}')
                if j == 0 or w.status not in SETTLED:
                    kinds.add('leader' if j == 0 else 'unsettled' if w.status in UNSETTLED else 'other')
                    want[w.id][ns(m.header.stamp)] = None
                    continue
                kinds.add('settled')
                want[w.id][ns(m.header.stamp)] = flight_to_world(LEAD, YAW, (w.dx, w.recommended_dy, w.recommended_dz))

        def settled(i):
            return [t for t, p in want[i].items() if p is not None]

        def stamps(i):
            return {ns(s.header.stamp) for s in setpoints[i]}
        wait_until(lambda: all(set(settled(i)) <= stamps(i) for i in IDS), 30, 'the setpoints of the settled cycles',
                   nodes=[node], describe=lambda: '; '.join(f'{i}: {sorted(set(settled(i)) - stamps(i))} of {sorted(stamps(i))}' for i in IDS))
        check({'leader', 'settled', 'unsettled'} <= kinds,
              f"cycles seen: {kinds}; left1: {[STATUS[m.wings[1].status] for m in cycles]}")
        for i in IDS:
            got = [s for s in setpoints[i] if ns(s.header.stamp) >= first]
            for s in got:
                stamp = ns(s.header.stamp)
                if stamp not in want[i]:
                    continue   # its advice was not received: nothing to compare
                p = want[i][stamp]
                check(p is not None, f'{i}: a setpoint stamped {stamp}, whose advice was not settled')
                check(s.header.frame_id == 'world', f'{i}: frame {s.header.frame_id!r}')
                q = s.pose.position
                check(all(abs(a - b) < 1e-6 for a, b in zip((q.x, q.y, q.z), p)),
                      f'{i}: setpoint at {(q.x, q.y, q.z)}, want {p}')
                o = s.pose.orientation
                check(abs(o.x) < 1e-12 and abs(o.y) < 1e-12 and abs(o.z - math.sin(YAW / 2)) < 1e-9
                      and abs(o.w - math.cos(YAW / 2)) < 1e-9, f'{i}: orientation {o}, want yaw {YAW}')
            check(len(got) == len({ns(s.header.stamp) for s in got}), f'{i}: two setpoints of one cycle')
        check(not setpoints['lead'], f"the leader has {len(setpoints['lead'])} setpoints")
        print(f"setpoints: left1 {len(settled('left1'))}, right1 {len(settled('right1'))} of {len(cycles)} cycles")


run(test)

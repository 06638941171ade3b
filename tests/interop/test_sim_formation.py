#!/usr/bin/env python3
"""launch_scripts/sim_formation.py flies the documented V, seen by an rclpy
subscriber over DDS.

Run 1 (defaults: 5 aircraft, heading 0 = east, noise 0.05 m, drift 1 m,
best-effort QoS, --sim-time): every <id>/pose and <id>/altitude arrives;
poses are in frame `world` with the yaw quaternion of heading 0; in the
leader's flight-path frame (x aft, y starboard) left<k> is at (11k, -8k) and
right<k> at (11k, +8k) within drift + noise, so flying east left1 is NORTH of
the leader (+y world); ranges are z minus the ground (20 m for the leader);
/clock arrives and poses are stamped from it (same-step poses share the
stamp, the stamps are the sim clock's 1 s + i/rate).

Run 2 (--heading 90 --noise 0 --drift 0 --count 3 --qos reliable): flying
north, left1 is exactly 8 m WEST (-x) and 11 m SOUTH (-y) of the leader.

Run 3 (no --sim-time): stamps are the wall clock.

And, without DDS: the same --seed gives the same track, another seed another.

The subscriber exists before the simulator starts; the simulator waits for
every topic to have a subscriber (--wait-for-subscribers) before flying.
"""

import math
import sys
import time

from interop_common import LAUNCH_SCRIPTS, check, finish, run, start_script, wait_until

IDS5 = ['lead', 'left1', 'right1', 'left2', 'right2']


def nominal(aircraft_id):
    if aircraft_id == 'lead':
        return (0.0, 0.0)
    k = int(aircraft_id[-1])
    return (11.0 * k, (-8.0 if aircraft_id.startswith('left') else 8.0) * k)


class Listener:
    def __init__(self, node, ids, qos, clock=False):
        from geometry_msgs.msg import PoseStamped
        from sensor_msgs.msg import Range
        from rosgraph_msgs.msg import Clock
        from rclpy.qos import QoSProfile, ReliabilityPolicy

        self.poses = {i: [] for i in ids}
        self.ranges = {i: [] for i in ids}
        self.clocks = []
        self.subs = []
        for i in ids:
            self.subs.append(node.create_subscription(
                PoseStamped, f'{i}/pose', self.poses[i].append, qos))
            self.subs.append(node.create_subscription(
                Range, f'{i}/altitude', self.ranges[i].append, qos))
        if clock:
            self.subs.append(node.create_subscription(
                Clock, '/clock', self.clocks.append,
                QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)))

    def have(self, n):
        return all(len(v) >= n for v in self.poses.values()) and \
            all(len(v) >= n for v in self.ranges.values())

    def counts(self):
        return ', '.join(f'{i}: {len(self.poses[i])} poses/{len(self.ranges[i])} ranges'
                         for i in self.poses)


def stamp_s(stamp):
    return stamp.sec + stamp.nanosec * 1e-9


def by_stamp(msgs):
    return {(m.header.stamp.sec, m.header.stamp.nanosec): m for m in msgs}


def fly(node, listener, args, need, what):
    sim = start_script('sim_formation.py', '--wait-for-subscribers', 20, *args)
    try:
        wait_until(lambda: listener.have(need), 30.0, f'{need} poses and ranges of each aircraft '
                   f'({what})', nodes=[node],
                   describe=lambda: f'{listener.counts()}; simulator exit {sim.poll()}')
    finally:
        rc, out, err = finish(sim, 60.0, f'sim_formation.py ({what})')
    check(rc == 0, f'sim_formation.py ({what}) exited {rc}:\n{out}{err}')
    check('no subscriber' not in err, f'simulator did not see the subscriptions:\n{err}')
    return err


def relative(lead, other, heading):
    """(aft, starboard, up) of `other` from `lead` in the flight-path frame."""
    dx = other.x - lead.x
    dy = other.y - lead.y
    c, s = math.cos(heading), math.sin(heading)
    forward = dx * c + dy * s
    starboard = dx * s - dy * c
    return (-forward, starboard, other.z - lead.z)


def check_deterministic():
    """Same --seed, same positions (noise and drift included); other seed, others."""
    sys.path.insert(0, LAUNCH_SCRIPTS)
    import sim_formation

    def track(seed):
        f = sim_formation.Formation(sim_formation.parse_args(['--seed', str(seed)]))
        return [f.step(i / 20.0) for i in range(50)]

    check(track(3) == track(3), 'two runs with --seed 3 differ')
    check(track(3) != track(4), '--seed 3 and --seed 4 give the same track')


def test():
    import rclpy

    check_deterministic()
    from rclpy.qos import qos_profile_sensor_data, QoSProfile, ReliabilityPolicy

    rclpy.init()
    node = rclpy.create_node('sim_listener')

    # --- run 1: defaults, sim time -------------------------------------------
    rate = 20.0
    l1 = Listener(node, IDS5, qos_profile_sensor_data, clock=True)
    fly(node, l1, ['--sim-time', '--rtf', 4, '--cycles', 80, '--seed', 7], 20, 'run 1')
    check(len(l1.clocks) > 0, 'no /clock received')
    tol_xy = 1.0 + 2 * 4 * 0.05 + 1e-9   # drift + 4 sigma of both positions' noise
    tol_z = 0.5 + 2 * 4 * 0.05
    lead_by_stamp = by_stamp(l1.poses['lead'])
    compared = 0
    for i in IDS5:
        for m in l1.poses[i]:
            check(m.header.frame_id == 'world', f'{i}: frame_id {m.header.frame_id!r}')
            q = m.pose.orientation
            check(abs(q.x) < 1e-12 and abs(q.y) < 1e-12 and abs(q.z) < 1e-12
                  and abs(q.w - 1.0) < 1e-12, f'{i}: orientation {q} is not heading 0')
            t = stamp_s(m.header.stamp)
            step = (t - 1.0) * rate
            check(t >= 1.0 and abs(step - round(step)) < 1e-6,
                  f'{i}: stamp {t} is not the sim clock 1 s + i/{rate:g}')
            key = (m.header.stamp.sec, m.header.stamp.nanosec)
            if i == 'lead':
                # 50 m/s east from the origin at 20 m.
                p = m.pose.position
                check(abs(p.x - 50.0 * (t - 1.0)) < 0.3 and abs(p.y) < 0.3 and abs(p.z - 20) < 0.3,
                      f'lead at ({p.x:.2f}, {p.y:.2f}, {p.z:.2f}) at t={t - 1.0:.2f} s')
                continue
            if key not in lead_by_stamp:
                continue
            aft, stb, up = relative(lead_by_stamp[key].pose.position, m.pose.position, 0.0)
            na, ns = nominal(i)
            check(abs(aft - na) < tol_xy and abs(stb - ns) < tol_xy and abs(up) < tol_z,
                  f'{i}: offset (aft {aft:.2f}, starboard {stb:.2f}, up {up:.2f}), '
                  f'expected ({na}, {ns}, 0) +- {tol_xy:.1f}')
            compared += 1
        for r in l1.ranges[i]:
            check(r.min_range == 0.0 and r.max_range == 1000.0, f'{i}: range limits')
            check(abs(r.range - 20.0) < tol_z + 0.3, f'{i}: range {r.range:.2f}, expected ~20')
    check(compared >= 40, f'only {compared} same-stamp trailer/leader pairs compared')
    # Flying east, left is north.
    m = l1.poses['left1'][-1]
    lead = lead_by_stamp.get((m.header.stamp.sec, m.header.stamp.nanosec))
    if lead is not None:
        check(m.pose.position.y - lead.pose.position.y > 6.0, 'flying east, left1 is not north')
    print(f'run 1: {l1.counts()}; {len(l1.clocks)} clocks; {compared} offsets checked',
          file=sys.stderr)

    # --- run 2: heading north, exact geometry --------------------------------
    reliable = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    node2 = rclpy.create_node('sim_listener2', namespace='north')
    l2 = Listener(node2, ['lead', 'left1', 'right1'], reliable)
    fly(node2, l2, ['--namespace', 'north', '--heading', 90, '--noise', 0, '--drift', 0,
                    '--count', 3, '--qos', 'reliable', '--sim-time', '--rtf', 4,
                    '--cycles', 10], 10, 'run 2')
    # 10 cycles = the reliable writers' keep-last depth: none can be lost even
    # if a reader matches late (then they come on the next heartbeat).
    check(all(len(l2.poses[i]) == 10 and len(l2.ranges[i]) == 10 for i in l2.poses),
          f'reliable run lost samples: {l2.counts()}')
    for k in range(10):
        lead = l2.poses['lead'][k].pose.position
        left = l2.poses['left1'][k].pose.position
        right = l2.poses['right1'][k].pose.position
        check(abs(left.x - (lead.x - 8.0)) < 1e-9 and abs(left.y - (lead.y - 11.0)) < 1e-9,
              f'flying north, left1 - lead = ({left.x - lead.x:.3f}, {left.y - lead.y:.3f}), '
              'expected (-8, -11): 8 m west, 11 m south')
        check(abs(right.x - (lead.x + 8.0)) < 1e-9 and abs(right.y - (lead.y - 11.0)) < 1e-9,
              f'flying north, right1 - lead = ({right.x - lead.x:.3f}, {right.y - lead.y:.3f})')
        check(abs(lead.y - 50.0 * k / rate) < 1e-9 and abs(lead.x) < 1e-9, 'lead track north')
        q = l2.poses['lead'][k].pose.orientation
        check(abs(q.z - math.sin(math.pi / 4)) < 1e-12 and abs(q.w - math.cos(math.pi / 4)) < 1e-12,
              f'orientation {q} is not yaw 90 deg')
        check(abs(l2.ranges['left1'][k].range - 20.0) < 1e-9, 'range without noise')
    check(l2.subs[0].topic_name == '/north/lead/pose', l2.subs[0].topic_name)
    print(f'run 2: {l2.counts()}', file=sys.stderr)

    # --- run 3: wall-clock stamps ----------------------------------------------
    node3 = rclpy.create_node('sim_listener3', namespace='wall')
    l3 = Listener(node3, ['lead'], qos_profile_sensor_data)
    before = time.time()
    fly(node3, l3, ['--namespace', 'wall', '--count', 1, '--cycles', 10, '--rate', 50], 3,
        'run 3')
    after = time.time()
    for m in l3.poses['lead']:
        t = stamp_s(m.header.stamp)
        check(before - 1 <= t <= after + 1, f'stamp {t} is not wall time in [{before}, {after}]')
    print(f'run 3: {l3.counts()}', file=sys.stderr)

    rclpy.shutdown()


if __name__ == '__main__':
    run(test)

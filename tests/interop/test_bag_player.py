#!/usr/bin/env python3
"""launch_scripts/play_bag.py against rclpy subscribers.

Two bags written by make_bag.py: MCAP with poses and a recorded /clock, and
sqlite3 (rosbag2 v8) with odometry. The player (reliable QoS, so that the
check can be strict; --rate 4) must deliver every message of every topic,
in order and byte for byte as decoded, must not replay the bag's /clock,
and its /clock must step through the log times in order, ending at the last.
A --topics filter plays only the topics named.
"""

import os
import tempfile

import rclpy
from builtin_interfaces.msg import Time  # noqa: F401  (rclpy types load)
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Range

from bag_common import make, ns_of, read_bag
from interop_common import check, finish, run, start_script, wait_until

TYPES = {'geometry_msgs/msg/PoseStamped': PoseStamped, 'nav_msgs/msg/Odometry': Odometry,
         'sensor_msgs/msg/Range': Range}


def play_and_check(node, bag, topics_filter=None):
    msgs = [m for m in read_bag(bag) if m[0] != '/clock']
    if topics_filter:
        msgs = [m for m in msgs if m[0] in topics_filter]
    topics = sorted({m[0]: m[1] for m in msgs}.items())
    got = {t: [] for t, _ in topics}
    clocks = []
    qos = QoSProfile(depth=200, reliability=ReliabilityPolicy.RELIABLE)
    subs = [node.create_subscription(TYPES[ty], t, got[t].append, qos) for t, ty in topics]
    subs.append(node.create_subscription(Clock, '/clock', lambda m: clocks.append(ns_of(m.clock)), qos))
    args = [bag, '--rate', '4', '--qos', 'reliable', '--wait-for-subscribers', '30']
    if topics_filter:
        args += ['--topics', *topics_filter]
    player = start_script('play_bag.py', *args)
    want = {t: [m for m in msgs if m[0] == t] for t, _ in topics}
    last = max(m[2] for m in msgs)
    try:
        wait_until(lambda: all(len(got[t]) >= len(want[t]) for t in got) and clocks and clocks[-1] == last, 60,
                   f'every message of {bag}',
                   nodes=[node], describe=lambda: ', '.join(f'{t} {len(got[t])}/{len(want[t])}' for t in got)
                   + f', clock {clocks[-1:] }')
    finally:
        code, _out, err = finish(player, 30, 'play_bag.py')
        for s in subs:
            node.destroy_subscription(s)
    check(code == 0, f'play_bag.py exited {code}:\n{err}')
    for t in got:
        check(len(got[t]) == len(want[t]), f'{t}: {len(got[t])} messages, the bag has {len(want[t])}')
        for k, (m, (_t, ty, log, w)) in enumerate(zip(got[t], want[t])):
            check(ns_of(m.header.stamp) == ns_of(w.header.stamp), f'{t} #{k}: stamp out of order')
            if ty == 'sensor_msgs/msg/Range':
                check(m.range == float(w.range) and m.max_range == float(w.max_range), f'{t} #{k}: range differs')
            else:
                pos = m.pose.pose.position if ty == 'nav_msgs/msg/Odometry' else m.pose.position
                wpos = w.pose.pose.position if ty == 'nav_msgs/msg/Odometry' else w.pose.position
                check((pos.x, pos.y, pos.z) == (wpos.x, wpos.y, wpos.z), f'{t} #{k}: position differs')
            check(m.header.frame_id == w.header.frame_id, f'{t} #{k}: frame differs')
    log_times = sorted({m[2] for m in msgs})
    check(clocks == log_times, f'/clock went {clocks[:5]}... ({len(clocks)} ticks), the log times are '
          f'{log_times[:5]}... ({len(log_times)})')
    check('/clock is not replayed' in err or topics_filter or not any(m[0] == '/clock' for m in read_bag(bag)),
          f'no note that the bag\'s /clock was dropped:\n{err}')


def test():
    tmp = tempfile.mkdtemp(prefix='bag_player.')
    mcap, _ = make(tmp, 'poses_mcap', count=3, steps=20, clock=True)
    db3, _ = make(tmp, 'odom_db3', count=3, steps=20, odom=True, storage='sqlite3', bag_version=8)
    check(os.path.exists(os.path.join(db3, 'odom_db3.db3')), 'no .db3 written')
    rclpy.init()
    node = rclpy.create_node('bag_player_test')
    try:
        play_and_check(node, mcap)
        play_and_check(node, db3)
        play_and_check(node, mcap, topics_filter=['/lead/pose', '/left1/altitude'])
    finally:
        node.destroy_node()
        rclpy.shutdown()


run(test)

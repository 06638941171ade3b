#!/usr/bin/env python3
"""Play a rosbag2 bag over DDS with rclpy, publishing /clock: a stand-in
for `ros2 bag play --clock` (ros2cli is not installable from PyPI).

  python3 launch_scripts/play_bag.py BAG [--rate F] [--topics T ...]
          [--wait-for-subscribers S] [--qos best_effort|reliable] [--quiet]

BAG is a rosbag2 directory (metadata.yaml + .mcap or .db3), read with the
`rosbags` package using the bag's own message definitions. Every message
is published on its topic with its recorded type (the rclpy class of that
type name, e.g. geometry_msgs.msg.PoseStamped, must be importable) as the
recorded CDR bytes, untouched (rclpy publishes serialized bytes with
Publisher.publish(bytes)). A topic whose type has no rclpy class is
skipped with a note.

Time. The clock is the messages' log (receive) times. Messages are grouped
in slots of equal log time; for each slot, in log-time order, the player
publishes the slot's messages, then /clock = that time, so a node under
use_sim_time has the inputs before the clock tick that may trigger its
cycle. Slots are paced at the recorded intervals divided by --rate
(default 1; 0 = as fast as possible). /clock (rosgraph_msgs/msg/Clock) is
reliable, keep last 100 (it matches best-effort and reliable readers); a
/clock topic recorded in the bag is not replayed (the player's clock
replaces it). With --clock-lead S the player first publishes /clock = the
first log time minus S, before any message: a node then has a clock when
the first inputs arrive (a node whose clock is unset may judge them to be
from the future). Default 0: the first tick is the first slot's.

QoS of the data topics: --qos best_effort (default; the sensor-data
profile: best effort, keep last 5, volatile) or reliable (keep last 100).

--wait-for-subscribers S: before playing, wait up to S seconds until every
topic to be played, and /clock, has a subscriber (then play anyway, with
a note). That the player's writers see the readers does not mean the
readers see the writers yet: a best-effort reader drops what comes before,
a reliable one gets it on the writer's next heartbeat (3 s in Fast DDS).
--wait-acked S (with --qos reliable and reliable readers): after the first
slot's messages, wait up to S seconds until every reader has acknowledged
them, before that slot's /clock tick; the readers are then matched for
good, and no later slot waits.

Lockstep (--lockstep TOPIC --lockstep-rate HZ): after each /clock tick
that makes a node of that rate cycle (the node's rule: a cycle at t if
t >= last + 1/HZ, last being the previous cycle's time rounded down to a
multiple of 1/HZ), wait until one more message has arrived on TOPIC
(type --lockstep-type, default formation_drag_msgs/msg/FormationAdvice)
before going on, so that a slow node misses no cycle and sees no inputs
of a later slot; the tick is repeated every 0.25 s until then (a
best-effort reader that had not matched the writer yet drops it for good;
the same time again does not make a node cycle twice). In lockstep a slot's messages go out as soon as the
previous cycle's output is in, and its clock tick one recorded interval
(divided by --rate) later.

Exit status 0 when everything was played; 1 on an unreadable bag or a
lockstep timeout (--lockstep-timeout, default 30 s).
"""

import argparse
import importlib
import signal
import sys
import time
from itertools import groupby
from pathlib import Path


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument('bag', help='rosbag2 directory')
    p.add_argument('--rate', type=float, default=1.0, help='playback speed factor (default 1; 0: no pacing)')
    p.add_argument('--topics', nargs='+', default=None, metavar='TOPIC', help='play only these topics')
    p.add_argument('--qos', choices=('best_effort', 'reliable'), default='best_effort')
    p.add_argument('--wait-for-subscribers', type=float, default=0.0, metavar='SECONDS')
    p.add_argument('--clock-lead', type=float, default=0.0, metavar='SECONDS',
                   help='first publish /clock = first log time - SECONDS (default 0: no extra tick)')
    p.add_argument('--lockstep', metavar='TOPIC', help='wait for one message on TOPIC after each cycle tick')
    p.add_argument('--lockstep-rate', type=float, metavar='HZ', help="the node's rate_hz (with --lockstep)")
    p.add_argument('--lockstep-type', default='formation_drag_msgs/msg/FormationAdvice')
    p.add_argument('--lockstep-timeout', type=float, default=30.0, metavar='SECONDS')
    p.add_argument('--wait-acked', type=float, default=0.0, metavar='SECONDS',
                   help='with --qos reliable: before the first /clock tick of the data, wait up to SECONDS '
                        'until every reader has acknowledged the first slot (default 0: do not wait)')
    p.add_argument('--quiet', action='store_true', help='no summary on stderr')
    a = p.parse_args(argv)
    if a.rate < 0:
        p.error('--rate must be >= 0')
    if a.lockstep and not (a.lockstep_rate and a.lockstep_rate > 0):
        p.error('--lockstep needs a positive --lockstep-rate')
    if a.wait_acked > 0 and a.qos != 'reliable':
        p.error('--wait-acked needs --qos reliable')
    return a


def message_class(type_name):
    """'geometry_msgs/msg/PoseStamped' -> geometry_msgs.msg.PoseStamped."""
    parts = type_name.split('/')
    if len(parts) == 2:
        parts = [parts[0], 'msg', parts[1]]
    if len(parts) != 3:
        raise ImportError(f'not a message type name: {type_name}')
    module = importlib.import_module(f'{parts[0]}.{parts[1]}')
    return getattr(module, parts[2])


def read_bag(path, topics):
    """([(log_ns, topic, type, raw)] in log-time order, {topic: type})."""
    from rosbags.highlevel import AnyReader
    with AnyReader([Path(path)]) as reader:
        conns = [c for c in reader.connections if topics is None or c.topic in topics]
        types = {c.topic: c.msgtype for c in conns}
        msgs = [(t, c.topic, c.msgtype, bytes(raw)) for c, t, raw in reader.messages(connections=conns)] \
            if conns else []
    msgs.sort(key=lambda m: m[0])   # stable: equal log times keep the bag's order
    return msgs, types


def to_time(ns):
    from builtin_interfaces.msg import Time
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    say = (lambda *_: None) if a.quiet else (lambda m: print(f'play_bag: {m}', file=sys.stderr, flush=True))
    try:
        msgs, types = read_bag(a.bag, set(a.topics) if a.topics else None)
    except Exception as e:  # rosbags raises several kinds; name the bag and the reason
        print(f'play_bag: cannot read {a.bag}: {type(e).__name__}: {e}', file=sys.stderr)
        return 1
    if a.topics:
        for t in a.topics:
            if t not in types:
                say(f'no topic {t} in the bag')
    if '/clock' in types:
        say('the bag\'s /clock is not replayed: the player publishes its own from the log times')
        types.pop('/clock')
        msgs = [m for m in msgs if m[1] != '/clock']

    import rclpy
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
    from rosgraph_msgs.msg import Clock

    classes = {}
    for topic, ty in sorted(types.items()):
        try:
            classes[topic] = message_class(ty)
        except (ImportError, AttributeError) as e:
            say(f'skipping {topic}: no rclpy class for {ty} ({e})')
    msgs = [m for m in msgs if m[1] in classes]

    rclpy.init(args=None)
    node = rclpy.create_node('play_bag')
    if a.qos == 'best_effort':
        qos = qos_profile_sensor_data
    else:
        qos = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=100,
                         durability=DurabilityPolicy.VOLATILE)
    pubs = {t: node.create_publisher(cls, t, qos) for t, cls in classes.items()}
    # Keep last 100, not 1: a tick written before a reliable reader has
    # matched this writer is resent from the history on the next heartbeat,
    # so a deeper history loses no tick.
    clock_pub = node.create_publisher(Clock, '/clock', QoSProfile(
        reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=100))
    step = {'n': 0}
    step_sub = None
    if a.lockstep:
        step_cls = message_class(a.lockstep_type)
        step_sub = node.create_subscription(
            step_cls, a.lockstep, lambda _m: step.__setitem__('n', step['n'] + 1),
            QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=100))

    stopping = []
    signal.signal(signal.SIGTERM, lambda *_: stopping.append(1))
    published = 0
    code = 0
    try:
        if a.wait_for_subscribers > 0:
            writers = list(pubs.values()) + [clock_pub]
            deadline = time.monotonic() + a.wait_for_subscribers

            def missing():
                m = [w.topic_name for w in writers if w.get_subscription_count() == 0]
                if step_sub is not None and step_sub.get_publisher_count() == 0:
                    m.append(f'{a.lockstep} (no publisher)')
                return m
            while missing() and not stopping:
                if time.monotonic() > deadline:
                    say(f'no subscriber after {a.wait_for_subscribers:g} s on {", ".join(missing())}; '
                        'playing anyway')
                    break
                rclpy.spin_once(node, timeout_sec=0.05)

        slots = [(t, list(g)) for t, g in groupby(msgs, key=lambda m: m[0])]
        say(f'{a.bag}: {len(msgs)} messages on {len(pubs)} topics in {len(slots)} slots'
            f'{f" over {(slots[-1][0] - slots[0][0]) * 1e-9:.3f} s" if slots else ""}, rate {a.rate:g}')
        period = int(round(1e9 / a.lockstep_rate)) if a.lockstep else None
        last_tick = None

        def tick(ns):
            """Publish /clock = ns; in lockstep, wait for the cycle it causes."""
            nonlocal last_tick
            clock_pub.publish(Clock(clock=to_time(ns)))
            if period is None:
                return
            due = last_tick is None or ns >= last_tick + period or ns < last_tick
            if not due:
                return
            last_tick = ns - ns % period
            want = step['n'] + 1
            start = time.monotonic()
            again = start + 0.25
            while step['n'] < want:
                if stopping:
                    return
                now = time.monotonic()
                if now > start + a.lockstep_timeout:
                    raise TimeoutError(f'no message on {a.lockstep} within {a.lockstep_timeout:g} s of '
                                       f'/clock {ns * 1e-9:.3f} s')
                if now > again:
                    # A best-effort reader that had not yet matched this
                    # writer dropped the tick for good: tick the same time
                    # again (a node does not cycle twice on one time).
                    clock_pub.publish(Clock(clock=to_time(ns)))
                    again = now + 0.25
                rclpy.spin_once(node, timeout_sec=0.01)

        def pause_until(when):
            while not stopping:
                left = when - time.monotonic()
                if left <= 0:
                    return
                rclpy.spin_once(node, timeout_sec=min(left, 0.05))

        if slots and a.clock_lead > 0:
            tick(slots[0][0] - int(round(a.clock_lead * 1e9)))
        wall0 = time.monotonic()
        for k, (ns, group) in enumerate(slots):
            if stopping:
                break
            if a.rate > 0 and not a.lockstep:
                pause_until(wall0 + (ns - slots[0][0]) * 1e-9 / a.rate)
            for _t, topic, _ty, raw in group:
                pubs[topic].publish(raw)
                published += 1
            if k == 0 and a.wait_acked > 0:
                from rclpy.duration import Duration
                for topic in sorted({m[1] for m in group}):
                    if not pubs[topic].wait_for_all_acked(Duration(seconds=a.wait_acked)):
                        say(f'{topic}: the first slot not acknowledged within {a.wait_acked:g} s; going on')
            if a.lockstep and a.rate > 0 and k > 0:
                pause_until(time.monotonic() + (ns - slots[k - 1][0]) * 1e-9 / a.rate)
            tick(ns)
        if a.qos == 'reliable' and not stopping:
            # Destroying a reliable writer drops what its readers have not
            # acknowledged yet: the last slot would be lost.
            from rclpy.duration import Duration
            for pub in list(pubs.values()) + [clock_pub]:
                if not pub.wait_for_all_acked(Duration(seconds=5.0)):
                    say(f'{pub.topic_name}: not acknowledged within 5 s')
    except TimeoutError as e:
        print(f'play_bag: {e}', file=sys.stderr)
        code = 1
    except KeyboardInterrupt:
        pass
    finally:
        say(f'published {published} messages')
        node.destroy_node()
        rclpy.try_shutdown()
    return code


if __name__ == '__main__':
    sys.exit(main())

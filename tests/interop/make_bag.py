#!/usr/bin/env python3
"""Write a rosbag2 bag of a simulated V formation, with the `rosbags`
package: an input for `formation-drag replay` and launch_scripts/play_bag.py
written independently of the Rust code.

The formation is launch_scripts/sim_formation.py's (imported, not copied):
ids lead, left1, right1, left2, right2, ... (--count), ENU frame `world`,
drift and noise from --seed. Per step i, at t_i = clock_start + i / rate
(integer nanoseconds: clock_start_ns + i * round(1e9 / rate)), and per
aircraft in id order:

  /<id>/pose      geometry_msgs/msg/PoseStamped (or /<id>/odom,
                  nav_msgs/msg/Odometry with --odom: twist in the body
                  frame, forward at --speed)
  /<id>/altitude  sensor_msgs/msg/Range (INFRARED, fov 0.05, 0..max_range)

with --clock also /clock (rosgraph_msgs/msg/Clock = t_i, written first in
each step). Every message's header stamp is t_i and its log time is t_i.

Deliberate defects, for the error tests (ID:STEP picks one message):
  --out-of-order ID:STEP  that pose's header stamp is step STEP-2's (older
                          than the pose before it); its log time stays t_STEP
  --nan-pose ID:STEP      that pose's position.x is NaN
  --unknown-frame ID:STEP that pose's frame_id is `map`
  --unknown-topic         also /lead/telemetry of a type no ROS distro has
                          (acme_msgs/msg/Telemetry, defined in the bag only),
                          and /chatter (std_msgs/msg/String), every step
  --wrong-type ID         /<ID>/pose carries geometry_msgs/msg/PointStamped

With --map-frames, aircraft k's pose is in its own frame `<id>/map`
(map_frame(k): moved and turned in world), and /tf_static
(tf2_msgs/msg/TFMessage, written first, at step 0) places every map in
`world`: the same flight as without it, in other frames.

Storage: --storage mcap (default) or sqlite3; rosbag2 format --bag-version
9 (default) or 8. Both embed the message definitions (MCAP schemas,
`ros2msg`; the db3's message_definitions table) and RIHS01 type hashes.

  python3 tests/interop/make_bag.py OUT_DIR --count 3 --steps 40
"""

import argparse
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, '..', '..'))
sys.path.insert(0, os.path.join(ROOT, 'launch_scripts'))

import sim_formation  # noqa: E402  (launch_scripts/sim_formation.py)

TELEMETRY_MSG = """\
# A vendor's type that no ROS distro ships: only the bag defines it.
uint32 sequence
float64 battery_voltage
string mode
"""


def typestore():
    """Jazzy's types plus acme_msgs/msg/Telemetry."""
    from rosbags.typesys import Stores, get_typestore, get_types_from_msg
    ts = get_typestore(Stores.ROS2_JAZZY)
    ts.register(get_types_from_msg(TELEMETRY_MSG, 'acme_msgs/msg/Telemetry'))
    return ts


def pick(spec, what):
    """'ID:STEP' -> (id, step)."""
    try:
        i, s = spec.split(':')
        return i, int(s)
    except ValueError:
        raise SystemExit(f'make_bag: {what} wants ID:STEP, got {spec!r}') from None


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument('out', help='bag directory to create (must not exist)')
    p.add_argument('--count', type=int, default=5, help='aircraft, leader included (default 5)')
    p.add_argument('--steps', type=int, default=40, help='steps (default 40: 2 s at 20 Hz)')
    p.add_argument('--rate', type=float, default=20.0, help='steps per second (default 20)')
    p.add_argument('--seed', type=int, default=0)
    p.add_argument('--noise', type=float, default=0.05, help='position/range noise std dev, m (default 0.05)')
    p.add_argument('--drift', type=float, default=1.0, help='offset drift amplitude, m (default 1)')
    p.add_argument('--heading', type=float, default=0.0, help='degrees CCW from east (default 0)')
    p.add_argument('--speed', type=float, default=50.0)
    p.add_argument('--altitude', type=float, default=20.0)
    p.add_argument('--clock-start', type=float, default=1.0, help='time of step 0, s (default 1)')
    p.add_argument('--storage', choices=('mcap', 'sqlite3'), default='mcap')
    p.add_argument('--bag-version', type=int, choices=(8, 9), default=9)
    p.add_argument('--odom', action='store_true', help='nav_msgs/msg/Odometry on /<id>/odom instead of poses')
    p.add_argument('--clock', action='store_true', help='also write /clock')
    p.add_argument('--out-of-order', action='append', default=[], metavar='ID:STEP')
    p.add_argument('--nan-pose', action='append', default=[], metavar='ID:STEP')
    p.add_argument('--unknown-frame', action='append', default=[], metavar='ID:STEP')
    p.add_argument('--unknown-topic', action='store_true')
    p.add_argument('--wrong-type', action='append', default=[], metavar='ID')
    p.add_argument('--map-frames', action='store_true',
                   help='each pose in <id>/map, placed in world by /tf_static (map_frame)')
    return p.parse_args(argv)


def map_frame(k):
    """Aircraft k's map in world (--map-frames): origin (150 k, -70 k, 2 k) m,
    turned 0.4 k rad about z."""
    return (150.0 * k, -70.0 * k, 2.0 * k), 0.4 * k


def write_bag(out, **options):
    """Write the bag at `out`; options are the command line's (underscores).
    Returns {'ids', 'period_ns', 'stamps_ns'}."""
    argv = [str(out)]
    for k, v in options.items():
        flag = '--' + k.replace('_', '-')
        if v is True:
            argv.append(flag)
        elif v is False or v is None:
            continue
        elif isinstance(v, (list, tuple)):
            for x in v:
                argv += [flag, str(x)]
        else:
            argv += [flag, str(v)]
    return make(parse_args(argv))


def make(a):
    from rosbags.rosbag2 import StoragePlugin, Writer

    sim_args = sim_formation.parse_args([
        '--count', str(a.count), '--rate', str(a.rate), '--seed', str(a.seed), '--noise', repr(a.noise),
        '--drift', repr(a.drift), '--heading', repr(a.heading), '--speed', repr(a.speed),
        '--altitude', repr(a.altitude), '--clock-start', repr(a.clock_start)])
    formation = sim_formation.Formation(sim_args)
    ids = formation.ids
    ts = typestore()
    T = ts.types
    Time, Header = T['builtin_interfaces/msg/Time'], T['std_msgs/msg/Header']
    Point, Quat, Pose = T['geometry_msgs/msg/Point'], T['geometry_msgs/msg/Quaternion'], T['geometry_msgs/msg/Pose']
    Vector3 = T['geometry_msgs/msg/Vector3']
    qx, qy, qz, qw = sim_formation.yaw_quaternion(formation.heading)

    period_ns = int(round(1e9 / a.rate))
    start_ns = int(round(a.clock_start * 1e9))
    stamps = [start_ns + i * period_ns for i in range(a.steps)]

    def stamp(ns):
        return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)

    defects = {}
    for kind in ('out_of_order', 'nan_pose', 'unknown_frame'):
        for spec in getattr(a, kind):
            aid, step = pick(spec, '--' + kind.replace('_', '-'))
            if aid not in ids or not 0 <= step < a.steps:
                raise SystemExit(f'make_bag: no {aid} at step {step}')
            defects[(aid, step)] = kind
    for aid in a.wrong_type:
        if aid not in ids:
            raise SystemExit(f'make_bag: --wrong-type {aid}: no such aircraft')

    storage = StoragePlugin.MCAP if a.storage == 'mcap' else StoragePlugin.SQLITE3
    with Writer(a.out, version=a.bag_version, storage_plugin=storage) as w:
        conns = {}

        def conn(topic, msgtype):
            if topic not in conns:
                conns[topic] = (w.add_connection(topic, msgtype, typestore=ts), msgtype)
            return conns[topic]

        def put(topic, msgtype, msg, ns):
            c, t = conn(topic, msgtype)
            w.write(c, ns, bytes(ts.serialize_cdr(msg, t)))

        # Connections in a fixed order, so the file is a function of the options.
        if a.clock:
            conn('/clock', 'rosgraph_msgs/msg/Clock')
        for aid in ids:
            if aid in a.wrong_type:
                conn(f'/{aid}/pose', 'geometry_msgs/msg/PointStamped')
            elif a.odom:
                conn(f'/{aid}/odom', 'nav_msgs/msg/Odometry')
            else:
                conn(f'/{aid}/pose', 'geometry_msgs/msg/PoseStamped')
            conn(f'/{aid}/altitude', 'sensor_msgs/msg/Range')
        if a.unknown_topic:
            conn('/lead/telemetry', 'acme_msgs/msg/Telemetry')
            conn('/chatter', 'std_msgs/msg/String')
        if a.map_frames:
            maps = []
            for k, aid in enumerate(ids):
                (ox, oy, oz), turn = map_frame(k)
                rx, ry, rz, rw = sim_formation.yaw_quaternion(turn)
                maps.append(T['geometry_msgs/msg/TransformStamped'](
                    header=Header(stamp=stamp(stamps[0]), frame_id='world'), child_frame_id=f'{aid}/map',
                    transform=T['geometry_msgs/msg/Transform'](translation=Vector3(x=ox, y=oy, z=oz),
                                                               rotation=Quat(x=rx, y=ry, z=rz, w=rw))))
            put('/tf_static', 'tf2_msgs/msg/TFMessage', T['tf2_msgs/msg/TFMessage'](transforms=maps), stamps[0])

        for i, ns in enumerate(stamps):
            t = (ns - start_ns) * 1e-9
            if a.clock:
                put('/clock', 'rosgraph_msgs/msg/Clock', T['rosgraph_msgs/msg/Clock'](clock=stamp(ns)), ns)
            for k, (aid, (p, height)) in enumerate(formation.step(t).items()):
                kind = defects.get((aid, i))
                hstamp = stamp(stamps[max(i - 2, 0)] if kind == 'out_of_order' else ns)
                frame = 'map' if kind == 'unknown_frame' else 'world'
                q = (qx, qy, qz, qw)
                if a.map_frames:
                    # World -> the aircraft's map: R(-turn)(p - origin).
                    (ox, oy, oz), turn = map_frame(k)
                    c, n = math.cos(turn), math.sin(turn)
                    dx, dy = p[0] - ox, p[1] - oy
                    p = (c * dx + n * dy, -n * dx + c * dy, p[2] - oz)
                    q = sim_formation.yaw_quaternion(formation.heading - turn)
                    frame = f'{aid}/map'
                x = math.nan if kind == 'nan_pose' else p[0]
                pose = Pose(position=Point(x=x, y=p[1], z=p[2]), orientation=Quat(x=q[0], y=q[1], z=q[2], w=q[3]))
                header = Header(stamp=hstamp, frame_id=frame)
                if aid in a.wrong_type:
                    put(f'/{aid}/pose', 'geometry_msgs/msg/PointStamped',
                        T['geometry_msgs/msg/PointStamped'](header=header, point=pose.position), ns)
                elif a.odom:
                    import numpy as np
                    odom = T['nav_msgs/msg/Odometry'](
                        header=header, child_frame_id=f'{aid}/base_link',
                        pose=T['geometry_msgs/msg/PoseWithCovariance'](pose=pose, covariance=np.zeros(36)),
                        twist=T['geometry_msgs/msg/TwistWithCovariance'](
                            twist=T['geometry_msgs/msg/Twist'](linear=Vector3(x=a.speed, y=0.0, z=0.0),
                                                               angular=Vector3(x=0.0, y=0.0, z=0.0)),
                            covariance=np.zeros(36)))
                    put(f'/{aid}/odom', 'nav_msgs/msg/Odometry', odom, ns)
                else:
                    put(f'/{aid}/pose', 'geometry_msgs/msg/PoseStamped',
                        T['geometry_msgs/msg/PoseStamped'](header=header, pose=pose), ns)
                rng = T['sensor_msgs/msg/Range'](
                    header=Header(stamp=stamp(ns), frame_id=f'{aid}/altimeter'), radiation_type=1,
                    field_of_view=0.05, min_range=0.0, max_range=sim_args.max_range,
                    range=height if height <= sim_args.max_range else math.inf, variance=0.0)
                put(f'/{aid}/altitude', 'sensor_msgs/msg/Range', rng, ns)
            if a.unknown_topic:
                put('/lead/telemetry', 'acme_msgs/msg/Telemetry',
                    T['acme_msgs/msg/Telemetry'](sequence=i, battery_voltage=24.0 - 0.01 * i, mode='auto'), ns)
                put('/chatter', 'std_msgs/msg/String', T['std_msgs/msg/String'](data=f'step {i}'), ns)
    return {'ids': ids, 'period_ns': period_ns, 'stamps_ns': stamps}


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    info = make(a)
    print(f'make_bag: {a.out}: {len(info["ids"])} aircraft, {a.steps} steps at {a.rate:g} Hz, {a.storage}',
          file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())

#!/usr/bin/env python3
"""Fly a V formation of N aircraft and publish their poses and altitudes.

An rclpy stand-in for what a user's autopilots or motion-capture system
publish to formation_drag_node. Per aircraft ``<id>``:

  <id>/pose      geometry_msgs/msg/PoseStamped, frame_id ``world``
  <id>/altitude  sensor_msgs/msg/Range: height above ground (z - ground)

and, with ``--sim-time``, ``/clock`` (rosgraph_msgs/msg/Clock).

Ids: lead, left1, right1, left2, right2, left3, right3, ... (``--count``,
default 5).

Frames. The world frame is ENU (REP 103): x east, y north, z up. The
formation flies along the heading ``--heading`` (degrees, yaw about +z
counter-clockwise from east, so 0 = east along +x, 90 = north along +y), and
every pose's orientation is that heading's yaw quaternion. Offsets are given
in the leader's flight-path frame, the frame of FormationAdvice: x aft
(behind the leader, along the flight path), y to the leader's right
(starboard), z up. Trailer ``left<k>`` sits at (x, y, z) = (k*row_spacing,
-k*lateral_step, 0) in that frame, ``right<k>`` at (k*row_spacing,
+k*lateral_step, 0). Flying east (heading 0), starboard is south (-y world)
and port is north: ``left<k>`` is k*lateral_step metres NORTH (+y) of the
leader and k*row_spacing metres WEST (-x, behind). Flying north (heading 90),
``left<k>`` is to the west (-x) and behind is south (-y).

Motion. The leader flies at ``--speed`` along the heading from the world
origin at ``--altitude`` above ``--ground-elevation``. Each trailer's offset
drifts by sinusoids of amplitude ``--drift`` metres (per axis; periods of
20-60 s and phases drawn from ``--seed``; the vertical amplitude is half),
and every published position and range gets independent Gaussian noise of
standard deviation ``--noise`` metres. Positions depend only on the step
number and the seed, so a run is deterministic for a given ``--seed`` (what
arrives may still differ with best-effort QoS).

Time. Step i is simulated time t_i = i / rate. With ``--sim-time`` the
script publishes ``/clock`` = clock_start + t_i before each step's poses and
stamps the poses with it; otherwise stamps are the wall clock at publishing.
``--rtf`` (real-time factor) scales the pace: with --sim-time, --rtf 4 flies
four simulated seconds per wall second.

QoS: ``--qos best_effort`` (default; the sensor-data profile: best effort,
keep last 5, volatile) or ``--qos reliable`` (reliable, keep last 10).
/clock is always reliable, keep last 1, which matches both reliable and
best-effort subscribers.

Examples:
  python3 launch_scripts/sim_formation.py                  # 5 aircraft, forever
  python3 launch_scripts/sim_formation.py --count 7 --duration 60 --seed 3
  python3 launch_scripts/sim_formation.py --sim-time --rtf 2 --cycles 200
"""

import argparse
import math
import random
import signal
import sys
import time


def aircraft_ids(count):
    """lead, left1, right1, left2, right2, ..."""
    ids = ['lead']
    k = 1
    while len(ids) < count:
        ids.append(f'left{k}')
        if len(ids) < count:
            ids.append(f'right{k}')
        k += 1
    return ids


def nominal_offset(aircraft_id, row_spacing, lateral_step):
    """(aft, starboard, up) of an aircraft in the leader's flight-path frame."""
    if aircraft_id == 'lead':
        return (0.0, 0.0, 0.0)
    for side, sign in (('left', -1.0), ('right', 1.0)):
        if aircraft_id.startswith(side):
            k = int(aircraft_id[len(side):])
            return (k * row_spacing, sign * k * lateral_step, 0.0)
    raise ValueError(f'not an aircraft id: {aircraft_id}')


def flight_to_world(heading_rad, aft, starboard, up):
    """Rotate an offset in the flight-path frame (x aft, y starboard, z up)
    into ENU. Forward is (cos h, sin h, 0), starboard is (sin h, -cos h, 0)."""
    c, s = math.cos(heading_rad), math.sin(heading_rad)
    return (-aft * c + starboard * s, -aft * s - starboard * c, up)


def yaw_quaternion(heading_rad):
    """(x, y, z, w) of a rotation by heading_rad about +z."""
    return (0.0, 0.0, math.sin(heading_rad / 2.0), math.cos(heading_rad / 2.0))


class Formation:
    """Positions of every aircraft at a step; deterministic for a seed."""

    def __init__(self, args):
        self.args = args
        self.ids = aircraft_ids(args.count)
        self.heading = math.radians(args.heading)
        rng = random.Random(args.seed)
        self.drift = {}
        for i in self.ids:
            if i == 'lead':
                continue
            axes = []
            for amp in (args.drift, args.drift, 0.5 * args.drift):
                period = rng.uniform(20.0, 60.0)
                phase = rng.uniform(0.0, 2.0 * math.pi)
                axes.append((amp, 2.0 * math.pi / period, phase))
            self.drift[i] = axes
        # A separate stream for the noise, so changing --noise keeps the drift.
        self.noise_rng = random.Random(f'{args.seed}/noise')

    def offset(self, aircraft_id, t):
        """(aft, starboard, up) at time t, drift included, noise not."""
        base = nominal_offset(aircraft_id, self.args.row_spacing, self.args.lateral_step)
        if aircraft_id == 'lead':
            return base
        return tuple(b + amp * math.sin(w * t + ph)
                     for b, (amp, w, ph) in zip(base, self.drift[aircraft_id]))

    def step(self, t):
        """{id: ((x, y, z) world with noise, range with noise)} at time t."""
        a = self.args
        c, s = math.cos(self.heading), math.sin(self.heading)
        lead = (a.speed * t * c, a.speed * t * s, a.ground_elevation + a.altitude)
        out = {}
        for i in self.ids:
            d = flight_to_world(self.heading, *self.offset(i, t))
            p = [lead[k] + d[k] for k in range(3)]
            height = p[2] - a.ground_elevation
            if a.noise > 0.0:
                p = [v + self.noise_rng.gauss(0.0, a.noise) for v in p]
                height += self.noise_rng.gauss(0.0, a.noise)
            out[i] = (tuple(p), height)
        return out


def parse_args(argv):
    p = argparse.ArgumentParser(
        description=__doc__.split('\n\n')[0],
        epilog='See the module docstring (head of this file) for frames and conventions.')
    p.add_argument('--count', type=int, default=5, help='aircraft, leader included (default 5)')
    p.add_argument('--rate', type=float, default=20.0, help='steps per simulated second, Hz (default 20)')
    stop = p.add_mutually_exclusive_group()
    stop.add_argument('--duration', type=float, help='simulated seconds to fly (default: forever)')
    stop.add_argument('--cycles', type=int, help='steps to publish (default: forever)')
    p.add_argument('--seed', type=int, default=0, help='drift and noise seed (default 0)')
    p.add_argument('--noise', type=float, default=0.05, help='Gaussian noise std dev, m (default 0.05)')
    p.add_argument('--drift', type=float, default=1.0, help='sinusoidal drift amplitude, m (default 1)')
    p.add_argument('--heading', type=float, default=0.0,
                   help='flight direction, degrees CCW from east (default 0: along +x)')
    p.add_argument('--speed', type=float, default=50.0, help='airspeed = ground speed, m/s (default 50)')
    p.add_argument('--altitude', type=float, default=20.0, help="leader's height above ground, m (default 20)")
    p.add_argument('--ground-elevation', type=float, default=0.0, help='ground z in world, m (default 0)')
    p.add_argument('--row-spacing', type=float, default=11.0, help='aft distance per row, m (default 11)')
    p.add_argument('--lateral-step', type=float, default=8.0,
                   help='lateral distance per row, m (default 8; with 10 m spans: 2 m tip overlap)')
    p.add_argument('--max-range', type=float, default=1000.0, help='altimeter max_range, m (default 1000)')
    p.add_argument('--namespace', default='', help='node namespace: topics become /<ns>/<id>/pose')
    p.add_argument('--frame-id', default='world', help="poses' frame_id (default world)")
    p.add_argument('--qos', choices=('best_effort', 'reliable'), default='best_effort')
    p.add_argument('--sim-time', '--use-sim-time', dest='sim_time', action='store_true',
                   help='publish /clock from the simulated clock and stamp with it')
    p.add_argument('--clock-start', type=float, default=1.0,
                   help='simulated clock at step 0, s (default 1; 0 means "no time yet" to ROS)')
    p.add_argument('--rtf', type=float, default=1.0, help='real-time factor (default 1)')
    p.add_argument('--wait-for-subscribers', type=float, default=0.0, metavar='SECONDS',
                   help='before flying, wait up to this long until every pose and altitude '
                        'topic has a subscriber (default 0: do not wait)')
    p.add_argument('--quiet', action='store_true', help='no summary on stderr')
    args = p.parse_args(argv)
    if args.count < 1:
        p.error('--count must be at least 1')
    if args.rate <= 0.0 or args.rtf <= 0.0:
        p.error('--rate and --rtf must be positive')
    if args.noise < 0.0 or args.drift < 0.0:
        p.error('--noise and --drift must be non-negative')
    return args


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)

    import rclpy
    from rclpy.qos import (QoSProfile, ReliabilityPolicy, HistoryPolicy,
                           DurabilityPolicy, qos_profile_sensor_data)
    from geometry_msgs.msg import PoseStamped
    from sensor_msgs.msg import Range
    from rosgraph_msgs.msg import Clock
    from builtin_interfaces.msg import Time

    rclpy.init(args=None)
    node = rclpy.create_node('sim_formation', namespace=args.namespace or None)
    if args.qos == 'best_effort':
        qos = qos_profile_sensor_data
    else:
        qos = QoSProfile(reliability=ReliabilityPolicy.RELIABLE,
                         history=HistoryPolicy.KEEP_LAST, depth=10,
                         durability=DurabilityPolicy.VOLATILE)
    formation = Formation(args)
    pubs = {i: (node.create_publisher(PoseStamped, f'{i}/pose', qos),
                node.create_publisher(Range, f'{i}/altitude', qos))
            for i in formation.ids}
    clock_pub = None
    if args.sim_time:
        clock_pub = node.create_publisher(
            Clock, '/clock',
            QoSProfile(reliability=ReliabilityPolicy.RELIABLE,
                       history=HistoryPolicy.KEEP_LAST, depth=1))

    stopping = []
    signal.signal(signal.SIGTERM, lambda *_: stopping.append(1))

    if not args.quiet:
        ns = node.get_namespace().rstrip('/')
        print(f'sim_formation: {args.count} aircraft at {args.rate:g} Hz, heading '
              f'{args.heading:g} deg, {args.speed:g} m/s, {args.altitude:g} m AGL, '
              f'qos {args.qos}, seed {args.seed}'
              f'{", /clock from sim time" if args.sim_time else ""}', file=sys.stderr)
        for i in formation.ids:
            o = nominal_offset(i, args.row_spacing, args.lateral_step)
            print(f'  {ns + "/" + i + "/pose":<18} aft {o[0]:6.1f}  starboard {o[1]:+6.1f}  up {o[2]:+.1f}',
                  file=sys.stderr)

    try:
        if args.wait_for_subscribers > 0.0:
            deadline = time.monotonic() + args.wait_for_subscribers
            writers = [p for pair in pubs.values() for p in pair]
            while any(w.get_subscription_count() == 0 for w in writers):
                if time.monotonic() > deadline:
                    missing = [w.topic_name for w in writers if w.get_subscription_count() == 0]
                    print(f'sim_formation: no subscriber after {args.wait_for_subscribers:g} s on '
                          f'{", ".join(missing)}; flying anyway', file=sys.stderr)
                    break
                rclpy.spin_once(node, timeout_sec=0.05)

        if args.cycles is not None:
            steps = args.cycles
        elif args.duration is not None:
            steps = int(round(args.duration * args.rate))
        else:
            steps = None
        dt = 1.0 / args.rate
        start = time.monotonic()
        i = 0
        while (steps is None or i < steps) and not stopping:
            t = i * dt
            if clock_pub is not None:
                sim = args.clock_start + t
                sec = math.floor(sim)
                stamp = Time(sec=int(sec), nanosec=int(round((sim - sec) * 1e9)) % 1000000000)
                clock_pub.publish(Clock(clock=stamp))
            else:
                stamp = node.get_clock().now().to_msg()
            for aircraft_id, (p, height) in formation.step(t).items():
                pose = PoseStamped()
                pose.header.stamp = stamp
                pose.header.frame_id = args.frame_id
                pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = p
                q = yaw_quaternion(formation.heading)
                (pose.pose.orientation.x, pose.pose.orientation.y,
                 pose.pose.orientation.z, pose.pose.orientation.w) = q
                rng = Range()
                rng.header.stamp = stamp
                rng.header.frame_id = f'{aircraft_id}/altimeter'
                rng.radiation_type = Range.INFRARED
                rng.field_of_view = 0.05
                rng.min_range = 0.0
                rng.max_range = args.max_range
                rng.range = height if height <= args.max_range else math.inf
                pose_pub, range_pub = pubs[aircraft_id]
                pose_pub.publish(pose)
                range_pub.publish(rng)
            i += 1
            # Pace against the schedule, not the previous step, so no drift.
            delay = start + i * dt / args.rtf - time.monotonic()
            if delay > 0.0:
                time.sleep(delay)
    except KeyboardInterrupt:
        pass
    finally:
        if not args.quiet:
            print(f'sim_formation: published {i} steps', file=sys.stderr)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())

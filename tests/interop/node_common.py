"""Helpers for the tests that run formation_drag_node (the Rust binary,
target/release/formation_drag_node or $FORMATION_DRAG_NODE) against rclpy
peers: start and stop it, publish poses and heights, collect its advice."""

import contextlib
import json
import math
import os
import signal
import subprocess
import tempfile

from interop_common import ROOT, check, fail, wait_until

NODE = os.environ.get('FORMATION_DRAG_NODE', os.path.join(ROOT, 'target', 'release', 'formation_drag_node'))
CLI = os.environ.get('FORMATION_DRAG_CLI', os.path.join(ROOT, 'target', 'release', 'formation-drag'))
CONFIG = os.path.join(ROOT, 'config', 'formation_drag.yaml')

STATUS = ['ok', 'at_bound', 'trust_region', 'infeasible', 'not_converged', 'leader', 'stale',
          'invalid_input', 'no_data', 'model_failed', 'settling', 'waiting']
GOOD = {0, 1, 2, 5}


class Node:
    """formation_drag_node in a subprocess; its stderr goes to a file."""

    def __init__(self, *ros_args, params_file=CONFIG, env=None, cmd=None):
        """`cmd`, when given, is the whole command (e.g. a launch file's),
        in place of NODE, `params_file` and `ros_args`."""
        check(os.path.exists(NODE), f'{NODE} is not built (cargo build --release)')
        self.log = tempfile.NamedTemporaryFile('w+', prefix='formation_drag_node.', suffix='.log', delete=False)
        args = cmd or [NODE, '--ros-args', '--params-file', params_file, *ros_args]
        self.proc = subprocess.Popen(args, stdout=self.log, stderr=self.log, text=True,
                                     env={**os.environ, **(env or {})})

    def output(self):
        self.log.flush()
        with open(self.log.name) as f:
            return f.read()

    def alive(self):
        return self.proc.poll() is None

    def stop(self):
        if self.alive():
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.returncode


@contextlib.contextmanager
def stopped_after(fd, node):
    """Runs the block, then, whatever happened, stops `fd` (a Node) with
    SIGINT, destroys the rclpy `node` and shuts rclpy down; if the block
    passed, checks that the node exited cleanly."""
    import rclpy
    try:
        yield
    finally:
        code = fd.stop()
        node.destroy_node()
        rclpy.shutdown()
    check(code == 0, f'the node exited with {code} on SIGINT:\n{fd.output()}')


def script_args(*defaults):
    """The command line of a measurement script: its positional arguments
    in order, each of the type of its default, the defaults where absent."""
    import sys
    given = sys.argv[1:]
    return [type(d)(given[k]) if k < len(given) else d for k, d in enumerate(defaults)]


def ns(stamp):
    """A builtin_interfaces/msg/Time in nanoseconds."""
    return stamp.sec * 10**9 + stamp.nanosec


def ids_of(count):
    """The ids of a V of `count` aircraft, as sim_formation.py names them:
    lead, left1, right1, left2, ..."""
    return ['lead'] + [f"{'left' if n % 2 == 1 else 'right'}{(n + 1) // 2}" for n in range(1, count)]


def v_offset(n, drift=0.0, lateral=8.0):
    """Aircraft n's offset behind the lead in a V (flight frame, m): 11 m
    aft and `lateral` out per row, `drift` added outboard and a fifth of it
    up."""
    if n == 0:
        return (0.0, 0.0, 0.0)
    row, side = (n + 1) // 2, (-1 if n % 2 == 1 else 1)
    return (11.0 * row, side * (lateral * row + drift), 0.2 * drift)


def yaw_quaternion(yaw):
    from geometry_msgs.msg import Quaternion
    return Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))


def flight_to_world(lead, yaw, offset):
    """The ENU position of (aft, starboard, up) from `lead` flying `yaw`."""
    c, s = math.cos(yaw), math.sin(yaw)
    aft, stbd, up = offset
    return (lead[0] - aft * c + stbd * s, lead[1] - aft * s - stbd * c, lead[2] + up)


class Feeder:
    """Publishes fixed poses (ENU `world`) and the leader's height, best
    effort as the node expects, stamped with the node clock now."""

    def __init__(self, node, ids, frame='world'):
        from geometry_msgs.msg import PoseStamped
        from sensor_msgs.msg import Range
        from rclpy.qos import qos_profile_sensor_data
        self.node, self.frame = node, frame
        self.pose_pub = {i: node.create_publisher(PoseStamped, f'{i}/pose', qos_profile_sensor_data) for i in ids}
        self.range_pub = {i: node.create_publisher(Range, f'{i}/altitude', qos_profile_sensor_data) for i in ids}

    def matched(self):
        return all(p.get_subscription_count() > 0 for p in self.pose_pub.values())

    def pose(self, aircraft, position, yaw=0.0, frame=None, quaternion=None, stamp=None):
        from geometry_msgs.msg import PoseStamped
        m = PoseStamped()
        m.header.stamp = stamp if stamp is not None else self.node.get_clock().now().to_msg()
        m.header.frame_id = self.frame if frame is None else frame
        m.pose.position.x, m.pose.position.y, m.pose.position.z = map(float, position)
        m.pose.orientation = quaternion if quaternion is not None else yaw_quaternion(yaw)
        self.pose_pub[aircraft].publish(m)
        return m

    def height(self, aircraft, h, max_range=1000.0, stamp=None):
        from sensor_msgs.msg import Range
        m = Range()
        m.header.stamp = stamp if stamp is not None else self.node.get_clock().now().to_msg()
        m.header.frame_id = f'{aircraft}/altimeter'
        m.radiation_type = Range.INFRARED
        m.max_range = float(max_range)
        m.range = float(h)
        self.range_pub[aircraft].publish(m)


class SimClock:
    """Publishes /clock from `t` s (reliable, as a player does) and, with
    each tick, the poses of `world` (id -> ENU position) and the leader's
    height, stamped with it."""

    def __init__(self, node, feeder, world, t=1000.0):
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from rosgraph_msgs.msg import Clock
        self.pub = node.create_publisher(Clock, '/clock', QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.feeder, self.world, self.t = feeder, world, t

    def tick(self, step=0.05):
        """Advances the clock by `step` s and publishes; the stamp."""
        from builtin_interfaces.msg import Time
        from rosgraph_msgs.msg import Clock
        self.t += step
        sec = int(self.t)
        stamp = Time(sec=sec, nanosec=int(round((self.t - sec) * 1e9)))
        self.pub.publish(Clock(clock=stamp))
        for i, p in self.world.items():
            self.feeder.pose(i, p, stamp=stamp)
        self.feeder.height('lead', 20.0, stamp=stamp)
        return stamp


def rclpy_spin_once(node, timeout):
    import rclpy
    rclpy.spin_once(node, timeout_sec=timeout)


class StepClock:
    """Publishes /clock (reliable) in exact steps of `step_ns` from `t0_ns`,
    each after the poses of `world` (id -> ENU position, heading `yaw`) and
    the leader's height stamped with it: integer nanoseconds, so that every
    step is a whole cycle period of the node's."""

    def __init__(self, node, feeder, world, step_ns=50_000_000, t0_ns=1000 * 10**9, yaw=0.0):
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from rosgraph_msgs.msg import Clock
        self.pub = node.create_publisher(Clock, '/clock', QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.feeder, self.world, self.step_ns, self.ns, self.yaw = feeder, world, step_ns, t0_ns, yaw

    def tick(self):
        """Publishes the next step; its stamp."""
        self.ns += self.step_ns
        return self.again()

    def again(self):
        """Publishes the current step once more (a node's /clock reader may
        not have matched yet: a step the node has seen already is no new
        cycle); its stamp."""
        from builtin_interfaces.msg import Time
        from rosgraph_msgs.msg import Clock
        stamp = Time(sec=self.ns // 10**9, nanosec=self.ns % 10**9)
        for i, p in self.world.items():
            self.feeder.pose(i, p, yaw=self.yaw, stamp=stamp)
        self.feeder.height('lead', 20.0, stamp=stamp)
        self.pub.publish(Clock(clock=stamp))
        return stamp

    def warm_up(self, node, ready, what, describe=None):
        """Steps until `ready()`, each step given a second at most to be
        cycled on (the nodes' readers and writers may still be matching:
        a step or an advice may be lost)."""
        import time
        for _ in range(120):
            self.tick()
            end = time.monotonic() + 1.0
            while time.monotonic() < end:
                rclpy_spin_once(node, 0.01)
                if ready():
                    return
        fail(f'{what} never came{f" ({describe()})" if describe else ""}')

    def step(self, node, cycled, what, describe=None):
        """Publishes the next step and spins `node` until `cycled()`,
        publishing it again every half second of waiting; its stamp."""
        import time
        stamp = self.tick()
        sent = [time.monotonic()]

        def done():
            if cycled():
                return True
            if time.monotonic() - sent[0] > 0.5:
                self.again()
                sent[0] = time.monotonic()
            return False
        wait_until(done, 30, what, nodes=[node], describe=describe)
        return stamp


class Advice:
    """Collects formation_drag_msgs/msg/FormationAdvice from drag_advice."""

    def __init__(self, node, topic='drag_advice'):
        from formation_drag_msgs.msg import FormationAdvice
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        self.msgs = []
        self.sub = node.create_subscription(
            FormationAdvice, topic, self.msgs.append, QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE))

    def last(self):
        return self.msgs[-1] if self.msgs else None

    def wait_for(self, node, publish, what, cond, timeout=30):
        """Calls publish() and spins `node` until the newest advice meets
        cond(advice); returns that advice."""
        def ok():
            publish()
            m = self.last()
            return m is not None and cond(m)
        wait_until(ok, timeout, what, nodes=[node], describe=self.describe)
        return self.last()

    def describe(self):
        m = self.last()
        if m is None:
            return 'no advice yet'
        return '; '.join(f'{w.id}: {STATUS[w.status]} {w.message}' for w in m.wings)


def wing(msg, aircraft):
    for w in msg.wings:
        if w.id == aircraft:
            return w
    fail(f'no wing {aircraft} in the advice')


def call(node, client, request, what):
    """Calls a service once it is ready; its response."""
    wait_until(lambda: client.service_is_ready(), 30, f'the {what} service', nodes=[node])
    future = client.call_async(request)
    wait_until(future.done, 30, f'the {what} response', nodes=[node])
    return future.result()


def scene_yaml(offsets, panels, core=None, height=None, head=(), wing=''):
    """A scene of the node's default wing (span 10, chord 1, alpha 5) per
    aircraft at its offset (id -> (aft, starboard, up), m), freestream wake:
    with `core` the advice's model (its core, and its trim, which turns the
    normals), `height` the ground's, `head` more top-level lines and `wing`
    more keys of every surface ('cd0: 0.02', say)."""
    lines = ['wake: freestream', *head]
    if core is not None:
        lines += [f'core_radius: {core}', 'trim_rotation: normals']
    if height is not None:
        lines.append(f'ground_height: {height!r}')
    lines.append('surfaces:')
    extra = f', {wing}' if wing else ''
    for i, o in offsets.items():
        lines.append(f'  - {{id: {i}, span: 10, root_chord: 1, panels: {panels}, alpha_deg: 5{extra}, '
                     f'position: [{float(o[0])!r}, {float(o[1])!r}, {float(o[2])!r}]}}')
    return '\n'.join(lines) + '\n'


def library(command, scene_yaml, *flags):
    """Runs `formation-drag COMMAND scene --json [FLAGS]` on a scene and
    returns the parsed output: the library itself, called directly."""
    with tempfile.NamedTemporaryFile('w', suffix='.yaml', delete=False) as f:
        f.write(scene_yaml)
    out = subprocess.run([CLI, command, f.name, '--json', *flags], capture_output=True, text=True, timeout=300)
    os.unlink(f.name)
    check(out.returncode == 0, f'formation-drag {command} failed: {out.stderr}')
    return json.loads(out.stdout)


def close(a, b, tol, what):
    check(abs(a - b) <= tol, f'{what}: node {a!r} vs library {b!r} (tolerance {tol:g})')

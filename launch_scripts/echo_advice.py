#!/usr/bin/env python3
"""Print formation_drag_node's advice as YAML, like `ros2 topic echo`.

Subscribes to --topic (default ``drag_advice``, relative: in the namespace
given by --namespace) of type formation_drag_msgs/msg/FormationAdvice with a
reliable, keep-last-10, volatile QoS (the node's publisher QoS), and prints
every message in block-style YAML, nested fields indented, sequences of
messages as ``- `` items, NaN as ``.nan``, each message followed by a line
``---``: the output of ``ros2 topic echo /drag_advice`` (rosidl_runtime_py's
message_to_yaml; its wheel is not on PyPI, so an equivalent is used when it
is missing).

  python3 launch_scripts/echo_advice.py               # until Ctrl-C
  python3 launch_scripts/echo_advice.py --once        # one message, then exit
  python3 launch_scripts/echo_advice.py --count 10 --timeout 30

Exit status: 0, or 1 when --timeout passed before --once/--count was met.
"""

import argparse
import array
import sys
import time
from collections import OrderedDict

import yaml

try:  # The real thing, on a ROS install.
    from rosidl_runtime_py import message_to_yaml as _ros_message_to_yaml
except ImportError:  # PyPI wheels: no rosidl_runtime_py.
    _ros_message_to_yaml = None


class _Dumper(yaml.SafeDumper):
    """SafeDumper that writes OrderedDicts as plain maps, in field order."""


_Dumper.add_representer(
    OrderedDict,
    lambda dumper, data: dumper.represent_mapping('tag:yaml.org,2002:map', data.items()))


def _convert(value):
    if hasattr(value, 'get_fields_and_field_types'):
        return message_to_ordereddict(value)
    if isinstance(value, (bytes, bytearray)):
        return list(value)
    if isinstance(value, array.array):
        return value.tolist()
    if isinstance(value, (list, tuple)):
        return [_convert(v) for v in value]
    try:
        import numpy
    except ImportError:  # pragma: no cover
        numpy = None
    if numpy is not None:
        if isinstance(value, numpy.ndarray):
            return value.tolist()
        if isinstance(value, numpy.generic):
            return value.item()
    return value


def message_to_ordereddict(msg):
    """The message's fields, in declaration order, nested messages as maps."""
    return OrderedDict((name, _convert(getattr(msg, name)))
                       for name in msg.get_fields_and_field_types())


def message_to_yaml(msg):
    """Block-style YAML of a ROS message, as `ros2 topic echo` prints it."""
    if _ros_message_to_yaml is not None:
        return _ros_message_to_yaml(msg)
    return yaml.dump(message_to_ordereddict(msg), Dumper=_Dumper, allow_unicode=True,
                     width=sys.maxsize, default_flow_style=False, sort_keys=False)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    p.add_argument('--topic', default='drag_advice', help='topic (default drag_advice)')
    p.add_argument('--namespace', default='', help='node namespace, for a relative --topic')
    n = p.add_mutually_exclusive_group()
    n.add_argument('--once', action='store_true', help='print one message and exit')
    n.add_argument('--count', type=int, help='print N messages and exit')
    p.add_argument('--timeout', type=float, help='give up after this many seconds (exit 1)')
    p.add_argument('--qos', choices=('reliable', 'best_effort'), default='reliable',
                   help='reliability (default reliable; best_effort also matches '
                        'best-effort publishers)')
    p.add_argument('--use-sim-time', action='store_true', help='set use_sim_time on this node')
    args = p.parse_args(sys.argv[1:] if argv is None else argv)
    wanted = 1 if args.once else args.count

    import rclpy
    from rclpy.parameter import Parameter
    from rclpy.qos import QoSProfile, ReliabilityPolicy, HistoryPolicy, DurabilityPolicy
    from formation_drag_msgs.msg import FormationAdvice

    rclpy.init(args=None)
    params = [Parameter('use_sim_time', Parameter.Type.BOOL, True)] if args.use_sim_time else []
    node = rclpy.create_node('echo_advice', namespace=args.namespace or None,
                             parameter_overrides=params)
    qos = QoSProfile(
        reliability=(ReliabilityPolicy.RELIABLE if args.qos == 'reliable'
                     else ReliabilityPolicy.BEST_EFFORT),
        history=HistoryPolicy.KEEP_LAST, depth=10, durability=DurabilityPolicy.VOLATILE)
    printed = [0]

    def on_advice(msg):
        if wanted is not None and printed[0] >= wanted:
            return
        sys.stdout.write(message_to_yaml(msg))
        sys.stdout.write('---\n')
        sys.stdout.flush()
        printed[0] += 1

    sub = node.create_subscription(FormationAdvice, args.topic, on_advice, qos)
    deadline = None if args.timeout is None else time.monotonic() + args.timeout
    status = 0
    try:
        while wanted is None or printed[0] < wanted:
            if deadline is not None and time.monotonic() > deadline:
                print(f'echo_advice: {printed[0]} message(s) on {sub.topic_name} in '
                      f'{args.timeout:g} s (publishers matched: '
                      f'{node.count_publishers(sub.topic_name)})', file=sys.stderr)
                status = 1
                break
            rclpy.spin_once(node, timeout_sec=0.1)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return status


if __name__ == '__main__':
    sys.exit(main())

#!/usr/bin/env python3
"""Parameters that describe themselves, as `ros2 param describe` reads them
(rcl_interfaces/srv/DescribeParameters, what rclpy's and ros2cli's clients
call): every parameter's descriptor carries its type, a description, its
range where bounded, and read_only where the node refuses a change.

The truth the descriptions are checked against is the source itself: the
doc comment of each parameter's field in ros/src/node/config.rs, read here
by a parser of this test's own. The ranges are checked against the node's
refusals: a set just outside a described range is refused, its ends
accepted.

And a params file shared by a whole launch: keys under `/**` that this
node does not declare are left to other nodes with one warning, while an
unknown key under the node's own name stops it, naming the key."""

import os
import re
import subprocess
import tempfile

import rclpy
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import DescribeParameters, ListParameters, SetParameters

from interop_common import ROOT, check, run
from node_common import NODE, Node, call, stopped_after

FQN = '/formation_drag_node'
CONFIG_RS = os.path.join(ROOT, 'ros', 'src', 'node', 'config.rs')
# The nested structs of NodeConfig, by the parameter prefix they sit under.
NESTED = {'topics': 'TopicParams', 'model': 'ModelParams', 'advice': 'AdviceParams',
          'optimizer': 'OptimizerParams', 'wing': 'WingParams', 'diagnostic_updater': 'DiagnosticParams'}


def field_docs():
    """{struct: {field: doc comment on one line}} of config.rs."""
    text = open(CONFIG_RS).read()
    out = {}
    for m in re.finditer(r'pub struct (\w+) \{\n(.*?)\n\}', text, re.S):
        fields, doc = {}, []
        for line in m.group(2).splitlines():
            line = line.strip()
            if line.startswith('///'):
                doc.append(line[3:].strip())
            elif line.startswith('pub '):
                name = re.match(r'pub (\w+):', line).group(1)
                fields[name] = ' '.join(' '.join(doc).split())
                doc = []
            elif not line.startswith('#'):
                doc = []
        out[m.group(1)] = fields
    return out


def expected_description(docs, name):
    head, _, rest = name.partition('.')
    if not rest:
        return docs['NodeConfig'][head]
    if head == 'aircraft':
        aircraft, _, key = rest.partition('.')
        return f'The wing of aircraft {aircraft}: {docs["WingParams"][key]}'
    doc = docs[NESTED[head]][rest]
    return f"Every aircraft's wing, unless aircraft.<id> overrides it: {doc}" if head == 'wing' else doc


def value_of(kind, v):
    p = ParameterValue(type=kind)
    if kind == ParameterType.PARAMETER_DOUBLE:
        p.double_value = float(v)
    else:
        p.integer_value = int(v)
    return p


def shared_files(tmp):
    """A node refuses a typo under its own name; another node's keys under
    `/**` are ignored with one warning."""
    typo = os.path.join(tmp, 'typo.yaml')
    with open(typo, 'w') as f:
        f.write('/**:\n  ros__parameters:\n    robot_description: x\n'
                'formation_drag_node:\n  ros__parameters:\n    rate_hzz: 5.0\n')
    r = subprocess.run([NODE, '--ros-args', '--params-file', typo], capture_output=True, text=True,
                       timeout=60)
    check(r.returncode != 0 and 'unknown parameter `rate_hzz`' in r.stderr,
          f'a typo under the node\'s name: exit {r.returncode}, {r.stderr[-500:]}')
    shared = os.path.join(tmp, 'shared.yaml')
    with open(shared, 'w') as f:
        f.write('/**:\n  ros__parameters:\n    robot_description: x\n    controller: {gains: [1, 2]}\n'
                '    rate_hz: 4.0\n'
                'other_node:\n  ros__parameters:\n    whatever: 1\n')
    return shared


def test():
    docs = field_docs()
    check(len(docs.get('NodeConfig', {})) > 20 and 'WingParams' in docs, f'config.rs parsed: {list(docs)}')
    rclpy.init()
    node = rclpy.create_node('describe_test')
    lst = node.create_client(ListParameters, f'{FQN}/list_parameters')
    describe = node.create_client(DescribeParameters, f'{FQN}/describe_parameters')
    set_ = node.create_client(SetParameters, f'{FQN}/set_parameters')
    with tempfile.TemporaryDirectory() as tmp:
        shared = shared_files(tmp)
        fd = Node('-p', 'aircraft_ids:=[lead, left1]', '-p', 'model.panels:=12', params_file=shared)
        with stopped_after(fd, node):
            names = call(node, lst, ListParameters.Request(), 'list_parameters').result.names
            check('aircraft.left1.span' in names and 'optimizer.iterations_per_cycle' in names, f'{names}')
            r = call(node, describe, DescribeParameters.Request(names=list(names)), 'describe_parameters')
            by_name = {d.name: d for d in r.descriptors}
            check(sorted(by_name) == sorted(names), f'described {sorted(by_name)}')
            for name, d in by_name.items():
                want = expected_description(docs, name)
                check(d.description == want, f'{name}: described {d.description!r}, config.rs says {want!r}')
                check(d.type != ParameterType.PARAMETER_NOT_SET, f'{name}: no type')
            fixed = sorted(n for n, d in by_name.items() if d.read_only)
            check('aircraft_ids' in fixed and 'topics.pose' in fixed and 'wing.span' in fixed
                  and 'rate_hz' not in fixed and 'advice.trust_radius' not in fixed, f'read-only: {fixed}')
            ranged = {n: d for n, d in by_name.items() if d.floating_point_range or d.integer_range}
            check(sorted(ranged) == ['diagnostic_updater.period', 'max_bank_deg', 'max_track_speed',
                                     'optimizer.iterations_per_cycle', 'rate_hz', 'stale_timeout_s'],
                  f'ranged: {sorted(ranged)}')
            rate = by_name['rate_hz'].floating_point_range[0]
            check((rate.from_value, rate.to_value) == (0.01, 1000.0), f'rate_hz range {rate}')
            its = by_name['optimizer.iterations_per_cycle'].integer_range[0]
            check((its.from_value, its.to_value) == (1, 1000), f'iterations range {its}')

            def set_one(name, v):
                req = SetParameters.Request(parameters=[Parameter(name=name, value=v)])
                return call(node, set_, req, 'set_parameters').results[0]

            for name, d in sorted(ranged.items()):
                if d.integer_range:
                    kind, lo, hi = ParameterType.PARAMETER_INTEGER, d.integer_range[0].from_value, d.integer_range[0].to_value
                    outside = (lo - 1, hi + 1)
                else:
                    kind, lo, hi = ParameterType.PARAMETER_DOUBLE, d.floating_point_range[0].from_value, d.floating_point_range[0].to_value
                    outside = (lo * 0.999, hi * 1.001)
                for v in outside:
                    res = set_one(name, value_of(kind, v))
                    check(not res.successful and name in res.reason, f'{name} = {v} outside the range: {res}')
                for v in (hi, lo):
                    res = set_one(name, value_of(kind, v))
                    check(res.successful, f'{name} = {v}, an end of the range: {res.reason}')
            # Back to a rate the test can stop the node at.
            check(set_one('rate_hz', value_of(ParameterType.PARAMETER_DOUBLE, 4.0)).successful, 'rate_hz 4')
        log = fd.output()
        warnings = [line for line in log.splitlines() if 'does not declare' in line]
        check(len(warnings) == 1 and 'robot_description' in warnings[0] and 'controller.gains' in warnings[0]
              and 'whatever' not in warnings[0], f'the shared-file warning: {warnings}\n{log[-2000:]}')
    print(f'OK: {len(names)} parameters described as config.rs documents them, {len(fixed)} read-only, '
          f'{len(ranged)} ranged and held to their ranges; a shared file warned once, a typo refused')


run(test)

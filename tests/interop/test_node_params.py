#!/usr/bin/env python3
"""`ros2 param get/set` against formation_drag_node, through the
rcl_interfaces services rclpy calls (what ros2cli would do): values from
the params file and -p are served, a valid change is applied (and shows in
the advice), an invalid one is refused with the reason and leaves the value
as it was (absurd rates included), a rate change applies at once (the
slowest rate and back), and parameters that name DDS entities are
read-only."""

import rclpy
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, ListParameters, SetParameters

from interop_common import check, run, wait_until
from node_common import GOOD, Advice, Feeder, Node, call, flight_to_world, stopped_after, wing

IDS = ['lead', 'left1']
FQN = '/formation_drag_node'


def value(kind, v):
    p = ParameterValue(type=kind)
    if kind == ParameterType.PARAMETER_DOUBLE:
        p.double_value = v
    elif kind == ParameterType.PARAMETER_BOOL:
        p.bool_value = v
    elif kind == ParameterType.PARAMETER_INTEGER:
        p.integer_value = v
    elif kind == ParameterType.PARAMETER_STRING_ARRAY:
        p.string_array_value = v
    return p


def test():
    rclpy.init()
    node = rclpy.create_node('param_test')
    get = node.create_client(GetParameters, f'{FQN}/get_parameters')
    set_ = node.create_client(SetParameters, f'{FQN}/set_parameters')
    lst = node.create_client(ListParameters, f'{FQN}/list_parameters')
    feeder = Feeder(node, IDS)
    advice = Advice(node)
    fd = Node('-p', 'aircraft_ids:=[lead, left1]', '-p', 'model.panels:=12', '-p', 'rate_hz:=5.0',
              '-p', 'stale_timeout_s:=2.0')

    def get_values(*names):
        r = call(node, get, GetParameters.Request(names=list(names)), 'get_parameters')
        return r.values

    def set_one(name, v):
        r = call(node, set_, SetParameters.Request(parameters=[Parameter(name=name, value=v)]), 'set_parameters')
        return r.results[0]

    with stopped_after(fd, node):
        v = get_values('rate_hz', 'advice.trust_radius', 'aircraft_ids', 'aircraft.left1.span')
        check(v[0].type == ParameterType.PARAMETER_DOUBLE and v[0].double_value == 5.0, f'rate_hz {v[0]}')
        check(v[1].double_value == 0.25, f'advice.trust_radius {v[1]}')
        check(list(v[2].string_array_value) == IDS, f'aircraft_ids {v[2]}')
        check(v[3].double_value == 10.0, f'aircraft.left1.span {v[3]}')
        names = call(node, lst, ListParameters.Request(), 'list_parameters').result.names
        check('model.panels' in names and 'aircraft.lead.alpha_deg' in names, f'listed: {names}')

        r = set_one('rate_hz', value(ParameterType.PARAMETER_DOUBLE, -1.0))
        check(not r.successful and 'rate_hz' in r.reason and 'between' in r.reason, f'rate_hz -1: {r}')
        check(get_values('rate_hz')[0].double_value == 5.0, 'a refused value was applied')
        # Rates whose period no timer keeps are refused (1e10 once answered
        # success and then killed the node).
        for absurd in (1e10, 1e308, 1e-30, 5e-324):
            r = set_one('rate_hz', value(ParameterType.PARAMETER_DOUBLE, absurd))
            check(not r.successful and 'rate_hz' in r.reason, f'rate_hz {absurd}: {r}')
        check(fd.alive(), 'the node exited after absurd rates')
        # A 200 kB string is refused with a short reason, and the same
        # client's next request is answered (such a value once lost that
        # reply and every later one).
        big = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value='x' * 200_000)
        r = set_one('leader', big)
        check(not r.successful and 'leader' in r.reason and len(r.reason) < 300, f'a 200 kB leader: {r.reason[:200]}')
        r = set_one('rate_hz', value(ParameterType.PARAMETER_DOUBLE, 5.0))
        check(r.successful, f'the request after the 200 kB one: {r.reason}')
        r = set_one('aircraft_ids', value(ParameterType.PARAMETER_STRING_ARRAY, ['x']))
        check(not r.successful and 'restart' in r.reason, f'aircraft_ids: {r}')
        r = set_one('rate_hz', value(ParameterType.PARAMETER_INTEGER, 3))
        check(not r.successful, f'an integer for a double was accepted: {r}')
        r = set_one('no_such_parameter', value(ParameterType.PARAMETER_BOOL, True))
        check(not r.successful, f'an undeclared parameter was accepted: {r}')

        # A valid change applies: hold dy, so the advice moves dz only.
        r = set_one('advice.hold_dy', value(ParameterType.PARAMETER_BOOL, True))
        check(r.successful, f'advice.hold_dy true: {r.reason}')
        check(get_values('advice.hold_dy')[0].bool_value, 'advice.hold_dy did not read back true')
        world = {'lead': (0.0, 0.0, 50.0), 'left1': flight_to_world((0.0, 0.0, 50.0), 0.0, (11.0, -7.0, 0.5))}
        advice.msgs.clear()

        def held():
            for i in IDS:
                feeder.pose(i, world[i])
            feeder.height('lead', 20.0)
            m = advice.last()
            return m is not None and all(w.status in GOOD for w in m.wings)
        wait_until(held, 60, 'an advice after the change', nodes=[node], describe=advice.describe)
        w = wing(advice.last(), 'left1')
        check(abs(w.recommended_dy - w.dy) < 1e-9, f'dy held: {w.dy} → {w.recommended_dy}')
        check(abs(w.recommended_dz - w.dz) > 1e-3, f'dz should move: {w.dz} → {w.recommended_dz}')

        # The slowest rate, then back: the new rate applies at once, not
        # after the old 100 s period (a lowered rate once never came back).
        r = set_one('rate_hz', value(ParameterType.PARAMETER_DOUBLE, 0.01))
        check(r.successful, f'rate_hz 0.01: {r.reason}')
        held()
        advice.msgs.clear()
        r = set_one('rate_hz', value(ParameterType.PARAMETER_DOUBLE, 20.0))
        check(r.successful, f'rate_hz 20: {r.reason}')
        wait_until(lambda: held() and len(advice.msgs) >= 3, 3, 'advice within a few periods of rate 20 after 0.01',
                   nodes=[node], describe=advice.describe)
        check(fd.alive(), 'the node exited')


run(test)

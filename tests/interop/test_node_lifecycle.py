#!/usr/bin/env python3
"""A managed node (`-p managed:=true`) through rclpy's lifecycle_msgs
services, as nav2's lifecycle manager drives one.

The node follows a sim clock stepped 50 ms at a time (rclpy peer), with two
aircraft's poses stamped with it. What must hold:
- it starts unconfigured: get_state says so, get_available_states lists the
  four primary states, get_available_transitions offers configure and
  shutdown; activate is refused there (success false);
- configure (by id) and activate (by label) succeed, each told on
  ~/transition_event as rcl_lifecycle tells it (into the transition state,
  then out of it to the goal);
- nothing is published before it is active: the first advice is of the
  step at activation or later (an advice of an earlier step would have
  come first: one reliable publisher), and advice comes every step once
  active;
- deactivated, it publishes nothing again, and a parameter set then is
  taken (set_parameters succeeds and get_parameters reads it back);
- cleanup, then shutdown reach finalized, with nothing left to offer.
"""

import rclpy
from lifecycle_msgs.msg import Transition, TransitionEvent
from lifecycle_msgs.srv import ChangeState, GetAvailableStates, GetAvailableTransitions, GetState
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.qos import QoSProfile, ReliabilityPolicy

from interop_common import check, run, wait_until
from node_common import Advice, Feeder, Node, StepClock, call, flight_to_world, ns, stopped_after

IDS = ['lead', 'left1']
FQN = '/formation_drag_node'



def test():
    rclpy.init()
    node = rclpy.create_node('lifecycle_test')
    feeder = Feeder(node, IDS)
    advice = Advice(node)
    events = []
    node.create_subscription(TransitionEvent, f'{FQN}/transition_event', events.append,
                             QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE))
    clients = {name: node.create_client(ty, f'{FQN}/{name}') for name, ty in [
        ('change_state', ChangeState), ('get_state', GetState), ('get_available_states', GetAvailableStates),
        ('get_available_transitions', GetAvailableTransitions), ('set_parameters', SetParameters),
        ('get_parameters', GetParameters)]}
    fd = Node('-p', 'aircraft_ids:=[lead, left1]', '-p', 'model.panels:=12', '-p', 'rate_hz:=20.0',
              '-p', 'use_sim_time:=true', '-p', 'managed:=true')
    world = {'lead': (0.0, 0.0, 50.0), 'left1': flight_to_world((0.0, 0.0, 50.0), 0.0, (11.0, -8.0, 0.0))}
    steps = StepClock(node, feeder, world)

    def ask(name, request=None):
        ty = type(clients[name]).__name__
        return call(node, clients[name], request if request is not None else clients[name].srv_type.Request(),
                    f'{name} ({ty})')

    def change(id=0, label=''):
        return ask('change_state', ChangeState.Request(transition=Transition(id=id, label=label))).success

    def state():
        return ask('get_state').current_state.label

    def idle_steps(count):
        """Steps the clock with the node not expected to cycle."""
        for _ in range(count):
            steps.tick()
            for _ in range(5):
                rclpy.spin_once(node, timeout_sec=0.01)

    def told():
        return [(e.transition.id, e.start_state.label, e.goal_state.label) for e in events]

    with stopped_after(fd, node):
        wait_until(lambda: feeder.matched() and steps.pub.get_subscription_count() > 0, 30,
                   'the node to subscribe', nodes=[node])
        check(state() == 'unconfigured', f'starts {state()}')
        labels = {s.label for s in ask('get_available_states').available_states}
        check({'unconfigured', 'inactive', 'active', 'finalized'} <= labels, f'states {labels}')
        offered = {t.transition.label for t in ask('get_available_transitions').available_transitions}
        check(offered == {'configure', 'shutdown'}, f'unconfigured offers {offered}')
        check(not change(label='activate'), 'activate accepted while unconfigured')

        idle_steps(10)
        check(change(id=Transition.TRANSITION_CONFIGURE), 'configure refused')
        check(state() == 'inactive', f'configured: {state()}')
        idle_steps(10)
        check(change(label='activate'), 'activate refused')
        check(state() == 'active', f'activated: {state()}')
        # The advice is stamped with the newest pose: the first step's
        # cycle may still have the poses of the step before it.
        first = steps.ns
        steps.warm_up(node, lambda: advice.last() is not None, 'the first advice once active')
        check(ns(advice.msgs[0].header.stamp) >= first,
              f'an advice of step {ns(advice.msgs[0].header.stamp)} before activation at {first}')
        for _ in range(5):
            before = len(advice.msgs)
            steps.step(node, lambda: len(advice.msgs) > before, 'an advice each step while active')

        check(change(label='deactivate'), 'deactivate refused')
        stop = steps.ns
        set_ = SetParameters.Request(parameters=[Parameter(name='advice.trust_radius', value=ParameterValue(
            type=ParameterType.PARAMETER_DOUBLE, double_value=0.125))])
        r = ask('set_parameters', set_).results[0]
        check(r.successful, f'set_parameters while inactive: {r.reason}')
        v = ask('get_parameters', GetParameters.Request(names=['advice.trust_radius'])).values[0]
        check(v.double_value == 0.125, f'advice.trust_radius reads {v.double_value} after the set')
        count = len(advice.msgs)
        idle_steps(10)
        check(change(label='activate'), 'activate again refused')
        steps.warm_up(node, lambda: len(advice.msgs) > count, 'advice once active again')
        # Steps stop+1 .. stop+10 were inactive: a cycle in any of the first
        # nine would be stamped after stop and before the tenth.
        late = [ns(m.header.stamp) for m in advice.msgs[count:]
                if stop < ns(m.header.stamp) <= stop + 9 * steps.step_ns]
        check(not late, f'advice of steps {late} while inactive')
        check(change(label='deactivate') and change(label='cleanup'), 'deactivate or cleanup refused')
        check(change(label='shutdown'), 'shutdown refused')
        check(state() == 'finalized', f'shut down: {state()}')
        check(not ask('get_available_transitions').available_transitions, 'finalized offers transitions')
        want = [(1, 'unconfigured', 'configuring'), (10, 'configuring', 'inactive'),
                (3, 'inactive', 'activating'), (30, 'activating', 'active'),
                (4, 'active', 'deactivating'), (40, 'deactivating', 'inactive'),
                (3, 'inactive', 'activating'), (30, 'activating', 'active'),
                (4, 'active', 'deactivating'), (40, 'deactivating', 'inactive'),
                (2, 'inactive', 'cleaningup'), (20, 'cleaningup', 'unconfigured'),
                (5, 'unconfigured', 'shuttingdown'), (50, 'shuttingdown', 'finalized')]
        wait_until(lambda: len(events) >= len(want), 30, 'every transition event', nodes=[node])
        check(told() == want, f'transition events {told()}')
        check(fd.alive(), 'the node died')


run(test)

#!/usr/bin/env python3
"""Live replay: formation_drag_node under use_sim_time fed by
launch_scripts/play_bag.py, against the library and against the offline
`formation-drag replay` of the same bag.

The player runs in lockstep with the node (--lockstep /drag_advice
--lockstep-rate 20: after each /clock tick that makes the node cycle it
waits for that cycle's advice), so the node misses no cycle and each cycle
sees exactly the slots published before its tick. Inputs are reliable
(input_reliability: reliable, --qos reliable) and the player waits until
the node has acknowledged the first slot before its tick (--wait-acked):
a best-effort input sent before the node's reader has matched the player's
writer would be lost for good. It first ticks /clock
one period before the first message (--clock-lead 0.05), so that the node
has a clock when the first inputs arrive (with none, it would take their
stamps for the future and refuse them); that tick gives one cycle with no
inputs, whose advice is not in the offline output.

Live, the player publishes a slot's inputs, then /clock = their log time;
offline, the replay applies the messages of a log time, then moves the
clock to it and cycles if due. So after the live no-input cycle the live
and offline cycles pair up one to one: the same clock times, the same
inputs, the optimiser warm-started from the same previous cycle (the
no-input cycle leaves no warm start), hence the same header stamps and the
same numbers, input ages included, to 1e-9.

Checked without the replay (then the test skips, 77, at the end): every
live cycle used one slot for every aircraft (a cycle that mixed slots
would mean an input arrived after its clock tick), and the first and last
modelled cycles equal the library evaluated directly on the inputs.
"""

import os
import sys
import tempfile

import rclpy

from bag_common import (by_topic, check_replay_ok, compare_advice, inputs_until, library_check, make, ns_of,
                        params_file, read_bag, replay, replay_available)
from interop_common import SKIP, check, finish, run, start_script, wait_until
from node_common import GOOD, STATUS, Advice, Node

IDS = ['lead', 'left1', 'right1']
PANELS = 12
PERIOD = 50_000_000
STEPS = 24


def test():
    tmp = tempfile.mkdtemp(prefix='bag_live.')
    bag, info = make(tmp, 'flight', count=3, steps=STEPS, seed=5)
    slots = info['stamps_ns']
    in_msgs = read_bag(bag)
    params = params_file(IDS, PANELS, 20.0, use_sim_time='true', stale_timeout_s='0.5', input_reliability='reliable')

    rclpy.init()
    node = rclpy.create_node('bag_live_test')
    advice = Advice(node)
    fd = Node('-p', 'use_sim_time:=true', params_file=params)
    player = None
    try:
        wait_until(lambda: advice.sub.get_publisher_count() > 0, 30, 'the node\'s /drag_advice', nodes=[node])
        player = start_script('play_bag.py', bag, '--wait-for-subscribers', '30', '--clock-lead', '0.05',
                              '--lockstep', '/drag_advice', '--lockstep-rate', '20', '--qos', 'reliable',
                              '--wait-acked', '20')
        wait_until(lambda: player.poll() is not None, 120, 'the player to finish', nodes=[node],
                   describe=lambda: f'{len(advice.msgs)} cycles so far')
        code, _out, err = finish(player, 10, 'play_bag.py')
        check(code == 0, f'play_bag.py exited {code}:\n{err}\n--- node\n{fd.output()}')
        wait_until(lambda: len(advice.msgs) >= STEPS + 1, 10, f'{STEPS + 1} cycles', nodes=[node],
                   describe=lambda: f'{len(advice.msgs)}')
        check(fd.alive(), f'the node died:\n{fd.output()}')
    finally:
        if player is not None and player.poll() is None:
            player.kill()
        code = fd.stop()
        node.destroy_node()
        rclpy.shutdown()
    check(code == 0, f'the node exited with {code}:\n{fd.output()}')

    live = advice.msgs
    check(len(live) == STEPS + 1, f'{len(live)} live cycles, want {STEPS + 1} (a first one with no inputs, '
          f'then one per slot)')
    check(ns_of(live[0].header.stamp) == 0 and live[0].wings[0].status == 8,
          f'the first live cycle (clock before any input): stamp {live[0].header.stamp}, leader '
          f'{STATUS[live[0].wings[0].status]}')
    for k, a in enumerate(live[1:]):
        check(ns_of(a.header.stamp) == slots[k], f'live cycle {k + 1}: stamp {ns_of(a.header.stamp)}, want the '
              f'slot {slots[k]} (one cycle per slot, none skipped)')
        check(all(w.status in GOOD for w in a.wings) and not a.wings[0].message, f'live cycle {k + 1}: ' +
              '; '.join(f'{w.id} {STATUS[w.status]} {w.message}' for w in a.wings))
        ages = [w.input_age for w in a.wings]
        check(max(ages) - min(ages) < 1e-9 and abs(ages[0]) < 1e-9,
              f'live cycle {k + 1} mixed slots (an input arrived after its clock tick?): input ages {ages}')
    for k in (1, len(live) - 1):
        t = slots[k - 1]
        library_check(live[k], t, inputs_until(in_msgs, t), IDS, PANELS, 1e-4 if k == 1 else 1e-3,
                      f'live cycle {k}')

    if not replay_available():
        print('SKIP test_bag_live.py: the live checks passed; the comparison with the offline replay '
              'needs `formation-drag replay` (not built yet)', flush=True)
        sys.exit(SKIP)
    out = os.path.join(tmp, 'offline')
    r = replay(bag, out, params)
    check_replay_ok(r, 'the offline replay')
    offline = by_topic(read_bag(out))['/drag_advice']
    check([log for log, _, _ in offline] == slots, f'offline cycles at {[log for log, _, _ in offline]}, '
          f'want one per slot {slots}')
    check(len(offline) == len(live) - 1, f'{len(offline)} offline cycles, {len(live)} live')
    for (log, _ty, m), a in zip(offline, live[1:]):
        compare_advice(a, m, 1e-9, f'cycle at {log}: live vs offline')


run(test)

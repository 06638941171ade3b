#!/usr/bin/env python3
"""`formation-drag replay IN --out OUT --params F` against the library.

Skips (77) while `formation-drag replay --help` fails.

Input bags from make_bag.py (3 aircraft, 1.5 s at 20 Hz): MCAP (rosbag2
v9) and sqlite3 (v8) of the same flight. What the output must be:

- a rosbag2 directory with metadata.yaml and one .mcap, readable by
  rosbags with the bag's own schemas only (no typestore given: what
  Foxglove and `ros2 bag info` rely on; the RIHS01 hashes in metadata, if
  any, must match the schemas);
- topics /drag_advice (formation_drag_msgs/msg/FormationAdvice),
  /<id>/drag_ratio (std_msgs/msg/Float64), /<id>/recommended_offset
  (geometry_msgs/msg/Vector3Stamped), /diagnostics
  (diagnostic_msgs/msg/DiagnosticArray), /drag_markers
  (visualization_msgs/msg/MarkerArray), /<trailer>/formation_setpoint
  (geometry_msgs/msg/PoseStamped) for a trailer that settled, and no others;
- one message per topic per cycle, each logged at the cycle's clock time;
  but /diagnostics once per second of bag time (diagnostic_updater.period),
  named `formation_drag_node: <task>`, hardware_id the leader's for the
  cycle, stamped with the clock; and a setpoint only at the cycles its
  trailer is settled in (ok or at_bound), where the offset advised lands
  in `world` from the leader's recorded pose;
  the cycles are those of bag_common.expected_cycles: the messages logged
  at t are applied, then the clock moves to t and a cycle runs if
  t >= last + period; so the cycle at t sees the inputs logged at or
  before t, and the first one (at the first log time) those of that time;
- cycle_time 0; the mirrors carry the advice's numbers; header stamp = the
  newest input stamp used; frame lead/flight_path;
- the first modelled cycle (cold optimiser) equals `formation-drag
  solve/optimize --json` on a scene written here from the inputs it saw
  (offsets in the leader's flight-path frame by Python's trigonometry):
  drag ratios 1e-6, recommended offsets 1e-4 m; a later cycle (optimiser
  warm-started from the cycle before) to 1e-6 and 1e-3 m;
- the MCAP and sqlite3 inputs give the same messages;
- two runs give the same messages and log times (and, noted if not,
  byte-identical .mcap files);
- the golden bag tests/data/formation3_2s replays to the golden output
  tests/data/formation3_2s_replay (numbers to 1e-9) once that exists
  (FORMATION_DRAG_UPDATE_GOLDEN=1 writes it).
"""

import filecmp
import glob
import math
import os
import shutil
import tempfile

from bag_common import (DATA, by_topic, check_replay_ok, compare_advice, expected_cycles, expected_topics,
                        inputs_until, library_check, make, ns_of, params_file, raw_messages, read_bag, replay,
                        same_float, skip_unless_replay)
from interop_common import check, run

IDS = ['lead', 'left1', 'right1']
PANELS = 12
PERIOD = 50_000_000
GOLDEN_IN = os.path.join(DATA, 'formation3_2s')
GOLDEN_OUT = os.path.join(DATA, 'formation3_2s_replay')
GOLDEN_PARAMS = os.path.join(DATA, 'replay_params.yaml')


def the_mcap(out):
    files = glob.glob(os.path.join(out, '*.mcap'))
    check(os.path.exists(os.path.join(out, 'metadata.yaml')), f'{out}: no metadata.yaml')
    check(len(files) == 1, f'{out}: want one .mcap, found {os.listdir(out)}')
    return files[0]


def check_structure(out, in_msgs):
    """Topics, types, log times, mirrors; returns the output's messages by topic."""
    the_mcap(out)
    msgs = read_bag(out)   # the bag's own schemas only
    topics = {}
    for t, ty, _, _ in msgs:
        topics.setdefault(t, ty)
    cycles = expected_cycles([log for t, _, log, _ in in_msgs if t != '/clock'], PERIOD)
    per = by_topic(msgs)
    advice = [m for _, _, m in per['/drag_advice']]
    settled = {i: [log for log, a in zip(cycles, advice) if a.wings[j].status in (0, 1)]
               for j, i in enumerate(IDS) if j > 0}
    want = expected_topics(IDS, [i for i in IDS[1:] if settled[i]])
    check(topics == want, f'output topics {topics}, want {want}')
    for t, rows in per.items():
        logs = [log for log, _, _ in rows]
        # /diagnostics once a second of bag time (diagnostic_updater.period);
        # a setpoint at the cycles its trailer is settled in.
        if t == '/diagnostics':
            want = expected_cycles(cycles, 10**9)
        elif t.endswith('/formation_setpoint'):
            want = settled[t.split('/')[1]]
        else:
            want = cycles
        check(logs == want, f'{t}: log times {logs[:4]}... ({len(logs)}), want {want[:4]}... ({len(want)})')
    check(len(per['/diagnostics']) < len(cycles) / 10, 'diagnostics at the cycle rate')
    for i in IDS[1:]:
        check_setpoints(per.get(f'/{i}/formation_setpoint', []), dict(zip(cycles, advice)), in_msgs, i)
    for k, a in enumerate(advice):
        check(a.cycle_time == 0.0, f'cycle {k}: cycle_time {a.cycle_time}, want 0 offline')
        check(a.header.frame_id == 'lead/flight_path', f'cycle {k}: frame {a.header.frame_id}')
        for j, i in enumerate(IDS):
            r = per[f'/{i}/drag_ratio'][k][2]
            o = per[f'/{i}/recommended_offset'][k][2]
            w = a.wings[j]
            check(same_float(r.data, w.drag_ratio, 0.0), f'cycle {k} {i}/drag_ratio {r.data} vs {w.drag_ratio}')
            check(ns_of(o.header.stamp) == ns_of(a.header.stamp) and o.header.frame_id == a.header.frame_id,
                  f'cycle {k} {i}/recommended_offset header')
            for got, want, what in ((o.vector.x, w.dx, 'x'), (o.vector.y, w.recommended_dy, 'y'),
                                    (o.vector.z, w.recommended_dz, 'z')):
                check(same_float(got, want, 0.0), f'cycle {k} {i}/recommended_offset {what} {got} vs {want}')
    for log, _, d in per['/diagnostics']:
        check(d.status and d.status[0].name == 'formation_drag_node: cycle' and d.status[0].hardware_id == 'lead',
              f'diagnostics at {log}: {d.status[:1]}')
        check(ns_of(d.header.stamp) == log, f'diagnostics at {log} stamped {ns_of(d.header.stamp)}')
    return per, cycles


def check_setpoints(rows, advice_at, in_msgs, i):
    """Each setpoint of trailer `i`: its advised offset (dx now, the
    recommended dy, dz) in `world` from the leader's recorded pose, by
    Python's trigonometry, level, heading with the leader, stamped as the
    advice of its cycle."""
    j = IDS.index(i)
    for log, _, s in rows:
        a = advice_at[log]
        w = a.wings[j]
        lead = inputs_until(in_msgs, log)['/lead/pose'][1].pose
        q = lead.orientation
        yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
        c, n = math.cos(yaw), math.sin(yaw)
        p = lead.position
        want = (p.x - w.dx * c + w.recommended_dy * n, p.y - w.dx * n - w.recommended_dy * c, p.z + w.recommended_dz)
        got = (s.pose.position.x, s.pose.position.y, s.pose.position.z)
        check(s.header.frame_id == 'world' and ns_of(s.header.stamp) == ns_of(a.header.stamp),
              f'{i} setpoint at {log}: header {s.header}, advice stamped {a.header.stamp}')
        check(all(abs(x - y) < 1e-6 for x, y in zip(got, want)), f'{i} setpoint at {log}: {got}, want {want}')
        o = s.pose.orientation
        check(abs(o.z - math.sin(yaw / 2)) < 1e-9 and abs(o.w - math.cos(yaw / 2)) < 1e-9,
              f'{i} setpoint at {log}: orientation {o}, want yaw {yaw}')


def same_messages(a, b, what):
    ra, rb = raw_messages(a), raw_messages(b)
    check(len(ra) == len(rb), f'{what}: {len(ra)} vs {len(rb)} messages')
    for x, y in zip(ra, rb):
        check(x == y, f'{what}: first difference at {x[0]} logged {x[2]} vs {y[0]} logged {y[2]}')


def golden(tmp):
    out = os.path.join(tmp, 'golden', 'formation3_2s_replay')
    os.makedirs(os.path.dirname(out))
    r = replay(GOLDEN_IN, out, GOLDEN_PARAMS)
    check_replay_ok(r, 'golden replay')
    if os.environ.get('FORMATION_DRAG_UPDATE_GOLDEN') == '1':
        shutil.rmtree(GOLDEN_OUT, ignore_errors=True)
        shutil.copytree(out, GOLDEN_OUT)
        print(f'wrote the golden output {GOLDEN_OUT}')
        return
    if not os.path.isdir(GOLDEN_OUT):
        print(f'TODO: no golden output {GOLDEN_OUT} yet: FORMATION_DRAG_UPDATE_GOLDEN=1 writes it')
        return
    got, want = by_topic(read_bag(out)), by_topic(read_bag(GOLDEN_OUT))
    check(sorted(got) == sorted(want), f'golden topics {sorted(got)} vs {sorted(want)}')
    for t in want:
        check([x[0] for x in got[t]] == [x[0] for x in want[t]], f'golden {t}: log times differ')
    for k, ((_, _, a), (_, _, b)) in enumerate(zip(got['/drag_advice'], want['/drag_advice'])):
        compare_advice(a, b, 1e-9, f'golden cycle {k}')
    for i in IDS:
        for (_, _, a), (_, _, b) in zip(got[f'/{i}/drag_ratio'], want[f'/{i}/drag_ratio']):
            check(same_float(a.data, b.data, 1e-9), f'golden {i}/drag_ratio {a.data} vs {b.data}')
    if not filecmp.cmp(the_mcap(out), the_mcap(GOLDEN_OUT), shallow=False):
        print('note: the golden output agrees to 1e-9 but its .mcap is not byte-identical')


def test():
    skip_unless_replay()
    tmp = tempfile.mkdtemp(prefix='bag_replay.')
    params = params_file(IDS, PANELS, 20.0)
    mcap, _ = make(tmp, 'in_mcap', count=3, steps=30, seed=4)
    db3, _ = make(tmp, 'in_db3', count=3, steps=30, seed=4, storage='sqlite3', bag_version=8)
    in_msgs = read_bag(mcap)

    outs = {}
    for name, bag in (('mcap', mcap), ('db3', db3)):
        out = os.path.join(tmp, name, 'out')
        os.makedirs(os.path.dirname(out))
        r = replay(bag, out, params)
        check_replay_ok(r, f'replay of the {name} bag')
        outs[name] = out
    per, cycles = check_structure(outs['mcap'], in_msgs)
    advice = [m for _, _, m in per['/drag_advice']]
    library_check(advice[0], cycles[0], inputs_until(in_msgs, cycles[0]), IDS, PANELS, 1e-4, 'first cycle')
    library_check(advice[-1], cycles[-1], inputs_until(in_msgs, cycles[-1]), IDS, PANELS, 1e-3,
                  'last cycle (warm-started)')
    same_messages(outs['mcap'], outs['db3'], 'the MCAP and sqlite3 inputs')

    again = os.path.join(tmp, 'again', 'out')
    os.makedirs(os.path.dirname(again))
    check_replay_ok(replay(mcap, again, params), 'second replay')
    same_messages(outs['mcap'], again, 'two replays')
    if not filecmp.cmp(the_mcap(outs['mcap']), the_mcap(again), shallow=False):
        print('note: two replays write the same messages but not byte-identical .mcap files')
    if not filecmp.cmp(os.path.join(outs['mcap'], 'metadata.yaml'), os.path.join(again, 'metadata.yaml'),
                       shallow=False):
        print('note: two replays write different metadata.yaml files')

    golden(tmp)
    shutil.rmtree(tmp, ignore_errors=True)


run(test)

"""Helpers for the bag tests (tests/interop/test_bag_*.py): make input bags
(make_bag.py), run `formation-drag replay`, read bags back with `rosbags`,
and compute in Python what a cycle should have seen.

The expectations on `formation-drag replay IN --out OUT [--params F]` that
the tests encode are listed in expected_topics() and expected_cycles().
"""

import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from interop_common import ROOT, SKIP, check
from node_common import CLI, STATUS, close, library, scene_yaml

HERE = os.path.dirname(os.path.abspath(__file__))
MSG_DIR = os.path.join(ROOT, 'msg', 'msg')
DATA = os.path.join(ROOT, 'tests', 'data')
sys.path.insert(0, HERE)

import make_bag  # noqa: E402

NS = 1_000_000_000


def replay_available():
    """True when the built CLI has the replay subcommand."""
    if not os.path.exists(CLI):
        return False
    r = subprocess.run([CLI, 'replay', '--help'], capture_output=True, text=True, timeout=60)
    return r.returncode == 0


def skip_unless_replay():
    if not replay_available():
        print(f'SKIP {os.path.basename(sys.argv[0])}: `{CLI} replay --help` fails: '
              'formation-drag replay is not built yet (cargo build --release --bins)', flush=True)
        sys.exit(SKIP)


def replay(bag, out, params=None, extra=(), timeout=300):
    """Run `formation-drag replay BAG --out OUT [--params F]`."""
    args = [CLI, 'replay', str(bag), '--out', str(out)]
    if params:
        args += ['--params', str(params)]
    args += list(extra)
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout)


def check_replay_ok(r, what):
    check('panicked at' not in r.stderr, f'{what}: the replay panicked:\n{r.stderr}')
    check(r.returncode == 0, f'{what}: the replay exited {r.returncode}:\n{r.stderr}')


def params_file(ids=('lead', 'left1', 'right1'), panels=12, rate=20.0, **more):
    """A params file (the node's --params-file layout) for the tests."""
    # Each cycle's optimiser step runs to convergence, so that every cycle's
    # recommendation is the library's (`formation-drag optimize`) for its
    # poses; the default budget of a few iterations per cycle is tested in
    # tests/node_cycle.rs.
    lines = ['/**:', '  ros__parameters:', f'    rate_hz: {rate!r}',
             f'    aircraft_ids: [{", ".join(ids)}]', f'    leader: {ids[0]}',
             '    model:', f'      panels: {panels}', '    optimizer:', '      iterations_per_cycle: 40']
    for k, v in more.items():
        lines.insert(3, f'    {k}: {v}')
    f = tempfile.NamedTemporaryFile('w', prefix='bag_params.', suffix='.yaml', delete=False)
    f.write('\n'.join(lines) + '\n')
    f.close()
    return f.name


def our_typestore():
    """Jazzy's types plus formation_drag_msgs from msg/msg/*.msg."""
    from rosbags.typesys import Stores, get_typestore, get_types_from_msg
    ts = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for name in ('WingAdvice', 'FormationAdvice'):
        with open(os.path.join(MSG_DIR, f'{name}.msg')) as f:
            types.update(get_types_from_msg(f.read(), f'formation_drag_msgs/msg/{name}'))
    ts.register(types)
    return ts


def read_bag(path, typestore=None):
    """[(topic, type, log_ns, message)] in the bag's log-time order, read with
    rosbags' AnyReader. Without `typestore`, only the bag's own message
    definitions are used (what Foxglove and `ros2 bag info` rely on)."""
    from rosbags.highlevel import AnyReader
    with AnyReader([Path(path)], default_typestore=typestore) as r:
        return [(c.topic, c.msgtype, t, r.deserialize(raw, c.msgtype)) for c, t, raw in r.messages()]


def raw_messages(path):
    """[(topic, type, log_ns, raw CDR)]."""
    from rosbags.highlevel import AnyReader
    with AnyReader([Path(path)], default_typestore=our_typestore()) as r:
        return [(c.topic, c.msgtype, t, bytes(raw)) for c, t, raw in r.messages()]


def ns_of(stamp):
    return stamp.sec * NS + stamp.nanosec


def expected_topics(ids, setpoints=()):
    """What replay writes: topic -> type; `setpoints`: the trailers that
    settled at least once."""
    t = {'/drag_advice': 'formation_drag_msgs/msg/FormationAdvice',
         '/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray',
         '/drag_markers': 'visualization_msgs/msg/MarkerArray'}
    for i in ids:
        t[f'/{i}/drag_ratio'] = 'std_msgs/msg/Float64'
        t[f'/{i}/recommended_offset'] = 'geometry_msgs/msg/Vector3Stamped'
    for i in setpoints:
        t[f'/{i}/formation_setpoint'] = 'geometry_msgs/msg/PoseStamped'
    return t


def expected_cycles(log_times_ns, period_ns):
    """The clock times of the cycles: for each log time t, in order, every
    message logged at t is applied, then the clock moves to t and a cycle
    runs if t >= last + period (or t < last), last = the previous cycle's
    time rounded down to a multiple of the period; the first log time
    always cycles. (What the live node under use_sim_time does when a
    player publishes each slot's messages, then /clock = their time.)"""
    cycles, last = [], None
    for t in sorted(set(log_times_ns)):
        if last is None or t >= last + period_ns or t < last:
            cycles.append(t)
            last = t - t % period_ns
    return cycles


def inputs_until(messages, t_ns):
    """{topic: (log_ns, msg)}: the newest message per topic logged at or
    before t_ns (what a cycle at clock t_ns has applied)."""
    seen = {}
    for topic, _ty, log, msg in messages:
        if log <= t_ns:
            seen[topic] = (log, msg)
    return seen


def forward_of(q):
    """Body x axis of quaternion (x, y, z, w)."""
    x, y, z, w = q
    return (1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y))


def flight_path_offsets(positions, leader, q_leader):
    """{id: (aft, starboard, up)} of ENU positions from the leader's,
    in its flight-path frame (heading from its body x axis)."""
    f = forward_of(q_leader)
    n = math.hypot(f[0], f[1])
    along = (f[0] / n, f[1] / n)
    aft, stbd = (-along[0], -along[1]), (along[1], -along[0])
    lp = positions[leader]
    out = {}
    for i, p in positions.items():
        r = [p[k] - lp[k] for k in range(3)]
        out[i] = (r[0] * aft[0] + r[1] * aft[1], r[0] * stbd[0] + r[1] * stbd[1], r[2])
    return out


def by_topic(messages):
    out = {}
    for topic, ty, log, msg in messages:
        out.setdefault(topic, []).append((log, ty, msg))
    return out


def make(tmp, name, **options):
    """make_bag.write_bag into tmp/name; returns (path, info)."""
    path = os.path.join(tmp, name)
    info = make_bag.write_bag(path, **options)
    return path, info


def same_float(a, b, tol):
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= tol


WING_FLOATS = ('drag_ratio', 'cl', 'alpha_deg', 'roll_moment', 'height', 'input_age', 'dx', 'dy', 'dz',
               'recommended_dy', 'recommended_dz', 'correction_dy', 'correction_dz', 'predicted_drag_ratio')


def compare_advice(a, b, tol, what, skip=()):
    """Fail unless two FormationAdvice (rosbags or rclpy objects) agree."""
    check(ns_of(a.header.stamp) == ns_of(b.header.stamp) and a.header.frame_id == b.header.frame_id,
          f'{what}: headers {a.header} vs {b.header}')
    check(a.leader_id == b.leader_id and a.objective == b.objective, f'{what}: leader/objective differ')
    check([w.id for w in a.wings] == [w.id for w in b.wings], f'{what}: wing ids differ')
    for f in ('formation_drag_ratio', 'predicted_formation_drag_ratio'):
        check(same_float(getattr(a, f), getattr(b, f), tol), f'{what}: {f} {getattr(a, f)!r} vs {getattr(b, f)!r}')
    for wa, wb in zip(a.wings, b.wings):
        check(wa.status == wb.status and wa.message == wb.message,
              f'{what}: {wa.id} status {wa.status} {wa.message!r} vs {wb.status} {wb.message!r}')
        for f in WING_FLOATS:
            if f in skip:
                continue
            check(same_float(getattr(wa, f), getattr(wb, f), tol),
                  f'{what}: {wa.id}.{f} {getattr(wa, f)!r} vs {getattr(wb, f)!r} (tolerance {tol:g})')


def check_failure_output(r, out, what):
    """An unusable input: exit non-zero (not a panic) with a one-line error,
    and no output left behind unless the error says so."""
    check('panicked at' not in r.stderr, f'{what}: the replay panicked:\n{r.stderr}')
    check(r.returncode not in (0, 101), f'{what}: exit {r.returncode} (want a clean non-zero exit):\n{r.stderr}')
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    check(any('error' in ln.lower() for ln in lines), f'{what}: no error line on stderr:\n{r.stderr}')
    if os.path.exists(out):
        check(str(out) in r.stderr or os.path.basename(str(out)) in r.stderr,
              f'{what}: {out} was left behind and stderr does not say so:\n{r.stderr}')
    return r.stderr


def library_check(a, clock_ns, seen, ids, panels, rec_tol, what):
    """One cycle's advice `a` (at clock time clock_ns, having applied the
    inputs `seen`, {topic: (log_ns, msg)}) against the library evaluated
    directly: offsets by Python's trigonometry, `formation-drag solve` for
    the drag ratios, `formation-drag optimize` for the recommendation."""
    pos, quat = {}, {}
    for i in ids:
        _log, p = seen[f'/{i}/pose']
        pos[i] = (p.pose.position.x, p.pose.position.y, p.pose.position.z)
        o = p.pose.orientation
        quat[i] = (o.x, o.y, o.z, o.w)
    lead = ids[0]
    height = float(seen[f'/{lead}/altitude'][1].range)
    newest = max(ns_of(seen[f'/{i}/pose'][1].header.stamp) for i in ids)
    newest = max(newest, ns_of(seen[f'/{lead}/altitude'][1].header.stamp))
    check(ns_of(a.header.stamp) == newest, f'{what}: header stamp {ns_of(a.header.stamp)}, the newest input '
          f'applied before the cycle at {clock_ns} is stamped {newest}')
    offsets = flight_path_offsets(pos, lead, quat[lead])
    now = library('solve', scene_yaml({i: offsets[i] for i in ids}, panels, 0.25, height))
    opt = library('optimize', scene_yaml({i: offsets[i] for i in ids}, panels, 0.0, height))
    for k, i in enumerate(ids):
        w = a.wings[k]
        check(w.id == i, f'{what}: wing {k} is {w.id}')
        check(w.status in (0, 1, 2, 5), f'{what}: {i} {STATUS[w.status]} {w.message}')
        for got, want, axis in zip((w.dx, w.dy, w.dz), offsets[i], 'xyz'):
            close(got, want, 1e-6, f'{what} {i} d{axis}')
        close(w.drag_ratio, now['aircraft'][k]['cd_ratio'], 1e-6, f'{what} {i} drag ratio')
        close(w.height, height + offsets[i][2], 1e-6, f'{what} {i} height')
        close(w.input_age, (clock_ns - ns_of(seen[f'/{i}/pose'][1].header.stamp)) * 1e-9, 1e-9,
              f'{what} {i} input_age')
    close(a.formation_drag_ratio, now['total_cd_ratio'], 1e-6, f'{what} formation ratio')
    for tr in opt['trailers']:
        w = a.wings[ids.index(tr['id'])]
        close(w.recommended_dy, tr['recommended'][0], rec_tol, f"{what} {tr['id']} recommended dy")
        close(w.recommended_dz, tr['recommended'][1], rec_tol, f"{what} {tr['id']} recommended dz")

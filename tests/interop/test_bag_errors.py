#!/usr/bin/env python3
"""`formation-drag replay` on bad bags: never a panic ("panicked at" on
stderr, exit 101), never a half-written output left without saying so.

Skips (77) while `formation-drag replay --help` fails.

Unusable bags must make it exit non-zero with an error on stderr naming
the problem:
- a path that does not exist (the error names it);
- the .mcap truncated mid-way, the .db3 truncated mid-way: an error, or,
  if the replay recovers what it can read, exit 0 with a warning on
  stderr that says so (truncat/incomplete/corrupt/damaged);
- metadata.yaml missing (the error names metadata.yaml);
- the .mcap, the .db3, metadata.yaml replaced by garbage bytes;
- an --out directory that exists already (it must be left untouched).

Usable bags with bad parts must replay (exit 0) and flag, not fail:
- unknown topics (/chatter, and /lead/telemetry of a type only the bag
  defines): ignored, each named in the summary (stdout or stderr); the
  output equals that of the same bag without them;
- /left1/pose of the wrong type (geometry_msgs/msg/PointStamped): named
  with its type (stdout or stderr); left1 is never modelled (no_data or
  invalid_input); or, if the replay treats it as unusable, a non-zero exit
  naming the topic;
- a NaN pose (left1 at step 10): the cycle at its log time (which has
  applied it) has left1 invalid_input, its message saying `not finite`;
  the next good pose restores it;
- a pose in an unknown frame (right1 at step 14, `map`): invalid_input,
  the message naming `map`;
- an out-of-order stamp (left1 at step 20 stamped as step 18): refused
  and counted (diagnostics inputs_refused, last_refusal), left1 stays
  modelled on its newer pose.
"""

import os
import random
import shutil
import tempfile

from bag_common import (NS, by_topic, check_failure_output, check_replay_ok, make, ns_of, params_file,
                        raw_messages, read_bag, replay, skip_unless_replay)
from interop_common import check, run
from node_common import GOOD, STATUS

IDS = ['lead', 'left1', 'right1']
PERIOD = 50_000_000
START = 1 * NS


def storage_file(bag):
    files = [f for f in os.listdir(bag) if f.endswith(('.mcap', '.db3'))]
    check(len(files) == 1, f'{bag}: {files}')
    return os.path.join(bag, files[0])


def truncate(path):
    size = os.path.getsize(path)
    with open(path, 'r+b') as f:
        f.truncate(size // 2)


def garbage(path):
    rng = random.Random(path)
    size = max(os.path.getsize(path), 4096)
    with open(path, 'wb') as f:
        f.write(bytes(rng.randrange(256) for _ in range(size)))


def clone(tmp, src, name):
    dst = os.path.join(tmp, name)
    shutil.copytree(src, dst)   # the storage file keeps its name, as metadata.yaml lists it
    return dst


def advice_by_time(out):
    return {log: m for log, _, m in by_topic(read_bag(out))['/drag_advice']}


def wing(a, i):
    return a.wings[IDS.index(i)]


def slot(step):
    return START + step * PERIOD


def test():
    skip_unless_replay()
    tmp = tempfile.mkdtemp(prefix='bag_errors.')
    # /diagnostics every cycle (1 s by default), to be read at each slot.
    params = params_file(IDS, 12, 20.0, diagnostic_updater='{period: 0.05}')
    good, _ = make(tmp, 'good', count=3, steps=30, seed=2)
    good_db3, _ = make(tmp, 'good_db3', count=3, steps=30, seed=2, storage='sqlite3')
    n = [0]

    def out_path():
        n[0] += 1
        return os.path.join(tmp, f'out{n[0]}')

    # Unusable bags.
    out = out_path()
    missing = os.path.join(tmp, 'no_such_bag')
    r = replay(missing, out, params)
    err = check_failure_output(r, out, 'a bag that does not exist')
    check('no_such_bag' in err, f'the error does not name the missing bag:\n{err}')

    for src, what in ((good, 'mcap'), (good_db3, 'db3')):
        bag = clone(tmp, src, f'truncated_{what}')
        truncate(storage_file(bag))
        out = out_path()
        r = replay(bag, out, params)
        check('panicked at' not in r.stderr, f'truncated {what}: panic:\n{r.stderr}')
        if r.returncode == 0:
            low = r.stderr.lower()
            check(any(w in low for w in ('truncat', 'incomplete', 'corrupt', 'damaged')),
                  f'truncated {what}: exit 0 without a warning that the bag is damaged:\n{r.stderr}')
        else:
            check_failure_output(r, out, f'truncated {what}')

        bag = clone(tmp, src, f'garbage_{what}')
        garbage(storage_file(bag))
        out = out_path()
        check_failure_output(replay(bag, out, params), out, f'garbage {what}')

    bag = clone(tmp, good, 'no_metadata')
    os.unlink(os.path.join(bag, 'metadata.yaml'))
    out = out_path()
    err = check_failure_output(replay(bag, out, params), out, 'no metadata.yaml')
    check('metadata' in err, f'the error does not name metadata.yaml:\n{err}')

    bag = clone(tmp, good, 'garbage_metadata')
    garbage(os.path.join(bag, 'metadata.yaml'))
    out = out_path()
    check_failure_output(replay(bag, out, params), out, 'garbage metadata.yaml')

    # An output that exists already is refused and left alone.
    out = out_path()
    os.makedirs(out)
    with open(os.path.join(out, 'keep'), 'w') as f:
        f.write('keep')
    r = replay(good, out, params)
    err = check_failure_output(r, out, 'an existing output directory')
    check(os.listdir(out) == ['keep'], f'the existing output was changed: {os.listdir(out)}')

    # Usable bags with bad parts.
    clean_out = out_path()
    r = replay(good, clean_out, params)
    check_replay_ok(r, 'the clean bag')
    clean = raw_messages(clean_out)

    extra, _ = make(tmp, 'unknown_topics', count=3, steps=30, seed=2, unknown_topic=True)
    out = out_path()
    r = replay(extra, out, params)
    check_replay_ok(r, 'unknown topics')
    for t in ('/chatter', '/lead/telemetry'):
        check(t in r.stdout + r.stderr, f'unknown topic {t} is not named in the output:\n{r.stdout}{r.stderr}')
    check(raw_messages(out) == clean, 'unknown topics changed the output')

    wrong, _ = make(tmp, 'wrong_type', count=3, steps=30, seed=2, wrong_type=['left1'])
    out = out_path()
    r = replay(wrong, out, params)
    check('panicked at' not in r.stderr, f'wrong type: panic:\n{r.stderr}')
    said = r.stdout + r.stderr
    check('/left1/pose' in said, f'the wrong-type topic is not named:\n{said}')
    if r.returncode == 0:
        check('PointStamped' in said, f'the wrong type is not named:\n{said}')
        for log, a in sorted(advice_by_time(out).items()):
            if wing(a, 'lead').status != 5:
                continue   # no leader yet: every trailer is waiting
            w = wing(a, 'left1')
            check(w.status in (7, 8), f'cycle at {log}: left1 {STATUS[w.status]} from a PointStamped topic')
    else:
        check_failure_output(r, out, 'wrong type')

    bad, _ = make(tmp, 'bad_poses', count=3, steps=30, seed=2, nan_pose=['left1:10'],
                  unknown_frame=['right1:14'], out_of_order=['left1:20'])
    out = out_path()
    r = replay(bad, out, params)
    check_replay_ok(r, 'NaN, unknown frame and out-of-order poses')
    adv = advice_by_time(out)
    diags = {log: m for log, _, m in by_topic(read_bag(out))['/diagnostics']}

    # The cycle at slot k has applied the inputs of slot k.
    w = wing(adv[slot(10)], 'left1')
    check(w.status == 7 and 'not finite' in w.message,
          f'after the NaN pose: left1 {STATUS[w.status]} {w.message!r}, want invalid_input, not finite')
    check(wing(adv[slot(10)], 'right1').status in GOOD, 'right1 suffers from left1\'s NaN')
    check(wing(adv[slot(11)], 'left1').status in GOOD, 'left1 is not restored by its next good pose')
    w = wing(adv[slot(14)], 'right1')
    check(w.status == 7 and 'map' in w.message,
          f'after the pose in `map`: right1 {STATUS[w.status]} {w.message!r}, want invalid_input naming map')
    check(wing(adv[slot(15)], 'right1').status in GOOD, 'right1 is not restored by its next good pose')
    w = wing(adv[slot(20)], 'left1')
    check(w.status in GOOD, f'after an out-of-order pose: left1 {STATUS[w.status]} {w.message!r}, want modelled')
    check(abs(w.input_age - PERIOD * 1e-9) < 1e-9,
          f'left1 input_age {w.input_age} after the refused pose: want its newer pose of step 19')
    left = [s for s in diags[slot(20)].status if s.hardware_id == 'left1']
    check(left, 'no left1 inputs diagnostics')
    kv = {v.key: v.value for v in left[0].values}
    check(kv.get('inputs_refused') == '2' and 'older' in kv.get('last_refusal', ''),
          f'left1 diagnostics after a NaN and an out-of-order pose: {kv}')
    check(ns_of(adv[slot(20)].header.stamp) == slot(20), 'header stamp of the cycle of the out-of-order pose')
    shutil.rmtree(tmp, ignore_errors=True)


run(test)

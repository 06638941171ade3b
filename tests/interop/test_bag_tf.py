#!/usr/bin/env python3
"""`formation-drag replay` of a bag whose poses are each in its own frame,
placed by the bag's /tf_static.

make_bag.py writes one flight twice: in `world`, and with --map-frames each
aircraft's pose in `<id>/map` (moved and turned in world by
make_bag.map_frame) with /tf_static (tf2_msgs/msg/TFMessage) placing the
maps. The replay must read /tf_static (not list it as ignored) and give
the map bag the advice of the world bag: every cycle's statuses and
messages equal, every number to 1e-6 (offsets m, ratios), so the frames
were brought into world as the node does live.
"""

import os
import shutil
import tempfile

from bag_common import by_topic, check_replay_ok, compare_advice, make, params_file, read_bag, replay, skip_unless_replay
from interop_common import check, run

IDS = ['lead', 'left1', 'right1']


def test():
    skip_unless_replay()
    tmp = tempfile.mkdtemp(prefix='bag_tf.')
    params = params_file(IDS, 12, 20.0)
    world, _ = make(tmp, 'world', count=3, steps=20, seed=3)
    maps, _ = make(tmp, 'maps', count=3, steps=20, seed=3, map_frames=True)
    topics = {t for t, _, _, _ in read_bag(maps)}
    check('/tf_static' in topics and '/lead/pose' in topics, f'the map bag has {sorted(topics)}')
    frames = {m.header.frame_id for t, _, _, m in read_bag(maps) if t.endswith('/pose')}
    check(frames == {f'{i}/map' for i in IDS}, f'map bag pose frames {frames}')
    advice = {}
    for name, bag in (('world', world), ('maps', maps)):
        out = os.path.join(tmp, name + '_out')
        r = replay(bag, out, params)
        check_replay_ok(r, f'replay of the {name} bag')
        check('ignored /tf_static' not in r.stdout, f'{name}: /tf_static ignored:\n{r.stdout}')
        advice[name] = [m for _, _, m in by_topic(read_bag(out))['/drag_advice']]
    check(len(advice['maps']) == len(advice['world']) > 10,
          f"{len(advice['maps'])} cycles from the map bag, {len(advice['world'])} from the world bag")
    check(all(w.status in (0, 1, 2, 5) for w in advice['maps'][-1].wings),
          f"the map bag's last cycle: {[(w.id, w.status, w.message) for w in advice['maps'][-1].wings]}")
    for k, (a, b) in enumerate(zip(advice['maps'], advice['world'])):
        compare_advice(a, b, 1e-6, f'cycle {k}, map frames vs world')
    shutil.rmtree(tmp, ignore_errors=True)


run(test)

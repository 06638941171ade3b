#!/usr/bin/env python3
"""The rclpy simulator (launch_scripts/sim_formation.py) → formation_drag_node
→ an rclpy subscriber, with the Python bindings generated from msg/.

The simulator flies three aircraft in its V with no drift and no noise, on a
heading of 25°, the leader 20 m above ground; the node's advice must equal
the library's for the nominal V (left1 at 11 m aft, 8 m to port; right1 at
11 m aft, 8 m to starboard), as `formation-drag solve`/`optimize` give it.
"""

import rclpy

from interop_common import check, finish, run, start_script, wait_until
from node_common import GOOD, Advice, Node, close, library, scene_yaml, stopped_after, wing

PANELS = 16
OFFSETS = {'lead': (0, 0, 0), 'left1': (11, -8, 0), 'right1': (11, 8, 0)}


def test():
    rclpy.init()
    node = rclpy.create_node('sim_chain_test')
    advice = Advice(node)
    # The optimiser inline and to convergence each cycle, so that a cycle's
    # recommendation is the library's for that cycle's poses.
    fd = Node('-p', 'aircraft_ids:=[lead, left1, right1]', '-p', f'model.panels:={PANELS}', '-p', 'rate_hz:=5.0',
              '-p', 'stale_timeout_s:=1.0', '-p', 'optimizer.background:=false',
              '-p', 'optimizer.iterations_per_cycle:=40')
    sim = start_script('sim_formation.py', '--count', 3, '--noise', 0, '--drift', 0, '--heading', 25,
                       '--duration', 60, '--wait-for-subscribers', 30, '--quiet')
    with stopped_after(fd, node):
        try:
            # The V flies at 50 m/s: a cycle that took one aircraft's pose of one
            # step and another's of the next would see dx off by 2.5 m without
            # the node's time alignment. Wait for a cycle of good advice.
            def good():
                m = advice.last()
                return m is not None and all(w.status in GOOD for w in m.wings) and all(
                    abs(wing(m, i).dx - o[0]) < 1e-6 for i, o in OFFSETS.items())
            wait_until(good, 60, 'good advice for the simulated V', nodes=[node],
                       describe=advice.describe)
            msg = advice.last()
            now = library('solve', scene_yaml(OFFSETS, PANELS, 0.25, 20))
            opt = library('optimize', scene_yaml(OFFSETS, PANELS, 0.0, 20))
            for k, i in enumerate(OFFSETS):
                w = wing(msg, i)
                for got, want, axis in zip((w.dx, w.dy, w.dz), OFFSETS[i], 'xyz'):
                    # 50 m/s × 20 Hz steps: positions ~1e3 m, so ~1e-12 m of rounding.
                    close(got, want, 1e-6, f'{i} d{axis}')
                close(w.drag_ratio, now['aircraft'][k]['cd_ratio'], 1e-6, f'{i} drag ratio')
            for t in opt['trailers']:
                w = wing(msg, t['id'])
                close(w.recommended_dy, t['recommended'][0], 1e-4, f"{t['id']} recommended dy")
                close(w.recommended_dz, t['recommended'][1], 1e-4, f"{t['id']} recommended dz")
                close(w.predicted_drag_ratio, t['cd_ratio_recommended'], 1e-6, f"{t['id']} predicted")
            check(fd.alive(), 'the node exited')
        finally:
            sim.terminate()
            finish(sim, 10, 'the simulator')


run(test)

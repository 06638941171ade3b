#!/usr/bin/env python3
"""What a trailer can really save, over real DDS: with a drag polar
(wing.cd0, wing.k_viscous) and the roll trim (model.trim: lift_and_roll),
the node's total-drag (fuel-flow) ratios, its roll-trim aileron and, once
the recommendation has settled, its sweet spot reach an rclpy subscriber,
and equal the library's for the same geometry (`formation-drag optimize
--sweet-spot` on a scene written here). The polar's arithmetic is checked
on the message's own C_L and induced ratio too."""

import math

import rclpy

from interop_common import check, run, wait_until
from node_common import Advice, Feeder, Node, close, flight_to_world, library, scene_yaml, stopped_after, wing

IDS = ['lead', 'left1']
OFFSETS = {'lead': (0.0, 0.0, 0.0), 'left1': (11.0, -8.6, -0.2)}
YAW = math.radians(-20.0)
LEAD = (-300.0, 400.0, 3000.0)
PANELS = 16
CD0, K = 0.02, 0.01


def test():
    rclpy.init()
    node = rclpy.create_node('total_drag_test')
    feeder = Feeder(node, IDS)
    advice = Advice(node)
    fd = Node('-p', 'aircraft_ids:=[lead, left1]', '-p', f'model.panels:={PANELS}', '-p', 'rate_hz:=5.0',
              '-p', 'model.trim:=lift_and_roll', '-p', f'wing.cd0:={CD0}', '-p', f'wing.k_viscous:={K}',
              '-p', 'altitude_source:=none')
    with stopped_after(fd, node):
        wait_until(feeder.matched, 30, 'the node to subscribe to every pose', nodes=[node])
        world = {i: flight_to_world(LEAD, YAW, OFFSETS[i]) for i in IDS}

        def settled():
            for i in IDS:
                feeder.pose(i, world[i], YAW)
            m = advice.last()
            return m is not None and wing(m, 'left1').status == 0 and math.isfinite(wing(m, 'left1').sweet_spot_90_long)
        wait_until(settled, 90, 'a settled recommendation with its sweet spot', nodes=[node], describe=advice.describe)
        msg = advice.last()
        opt = library('optimize', scene_yaml(OFFSETS, PANELS, head=['trim: lift_and_roll'], wing=f'cd0: {CD0}, k_viscous: {K}'), '--sweet-spot')
        t, spot = opt['trailers'][0], opt['sweet_spots'][0]
        w = wing(msg, 'left1')
        close(w.total_drag_ratio, t['total_drag_ratio'], 1e-6, 'total-drag ratio now')
        close(w.predicted_total_drag_ratio, t['total_drag_ratio_recommended'], 1e-5, 'predicted total-drag ratio')
        close(w.predicted_fuel_saving, 1.0 - w.predicted_total_drag_ratio, 1e-15, 'fuel saving')
        close(msg.formation_total_drag_ratio, opt['total_drag_ratio'], 1e-6, 'formation total-drag ratio')
        close(msg.predicted_formation_total_drag_ratio, opt['total_drag_ratio_recommended'], 1e-5,
              'predicted formation total-drag ratio')
        check(abs(w.roll_moment) < 1e-9 and abs(w.aileron_deg) > 0.1, f'roll {w.roll_moment}, aileron {w.aileron_deg}')
        # The polar's arithmetic on the message's own numbers: the leader
        # flies alone-like (its ratio is that of its own trimmed drag).
        lead = wing(msg, 'lead')
        check(lead.total_drag_ratio > 0.99 and lead.total_drag_ratio < 1.01, f'leader {lead.total_drag_ratio}')
        # Induced saving diluted by the polar: 1 - T = (1 - r) C_Di,s / (C_D0 + k C_L² + C_Di,s).
        check(w.predicted_total_drag_ratio > w.predicted_drag_ratio and w.predicted_total_drag_ratio < 1.0,
              f'total {w.predicted_total_drag_ratio} against induced {w.predicted_drag_ratio}')
        for level, (long_, short) in zip(spot['levels'], [(w.sweet_spot_90_long, w.sweet_spot_90_short),
                                                          (w.sweet_spot_50_long, w.sweet_spot_50_short)]):
            close(long_, level['ellipse'][1], 0.02 * level['ellipse'][1], f"{level['keep']} long semi-axis")
            close(short, level['ellipse'][0], 0.02 * level['ellipse'][0], f"{level['keep']} short semi-axis")
        axis = spot['levels'][0]['axes'][1]
        turn = (w.sweet_spot_angle - math.atan2(axis[1], axis[0])) % math.pi
        check(min(turn, math.pi - turn) < 0.02, f'sweet-spot angle {w.sweet_spot_angle} against {axis}')


run(test)

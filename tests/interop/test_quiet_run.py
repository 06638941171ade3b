#!/usr/bin/env python3
"""A healthy run is quiet: the node, `formation-drag sim` and
`formation-drag echo` together (the demo, for a few seconds) print no WARN
or ERROR line, shut-downs included, while the advice flows (echo prints
it). An echo with no publisher says, after 3 s, what it is waiting for. The DDS stack's known noise is filtered in every binary from one
place (ros/src/node/logging.rs); the simulator and echo retire their DDS
entities in order, as the node does."""

import os
import re
import signal
import subprocess

from interop_common import ROOT, check, run
from node_common import CLI, CONFIG, NODE

NOISE = re.compile(r'\b(WARN|ERROR)\b')


def test():
    env = {k: v for k, v in os.environ.items() if k != 'RUST_LOG'}
    node = subprocess.Popen([NODE, '--ros-args', '--params-file', CONFIG],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    sim = subprocess.Popen([CLI, 'sim', '--duration', '6'],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    echo = subprocess.run([CLI, 'echo', '--count', '5', '--timeout', '30'],
                          capture_output=True, text=True, env=env, cwd=ROOT)
    sim_out, _ = sim.communicate(timeout=30)
    node.send_signal(signal.SIGINT)
    node_out, _ = node.communicate(timeout=30)
    check(echo.returncode == 0 and echo.stdout.count('lead') >= 5, f'echo printed no advice:\n{echo.stdout[:500]}{echo.stderr}')
    for name, text in [('node', node_out), ('sim', sim_out), ('echo', echo.stderr)]:
        noisy = [line for line in text.splitlines() if NOISE.search(line)]
        check(not noisy, f'{name} printed WARN/ERROR lines:\n' + '\n'.join(noisy[:10]))
    check(node.returncode == 0 and sim.returncode == 0, f'exit codes: node {node.returncode}, sim {sim.returncode}')
    # With nothing published on its topic, echo says what it waits for
    # (once, after 3 s), then times out saying so.
    lone = subprocess.run([CLI, 'echo', '--topic', '/nobody', '--count', '1', '--timeout', '5'],
                          capture_output=True, text=True, env=env, cwd=ROOT)
    check(lone.returncode != 0 and lone.stderr.count('waiting for advice on /nobody') == 1
          and 'within the timeout' in lone.stderr and '--topic /NS/drag_advice' in lone.stderr,
          f'echo on a silent topic: rc {lone.returncode}\n{lone.stderr}')
    print('OK: node, sim and echo ran and stopped without a WARN or ERROR line; a lone echo said what it waited for')


run(test)

#!/usr/bin/env python3
"""Secure DDS keeps outsiders out: a participant without certificates, or
with certificates of another CA (a second keystore), neither reads the
secured node's advice nor moves it with forged poses.

The formation's own simulator (secured) flies a V with no drift and no
noise, so every advice has each wing exactly at its nominal offset. While
it flies, the outsiders publish a noisy V (2 m noise, 5 m drift) on the same
topics, and read the advice: a `formation-drag echo` without certificates,
one with the other CA's, and a plain rclpy subscriber. Every advice the
secured echo gets meanwhile, and for ten cycles after the forgers stop,
must be the nominal one, and no outsider gets a single advice.

The check can fail: first, before the nominal V flies, the same noisy V
from the formation's own simulator enclave (authorised) moves the advice
off nominal.
"""

import math

import rclpy

from interop_common import check, run, wait_until
from node_common import Advice, Node, stopped_after
from secure_common import (ECHO_ENCLAVE, NODE_ARGS, NODE_ENCLAVE, SIM_ENCLAVE, Echo, make_keystore, nominal,
                           secured, sim, skip_unless_security_built, unsecured)

NOISY = ('--count', 3, '--noise', 2, '--drift', 5, '--seed', 9, '--heading', 25)
# How long the outsiders publish and listen, s: longer than an authorised
# participant takes to join (1 to 6 s in the control, against a running
# secured simulator), and the secured echo gets some 120 advice meanwhile.
FORGE_S = 12


def interesting(text):
    """A log without RustDDS's line per refused unprotected message."""
    return '\n'.join(line for line in text.splitlines() if 'unprotected message' not in line)[-3000:]


def moved(msg):
    """Every wing modelled, and not all at the nominal V: forged poses."""
    return all(math.isfinite(w['dx']) for w in msg['wings']) and not nominal(msg)


def test():
    keystore, other_ca = make_keystore(), make_keystore()
    skip_unless_security_built(keystore)
    env = secured(keystore)
    rclpy.init()
    node = rclpy.create_node('secure_outsider')
    plain_advice = Advice(node)
    fd = Node('--enclave', NODE_ENCLAVE, *NODE_ARGS, env=env)
    echo = Echo(env, enclave=ECHO_ENCLAVE)

    def fly(*args):
        return sim(*args, '--duration', 300, enclave=SIM_ENCLAVE, env=env)

    def back_to_nominal(what):
        k = echo.count()
        wait_until(lambda: any(nominal(m) for m in echo.since(k)), 60, what,
                   describe=lambda: f'{echo.count() - k} advice messages; node log:\n{interesting(fd.output())}')

    # The control, first: the noisy V from the formation's own simulator
    # enclave moves the advice off nominal. (Alone on the topics: a secured
    # participant joining while another secured one publishes the same
    # topics took up to ~50 s to match, docs/security.md.)
    authorised, flying = fly(*NOISY), None
    with stopped_after(fd, node):
        try:
            wait_until(lambda: any(moved(m) for m in echo.since(0)), 60, 'the advice of the authorised noisy V (the control)',
                       describe=lambda: f'node log:\n{interesting(fd.output())}')
            authorised.stop()
            flying = fly('--count', 3, '--noise', 0, '--drift', 0, '--heading', 25)
            back_to_nominal('nominal advice from the nominal V')
            first = echo.count()
            outsiders = {
                'without certificates': unsecured(),
                "with another CA's certificates": secured(other_ca),
            }
            forgers = {who: sim(*NOISY, '--duration', FORGE_S, enclave=SIM_ENCLAVE, env=e)
                       for who, e in outsiders.items()}
            readers = {who: Echo(e, enclave=ECHO_ENCLAVE, timeout=FORGE_S) for who, e in outsiders.items()}
            # rclpy spun while the outsiders publish and listen.
            wait_until(lambda: all(p.proc.poll() is not None for p in [*forgers.values(), *readers.values()]),
                       FORGE_S + 30, 'the outsiders to finish', nodes=[node])
            for who, f in forgers.items():
                code = f.wait(0, f'the forging simulator {who}')
                check(code == 0, f'the forging simulator {who} failed (exit {code}): {interesting(f.stderr())}')
            done = echo.count()
            wait_until(lambda: echo.count() >= done + 10, 30, 'ten more secured advice messages',
                       describe=lambda: f'{echo.count() - done} of them; node log:\n{interesting(fd.output())}')
            for k, m in enumerate(echo.since(first)):
                check(nominal(m), f'advice {k} after the outsiders started is off nominal: forged poses got in: {m}')
            for who, r in readers.items():
                code = r.stop()
                check(r.count() == 0 and code != 0 and 'no advice' in r.stderr(),
                      f'the echo {who} got {r.count()} advice messages (exit {code}): {interesting(r.stderr())}')
            check(not plain_advice.msgs, f'a plain rclpy subscriber got {len(plain_advice.msgs)} advice messages')
            check(fd.alive(), f'the node exited:\n{fd.output()}')
        finally:
            for p in (echo, authorised, flying):
                if p is not None:
                    p.stop()


run(test)

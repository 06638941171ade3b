#!/usr/bin/env python3
"""What goes over the wire, secured: the loopback interface of this test's
namespace is captured (a raw packet socket) while a sim → node → echo chain
exchanges poses and advice, once unsecured and once secured.

The poses' frame id (`world`) and the advice's (`lead/flight_path`) are in
every sample's payload: unsecured they are on the wire (the control: the
capture sees the samples), secured neither appears once while the echo
still gets its advice, so the data went encrypted. (Topic and type names
do still appear secured, in the DCPSTopic announcements and in the
permissions documents of the authentication handshake: docs/security.md.)
"""

import socket
import threading

from interop_common import check, run, wait_until
from node_common import Node
from secure_common import (ECHO_ENCLAVE, NODE_ARGS, NODE_ENCLAVE, SIM_ENCLAVE, Echo, make_keystore, secured, sim,
                           skip_unless_security_built, stopped_at_end, unsecured)

PAYLOAD = (b'world', b'lead/flight_path')
ADVICE = 20


def captured(env):
    """Everything on `lo` while the chain in `env` gets ADVICE advice
    messages to the echo: (bytes, advice count)."""
    sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(3))  # ETH_P_ALL
    sock.bind(('lo', 0))
    sock.settimeout(0.1)
    buf, stop = bytearray(), threading.Event()

    def capture():
        while not stop.is_set():
            try:
                buf.extend(sock.recv(70000))
            except socket.timeout:
                pass

    thread = threading.Thread(target=capture, daemon=True)
    thread.start()
    fd = Node('--enclave', NODE_ENCLAVE, *NODE_ARGS, env=env)
    flying = sim('--count', 3, '--duration', 300, enclave=SIM_ENCLAVE, env=env)
    echo = Echo(env, enclave=ECHO_ENCLAVE)
    try:
        with stopped_at_end(fd, echo, flying):
            wait_until(lambda: echo.count() >= ADVICE, 60, f'{ADVICE} advice messages at the echo')
    finally:
        stop.set()
        thread.join(5)
        sock.close()
    return bytes(buf), echo.count()


def test():
    keystore = make_keystore()
    skip_unless_security_built(keystore)
    plain, _ = captured(unsecured())
    for s in PAYLOAD:
        check(plain.count(s) > 0, f'the unsecured capture ({len(plain)} bytes) has no `{s.decode()}`: it saw no sample')
    wire, advice = captured(secured(keystore))
    for s in PAYLOAD:
        check(s not in wire, f'`{s.decode()}` in clear {wire.count(s)} times on the secured wire ({advice} advice)')


run(test)

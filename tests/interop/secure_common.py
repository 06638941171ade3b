"""Helpers for the secure DDS (SROS2) tests: a keystore made by
launch_scripts/make_keystore.sh, the ROS_SECURITY_* environment of an
enclave, and the secured RustDDS peers (`formation-drag sim` and `echo`;
the PyPI rclpy has no DDS security, docs/security.md).

The tests skip (77) when the binaries were built without the `security`
feature (`--no-default-features`); the default build has it.
"""

import atexit
import contextlib
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time

import yaml

from interop_common import SKIP, check, fail, script
from node_common import CLI, NODE

NODE_ENCLAVE = '/formation_drag/node'
SIM_ENCLAVE = '/formation_drag/sim'
ECHO_ENCLAVE = '/formation_drag/echo'

# The node on three aircraft, 10 Hz; and where the simulator's V puts
# them with no drift and no noise.
NODE_ARGS = ('-p', 'aircraft_ids:=[lead, left1, right1]', '-p', 'model.panels:=16', '-p', 'rate_hz:=10.0')
OFFSETS = {'lead': (0, 0, 0), 'left1': (11, -8, 0), 'right1': (11, 8, 0)}


def make_keystore(ids=('lead', 'left1', 'right1')):
    """A new keystore (a fresh CA) for the aircraft `ids`, removed when the
    test exits; its path."""
    root = tempfile.mkdtemp(prefix='formation_drag_keystore.')
    atexit.register(shutil.rmtree, root, True)
    path = os.path.join(root, 'keystore')
    out = subprocess.run(['bash', script('make_keystore.sh'), path, *ids], capture_output=True, text=True,
                         timeout=120)
    check(out.returncode == 0, f'make_keystore.sh failed:\n{out.stderr}')
    return path


def unsecured():
    """This environment without ROS_SECURITY_*: a participant without
    certificates."""
    return {k: v for k, v in os.environ.items() if not k.startswith('ROS_SECURITY_')}


def secured(keystore, strategy='Enforce'):
    """This environment, securing a participant with `keystore`'s files
    (its enclave from --enclave)."""
    return {**unsecured(), 'ROS_SECURITY_ENABLE': 'true', 'ROS_SECURITY_STRATEGY': strategy,
            'ROS_SECURITY_KEYSTORE': keystore}


def skip_unless_security_built(keystore):
    """Exits 77 if the node was built without the `security` feature."""
    out = subprocess.run([NODE, '--ros-args', '--enclave', '/nowhere'], capture_output=True, text=True,
                         timeout=30, env=secured(keystore))
    if 'no DDS security' in out.stderr:
        print(f'SKIP: {NODE} was built without the `security` feature', flush=True)
        sys.exit(SKIP)


class Cli:
    """`formation-drag ARGS` in `env`: stdout piped if `stdout` (else
    dropped), stderr to a file. Not a pipe: RustDDS logs every refused
    outsider's message there, and a full pipe nobody reads would stall the
    process."""

    def __init__(self, *args, env, stdout=False):
        self.err_file = tempfile.TemporaryFile('w+')
        self.proc = subprocess.Popen([CLI, *map(str, args)], stdout=subprocess.PIPE if stdout else subprocess.DEVNULL,
                                     stderr=self.err_file, text=True, env=env)

    def stderr(self):
        self.err_file.flush()
        self.err_file.seek(0)
        return self.err_file.read()

    def wait(self, timeout, what):
        """Its exit code, once it exits by itself; fails after `timeout` s."""
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            fail(f'{what} did not exit within {timeout:g} s:\n{self.stderr()[-2000:]}')

    def stop(self):
        """Stops it if still running; its exit code."""
        if self.proc.poll() is None:
            self.proc.terminate()
        try:
            return self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            return self.proc.wait()


def sim(*args, enclave=None, env):
    """`formation-drag sim ARGS [--enclave ENCLAVE]` in `env`."""
    return Cli('sim', *args, *(['--enclave', enclave] if enclave else []), env=env)


class Echo(Cli):
    """`formation-drag echo --yaml` in `env`, its advice messages parsed
    into `msgs` (dicts) as they arrive, from a thread, with their arrival
    times (wall clock) in `arrivals`."""

    def __init__(self, env, enclave=None, timeout=None):
        extra = ['--enclave', enclave] if enclave else []
        if timeout is not None:
            extra += ['--timeout', timeout]
        super().__init__('echo', '--yaml', *extra, env=env, stdout=True)
        self.msgs, self.arrivals = [], []
        self.lock = threading.Lock()
        self.thread = threading.Thread(target=self._read, daemon=True)
        self.thread.start()

    def _read(self):
        doc = []
        for line in self.proc.stdout:
            if line.rstrip('\n') == '---':
                arrived = time.time()
                with self.lock:
                    self.msgs.append(yaml.safe_load(''.join(doc)))
                    self.arrivals.append(arrived)
                doc = []
            else:
                doc.append(line)

    def count(self):
        with self.lock:
            return len(self.msgs)

    def since(self, k):
        """The messages from the k-th on."""
        with self.lock:
            return list(self.msgs[k:])

    def timed_since(self, k):
        """(arrival time, message) from the k-th on."""
        with self.lock:
            return list(zip(self.arrivals[k:], self.msgs[k:]))

    def stop(self):
        code = super().stop()
        self.thread.join(5)
        return code


def wing_of(msg, aircraft):
    for w in msg['wings']:
        if w['id'] == aircraft:
            return w
    fail(f'no wing {aircraft} in the advice')


def nominal(msg):
    """Every wing of the advice `msg` at its nominal offset: dy and dz to
    1 mm, dx to 1 m (along the track, at 50 m/s, a step of the simulator
    that runs late under load puts its stamps off its positions by a few
    ms, and the node's alignment of the poses by their stamps then moves dx
    by some cm). Of the poses alone: the optimiser's status may lag them."""
    return all(
        abs(wing_of(msg, i)[axis] - o[k]) < tol
        for i, o in OFFSETS.items() for k, (axis, tol) in enumerate((('dx', 1.0), ('dy', 1e-3), ('dz', 1e-3))))


@contextlib.contextmanager
def stopped_at_end(fd, *peers):
    """Runs the block; then, whatever happened, stops the `peers` (Cli)
    and the node `fd`; if the block passed, checks that the node exited
    cleanly."""
    try:
        yield
    finally:
        for p in peers:
            p.stop()
        code = fd.stop()
    check(code == 0, f'the node exited with {code} on SIGINT:\n{fd.output()}')

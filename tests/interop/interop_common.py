"""Helpers for the interop tests (tests/interop/test_*.py).

Each test is a plain script run by tests/interop/run.sh inside its own
loopback-only network namespace (launch_scripts/netns.sh) with the env of
tests/interop/setup_ros_env.sh sourced. A test exits 0 on success, 1 on
failure (with a message saying what was waited for and what was seen), 77
when skipped.

Never sleep for a fixed time waiting on DDS: wait on a condition (matching,
a sample arriving) with wait_until, which spins the given nodes meanwhile.
"""

import os
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
LAUNCH_SCRIPTS = os.path.join(ROOT, 'launch_scripts')
SKIP = 77


class Failure(AssertionError):
    pass


def fail(msg):
    raise Failure(msg)


def check(cond, msg):
    if not cond:
        raise Failure(msg)


def wait_until(pred, timeout, what, nodes=(), describe=None):
    """Spin `nodes` until pred() is true; fail after `timeout` seconds with
    'timed out after T s waiting for WHAT' and describe() if given."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    executor = None
    if nodes:
        executor = SingleThreadedExecutor()
        for n in nodes:
            executor.add_node(n)
    deadline = time.monotonic() + timeout
    start = time.monotonic()
    try:
        while not pred():
            if time.monotonic() > deadline:
                extra = f' ({describe()})' if describe else ''
                fail(f'timed out after {timeout:g} s waiting for {what}{extra}')
            if executor is not None:
                executor.spin_once(timeout_sec=0.02)
            else:
                time.sleep(0.02)
    finally:
        if executor is not None:
            for n in nodes:
                executor.remove_node(n)
            executor.shutdown()
    return time.monotonic() - start


def script(name):
    return os.path.join(LAUNCH_SCRIPTS, name)


def start_script(name, *args, **kw):
    """Start launch_scripts/NAME with this interpreter; stdout/stderr piped."""
    return subprocess.Popen([sys.executable, script(name), *map(str, args)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def finish(proc, timeout, what):
    """Wait for proc; fail with its output if it does not exit in time."""
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, err = proc.communicate()
        fail(f'{what} did not exit within {timeout:g} s\n--- stdout\n{out}\n--- stderr\n{err}')
    return proc.returncode, out, err


def run(test):
    """Run test(); print PASS/FAIL with the reason; exit 0/1."""
    name = os.path.basename(sys.argv[0])
    t0 = time.monotonic()
    try:
        test()
    except Failure as e:
        print(f'FAIL {name}: {e}', flush=True)
        sys.exit(1)
    print(f'PASS {name} ({time.monotonic() - t0:.1f} s)', flush=True)
    sys.exit(0)

"""Ctrl-C stops a run or a sweep promptly with KeyboardInterrupt, and the module works on.

Each case is a Python process of its own that starts a run of minutes; SIGINT is sent to it
once it is inside the run, as Ctrl-C sends it to the foreground process.
"""

import os
import select
import signal
import subprocess
import sys
import textwrap
import time

import pytest

pytestmark = pytest.mark.skipif(os.name != "posix", reason="SIGINT as a terminal sends it")

# The child prints READY just before the long call, then how it ended and the seconds it spent
# in the call; after an interrupt it runs a short scenario to show the module still works.
CHILD = """
import sys, time
import mobman
{setup}
print("READY", flush=True)
start = time.monotonic()
try:
    {call}
except KeyboardInterrupt:
    print("INTERRUPTED", time.monotonic() - start, flush=True)
    after = mobman.run(mobman.Scenario.default().with_values({{"duration": 0.5}}))
    print("AFTER", after.status, flush=True)
    sys.exit(0)
print("FINISHED", time.monotonic() - start, flush=True)
sys.exit(3)
"""

# Hours of simulated time, sampled sparsely: minutes of computing, little memory.
LONG = '{"duration": 1e6, "output.sample_period": 100.0}'

# How long the child is left inside the call before SIGINT, and the longest it may take to
# stop after it: generous, for a loaded 2-core machine (it takes about 0.05 s).
INSIDE_S = 1.0
BOUND_S = 5.0


def interrupted(tmp_path, setup, call):
    """Runs CHILD, sends SIGINT INSIDE_S after READY; the seconds to its exit and its lines."""
    script = CHILD.format(setup=textwrap.dedent(setup), call=call)
    child = subprocess.Popen(
        [sys.executable, "-c", script],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        # The import may be slow on a loaded machine, but not a minute.
        ready, _, _ = select.select([child.stdout], [], [], 60)
        assert ready, "the child did not start its call within 60 s"
        assert child.stdout.readline().strip() == "READY", child.stderr.read()
        time.sleep(INSIDE_S)
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        # Without the signal checks the call would run for minutes: the timeout fails it.
        out, err = child.communicate(timeout=60)
        took = time.monotonic() - sent
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == 0, f"exit {child.returncode}: {out}{err}"
    lines = dict(line.split(" ", 1) for line in out.splitlines())
    return took, lines


def check(took, lines):
    assert "INTERRUPTED" in lines, lines
    # It was stopped inside the call, not before it started.
    assert float(lines["INTERRUPTED"]) >= INSIDE_S, lines
    assert took < BOUND_S, f"stopped {took:.2f} s after SIGINT"
    assert lines["AFTER"] == "ok"


def test_ctrl_c_stops_a_run_with_keyboard_interrupt(tmp_path):
    took, lines = interrupted(
        tmp_path,
        f"scenario = mobman.Scenario.default().with_values({LONG})",
        "mobman.run(scenario)",
    )
    check(took, lines)


@pytest.mark.parametrize("jobs", [1, 2])
def test_ctrl_c_stops_a_sweep_with_keyboard_interrupt(tmp_path, jobs):
    # Four runs of minutes each: with one thread three have not started, with two two.
    setup = f"""
    open("base.toml", "w").write(mobman.Scenario.default().with_values({LONG}).to_toml())
    text = 'base = "base.toml"\\n[grid]\\n"controller.kd" = [200.0, 250.0, 300.0, 350.0]\\n'
    """
    took, lines = interrupted(tmp_path, setup, f"mobman.sweep(text, jobs={jobs})")
    check(took, lines)

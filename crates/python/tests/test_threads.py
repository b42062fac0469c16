"""Runs release the GIL: Python threads go on while a run runs, and two threads run two
scenarios at once."""

import hashlib
import os
import threading
import time

import pytest

import mobman

CPUS = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()


def work(scenario, n):
    for _ in range(n):
        assert mobman.run(scenario).status == "ok"


def timed(f):
    start = time.perf_counter()
    f()
    return time.perf_counter() - start


def in_two_threads(f):
    threads = [threading.Thread(target=f) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()


def test_python_threads_run_while_a_run_runs():
    # With the GIL held for the whole run, this thread could not count at all meanwhile.
    scenario = mobman.Scenario.default().with_values({"duration": 600.0})
    done = threading.Event()
    runner = threading.Thread(target=lambda: (mobman.run(scenario), done.set()))
    count = 0
    runner.start()
    while not done.is_set():
        count += 1
        time.sleep(0.0001)
    runner.join()
    assert count > 50


def assert_two_threads_gain(job):
    """Two threads doing `job` each take well under twice one thread doing it."""
    job()
    data = b"x" * 20_000_000

    def control():
        # hashlib releases the GIL: what two threads can gain on this machine right now.
        hashlib.sha256(data).digest()

    def ratios():
        # The best of five of each, interleaved, so that a moment of load does not decide it.
        one_s, two_s, control_one, control_two = [], [], [], []
        for _ in range(5):
            one_s.append(timed(job))
            two_s.append(timed(lambda: in_two_threads(job)))
            control_one.append(timed(control))
            control_two.append(timed(lambda: in_two_threads(control)))
        return min(two_s) / min(one_s), min(control_two) / min(control_one)

    # A machine shared with other work may give this process no second core for a while:
    # then even the GIL-free hash does not gain, and the measurement says nothing. It fails
    # only when the hash did gain clearly and the job did not.
    seen = []
    for _ in range(2):
        ratio, control_ratio = ratios()
        if ratio < 1.7:
            return
        seen.append((ratio, control_ratio))
    if all(c >= 1.4 for _, c in seen):
        pytest.skip(f"no second core free for long enough: (job, hash) ratios {seen}")
    pytest.fail(f"two threads took {seen[-1][0]:.2f}× one (job, hash ratios: {seen})")


@pytest.mark.skipif((CPUS or 1) < 2, reason="needs 2 CPUs")
def test_two_threads_take_well_under_twice_one():
    scenario = mobman.Scenario.default()
    assert_two_threads_gain(lambda: work(scenario, 8))


@pytest.mark.skipif((CPUS or 1) < 2, reason="needs 2 CPUs")
def test_inspect_releases_the_gil():
    # One call takes about 0.15 ms, nearly all of it in Rust: with the GIL held, two threads
    # would take twice one.
    scenario = mobman.Scenario.default()
    q, w = [0.1] * 10, [0.1] * 8

    def job():
        for _ in range(300):
            mobman.inspect(scenario, q, w)

    assert_two_threads_gain(job)

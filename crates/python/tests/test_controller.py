"""mobman.Controller: the scenario's controller, stepped by the caller's loop, gives the commands
of mobman.run's sampled-data simulation at its ticks."""

import math
import subprocess
import sys

import numpy as np
import pytest

import mobman
from conftest import ROOT, SCENARIOS

# The paper's [platform]: half width c and wheel radius r.
C, R = 0.387, 0.127


def scenario(duration=0.5, dynamic="factitious-force", limits="", **values):
    """The paper circle with a 1 kHz controller and K_d = 100 M_c* (stable at 1 kHz, where the
    paper's kd = 300 is not), noise-free; `limits` is the body of a [limits] table."""
    text = mobman.Scenario.default().to_toml().replace("kd = 300.0", "kd_inertia = 100.0")
    if limits:
        text += f"\n[limits]\n{limits}\n"
    defaults = {"duration": duration, "sensing.rate": 1000.0, "controller.dynamic": dynamic}
    return mobman.Scenario.from_toml(text).with_values({**defaults, **values})


START = np.array([0.5, -0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])  # [initial], at rest
MOVING = (
    np.array([0.6, -0.4, 0.1, 3.0, 3.2, 0.2, 0.5, 0.1, 0.1, 0.3]),
    np.array([0.9, 0.1, 0.05, 7.0, 8.0, 0.4, 0.0, 0.0, 0.0, 0.0]),
)


def g_eta(theta, eta):
    """q̇_m = G(θ) η for the paper's columns: G1 = (cosθ, sinθ, −1/c, 2/r, 0),
    G2 = (cosθ, sinθ, 1/c, 0, 2/r), G3 = (−sinθ, cosθ, 0, 0, 0)."""
    cos, sin = np.cos(theta), np.sin(theta)
    g = np.array(
        [
            [cos, cos, -sin],
            [sin, sin, cos],
            [-1.0 / C, 1.0 / C, 0.0],
            [2.0 / R, 0.0, 0.0],
            [0.0, 2.0 / R, 0.0],
        ]
    )
    return g @ eta


def test_a_controller_is_made_from_a_scenario_with_a_rate():
    controller = mobman.Controller(scenario())
    assert controller.rate == 1000.0 and controller.joints == 5
    assert controller.time is None
    assert controller.state == {"eta3r": 0.0}
    assert repr(controller) == 'Controller(joints=5, rate=1000, state=["eta3r"])'


def test_a_scenario_without_a_rate_is_refused():
    with pytest.raises(ValueError) as error:
        mobman.Controller(mobman.Scenario.default())
    assert str(error.value).startswith("`sensing.rate` = (not given) is not allowed")


@pytest.mark.parametrize("file, joints", [(None, 5), ("ur5-1khz-circle.toml", 6)])
def test_step_returns_float64_arrays_of_the_commands(file, joints):
    controller = mobman.Controller(mobman.Scenario.load(SCENARIOS / file) if file else scenario())
    assert controller.joints == joints
    q, qdot = np.zeros(5 + joints), np.zeros(5 + joints)
    q[:2] = (0.5, -0.5)
    # numpy arrays, lists and tuples alike.
    for t, args in [(0.0, (q, qdot)), (1e-3, (q.tolist(), tuple(qdot)))]:
        command = controller.step(t, *args)
        assert isinstance(command, mobman.Command)
        assert command.u.dtype.name == "float64" and command.u.shape == (2,)
        assert command.tau.dtype.name == "float64" and command.tau.shape == (joints,)
        assert isinstance(command.saturated, bool)
        assert np.all(np.isfinite(command.u)) and np.all(np.isfinite(command.tau))
        assert controller.time == t
    assert repr(command).startswith("Command(u=array([")


@pytest.mark.parametrize(
    "dynamic, names",
    [
        ("factitious-force", ["eta3r"]),
        ("adaptive-factitious-force", ["eta3r", "mu_hat", "f_hat"]),
    ],
)
def test_the_state_is_named_as_the_trajectorys_columns(dynamic, names):
    controller = mobman.Controller(scenario(dynamic=dynamic))
    assert list(controller.state) == names
    run = mobman.run(scenario(duration=0.01, dynamic=dynamic))
    assert [name for name in run.columns if name in names] == names
    # The adaptive estimates start from the controller's terrain belief.
    if "mu_hat" in names:
        assert controller.state["mu_hat"] == 0.1 and controller.state["f_hat"] == 0.5
    # The state moves with the held rate: at the second call it has integrated one period.
    controller.step(0.0, *MOVING)
    controller.step(1e-3, *MOVING)
    assert controller.state["eta3r"] != 0.0


def test_the_rival_refuses_kd_inertia_and_has_no_state():
    with pytest.raises(ValueError, match="`controller.kd_inertia` = 100 is not allowed"):
        mobman.Controller(scenario(dynamic="artificial-constraint"))
    rival = mobman.Scenario.default().with_values(
        {"sensing.rate": 20000.0, "controller.dynamic": "artificial-constraint"}
    )
    controller = mobman.Controller(rival)
    assert controller.state == {}
    assert controller.step(0.0, START, np.zeros(10)).tau.shape == (5,)


def test_reset_gives_the_same_commands_again():
    controller = mobman.Controller(scenario(dynamic="adaptive-factitious-force"))
    q, qdot = MOVING

    def commands():
        out = []
        for k in range(20):
            c = controller.step(k * 1e-3, q + 1e-3 * k * qdot, qdot)
            out.append(np.concatenate([c.u, c.tau, list(controller.state.values())]))
        return np.array(out)

    first = commands()
    assert controller.time == 19e-3
    controller.reset()
    assert controller.time is None
    assert controller.state == {"eta3r": 0.0, "mu_hat": 0.1, "f_hat": 0.5}
    again = commands()
    assert np.array_equal(first, again)
    assert not np.array_equal(first[0], first[-1])


@pytest.mark.parametrize(
    "t, q, qdot, message",
    [
        (0.0, np.zeros(9), np.zeros(10), "`q` has 9 entries, expected 10"),
        (0.0, np.zeros(10), np.zeros(11), "`qdot` has 11 entries, expected 10"),
        (0.0, [math.nan] + [0.0] * 9, np.zeros(10), "`q` entry 0 is NaN or infinite"),
        (0.0, np.zeros(10), [0.0] * 3 + [math.inf] + [0.0] * 6, "`qdot` entry 3 is NaN"),
        (math.nan, np.zeros(10), np.zeros(10), "`t` entry 0 is NaN or infinite"),
        (0.0, np.zeros((2, 5)), np.zeros(10), "`q` must be a 1-D sequence of numbers"),
        (0.0, "x, y", np.zeros(10), "`q` must be a 1-D sequence of numbers, not str"),
    ],
)
def test_bad_input_raises_value_error_naming_the_argument(t, q, qdot, message):
    controller = mobman.Controller(scenario())
    with pytest.raises(ValueError) as error:
        controller.step(t, q, qdot)
    assert str(error.value).startswith(message), str(error.value)
    assert controller.time is None


def test_time_going_backwards_is_refused_and_changes_nothing():
    controller = mobman.Controller(scenario())
    controller.step(0.0, *MOVING)
    before = controller.step(1e-3, *MOVING)
    state = controller.state
    with pytest.raises(ValueError) as error:
        controller.step(0.5e-3, *MOVING)
    message = "`t` = 0.0005 goes backwards: the last call was at t = 0.001"
    assert str(error.value).startswith(message), str(error.value)
    assert controller.time == 1e-3 and controller.state == state
    # The same time again is allowed: the state does not move, the command is the same.
    again = controller.step(1e-3, *MOVING)
    assert np.array_equal(again.u, before.u) and np.array_equal(again.tau, before.tau)


LIMITS = "side_torque = 5.0\njoint_torque = [100.0, 50.0, 10.0, 3.0, 0.05]"


@pytest.mark.parametrize("anti_windup", ["freeze", "off"])
def test_the_commands_respect_the_limits(anti_windup):
    free = mobman.Controller(scenario())
    limited = mobman.Controller(scenario(limits=f'{LIMITS}\nanti_windup = "{anti_windup}"'))
    bound = np.array([5.0, 5.0, 100.0, 50.0, 10.0, 3.0, 0.05])
    for k in range(3):
        wanted = free.step(k * 1e-3, START, np.zeros(10))
        applied = limited.step(k * 1e-3, START, np.zeros(10))
        assert not wanted.saturated and applied.saturated
        wanted = np.concatenate([wanted.u, wanted.tau])
        got = np.concatenate([applied.u, applied.tau])
        assert np.all(np.abs(got) <= bound)
        clamped = np.abs(wanted) > bound
        assert np.any(clamped)
        if k == 0:
            # Both controllers in their initial state: the clamped commands are the limits
            # with the law's sign, the others the free controller's, bit for bit.
            assert np.array_equal(got[clamped], np.copysign(bound, wanted)[clamped])
            assert np.array_equal(got[~clamped], wanted[~clamped])
    # Conditional integration holds η3r while a command is clamped; "off" integrates on.
    if anti_windup == "freeze":
        assert limited.state == {"eta3r": 0.0}
    else:
        assert limited.state["eta3r"] != 0.0
    assert free.state["eta3r"] != 0.0


def rows_to_states(columns, joints=5):
    """q and q̇ = (G(θ) η, q̇_r) of each trajectory row, as a robot's loop would measure them."""
    names = ["x", "y", "theta", "phi1", "phi2"] + [f"q{i}" for i in range(1, joints + 1)]
    q = np.column_stack([columns[n] for n in names])
    eta = np.column_stack([columns[n] for n in ("eta1", "eta2", "eta3")])
    dq_r = np.column_stack([columns[f"dq{i}"] for i in range(1, joints + 1)])
    dq_m = np.array([g_eta(th, e) for th, e in zip(columns["theta"], eta)])
    return q, np.hstack([dq_m, dq_r])


@pytest.mark.parametrize(
    "dynamic, limits",
    [
        ("factitious-force", ""),
        ("adaptive-factitious-force", ""),
        ("factitious-force", "side_torque = 30.0\njoint_torque = [100.0, 80.0, 30.0, 10.0, 0.1]"),
    ],
)
def test_a_loop_on_the_runs_states_gives_the_runs_commands(dynamic, limits):
    # One sample per tick: each row holds the state at a tick and the command computed there.
    s = scenario(dynamic=dynamic, limits=limits, **{"output.sample_period": 0.001})
    run = mobman.run(s)
    assert run.status == "ok"
    c = run.columns
    q, qdot = rows_to_states(c)
    controller = mobman.Controller(s)
    names = ["u1", "u2"] + [f"tau{i}" for i in range(1, 6)]
    state_names = list(controller.state)
    ours, saturated, states = [], [], []
    # The last row, at the end of the run, is no tick: it shows the last tick's command.
    ticks = len(c["t"]) - 1
    assert ticks == 500
    assert [c[n][-1] for n in names] == [c[n][-2] for n in names]
    for k in range(ticks):
        command = controller.step(c["t"][k], q[k], qdot[k])
        ours.append(np.concatenate([command.u, command.tau]))
        saturated.append(command.saturated)
        states.append([controller.state[n] for n in state_names])
    ours, states = np.array(ours), np.array(states)
    for i, name in enumerate(names):
        theirs = c[name][:ticks]
        scale = np.max(np.abs(theirs))
        np.testing.assert_allclose(ours[:, i], theirs, rtol=1e-9, atol=1e-9 * scale, err_msg=name)
    for i, name in enumerate(state_names):
        theirs = c[name][:ticks]
        scale = max(np.max(np.abs(theirs)), 1e-3)
        np.testing.assert_allclose(states[:, i], theirs, rtol=1e-9, atol=1e-9 * scale, err_msg=name)
    if limits:
        # The limits bind at the start and release later: both paths of the freeze are taken.
        assert any(saturated) and not all(saturated)
        assert run.metrics["max_abs_side_torque"] <= 30.0


def test_the_external_loop_example_runs():
    pytest.importorskip("scipy")
    process = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "python" / "external_loop.py")],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert process.returncode == 0, process.stderr
    lines = process.stdout.splitlines()
    assert lines[0].startswith("2000 ticks at 1000 Hz")
    last = lines[-1]
    assert last.startswith("RMS position error ")
    # The Python plant and mobman.run's simulator agree to their tolerances.
    gap = float(last.split("at most ")[1].split(" m")[0])
    assert gap < 1e-5, last


@pytest.mark.parametrize("dynamic", ["factitious-force", "adaptive-factitious-force"])
def test_an_external_loop_on_the_scenarios_plant_equals_the_run_bit_for_bit(dynamic):
    # Noisy measurements and limits that bind at the start: the loop measures, steps the
    # controller and holds its command to the next tick, as a robot's driver would.
    s = scenario(
        duration=0.5,
        dynamic=dynamic,
        limits="side_torque = 60.0\njoint_torque = [200, 150, 60, 30, 5]",
        **{
            "sensing.position": 0.002,
            "sensing.heading": 0.002,
            "sensing.joints": 0.001,
            "sensing.seed": 7,
            "output.sample_period": 0.001,
        },
    )
    columns = mobman.run(s).columns
    controller, plant = mobman.Controller(s), mobman.Plant(s)
    period = 1.0 / controller.rate
    saturated = 0
    for k in range(500):
        t = k * period
        q, qdot = plant.measure()
        command = controller.step(t, q, qdot)
        saturated += command.saturated
        exact, _ = plant.coordinates()
        assert exact[0] == columns["x"][k] and exact[5] == columns["q1"][k], k
        assert command.u[1] == columns["u2"][k] and command.tau[0] == columns["tau1"][k], k
        plant.advance(command.u, command.tau, min((k + 1) * period, 0.5))
    assert 0 < saturated < 500
    exact, _ = plant.coordinates()
    assert exact[2] == columns["theta"][-1]
    assert plant.t == 0.5


def test_a_plant_refuses_bad_input():
    plant = mobman.Plant(scenario())
    with pytest.raises(ValueError, match="`u` has 3 entries"):
        plant.advance([0.0, 0.0, 0.0], np.zeros(5), 0.001)
    with pytest.raises(ValueError, match="tau"):
        plant.advance([0.0, 0.0], np.zeros(4), 0.001)
    with pytest.raises(ValueError, match="t_next"):
        plant.advance([0.0, 0.0], np.zeros(5), 0.0)


def test_a_state_far_out_of_range_raises_and_does_not_poison_the_state():
    # It returned NaN torques, and the NaN state made every later command NaN as well.
    controller = mobman.Controller(scenario())
    controller.step(0.0, *MOVING)
    state = controller.state
    far = np.zeros(10)
    far[0] = 1e308
    with pytest.raises(ValueError) as error:
        controller.step(1e-3, far, np.full(10, 1e308))
    assert str(error.value).startswith("the command at t = 0.001 is not finite"), str(error.value)
    assert controller.time == 0.0 and controller.state == state
    command = controller.step(1e-3, *MOVING)
    assert np.isfinite(command.u).all() and np.isfinite(command.tau).all()

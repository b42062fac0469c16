"""The scenario's controller on MuJoCo's plant (mobman.contact, docs/contact.md): it runs to the
end, its columns and metrics are mobman.run's, the CLI reads its output directory, and bad input
gets errors that say what to do. Skipped without the `mujoco` extra, except the error that says
how to install it."""

import builtins
import json
import subprocess
import sys

import mobman
import mobman.contact
import numpy as np
import pytest
from conftest import ROOT, SCENARIOS


def circle(duration=20.0):
    """The paper circle with the 1 kHz controller of scenarios/robot-1khz-circle.toml."""
    return mobman.Scenario.load(SCENARIOS / "robot-1khz-circle.toml").with_values(
        {"duration": duration}
    )


@pytest.fixture(scope="module")
def circle_run(tmp_path_factory):
    pytest.importorskip("mujoco")
    out = tmp_path_factory.mktemp("circle-mujoco")
    return mobman.contact.run(circle(), out=out), out


def test_the_paper_circle_runs_to_the_end_with_mobmans_columns_and_metrics(circle_run):
    result, out = circle_run
    assert result.status == "ok", result.message
    reference = mobman.run(circle(duration=0.5))
    ours = list(result.columns)
    extra = ["slip1", "slip2", "normal_load1", "normal_load2", "normal_load3", "normal_load4"]
    assert ours == list(reference.columns) + extra
    assert result.metrics.keys() == reference.metrics.keys()
    assert result.controller_state.keys() == reference.controller_state.keys()
    assert result.columns["t"][-1] == 20.0
    assert len(result.columns["t"]) == 2001  # output.sample_period 0.01 s
    for name, values in result.columns.items():
        assert np.isfinite(values).all(), name
    assert all(np.isfinite(v) for v in result.metrics.values())
    # The wheels carry the robot: the loads sum to its weight (58.52 kg) on average.
    loads = sum(result.columns[f"normal_load{i}"] for i in range(1, 5))
    assert abs(loads[1:].mean() - 58.52 * 9.81) < 0.02 * 58.52 * 9.81
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "ok"
    assert summary["plant"]["engine"] == "mujoco"
    assert summary["plant"]["timestep"] == 5e-4
    assert summary["metrics"] == result.metrics
    header = (out / "trajectory.csv").read_text().split("\n", 1)[0]
    assert header.split(",") == ours


def test_the_same_run_gives_the_same_bits():
    pytest.importorskip("mujoco")
    a = mobman.contact.run(circle(duration=1.0))
    b = mobman.contact.run(circle(duration=1.0))
    for name in a.columns:
        assert a.columns[name].tobytes() == b.columns[name].tobytes(), name


def test_mobman_compare_and_animate_read_the_output_directory(circle_run, cli, tmp_path):
    _, out = circle_run
    process = cli("animate", out, "--quiet")
    assert process.returncode == 0, process.stderr
    assert (out / "animation.html").exists()
    process = cli("compare", out, out, "--out", tmp_path / "compare", "--quiet")
    assert process.returncode == 0, process.stderr
    assert any((tmp_path / "compare").glob("*.png"))


def test_without_mujoco_the_error_says_how_to_install_it(monkeypatch):
    real_import = builtins.__import__

    def no_mujoco(name, *args, **kwargs):
        if name == "mujoco" or name.startswith("mujoco."):
            raise ModuleNotFoundError("No module named 'mujoco'", name="mujoco")
        return real_import(name, *args, **kwargs)

    monkeypatch.delitem(sys.modules, "mujoco", raising=False)
    monkeypatch.setattr(builtins, "__import__", no_mujoco)
    with pytest.raises(ModuleNotFoundError, match=r'pip install "mobman\[mujoco\]"'):
        mobman.contact.run(circle(duration=0.1))


def test_a_scenario_mujoco_cannot_represent_is_refused_by_key():
    pytest.importorskip("mujoco")
    patched = circle(duration=0.1).to_toml() + (
        "\n[[terrain.patch]]\nx = [1.0, 2.0]\ny = [-1.0, 1.0]\nlongitudinal_friction = 0.3\n"
        "lateral_friction = 0.2\nblend = 0.5\n"
    )
    with pytest.raises(ValueError, match="terrain.patch"):
        mobman.contact.run(mobman.Scenario.from_toml(patched))
    with pytest.raises(ValueError, match="terrain.lateral_friction"):
        mobman.contact.run(circle(duration=0.1).with_values({"terrain.lateral_friction": 0.0}))


def test_without_a_rate_or_with_a_step_that_does_not_divide_the_tick_it_says_which_key():
    pytest.importorskip("mujoco")
    with pytest.raises(ValueError, match="sensing.rate"):
        mobman.contact.run(mobman.Scenario.default())
    with pytest.raises(
        ValueError, match=r"the tick 1 / `sensing.rate` = 0.001 s .* `timestep` = 0.0003 s"
    ):
        mobman.contact.run(circle(duration=0.1), timestep=3e-4)
    with pytest.raises(ValueError, match="timestep"):
        mobman.contact.run(circle(duration=0.1), timestep=-1.0)


def test_extra_columns_are_new_and_distinct_names():
    for extra, name in [(["a", "b", "a"], "a"), (["q1"], "q1"), (["slip2"], "slip2")]:
        with pytest.raises(ValueError, match=f"extra column `{name}` is "):
            mobman.ExternalRun(circle(duration=0.1), extra)


def test_a_run_that_blows_up_is_a_diverged_result(tmp_path):
    pytest.importorskip("mujoco")
    # kd_inertia T = 20 at 1 kHz: ten times the zero-order hold's bound.
    result = mobman.contact.run(
        circle(duration=2.0).with_values(
            {
                "controller.kd_inertia": 20000.0,
                "limits.side_torque": 1e9,
                "limits.joint_torque": [1e9] * 5,
            }
        ),
        out=tmp_path,
    )
    assert result.status == "diverged"
    assert "diverged at t = " in result.message
    assert json.loads((tmp_path / "summary.json").read_text())["status"] == "diverged"
    assert not (tmp_path / "trajectory.csv").exists()


def test_the_command_line_writes_the_directory_and_refuses_bad_input(tmp_path):
    pytest.importorskip("mujoco")
    scenario = tmp_path / "short.toml"
    scenario.write_text(circle(duration=0.2).to_toml())

    def run(*args):
        return subprocess.run(
            [sys.executable, "-m", "mobman.contact", *map(str, args)],
            capture_output=True,
            text=True,
            cwd=ROOT,
            check=False,
        )

    process = run(scenario, "--out", tmp_path / "out")
    assert process.returncode == 0, process.stderr
    assert "position error" in process.stdout
    assert (tmp_path / "out" / "trajectory.csv").exists()
    process = run(SCENARIOS / "paper-circle.toml", "--out", tmp_path / "none")
    assert process.returncode == 2
    assert process.stderr.startswith("error: ") and "sensing.rate" in process.stderr
    assert "Traceback" not in process.stderr

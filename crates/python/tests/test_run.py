"""mobman.run gives the CLI's trajectory.csv and summary.json numbers bit for bit."""

import pytest

import mobman
from conftest import SCENARIOS, read_json, read_trajectory, same_bits, short_circle


def check_same_as_cli(result, out):
    summary = read_json(out / "summary.json")
    assert result.status == summary["status"] == "ok"
    assert result.message is None
    assert result.metrics == summary["metrics"]
    assert set(result.metrics) == set(summary["metrics"]) and len(result.metrics) > 10
    # The wall time is the one number that differs between two runs.
    cli_solver = {k: v for k, v in summary["solver"].items() if k != "wall_time_s"}
    solver = {k: v for k, v in result.solver.items() if k != "wall_time_s"}
    assert solver == cli_solver and solver["steps"] > 0
    assert result.controller_state == summary["controller_state_final"]
    assert "eta3r" in result.controller_state
    assert result.joint_limits == summary.get("joint_limits", {})
    trajectory = read_trajectory(out / "trajectory.csv")
    assert list(result.columns) == list(trajectory)
    for name, column in trajectory.items():
        ours = result.columns[name]
        assert ours.dtype.name == "float64" and ours.ndim == 1
        assert same_bits(ours, column), name


def test_the_paper_circle_is_the_clis_bit_for_bit(cli, tmp_path):
    assert cli("run", "--out", "res", "--no-plots", "--quiet").returncode == 0
    result = mobman.run(mobman.Scenario.default())
    check_same_as_cli(result, tmp_path / "res")
    assert len(result.columns["t"]) == 6001 and result.columns["t"][-1] == 60.0


@pytest.mark.parametrize(
    "file",
    [
        "paper-square.toml",
        "studies/circle-sampled.toml",
        "studies/circle-believed-terrain.toml",
        "studies/terrain-patch.toml",
    ],
)
def test_scenario_files_are_the_clis_bit_for_bit(cli, tmp_path, file):
    # Shortened where the whole run takes seconds; the patch is crossed from t ≈ 4 s on.
    duration = {"studies/circle-sampled.toml": 3.0, "studies/terrain-patch.toml": 20.0}
    text = "\n".join(
        line for line in (SCENARIOS / file).read_text().split("\n") if not line.startswith("duration")
    )
    if file in duration:
        text = f"duration = {duration[file]}\n{text}"
    path = tmp_path / "scenario.toml"
    path.write_text(text)
    assert cli("run", path, "--out", "res", "--no-plots", "--quiet").returncode == 0
    result = mobman.run(mobman.Scenario.load(path))
    check_same_as_cli(result, tmp_path / "res")
    if "patch" in file:
        # The adaptive controller's final estimates.
        assert set(result.controller_state) == {"eta3r", "mu_hat", "f_hat"}


@pytest.mark.parametrize("file", ["ur5-circle.toml", "panda-square.toml"])
def test_urdf_arms_are_the_clis_bit_for_bit(cli, tmp_path, file):
    # The loaded scenario holds the URDF's resolved path, so its TOML runs from anywhere.
    scenario = mobman.Scenario.load(SCENARIOS / file).with_values({"duration": 4.0})
    path = tmp_path / "scenario.toml"
    path.write_text(scenario.to_toml())
    assert cli("run", path, "--out", "res", "--no-plots", "--quiet").returncode == 0
    result = mobman.run(scenario)
    check_same_as_cli(result, tmp_path / "res")
    summary = read_json(tmp_path / "res" / "summary.json")
    assert result.joint_limits == summary["joint_limits"]
    assert len(result.joint_limits["joints"]) == sum(c.startswith("tau") for c in result.columns)


def test_a_diverged_run_is_a_result_with_the_clis_message(cli, tmp_path):
    text = short_circle() + '\n[solver]\nmethod = "rk4"\nstep = 0.002\n'
    (tmp_path / "s.toml").write_text(text)
    process = cli("run", "s.toml", "--out", "res", "--no-plots", "--quiet")
    assert process.returncode == 1
    summary = read_json(tmp_path / "res" / "summary.json")
    result = mobman.run(mobman.Scenario.from_toml(text))
    assert result.status == summary["status"] == "diverged"
    assert result.message == summary["message"]
    assert result.message.startswith("diverged at t =")
    assert result.metrics == {} and result.solver == {} and result.controller_state == {}
    assert result.joint_limits == {}
    # The samples before it diverged.
    t = result.columns["t"]
    assert 0 < len(t) < 401 and t[0] == 0.0


def test_to_pandas_holds_the_columns():
    pandas = pytest.importorskip("pandas")
    result = mobman.run(mobman.Scenario.from_toml(short_circle(1.0)))
    frame = result.to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == list(result.columns)
    for name, column in result.columns.items():
        assert same_bits(frame[name].to_numpy(), column), name

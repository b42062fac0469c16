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
    "file", ["paper-square.toml", "studies/circle-sampled.toml", "studies/circle-believed-terrain.toml"]
)
def test_scenario_files_are_the_clis_bit_for_bit(cli, tmp_path, file):
    # The sampled-data study takes seconds in full: its first 3 s.
    text = (SCENARIOS / file).read_text().replace("duration = 20.0", "duration = 3.0")
    path = tmp_path / "scenario.toml"
    path.write_text(text)
    assert cli("run", path, "--out", "res", "--no-plots", "--quiet").returncode == 0
    check_same_as_cli(mobman.run(mobman.Scenario.load(path)), tmp_path / "res")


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
    assert result.metrics == {} and result.solver == {}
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

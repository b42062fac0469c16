"""mobman.sweep gives the rows of `mobman sweep`'s results.csv."""

import math

import pytest

import mobman
from conftest import cli_error, read_results, short_circle

GRID = """[grid]
"controller.kd" = [100.0, 300.0]
"controller.k1" = [0.5, 2.0]

[random]
count = 2
seed = 7
"terrain.lateral_friction" = { min = 0.3, max = 0.7 }
"""


def setup(tmp_path, body, duration=2.0):
    (tmp_path / "base.toml").write_text(short_circle(duration))
    (tmp_path / "sweep.toml").write_text(f'base = "base.toml"\n{body}')
    return tmp_path / "sweep.toml"


def same_row(ours, theirs):
    """A row of mobman.sweep against a results.csv row, wall time aside."""
    assert list(ours) == list(theirs)
    for key, text in theirs.items():
        value = ours[key]
        if key == "wall_s":
            assert value > 0
        elif key in ("status", "message"):
            assert value == text, key
        elif text == "":
            assert value is None, key
        elif isinstance(value, str):
            assert value == text, key
        else:
            assert value == float(text) and not math.isnan(value), key


def test_rows_equal_the_clis_results(cli, tmp_path):
    path = setup(tmp_path, GRID)
    process = cli("sweep", "sweep.toml", "--out", "res", "--no-plots", "--quiet", "--jobs", "2")
    assert process.returncode == 0, process.stderr
    theirs, header = read_results(tmp_path / "res" / "results.csv")
    ours = mobman.sweep(path, jobs=2)
    assert len(ours) == len(theirs) == 8
    assert [r["run"] for r in ours] == list(range(8))
    for a, b in zip(ours, theirs):
        same_row(a, b)
    # One thread gives the same rows; so does the file's text with `base` relative to the
    # current directory.
    def without_wall(rows):
        return [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]

    assert without_wall(mobman.sweep(str(path), jobs=1)) == without_wall(ours)


def test_toml_text_and_dataframe(tmp_path, monkeypatch):
    pandas = pytest.importorskip("pandas")
    path = setup(tmp_path, GRID, duration=0.5)
    rows = mobman.sweep(path)
    monkeypatch.chdir(tmp_path)
    frame = mobman.sweep(path.read_text(), dataframe=True)
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == list(rows[0])
    assert frame["run"].tolist() == list(range(8))
    for key in ["controller.kd", "terrain.lateral_friction", "position_error_rms"]:
        assert frame[key].tolist() == [r[key] for r in rows], key


def test_a_diverged_run_is_a_row_like_the_clis(cli, tmp_path):
    # RK4 is stable with the paper's gains below a step of about 1e-4 only.
    body = '[grid]\n"solver.method" = ["rk4"]\n"solver.step" = [5e-5, 0.002]\n'
    path = setup(tmp_path, body, duration=0.5)
    process = cli("sweep", "sweep.toml", "--out", "res", "--no-plots", "--quiet")
    assert process.returncode == 1
    theirs, _ = read_results(tmp_path / "res" / "results.csv")
    ours = mobman.sweep(path)
    assert [r["status"] for r in ours] == [r["status"] for r in theirs] == ["ok", "diverged"]
    for a, b in zip(ours, theirs):
        same_row(a, b)
    assert ours[1]["message"].startswith("diverged at t =")
    assert ours[1]["position_error_rms"] is None


@pytest.mark.parametrize(
    "body, key",
    [
        ('[grid]\n"controller.kx.y" = [1.0]\n', "controller.kx.y"),
        ('[grid]\n"controller.kd" = 1.0\n', "controller.kd"),
        ('[grid]\n"platform.mass" = [1.0, -1.0]\n', "platform.mass"),
        ("[random]\ncount = 0\n", "count"),
        ('[random]\ncount = 2\n"controller.kd" = { min = 2.0, max = 1.0 }\n', "controller.kd"),
        ("[grid]\ncontroller.kd = [1.0, 2.0]\n", "controller.kd"),
    ],
)
def test_bad_sweeps_raise_the_clis_message(cli, tmp_path, monkeypatch, body, key):
    setup(tmp_path, body)
    message = cli_error(cli("sweep", "sweep.toml", "--out", "res", "--no-plots"))
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError) as error:
        mobman.sweep("sweep.toml")
    assert str(error.value) == message
    assert f"`{key}`" in message


@pytest.mark.parametrize("jobs", [0, -1, -(2**70), 2**70])
def test_jobs_must_be_positive(tmp_path, jobs):
    with pytest.raises(ValueError, match="`jobs`"):
        mobman.sweep(setup(tmp_path, GRID), jobs=jobs)


@pytest.mark.parametrize("jobs", [1.5, "2", True])
def test_jobs_must_be_an_int(tmp_path, jobs):
    with pytest.raises(TypeError, match="`jobs`"):
        mobman.sweep(setup(tmp_path, GRID), jobs=jobs)


def test_a_str_naming_a_file_is_the_file_even_with_an_equals_sign(tmp_path, monkeypatch):
    path = setup(tmp_path, '[grid]\n"controller.kd" = [100.0, 300.0]\n')
    (tmp_path / "kd=sweep.toml").write_text(path.read_text())
    monkeypatch.chdir(tmp_path)
    rows = mobman.sweep("kd=sweep.toml", jobs=1)
    assert [r["controller.kd"] for r in rows] == [100.0, 300.0]
    assert [r["status"] for r in rows] == ["ok", "ok"]
    # Not a file and not a sweep's TOML either: the message says both.
    with pytest.raises(ValueError, match="is not a file, and as a sweep's TOML text"):
        mobman.sweep("kd=no-such-sweep.toml")

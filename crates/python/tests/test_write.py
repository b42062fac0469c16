"""RunResult.write, animation_html and mobman.compare give the CLI's files byte for byte."""

import html
import re

import pytest

import mobman
from conftest import SCENARIOS, short_circle

# The one number that differs between two runs.
WALL_TIME = re.compile(rb'"wall_time_s": *[-+0-9.eE]+')


def files(directory):
    """Every file in `directory` by name, summary.json's wall time masked."""
    out = {}
    for path in sorted(directory.iterdir()):
        data = path.read_bytes()
        out[path.name] = WALL_TIME.sub(b'"wall_time_s": 0', data) if path.name == "summary.json" else data
    return out


def assert_same_files(ours, cli):
    ours, cli = files(ours), files(cli)
    assert list(ours) == list(cli)
    for name in cli:
        assert ours[name] == cli[name], name


def cli_run(cli, tmp_path, text, out, returncode=0):
    path = tmp_path / f"{out}.toml"
    path.write_text(text)
    process = cli("run", path, "--out", out, "--quiet")
    assert process.returncode == returncode, process.stderr
    return tmp_path / out


def test_write_is_the_clis_run_directory(cli, tmp_path):
    text = short_circle(2.0)
    expected = cli_run(cli, tmp_path, text, "cli")
    result = mobman.run(mobman.Scenario.from_toml(text))
    # Over an earlier run's files, which must go (the adaptive controller's estimates figure).
    (tmp_path / "py").mkdir()
    (tmp_path / "py" / "terrain_estimates.png").write_bytes(b"stale")
    result.write(tmp_path / "py")
    assert_same_files(tmp_path / "py", expected)
    assert {"trajectory.csv", "summary.json", "path.png", "path.svg", "animation.html", "animation.gif"} <= set(
        files(expected)
    )


def test_write_refuses_an_empty_path_and_a_sweeps_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = mobman.run(mobman.Scenario.from_toml(short_circle(0.1)))
    with pytest.raises(ValueError, match="the output directory is empty"):
        result.write("")
    (tmp_path / "sweep").mkdir()
    (tmp_path / "sweep" / "sweep.json").write_text("{}")
    with pytest.raises(OSError, match=r"holds a sweep \(its sweep.json\)"):
        result.write(tmp_path / "sweep")
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["sweep", "sweep.json"]


def test_write_of_a_urdf_arm_is_the_clis(cli, tmp_path):
    # The loaded scenario holds the URDF's resolved path, so its TOML runs from anywhere.
    scenario = mobman.Scenario.load(SCENARIOS / "ur5-circle.toml").with_values({"duration": 1.0})
    expected = cli_run(cli, tmp_path, scenario.to_toml(), "cli")
    mobman.run(scenario).write(tmp_path / "py")
    assert_same_files(tmp_path / "py", expected)


def test_animation_html_is_the_clis_page_and_shows_in_jupyter(cli, tmp_path):
    text = short_circle(1.0)
    expected = cli_run(cli, tmp_path, text, "cli")
    result = mobman.run(mobman.Scenario.from_toml(text))
    page = result.animation_html()
    assert page.encode() == (expected / "animation.html").read_bytes()
    inline = result._repr_html_()
    srcdoc = re.fullmatch(r'<iframe srcdoc="([^"]*)"[^>]*></iframe>', inline)
    assert srcdoc is not None and html.unescape(srcdoc[1]) == page


def test_compare_is_the_clis(cli, tmp_path):
    texts = [short_circle(1.0), short_circle(1.5).replace('name = "paper-circle"', 'name = "other"')]
    dirs = [cli_run(cli, tmp_path, text, f"run{i}") for i, text in enumerate(texts)]
    process = cli("compare", *dirs, "--out", "cli", "--quiet")
    assert process.returncode == 0, process.stderr
    results = [mobman.run(mobman.Scenario.from_toml(text)) for text in texts]
    mobman.compare(results, tmp_path / "py")
    assert_same_files(tmp_path / "py", tmp_path / "cli")
    with pytest.raises(ValueError, match="at least two results, got 1"):
        mobman.compare(results[:1], tmp_path / "py")


def test_write_of_a_diverged_run_is_the_clis(cli, tmp_path):
    text = short_circle() + '\n[solver]\nmethod = "rk4"\nstep = 0.002\n'
    expected = cli_run(cli, tmp_path, text, "cli", returncode=1)
    result = mobman.run(mobman.Scenario.from_toml(text))
    assert result.status == "diverged"
    # Over a finished run's files, which must not pass for this one's.
    mobman.run(mobman.Scenario.from_toml(short_circle(1.0))).write(tmp_path / "py")
    result.write(tmp_path / "py")
    assert_same_files(tmp_path / "py", expected)
    assert set(files(expected)) == {"summary.json", "animation.html", "animation.gif"}
    with pytest.raises(ValueError, match=r"results\[1\]: the run of paper-circle diverged"):
        mobman.compare([mobman.run(mobman.Scenario.from_toml(short_circle(1.0))), result], tmp_path / "c")

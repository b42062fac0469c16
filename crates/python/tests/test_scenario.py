"""Scenarios: with_values is editing the file, and bad input raises the CLI's message."""

import pytest

import mobman
from conftest import SCENARIOS, cli_error, short_circle

CIRCLE = (SCENARIOS / "paper-circle.toml").read_text()


def edit(text, table, key, value):
    """Sets `key = value` in `[table]` of a scenario file's text, as a person would."""
    lines, here, done = text.split("\n"), None, False
    for i, line in enumerate(lines):
        if line.startswith("["):
            here = line.split("]")[0][1:]
        elif here == table and line.startswith(f"{key} = ") and not done:
            lines[i], done = f"{key} = {value}", True
    assert done, (table, key)
    return "\n".join(lines)


def test_default_is_the_paper_circle_file():
    default = mobman.Scenario.default()
    assert default == mobman.Scenario.load(SCENARIOS / "paper-circle.toml")
    assert default == mobman.Scenario.from_toml(CIRCLE)
    assert (default.name, default.duration, default.joints) == ("paper-circle", 60.0, 5)
    assert mobman.Scenario.from_toml(default.to_toml()) == default
    # Every table left out takes the paper circle's values.
    assert mobman.Scenario.from_toml('name = "paper-circle"') == default


def test_with_values_equals_editing_the_toml():
    values = {
        "controller.kd": 211.0,
        "terrain.lateral_friction": 0.37,
        "arm.link_masses.2": 1.5,
        "duration": 7,
    }
    text = edit(CIRCLE, "controller", "kd", "211.0")
    text = edit(text, "terrain", "lateral_friction", "0.37")
    text = edit(text, "arm", "link_masses", "[3.0, 2.0, 1.5, 1.0]")
    text = text.replace("duration = 60.0", "duration = 7")
    edited = mobman.Scenario.from_toml(text)
    swept = mobman.Scenario.default().with_values(values)
    assert swept == edited
    assert swept.to_toml() == edited.to_toml()
    assert swept != mobman.Scenario.default()
    assert "kd = 211.0" in swept.to_toml() and swept.duration == 7.0
    # And the runs are the same.
    a, b = mobman.run(swept.with_values({"duration": 1.0})), mobman.run(
        edited.with_values({"duration": 1.0})
    )
    assert a.metrics == b.metrics


def test_a_swept_kind_takes_its_own_defaults():
    rival = mobman.Scenario.from_toml(short_circle()).with_values(
        {"controller.dynamic": "artificial-constraint"}
    )
    edited = mobman.Scenario.from_toml(
        short_circle().replace('dynamic = "factitious-force"\nkd = 300.0\n', 'dynamic = "artificial-constraint"\nkd = 300.0\n')
    )
    assert rival == edited
    assert "x0 = 0.2" in rival.to_toml()


@pytest.mark.parametrize(
    "values, key",
    [
        ({"controller.kx": 1.0}, "controller.kx"),
        ({"nothing.kd": 1.0}, "nothing.kd"),
        ({"arm.link_masses.4": 1.0}, "arm.link_masses.4"),
        ({"controller": 1.0}, "controller"),
        ({"platform.mass": -42.0}, "platform.mass"),
        ({"terrain.lateral_friction": float("nan")}, "terrain.lateral_friction"),
        ({"trajectory.kind": "ellipse"}, "trajectory.kind"),
        ({"platform.mass": "heavy"}, "platform.mass"),
        # A key of a tagged kind with a wrong type is named itself, as in a file.
        ({"controller.kd": "stiff"}, "controller.kd"),
        ({"solver.rtol": [1e-6]}, "solver.rtol"),
        ({"arm.link_masses": [1.0, 2.0]}, "arm.link_masses"),
    ],
)
def test_bad_keys_and_values_raise_naming_the_key(values, key):
    with pytest.raises(ValueError) as error:
        mobman.Scenario.default().with_values(values)
    assert f"`{key}`" in str(error.value)


def test_a_1d_numpy_array_is_taken_as_its_list():
    np = pytest.importorskip("numpy")
    base = mobman.Scenario.default()
    masses = [1.5, 2.0, 0.5, 0.25]
    expected = base.with_values({"arm.link_masses": tuple(masses)})
    assert base.with_values({"arm.link_masses": np.array(masses)}) == expected
    assert base.with_values({"arm.link_masses": np.array(masses, dtype=np.float32)}) == expected
    # Integers of numpy's types are TOML integers, as Python's ints are.
    assert base.with_values({"arm.link_masses": np.array([1, 2, 1, 2])}) == base.with_values(
        {"arm.link_masses": [1, 2, 1, 2]}
    )
    with pytest.raises(TypeError, match="`arm.link_masses`.*1-D"):
        base.with_values({"arm.link_masses": np.ones((2, 2))})


def test_a_value_of_no_toml_type_raises_naming_the_key():
    with pytest.raises(TypeError, match="`controller.kd`"):
        mobman.Scenario.default().with_values({"controller.kd": object()})


@pytest.mark.parametrize(
    "text",
    [
        "[platform]\nmass = -42.0\n",
        '[trajectory]\nkind = "ellipse"\n',
        "[trajectory]\nside = 2.0\n",
        "[arm]\nlink_masses = [1.0]\n",
        "duration = [",
        "[controller]\nkd = inf\n",
    ],
)
def test_bad_files_raise_the_clis_message(cli, tmp_path, monkeypatch, text):
    (tmp_path / "bad.toml").write_text(text)
    message = cli_error(cli("run", "bad.toml", "--out", "res", "--no-plots"))
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError) as error:
        mobman.Scenario.load("bad.toml")
    assert str(error.value) == message
    # The text alone: the same message without the file.
    with pytest.raises(ValueError) as error:
        mobman.Scenario.from_toml(text)
    assert str(error.value) == message.replace("in scenario file bad.toml: ", "")


def test_a_wrong_type_in_a_tagged_table_raises_the_clis_message_naming_the_key(
    cli, tmp_path, monkeypatch
):
    # serde reads [controller] whole (two tagged kinds in one table); the key is named all
    # the same, with the file, the value and what is allowed.
    (tmp_path / "bad.toml").write_text('[controller]\ndynamic = "factitious-force"\nkd = "stiff"\n')
    message = cli_error(cli("run", "bad.toml", "--out", "res", "--no-plots"))
    assert message == (
        'in scenario file bad.toml: `controller.kd` = "stiff" is not allowed: '
        'invalid type: string "stiff", expected a number or an array of numbers '
        '(one per reduced velocity)'
    )
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError) as error:
        mobman.Scenario.load("bad.toml")
    assert str(error.value) == message


def test_a_missing_file_raises_the_clis_message(cli, tmp_path, monkeypatch):
    message = cli_error(cli("run", "missing.toml", "--out", "res", "--no-plots"))
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError) as error:
        mobman.Scenario.load("missing.toml")
    assert str(error.value) == message


def test_to_mjcf_gives_the_clis_xml_and_names_what_mujoco_cannot_represent(cli):
    done = cli("mjcf", SCENARIOS / "ur5-circle.toml")
    assert done.returncode == 0, done.stderr
    assert mobman.Scenario.load(SCENARIOS / "ur5-circle.toml").to_mjcf() == done.stdout
    patched = mobman.Scenario.from_toml(
        "[[terrain.patch]]\nx = [1.0, 2.0]\ny = [-1.0, 1.0]\n"
        "longitudinal_friction = 0.3\nlateral_friction = 0.2\nblend = 0.5\n"
    )
    with pytest.raises(ValueError, match=r"^`terrain.patch` = \(1 patches\) cannot be represented"):
        patched.to_mjcf()

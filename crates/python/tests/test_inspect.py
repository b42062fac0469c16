"""mobman.inspect gives the terms of `mobman inspect` bit for bit."""

import json
import math

import numpy as np
import pytest

import mobman
from conftest import SCENARIOS, cli_error, same_bits


def states(n=4, seed=5):
    rng = np.random.default_rng(seed)
    return [
        {"q": rng.uniform(-2, 2, 10).tolist(), "w": rng.uniform(-1, 1, 8).tolist()}
        for _ in range(n)
    ]


@pytest.mark.parametrize("file", [None, "studies/circle-believed-terrain.toml"])
def test_inspect_equals_the_clis_json(cli, tmp_path, file):
    given = states()
    (tmp_path / "states.json").write_text(json.dumps(given))
    args = ["inspect", "--state", "states.json"] + ([SCENARIOS / file] if file else [])
    process = cli(*args)
    assert process.returncode == 0, process.stderr
    reference = json.loads(process.stdout)
    scenario = mobman.Scenario.load(SCENARIOS / file) if file else mobman.Scenario.default()
    assert len(reference) == len(given)
    for state, terms in zip(given, reference):
        ours = mobman.inspect(scenario, state["q"], np.array(state["w"]))
        assert sorted(ours) == sorted(terms)
        for key, value in terms.items():
            expected = np.array(value, dtype=np.float64)
            assert ours[key].dtype.name == "float64", key
            assert ours[key].shape == expected.shape, key
            assert same_bits(ours[key], expected), key
        assert ours["M"].shape == (10, 10) and ours["G"].shape == (5, 3)


@pytest.mark.parametrize(
    "q, w, key",
    [
        ([0.0] * 9, [0.0] * 8, "`q` has 9 numbers"),
        ([0.0] * 10, [0.0] * 2, "`w` has 2 numbers"),
        ([0.0] * 9 + [float("inf")], [0.0] * 8, "`q[9]`"),
        ([0.0] * 10, [0.0] * 3 + [float("nan")] + [0.0] * 4, "`w[3]`"),
    ],
)
def test_bad_states_raise_the_clis_message(cli, tmp_path, q, w, key):
    with pytest.raises(ValueError) as error:
        mobman.inspect(mobman.Scenario.default(), q, w)
    assert key in str(error.value)
    if all(map(math.isfinite, q + w)):
        # JSON has no infinity or NaN: only sizes can be compared with the CLI's message.
        (tmp_path / "state.json").write_text(json.dumps({"q": q, "w": w}))
        message = cli_error(cli("inspect", "--state", "state.json"))
        assert message == "in state file state.json: " + str(error.value)


@pytest.mark.parametrize("many", [False, True])
def test_terms_that_are_not_finite_raise_naming_the_term(cli, tmp_path, many):
    # A valid state far out of the model's range: JSON would hold nulls, and the arrays None.
    q, w = [1e308] + [0.0] * 9, [1e308] + [0.0] * 7
    with pytest.raises(ValueError) as error:
        mobman.inspect(mobman.Scenario.default(), q, w)
    message = str(error.value)
    assert "the term `" in message and "is not finite" in message
    state = {"q": q, "w": w}
    (tmp_path / "state.json").write_text(json.dumps([state, state] if many else state))
    process = cli("inspect", "--state", "state.json")
    assert process.returncode == 1, process.stderr
    assert process.stdout == ""
    where = "in state file state.json: " + ("state [0]: " if many else "")
    assert process.stderr == f"error: {where}{message}\n"

"""The exported MJCF (Scenario.to_mjcf) in MuJoCo: it loads, and its masses, mass matrix and
gravity torques are mobman's (docs/contact.md). Skipped without the `mujoco` extra (the export's
errors and `mobman mjcf` are tested without it: test_scenario.py, crates/cli/tests/cli.rs)."""

import numpy as np
import pytest

import mobman
from conftest import SCENARIOS

mujoco = pytest.importorskip("mujoco")


TOLERANCE = 1e-9

# Three arm configurations per arm, away from zero so that every joint's term shows.
CONFIGURATIONS = {
    "5r": [
        [0.3, 0.7, -0.4, 0.9, -1.1],
        [-2.0, -0.5, 1.3, -0.7, 2.4],
        [1.1, 1.4, 0.2, -1.5, 0.6],
    ],
    "ur5": [
        [0.0, -1.2, 1.5, -1.8, -1.57, 0.0],
        [0.8, -0.4, -1.1, 0.6, 1.9, -2.2],
        [-2.5, -2.0, 2.1, -0.3, 0.4, 1.2],
    ],
}


def scenarios():
    return {
        "5r": mobman.Scenario.default(),
        "ur5": mobman.Scenario.load(SCENARIOS / "ur5-circle.toml"),
    }


@pytest.fixture(params=["5r", "ur5"])
def robot(request):
    scenario = scenarios()[request.param]
    model = mujoco.MjModel.from_xml_string(scenario.to_mjcf())
    return request.param, scenario, model


def arm_dofs(model, n):
    """The arm's dofs: the joints after the platform's free joint and the four wheels."""
    assert model.njnt == 1 + 4 + n
    return np.array([model.jnt_dofadr[j] for j in range(5, 5 + n)])


def full_mass_matrix(model, data):
    """mj_fullM: MuJoCo's joint-space mass matrix, dense (its signature changed in 3.10)."""
    full = np.zeros((model.nv, model.nv))
    if hasattr(data, "qM"):
        mujoco.mj_fullM(model, full, data.qM)
    else:
        mujoco.mj_fullM(model, data, full)
    return full


def at(model, scenario, q_r, pose=(1.5, -2.0, 0.7)):
    """MuJoCo's data with the platform at `pose`, upright on its wheels, the arm at `q_r`, at rest;
    and mobman's q for the same state."""
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("initial").id)
    x, y, theta = pose
    data.qpos[:7] = [x, y, data.qpos[2], np.cos(theta / 2), 0.0, 0.0, np.sin(theta / 2)]
    data.qpos[model.nq - len(q_r):] = q_r
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)
    q = np.array([x, y, theta, 0.0, 0.0, *q_r])
    return data, q


def test_mujoco_loads_the_5r_and_the_ur5(robot):
    name, scenario, model = robot
    n = scenario.joints
    assert (model.nq, model.nv, model.nu) == (7 + 4 + n, 6 + 4 + n, 4 + n)
    assert model.key("initial").qpos[7 + 4:].tolist() == pytest.approx(
        CONFIGURATIONS[name][0] if name == "ur5" else [0.0] * 5
    )
    # The wheels: gear 1/2, so a side's command u_i puts u_i/2 on each of its two wheels.
    assert model.actuator_gear[:4, 0].tolist() == [0.5] * 4


def test_the_total_mass_is_mobmans(robot):
    _, scenario, model = robot
    n = scenario.joints
    terms = mobman.inspect(scenario, [0.0] * (5 + n), [0.0] * (3 + n))
    # Everything moves with x: M_xx is the whole robot's mass, m_p + 4 m_k + the arm's.
    total = terms["M"][0, 0]
    assert abs(model.body_mass.sum() - total) <= TOLERANCE * total


def test_the_arms_mass_matrix_and_gravity_are_mobmans(robot):
    name, scenario, model = robot
    n = scenario.joints
    arm = arm_dofs(model, n)
    worst_m = worst_d = 0.0
    for q_r in CONFIGURATIONS[name]:
        data, q = at(model, scenario, q_r)
        full = full_mass_matrix(model, data)
        terms = mobman.inspect(scenario, q, np.zeros(3 + n))
        # mobman's full model: q = (x, y, θ, φ1, φ2, q_r); D is gravity, ∂V/∂q.
        m_arm, d_arm = terms["M"][5:, 5:], terms["D"][5:]
        # qfrc_bias at rest is the gravity term (what holds the arm still), same sign as D.
        worst_m = max(worst_m, np.abs(full[np.ix_(arm, arm)] - m_arm).max())
        worst_d = max(worst_d, np.abs(data.qfrc_bias[arm] - d_arm).max())
    assert worst_m <= TOLERANCE, worst_m
    assert worst_d <= TOLERANCE, worst_d


def test_the_platform_and_arm_block_is_mobmans(robot):
    """Beyond the arm: in the body coordinates (x, y, θ, q_r) the whole robot's M is mobman's,
    wheels included (their masses and yaw inertias about the centre of mass, I_p); MuJoCo's free
    joint has world-frame linear and body-frame angular velocities, so for an upright platform
    its dofs 0, 1, 5 are x, y, θ."""
    name, scenario, model = robot
    n = scenario.joints
    body = np.concatenate([[0, 1, 5], arm_dofs(model, n)])
    for q_r in CONFIGURATIONS[name]:
        data, q = at(model, scenario, q_r)
        full = full_mass_matrix(model, data)
        terms = mobman.inspect(scenario, q, np.zeros(3 + n))
        mobman_body = np.r_[0:3, 5 : 5 + n]
        diff = full[np.ix_(body, body)] - terms["M"][np.ix_(mobman_body, mobman_body)]
        assert np.abs(diff).max() <= TOLERANCE, np.abs(diff).max()

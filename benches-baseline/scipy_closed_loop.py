#!/usr/bin/env python3
"""External baseline for a whole run: the paper circle (docs/reproduction.md) in SciPy + Pinocchio.

The same simulation as ``mobman run`` on ``scenarios/paper-circle.toml``, written as a
reasonable Python user would write it:

* the model of docs/model.md, Platform to Full and reduced model: M, C, D of the arm on the moving base from Pinocchio
  (``crba``, ``computeCoriolisMatrix``, ``computeGeneralizedGravity`` on the robot that
  ``pinocchio_model.py`` beside this file builds, platform inertia included), the terrain
  resistance F, the kinematics G(θ) with the paper's factitious column, Ġ, B_e, B_e* = Gᵀ B_e and
  the reduced model M_c* = Tᵀ M T, C_c* = Tᵀ (C T + M Ṫ), D_c* = Tᵀ D, F_c* = Tᵀ F with
  T = blockdiag(G, I5), all evaluated at every right-hand side call;
* the closed loop of docs/model.md, Controllers to Closed loop and integration: Samson's kinematic controller (wrapped θ_e, analytic
  η̇_r), the Slotine-Li arm reference and the factitious-force controller with η3r integrated so
  that u3 = 0 (C_K is identically zero for the Christoffel C and is left out, as mobman does);
* state z = (q (10), w (8), η3r), integrated over 0..60 s with
  ``solve_ivp(method="LSODA", rtol=1e-7, atol=1e-9)`` (mobman's default tolerances), with
  ``t_eval`` every 0.01 s (6001 samples), and then the loop's signals (u1, u2, u3, joint torques,
  platform and joint errors) evaluated at every sample, as mobman does for its trajectory.csv.

It checks the reduced model against ``crates/mobman-dynamics/tests/data/model-default-robot.json``, times the
integration, the sample evaluation and both together (best and median of ``--repeat`` runs),
prints solve_ivp's nfev/njev, and compares the samples with
``crates/sim/tests/data/paper-circle-reference.csv`` (one row per second) and, with ``--mobman``,
with a mobman ``trajectory.csv`` (every sample).

Run (needs ``pip install pin scipy`` in the interpreter's environment)::

    /tmp/pinvenv/bin/python benches-baseline/scipy_closed_loop.py [--repeat 3]
    cargo run --release -q -- run --no-plots --quiet --out /tmp/ref_run
    /tmp/pinvenv/bin/python benches-baseline/scipy_closed_loop.py --mobman /tmp/ref_run/trajectory.csv

Exits 1 if positions differ from the reference CSV by more than ``--position-tolerance``.
Not run by CI; see README.md beside this file.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import statistics
import sys
import time
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parent))
from pinocchio_model import ARM, GRAVITY, PLATFORM, build_model  # noqa: E402

# Terrain (docs/model.md, Platform), controller and scenario (scenarios/paper-circle.toml).
MU, F_LAT, EPS = 0.1, 0.5, 0.01
K1, K2, KD, LAMBDA = 1.0, 1.0, 300.0, 1.0
RADIUS, RATE = 10.0, 0.1
ARM_OFFSET = np.array([0.0, 0.5, 0.1, 0.1, 0.3])
ARM_AMPLITUDE = np.array([3.0, 0.0, 0.0, 0.0, 0.0])
ARM_FREQUENCY = np.array([0.5, 0.0, 0.0, 0.0, 0.0])
POSE0, ARM0 = (0.5, -0.5, 0.0), (0.0,) * 5
DURATION, SAMPLE_PERIOD = 60.0, 0.01
RTOL, ATOL = 1e-7, 1e-9  # mobman's [solver] defaults (crates/sim/src/simulation.rs)

R_WHEEL, C_HALF = PLATFORM["wheel_radius"], PLATFORM["half_width"]
A_F, A_R = PLATFORM["front_axle_distance"], PLATFORM["rear_axle_distance"]
TOTAL_MASS = PLATFORM["mass"] + 4 * PLATFORM["wheel_mass"] + sum(ARM["link_masses"])
# Static normal load per wheel, front and rear.
N_FRONT = TOTAL_MASS * GRAVITY * A_R / (2 * (A_F + A_R))
N_REAR = TOTAL_MASS * GRAVITY * A_F / (2 * (A_F + A_R))


def heading_terms(theta):
    """G(θ), ∂G/∂θ and B_e(θ) (5×3 each) with the paper's G3 = (-sθ, cθ, 0, 0, 0), B3 = -G3."""
    s, c = math.sin(theta), math.cos(theta)
    g = np.array(
        [
            [c, c, -s],
            [s, s, c],
            [-1 / C_HALF, 1 / C_HALF, 0.0],
            [2 / R_WHEEL, 0.0, 0.0],
            [0.0, 2 / R_WHEEL, 0.0],
        ]
    )
    dg = np.array([[-s, -s, -c], [c, c, -s], [0, 0, 0], [0, 0, 0], [0, 0, 0]], dtype=float)
    b_e = np.array([[0, 0, s], [0, 0, -c], [0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=float)
    return g, dg, b_e


def resistance(theta, dq_m):
    """Terrain resistance F on (x, y, θ) (docs/model.md, Platform, "Friction"); the wheel entries are 0."""
    s, c = math.sin(theta), math.cos(theta)
    v_x = c * dq_m[0] + s * dq_m[1]
    v_y = -s * dq_m[0] + c * dq_m[1]
    omega = dq_m[2]
    # Contact points 1 front-left, 2 front-right, 3 rear-left, 4 rear-right.
    x_i = np.array([A_F, A_F, -A_R, -A_R])
    y_i = np.array([C_HALF, -C_HALF, C_HALF, -C_HALF])
    n_i = np.array([N_FRONT, N_FRONT, N_REAR, N_REAR])
    f_xi = MU * n_i * np.tanh((v_x - omega * y_i) / EPS)
    f_yi = F_LAT * n_i * np.tanh((v_y + omega * x_i) / EPS)
    f_x, f_y = f_xi.sum(), f_yi.sum()
    m_r = np.dot(x_i, f_yi) - np.dot(y_i, f_xi)
    return np.array([c * f_x - s * f_y, s * f_x + c * f_y, m_r])


class Reduced(NamedTuple):
    m_c: np.ndarray  # 8×8
    c_c: np.ndarray  # 8×8
    d_c: np.ndarray  # 8
    f_c: np.ndarray  # 8
    b_e_star: np.ndarray  # 3×3
    real_input: np.ndarray  # 3×2, Gᵀ B
    dq: np.ndarray  # 10, (G η, q̇_r)


class RobotModel:
    """The full model from Pinocchio and its reduction to auxiliary velocities (docs/model.md, Full and reduced model)."""

    def __init__(self):
        self.model = build_model(wheels=True)
        self.data = self.model.createData()

    def full(self, q, dq):
        """M (platform inertia included), C (Christoffel), D, F at (q, q̇)."""
        m = pin.crba(self.model, self.data, q)
        m = np.triu(m) + np.triu(m, 1).T  # crba fills the upper triangle only
        c = pin.computeCoriolisMatrix(self.model, self.data, q, dq).copy()
        d = pin.computeGeneralizedGravity(self.model, self.data, q).copy()
        f = np.zeros(10)
        f[:3] = resistance(q[2], dq[:5])
        return m, c, d, f

    def reduced(self, q, w):
        g, dg, b_e = heading_terms(q[2])
        t = np.zeros((10, 8))
        t[:5, :3] = g
        t[5:, 3:] = np.eye(5)
        dq = t @ w
        t_dot = np.zeros((10, 8))
        t_dot[:5, :3] = dg * dq[2]  # Ġ = ∂G/∂θ · θ̇
        m, c, d, f = self.full(q, dq)
        return Reduced(
            m_c=t.T @ m @ t,
            c_c=t.T @ (c @ t + m @ t_dot),
            d_c=t.T @ d,
            f_c=t.T @ f,
            b_e_star=g.T @ b_e,
            real_input=g.T[:, 3:5],  # Gᵀ B with B = [e4 e5]
            dq=dq,
        )


def wrap_angle(a):
    """a wrapped into (-π, π]."""
    w = a - 2 * math.pi * round(a / (2 * math.pi))
    return w + 2 * math.pi if w <= -math.pi else w


def sinc_and_derivative(x):
    if abs(x) < 1e-4:
        return 1 - x * x / 6, -x / 3 + x**3 / 30
    s, c = math.sin(x), math.cos(x)
    return s / x, (x * c - s) / (x * x)


def desired_circle(t):
    """(x_d, y_d, θ_d, v_d, ω_d); v_d and ω_d are constant."""
    s, c = math.sin(RATE * t), math.cos(RATE * t)
    return RADIUS * s, RADIUS * (1 - c), RATE * t, RADIUS * RATE, RATE


def samson(t, pose, velocity):
    """Samson's law (docs/model.md, Controllers): η_r = (η1r, η2r), its exact rate, and (x_e, y_e, θ_e)."""
    x, y, theta = pose
    dx, dy, dtheta = velocity
    x_d, y_d, theta_d, v_d, omega_d = desired_circle(t)
    s, c = math.sin(theta), math.cos(theta)
    ex, ey = x_d - x, y_d - y
    dex, dey = v_d * math.cos(theta_d) - dx, v_d * math.sin(theta_d) - dy
    x_e = c * ex + s * ey
    y_e = -s * ex + c * ey
    theta_e = wrap_angle(theta_d - theta)
    dx_e = dtheta * y_e + c * dex + s * dey
    dy_e = -dtheta * x_e - s * dex + c * dey
    dtheta_e = omega_d - dtheta
    sc, dsc = sinc_and_derivative(theta_e)
    v_r = K1 * x_e + v_d * math.cos(theta_e)
    omega_r = omega_d + K2 * theta_e + v_d * y_e * sc
    dv_r = K1 * dx_e - v_d * math.sin(theta_e) * dtheta_e  # v̇_d = 0
    domega_r = K2 * dtheta_e + v_d * dy_e * sc + v_d * y_e * dsc * dtheta_e  # ω̇_d = 0
    eta_r = np.array([v_r - C_HALF * omega_r, v_r + C_HALF * omega_r]) / 2
    deta_r = np.array([dv_r - C_HALF * domega_r, dv_r + C_HALF * domega_r]) / 2
    return eta_r, deta_r, (x_e, y_e, theta_e)


def slotine_li(t, q_r, dq_r):
    """e_q, q̇_ref, q̈_ref (docs/model.md, Controllers) for q_rd = offset + amplitude sin(frequency t)."""
    ph = ARM_FREQUENCY * t
    q_d = ARM_OFFSET + ARM_AMPLITUDE * np.sin(ph)
    dq_d = ARM_AMPLITUDE * ARM_FREQUENCY * np.cos(ph)
    ddq_d = -ARM_AMPLITUDE * ARM_FREQUENCY**2 * np.sin(ph)
    e_q = q_r - q_d
    return e_q, dq_d - LAMBDA * e_q, ddq_d - LAMBDA * (dq_r - dq_d)


class Signals(NamedTuple):
    reduced: Reduced
    u: np.ndarray  # (u1, u2, u3)
    tau: np.ndarray  # joint torques u_r
    eta3r_dot: float
    platform_errors: tuple
    e_q: np.ndarray
    e: np.ndarray  # w - w_r


def signals(robot, t, z):
    """Every signal of the loop at (t, z), docs/model.md, Controllers: the factitious-force controller."""
    q, w, eta3r = z[:10], z[10:18], z[18]
    r = robot.reduced(q, w)
    eta_r, deta_r, errors = samson(t, q[:3], r.dq[:3])
    e_q, dq_ref, ddq_ref = slotine_li(t, q[5:], w[3:])
    w_r = np.concatenate([eta_r, [eta3r], dq_ref])
    dw_r = np.concatenate([deta_r, [0.0], ddq_ref])  # η̇3r = 0 here, added below
    e = w - w_r
    tau = r.m_c @ dw_r + r.c_c @ w_r + r.d_c + r.f_c - KD * e
    b_inv = np.linalg.inv(r.b_e_star)
    beta = b_inv[2]  # row 3 of (B_c*)⁻¹ restricted to its non-zero block
    eta3r_dot = -(beta @ tau[:3]) / (beta @ r.m_c[:3, 2])  # makes u3 = β·τ = 0
    tau = tau + r.m_c[:, 2] * eta3r_dot
    return Signals(r, b_inv @ tau[:3], tau[3:], eta3r_dot, errors, e_q, e)


def rhs(robot, t, z):
    """ż of docs/model.md, Closed loop and integration: the plant feels the real inputs (u1, u2, u_r) only."""
    s = signals(robot, t, z)
    r = s.reduced
    force = np.concatenate([r.real_input @ s.u[:2], s.tau])
    force -= r.c_c @ z[10:18] + r.d_c + r.f_c
    dw = np.linalg.solve(r.m_c, force)
    return np.concatenate([r.dq, dw, [s.eta3r_dot]])


COLUMNS = ["x", "y", "theta", "eta1", "eta2", "eta3", "q1", "q2", "q3", "q4", "q5"]
COLUMNS += ["x_e", "y_e", "theta_e", "e_q1", "e_q2", "e_q3", "e_q4", "e_q5"]
COLUMNS += ["u1", "u2", "u3", "tau1", "tau2", "tau3", "tau4", "tau5"]


def evaluate_samples(robot, ts, zs):
    """The loop's signals at every sample, as named columns (zs is 19 × n, as solve_ivp's y)."""
    rows = np.empty((len(ts), 16))
    for k, t in enumerate(ts):
        s = signals(robot, t, zs[:, k])
        rows[k] = np.concatenate([s.platform_errors, s.e_q, s.u, s.tau])
    out = {"t": ts}
    for i, name in enumerate(["x", "y", "theta"]):
        out[name] = zs[i]
    for i, name in enumerate(["eta1", "eta2", "eta3"]):
        out[name] = zs[10 + i]
    for i in range(5):
        out[f"q{i + 1}"] = zs[5 + i]
    for i, name in enumerate(COLUMNS[11:]):
        out[name] = rows[:, i]
    return out


def initial_state():
    z0 = np.zeros(19)
    z0[:3] = POSE0
    z0[5:10] = ARM0
    return z0


def simulate(robot):
    ts = np.arange(round(DURATION / SAMPLE_PERIOD) + 1) * SAMPLE_PERIOD
    start = time.perf_counter()
    sol = solve_ivp(
        lambda t, z: rhs(robot, t, z),
        (0.0, DURATION),
        initial_state(),
        method="LSODA",
        rtol=RTOL,
        atol=ATOL,
        t_eval=ts,
    )
    mid = time.perf_counter()
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    samples = evaluate_samples(robot, sol.t, sol.y)
    end = time.perf_counter()
    return sol, samples, mid - start, end - mid


def check_model(robot, reference: Path) -> float:
    """Largest difference of M_c, C_c, D_c, F_c from model-default-robot.json."""
    worst = 0.0
    for s in json.loads(reference.read_text()):
        q, w = np.array(s["state"]["q"]), np.array(s["state"]["w"])
        r = robot.reduced(q, w)
        for key, mine in [("M_c", r.m_c), ("C_c", r.c_c), ("D_c", r.d_c), ("F_c", r.f_c)]:
            worst = max(worst, float(np.max(np.abs(mine - np.array(s[key])))))
    return worst


def read_csv(path: Path):
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def compare(samples, other, label):
    """Max |Δ| per column at the other file's times (which must be on the 0.01 s grid)."""
    idx = np.rint(other["t"] / SAMPLE_PERIOD).astype(int)
    if np.max(np.abs(samples["t"][idx] - other["t"])) > 1e-9:
        raise ValueError(f"{label}: times are not on the {SAMPLE_PERIOD} s grid")
    print(f"max |Δ| against {label} ({len(idx)} rows):")
    diffs = {}
    for name in COLUMNS:
        if name in other:
            delta = samples[name][idx] - other[name]
            if name == "theta_e":
                delta = (delta + math.pi) % (2 * math.pi) - math.pi
            diffs[name] = float(np.max(np.abs(delta)))
    groups = [COLUMNS[0:3], COLUMNS[3:6], COLUMNS[6:11], COLUMNS[11:14], COLUMNS[14:19]]
    groups += [COLUMNS[19:22], COLUMNS[22:27]]
    for group in groups:
        print("  " + "  ".join(f"{n} {diffs[n]:.2e}" for n in group if n in diffs))
    return diffs


def main(argv=None) -> int:
    here = Path(__file__).resolve().parent
    ref_dir = here.parent / "crates" / "sim" / "tests" / "data"
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="timed runs (at least 3)")
    parser.add_argument(
        "--reference", type=Path, default=ref_dir / "paper-circle-reference.csv"
    )
    parser.add_argument(
        "--model-reference",
        type=Path,
        default=here.parent / "crates" / "mobman-dynamics" / "tests" / "data" / "model-default-robot.json",
    )
    parser.add_argument("--mobman", type=Path, help="a mobman trajectory.csv to compare with")
    parser.add_argument("--position-tolerance", type=float, default=1e-5)
    args = parser.parse_args(argv)
    if args.repeat < 3:
        parser.error("--repeat must be at least 3")

    import scipy

    robot = RobotModel()
    print(f"Pinocchio {pin.__version__}, SciPy {scipy.__version__}, numpy {np.__version__}")
    print(
        f"reduced model vs {args.model_reference.name}: "
        f"max |Δ| (M_c, C_c, D_c, F_c) = {check_model(robot, args.model_reference):.2e}"
    )

    integration, sampling, totals = [], [], []
    for k in range(args.repeat):
        sol, samples, t_int, t_samp = simulate(robot)
        integration.append(t_int)
        sampling.append(t_samp)
        totals.append(t_int + t_samp)
        print(f"run {k + 1}: integration {t_int:.3f} s, samples {t_samp:.3f} s, "
              f"total {t_int + t_samp:.3f} s")
    print(f"LSODA rtol {RTOL:g}, atol {ATOL:g}, 0..{DURATION:g} s, {len(sol.t)} samples: "
          f"nfev {sol.nfev}, njev {sol.njev}, nlu {sol.nlu}")
    print(f"timing over {args.repeat} runs:")
    for name, values in [("integration", integration), ("samples", sampling),
                         ("total", totals)]:
        print(f"  {name:12s} best {min(values):7.3f} s   median {statistics.median(values):7.3f} s")
    print(f"max |u3| over the samples: {np.max(np.abs(samples['u3'])):.2e}")

    diffs = compare(samples, read_csv(args.reference), args.reference.name)
    if args.mobman:
        compare(samples, read_csv(args.mobman), str(args.mobman))
    worst_position = max(diffs["x"], diffs["y"])
    ok = worst_position <= args.position_tolerance
    print(f"positions against the reference: {'OK' if ok else 'FAILED'} "
          f"({worst_position:.2e} m, tolerance {args.position_tolerance:g} m)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""External baseline for the model terms: the paper's robot (docs/model.md, Platform to Full and reduced model) in Pinocchio.

Builds the default robot of docs/model.md, The arm as a Pinocchio kinematic tree with the same ten
generalized coordinates as mobman, ``q = (x, y, θ, φ1, φ2, q1, …, q5)``:

* x, y: prismatic joints along the world x and y axes (massless bodies);
* θ: revolute about z; its body is the platform, mass ``m_t = m_p + 4 m_k`` at the origin and
  yaw inertia ``I_p = I_z + 4 I_zz + m_k Σ d_i²`` (the platform block ``diag(m_t, m_t, I_p)``);
* φ1, φ2: two free revolute joints on the platform about its lateral axis, each a massless body
  with spin inertia ``I_w = ½ m_k r²`` about that axis only. They are decoupled from everything
  else (M gets ``I_w`` on the diagonal, C and D nothing), and are kept so that the problem has
  the same size (nv = 10) as mobman's ``full_model``; ``--no-wheels`` drops them (nv = 8);
* the 5R arm exactly as in docs/model.md, The arm: joint 1 about the platform's z at the mount ``p_0``,
  joints 2-4 about the local -y axis, joint 5 a roll about local x at joint 4, three thin rods
  and the gripper box with the inertias of the spec.

It then

1. checks M (crba, upper triangle mirrored), C (computeCoriolisMatrix, at q̇ = (G η, q̇_r)) and
   D (computeGeneralizedGravity) against ``model-default-robot.json`` (the independent reference
   committed in crates/mobman-dynamics/tests/data) at its five states, and
2. times ``crba + computeCoriolisMatrix + computeGeneralizedGravity`` at one state (the same
   state as mobman's ``full_model`` criterion bench) with ``timeit``: best and median of
   several repeats of many calls each, in µs per state, and each function alone.

Not run by CI; see README.md beside this file.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import timeit
from pathlib import Path

import numpy as np
import pinocchio as pin

# Defaults of docs/model.md, Platform, The arm, the scenario keys (docs/cli.md).
PLATFORM = dict(
    mass=42.0,
    wheel_mass=2.38,
    inertia_z=5.0,
    wheel_inertia_z=0.15,
    wheel_radius=0.127,
    half_width=0.387,
    front_axle_distance=0.365,
    rear_axle_distance=0.365,
)
ARM = dict(
    mount=(0.0, 0.0, 0.0),
    link_lengths=(1.0, 1.0, 0.5, 0.5),
    link_masses=(3.0, 2.0, 1.0, 1.0),
    gripper_box=(0.5, 0.3, 0.3),
)
GRAVITY = 9.81

# The state of crates/mobman-dynamics/benches/dynamics.rs.
BENCH_Q = [0.5, -0.5, 0.3, 0.0, 0.0, 0.2, 0.6, -0.4, 0.3, 0.1]
BENCH_W = [0.3, 0.7, 0.2, 0.5, -0.4, 0.6, 0.3, 1.0]


def platform_terms(p=PLATFORM):
    """m_t, I_p, I_w of docs/model.md, Platform."""
    m_t = p["mass"] + 4.0 * p["wheel_mass"]
    c = p["half_width"]
    d2 = 2.0 * (p["front_axle_distance"] ** 2 + c**2) + 2.0 * (p["rear_axle_distance"] ** 2 + c**2)
    i_p = p["inertia_z"] + 4.0 * p["wheel_inertia_z"] + p["wheel_mass"] * d2
    i_w = 0.5 * p["wheel_mass"] * p["wheel_radius"] ** 2
    return m_t, i_p, i_w


def rod_inertia(mass, length, com, diag):
    return pin.Inertia(mass, np.array(com, dtype=float), np.diag(np.array(diag, dtype=float)))


def build_model(wheels: bool = True) -> pin.Model:
    """The paper's robot as a Pinocchio model; q ordered as mobman's (x, y, θ, [φ1, φ2], q_r)."""
    m_t, i_p, i_w = platform_terms()
    l1, l2, l3, _l4 = ARM["link_lengths"]
    m1, m2, m3, m4 = ARM["link_masses"]
    bx, by, bz = ARM["gripper_box"]
    eye = pin.SE3.Identity()
    minus_y = np.array([0.0, -1.0, 0.0])

    model = pin.Model()
    model.gravity = pin.Motion(np.array([0.0, 0.0, -GRAVITY, 0.0, 0.0, 0.0]))
    jx = model.addJoint(0, pin.JointModelPX(), eye, "x")
    jy = model.addJoint(jx, pin.JointModelPY(), eye, "y")
    jth = model.addJoint(jy, pin.JointModelRZ(), eye, "theta")
    # Platform block diag(m_t, m_t, I_p): the whole platform rides on the θ joint. Its roll and
    # pitch inertias never enter (the base only translates in the plane and yaws).
    model.appendBodyToJoint(jth, pin.Inertia(m_t, np.zeros(3), np.diag([0.0, 0.0, i_p])), eye)
    if wheels:
        for name in ("phi1", "phi2"):
            # Spin axis: the platform's lateral axis; inertia I_w about it and nothing else, so
            # the yaw inertia stays I_p (the wheels' I_zz is already in it).
            jw = model.addJoint(jth, pin.JointModelRY(), eye, name)
            model.appendBodyToJoint(jw, pin.Inertia(0.0, np.zeros(3), np.diag([0.0, i_w, 0.0])), eye)

    # Arm, docs/model.md, The arm.
    j1 = model.addJoint(
        jth, pin.JointModelRZ(), pin.SE3(np.eye(3), np.array(ARM["mount"], dtype=float)), "q1"
    )
    model.appendBodyToJoint(
        j1, rod_inertia(m1, l1, (0, 0, l1 / 2), (m1 * l1**2 / 12, m1 * l1**2 / 12, 0.0)), eye
    )
    j2 = model.addJoint(
        j1, pin.JointModelRevoluteUnaligned(minus_y), pin.SE3(np.eye(3), np.array([0, 0, l1])), "q2"
    )
    model.appendBodyToJoint(
        j2, rod_inertia(m2, l2, (l2 / 2, 0, 0), (0.0, m2 * l2**2 / 12, m2 * l2**2 / 12)), eye
    )
    j3 = model.addJoint(
        j2, pin.JointModelRevoluteUnaligned(minus_y), pin.SE3(np.eye(3), np.array([l2, 0, 0])), "q3"
    )
    model.appendBodyToJoint(
        j3, rod_inertia(m3, l3, (l3 / 2, 0, 0), (0.0, m3 * l3**2 / 12, m3 * l3**2 / 12)), eye
    )
    j4 = model.addJoint(
        j3, pin.JointModelRevoluteUnaligned(minus_y), pin.SE3(np.eye(3), np.array([l3, 0, 0])), "q4"
    )
    # The body between joints 4 and 5 has no mass.
    j5 = model.addJoint(j4, pin.JointModelRX(), eye, "q5")
    box = m4 / 12.0 * np.array([by**2 + bz**2, bx**2 + bz**2, bx**2 + by**2])
    model.appendBodyToJoint(j5, pin.Inertia(m4, np.array([bx / 2, 0.0, 0.0]), np.diag(box)), eye)
    return model


def g_matrix(theta, p=PLATFORM):
    """G(θ) of docs/model.md, Platform with the paper's factitious column (5×3)."""
    c, r = p["half_width"], p["wheel_radius"]
    ct, st = math.cos(theta), math.sin(theta)
    return np.array(
        [
            [ct, ct, -st],
            [st, st, ct],
            [-1.0 / c, 1.0 / c, 0.0],
            [2.0 / r, 0.0, 0.0],
            [0.0, 2.0 / r, 0.0],
        ]
    )


def velocity(q, w):
    """q̇ = (G η, q̇_r), 10 entries."""
    q = np.asarray(q, dtype=float)
    w = np.asarray(w, dtype=float)
    return np.concatenate([g_matrix(q[2]) @ w[:3], w[3:]])


WHEEL_IDX = [3, 4]


def to_pin(v, wheels):
    v = np.asarray(v, dtype=float)
    return v if wheels else np.delete(v, WHEEL_IDX)


def terms(model, data, q, dq):
    """Full M (mirrored), C, D as numpy arrays."""
    m = pin.crba(model, data, q).copy()
    m = np.triu(m) + np.triu(m, 1).T
    c = pin.computeCoriolisMatrix(model, data, q, dq).copy()
    d = pin.computeGeneralizedGravity(model, data, q).copy()
    return m, c, d


def check(model, reference: Path, wheels: bool) -> float:
    data = model.createData()
    states = json.loads(reference.read_text())
    worst = {"M": 0.0, "C": 0.0, "D": 0.0}
    keep = [i for i in range(10) if wheels or i not in WHEEL_IDX]
    for k, s in enumerate(states):
        q10 = np.array(s["state"]["q"], dtype=float)
        dq10 = velocity(q10, s["state"]["w"])
        m, c, d = terms(model, data, to_pin(q10, wheels), to_pin(dq10, wheels))
        ref_m = np.array(s["M"])[np.ix_(keep, keep)]
        ref_c = np.array(s["C"])[np.ix_(keep, keep)]
        ref_d = np.array(s["D"])[keep]
        errs = {
            "M": float(np.max(np.abs(m - ref_m))),
            "C": float(np.max(np.abs(c - ref_c))),
            "D": float(np.max(np.abs(d - ref_d))),
        }
        for key, e in errs.items():
            worst[key] = max(worst[key], e)
        print(
            f"state {k}: max |ΔM| = {errs['M']:.2e}, max |ΔC| = {errs['C']:.2e}, "
            f"max |ΔD| = {errs['D']:.2e}"
        )
    print(
        f"worst over {len(states)} states: M {worst['M']:.2e}, C {worst['C']:.2e}, "
        f"D {worst['D']:.2e} (the reference stores 12 decimals)"
    )
    return max(worst.values())


def time_terms(model, number: int, repeat: int, wheels: bool):
    data = model.createData()
    q = to_pin(BENCH_Q, wheels)
    dq = to_pin(velocity(BENCH_Q, BENCH_W), wheels)
    crba, cor, grav = pin.crba, pin.computeCoriolisMatrix, pin.computeGeneralizedGravity

    def all_three():
        crba(model, data, q)
        cor(model, data, q, dq)
        grav(model, data, q)

    cases = {
        "crba + computeCoriolisMatrix + computeGeneralizedGravity": all_three,
        "crba": lambda: crba(model, data, q),
        "computeCoriolisMatrix": lambda: cor(model, data, q, dq),
        "computeGeneralizedGravity": lambda: grav(model, data, q),
        "empty Python call (timeit floor)": lambda: None,
    }
    results = {}
    for name, fn in cases.items():
        fn()
        runs = [t / number * 1e6 for t in timeit.repeat(fn, number=number, repeat=repeat)]
        results[name] = (min(runs), statistics.median(runs))
        print(f"{name:58s} best {min(runs):7.3f} µs   median {statistics.median(runs):7.3f} µs")
    return results


def main(argv=None) -> int:
    here = Path(__file__).resolve().parent
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--reference",
        type=Path,
        default=here.parent / "crates" / "mobman-dynamics" / "tests" / "data" / "model-default-robot.json",
        help="model-default-robot.json (default: the committed copy in crates/mobman-dynamics/tests/data/)",
    )
    parser.add_argument("--number", type=int, default=20000, help="calls per timing repeat")
    parser.add_argument("--repeat", type=int, default=15, help="timing repeats")
    parser.add_argument("--no-wheels", action="store_true", help="omit φ1, φ2 (nv = 8)")
    parser.add_argument("--tolerance", type=float, default=1e-9)
    args = parser.parse_args(argv)
    wheels = not args.no_wheels

    model = build_model(wheels)
    print(f"Pinocchio {pin.__version__}, numpy {np.__version__}, nq = {model.nq}, nv = {model.nv}")
    worst = check(model, args.reference, wheels)
    ok = worst <= args.tolerance
    print(f"agreement with the reference: {'OK' if ok else 'FAILED'} (tolerance {args.tolerance:g})")
    print(f"timing at the bench state, {args.repeat} repeats of {args.number} calls:")
    time_terms(model, args.number, args.repeat, wheels)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

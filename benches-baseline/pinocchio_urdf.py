#!/usr/bin/env python3
"""Reference M, C, g from Pinocchio for URDF arms on the planar base, as test fixtures.

For each robot (the UR5, the Kinova Jaco 2 and the Panda of `robots/`, copied from PyPI `example-robot-data`), the
URDF is loaded by Pinocchio's own parser and put on a base made of three joints in mobman's
order: prismatic along the world's x, prismatic along the world's y, revolute about the world's
z (not JointModelPlanar, whose velocity is expressed in the moving frame). base_link sits at the
mount (xyz, rpy) in the frame of the revolute joint (the platform frame); the base bodies are
massless (mobman adds the platform's own inertia elsewhere). Joints off the chain base_link →
tip_link (the Panda's fingers) are locked at zero with `buildReducedModel`.

At random states (seeded) it computes `crba` (mirrored), `computeCoriolisMatrix` and
`computeGeneralizedGravity`, and writes them with the states as JSON to
`crates/urdf/tests/data/pinocchio-<robot>.json`. `crates/urdf/tests/pinocchio.rs` compares
mobman-urdf's model with them (1e-9).

    python3 -m venv /tmp/venv-urdf
    /tmp/venv-urdf/bin/pip install pin example-robot-data   # Pinocchio 4.1.0
    /tmp/venv-urdf/bin/python benches-baseline/pinocchio_urdf.py
"""

import argparse
import json
import math
import pathlib
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

ROOT = pathlib.Path(__file__).resolve().parent.parent

ROBOTS = {
    "ur5": {
        "urdf": "robots/ur5.urdf",
        "base_link": "base_link",
        "tip_link": "tool0",
        "mount": [0.12, -0.05, 0.3],
        "mount_rpy": [0.05, -0.1, 0.4],
    },
    # Three continuous joints: Pinocchio's (cos, sin) configuration.
    "kinova": {
        "urdf": "robots/kinova.urdf",
        "base_link": "base",
        "tip_link": "j2s6s200_end_effector",
        "mount": [0.05, 0.1, 0.32],
        "mount_rpy": [0.0, 0.1, 1.2],
    },
    "panda": {
        "urdf": "robots/panda.urdf",
        "base_link": "panda_link0",
        "tip_link": "panda_hand_tcp",
        "mount": [0.1, 0.02, 0.35],
        "mount_rpy": [0.0, 0.0, -0.3],
    },
}


def chain_joints(urdf_text, base_link, tip_link):
    """Names of the movable joints on the path base_link -> tip_link, from the URDF text."""
    tree = ET.fromstring(urdf_text)
    parent_of = {}
    for j in tree.findall("joint"):
        parent_of[j.find("child").get("link")] = (j.get("name"), j.get("type"), j.find("parent").get("link"))
    names, link = [], tip_link
    while link != base_link:
        name, kind, link = parent_of[link]
        if kind != "fixed":
            names.append(name)
    return names[::-1]


def model_on_base(urdf_path, mount, mount_rpy):
    arm = pin.buildModelFromUrdf(str(urdf_path))
    base = pin.Model()
    ident = pin.SE3.Identity()
    jx = base.addJoint(0, pin.JointModelPX(), ident, "base_x")
    jy = base.addJoint(jx, pin.JointModelPY(), ident, "base_y")
    jt = base.addJoint(jy, pin.JointModelRZ(), ident, "base_theta")
    # Massless base bodies: mobman's arm model carries only the URDF's links.
    for j in (jx, jy, jt):
        base.appendBodyToJoint(j, pin.Inertia.Zero(), ident)
    frame = base.addFrame(pin.Frame("platform", jt, 0, ident, pin.FrameType.OP_FRAME))
    placement = pin.SE3(pin.rpy.rpyToMatrix(*mount_rpy), np.array(mount))
    return pin.appendModel(base, arm, frame, placement)


def configuration(model, coords):
    """Pinocchio's q from mobman's coordinates (one per velocity); unbounded revolute joints
    (URDF continuous) take (cos, sin)."""
    q = np.zeros(model.nq)
    for joint in model.joints[1:]:
        value = coords[joint.idx_v]
        if joint.nq == 2 and joint.nv == 1:
            q[joint.idx_q : joint.idx_q + 2] = [math.cos(value), math.sin(value)]
        else:
            q[joint.idx_q] = value
    return q


def sample_states(model, seed, count):
    """M (mirrored from crba), C and g at `count` random states from `seed`."""
    data = model.createData()
    rng = np.random.default_rng(seed)
    states = []
    for _ in range(count):
        coords = np.concatenate([rng.uniform(-5, 5, 2), rng.uniform(-math.pi, math.pi, model.nv - 2)])
        dq = rng.uniform(-1.5, 1.5, model.nv)
        q = configuration(model, coords)
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        c = pin.computeCoriolisMatrix(model, data, q, dq)
        g = pin.computeGeneralizedGravity(model, data, q)
        states.append(
            {
                "q": coords.tolist(),
                "dq": dq.tolist(),
                "m": m.tolist(),
                "c": c.tolist(),
                "d": g.tolist(),
            }
        )
    return states


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--states", type=int, default=8)
    parser.add_argument("--seed", type=int, default=12)
    parser.add_argument("--out", default=str(ROOT / "crates/urdf/tests/data"))
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name, robot in ROBOTS.items():
        path = ROOT / robot["urdf"]
        text = path.read_text()
        chain = chain_joints(text, robot["base_link"], robot["tip_link"])
        full = model_on_base(path, robot["mount"], robot["mount_rpy"])
        base_joints = ("universe", "base_x", "base_y", "base_theta")
        lock = [full.getJointId(n) for n in full.names if n not in chain and n not in base_joints]
        model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
        names = list(model.names[1:])
        assert names == ["base_x", "base_y", "base_theta"] + chain, names
        states = sample_states(model, args.seed, args.states)
        fixture = {
            "generated_by": "benches-baseline/pinocchio_urdf.py",
            "pinocchio": pin.__version__,
            "robot": name,
            "urdf": robot["urdf"],
            "base_link": robot["base_link"],
            "tip_link": robot["tip_link"],
            "mount": robot["mount"],
            "mount_rpy": robot["mount_rpy"],
            "gravity": float(-model.gravity.linear[2]),
            "joints": chain,
            "locked": [full.names[i] for i in lock],
            "mass": float(sum(i.mass for i in full.inertias)),
            "states": states,
        }
        target = out / f"pinocchio-{name}.json"
        target.write_text(json.dumps(fixture, indent=1) + "\n")
        print(f"{name}: {len(chain)} joints, locked {fixture['locked']}, {len(states)} states -> {target}")


if __name__ == "__main__":
    main()

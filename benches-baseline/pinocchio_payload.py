#!/usr/bin/env python3
"""Reference M, C, g from Pinocchio for the UR5 carrying a payload, as a test fixture.

The payload goes into the URDF itself: tool0's (empty) `<inertial>` becomes a point mass of
2 kg at `com` in tool0's frame, and Pinocchio's own parser merges it into wrist_3's body through
the fixed joint. mobman builds the same arm from the unmodified `robots/ur5.urdf` with
`Chain::with_payload`; `crates/urdf/tests/pinocchio.rs` compares the two (1e-9). Everything
else (the planar base, the mount, the random states) is that of `pinocchio_urdf.py`.

    python3 -m venv /tmp/venv-urdf
    /tmp/venv-urdf/bin/pip install pin   # Pinocchio 4.1.0
    /tmp/venv-urdf/bin/python benches-baseline/pinocchio_payload.py
"""

import json
import pathlib
import tempfile

import pinocchio as pin

from pinocchio_urdf import ROBOTS, chain_joints, model_on_base, sample_states

ROOT = pathlib.Path(__file__).resolve().parent.parent
PAYLOAD = {"mass": 2.0, "com": [0.03, -0.02, 0.05]}
EMPTY = """  <link name="tool0">
    <inertial>
      <mass value="0"/>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>"""


def main():
    robot = ROBOTS["ur5"]
    text = (ROOT / robot["urdf"]).read_text()
    assert EMPTY in text, "tool0 of robots/ur5.urdf is not the empty link this script expects"
    com = " ".join(repr(c) for c in PAYLOAD["com"])
    loaded = text.replace(EMPTY, EMPTY.replace('<mass value="0"/>', f'<mass value="{PAYLOAD["mass"]!r}"/>').replace('xyz="0 0 0"', f'xyz="{com}"'))
    with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as f:
        f.write(loaded)
    model = model_on_base(pathlib.Path(f.name), robot["mount"], robot["mount_rpy"])
    chain = chain_joints(text, robot["base_link"], robot["tip_link"])
    assert list(model.names[4:]) == chain, list(model.names)
    states = sample_states(model, 7, 8)
    fixture = {
        "generated_by": "benches-baseline/pinocchio_payload.py",
        "pinocchio": pin.__version__,
        "robot": "ur5",
        "urdf": robot["urdf"],
        "base_link": robot["base_link"],
        "tip_link": robot["tip_link"],
        "mount": robot["mount"],
        "mount_rpy": robot["mount_rpy"],
        "payload": PAYLOAD,
        "gravity": float(-model.gravity.linear[2]),
        "joints": chain,
        "mass": float(sum(i.mass for i in model.inertias)),
        "states": states,
    }
    target = ROOT / "crates/urdf/tests/data/pinocchio-ur5-payload.json"
    target.write_text(json.dumps(fixture, indent=1) + "\n")
    print(f"ur5 with {PAYLOAD}: {len(states)} states -> {target}")


if __name__ == "__main__":
    main()

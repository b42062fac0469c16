"""The scenario's controller on contact physics: MuJoCo steps the plant (docs/contact.md).

``run(scenario)`` loads ``scenario.to_mjcf()`` in MuJoCo, and at every tick of ``sensing.rate``
maps MuJoCo's state to mobman's ``q``, ``q̇`` (x, y, θ of the platform body; φ1, φ2 the mean
wheel angle of the left and the right side; the arm's joints), calls the scenario's controller
on it with the scenario's ``[sensing]`` noise (``mobman.ExternalRun``, the same Rust
``Controller::step`` as ``mobman.Controller``) and holds its torques until the next tick. The
samples, metrics and files are mobman's own (mobman-report), with the columns ``slip1``,
``slip2`` (each side's longitudinal slip ``r φ̇_i − (v ∓ c ω)`` [m/s]) and ``normal_load1`` ..
``normal_load4`` (each wheel's normal contact force [N], wheels in model.md's order: front-left,
front-right, rear-left, rear-right) after them.

    python -m mobman.contact scenarios/robot-1khz-circle.toml --out out/circle-mujoco
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from typing import Any, Literal, Optional, Union

import numpy as np

from ._mobman import ExternalRun, RunResult, Scenario

__all__ = ["INSTALL", "WHEELS", "main", "run"]

#: How to install MuJoCo, the optional extra the co-simulation needs.
INSTALL = (
    'pip install "mobman[mujoco]" (from a checkout of mobman: '
    'pip install "./crates/python[mujoco]")'
)

#: The wheels' bodies, joints, geoms and motors in the MJCF (docs/contact.md), in the order of
#: the contact points 1-4: front-left, front-right, rear-left, rear-right.
WHEELS = ("wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr")

#: The extra columns after mobman's and the slips.
LOAD_COLUMNS = [f"normal_load{i}" for i in range(1, 5)]


def _import_mujoco() -> Any:
    try:
        import mujoco
    except ModuleNotFoundError as err:
        raise ModuleNotFoundError(
            f"mobman.contact needs MuJoCo, the package's optional extra: {INSTALL}"
        ) from err
    return mujoco


def _steps(what: str, value: float, dt: float) -> int:
    """``value`` as a whole number of MuJoCo steps of ``dt``; ValueError saying ``what`` it is."""
    steps = round(value / dt)
    if steps < 1 or abs(steps * dt - value) > 1e-9 * max(value, 1.0):
        raise ValueError(
            f"{what} = {value:g} s is not a whole number of MuJoCo steps of `timestep` = "
            f"{dt:g} s: give a `timestep` that divides it"
        )
    return steps


class _Robot:
    """MuJoCo's model and data of the scenario's robot, read and driven in mobman's terms."""

    def __init__(self, mujoco: Any, xml: str, timestep: Optional[float]) -> None:
        self.mujoco = mujoco
        self.model = mujoco.MjModel.from_xml_string(xml)
        if timestep is not None:
            if not (
                isinstance(timestep, (int, float)) and math.isfinite(timestep) and timestep > 0
            ):
                raise ValueError(f"`timestep` = {timestep!r}: it must be a finite number > 0 [s]")
            self.model.opt.timestep = float(timestep)
        self.data = mujoco.MjData(self.model)
        mujoco.mj_resetDataKeyframe(self.model, self.data, self.model.key("initial").id)
        mujoco.mj_forward(self.model, self.data)
        m = self.model
        wheels = [m.joint(w) for w in WHEELS]
        self.wheel_q = np.array([w.qposadr[0] for w in wheels])
        self.wheel_v = np.array([w.dofadr[0] for w in wheels])
        self.wheel_geoms = {m.geom(w).id: i for i, w in enumerate(WHEELS)}
        skip = {"platform", *WHEELS}
        arm = [m.joint(j) for j in range(m.njnt) if m.joint(j).name not in skip]
        self.arm_q = np.array([j.qposadr[0] for j in arm], dtype=int)
        self.arm_v = np.array([j.dofadr[0] for j in arm], dtype=int)
        self.wheel_ctrl = np.array([m.actuator(w).id for w in WHEELS])
        self.arm_ctrl = np.array([m.actuator(j.name).id for j in arm], dtype=int)
        # The half track c and the wheel radius r, for the ground speed of each side.
        self.half_width = abs(m.body("wheel_fl").pos[1])
        self.radius = m.geom("wheel_fl").size[0]
        self.theta = 0.0  # the heading, unwrapped from one reading to the next
        self.force = np.zeros(6)
        self.bad = 0
        self.warnings: list[str] = []  # MuJoCo's warnings during the run (see run)

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """mobman's (q, q̇): x, y, θ, φ1, φ2, the joints, and their rates."""
        qpos, qvel = self.data.qpos, self.data.qvel
        w, x, y, z = qpos[3:7]
        yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
        self.theta += math.remainder(yaw - self.theta, math.tau)
        # The free joint's angular velocity is in the platform's frame; θ̇ is its world z part.
        rotation = self.data.xmat[self.model.body("platform").id].reshape(3, 3)
        yaw_rate = rotation[2] @ qvel[3:6]
        wq, wv = qpos[self.wheel_q], qvel[self.wheel_v]
        q = np.concatenate(
            (
                [qpos[0], qpos[1], self.theta, 0.5 * (wq[0] + wq[2]), 0.5 * (wq[1] + wq[3])],
                qpos[self.arm_q],
            )
        )
        dq = np.concatenate(
            (
                [qvel[0], qvel[1], yaw_rate, 0.5 * (wv[0] + wv[2]), 0.5 * (wv[1] + wv[3])],
                qvel[self.arm_v],
            )
        )
        return q, dq

    def ground_rates(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """``dq`` with φ̇1, φ̇2 the rates at which the wheels would turn without slip,
        ``(v ∓ c ω) / r``: what a controller measures when it takes the sides' speeds from the
        platform's motion (odometry fused with an IMU, say) instead of the wheel encoders."""
        dq = dq.copy()
        v = dq[0] * math.cos(q[2]) + dq[1] * math.sin(q[2])
        dq[3] = (v - self.half_width * dq[2]) / self.radius
        dq[4] = (v + self.half_width * dq[2]) / self.radius
        return dq

    def normal_loads(self) -> np.ndarray:
        """Each wheel's normal contact force [N]."""
        loads = np.zeros(4)
        for i in range(self.data.ncon):
            contact = self.data.contact[i]
            wheel = self.wheel_geoms.get(contact.geom1, self.wheel_geoms.get(contact.geom2))
            if wheel is not None:
                self.mujoco.mj_contactForce(self.model, self.data, i, self.force)
                loads[wheel] += self.force[0]
        return loads

    def command(self, u: np.ndarray, tau: np.ndarray) -> None:
        """A side's torque to both its motors (gear ½ each), the joint torques to theirs."""
        ctrl = self.data.ctrl
        ctrl[self.wheel_ctrl] = (u[0], u[1], u[0], u[1])
        ctrl[self.arm_ctrl] = tau

    def step(self) -> Optional[str]:
        """One MuJoCo step; what went wrong, if anything."""
        self.mujoco.mj_step(self.model, self.data)
        warning = self.data.warning[self.mujoco.mjtWarning.mjWARN_BADQACC].number
        if warning > self.bad:
            # MuJoCo resets the state after a bad acceleration: the run is over.
            said = f" (MuJoCo: {self.warnings[-1].strip()})" if self.warnings else ""
            return (
                "MuJoCo's accelerations became NaN or infinite, and it reset its state: the "
                f"closed loop blows up{said}"
            )
        if not (np.isfinite(self.data.qpos).all() and np.isfinite(self.data.qvel).all()):
            return "MuJoCo's state became NaN or infinite: the closed loop blows up"
        return None


def run(
    scenario: Scenario,
    out: Union[str, "os.PathLike[str]", None] = None,
    timestep: Optional[float] = None,
    wheel_rates: Literal["encoders", "ground"] = "encoders",
) -> RunResult:
    """Runs the scenario's controller on MuJoCo's plant (docs/contact.md).

    The controller runs at ``sensing.rate`` (required: ValueError naming it otherwise) on
    MuJoCo's state with the scenario's noise, its torques held between ticks. ``timestep``
    [s] replaces the MJCF's (the largest ≤ 0.5 ms dividing the tick); it must divide the tick
    and the sample period. ``wheel_rates``: what the controller is given as φ̇1, φ̇2, the mean
    wheel rate of each side ("encoders", as a robot's encoders read them, slip included) or
    the rate without slip from the platform's motion, ``(v ∓ c ω) / r`` ("ground"); the
    trajectory's columns and slips are MuJoCo's own either way. With ``out``, trajectory.csv and
    summary.json are written there as ``mobman run`` writes them (``mobman compare`` and
    ``mobman animate`` read them). A run that blows up is a result with status "diverged", as
    with ``mobman.run``. A scenario MuJoCo cannot represent raises ValueError naming the key;
    without MuJoCo, ModuleNotFoundError says how to install it.
    """
    if wheel_rates not in ("encoders", "ground"):
        raise ValueError(f'`wheel_rates` = {wheel_rates!r}: it must be "encoders" or "ground"')
    mujoco = _import_mujoco()
    recorder = ExternalRun(scenario, LOAD_COLUMNS)  # checks the scenario and sensing.rate
    robot = _Robot(mujoco, scenario.to_mjcf(), timestep)
    # MuJoCo's warnings go into the run's message, not to stderr and MUJOCO_LOG.TXT.
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(robot.warnings.append)
    try:
        return _run(recorder, robot, scenario.duration, wheel_rates, out, mujoco.__version__)
    finally:
        mujoco.set_mju_user_warning(previous)


def _run(
    recorder: ExternalRun,
    robot: _Robot,
    duration: float,
    wheel_rates: str,
    out: Union[str, "os.PathLike[str]", None],
    version: str,
) -> RunResult:
    """The stepping loop of ``run``."""
    dt = robot.model.opt.timestep
    period = 1.0 / recorder.rate
    per_tick = _steps("the tick 1 / `sensing.rate`", period, dt)
    times = recorder.sample_times
    sample_steps = [
        _steps("a sample time (`output.sample_period`)", t, dt) if t > 0 else 0 for t in times
    ]
    total = _steps("`duration`", duration, dt)

    next_sample, steps = 0, 0
    for i in range(total + 1):
        if i % per_tick == 0 and i < total:
            q, dq = robot.state()
            if wheel_rates == "ground":
                dq = robot.ground_rates(q, dq)
            command = recorder.tick((i // per_tick) * period, q, dq)
            last = q  # MuJoCo resets its state when it fails: the message shows the last tick's
            if command is None:
                break
            robot.command(command.u, command.tau)
        while next_sample < len(times) and sample_steps[next_sample] == i:
            q, dq = robot.state()
            if not recorder.sample(times[next_sample], q, dq, robot.normal_loads()):
                break
            next_sample += 1
        if recorder.failed or i == total:
            break
        problem = robot.step()
        steps += 1
        if problem is not None:
            recorder.fail((i + 1) * dt, problem, last.tolist())
            break
    return recorder.finish(steps, "mujoco", version, dt, os.fspath(out) if out else None)


def main(argv: Optional[list[str]] = None) -> int:
    """``python -m mobman.contact SCENARIO [--out DIR] [--timestep S] [--wheel-rates R]``: exit 0
    when the run
    finished, 1 when it diverged, 2 for bad input (the message after ``error:``)."""
    parser = argparse.ArgumentParser(
        prog="python -m mobman.contact",
        description="Run a scenario's controller on MuJoCo's plant (docs/contact.md).",
    )
    parser.add_argument("scenario", help="a scenario file (TOML) with sensing.rate")
    parser.add_argument("--out", help="output directory (default: out/<scenario name>-mujoco)")
    parser.add_argument("--timestep", type=float, help="MuJoCo's step [s] (default: the MJCF's)")
    parser.add_argument(
        "--wheel-rates",
        choices=("encoders", "ground"),
        default="encoders",
        help="the controller's φ̇1, φ̇2: the wheels' (default) or the platform's ground speed's",
    )
    args = parser.parse_args(argv)
    try:
        scenario = Scenario.load(args.scenario)
        out = args.out or os.path.join("out", f"{scenario.name}-mujoco")
        result = run(scenario, out=out, timestep=args.timestep, wheel_rates=args.wheel_rates)
    except (ValueError, ModuleNotFoundError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    if result.status != "ok":
        print(f"error: scenario {scenario.name} on MuJoCo: {result.message}", file=sys.stderr)
        print(f"  (summary written to {os.path.join(out, 'summary.json')})", file=sys.stderr)
        return 1
    m = result.metrics
    slip = [np.sqrt(np.mean(result.columns[c] ** 2)) for c in ("slip1", "slip2")]
    print(f"{scenario.name} on MuJoCo: {scenario.duration:g} s")
    print(
        f"  platform position error: rms {m['position_error_rms']:.4f} m, "
        f"final {m['position_error_final']:.4f} m"
    )
    print(
        f"  heading error: rms {m['heading_error_rms']:.4f} rad; joint error |e_q|: "
        f"rms {m['joint_error_rms']:.4f} rad, final {m['joint_error_final']:.2e} rad"
    )
    print(
        f"  max |u1|,|u2| {m['max_abs_side_torque']:.2f} N·m, max |tau| "
        f"{m['max_abs_joint_torque']:.2f} N·m; slip rms {slip[0]:.4f}, {slip[1]:.4f} m/s"
    )
    print(f"  results in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

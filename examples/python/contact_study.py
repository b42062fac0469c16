"""The numbers and figures of docs/contact.md, The study: the same controllers on mobman's plant
and on MuJoCo's.

For the paper circle, the paper square and the UR5 circle (scenarios/studies/contact-*.toml, the
1 kHz noisy controllers with torque limits) it runs the factitious force (kd_inertia = 20), the
adaptive controller (from a wrong terrain belief, 0.05 and 0.3 against 0.1 and 0.5) and the
rival (artificial constraint, kd = 20: the largest round gain its smallest joint inertia allows
at 1 kHz) on mobman's plant (`mobman run`) and on MuJoCo (`mobman.contact.run`), then the
factitious force and the adaptive controller on MuJoCo with the sides' speeds taken from the
platform's motion (wheel_rates="ground"), and a sweep of kd_inertia over 3 s of the circle on
both plants. The factitious force and the adaptive controller also run with a diagonal K_d
(diagonal_kd). It prints the tables of docs/contact.md, writes each run's directory and the
figures of `mobman compare` under --out, and results.json there.

    python examples/python/contact_study.py [--out out/contact-study] [--mobman PATH]

It needs mobman with the mujoco extra (docs/python.md) and the `mobman` binary (PATH, --mobman
or MOBMAN_BIN); about 4 minutes on one core. Every run is deterministic (the noise is seeded):
the same command gives the same numbers.
"""

import argparse
import json
import os
import shutil
import subprocess
from pathlib import Path

import mobman
import mobman.contact
import numpy as np

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[2]
STUDIES = ROOT / "scenarios" / "studies"
SCENARIOS = {
    "circle": STUDIES / "contact-circle.toml",
    "square": STUDIES / "contact-square.toml",
    "ur5-circle": STUDIES / "contact-ur5-circle.toml",
}
# The adaptive controller starts from the wrong belief of studies/adaptive-limits-1khz.toml.
ADAPTIVE = {
    "controller.dynamic": "adaptive-factitious-force",
    "controller.adaptation_gain": [0.1, 0.1],
    "controller_model.terrain.longitudinal_friction": 0.05,
    "controller_model.terrain.lateral_friction": 0.3,
}
# MuJoCo's friction (docs/contact.md): rolling resistance μ as the wheels' joint friction
# μ N r, the Coulomb coefficient f in the contacts.
PLANT_FRICTION = {"mu": 0.1, "f": 0.5}
SETTLED = 10.0  # [s]: slips and loads are averaged from here on


def diagonal_kd(scenario, platform=20.0, arm=100.0):
    """A diagonal K_d: `platform` times M_c*'s diagonal on (η1, η2, η3), `arm` times it on the
    joints, at the scenario's initial state. The η channels keep kd_inertia = 20's diagonal,
    below the bound of a side whose wheels slip (2 (2/r)² 2 I_w / T, the ratio of loop_gain);
    without the off-diagonal entries of κ M_c*, a velocity error of the platform no longer
    pushes the joints."""
    start = tomllib.loads(scenario.to_toml())["initial"]
    q = np.array([*start["pose"], 0.0, 0.0, *start["arm"]])
    diagonal = np.diag(mobman.inspect(scenario, q, np.zeros(len(q) - 2))["M_c"])
    # Four digits, as a scenario file writes them (studies/contact-circle-adaptive-diagonal.toml).
    return [float(f"{v:.4g}") for v in np.r_[platform * diagonal[:3], arm * diagonal[3:]]]


def variant(path, controller):
    """The scenario of `path` with `controller`: factitious, adaptive or rival, or either of
    the first two with the diagonal K_d of `diagonal_kd` (factitious-diagonal,
    adaptive-diagonal)."""
    scenario = mobman.Scenario.load(path)
    if controller.endswith("-diagonal"):
        kd = diagonal_kd(scenario)
        text = scenario.to_toml().replace("kd_inertia = 20.0", "kd = 1.0")
        scenario = mobman.Scenario.from_toml(text).with_values({"controller.kd": kd})
        controller = controller.removesuffix("-diagonal")
    if controller == "adaptive":
        return scenario.with_values(ADAPTIVE)
    if controller == "rival":
        # The rival has no inertia-shaped gain: K_d = kd I. kd T / (the gripper's roll inertia,
        # 0.015 kg m²) < 2 at 1 kHz allows kd < 30.
        text = scenario.to_toml().replace("kd_inertia = 20.0", "kd = 20.0")
        return mobman.Scenario.from_toml(text).with_values(
            {"controller.dynamic": "artificial-constraint"}
        )
    return scenario


def read_run(directory):
    """summary.json and the columns of trajectory.csv of a run directory."""
    summary = json.loads((directory / "summary.json").read_text())
    path = directory / "trajectory.csv"
    if not path.exists():
        return summary, {}
    header = path.read_text().split("\n", 1)[0].split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return summary, dict(zip(header, data.T))


def on_mobman(binary, scenario, directory):
    """`mobman run` of `scenario` into `directory`."""
    directory.mkdir(parents=True, exist_ok=True)
    file = directory / "scenario.toml"
    file.write_text(scenario.to_toml())
    subprocess.run([binary, "run", file, "--out", directory, "--no-plots", "--quiet"], check=False)
    return read_run(directory)


def on_mujoco(scenario, directory, wheel_rates="encoders"):
    """`mobman.contact.run` of `scenario` into `directory`."""
    mobman.contact.run(scenario, out=directory, wheel_rates=wheel_rates)
    return read_run(directory)


def row(summary, columns):
    """The study's numbers of one run."""
    if summary["status"] != "ok":
        return {"status": summary["status"], "message": summary.get("message")}
    m = summary["metrics"]
    out = {
        "status": "ok",
        "position_rms": m["position_error_rms"],
        "position_final": m["position_error_final"],
        "heading_rms": m["heading_error_rms"],
        "heading_final": m["heading_error_final"],
        "joint_rms": m["joint_error_rms"],
        "joint_final": m["joint_error_final"],
        "side_torque_max": m["max_abs_side_torque"],
        "joint_torque_max": m["max_abs_joint_torque"],
        **summary["controller_state_final"],
    }
    settled = columns["t"] >= SETTLED
    if "slip1" in columns:
        out["slip_mean_abs"] = [
            float(np.mean(np.abs(columns[c][settled]))) for c in ("slip1", "slip2")
        ]
        loads = np.array([columns[f"normal_load{i}"][settled] for i in range(1, 5)])
        out["load_min"] = float(loads.min())
        out["load_max"] = float(loads.max())
        # The share of samples at which some wheel carries nothing: it has left the ground.
        out["unloaded_share"] = float(np.mean((loads <= 0.0).any(axis=0)))
    return out


def gain_sweep(binary, out):
    """kd_inertia over 3 s of the circle on both plants, without torque limits (a clamped
    command cannot blow up): which run to the end, and how fast a wheel slips at most."""
    results = []
    for kappa in (20.0, 50.0, 100.0, 150.0, 200.0, 500.0):
        scenario = variant(SCENARIOS["circle"], "factitious").with_values(
            {
                "duration": 3.0,
                "controller.kd_inertia": kappa,
                "limits.side_torque": 1e6,
                "limits.joint_torque": [1e6] * 5,
            }
        )
        entry = {"kd_inertia": kappa}
        mm, _ = on_mobman(binary, scenario, out / f"mobman-{kappa:g}")
        entry["mobman"] = mm["status"]
        for rates in ("encoders", "ground"):
            result = mobman.contact.run(scenario, wheel_rates=rates)
            entry[f"mujoco-{rates}"] = result.status
            if result.status == "ok":
                slip = np.abs([result.columns["slip1"], result.columns["slip2"]]).max()
                entry[f"mujoco-{rates}-slip-max"] = float(slip)
            else:
                entry[f"mujoco-{rates}-at"] = result.message.split(":")[0]
        results.append(entry)
    return results


def loop_gain():
    """The η1 channel's inertia in the controller's model (M_c*[0, 0] at the start) against the
    side's two wheels alone, (2/r)² 2 I_w: how much faster the η1 loop closes while a side's
    wheels slip and its torque turns them alone."""
    scenario = mobman.Scenario.load(SCENARIOS["circle"])
    q = np.array([0.5, -0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    m_c = mobman.inspect(scenario, q, np.zeros(8))["M_c"]
    r, m_k = 0.127, 2.38
    wheels = (2.0 / r) ** 2 * 2.0 * (0.5 * m_k * r * r)
    return {
        "M_c_eta1": float(m_c[0, 0]),
        "wheels_alone": wheels,
        "ratio": float(m_c[0, 0] / wheels),
    }


def fmt(value, digits=3):
    return "—" if value is None else f"{value:.{digits}g}"


def table(results):
    lines = [
        (
            "| scenario | controller | plant | position RMS / final [m] "
            "| heading RMS / final [rad] "
            "| joint RMS / final [rad] | peak |u| / |τ| [N m] | mean |slip| left, right [m/s] "
            "| μ̂, f̂ final |"
        ),
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for key, r in results.items():
        scenario, controller, plant = key.split("/")
        if r["status"] != "ok":
            lines.append(f"| {scenario} | {controller} | {plant} | {r['status']}: {r['message']} |")
            continue
        slip = (
            ", ".join(fmt(s, 2) for s in r["slip_mean_abs"])
            if "slip_mean_abs" in r
            else "0 (no slip)"
        )
        est = f"{r['mu_hat']:.3f}, {r['f_hat']:.3f}" if "mu_hat" in r else ""
        lines.append(
            f"| {scenario} | {controller} | {plant} "
            f"| {fmt(r['position_rms'])} / {fmt(r['position_final'])} "
            f"| {fmt(r['heading_rms'])} / {fmt(r['heading_final'])} | {fmt(r['joint_rms'])} / "
            f"{fmt(r['joint_final'])} | {r['side_torque_max']:.1f} / {r['joint_torque_max']:.1f} "
            f"| {slip} | {est} |"
        )
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="out/contact-study", type=Path)
    parser.add_argument("--mobman", default=os.environ.get("MOBMAN_BIN") or shutil.which("mobman"))
    args = parser.parse_args()
    if not args.mobman:
        parser.error("no mobman binary: put it on PATH, or give --mobman or MOBMAN_BIN")
    out = args.out.resolve()
    args.mobman = str(Path(args.mobman).resolve())
    results = {}
    for name, path in SCENARIOS.items():
        controllers = (
            "factitious",
            "adaptive",
            "rival",
            "factitious-diagonal",
            "adaptive-diagonal",
        )
        for controller in controllers:
            scenario = variant(path, controller)
            base = out / name / controller
            results[f"{name}/{controller}/mobman"] = row(
                *on_mobman(args.mobman, scenario, base / "mobman")
            )
            results[f"{name}/{controller}/mujoco"] = row(*on_mujoco(scenario, base / "mujoco"))
            if controller != "rival":
                results[f"{name}/{controller}/mujoco-ground"] = row(
                    *on_mujoco(scenario, base / "mujoco-ground", "ground")
                )
            print(f"done: {name} {controller}", flush=True)
        # The figures: the adaptive controller on mobman's plant, on MuJoCo, and on MuJoCo with
        # the diagonal K_d and the sides' speeds from the platform's motion.
        # Run from `out`, so that the legends name the directories relative to it.
        dirs = [
            f"{name}/adaptive/mobman",
            f"{name}/adaptive/mujoco",
            f"{name}/adaptive-diagonal/mujoco-ground",
        ]
        subprocess.run(
            [args.mobman, "compare", *dirs, "--out", f"{name}/compare", "--quiet"],
            cwd=out,
            check=True,
        )
    study = {
        "runs": results,
        "plant_friction": PLANT_FRICTION,
        "loop_gain": loop_gain(),
        "gain_sweep": gain_sweep(args.mobman, out / "gain-sweep"),
    }
    (out / "results.json").write_text(json.dumps(study, indent=1))
    print(table(results))
    print()
    print("loop gain:", study["loop_gain"])
    for entry in study["gain_sweep"]:
        print("kd_inertia sweep (3 s):", entry)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The adaptive factitious force's studies (docs/adaptive.md): runs `mobman run` on generated
scenario files and prints markdown tables. Standard library only.

    python3 scenarios/studies/adaptive_study.py MOBMAN OUT grid|noise|rate|khz|patch [PNG]

MOBMAN is the release binary, OUT a scratch directory (every run writes only there).
"""
import csv
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def run(mobman, out, name, text):
    """Runs one scenario; returns (summary, rows of trajectory.csv as dicts of floats)."""
    d = os.path.join(out, name)
    os.makedirs(d, exist_ok=True)
    path = os.path.join(d, "scenario.toml")
    with open(path, "w") as f:
        f.write(text)
    subprocess.run([mobman, "run", path, "--out", os.path.join(d, "run"), "--no-plots", "--quiet"],
                   check=False)
    with open(os.path.join(d, "run", "summary.json")) as f:
        summary = json.load(f)
    rows = []
    traj = os.path.join(d, "run", "trajectory.csv")
    if os.path.exists(traj):
        with open(traj) as f:
            rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    return summary, rows


def adaptive(extra=""):
    return '[controller]\ndynamic = "adaptive-factitious-force"\n' + extra


def belief(mu, f):
    return f"[controller_model.terrain]\nlongitudinal_friction = {mu}\nlateral_friction = {f}\n"


def grid(mobman, out):
    """The terrain-mismatch grid of docs/studies.md, adaptive at the default gains."""
    base, _ = run(mobman, out, "matched", belief(0.1, 0.5))
    ref = base["metrics"]["position_error_rms"]
    print(f"matched non-adaptive RMS position error: {ref:.4f} m (limit 1.5x = {1.5 * ref:.4f} m)")
    print("| believed f \\ μ | " + " | ".join(str(m) for m in MUS) + " |")
    print("| --- |" + " --- |" * len(MUS))
    worst = (0, 0, 0)
    for f in FS:
        cells = []
        for mu in MUS:
            s, _ = run(mobman, out, f"grid-{f}-{mu}", adaptive() + belief(mu, f))
            m, e = s["metrics"], s["controller_state_final"]
            rms = m["position_error_rms"]
            err = [abs(e["mu_hat"] - 0.1) / 0.1, abs(e["f_hat"] - 0.5) / 0.5]
            ok = rms <= 1.5 * ref and max(err) <= 0.2
            worst = max(worst, (rms / ref, max(err), m["max_abs_u3"]))
            cells.append(f"{rms:.3f} ({e['mu_hat']:.3f}, {e['f_hat']:.3f}){'' if ok else ' MISS'}")
        print(f"| {f} | " + " | ".join(cells) + " |")
    print(f"worst ratio to matched {worst[0]:.3f}, worst relative estimate error {worst[1]:.1e}, "
          f"max |u3| {worst[2]:.2e}")


MUS = [0.0, 0.05, 0.1, 0.2, 0.4]
FS = [0.0, 0.25, 0.5, 0.75, 1.0]

SAMPLED = """duration = {duration}
[sensing]
rate = {rate}
position = 0.002
heading = 0.002
joints = 0.001
velocities = {vel}
seed = 1
[solver]
method = "rk4"
step = {step}
[output]
sample_period = 0.05
"""


def estimates_stats(rows, t0):
    late = [r for r in rows if r["t"] >= t0]
    out = []
    for k in ["mu_hat", "f_hat"]:
        v = [r[k] for r in late]
        mean = sum(v) / len(v)
        out.append((mean, min(v), max(v), v[-1]))
    return out


def noise(mobman, out):
    """Velocity noise at 20 kHz, 60 s: non-adaptive vs adaptive (from the truth and from a
    wrong belief); how far the estimates wander after the start-up (t ≥ 20 s)."""
    print("| velocity noise | controller | RMS / final position error [m] | μ̂ mean [min, max] | f̂ mean [min, max] |")
    print("| --- | --- | --- | --- | --- |")
    for vel in [0.0, 0.001, 0.003, 0.01]:
        text = SAMPLED.format(duration=60.0, rate=20000.0, vel=vel, step=2e-5)
        for label, extra in [("factitious force", ""), ("adaptive", adaptive()),
                             ("adaptive, believed (0, 0.25)", adaptive() + belief(0.0, 0.25))]:
            s, rows = run(mobman, out, f"noise-{vel}-{label[:12].replace(' ', '_')}-{len(extra)}", text + extra)
            m = s["metrics"]
            est = ""
            if rows and "mu_hat" in rows[0]:
                (mm, mlo, mhi, _), (fm, flo, fhi, _) = estimates_stats(rows, 20.0)
                est = f"{mm:.3f} [{mlo:.3f}, {mhi:.3f}] | {fm:.3f} [{flo:.3f}, {fhi:.3f}]"
            else:
                est = "- | -"
            print(f"| {vel} | {label} | {m['position_error_rms']:.3f} / {m['position_error_final']:.3f} | {est} |",
                  flush=True)


def rate(mobman, out):
    """The controller-rate threshold with adaptation (no noise), 20 s."""
    print("| rate [kHz] | factitious force | adaptive |")
    print("| --- | --- | --- |")
    for hz in [9000.0, 10000.0, 11000.0, 20000.0]:
        text = SAMPLED.format(duration=20.0, rate=hz, vel=0.0, step=2e-5).replace(
            "position = 0.002\nheading = 0.002\njoints = 0.001\n", "")
        cells = []
        for label, extra in [("ff", ""), ("ad", adaptive())]:
            s, _ = run(mobman, out, f"rate-{hz}-{label}", text + extra)
            if s["status"] == "ok":
                cells.append(f"ok, {s['metrics']['position_error_rms']:.4f} m RMS")
            else:
                cells.append(s["message"].split(":")[0])
        print(f"| {hz / 1000:g} | " + " | ".join(cells) + " |", flush=True)


def quintic_weight(x, y, patch):
    """The patch's weight at (x, y), as rex_model::Patch::weight computes it."""
    def edge(v, lo, hi):
        outside = max(lo - v, v - hi, 0.0)
        t = max(1.0 - outside / patch["blend"], 0.0)
        return t * t * t * (t * (6.0 * t - 15.0) + 10.0)
    return edge(x, *patch["x"]) * edge(y, *patch["y"])


def patch(mobman, out, png=None):
    """scenarios/studies/terrain-patch.toml with the three controllers; with `png`, a figure of
    the estimates against the coefficients under the robot, and the position errors (needs
    matplotlib)."""
    with open(os.path.join(HERE, "terrain-patch.toml")) as f:
        text = f.read()
    p = {"x": [4.0, 12.0], "y": [2.0, 12.0], "blend": 1.0, "mu": 0.03, "f": 0.15}
    assert 'x = [4.0, 12.0]' in text and 'y = [2.0, 12.0]' in text, "the figure assumes these"
    runs = {}
    print("| controller | RMS / max / final position error [m] | heading RMS [rad] | η3 RMS [m/s] | max side torque [N·m] | max \\|u3\\| |")
    print("| --- | --- | --- | --- | --- | --- |")
    for label, kind in [("adaptive", "adaptive-factitious-force"),
                        ("factitious force", "factitious-force"),
                        ("rival", "artificial-constraint")]:
        t = text.replace('dynamic = "adaptive-factitious-force"', f'dynamic = "{kind}"')
        s, rows = run(mobman, out, f"patch-{kind}", t)
        runs[label] = rows
        m = s["metrics"]
        print(f"| {label} | {m['position_error_rms']:.3f} / {m['position_error_max']:.3f} / "
              f"{m['position_error_final']:.4f} | {m['heading_error_rms']:.3f} | "
              f"{m['lateral_velocity_rms']:.3f} | {m['max_abs_side_torque']:.1f} | {m['max_abs_u3']:.1e} |")
    if png is None:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = runs["adaptive"]
    t = [r["t"] for r in rows]
    w = [quintic_weight(r["x"], r["y"], p) for r in rows]
    fig, ax = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    for a, key, ground, on, name in [(ax[0], "mu_hat", 0.1, p["mu"], "μ"), (ax[1], "f_hat", 0.5, p["f"], "f")]:
        a.plot(t, [(1 - k) * ground + k * on for k in w], "k--", label=f"{name} under the robot")
        a.plot(t, [r[key] for r in rows], label=f"{name} estimate (adaptive)")
        a.set_ylabel(name)
        a.legend(loc="upper right", fontsize=8)
    for label, rows in runs.items():
        ax[2].plot([r["t"] for r in rows], [math.hypot(r["x_e"], r["y_e"]) for r in rows], label=label)
    ax[2].set_ylabel("position error [m]")
    ax[2].set_xlabel("t [s]")
    ax[2].legend(loc="upper right", fontsize=8)
    fig.suptitle("circle across a low-friction patch (terrain-patch.toml)")
    fig.tight_layout()
    fig.savefig(png, dpi=80)


def khz(mobman, out):
    """The 1 kHz controller of docs/studies.md (kd = 25, pose and joint noise), with adaptation."""
    print("| controller at 1 kHz, kd = 25 | RMS / final position error [m] | final (μ̂, f̂) |")
    print("| --- | --- | --- |")
    text = SAMPLED.format(duration=20.0, rate=1000.0, vel=0.0, step=2e-5)
    for label, extra in [("factitious force", "[controller]\nkd = 25.0\n"),
                         ("adaptive", adaptive("kd = 25.0\n")),
                         ("adaptive, believed (0, 0.25)", adaptive("kd = 25.0\n") + belief(0.0, 0.25))]:
        s, _ = run(mobman, out, f"khz-{len(extra)}", text + extra)
        m, e = s["metrics"], s["controller_state_final"]
        est = f"({e['mu_hat']:.4f}, {e['f_hat']:.4f})" if "mu_hat" in e else "-"
        print(f"| {label} | {m['position_error_rms']:.3f} / {m['position_error_final']:.3f} | {est} |", flush=True)


def main():
    mobman, out, what = sys.argv[1], sys.argv[2], sys.argv[3]
    if what == "patch":
        patch(mobman, out, sys.argv[4] if len(sys.argv) > 4 else None)
    else:
        {"grid": grid, "noise": noise, "rate": rate, "khz": khz}[what](mobman, out)


if __name__ == "__main__":
    main()

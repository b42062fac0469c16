#!/usr/bin/env python3
"""Solver work and accuracy of `mobman run` against the independent SciPy LSODA reference.

For each paper scenario (circle, square) and each relative tolerance, writes a temporary copy of
the scenario file with a ``[solver] rtol = ...`` table appended (or none, for mobman's default),
runs ``mobman run SCENARIO --no-plots --quiet --out DIR`` ``--runs`` times, and prints

* the solver counts of ``summary.json`` (steps, rejected steps, right-hand sides, Jacobians, LU
  decompositions, restarts) and the best / median ``wall_time_s`` over the runs;
* the largest difference against ``paper-{circle,square}-reference.csv`` (LSODA, rtol 1e-9, one
  row per second) at the rows of ``trajectory.csv`` with the same ``t``: positions (x, y),
  heading θ, joint angles q1..q5, and torques (u1, u2, tau1..tau5).

Only the standard library is needed. Not run by CI; see README.md beside this file.
"""

from __future__ import annotations

import argparse
import csv
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

GROUPS = {
    "pos [m]": ["x", "y"],
    "theta [rad]": ["theta"],
    "q [rad]": ["q1", "q2", "q3", "q4", "q5"],
    "torque [N m]": ["u1", "u2", "tau1", "tau2", "tau3", "tau4", "tau5"],
}


def read_rows(path: Path):
    with path.open(newline="") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def compare(ours: Path, reference: Path):
    """Largest |ours - reference| per column group, at the reference's times."""
    mine = read_rows(ours)
    by_time = {round(r["t"], 6): r for r in mine}
    worst = {g: 0.0 for g in GROUPS}
    matched = 0
    for ref in read_rows(reference):
        row = by_time.get(round(ref["t"], 6))
        if row is None:
            raise SystemExit(f"{ours}: no row at t = {ref['t']}")
        matched += 1
        for group, cols in GROUPS.items():
            for c in cols:
                worst[group] = max(worst[group], abs(row[c] - ref[c]))
    return worst, matched


def main(argv=None) -> int:
    here = Path(__file__).resolve().parent
    root = here.parent
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mobman", type=Path, default=root / "target" / "release" / "mobman")
    parser.add_argument("--scenarios", type=Path, default=root / "scenarios")
    parser.add_argument(
        "--reference-dir", type=Path, default=root / "crates" / "sim" / "tests" / "data"
    )
    parser.add_argument(
        "--rtol", nargs="*", default=["default", "1e-6", "1e-7", "1e-8"],
        help="relative tolerances; 'default' appends no [solver] table",
    )
    parser.add_argument("--runs", type=int, default=5, help="runs per case (for wall_time_s)")
    parser.add_argument("--json", type=Path, help="also write the results here")
    args = parser.parse_args(argv)

    results = []
    with tempfile.TemporaryDirectory(prefix="mobman-rtol-") as tmp:
        tmp = Path(tmp)
        for name in ("circle", "square"):
            base = (args.scenarios / f"paper-{name}.toml").read_text()
            reference = args.reference_dir / f"paper-{name}-reference.csv"
            for rtol in args.rtol:
                text = base if rtol == "default" else base + f"\n[solver]\nrtol = {float(rtol)!r}\n"
                scenario = tmp / f"{name}-{rtol}.toml"
                scenario.write_text(text)
                out = tmp / f"out-{name}-{rtol}"
                walls = []
                for _ in range(args.runs):
                    subprocess.run(
                        [str(args.mobman), "run", str(scenario), "--no-plots", "--quiet",
                         "--out", str(out)],
                        check=True,
                    )
                    summary = json.loads((out / "summary.json").read_text())
                    walls.append(summary["solver"]["wall_time_s"])
                worst, matched = compare(out / "trajectory.csv", reference)
                solver = summary["solver"]
                results.append(
                    {
                        "scenario": name,
                        "rtol": rtol,
                        "solver": solver,
                        "wall_time_s_best": min(walls),
                        "wall_time_s_median": statistics.median(walls),
                        "max_abs_diff": worst,
                        "rows_compared": matched,
                    }
                )

    head = (
        f"{'scenario':8} {'rtol':8} {'steps':>6} {'rej':>4} {'rhs':>6} {'jac':>4} {'lu':>5} "
        f"{'rst':>3} {'wall best/med [ms]':>18}  "
        + "  ".join(f"{g:>12}" for g in GROUPS)
    )
    print(head)
    for r in results:
        s = r["solver"]
        print(
            f"{r['scenario']:8} {r['rtol']:8} {s['steps']:6d} {s['rejected_steps']:4d} "
            f"{s['rhs_evaluations']:6d} {s['jacobian_evaluations']:4d} "
            f"{s['lu_decompositions']:5d} {s['restarts']:3d} "
            f"{r['wall_time_s_best'] * 1e3:8.2f}/{r['wall_time_s_median'] * 1e3:<8.2f}  "
            + "  ".join(f"{r['max_abs_diff'][g]:12.2e}" for g in GROUPS)
        )
    print(f"(differences at the {results[0]['rows_compared']} reference rows, t = 0..60 s)")
    if args.json:
        args.json.write_text(json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())

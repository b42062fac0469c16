"""What the tests share: the `mobman` CLI built by cargo, and readers of its files.

The CLI is the reference: each test runs it on the same input and compares its files with
what the Python package returns. MOBMAN_BIN names the binary; by default it is release/mobman
in cargo's target directory (target/ unless CARGO_TARGET_DIR moves it), built with cargo if it
is not there.
"""

import csv
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[3]
SCENARIOS = ROOT / "scenarios"


def target_dir():
    """Cargo's target directory: ROOT/target unless CARGO_TARGET_DIR (or a cargo config) moves
    it."""
    try:
        process = subprocess.run(
            ["cargo", "metadata", "--format-version", "1", "--no-deps"],
            cwd=ROOT,
            capture_output=True,
            check=True,
        )
    except (OSError, subprocess.CalledProcessError):
        return ROOT / "target"
    return Path(json.loads(process.stdout)["target_directory"])


@pytest.fixture(scope="session")
def mobman_bin():
    if "MOBMAN_BIN" in os.environ:
        path = Path(os.environ["MOBMAN_BIN"])
    else:
        path = target_dir() / "release" / "mobman"
    if "MOBMAN_BIN" not in os.environ and not path.exists():
        subprocess.run(
            ["cargo", "build", "--release", "--quiet", "-p", "mobman-cli"],
            cwd=ROOT,
            check=True,
        )
    assert path.exists(), f"no mobman binary at {path}"
    return path


@pytest.fixture
def cli(mobman_bin, tmp_path):
    """Runs `mobman ARGS` in tmp_path; returns the completed process."""

    def run(*args, cwd=None):
        return subprocess.run(
            [str(mobman_bin), *map(str, args)],
            cwd=cwd or tmp_path,
            capture_output=True,
            text=True,
        )

    return run


def cli_error(process):
    """The CLI's message of a bad input: its stderr after `error: `, exit status 2."""
    assert process.returncode == 2, process.stderr
    assert process.stderr.startswith("error: "), process.stderr
    assert process.stderr.endswith("\n"), process.stderr
    return process.stderr[len("error: ") : -1]


def read_trajectory(path):
    """trajectory.csv as {column: float64 array}, in the file's column order."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array([[float(v) for v in r] for r in rows[1:]])
    return {name: data[:, i].copy() for i, name in enumerate(header)}


def read_json(path):
    with open(path) as f:
        return json.load(f)


def read_results(path):
    """results.csv as a list of {column: text} dicts, and its header."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        return list(reader), reader.fieldnames


def same_bits(a, b):
    """Whether two float64 arrays are equal bit for bit (any NaN equals any NaN)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if a.shape != b.shape:
        return False
    both_nan = np.isnan(a) & np.isnan(b)
    return bool(np.all((a.view(np.uint64) == b.view(np.uint64)) | both_nan))


def short_circle(duration=4.0):
    """The paper circle's file text, shortened."""
    text = (SCENARIOS / "paper-circle.toml").read_text()
    return text.replace("duration = 60.0", f"duration = {duration}")

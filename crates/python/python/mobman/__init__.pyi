"""Type stubs of mobman (docs/python.md)."""

from os import PathLike
from typing import Any, Literal, Mapping, Optional, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

_Value = Union[bool, int, float, str, Sequence["_Value"], npt.NDArray[Any]]

class Scenario:
    """A scenario: robot, terrain, desired motion, controllers, solver and sampling of one run.

    Its schema and values are checked when it is made; bad input raises ValueError with the
    CLI's message, naming the file, the dotted key, the value and what is allowed.
    """

    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> Scenario:
        """Reads a scenario file (TOML)."""
    @staticmethod
    def from_toml(text: str) -> Scenario:
        """Reads a scenario from TOML text; every table may be left out."""
    @staticmethod
    def default() -> Scenario:
        """The built-in paper circle (scenarios/paper-circle.toml)."""
    def with_values(self, values: Mapping[str, _Value]) -> Scenario:
        """A copy with the dotted keys of sweep files set, e.g. {"controller.kd": 211.0}.

        Values are bool, int, float, str, lists or tuples of them, or 1-D numpy arrays.
        """
    def to_toml(self) -> str:
        """The scenario as TOML, every key written."""
    def to_mjcf(self) -> str:
        """The robot as MJCF XML for MuJoCo (docs/contact.md); ValueError names a key MuJoCo cannot represent."""
    @property
    def name(self) -> str: ...
    @property
    def duration(self) -> float:
        """Simulated time [s]."""
    @property
    def joints(self) -> int:
        """The number of arm joints."""
    def __eq__(self, other: object) -> bool: ...

class RunResult:
    """The result of a run: summary.json's numbers and trajectory.csv's columns."""

    @property
    def status(self) -> Literal["ok", "diverged"]: ...
    @property
    def message(self) -> Optional[str]:
        """Why the run did not finish; None when it did."""
    @property
    def metrics(self) -> dict[str, float]:
        """summary.json's metrics (empty for a diverged run)."""
    @property
    def solver(self) -> dict[str, Union[int, float]]:
        """summary.json's solver statistics (empty for a diverged run)."""
    @property
    def controller_state(self) -> dict[str, float]:
        """summary.json's controller_state_final (eta3r; mu_hat, f_hat when adaptive)."""
    @property
    def joint_limits(self) -> dict[str, Any]:
        """summary.json's joint_limits for a URDF arm (empty for the 5R or a diverged run)."""
    @property
    def columns(self) -> dict[str, npt.NDArray[np.float64]]:
        """trajectory.csv's columns by name, 1-D float64 arrays."""
    def to_pandas(self) -> Any:
        """The columns as a pandas DataFrame (needs pandas)."""
    def write(self, dir: Union[str, PathLike[str]]) -> None:
        """Writes what `mobman run` writes for the scenario: trajectory.csv, summary.json, the
        figures and the animation (a diverged run: summary.json and the animation up to the
        divergence); an earlier run's files that this one does not write are removed."""
    def animation_html(self) -> str:
        """The page animation.html of `mobman run`, self-contained."""
    def _repr_html_(self) -> str:
        """The animation inline in Jupyter: the page in an iframe's srcdoc."""

class Command:
    """What Controller.step commands, after the scenario's [limits]."""

    @property
    def u(self) -> npt.NDArray[np.float64]:
        """Side torques (u1 left, u2 right) [N m], shape (2,)."""
    @property
    def tau(self) -> npt.NDArray[np.float64]:
        """Joint torques [N m], shape (n,)."""
    @property
    def saturated(self) -> bool:
        """Whether a limit clamped any command."""

class Controller:
    """The controller of a scenario (desired motions, laws, its own model, [limits]) at the
    scenario's sensing.rate, stepped by the caller's loop; ValueError without a rate."""

    def __init__(self, scenario: Scenario) -> None: ...
    def step(
        self,
        t: float,
        q: Union[Sequence[float], npt.NDArray[np.float64]],
        qdot: Union[Sequence[float], npt.NDArray[np.float64]],
    ) -> Command:
        """One tick at time t [s] on the measured q = (x, y, θ, φ1, φ2, q1..qn) and its rates
        (5 + n each; φ1, φ2 the mean wheel angle of each side). ValueError for wrong lengths,
        NaN or a t before the last call's."""
    def reset(self) -> None:
        """Back to the initial state, as before the first call."""
    @property
    def state(self) -> dict[str, float]:
        """The controller's state by trajectory.csv's names (eta3r; mu_hat, f_hat)."""
    @property
    def rate(self) -> float:
        """The scenario's sensing.rate [Hz]."""
    @property
    def joints(self) -> int:
        """The number of arm joints n."""
    @property
    def time(self) -> Optional[float]:
        """The time of the last call [s]; None before the first."""

class Plant:
    """The scenario's plant for a controller outside mobman: advance(u, tau, t_next) holds the
    torques to t_next as `mobman run` integrates the plant between two ticks, so a loop of
    measure, Controller.step and advance at the ticks k / rate gives mobman.run's numbers bit
    for bit."""

    def __init__(self, scenario: Scenario) -> None: ...
    def coordinates(
        self,
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """The exact (q, qdot), 5 + n entries each."""
    def measure(
        self,
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """(q, qdot) with the scenario's [sensing] noise of the next tick."""
    def advance(
        self,
        u: Union[Sequence[float], npt.NDArray[np.float64]],
        tau: Union[Sequence[float], npt.NDArray[np.float64]],
        t_next: float,
    ) -> None:
        """Holds u (2) and tau (n) [N m] from now to t_next [s]; ValueError for wrong lengths
        or a t_next not after now, RuntimeError if the plant diverges (now or before)."""
    @property
    def t(self) -> float:
        """The plant's time [s]."""
    @property
    def joints(self) -> int:
        """The number of arm joints n."""

class ExternalRun:
    """The scenario's controller, [sensing] noise and report for a plant that Python steps
    (mobman.contact's MuJoCo): tick at k / rate, sample at sample_times, finish for the
    RunResult and mobman run's files. ValueError without sensing.rate."""

    def __init__(self, scenario: Scenario, extra: Sequence[str]) -> None: ...
    def tick(
        self,
        t: float,
        q: Union[Sequence[float], npt.NDArray[np.float64]],
        qdot: Union[Sequence[float], npt.NDArray[np.float64]],
    ) -> Optional[Command]:
        """One tick on the plant's exact q, qdot (noise added here): the command to hold, or
        None once the run has failed. ValueError for wrong lengths."""
    def sample(
        self,
        t: float,
        q: Union[Sequence[float], npt.NDArray[np.float64]],
        qdot: Union[Sequence[float], npt.NDArray[np.float64]],
        extra: Union[Sequence[float], npt.NDArray[np.float64]],
    ) -> bool:
        """The sample at t (after the tick at t) with the extra columns' values; False once the
        run has failed. ValueError for wrong lengths or a sample before the first tick."""
    def fail(self, t: float, message: str, q: Sequence[float]) -> None:
        """Ends the run as diverged at t: the plant failed, as message says."""
    def finish(
        self,
        steps: int,
        engine: str,
        version: str,
        timestep: float,
        out: Union[str, PathLike[str], None] = None,
    ) -> RunResult:
        """The RunResult; summary.json gets plant = {engine, version, timestep}; with out,
        trajectory.csv (of a finished run) and summary.json are written there."""
    @property
    def failed(self) -> bool: ...
    @property
    def columns(self) -> list[str]:
        """trajectory.csv's columns, slip1, slip2, then the extra ones."""
    @property
    def rate(self) -> float:
        """The controller's rate [Hz]."""
    @property
    def sample_times(self) -> npt.NDArray[np.float64]:
        """The sample times [s], as mobman run's."""

def run(scenario: Scenario) -> RunResult:
    """Runs the scenario as `mobman run` does, without files and without the GIL; Ctrl-C
    stops it with KeyboardInterrupt."""

def compare(results: Sequence[RunResult], out: Union[str, PathLike[str]]) -> None:
    """Writes what `mobman compare` writes for the runs: the overlays of two or more finished
    results, named by their scenarios (and their place in the list where two share a name).
    ValueError for fewer than two results or a diverged one."""

def inspect(
    scenario: Scenario, q: Sequence[float], w: Sequence[float]
) -> dict[str, npt.NDArray[np.float64]]:
    """The model terms of `mobman inspect` at one state: vectors 1-D, matrices 2-D.

    Computed without the GIL. ValueError for a state of the wrong size or not finite, and for
    a state where a term is not finite (far out of the model's range), naming the term.
    """

@overload
def sweep(
    path_or_toml: Union[str, PathLike[str]],
    jobs: Optional[int] = None,
    dataframe: Literal[False] = False,
) -> list[dict[str, Any]]: ...
@overload
def sweep(
    path_or_toml: Union[str, PathLike[str]],
    jobs: Optional[int] = None,
    *,
    dataframe: Literal[True],
) -> Any:
    """Every run of a sweep, as `mobman sweep`'s results.csv rows (a DataFrame with dataframe=True).

    path_or_toml: a sweep file, or its TOML text. A str naming an existing file is always that
    file ("kd=sweep.toml" too); another str with a line break or "=" is TOML text. jobs: an
    int >= 1 (ValueError otherwise, naming jobs) or None for all cores.
    """

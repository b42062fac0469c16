"""Type stubs of mobman (docs/python.md)."""

from os import PathLike
from typing import Any, Literal, Mapping, Optional, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

_Value = Union[bool, int, float, str, Sequence["_Value"]]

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
        """A copy with the dotted keys of sweep files set, e.g. {"controller.kd": 211.0}."""
    def to_toml(self) -> str:
        """The scenario as TOML, every key written."""
    @property
    def name(self) -> str: ...
    @property
    def duration(self) -> float:
        """Simulated time [s]."""
    @property
    def joints(self) -> int:
        """The number of arm joints; ValueError if the arm's URDF file cannot be read."""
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

def run(scenario: Scenario) -> RunResult:
    """Runs the scenario as `mobman run` does, without files and without the GIL; Ctrl-C
    stops it with KeyboardInterrupt."""

def inspect(
    scenario: Scenario, q: Sequence[float], w: Sequence[float]
) -> dict[str, npt.NDArray[np.float64]]:
    """The model terms of `mobman inspect` at one state: vectors 1-D, matrices 2-D."""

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
) -> Any: ...

"""mobman: simulate and control skid-steering mobile manipulators from Python.

The numbers are the ``mobman`` command-line tool's, bit for bit: the same library code builds
and runs the scenario. See docs/python.md.

>>> import mobman
>>> s = mobman.Scenario.default().with_values({"duration": 1.0, "controller.kd": 211.0})
>>> r = mobman.run(s)
>>> r.status, r.columns["t"][-1]
('ok', 1.0)
"""

from ._mobman import (
    Command,
    Controller,
    ExternalRun,
    Plant,
    RunResult,
    Scenario,
    compare,
    inspect,
    run,
    sweep,
)

__all__ = [
    "Command",
    "Controller",
    "ExternalRun",
    "Plant",
    "RunResult",
    "Scenario",
    "compare",
    "inspect",
    "run",
    "sweep",
]

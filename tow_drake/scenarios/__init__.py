"""Scenarios: the towed system's schema, its Diagram, its statics and its run.

- :mod:`~tow_drake.scenarios.scenario`: :class:`Scenario`, the YAML-loadable schema;
- :mod:`~tow_drake.scenarios.tow_system`: :func:`build_tow_system` wires the Diagram;
- :mod:`~tow_drake.scenarios.statics`: :func:`solve_statics` and :func:`set_initial_state`;
- :mod:`~tow_drake.scenarios.run`: :func:`simulate`, all of it in one call.
"""

from tow_drake.scenarios.controllers import CONTROLLERS, register_controller
from tow_drake.scenarios.run import TowRun, configure_integrator, simulate
from tow_drake.scenarios.scenario import Scenario, Schedule
from tow_drake.scenarios.statics import TowStatics, set_initial_state, solve_statics
from tow_drake.scenarios.tow_system import ShipParts, TowSystem, build_tow_system

__all__ = [
    "CONTROLLERS",
    "Scenario",
    "Schedule",
    "ShipParts",
    "TowRun",
    "TowStatics",
    "TowSystem",
    "build_tow_system",
    "configure_integrator",
    "register_controller",
    "set_initial_state",
    "simulate",
    "solve_statics",
]

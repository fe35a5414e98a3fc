"""Scenarios: the towed system's schema, its Diagram, its statics, its run, its linear model.

- :mod:`~tow_drake.scenarios.scenario`: :class:`Scenario`, the YAML-loadable schema;
- :mod:`~tow_drake.scenarios.tow_system`: :func:`build_tow_system` wires the Diagram;
- :mod:`~tow_drake.scenarios.statics`: :func:`solve_statics` and :func:`set_initial_state`;
- :mod:`~tow_drake.scenarios.run`: :func:`simulate`, all of it in one call;
- :mod:`~tow_drake.scenarios.linear_tow`: :func:`linearize_tow_system`, the towed system
  about a steady tow in the frame moving with it, by named inputs and outputs;
  :func:`steady_tow_system`, a scenario's system and context at that steady tow;
- :mod:`~tow_drake.scenarios.lqr_design`: the towfish LQR designed on that linear model,
  the registry's ``"lqr"`` (registered on import).
"""

from tow_drake.scenarios import linear_tow, lqr_design  # noqa: F401  (lqr_design registers "lqr")
from tow_drake.scenarios.controllers import CONTROLLERS, register_controller
from tow_drake.scenarios.linear_tow import *  # noqa: F403
from tow_drake.scenarios.lqr_design import towfish_lqr_gains
from tow_drake.scenarios.run import TowRun, configure_integrator, simulate
from tow_drake.scenarios.scenario import Scenario, Schedule
from tow_drake.scenarios.statics import TowStatics, set_initial_state, solve_statics
from tow_drake.scenarios.tow_system import ShipParts, TowSystem, build_tow_system

__all__ = [
    *linear_tow.__all__,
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
    "towfish_lqr_gains",
]

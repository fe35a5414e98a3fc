"""The controller registry: a scenario names each vehicle's controller, this builds it.

A controller is a Drake system with the ports of :class:`~tow_drake.control.PdAutopilot`:
inputs ``vehicle_state`` (:data:`~tow_drake.signals.VehicleState`) and ``reference``
(:data:`~tow_drake.signals.AutopilotReference`), output ``actuator_command`` (the
vehicle's). A factory takes the MODEL of the vehicle it steers (its ``VehicleParams`` as
the controller knows them, which may differ from the simulated plant's: see
``Scenario.hydrodynamic_mismatch``), the scenario and the vehicle's role (``"towing"`` or
``"towfish"``) and returns the system; :func:`register_controller` adds one, so a new
controller joins the scenarios without changing them. A controller never sees the plant
system.
"""

from collections.abc import Callable
from typing import TYPE_CHECKING

from pydrake.systems.framework import LeafSystem

from tow_drake.control import (
    NnAdaptiveController,
    PdAutopilot,
    PdController,
)
from tow_drake.params import VehicleParams
from tow_drake.vehicles import MarineVehicle

if TYPE_CHECKING:
    from tow_drake.scenarios.scenario import Scenario

ROLES = ("towing", "towfish")

ControllerFactory = Callable[[VehicleParams, "Scenario", str], LeafSystem]


def _autopilot(model: VehicleParams, scenario: "Scenario", role: str) -> LeafSystem:
    gains = scenario.towing_gains if role == "towing" else scenario.towfish_gains
    # the autopilot's feedforward and limits, from the model (a system built for that only)
    return PdAutopilot.for_vehicle(MarineVehicle(model, scenario.water), gains)


def _pd(model: VehicleParams, scenario: "Scenario", role: str) -> LeafSystem:
    gains = scenario.towing_pd_gains if role == "towing" else scenario.towfish_pd_gains
    return PdController.for_vehicle(model, gains, scenario.water)


def _nn(model: VehicleParams, scenario: "Scenario", role: str) -> LeafSystem:
    gains = scenario.towing_nn_gains if role == "towing" else scenario.towfish_nn_gains
    depth = scenario.towing_depth if role == "towing" else 50.0
    return NnAdaptiveController(model, scenario.water, gains, speed=scenario.tow_speed, depth=depth)


CONTROLLERS: dict[str, ControllerFactory] = {
    "autopilot": _autopilot,
    "pd": _pd,
    "nn": _nn,
}
"""Controller name -> factory.

``"autopilot"``: :class:`~tow_drake.control.PdAutopilot` (PD depth and heading, PI speed;
gains ``Scenario.towing_gains`` and ``towfish_gains``); ``"pd"``:
:class:`~tow_drake.control.PdController`, the thesis's classical controller (gains
``towing_pd_gains``, ``towfish_pd_gains``, thesis defaults); ``"nn"``:
:class:`~tow_drake.control.NnAdaptiveController`, the thesis's neural-network adaptive
controller (gains ``towing_nn_gains``, ``towfish_nn_gains``, thesis defaults), its model
linearised at the scenario's tow speed; ``"lqr"``, registered by
:mod:`~tow_drake.scenarios.lqr_design`: on the towfish,
:class:`~tow_drake.control.LqrController`, an LQR designed at construction on the
linearised coupled system (weights ``towfish_lqr``); on the towing vehicle the thesis's
PD (``"pd"``, gains ``towing_pd_gains``): the LQR is the towfish's."""


def register_controller(name: str, factory: ControllerFactory) -> None:
    """Add (or replace) a controller under ``name``."""
    if not isinstance(name, str) or not name:
        raise ValueError(f"controller name must be a non-empty string, got {name!r}")
    CONTROLLERS[name] = factory


def build_controller(
    name: str, model: VehicleParams, scenario: "Scenario", role: str
) -> LeafSystem:
    """The controller ``name`` for the vehicle ``model`` in its ``role`` ("towing" or
    "towfish")."""
    if role not in ROLES:
        raise ValueError(f"role must be one of {ROLES}, got {role!r}")
    if name not in CONTROLLERS:
        raise ValueError(f"unknown controller {name!r}; registered: {sorted(CONTROLLERS)}")
    return CONTROLLERS[name](model, scenario, role)

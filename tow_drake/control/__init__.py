"""Controllers: autopilots that turn commands and a vehicle's state into actuator commands."""

from tow_drake.control.autopilot import AutopilotGains, PdAutopilot, PdAutopilot_
from tow_drake.control.lqr import (
    LqrController,
    LqrController_,
    LqrDesign,
    TowfishLqrGains,
    design_towfish_lqr,
    quadratic_cost,
)
from tow_drake.control.nn_adaptive import (
    NnAdaptation,
    NnAdaptiveController,
    NnAdaptiveController_,
    NnGains,
)
from tow_drake.control.pd import PdController, PdController_, PdGains
from tow_drake.control.straight_run import AutopilotStraightRun, add_autopilot_straight_run
from tow_drake.control.trim import ControllerTrim

__all__ = [
    "AutopilotGains",
    "AutopilotStraightRun",
    "ControllerTrim",
    "LqrController",
    "LqrController_",
    "LqrDesign",
    "NnAdaptation",
    "NnAdaptiveController",
    "NnAdaptiveController_",
    "NnGains",
    "PdAutopilot",
    "PdAutopilot_",
    "PdController",
    "PdController_",
    "PdGains",
    "TowfishLqrGains",
    "add_autopilot_straight_run",
    "design_towfish_lqr",
    "quadratic_cost",
]

"""tow_drake: dynamics, control and identification of underwater towed systems on Drake.

The package is layered: models (parameters, vehicles, cable, waves, ship roll, guidance,
controllers), then assembly and analysis (diagrams, statics, linearisation, system
identification), then presentation (plots, animation, scripts).
"""

from tow_drake import sysid  # noqa: F401  (tow_drake.sysid.n4sid after import tow_drake)
from tow_drake.autopilot import AutopilotGains, PdAutopilot
from tow_drake.cable import AncfCable
from tow_drake.guidance import PursuitGuidance
from tow_drake.params import (
    ActuatorParams,
    CableParams,
    HullCoefficients,
    VehicleParams,
    WaterParams,
    load_params,
)
from tow_drake.ship_roll import ShipHeaveRollPitch, ShipParams, ShipRoll
from tow_drake.towed_body import TowedBody, TowedBodyParams
from tow_drake.towed_system import (
    Scenario,
    TowSystem,
    build_tow_system,
    set_initial_state,
    solve_statics,
)
from tow_drake.vehicle import MarineVehicle, MarineVehicle_, trim_straight_run
from tow_drake.waves import (
    IrregularSeaParams,
    JonswapParams,
    RegularWaveParams,
    WaveElevationSource,
    WaveField,
    WaveLoadSource,
)

__all__ = [
    "ActuatorParams",
    "AncfCable",
    "AutopilotGains",
    "CableParams",
    "HullCoefficients",
    "IrregularSeaParams",
    "JonswapParams",
    "MarineVehicle",
    "MarineVehicle_",
    "PdAutopilot",
    "PursuitGuidance",
    "RegularWaveParams",
    "Scenario",
    "ShipHeaveRollPitch",
    "ShipParams",
    "ShipRoll",
    "TowSystem",
    "TowedBody",
    "TowedBodyParams",
    "VehicleParams",
    "WaterParams",
    "WaveElevationSource",
    "WaveField",
    "WaveLoadSource",
    "build_tow_system",
    "load_params",
    "set_initial_state",
    "solve_statics",
    "trim_straight_run",
]

"""tow_drake: dynamics, control and identification of underwater towed systems on Drake.

The package is layered, each part importing only the parts below it: foundations
(parameters, port layouts, the simulator loop, system identification), then the models
(vehicles, cable, guidance, a Diagram's linearisation, controllers, the sea), then the
assembly (scenarios: the towed system's Diagram, its statics, its run and its linear
model), then presentation and tools (result files, plots and animation, sweeps, the
command line).
"""

from tow_drake import sysid  # noqa: F401  (tow_drake.sysid.n4sid after import tow_drake)
from tow_drake.cable import AncfCable
from tow_drake.control import (
    AutopilotGains,
    NnAdaptiveController,
    NnGains,
    PdAutopilot,
    PdController,
    PdGains,
)
from tow_drake.guidance import LosGuidance, LosParams, PursuitGuidance
from tow_drake.linearization import LinearModel, modal_analysis
from tow_drake.params import (
    ActuatorParams,
    CableParams,
    HullCoefficients,
    TowedBodyParams,
    VehicleParams,
    WaterParams,
    load_params,
)
from tow_drake.scenarios import (
    Scenario,
    TowRun,
    TowStatics,
    TowSystem,
    build_tow_system,
    linearize_tow_system,
    set_initial_state,
    simulate,
    solve_statics,
)
from tow_drake.sea import (
    IrregularSeaParams,
    JonswapParams,
    RegularWaveParams,
    ShipHeaveRollPitch,
    ShipParams,
    ShipRoll,
    TowPoint,
    WaveElevationSource,
    WaveField,
    WaveLoadSource,
)
from tow_drake.vehicles import MarineVehicle, MarineVehicle_, TowedBody, trim_straight_run

__all__ = [
    "ActuatorParams",
    "AncfCable",
    "AutopilotGains",
    "CableParams",
    "HullCoefficients",
    "IrregularSeaParams",
    "JonswapParams",
    "LinearModel",
    "LosGuidance",
    "LosParams",
    "MarineVehicle",
    "MarineVehicle_",
    "NnAdaptiveController",
    "NnGains",
    "PdAutopilot",
    "PdController",
    "PdGains",
    "PursuitGuidance",
    "RegularWaveParams",
    "Scenario",
    "ShipHeaveRollPitch",
    "ShipParams",
    "ShipRoll",
    "TowPoint",
    "TowRun",
    "TowStatics",
    "TowSystem",
    "TowedBody",
    "TowedBodyParams",
    "VehicleParams",
    "WaterParams",
    "WaveElevationSource",
    "WaveField",
    "WaveLoadSource",
    "build_tow_system",
    "linearize_tow_system",
    "load_params",
    "modal_analysis",
    "set_initial_state",
    "simulate",
    "solve_statics",
    "trim_straight_run",
]

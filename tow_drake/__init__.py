"""tow_drake: dynamics, control and identification of underwater towed systems on Drake.

The package is layered: models (parameters, vehicles, cable, waves, ship roll, guidance,
controllers), then assembly and analysis (diagrams, statics, linearisation, system
identification), then presentation (plots, animation, scripts).
"""

from tow_drake.cable import AncfCable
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
from tow_drake.vehicle import MarineVehicle, MarineVehicle_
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
    "CableParams",
    "HullCoefficients",
    "IrregularSeaParams",
    "JonswapParams",
    "MarineVehicle",
    "MarineVehicle_",
    "RegularWaveParams",
    "ShipHeaveRollPitch",
    "ShipParams",
    "ShipRoll",
    "TowedBody",
    "TowedBodyParams",
    "VehicleParams",
    "WaterParams",
    "WaveElevationSource",
    "WaveField",
    "WaveLoadSource",
    "load_params",
]

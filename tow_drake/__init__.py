"""tow_drake: dynamics, control and identification of underwater towed systems on Drake.

The package is layered: models (parameters, vehicles, cable, waves, ship roll, guidance,
controllers), then assembly and analysis (diagrams, statics, linearisation, system
identification), then presentation (plots, animation, scripts).
"""

from tow_drake.params import CableParams, VehicleParams, WaterParams, load_params

__all__ = [
    "CableParams",
    "VehicleParams",
    "WaterParams",
    "load_params",
]

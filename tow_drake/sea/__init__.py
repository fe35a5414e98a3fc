"""The sea and what floats on it: waves, the ship-roll models, a tow point on a rolling ship.

:mod:`~tow_drake.sea.ship_in_waves` wires a wave-load source to a ship model;
:mod:`~tow_drake.sea.ship_motion` puts a towing ship's tow point on its lever arm in a
seaway and identifies the ship's wave response as an LTI model.
"""

from tow_drake.sea.current import CurrentAtDepth
from tow_drake.sea.ship_in_waves import add_heave_roll_pitch_in_waves, add_roll_in_waves
from tow_drake.sea.ship_motion import (
    ShipTowPoint,
    identify_ship_motion,
    wave_motion_system,
)
from tow_drake.sea.ship_roll import ShipHeaveRollPitch, ShipParams, ShipRoll
from tow_drake.sea.ship_wave_loads import WaveLoadSource
from tow_drake.sea.tow_point import TowPoint
from tow_drake.sea.waves import (
    IrregularSeaParams,
    JonswapParams,
    RegularWaveParams,
    WaveElevationSource,
    WaveField,
)

__all__ = [
    "CurrentAtDepth",
    "IrregularSeaParams",
    "JonswapParams",
    "RegularWaveParams",
    "ShipHeaveRollPitch",
    "ShipParams",
    "ShipRoll",
    "ShipTowPoint",
    "TowPoint",
    "WaveElevationSource",
    "WaveField",
    "WaveLoadSource",
    "add_heave_roll_pitch_in_waves",
    "add_roll_in_waves",
    "identify_ship_motion",
    "wave_motion_system",
]

"""The ANCF tow cable: element kernel, statics and the Drake system."""

from tow_drake.cable.ancf import (
    ADDED_MASS_MODELS,
    END_KINDS,
    LOWER_BANDWIDTH,
    AncfCableModel,
    CableEnd,
    banded_to_dense,
    fixed_coordinate_mask,
    symmetric_to_general_banded,
)
from tow_drake.cable.statics import MAX_STATIC_STRAIN, StaticSolution, solve_static
from tow_drake.cable.system import AncfCable, CableDivergenceError

__all__ = [
    "ADDED_MASS_MODELS",
    "END_KINDS",
    "LOWER_BANDWIDTH",
    "MAX_STATIC_STRAIN",
    "AncfCable",
    "AncfCableModel",
    "CableDivergenceError",
    "CableEnd",
    "StaticSolution",
    "banded_to_dense",
    "fixed_coordinate_mask",
    "solve_static",
    "symmetric_to_general_banded",
]

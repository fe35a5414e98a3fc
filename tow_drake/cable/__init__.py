"""The ANCF tow cable: element kernel, statics and the Drake system."""

from tow_drake.cable.ancf import (
    ADDED_MASS_MODELS,
    END_KINDS,
    LOWER_BANDWIDTH,
    AncfCableModel,
    CableEnd,
    banded_to_dense,
    fixed_coordinate_mask,
)
from tow_drake.cable.statics import MAX_STATIC_STRAIN, StaticSolution, solve_static

__all__ = [
    "ADDED_MASS_MODELS",
    "END_KINDS",
    "LOWER_BANDWIDTH",
    "MAX_STATIC_STRAIN",
    "AncfCableModel",
    "CableEnd",
    "StaticSolution",
    "banded_to_dense",
    "fixed_coordinate_mask",
    "solve_static",
]

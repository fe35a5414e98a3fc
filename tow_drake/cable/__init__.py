"""The ANCF tow cable: element kernels, model, statics and the Drake system.

Modules, from the element up:

- :mod:`~tow_drake.cable.ends`: coordinate layout, end kinds, :class:`CableEnd`;
- :mod:`~tow_drake.cable.kernels`: compiled element kernels (the force physics);
- :mod:`~tow_drake.cable.banded`: banded matrices (storage, products, LU factors);
- :mod:`~tow_drake.cable.model`: :class:`AncfCableModel`, the discretised cable;
- :mod:`~tow_drake.cable.start_shapes`: the shapes the static solve starts from;
- :mod:`~tow_drake.cable.statics`: :func:`solve_static`, static equilibrium;
- :mod:`~tow_drake.cable.tied`: the equations of motion with the ends tied;
- :mod:`~tow_drake.cable.stepper`: the generalized-alpha implicit step (Drake-free);
- :mod:`~tow_drake.cable.system`: :class:`AncfCable`, the Drake system's shared core;
- :mod:`~tow_drake.cable.continuous`, :mod:`~tow_drake.cable.discrete`: its two modes;
- :mod:`~tow_drake.cable.cases`: the reference cases and their published answers;
- :mod:`~tow_drake.cable.steady_tow`: the steady towed-cable ODE, an independent reference.
"""

from tow_drake.cable.banded import banded_to_dense, symmetric_to_general_banded
from tow_drake.cable.continuous import ContinuousAncfCable
from tow_drake.cable.discrete import DiscreteAncfCable
from tow_drake.cable.ends import (
    COORDINATES_PER_NODE,
    END_KINDS,
    LOWER_BANDWIDTH,
    CableEnd,
    fixed_coordinate_mask,
)
from tow_drake.cable.model import ADDED_MASS_MODELS, AncfCableModel
from tow_drake.cable.statics import (
    MAX_STATIC_STRAIN,
    StaticDidNotConverge,
    StaticSolution,
    solve_static,
)
from tow_drake.cable.system import AncfCable
from tow_drake.cable.tied import CableDivergenceError

__all__ = [
    "ADDED_MASS_MODELS",
    "COORDINATES_PER_NODE",
    "END_KINDS",
    "LOWER_BANDWIDTH",
    "MAX_STATIC_STRAIN",
    "AncfCable",
    "AncfCableModel",
    "CableDivergenceError",
    "CableEnd",
    "ContinuousAncfCable",
    "DiscreteAncfCable",
    "StaticDidNotConverge",
    "StaticSolution",
    "banded_to_dense",
    "fixed_coordinate_mask",
    "solve_static",
    "symmetric_to_general_banded",
]

"""Linear models of Drake Diagrams and of the whole towed system, and their modes.

- :mod:`~tow_drake.linearization.model`: :class:`LinearModel`, a named continuous
  state-space model (to python-control and to Drake);
- :mod:`~tow_drake.linearization.assemble`: :func:`linearize_diagram`, leaf by leaf
  (AutoDiffXd, the cable's analytic tangents) and assembled through the connections;
  :func:`drake_linearize`, Drake's ``Linearize`` refused where Drake would abort;
- :mod:`~tow_drake.linearization.tow`: :func:`linearize_tow_system`, the towed system
  about a steady tow in the frame moving with it, by named inputs and outputs;
  :func:`steady_tow_system`, a scenario's system and context at that steady tow;
- :mod:`~tow_drake.linearization.modes`: eigenvalues, frequencies, damping and named
  modes (:func:`modal_analysis`).
"""

from tow_drake.linearization.assemble import (
    LeafBlock,
    PortEntry,
    Signal,
    drake_linearize,
    flatten_diagram,
    linearize_diagram,
    linearize_leaf,
)
from tow_drake.linearization.model import LinearModel
from tow_drake.linearization.modes import ModalAnalysis, Mode, modal_analysis
from tow_drake.linearization.tow import (
    BREAK_POINTS,
    DEFAULT_INPUTS,
    DEFAULT_OUTPUTS,
    SHIP_MOTION_INPUTS,
    SHIP_MOTION_RATES,
    continuous_twin,
    linearize_tow_system,
    steady_tow_system,
    tow_signals,
)

__all__ = [
    "BREAK_POINTS",
    "DEFAULT_INPUTS",
    "DEFAULT_OUTPUTS",
    "SHIP_MOTION_INPUTS",
    "SHIP_MOTION_RATES",
    "LeafBlock",
    "LinearModel",
    "ModalAnalysis",
    "Mode",
    "PortEntry",
    "Signal",
    "continuous_twin",
    "drake_linearize",
    "flatten_diagram",
    "linearize_diagram",
    "linearize_leaf",
    "linearize_tow_system",
    "modal_analysis",
    "steady_tow_system",
    "tow_signals",
]

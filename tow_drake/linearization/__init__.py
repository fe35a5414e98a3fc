"""Linear models of Drake Diagrams, leaf by leaf, and their modes.

- :mod:`~tow_drake.linearization.model`: :class:`LinearModel`, a named continuous
  state-space model (to python-control and to Drake);
- :mod:`~tow_drake.linearization.leaves`: :func:`linearize_leaf`, one leaf's block
  (:class:`LeafBlock`; AutoDiffXd, the cable's analytic tangents);
- :mod:`~tow_drake.linearization.assemble`: :func:`linearize_diagram`, leaf by leaf
  and assembled through the connections; :func:`drake_linearize`, Drake's ``Linearize``
  refused where Drake would abort;
- :mod:`~tow_drake.linearization.modes`: eigenvalues, frequencies, damping and named
  modes (:func:`modal_analysis`).

The whole towed system's linear model, built on these, is
:func:`tow_drake.scenarios.linearize_tow_system` (it needs the scenario's Diagram).
"""

# Each submodule's ``__all__`` is the one list of its public names; the package re-exports them.
from tow_drake.linearization import assemble, leaves, model, modes
from tow_drake.linearization.assemble import *  # noqa: F403
from tow_drake.linearization.leaves import *  # noqa: F403
from tow_drake.linearization.model import *  # noqa: F403
from tow_drake.linearization.modes import *  # noqa: F403

__all__ = [*assemble.__all__, *leaves.__all__, *model.__all__, *modes.__all__]

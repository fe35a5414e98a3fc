"""Linear models of Drake Diagrams and of the whole towed system, and their modes.

- :mod:`~tow_drake.linearization.model`: :class:`LinearModel`, a named continuous
  state-space model (to python-control and to Drake);
- :mod:`~tow_drake.linearization.leaves`: :func:`linearize_leaf`, one leaf's block
  (:class:`LeafBlock`; AutoDiffXd, the cable's analytic tangents);
- :mod:`~tow_drake.linearization.assemble`: :func:`linearize_diagram`, leaf by leaf
  and assembled through the connections; :func:`drake_linearize`, Drake's ``Linearize``
  refused where Drake would abort;
- :mod:`~tow_drake.linearization.tow`: :func:`linearize_tow_system`, the towed system
  about a steady tow in the frame moving with it, by named inputs and outputs;
  :func:`steady_tow_system`, a scenario's system and context at that steady tow;
- :mod:`~tow_drake.linearization.modes`: eigenvalues, frequencies, damping and named
  modes (:func:`modal_analysis`).
"""

# Each submodule's ``__all__`` is the one list of its public names; the package re-exports them.
from tow_drake.linearization import assemble, leaves, model, modes, tow
from tow_drake.linearization.assemble import *  # noqa: F403
from tow_drake.linearization.leaves import *  # noqa: F403
from tow_drake.linearization.model import *  # noqa: F403
from tow_drake.linearization.modes import *  # noqa: F403
from tow_drake.linearization.tow import *  # noqa: F403

__all__ = [*assemble.__all__, *leaves.__all__, *model.__all__, *modes.__all__, *tow.__all__]

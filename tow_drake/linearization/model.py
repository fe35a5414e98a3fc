"""The continuous linear state-space model a linearisation returns.

:class:`LinearModel` holds ``dx/dt = A x + B u``, ``y = C x + D u`` (deviations from an
operating point, SI units per signal) with the names of its states, inputs and outputs,
the operating point itself and, for a steady tow, the directions of its neutral modes.
It converts to python-control (:meth:`LinearModel.to_control`) and to Drake
(:meth:`LinearModel.to_drake`), selects sub-models by name (:meth:`LinearModel.select`),
removes the neutral modes by a change to relative coordinates
(:meth:`LinearModel.without_neutral_modes`) and folds a signal's value and rate inputs
into one (:meth:`LinearModel.fold_rate_inputs`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from tow_drake.sysid._state_space import StateSpaceMatrices

__all__ = ["LinearModel"]


def _matrix(name: str, value, shape: tuple[int, int]) -> np.ndarray:
    array = np.asarray(value, dtype=float).reshape(shape)
    if not np.all(np.isfinite(array)):
        raise ValueError(f"LinearModel.{name} must be finite")
    return array


@dataclass
class LinearModel(StateSpaceMatrices):
    """A continuous LTI model ``dx/dt = A x + B u``, ``y = C x + D u`` with named signals.

    All signals are deviations from the operating point (``x0``, ``u0``, ``y0``); in a
    linearisation about a steady tow the positions are relative to the steady motion
    (``x(t) = x0 + drift t + dx(t)``).

    Attributes
    ----------
    A, B, C, D : ndarray
        Shapes (n, n), (n, m), (p, n), (p, m); SI units (1/s, and the ratio of the
        signals' units).
    state_names, input_names, output_names : list of str
        One name a state, input and output (``"towfish.z"``, ``"towfish_depth_command"``).
    state_units, input_units, output_units : list of str
        The unit of each signal ("m", "rad", "m/s", "N", "-" ...).
    x0 : ndarray, shape (n,)
        The states' values at the operating point (absolute, at ``time``).
    drift : ndarray, shape (n,)
        Rate of the steady motion of each state (the tow velocity on positions, zero
        elsewhere): the operating point moves as ``x0 + drift (t - time)``.
    u0, y0 : ndarray
        Inputs' and outputs' values at the operating point.
    time : float
        The context's time at the operating point (s).
    residual : ndarray, shape (n,)
        The moving-frame derivative at the operating point, ``f(x0) - drift`` (zero at an
        exact steady tow; the affine term of ``d(dx)/dt = A dx + B du + residual``).
    neutral_modes : dict of str to ndarray
        Right null vectors of A (``A v = 0``) of the steady motion's symmetries, by name
        (``"along_track"``, ``"cross_track"``): a uniform shift of every position.
    diagram_state_indices : ndarray of int, shape (n,)
        Where each state sits in the Diagram's continuous state vector (-1 if it is no
        Diagram state, e.g. a relative coordinate).
    notes : list of str
        How the model was made (the continuous twin used, states removed, loops broken).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_names: list[str]
    input_names: list[str]
    output_names: list[str]
    state_units: list[str] = field(default_factory=list)
    input_units: list[str] = field(default_factory=list)
    output_units: list[str] = field(default_factory=list)
    x0: np.ndarray | None = None
    drift: np.ndarray | None = None
    u0: np.ndarray | None = None
    y0: np.ndarray | None = None
    time: float = 0.0
    residual: np.ndarray | None = None
    neutral_modes: dict[str, np.ndarray] = field(default_factory=dict)
    diagram_state_indices: np.ndarray | None = None
    notes: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        n, m, p = len(self.state_names), len(self.input_names), len(self.output_names)
        self.A = _matrix("A", self.A, (n, n))
        self.B = _matrix("B", self.B, (n, m))
        self.C = _matrix("C", self.C, (p, n))
        self.D = _matrix("D", self.D, (p, m))
        for names, kind in (
            (self.state_names, "state"),
            (self.input_names, "input"),
            (self.output_names, "output"),
        ):
            if len(set(names)) != len(names):
                raise ValueError(f"LinearModel {kind} names must be unique")
        self.state_units = list(self.state_units) or ["-"] * n
        self.input_units = list(self.input_units) or ["-"] * m
        self.output_units = list(self.output_units) or ["-"] * p
        self.x0 = np.zeros(n) if self.x0 is None else np.asarray(self.x0, dtype=float)
        self.drift = np.zeros(n) if self.drift is None else np.asarray(self.drift, dtype=float)
        self.residual = (
            np.zeros(n) if self.residual is None else np.asarray(self.residual, dtype=float)
        )
        self.u0 = np.zeros(m) if self.u0 is None else np.asarray(self.u0, dtype=float)
        self.y0 = np.zeros(p) if self.y0 is None else np.asarray(self.y0, dtype=float)
        if self.diagram_state_indices is None:
            self.diagram_state_indices = -np.ones(n, dtype=int)
        self.diagram_state_indices = np.asarray(self.diagram_state_indices, dtype=int)

    # ------------------------------------------------------------------ sizes and names
    @property
    def num_states(self) -> int:
        """n."""
        return self.A.shape[0]

    def state_index(self, name: str) -> int:
        """Index of the state ``name``; ValueError listing near names if none."""
        return _index(self.state_names, name, "state")

    def input_index(self, name: str) -> int:
        """Index of the input ``name``; ValueError listing the inputs if none."""
        return _index(self.input_names, name, "input")

    def output_index(self, name: str) -> int:
        """Index of the output ``name``; ValueError listing the outputs if none."""
        return _index(self.output_names, name, "output")

    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of A (1/s)."""
        return np.linalg.eigvals(self.A)

    # ------------------------------------------------------------------ conversions
    def to_control(self):
        """The model as a python-control ``StateSpace`` with its signal names."""
        return self._control_ss(
            states=list(self.state_names),
            inputs=list(self.input_names),
            outputs=list(self.output_names),
        )

    def to_drake(self):
        """The model as a Drake ``LinearSystem`` (one input and one output port)."""
        return self._drake_linear_system()

    # ------------------------------------------------------------------ sub-models
    def select(
        self, inputs: list[str] | None = None, outputs: list[str] | None = None
    ) -> LinearModel:
        """The same states with a subset (or reordering) of the inputs and outputs."""
        inputs = list(self.input_names) if inputs is None else list(inputs)
        outputs = list(self.output_names) if outputs is None else list(outputs)
        i = [self.input_index(name) for name in inputs]
        o = [self.output_index(name) for name in outputs]
        return dataclasses.replace(
            self,
            B=self.B[:, i],
            C=self.C[o],
            D=self.D[np.ix_(o, i)],
            input_names=inputs,
            output_names=outputs,
            input_units=[self.input_units[k] for k in i],
            output_units=[self.output_units[k] for k in o],
            u0=self.u0[i],
            y0=self.y0[o],
            notes=list(self.notes),
        )

    def fold_rate_inputs(self, rates: dict[str, str]) -> LinearModel:
        """One input for a signal entering as a value and, through its derivative, as a rate.

        A signal u that drives one entry of a port and its rate u' another (a tow point's
        heave and heave rate) appears in the model as two inputs, ``B_u u + B_r r``, which
        are one only when ``r = u'``. With ``r = u'`` the model is
        ``x' = A x + B_u u + B_r u'``, ``y = C x + D_u u + D_r u'``; for ``D_r = 0`` the
        state ``xi = x - B_r u`` gives the proper realisation

            xi' = A xi + (B_u + A B_r) u,   y = C xi + (D_u + C B_r) u,

        whose transfer is ``H_u(s) + s H_r(s)`` exactly. ``xi`` equals ``x`` wherever
        ``B_r`` has a zero row and whenever u = 0 (the operating point).

        Parameters
        ----------
        rates : dict of str to str
            Value input name -> its rate input name (both inputs of this model), e.g.
            ``{"ship_heave": "ship_heave_rate"}``
            (:data:`~tow_drake.scenarios.linear_tow.SHIP_MOTION_RATES`).

        Returns
        -------
        LinearModel
            The rate inputs removed, the value inputs kept in their places; states whose
            row of ``B_r`` is nonzero are named ``"<state> (shifted)"`` and have no Diagram
            index (-1).

        Raises
        ------
        ValueError
            A name that is no input (the inputs are listed), an input named twice, or a
            rate input with feedthrough to an output (``D_r != 0``: the folded model would
            need ``s D_r``, which is not proper; the outputs are named).
        """
        values = [self.input_index(name) for name in rates]
        rate_columns = [self.input_index(name) for name in rates.values()]
        if len(set(values + rate_columns)) != 2 * len(rates):
            raise ValueError(f"fold_rate_inputs needs distinct inputs, got {rates}")
        feedthrough = np.any(self.D[:, rate_columns] != 0.0, axis=1)
        if np.any(feedthrough):
            raise ValueError(
                "fold_rate_inputs: the rate inputs feed the outputs "
                f"{[self.output_names[i] for i in np.flatnonzero(feedthrough)]} directly "
                "(D != 0), which a folded (proper) model cannot represent; choose outputs "
                "without feedthrough from the rates (states such as a depth)"
            )
        b_rate = self.B[:, rate_columns]
        b_matrix, d_matrix = self.B.copy(), self.D.copy()
        b_matrix[:, values] += self.A @ b_rate
        d_matrix[:, values] += self.C @ b_rate
        keep = [j for j in range(self.num_inputs) if j not in rate_columns]
        shifted = np.any(b_rate != 0.0, axis=1)
        return dataclasses.replace(
            self,
            B=b_matrix[:, keep],
            D=d_matrix[:, keep],
            state_names=[
                f"{name} (shifted)" if moved else name
                for name, moved in zip(self.state_names, shifted, strict=True)
            ],
            input_names=[self.input_names[j] for j in keep],
            input_units=[self.input_units[j] for j in keep],
            u0=self.u0[keep],
            diagram_state_indices=np.where(shifted, -1, self.diagram_state_indices),
            notes=[
                *self.notes,
                f"rate inputs folded into their values ({rates}): states shifted by "
                "xi = x - B_rate u",
            ],
        )

    def without_neutral_modes(self, reference: list[str] | None = None) -> LinearModel:
        """The model in coordinates relative to a reference body, its neutral modes removed.

        The steady tow is invariant to a uniform shift of every position along track and
        across it (``A v = 0`` for each of :attr:`neutral_modes`). With ``x = V a + S xi``
        (``a`` the reference coordinates, one per neutral mode, ``S`` the selection of the
        other states) the other states become ``xi = L x`` with ``L V = 0``, ``L S = I``:
        each position minus the reference's shift. Because ``A V = 0`` the reduced
        ``dxi/dt = L A S xi + L B u`` does not depend on ``a``, whose rows (pure
        integrators) are dropped; outputs lose their part along ``V`` (a cross-track
        output becomes relative to the reference's cross-track position).

        Parameters
        ----------
        reference : list of str, optional
            One state a neutral mode, whose value is taken as that mode's coordinate (by
            default, for each mode, the first state where its vector is largest: the
            towing vehicle's x and y).

        Returns
        -------
        LinearModel
            With ``n - len(neutral_modes)`` states, named ``"<state> (relative)"`` where
            they changed, and no neutral modes.
        """
        if not self.neutral_modes:
            return dataclasses.replace(self, notes=[*self.notes])
        names = list(self.neutral_modes)
        vectors = np.column_stack([self.neutral_modes[k] for k in names])
        if reference is None:
            picked = []
            for column in vectors.T:
                order = np.flatnonzero(np.abs(column) >= np.max(np.abs(column)) * (1 - 1e-9))
                choice = next(i for i in order if i not in picked)
                picked.append(int(choice))
        else:
            if len(reference) != len(names):
                raise ValueError(
                    f"without_neutral_modes needs one reference state per neutral mode "
                    f"({names}), got {reference}"
                )
            picked = [self.state_index(name) for name in reference]
        rows = vectors[picked]
        if abs(np.linalg.det(rows)) < 1e-9:
            raise ValueError(
                f"reference states {[self.state_names[i] for i in picked]} do not fix the "
                f"neutral modes {names}"
            )
        keep = [i for i in range(self.num_states) if i not in picked]
        selection = np.eye(self.num_states)[:, keep]
        # L = S^T (I - V R^-1 E^T), E^T picking the reference rows
        pick = np.eye(self.num_states)[picked]
        left = selection.T @ (np.eye(self.num_states) - vectors @ np.linalg.solve(rows, pick))
        changed = np.any(np.abs(left - selection.T) > 1e-12, axis=1)
        state_names = [
            f"{self.state_names[i]} (relative)" if changed[k] else self.state_names[i]
            for k, i in enumerate(keep)
        ]
        return dataclasses.replace(
            self,
            A=left @ self.A @ selection,
            B=left @ self.B,
            C=self.C @ selection,
            state_names=state_names,
            state_units=[self.state_units[i] for i in keep],
            x0=left @ self.x0,
            drift=left @ self.drift,
            residual=left @ self.residual,
            neutral_modes={},
            diagram_state_indices=np.where(changed, -1, self.diagram_state_indices[keep]),
            notes=[
                *self.notes,
                f"neutral modes {names} removed: positions relative to "
                f"{[self.state_names[i] for i in picked]}",
            ],
        )


def _index(names: list[str], name: str, kind: str) -> int:
    try:
        return names.index(name)
    except ValueError:
        shown = names if len(names) <= 40 else [*names[:40], "..."]
        raise ValueError(f"no {kind} named {name!r}; the {kind}s are {shown}") from None

"""Modal analysis of a linear model: eigenvalues, frequencies, damping and named modes.

:func:`modal_analysis` takes a :class:`~tow_drake.linearization.model.LinearModel` (of the
towed system, of a cable alone, or any model whose state names follow
:func:`~tow_drake.linearization.leaves.leaf_state_names`) and returns one
:class:`Mode` per real eigenvalue or complex-conjugate pair.

Naming
------
Each mode is named by where it lives: the share of each group of states in its
participation factors ``p_k = |w_k v_k|`` (``v`` the right and ``w`` the left eigenvector,
``w^H v = 1``; scale-free, summing to about 1 over the states). The groups:

- the cable's nodes in the frame of the steady shape at each node (``t`` the unit
  tangent from the node's gradient ``r'``, ``b`` the horizontal across-track direction,
  ``n = b x t`` the in-plane normal; the frame rotates both ``r`` and ``r'`` and their
  rates, an orthogonal change that leaves each node's total participation unchanged):
  ``cable axial`` (along t), ``cable transverse in-plane`` (n), ``cable transverse
  out-of-plane`` (b);
- each vehicle's ``heave-pitch`` (z, theta, w, q, its stern plane or elevator and its
  depth integral), ``sway-yaw`` (across-track position, psi, v, r, rudder), ``roll``
  (phi, p), ``surge`` (along-track position, u, thrust, speed integral);
- everything else: ``other``.

Rules, in order: an eigenvalue within ``neutral_tolerance`` of 0 is ``neutral`` (and
labelled along-track or cross-track by its eigenvector's overlap with the model's
:attr:`~tow_drake.linearization.model.LinearModel.neutral_modes`); a mode with at least
``coupling_share`` (default 0.15) on the towfish and at least as much on the cable's
transverse groups is the ``towfish pendulum (in-plane)`` or ``towfish kiting
(out-of-plane)`` (the towfish swinging on its cable, by the larger transverse plane);
otherwise the mode takes the name of its largest group (``towfish heave-pitch``,
``towing vehicle roll``, ``cable transverse out-of-plane``, ...); a cable mode whose
participation lies (over 90 %) on the nodes' gradients r' and not on their positions is
the ``cable breathing (gradient only)`` mode of the ANCF element (the axial-stabilisation
mode that moves no node, tests/test_cable_mode_agreement.py). Within a name the modes
are numbered by increasing natural frequency (``order``).

Frequencies: ``omega_n = |lambda|`` (rad/s) and ``omega_d = |Im lambda|``; damping ratio
``zeta = -Re lambda / |lambda|``; in Hz divided by 2 pi.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from tow_drake.linearization.model import LinearModel

__all__ = ["ModalAnalysis", "Mode", "modal_analysis", "state_groups"]

NEUTRAL_TOLERANCE = 1e-7  # (1/s) |lambda| below which a mode is neutral
_GRADIENT = " (gradient)"  # suffix of the groups of the cable's gradient coordinates
BREATHING_SHARE = 0.1  # below this share of the cable's participation on node positions
_NODE = re.compile(r"cable\.(?:d/dt )?node(\d+)\.")
COUPLING_SHARE = 0.15  # towfish and cable transverse shares that make a pendulum mode

_VEHICLE_ROLES = {"towing_vehicle": "towing vehicle", "towfish": "towfish"}
_GROUP_OF = {
    "z": "heave-pitch",
    "theta": "heave-pitch",
    "w": "heave-pitch",
    "q": "heave-pitch",
    "stern_plane": "heave-pitch",
    "elevator": "heave-pitch",
    "psi": "sway-yaw",
    "v": "sway-yaw",
    "r": "sway-yaw",
    "rudder": "sway-yaw",
    "phi": "roll",
    "p": "roll",
    "u": "surge",
    "thrust": "surge",
}
_CONTROLLERS = {
    "towing_controller": "towing vehicle",
    "towfish_controller": "towfish",
}
_CONTROLLER_GROUP = {"depth_integral": "heave-pitch", "speed_integral": "surge"}


@dataclass
class Mode:
    """One eigenvalue (or conjugate pair) of a linear model.

    Attributes
    ----------
    eigenvalue : complex
        lambda (1/s), the one with Im >= 0 of a pair.
    natural_frequency : float
        omega_n = |lambda| (rad/s).
    damped_frequency : float
        omega_d = |Im lambda| (rad/s).
    damping_ratio : float
        zeta = -Re lambda / |lambda| (-); 1 for a real stable mode, NaN when neutral.
    name : str
        The family (module docstring).
    order : int
        Its number within the family, from 1 by increasing natural frequency.
    shares : dict of str to float
        Participation share of each state group (sums to 1).
    vector : ndarray
        The right eigenvector (complex, unit norm) over the model's states.
    """

    eigenvalue: complex
    natural_frequency: float
    damped_frequency: float
    damping_ratio: float
    name: str = ""
    order: int = 0
    shares: dict[str, float] = field(default_factory=dict)
    vector: np.ndarray | None = None

    @property
    def natural_frequency_hz(self) -> float:
        """omega_n / (2 pi) (Hz)."""
        return self.natural_frequency / (2 * math.pi)

    @property
    def damped_frequency_hz(self) -> float:
        """omega_d / (2 pi) (Hz)."""
        return self.damped_frequency / (2 * math.pi)

    @property
    def period(self) -> float:
        """Damped period 2 pi / omega_d (s); inf for a real mode."""
        return 2 * math.pi / self.damped_frequency if self.damped_frequency > 0 else math.inf

    @property
    def oscillatory(self) -> bool:
        """Whether the mode is a complex pair."""
        return self.damped_frequency > 0.0

    @property
    def label(self) -> str:
        """``"<name> <order>"``."""
        return f"{self.name} {self.order}"

    def as_dict(self) -> dict:
        """JSON-ready summary (SI; unit in the key)."""
        return {
            "name": self.name,
            "order": self.order,
            "eigenvalue_real_1_s": float(self.eigenvalue.real),
            "eigenvalue_imag_1_s": float(self.eigenvalue.imag),
            "natural_frequency_rad_s": float(self.natural_frequency),
            "natural_frequency_hz": float(self.natural_frequency_hz),
            "damped_frequency_hz": float(self.damped_frequency_hz),
            "damping_ratio": None if math.isnan(self.damping_ratio) else float(self.damping_ratio),
            "shares": {k: round(float(v), 4) for k, v in self.shares.items() if v >= 0.01},
        }


@dataclass
class ModalAnalysis:
    """The modes of a linear model, sorted by natural frequency.

    Attributes
    ----------
    modes : list of Mode
    model : LinearModel
    """

    modes: list[Mode]
    model: LinearModel

    def family(self, name: str) -> list[Mode]:
        """The modes named ``name``, in order."""
        return [mode for mode in self.modes if mode.name == name]

    def names(self) -> list[str]:
        """The families present."""
        return sorted({mode.name for mode in self.modes})

    def least_damped(self, *, include_neutral: bool = False) -> Mode:
        """The mode with the largest real part (the smallest damping margin).

        Neutral modes are skipped unless ``include_neutral``.
        """
        pool = [m for m in self.modes if include_neutral or not m.name.startswith("neutral")]
        return max(pool, key=lambda mode: mode.eigenvalue.real)

    def lowest_damping_ratio(self, *, include_neutral: bool = False) -> Mode:
        """The mode with the smallest damping ratio zeta."""
        pool = [m for m in self.modes if include_neutral or not m.name.startswith("neutral")]
        return min(pool, key=lambda mode: mode.damping_ratio)

    def table(self, *, max_rows: int | None = None, families_first: int | None = None) -> str:
        """A markdown table of the modes.

        Parameters
        ----------
        max_rows : int, optional
            Rows at most (the lowest natural frequencies).
        families_first : int, optional
            Keep only the first ``families_first`` modes of each family (then sort by
            frequency).
        """
        modes = self.modes
        if families_first is not None:
            modes = [m for m in modes if m.order <= families_first]
        if max_rows is not None:
            modes = modes[:max_rows]
        lines = [
            "| mode | eigenvalue (1/s) | f_n (Hz) | omega_n (rad/s) | f_d (Hz) | zeta | "
            "largest shares |",
            "| --- | --- | --- | --- | --- | --- | --- |",
        ]
        for mode in modes:
            shares = sorted(mode.shares.items(), key=lambda item: -item[1])[:3]
            text = ", ".join(f"{k} {v:.2f}" for k, v in shares if v >= 0.05)
            zeta = "-" if math.isnan(mode.damping_ratio) else f"{mode.damping_ratio:.4f}"
            value = mode.eigenvalue
            lines.append(
                f"| {mode.label} | {value.real:.5g} {'+' if value.imag >= 0 else '-'} "
                f"{abs(value.imag):.5g}j | {mode.natural_frequency_hz:.5g} | "
                f"{mode.natural_frequency:.5g} | {mode.damped_frequency_hz:.5g} | {zeta} | "
                f"{text} |"
            )
        return "\n".join(lines) + "\n"


def state_groups(model: LinearModel) -> tuple[np.ndarray, list[str], list[np.ndarray]]:
    """The orthogonal per-node change and the group of each (changed) state.

    Returns
    -------
    rotation : ndarray, shape (n, n)
        Orthogonal: the cable's node coordinates to (t, n, b), the vehicles' x, y to
        (along, across); identity elsewhere.
    groups : list of str
        The group names.
    members : list of ndarray of int
        The (rotated) state indices of each group.
    """
    n = model.num_states
    rotation = np.eye(n)
    labels = ["other"] * n
    index = {name: i for i, name in enumerate(model.state_names)}
    drift = model.drift
    speed = float(np.max(np.abs(drift))) if drift is not None else 0.0
    along = np.array([1.0, 0.0, 0.0])
    if speed > 0.0:
        # the heading of the steady tow from the vehicles' drift (x, y rates)
        for leaf in _VEHICLE_ROLES:
            if f"{leaf}.x" in index:
                rate = drift[[index[f"{leaf}.x"], index[f"{leaf}.y"], index[f"{leaf}.z"]]]
                if np.linalg.norm(rate[:2]) > 0:
                    along = np.array([rate[0], rate[1], 0.0]) / np.linalg.norm(rate[:2])
                break
    across = np.array([-along[1], along[0], 0.0])

    def rotate(indices: list[int], frame: np.ndarray) -> None:
        rows = np.asarray(indices)
        rotation[np.ix_(rows, rows)] = frame

    # vehicles and controllers
    for leaf, role in _VEHICLE_ROLES.items():
        for state, group in _GROUP_OF.items():
            key = f"{leaf}.{state}"
            if key in index:
                labels[index[key]] = f"{role} {group}"
        if f"{leaf}.x" in index:
            ix, iy = index[f"{leaf}.x"], index[f"{leaf}.y"]
            rotate([ix, iy], np.array([[along[0], along[1]], [across[0], across[1]]]))
            labels[ix] = f"{role} surge"
            labels[iy] = f"{role} sway-yaw"
    for leaf, role in _CONTROLLERS.items():
        for state, group in _CONTROLLER_GROUP.items():
            key = f"{leaf}.{state}"
            if key in index:
                labels[index[key]] = f"{role} {group}"
    # the cable: nodes by name "cable.node{i}.{c}" and "cable.d/dt node{i}.{c}"
    x0 = model.x0
    nodes = sorted({int(m.group(1)) for name in model.state_names if (m := _NODE.match(name))})
    names = ("cable axial", "cable transverse in-plane", "cable transverse out-of-plane")
    for node in nodes:
        gradient_keys = [f"cable.node{node}.{c}" for c in ("x'", "y'", "z'")]
        if not all(k in index for k in gradient_keys):
            continue
        tangent = np.array([x0[index[k]] for k in gradient_keys])
        tangent = tangent / np.linalg.norm(tangent)
        normal = np.cross(across, tangent)
        norm = np.linalg.norm(normal)
        normal = normal / norm if norm > 1e-9 else np.cross(tangent, [0.0, 0.0, 1.0])
        frame = np.vstack([tangent, normal, np.cross(tangent, normal)])
        for prefix in ("", "d/dt "):
            for coordinates, suffix in ((("x", "y", "z"), ""), (("x'", "y'", "z'"), _GRADIENT)):
                triple = [f"cable.{prefix}node{node}.{c}" for c in coordinates]
                if all(k in index for k in triple):
                    rows = [index[k] for k in triple]
                    rotate(rows, frame)
                    for row, name in zip(rows, names, strict=True):
                        labels[row] = name + suffix
    groups = sorted(set(labels))
    members = [np.array([i for i in range(n) if labels[i] == g]) for g in groups]
    return rotation, groups, members


def modal_analysis(
    model: LinearModel,
    *,
    neutral_tolerance: float = NEUTRAL_TOLERANCE,
    coupling_share: float = COUPLING_SHARE,
) -> ModalAnalysis:
    """Eigenvalues, frequencies, damping ratios and named modes of ``model``.

    Parameters
    ----------
    model : LinearModel
    neutral_tolerance : float
        |lambda| (1/s) below which a mode is neutral. Default 1e-7.
    coupling_share : float
        The towfish's and the cable transverse groups' least share for a pendulum or
        kiting mode (-). Default 0.15.

    Returns
    -------
    ModalAnalysis
        Modes sorted by natural frequency (module docstring for the names).
    """
    eigenvalues, left, right = scipy.linalg.eig(model.A, left=True, right=True)
    rotation, groups, members = state_groups(model)
    modes: list[Mode] = []
    for k, value in enumerate(eigenvalues):
        if value.imag < -1e-12 * max(1.0, abs(value)):
            continue  # the pair's other half
        v = right[:, k]
        w = left[:, k]
        scale = np.vdot(w, v)
        participation = np.abs((rotation @ w.conj()) * (rotation @ v)) / abs(scale)
        total = participation.sum()
        raw = {
            g: float(participation[idx].sum() / total) if idx.size else 0.0
            for g, idx in zip(groups, members, strict=True)
        }
        shares = _merge_gradients(raw)
        cable = sum(v for k, v in raw.items() if k.startswith("cable"))
        gradient = sum(v for k, v in raw.items() if k.endswith(_GRADIENT))
        magnitude = abs(value)
        neutral = magnitude < neutral_tolerance
        zeta = math.nan if neutral else -value.real / magnitude
        mode = Mode(
            eigenvalue=complex(value.real, abs(value.imag)),
            natural_frequency=float(magnitude),
            damped_frequency=float(abs(value.imag)),
            damping_ratio=float(zeta),
            shares=shares,
            vector=v / np.linalg.norm(v),
        )
        mode.name = _name(mode, model, neutral, coupling_share)
        if (
            mode.name.startswith("cable")
            and cable > 0
            and cable - gradient < BREATHING_SHARE * cable
        ):
            mode.name = "cable breathing (gradient only)"

        modes.append(mode)
    _label_neutral_modes(modes, model)
    modes.sort(key=lambda mode: (mode.natural_frequency, mode.eigenvalue.real))
    counts: dict[str, int] = {}
    for mode in modes:
        counts[mode.name] = counts.get(mode.name, 0) + 1
        mode.order = counts[mode.name]
    return ModalAnalysis(modes, model)


def _name(mode: Mode, model: LinearModel, neutral: bool, coupling_share: float) -> str:
    shares = mode.shares
    if neutral:
        best, overlap = "neutral", 0.0
        for name, vector in model.neutral_modes.items():
            value = abs(np.vdot(vector, mode.vector)) / np.linalg.norm(vector)
            if value > overlap:
                best, overlap = f"neutral {name.replace('_', '-')}", value
        return best
    fish = sum(v for k, v in shares.items() if k.startswith("towfish"))
    in_plane = shares.get("cable transverse in-plane", 0.0)
    out_plane = shares.get("cable transverse out-of-plane", 0.0)
    if fish >= coupling_share and in_plane + out_plane >= coupling_share:
        return (
            "towfish pendulum (in-plane)"
            if in_plane >= out_plane
            else "towfish kiting (out-of-plane)"
        )
    return max(shares.items(), key=lambda item: item[1])[0]


def _label_neutral_modes(modes: list[Mode], model: LinearModel) -> None:
    """Give the neutral modes the model's labelled null vectors when they span the same
    space (a repeated zero eigenvalue's eigenvectors are any basis of it)."""
    neutral = [mode for mode in modes if mode.name.startswith("neutral")]
    labelled = list(model.neutral_modes.items())
    if not neutral or len(neutral) != len(labelled):
        return
    basis = np.column_stack([mode.vector for mode in neutral])
    for mode, (name, vector) in zip(neutral, labelled, strict=True):
        unit = vector / np.linalg.norm(vector)
        coefficients = np.linalg.lstsq(basis, unit, rcond=None)[0]
        if np.linalg.norm(basis @ coefficients - unit) < 1e-6:
            mode.vector = unit.astype(complex)
            mode.name = f"neutral {name.replace('_', '-')}"
            mode.shares = _shares_of(unit, model)


def _shares_of(vector: np.ndarray, model: LinearModel) -> dict[str, float]:
    """Shares of a (real) neutral vector by its squared entries (no left vector: A v = 0
    and a repeated eigenvalue)."""
    rotation, groups, members = state_groups(model)
    weight = np.abs(rotation @ vector) ** 2
    total = weight.sum()
    return _merge_gradients(
        {
            g: float(weight[idx].sum() / total) if idx.size else 0.0
            for g, idx in zip(groups, members, strict=True)
        }
    )


def _merge_gradients(shares: dict[str, float]) -> dict[str, float]:
    """The cable's gradient groups added to their position groups."""
    merged: dict[str, float] = {}
    for key, value in shares.items():
        base = key[: -len(_GRADIENT)] if key.endswith(_GRADIENT) else key
        merged[base] = merged.get(base, 0.0) + value
    return merged

r"""Start shapes of the static solve: the configurations Newton starts from.

:func:`~tow_drake.cable.statics.solve_static` starts from a shape close to the
equilibrium of the still cable (and, at its full-load jump, of the cable under the
weight plus the normal drag of the current):

- Both ends held and the chord within 0.1 % of the cable length or longer: the elastic
  parabola (sag from the compatibility of length and tension), :func:`taut_guess`.
- Chord shorter (slack): Irvine's elastic catenary of the cable through both ends
  (``H`` and ``V`` solved by Newton from the inextensible catenary,
  :func:`elastic_catenary_forces`), nodes at their arc lengths and gradients stretched by
  ``1 + T / EA``, so that the start carries the catenary's tension and the tangent its
  geometric stiffness, :func:`catenary_guess`. A chord spanning less than 5 % of L
  across the load (one end nearly below the other) is given that span and the shape is
  sheared onto the ends (an open fold, not a hairpin); if the solve from there fails
  (e.g. an element folded into a cusp), a second start spans 25 % of L.
- One end free: the elastic free-end catenary, the cable running along the tension
  vector ``P = F + w (L - sigma) e_z`` from the held end (``F`` the free end's load),
  with a small tension across opened where ``P`` passes through zero (a buoyant end body
  lifting less than the cable weighs), :func:`hanging_guess`.
- A cantilever (clamped end, other end free) starts straight along the clamp.

:func:`start_direction` gives the direction the shape sags or hangs along.
"""

from __future__ import annotations

import numpy as np
import scipy.optimize

from tow_drake.cable.model import AncfCableModel

__all__ = [
    "catenary_guess",
    "elastic_catenary_forces",
    "hanging_guess",
    "start_direction",
    "taut_guess",
]


def _perpendicular(direction: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to the unit ``direction`` (the first axis not along it)."""
    trial = np.array([1.0, 0.0, 0.0])
    if abs(trial @ direction) > 0.9:
        trial = np.array([0.0, 1.0, 0.0])
    trial = trial - (trial @ direction) * direction
    return trial / np.linalg.norm(trial)


def elastic_catenary_forces(
    span: float, drop: float, length: float, load: float, ea: float, h0: float, v0: float
) -> tuple[float, float] | None:
    """End-A forces of Irvine's elastic catenary through two points.

    Parameters
    ----------
    span, drop : float
        Distance between the ends across the load (>= 0) and along it (m).
    length : float
        Unstretched cable length (m).
    load : float
        Distributed load per unstretched length (> 0) (N/m).
    ea : float
        Axial stiffness (N).
    h0, v0 : float
        Starting values of ``H`` (> 0) and ``V`` (N).

    Returns
    -------
    tuple of float or None
        ``(H, V)``: the tension at end A is ``(H, V)`` in the (across, along the load)
        axes, so the tension at arc length ``s`` is ``(H, V - load s)`` (N). ``None`` if
        Newton on ``(log H, V)`` (backtracking on the end mismatch) does not converge.
    """

    def mismatch(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        h, v = np.exp(z[0]), z[1]
        v_end = v - load * length
        t_a, t_b = np.hypot(h, v), np.hypot(h, v_end)
        angles = np.arcsinh(v / h) - np.arcsinh(v_end / h)
        x = h * length / ea + h / load * angles
        y = (v * length - 0.5 * load * length**2) / ea + (t_a - t_b) / load
        jacobian = np.array(
            [
                [
                    h * (length / ea + (angles - v / t_a + v_end / t_b) / load),
                    h * (1 / t_a - 1 / t_b) / load,
                ],
                [h * h * (1 / t_a - 1 / t_b) / load, length / ea + (v / t_a - v_end / t_b) / load],
            ]
        )
        return np.array([x - span, y - drop]), jacobian

    scale = max(span, abs(drop), 1e-9 * length)
    z = np.array([np.log(h0), v0])
    with np.errstate(all="ignore"):
        error, jacobian = mismatch(z)
        for _ in range(200):
            norm = float(np.max(np.abs(error)))
            if not np.isfinite(norm):
                return None
            if norm <= 1e-11 * scale:
                return float(np.exp(z[0])), float(z[1])
            try:
                step = np.linalg.solve(jacobian, -error)
            except np.linalg.LinAlgError:
                return None
            # At most a factor e^2 on H and a half of the total load on V per step.
            alpha = min(1.0, 2.0 / max(abs(step[0]), 1e-300))
            alpha = min(alpha, 0.5 * load * length / max(abs(step[1]), 1e-300))
            while alpha > 1e-8:
                trial = z + alpha * step
                error_trial, jacobian_trial = mismatch(trial)
                if np.all(np.isfinite(error_trial)) and np.max(np.abs(error_trial)) < norm:
                    break
                alpha *= 0.5
            else:
                return None
            z, error, jacobian = trial, error_trial, jacobian_trial
    return None


def catenary_guess(
    model: AncfCableModel,
    start: np.ndarray,
    end: np.ndarray,
    load_direction: np.ndarray,
    load_per_length: float = 0.0,
    min_span_fraction: float = 0.05,
) -> np.ndarray:
    """Catenary of length L from ``start`` to ``end`` sagging along ``load_direction``.

    The elastic catenary (Irvine) under ``load_per_length`` (N/m), nodes at their arc
    lengths and gradients ``(1 + T / EA)`` times the unit tangent; the inextensible one
    with unit gradients if the load is zero or the elastic one cannot be solved. A chord
    spanning less than ``min_span_fraction`` of L (at most L / 2) across the load (one
    end nearly below the other) is given that span and the shape sheared onto the ends,
    so that the bottom of the folded cable starts open rather than as a hairpin.
    """
    length = model.length
    chord = end - start
    drop = float(chord @ load_direction)  # along the load ("down")
    across = chord - drop * load_direction
    span = float(np.linalg.norm(across))
    min_span = min_span_fraction * length
    if span < 1e-9 * length:  # chord along the load: pick any perpendicular direction
        across_unit = _perpendicular(load_direction)
    else:
        across_unit = across / span
    span = max(span, min(min_span, 0.5 * length))
    target = np.sqrt(max(length**2 - drop**2, span**2 * (1 + 1e-9)))

    def excess(log_a: float) -> float:
        a = np.exp(log_a)
        with np.errstate(over="ignore"):
            return 2.0 * a * np.sinh(span / (2.0 * a)) - target

    # 2 a sinh(h / 2a) decreases in a from infinity to h.
    log_high = np.log(span) + 20.0
    log_low = np.log(span) - 10.0
    while excess(log_low) < 0.0:
        log_low -= 5.0
    a = float(np.exp(scipy.optimize.brentq(excess, log_low, log_high, xtol=1e-14)))
    x0 = span / 2.0 + a * np.arcsinh(drop / (2.0 * a * np.sinh(span / (2.0 * a))))
    arc = model.node_arc_lengths()
    forces = None
    if load_per_length > 0.0:
        w = load_per_length
        forces = elastic_catenary_forces(
            span, drop, length, w, model.axial_stiffness, w * a, w * a * np.sinh(x0 / a)
        )
    if forces is not None:
        h, v = forces
        ea = model.axial_stiffness
        v_s = v - w * arc
        tension = np.hypot(h, v_s)
        x = h * arc / ea + h / w * (np.arcsinh(v / h) - np.arcsinh(v_s / h))
        y = (v * arc - 0.5 * w * arc**2) / ea + (np.hypot(h, v) - tension) / w
        stretch = 1.0 + tension / ea
        gradient_across, gradient_down = stretch * h / tension, stretch * v_s / tension
    else:
        scaled = arc * ((a * (np.sinh((span - x0) / a) + np.sinh(x0 / a))) / length)
        x = x0 + a * np.arcsinh(scaled / a - np.sinh(x0 / a))
        y = a * (np.cosh(x0 / a) - np.cosh((x - x0) / a))
        slope = (x - x0) / a
        gradient_across, gradient_down = 1.0 / np.cosh(slope), -np.tanh(slope)
    q = np.empty((model.num_nodes, 2, 3))
    q[:, 0] = start + x[:, None] * across_unit + y[:, None] * load_direction
    q[:, 1] = (
        gradient_across[:, None] * across_unit[None, :]
        + gradient_down[:, None] * load_direction[None, :]
    )
    # Shear so the end positions are exact (the guess is only a starting point).
    q[:, 0] += np.linspace(0.0, 1.0, model.num_nodes)[:, None] * (end - q[-1, 0])
    return q.ravel()


def taut_guess(
    model: AncfCableModel, start: np.ndarray, end: np.ndarray, load_direction: np.ndarray
) -> np.ndarray:
    """Elastic parabola between two held ends a cable length or more apart.

    The sag ``s`` across the chord (along the part of the unit ``load_direction``
    normal to it) solves the compatibility of the parabola's length with the stretch of
    its tension ``H = w_n d^2 / (8 s)``: ``d + 8 s^2 / (3 d) = L (1 + H / EA)``.
    """
    chord = end - start
    span = float(np.linalg.norm(chord))
    along = chord / span
    across = load_direction - (load_direction @ along) * along
    w_normal = abs(model.wet_weight_per_length) * float(np.linalg.norm(across))
    if w_normal <= 0.0:
        return model.straight_configuration(start, end)
    across /= np.linalg.norm(across)
    length, ea = model.length, model.axial_stiffness

    def mismatch(sag: float) -> float:
        tension = w_normal * span**2 / (8.0 * sag)
        return span + 8.0 * sag**2 / (3.0 * span) - length * (1.0 + tension / ea)

    sag = scipy.optimize.brentq(mismatch, 1e-9 * span, span, xtol=1e-12 * span)
    stretch = 1.0 + w_normal * span**2 / (8.0 * sag * ea)
    x = np.linspace(0.0, span, model.num_nodes)
    slope = 4.0 * sag * (span - 2.0 * x) / span**2
    q = np.empty((model.num_nodes, 2, 3))
    q[:, 0] = start + x[:, None] * along + (4.0 * sag * x * (span - x) / span**2)[:, None] * across
    tangent = along + slope[:, None] * across
    q[:, 1] = stretch * tangent / np.linalg.norm(tangent, axis=1)[:, None]
    return q.ravel()


def hanging_guess(
    model: AncfCableModel,
    held: np.ndarray,
    held_at_a: bool,
    end_load: np.ndarray,
    direction: np.ndarray,
    distributed_load: np.ndarray | None = None,
) -> np.ndarray:
    """Elastic hanging shape from the held end under the weight and a load on the free end.

    At unstretched distance ``sigma`` from the held end the tension vector is
    ``P = F + p (L - sigma)`` (``F`` = ``end_load`` (N), ``p`` = ``distributed_load``,
    default the wet weight ``w e_z`` (N/m)); the cable runs along ``P / |P|`` with the
    stretch ``1 + |P| / EA`` (the free-end catenary in closed form). Where ``|P|`` would
    vanish (a buoyant end load lifting less than the cable weighs: the cable folds
    back) a tension across ``p`` of 2 % of the load scale opens the fold. A cable
    without distributed load hangs straight along ``F``, or along the unit
    ``direction`` if ``F`` is zero.
    """
    length, ea = model.length, model.axial_stiffness
    if distributed_load is None:
        distributed_load = np.array([0.0, 0.0, model.wet_weight_per_length])
    w = float(np.linalg.norm(distributed_load))
    sigma = model.node_arc_lengths() if held_at_a else length - model.node_arc_lengths()
    load = np.asarray(end_load, dtype=float)
    vertical = distributed_load / w if w > 0.0 else np.array([0.0, 0.0, 1.0])
    sign = 1.0 if held_at_a else -1.0  # d/ds (A to B) = sign * d/dsigma
    if w == 0.0:
        pull = load if load.any() else direction
        unit = pull / np.linalg.norm(pull)
        stretch = 1.0 + float(np.linalg.norm(load)) / ea
        q = np.empty((model.num_nodes, 2, 3))
        q[:, 0] = held + (stretch * sigma)[:, None] * unit
        q[:, 1] = sign * stretch * unit
        return q.ravel()
    c_z = float(load @ vertical)
    c_vec = load - c_z * vertical
    c = float(np.linalg.norm(c_vec))
    u = c_z + w * (length - sigma)  # vertical tension at each node
    opening = 0.02 * (abs(w) * length + float(np.linalg.norm(load)))
    if c < opening and c_z * (c_z + w * length) < 0.0:  # the tension passes through zero
        c_vec = (c_vec / c if c > 0.0 else _perpendicular(vertical)) * opening
        c = opening
    tension = np.hypot(c, u)
    # At a zero-tension point (an unloaded free end) the cable runs along the weight.
    u_direction = np.where(tension > 0.0, u, w)
    tension_direction = np.where(tension > 0.0, tension, abs(w))
    u_0 = c_z + w * length
    vertical_part = -(tension - np.hypot(c, u_0)) / w
    elastic = (
        c_vec[None, :] * sigma[:, None]
        + vertical * (c_z * sigma + w * (length * sigma - 0.5 * sigma**2))[:, None]
    ) / ea
    q = np.empty((model.num_nodes, 2, 3))
    q[:, 0] = held + vertical_part[:, None] * vertical + elastic
    if c > 0.0:
        across = -(np.arcsinh(u / c) - np.arcsinh(u_0 / c)) / w
        q[:, 0] += across[:, None] * c_vec[None, :]
    pull = c_vec[None, :] + u_direction[:, None] * vertical[None, :]
    q[:, 1] = sign * (1.0 + tension / ea)[:, None] * pull / tension_direction[:, None]
    return q.ravel()


def start_direction(load: np.ndarray, current: np.ndarray) -> tuple[np.ndarray, float]:
    """Unit direction the start shape sags or hangs along, and where the current ramp starts.

    Along ``load`` (the weight); for a weightless cable along the current, applied at
    once (ramp start 1); with neither, straight down.
    """
    if load.any():
        return load / np.linalg.norm(load), 0.0
    if current.any():
        return current / np.linalg.norm(current), 1.0
    return np.array([0.0, 0.0, 1.0]), 1.0

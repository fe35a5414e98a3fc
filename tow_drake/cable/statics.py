r"""Static equilibrium of the ANCF cable by Newton's method with continuation.

Solves ``f(q; u) + f_ends(u) = 0`` for the free coordinates of a still cable, where
``f`` is :meth:`AncfCableModel.generalized_force` at zero velocity (elastic forces, weight
less buoyancy and the steady drag of the current ``u`` on the still cable) and
``f_ends`` the point loads at the ends (a body's wet weight and its drag
``0.5 rho Cd A |u| u``). Pinned ends fix a node's position, clamped ends also its
gradient (see :func:`~tow_drake.cable.ends.fixed_coordinate_mask`).

Method
------
- Start: the shapes of :mod:`~tow_drake.cable.start_shapes`: the elastic parabola (taut),
  the elastic catenary (slack), the free-end catenary (one end free), straight (cantilever).
- Continuation on the current: the current is ramped ``u(lambda) = lambda u`` from 0 to 1
  with adaptive steps (halved when Newton fails, doubled when it converges in at most 6
  iterations) and a secant predictor (dropped if it fails), so the cable streams out
  gradually from the still-water shape; for a cantilever the end loads ramp with it. When
  the step falls below ``_JUMP_STEP`` (1/64) -- a fold of the load path (snap-through)
  or a slack, neutral state on the way -- the full load is solved at once, from the last
  equilibrium and then from the full-load start (the catenary or hanging shape under the
  weight plus the normal drag of a cable across the current).
- Each load step: Newton with the analytic banded tangent ``K = -df/dq`` (elastic + drag
  on the still cable), solved by :func:`scipy.linalg.solve_banded` with the fixed
  coordinates eliminated, full steps (capped at L / 4 in any position); with drag then a
  backtracking line search on the residual norm. At the start and at the full-load jump
  Newton is globalised: a trust-region (Levenberg-Marquardt) Newton ``(K + sigma M) d =
  r`` on the potential energy (shift by the mass matrix ``M``; accepted when the energy
  falls by 1e-4 of the model's prediction), which descends to an energy minimum from any
  start; with drag, on the energy less the work of the drag frozen at each iterate, with
  a full Newton step of the complete tangent taken when it halves the residual.
- An equilibrium is returned only if stable where compressed: more compression than
  ``_COMPRESSION_FACTOR`` (10) times the load scale is refused, and any compression above
  1e-3 of it needs a positive definite tangent (with drag: eigenvalues in the right
  half-plane), which rejects a straight cable standing against its weight or a slack
  cable found straight.
- A given ``initial`` configuration is tried at full load with plain Newton; if that
  fails, or gives a refused equilibrium, the default start and the ramp are used.

Measured (one core, load ~1): case 2 catenary, 20 elements, 3 Newton iterations, 1 ms;
case 5 with 40 elements, 24 iterations in 6 ms without the end body, 17 in 4 ms with it.
On the 150 random problems of ``tests/test_cable_statics_random.py`` (20-1000 m, 5-80
elements, slack to taut chords in any direction, currents to 1.5 m/s in any direction,
end B pinned, free or a body) 12.7 s in all.

Limits
------
Both ends held farther apart than ``L (1 + MAX_STATIC_STRAIN)`` raise ``ValueError``
naming the distance and the limit: a strain of 1 % is a tension of 0.01 EA (92 kN for
the thesis cable), beyond the working load of any 41 mm tow cable and outside the
small-strain elastic law. NaN inputs, both ends free and coincident pinned ends raise
``ValueError``. A failure of the solver itself raises :class:`StaticDidNotConverge` (a
``ValueError``) naming the load step and the residual. Known limit: a current with an
upward component whose drag on a level cable exceeds the cable's weight
(``0.5 rho d Cn |u| (-u_z) > w``) inverts a slack or hanging cable through a fold or a
neutral state of the load path; on 10-20 % of such random problems (19 of 194) the
solver still fails. Every other problem tried (about 680) converged.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from tow_drake._validation import require_vector
from tow_drake.cable.banded import (
    ConstrainedRows,
    banded_multiply,
    banded_to_dense,
    symmetric_to_general_banded,
)
from tow_drake.cable.ends import (
    COORDINATES_PER_NODE,
    END_CLAMPED,
    END_FREE,
    LOWER_BANDWIDTH,
    CableEnd,
    fixed_coordinate_mask,
)
from tow_drake.cable.model import AncfCableModel
from tow_drake.cable.start_shapes import (
    catenary_guess,
    hanging_guess,
    start_direction,
    taut_guess,
)

MAX_STATIC_STRAIN = 0.01  # largest mean strain of a cable held at both ends (-)
_TAUT_GUESS_SLACK = 1e-3  # chords within this fraction of L start from the elastic parabola
_COMPRESSION_FACTOR = 10.0  # reject equilibria compressed beyond this many load scales
_MIN_LINE_SEARCH_STEP = 1.0 / 1024.0  # smallest damped Newton step (-)
_MIN_CONTINUATION_STEP = 1.0 / 1024.0  # smallest step of the current ramp (-)
_JUMP_STEP = 1.0 / 64.0  # ramp step below which the full load is tried at once (-)
_WIDE_SPAN_FRACTION = 0.25  # the second catenary start spans at least this fraction of L
_GLOBAL_ITERATIONS = 400  # iterations of the globalised Newton per load step


class StaticDidNotConverge(ValueError):
    """The static solver failed on a problem it could not prove infeasible."""


@dataclass
class StaticSolution:
    """The result of :func:`solve_static`.

    Attributes
    ----------
    q : ndarray, shape (N,)
        Equilibrium coordinates.
    end_a_force, end_b_force : ndarray, shape (3,)
        Force the cable applies to the support or body at each end, world NED (N), read
        from the reaction at the end's fixed position coordinates (zero at a free end).
    iterations : int
        Newton iterations over all continuation steps.
    continuation_steps : int
        Accepted steps of the current ramp.
    residual_norm : float
        Largest residual force on a free coordinate at the end (N).
    """

    q: np.ndarray
    end_a_force: np.ndarray
    end_b_force: np.ndarray
    iterations: int
    continuation_steps: int
    residual_norm: float


def _end_loads(model: AncfCableModel, end: CableEnd, current: np.ndarray) -> np.ndarray:
    load = np.zeros(3) if end.force is None else np.array(end.force, dtype=float)
    if end.drag_area:
        speed = float(np.linalg.norm(current))
        load += 0.5 * model.water.density * end.drag_area * speed * current
    return load


def solve_static(
    model: AncfCableModel,
    end_a: CableEnd,
    end_b: CableEnd,
    *,
    current: Sequence[float] | None = None,
    initial: np.ndarray | None = None,
    tolerance: float = 1e-9,
    max_iterations: int = 25,
) -> StaticSolution:
    """Static equilibrium of a still cable held at its ends, in a uniform current.

    Parameters
    ----------
    model : AncfCableModel
        The discretised cable.
    end_a, end_b : CableEnd
        End conditions at node 0 and node n; at least one must be pinned or clamped.
        Point loads (``force``, ``drag_area``) act on the end node.
    current : array_like, shape (3,), optional
        Uniform current, world NED (m/s). Default ``model.water.current``.
    initial : ndarray, shape (N,), optional
        Starting coordinates (its fixed coordinates are overwritten); default: the start
        described in the module docstring. With ``initial`` the current is applied at once;
        if Newton fails from it, the default start and the ramp are used instead.
    tolerance : float
        Convergence when the largest residual on a free coordinate is below
        ``tolerance`` times the load scale (total weight, end loads and drag) (-).
    max_iterations : int
        Full Newton iterations per continuation step before the globalised iterations
        (which take up to ``_GLOBAL_ITERATIONS``) (-).

    Returns
    -------
    StaticSolution

    Raises
    ------
    ValueError
        The problem has no static equilibrium, or the input is invalid: both ends free,
        NaN inputs, both ends held farther apart than ``L (1 + MAX_STATIC_STRAIN)`` (the
        message names the distance and the limit), pinned ends at one point. If the
        solver fails on a problem that has an equilibrium (not seen on the random set of
        ``tests/test_cable_statics_random.py``) it raises :class:`StaticDidNotConverge`,
        a ``ValueError`` naming the load step and the residual.

    Notes
    -----
    When the held end is clamped and the other free (a cantilever), the start is straight
    along the clamp and the end loads are ramped together with the current.
    """
    if not isinstance(model, AncfCableModel):
        raise ValueError(f"model must be an AncfCableModel, got {type(model).__name__}")
    u_full = (
        model.current.copy() if current is None else require_vector("current", current, 3, "m/s")
    )
    n = model.num_elements
    fixed = fixed_coordinate_mask(n, end_a.kind, end_b.kind)
    if not fixed.any():
        raise ValueError("solve_static needs at least one end pinned or clamped, both are free")
    held_a = end_a.kind != END_FREE
    held_b = end_b.kind != END_FREE
    prescribed = np.zeros(model.num_coordinates)
    for end, node in ((end_a, 0), (end_b, n)):
        base = COORDINATES_PER_NODE * node
        if end.kind != END_FREE:
            prescribed[base : base + 3] = end.position
        if end.kind == END_CLAMPED:
            prescribed[base + 3 : base + 6] = end.tangent
    length = model.length
    weight_direction = np.array([0.0, 0.0, np.sign(model.wet_weight_per_length)])

    if held_a and held_b:
        chord = np.asarray(end_b.position) - np.asarray(end_a.position)
        distance = float(np.linalg.norm(chord))
        if distance > length * (1.0 + MAX_STATIC_STRAIN):
            raise ValueError(
                f"end positions are {distance:.6g} m apart, farther than the cable of "
                f"length {length:.6g} m can stretch to: the limit is "
                f"L (1 + {MAX_STATIC_STRAIN}) = {length * (1 + MAX_STATIC_STRAIN):.6g} m "
                f"(a strain of {MAX_STATIC_STRAIN:.0%}, tension "
                f"{MAX_STATIC_STRAIN * model.axial_stiffness:.4g} N)"
            )
        if distance == 0.0 and END_CLAMPED not in (end_a.kind, end_b.kind):
            raise ValueError("pinned end positions must differ [m], both are the same point")

    drag_per_length = (
        0.5
        * model.water.density
        * model.params.diameter
        * model.params.normal_drag_coefficient
        * float(u_full @ u_full)
    )

    def default_start(wide: bool = False) -> tuple[np.ndarray, float, bool]:
        """Start shape, where the current ramp starts, and whether end loads ramp too.

        ``wide``: the catenary start spans at least ``_WIDE_SPAN_FRACTION`` of L.
        """
        if held_a and held_b:
            start_pos = np.asarray(end_a.position, dtype=float)
            end_pos = np.asarray(end_b.position, dtype=float)
            direction, ramp = start_direction(weight_direction, u_full)
            if distance >= length * (1.0 - _TAUT_GUESS_SLACK):
                return taut_guess(model, start_pos, end_pos, direction), ramp, False
            load = abs(model.wet_weight_per_length) if ramp == 0.0 else drag_per_length
            fraction = _WIDE_SPAN_FRACTION if wide else 0.05
            guess = catenary_guess(model, start_pos, end_pos, direction, load, fraction)
            return guess, ramp, False
        end_held = end_a if held_a else end_b
        end_free = end_b if held_a else end_a
        net = model.wet_weight_per_length * length * np.array([0.0, 0.0, 1.0])
        if end_free.force is not None:
            net = net + np.asarray(end_free.force)
        direction, ramp = start_direction(net, u_full)
        held_position = np.asarray(end_held.position, dtype=float)
        if end_held.kind == END_CLAMPED:
            # The clamp sets the start direction: ramp the end loads with the current.
            direction = np.asarray(end_held.tangent) * (1.0 if held_a else -1.0)
            far = held_position + length * direction
            start = (
                model.straight_configuration(held_position, far)
                if held_a
                else model.straight_configuration(far, held_position)
            )
            return start, ramp, True
        end_load = _end_loads(model, end_free, ramp * u_full)
        return hanging_guess(model, held_position, held_a, end_load, direction), ramp, False

    if initial is not None:
        q = np.array(initial, dtype=float)
        if q.shape != (model.num_coordinates,) or not np.all(np.isfinite(q)):
            raise ValueError(
                f"initial must be a finite vector of {model.num_coordinates} coordinates, "
                f"got shape {q.shape}"
            )
        ramp_start, ramp_end_forces = 1.0, False
    else:
        q, ramp_start, ramp_end_forces = default_start()
    q[fixed] = prescribed[fixed]

    free = ~fixed
    eliminate = ConstrainedRows(model.num_coordinates, np.flatnonzero(fixed))
    end_a_index = slice(0, 3)
    end_b_index = slice(COORDINATES_PER_NODE * n, COORDINATES_PER_NODE * n + 3)

    ramping = {"end_forces": ramp_end_forces}

    def end_loads(lam: float) -> tuple[np.ndarray, np.ndarray]:
        u = lam * u_full
        scale = lam if ramping["end_forces"] else 1.0
        return scale * _end_loads(model, end_a, u), scale * _end_loads(model, end_b, u)

    def residual(q_: np.ndarray, lam: float) -> np.ndarray:
        r = model.static_force(q_, lam * u_full)
        load_a, load_b = end_loads(lam)
        r[end_a_index] += load_a
        r[end_b_index] += load_b
        return r

    def free_residual(q_: np.ndarray, lam: float) -> np.ndarray:
        r = residual(q_, lam)
        r[fixed] = 0.0
        return r

    def energy(q_: np.ndarray, lam: float) -> float:
        """Potential energy of a conservative load step: elastic, weight, end loads (J)."""
        load_a, load_b = end_loads(lam)
        return (
            model.potential_energy(q_)
            - float(load_a @ q_[end_a_index])
            - float(load_b @ q_[end_b_index])
        )

    def conservative(lam: float) -> bool:
        """Whether the loads at ``lam`` derive from a potential (no drag on the cable)."""
        return lam == 0.0 or not u_full.any() or model.water.density == 0.0

    end_scale = sum(float(np.linalg.norm(_end_loads(model, e, u_full))) for e in (end_a, end_b))
    force_scale = abs(model.wet_weight_per_length) * length + drag_per_length * length + end_scale
    force_scale = max(force_scale, 1e-6 * model.axial_stiffness)
    threshold = tolerance * force_scale
    # The shift of the globalised Newton, K + sigma M: its smallest nonzero value is a
    # thousandth of the pendulum stiffness of the cable, load / (mass L) (1/s^2).
    mass = symmetric_to_general_banded(model.structural_mass_banded)
    sigma_floor = 1e-3 * force_scale / (model.mass_per_length * length * length)

    def newton(
        q_start: np.ndarray, lam: float, damped: bool
    ) -> tuple[np.ndarray, bool, int, float]:
        """Newton iterations on the free coordinates.

        Undamped: full steps (quadratic convergence near the solution), failing when the
        residual grows 1e4-fold. Damped: backtracking on the residual norm.
        """
        q_ = q_start.copy()
        r = free_residual(q_, lam)
        norm = float(np.max(np.abs(r)))
        first_norm = norm
        for iteration in range(1, max_iterations + 1):
            if norm <= threshold:
                return q_, True, iteration - 1, norm
            ab = eliminate.apply(model.stiffness_banded(q_, None, lam * u_full))
            try:
                step = scipy.linalg.solve_banded(
                    (LOWER_BANDWIDTH, LOWER_BANDWIDTH), ab, r, check_finite=False
                )
            except (np.linalg.LinAlgError, ValueError):
                return q_, False, iteration, norm
            if not np.all(np.isfinite(step)):
                return q_, False, iteration, norm
            step[fixed] = 0.0
            # Limit a step to a quarter of the cable length in any position coordinate.
            largest = float(np.max(np.abs(step.reshape(-1, 2, 3)[:, 0])))
            alpha = min(1.0, 0.25 * length / largest) if largest > 0 else 1.0
            if largest <= 1e-13 * length and norm <= 1e3 * threshold:
                return q_, True, iteration, norm  # converged to round-off
            base = float(np.linalg.norm(r))
            while True:
                trial = q_ + alpha * step
                r_trial = free_residual(trial, lam)
                finite = bool(np.all(np.isfinite(r_trial)))
                if not damped and finite:
                    break
                if finite and np.linalg.norm(r_trial) <= (1.0 - 1e-4 * alpha) * base:
                    break
                alpha *= 0.5
                if alpha < _MIN_LINE_SEARCH_STEP:
                    return q_, False, iteration, norm
            q_, r = trial, r_trial
            norm = float(np.max(np.abs(r)))
            if not np.isfinite(norm) or norm > 1e4 * max(first_norm, force_scale):
                return q_, False, iteration, norm
        return q_, norm <= threshold, max_iterations, norm

    def shifted_step(
        stiffness: np.ndarray, sigma: float
    ) -> tuple[np.ndarray, np.ndarray, float] | None:
        """Solve ``(K + sigma M) d = r`` on the free coordinates; the step is cut to a
        quarter of the cable length in any position. ``(d, matrix, cut)``, or ``None``."""
        ab = eliminate.apply(stiffness + sigma * mass)
        try:
            step = scipy.linalg.solve_banded(
                (LOWER_BANDWIDTH, LOWER_BANDWIDTH), ab, r_work["r"], check_finite=False
            )
        except (np.linalg.LinAlgError, ValueError):
            return None
        if not np.all(np.isfinite(step)):
            return None
        step[fixed] = 0.0
        largest = float(np.max(np.abs(step.reshape(-1, 2, 3)[:, 0])))
        alpha = min(1.0, 0.25 * length / largest) if largest > 0 else 1.0
        return step, ab, alpha

    r_work: dict[str, np.ndarray] = {}

    def descend(q_start: np.ndarray, lam: float) -> tuple[np.ndarray, bool, int, float]:
        """Trust-region Newton on the potential energy (the drag frozen as a dead load).

        The step solves ``(K + sigma M) d = r`` (a Levenberg-Marquardt shift by the mass
        matrix ``M``). A trial is accepted when it lowers the merit by at least 1e-4 of
        the decrease the quadratic model predicts (or, at round-off, lowers the residual);
        the shift grows 4-fold on a rejection and falls 4-fold, to 0, after a good step.
        Without drag the merit is the potential energy (elastic, weight, end loads) and
        ``K`` its Hessian, so the iterations descend to a stable equilibrium (an energy
        minimum) from any start and end with full Newton steps. With drag the merit is
        the energy less the work of the drag frozen at the iterate (a dead load, updated
        every iteration) and ``K`` the tangent without drag; a full Newton step with the
        complete tangent is tried first and taken if it halves the residual, which gives
        the quadratic convergence at the end.
        """
        q_ = q_start.copy()
        r = free_residual(q_, lam)
        norm = float(np.max(np.abs(r)))
        if not np.isfinite(norm):
            return q_, False, 0, norm
        energetic = conservative(lam)
        still = np.zeros(3)
        sigma = 0.0
        iterations = 0
        while iterations < _GLOBAL_ITERATIONS:
            if norm <= threshold:
                return q_, True, iterations, norm
            iterations += 1
            base = float(np.linalg.norm(r))
            r_work["r"] = r
            if energetic:
                dead = None
                stiffness = model.stiffness_banded(q_, None, lam * u_full)
            else:
                solved = shifted_step(model.stiffness_banded(q_, None, lam * u_full), 0.0)
                if solved is not None:
                    step, _, alpha = solved
                    trial = q_ + alpha * step
                    r_trial = free_residual(trial, lam)
                    norm_trial = float(np.linalg.norm(r_trial))
                    if np.isfinite(norm_trial) and norm_trial <= 0.5 * base:
                        q_, r = trial, r_trial
                        norm = float(np.max(np.abs(r)))
                        sigma = 0.0
                        continue
                dead = model.static_force(q_, lam * u_full) - model.static_force(q_, still)
                stiffness = model.stiffness_banded(q_, None, still)

            def merit(x: np.ndarray, dead: np.ndarray | None = dead) -> float:
                value_ = energy(x, lam)
                return value_ if dead is None else value_ - float(dead @ x)

            value = merit(q_)
            while True:
                solved = shifted_step(stiffness, sigma)
                if solved is not None:
                    step, ab, alpha = solved
                    trial = q_ + alpha * step
                    r_trial = free_residual(trial, lam)
                    norm_trial = float(np.linalg.norm(r_trial))
                    if np.isfinite(norm_trial):
                        value_trial = merit(trial)
                        curvature = float(step @ banded_multiply(ab, step))
                        curvature -= sigma * float(step @ banded_multiply(mass, step))
                        predicted = alpha * float(r @ step) - 0.5 * alpha**2 * curvature
                        actual = value - value_trial
                        roundoff = 1e-12 * (abs(value) + force_scale * length)
                        ratio = actual / predicted if predicted > 0.0 else -1.0
                        if (predicted > 0.0 and actual >= 1e-4 * predicted) or (
                            abs(actual) <= roundoff and norm_trial < base
                        ):
                            break
                sigma = max(4.0 * sigma, sigma_floor)
                if sigma > 1e16 * sigma_floor:
                    return q_, False, iterations, norm
            q_, r = trial, r_trial
            norm = float(np.max(np.abs(r)))
            if ratio > 0.5 and alpha == 1.0:
                sigma = 0.0 if sigma <= sigma_floor else 0.25 * sigma
            elif ratio < 0.25:
                sigma = max(2.0 * sigma, sigma_floor)
        return q_, norm <= threshold, iterations, norm

    def compression(q_: np.ndarray) -> float:
        """Largest axial compression (N), 0 if the cable is in tension everywhere."""
        return max(0.0, -float(np.min(model.tension_at_gauss_points(q_)[1])))

    compression_limit = _COMPRESSION_FACTOR * force_scale
    free_index = np.flatnonzero(free)

    def acceptable(q_: np.ndarray, lam: float) -> bool:
        """An equilibrium to return: not compressed beyond the limit, and stable where
        it is compressed (the tangent positive definite; with drag, its eigenvalues in
        the right half-plane), which rejects e.g. a straight cable standing on its
        support against its weight."""
        squeezed = compression(q_)
        if squeezed > compression_limit:
            return False
        if squeezed <= 1e-3 * force_scale:
            return True
        dense = banded_to_dense(
            model.stiffness_banded(q_, None, lam * u_full), LOWER_BANDWIDTH, LOWER_BANDWIDTH
        )[np.ix_(free_index, free_index)]
        if conservative(lam):
            try:
                np.linalg.cholesky(0.5 * (dense + dense.T))
            except np.linalg.LinAlgError:
                return False
            return True
        # With drag the tangent is not symmetric: stable when its eigenvalues are.
        eigenvalues = np.linalg.eigvals(dense)
        return bool(np.all(eigenvalues.real > -1e-9 * np.max(np.abs(eigenvalues))))

    def solve(
        q_start: np.ndarray, lam: float, globalise: bool = True
    ) -> tuple[np.ndarray, bool, int, float]:
        """Newton (full steps, then damped with drag), then the globalised iterations."""
        q_new, ok, its, norm = newton(q_start, lam, damped=False)
        if ok and acceptable(q_new, lam):
            return q_new, ok, its, norm
        if not conservative(lam):
            q_new, ok, its_damped, norm = newton(q_start, lam, damped=True)
            its += its_damped
            if ok and acceptable(q_new, lam):
                return q_new, ok, its, norm
        if not globalise:
            return q_new, False, its, norm
        q_new, ok, its_global, norm = descend(q_start, lam)
        ok = ok and acceptable(q_new, lam)
        return q_new, ok, its + its_global, norm

    def full_load_start() -> np.ndarray:
        """Start shape under the full current: the catenary (or hanging shape) under the
        weight plus the normal drag of a cable lying across the current, ``w e_z + 0.5
        rho d Cn |u| u`` (N/m)."""
        speed = float(np.linalg.norm(u_full))
        drag = (drag_per_length / speed) * u_full if speed > 0.0 else np.zeros(3)
        load = model.wet_weight_per_length * np.array([0.0, 0.0, 1.0]) + drag
        magnitude = float(np.linalg.norm(load))
        direction = load / magnitude if magnitude > 0.0 else np.array([0.0, 0.0, 1.0])
        if held_a and held_b:
            start_pos = np.asarray(end_a.position, dtype=float)
            end_pos = np.asarray(end_b.position, dtype=float)
            if distance >= length * (1.0 - _TAUT_GUESS_SLACK):
                return model.straight_configuration(start_pos, end_pos)
            return catenary_guess(model, start_pos, end_pos, direction, magnitude)
        end_held = end_a if held_a else end_b
        end_free = end_b if held_a else end_a
        return hanging_guess(
            model,
            np.asarray(end_held.position, dtype=float),
            held_a,
            _end_loads(model, end_free, u_full),
            direction,
            load,
        )

    total_iterations = 0
    steps = 0
    if not (u_full.any() or ramp_end_forces):
        ramp_start = 1.0  # nothing to ramp
    lam = ramp_start
    step_size = 0.25

    q, ok, its, norm = solve(q, lam, globalise=initial is None)
    total_iterations += its
    if ok and initial is not None and compression(q) > compression_limit:
        ok = False  # a compressed (buckling-unstable) equilibrium, e.g. a slack straight line
    if not ok and initial is not None:
        # The given start failed at full load: fall back to the default start and ramp.
        q, lam, ramping["end_forces"] = default_start()
        q[fixed] = prescribed[fixed]
        if not (u_full.any() or ramping["end_forces"]):
            lam = 1.0
        q, ok, its, norm = solve(q, lam)
        total_iterations += its
    if not ok and held_a and held_b and distance < length * (1.0 - _TAUT_GUESS_SLACK):
        # A slack start folded too tightly for the mesh (a cusp in an element, under
        # compression): start again from a wider catenary.
        q, lam, ramping["end_forces"] = default_start(wide=True)
        q[fixed] = prescribed[fixed]
        if not (u_full.any() or ramping["end_forces"]):
            lam = 1.0
        q, ok, its, norm = solve(q, lam)
        total_iterations += its
    if not ok:
        raise StaticDidNotConverge(
            f"static Newton did not converge at the start (current scaled by {lam:.4g}): "
            f"residual {norm:.4g} N after {its} iterations"
        )
    q_previous, lam_previous = None, lam
    jumped = False
    while lam < 1.0:
        target = min(1.0, lam + step_size)
        guess = q
        if q_previous is not None:  # secant predictor along the continuation path
            guess = q + (q - q_previous) * ((target - lam) / (lam - lam_previous))
            guess[fixed] = prescribed[fixed]
        q_new, ok, its, norm = solve(guess, target, globalise=False)
        if not ok and q_previous is not None:
            q_new, ok, its_plain, norm = solve(q, target, globalise=False)  # no predictor
            its += its_plain
        total_iterations += its
        if ok:
            q_previous, lam_previous = q, lam
            q, lam = q_new, target
            steps += 1
            if its <= 6:
                step_size = min(1.0, 2.0 * step_size)
            continue
        step_size *= 0.5
        if step_size >= _JUMP_STEP:
            continue
        if not jumped:
            # The load path folds (a snap-through) or goes slack: relax under the full
            # load from the last equilibrium, then from the full-load start shape.
            jumped = True
            for q_jump in (q, full_load_start()):
                q_jump = q_jump.copy()
                q_jump[fixed] = prescribed[fixed]
                q_new, ok, its, norm = solve(q_jump, 1.0)
                total_iterations += its
                if ok:
                    q, lam = q_new, 1.0
                    steps += 1
                    break
            if ok:
                break
        if step_size < _MIN_CONTINUATION_STEP:
            raise StaticDidNotConverge(
                f"static Newton did not converge with the loads scaled by {target:.4g} "
                f"(from {lam:.4g}), nor under the full load from there or from the "
                f"full-load start shape: residual {norm:.4g} N"
            )
    if compression(q) > compression_limit:
        raise StaticDidNotConverge(
            f"static Newton converged to an equilibrium under {compression(q):.4g} N of axial "
            f"compression (more than {_COMPRESSION_FACTOR:g} times the {force_scale:.4g} N of "
            "applied load): an unstable straight or arched shape; pass another initial shape"
        )
    r = residual(q, 1.0)
    end_a_force = r[end_a_index].copy() if held_a else np.zeros(3)
    end_b_force = r[end_b_index].copy() if held_b else np.zeros(3)
    free_residual_norm = float(np.max(np.abs(r[free]))) if free.any() else 0.0
    return StaticSolution(
        q=q,
        end_a_force=end_a_force,
        end_b_force=end_b_force,
        iterations=total_iterations,
        continuation_steps=steps,
        residual_norm=free_residual_norm,
    )

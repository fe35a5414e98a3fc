"""Prediction-error (output-error) refinement: :func:`ssest`.

:func:`ssest` minimises the simulation error sum ||y - y_hat||^2 over a stable
block-diagonal parametrisation (companion 2 x 2 blocks whose characteristic polynomial
z^2 - a1 z + a2 is kept stable by a2 = tanh(q2), a1 = (1 + a2) tanh(q1); full B, C, D and
initial state) with ``scipy.optimize.least_squares`` (Levenberg-Marquardt), each block
simulated loop-free by ``scipy.signal.lfilter``, as MATLAB's ``ssest`` with a simulation
focus. The tanh maps are scaled to a pole radius :data:`POLE_RADIUS_LIMIT` < 1 (a stable
margin): see :func:`_to_unconstrained`. :class:`BlockDiagonalModel` holds the
parametrisation and its simulation, :func:`block_jacobian` its analytic Jacobian.

Separable refinement (``ssest(..., separable=True)``, one output): for fixed poles the
output is linear in (B, D, x0) once each block's C is fixed to [1, 0] (the companion
block is then in observable form, so any numerator is reached through B), so those are
eliminated by linear least squares at every step and Levenberg-Marquardt moves the n
pole parameters alone (variable projection, Golub and Pereyra 1973), with Kaufman's
Jacobian ``(I - Q Q^T) d y_hat / d q`` (Q an orthonormal basis of the regressors). The
joint parametrisation has a redundant scaling between B and C in every block and, with
the poles of a finely sampled slow system crowded near z = 1, it can stop at its
evaluation limit well before the optimum; the separable one reaches it in tens of steps.

References
----------
Ljung, L. (1999). System Identification: Theory for the User, 2nd ed. Prentice Hall.
Golub, G. H., Pereyra, V. (1973). The differentiation of pseudo-inverses and nonlinear
least squares problems whose variables separate. SIAM J. Numer. Anal. 10(2), 413-432.
Kaufman, L. (1975). A variable projection method for solving separable nonlinear least
squares problems. BIT 15, 49-57.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg
import scipy.optimize
import scipy.signal

from tow_drake._validation import require_positive
from tow_drake.sysid._checks import as_order, as_pair, rms_scale, unscale
from tow_drake.sysid.model import StateSpaceModel, least_squares_bdx0
from tow_drake.sysid.subspace import n4sid

__all__ = ["POLE_RADIUS_LIMIT", "BlockDiagonalModel", "block_jacobian", "ssest"]

POLE_RADIUS_LIMIT = 0.9999  # ssest keeps every pole inside this radius (stable margin)


def _to_block_form(A, B, C, x0):
    """Similarity transform to block-diagonal companion blocks.

    Returns (sizes, characteristic coefficients per block, B, C, x0) in the new
    coordinates. Complex pairs form 2 x 2 blocks; real poles are paired (the largest
    remaining with the next), one scalar block if n is odd.
    """
    eigenvalues, vectors = np.linalg.eig(A)
    complex_index = [k for k in range(len(eigenvalues)) if eigenvalues[k].imag > 1e-12]
    real_index = [k for k in range(len(eigenvalues)) if abs(eigenvalues[k].imag) <= 1e-12]
    real_index.sort(key=lambda k: -abs(eigenvalues[k]))
    columns, sizes, coefficients = [], [], []
    for k in complex_index:
        v = vectors[:, k]
        columns.extend([v.real, v.imag])
        sizes.append(2)
        pole = eigenvalues[k]
        coefficients.append((2.0 * pole.real, abs(pole) ** 2))
    odd = len(real_index) % 2
    for start in range(0, len(real_index) - odd, 2):
        k1, k2 = real_index[start], real_index[start + 1]
        columns.extend([vectors[:, k1].real, vectors[:, k2].real])
        sizes.append(2)
        p1, p2 = eigenvalues[k1].real, eigenvalues[k2].real
        coefficients.append((p1 + p2, p1 * p2))
    if odd:
        k = real_index[-1]
        columns.append(vectors[:, k].real)
        sizes.append(1)
        coefficients.append((eigenvalues[k].real,))
    T = np.column_stack(columns)  # x = T xi
    modal_A = np.linalg.solve(T, A @ T)
    modal_B = np.linalg.solve(T, B)
    modal_C = C @ T
    modal_x0 = np.linalg.solve(T, x0)
    # per 2x2 block, map to the companion form [[0, 1], [-a2, a1]] by xi = S zeta
    new_B, new_C, new_x0 = [], [], []
    start = 0
    for size in sizes:
        block = slice(start, start + size)
        if size == 2:
            Ab = modal_A[block, block]
            probes = (np.array([1.0, 0.0]), np.array([0.0, 1.0]), np.array([1.0, 1.0]))
            candidates = [np.vstack([probe, probe @ Ab]) for probe in probes]
            observability = min(candidates, key=np.linalg.cond)
            # zeta = O xi gives O Ab O^-1 = companion
            new_B.append(observability @ modal_B[block])
            new_C.append(np.linalg.solve(observability.T, modal_C[:, block].T).T)
            new_x0.append(observability @ modal_x0[block])
        else:
            new_B.append(modal_B[block])
            new_C.append(modal_C[:, block])
            new_x0.append(modal_x0[block])
        start += size
    return sizes, coefficients, np.vstack(new_B), np.hstack(new_C), np.concatenate(new_x0)


def _companion(coefficients) -> np.ndarray:
    if len(coefficients) == 1:
        return np.array([[coefficients[0]]])
    a1, a2 = coefficients
    return np.array([[0.0, 1.0], [-a2, a1]])


def _stable_reflect(coefficients, margin: float = 0.999):
    """Reflect unstable roots of a block polynomial to 1 / conj(root), inside ``margin``."""
    roots = np.roots([1.0, *(-c if k == 0 else c for k, c in enumerate(coefficients))])
    if len(coefficients) == 1:
        roots = np.array([coefficients[0]])
    modulus = np.abs(roots)
    roots = np.where(modulus > 1.0, roots / np.maximum(modulus, 1e-300) ** 2, roots)
    modulus = np.abs(roots)
    roots = np.where(modulus > margin, margin * roots / np.maximum(modulus, 1e-300), roots)
    if len(coefficients) == 1:
        return (float(roots[0].real),)
    return (float(np.sum(roots).real), float(np.prod(roots).real))


def _to_unconstrained(coefficients) -> list[float]:
    """(a1, a2) -> (q1, q2): a2 = r^2 tanh(q2), a1 = (r + a2 / r) tanh(q1); a = r tanh(q).

    r = POLE_RADIUS_LIMIT; the image is the set of polynomials z^2 - a1 z + a2 whose
    roots lie inside radius r (the stability triangle scaled to radius r).
    """
    r = POLE_RADIUS_LIMIT
    limit = 1.0 - 1e-12
    if len(coefficients) == 1:
        return [math.atanh(np.clip(coefficients[0] / r, -limit, limit))]
    a1, a2 = coefficients
    a2 = float(np.clip(a2 / r**2, -limit, limit)) * r**2
    return [math.atanh(np.clip(a1 / (r + a2 / r), -limit, limit)), math.atanh(a2 / r**2)]


def _from_unconstrained(values: np.ndarray, size: int):
    r = POLE_RADIUS_LIMIT
    if size == 1:
        return (r * math.tanh(values[0]),)
    a2 = r**2 * math.tanh(values[1])
    return ((r + a2 / r) * math.tanh(values[0]), a2)


class BlockDiagonalModel:
    """Stable block-diagonal parametrisation of (A, B, C, D, x0) and its fast simulation."""

    def __init__(self, sizes: list[int], m: int, p: int, feedthrough: bool):
        self.sizes, self.m, self.p, self.feedthrough = sizes, m, p, feedthrough
        self.n = sum(sizes)

    def pack(self, coefficients, B, C, D, x0) -> np.ndarray:
        parts = [v for c in coefficients for v in _to_unconstrained(c)]
        vectors = [np.asarray(parts), B.ravel(), C.ravel()]
        if self.feedthrough:
            vectors.append(D.ravel())
        vectors.append(x0)
        return np.concatenate(vectors)

    def unpack(self, theta: np.ndarray):
        offset, coefficients = 0, []
        for size in self.sizes:
            coefficients.append(_from_unconstrained(theta[offset : offset + size], size))
            offset += size
        n, m, p = self.n, self.m, self.p
        B = theta[offset : offset + n * m].reshape(n, m)
        offset += n * m
        C = theta[offset : offset + p * n].reshape(p, n)
        offset += p * n
        if self.feedthrough:
            D = theta[offset : offset + p * m].reshape(p, m)
            offset += p * m
        else:
            D = np.zeros((p, m))
        return coefficients, B, C, D, theta[offset : offset + n]

    def matrices(self, theta):
        coefficients, B, C, D, x0 = self.unpack(theta)
        A = scipy.linalg.block_diag(*[_companion(c) for c in coefficients])
        return A, B, C, D, x0

    def simulate(self, theta: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Output (N, p): per block one lfilter of [u, impulse] by 1 / det(I - z^-1 A_b)."""
        coefficients, B, C, D, x0 = self.unpack(theta)
        N = u.shape[0]
        driven = np.zeros((N, u.shape[1] + 1))
        driven[:, :-1] = u
        driven[0, -1] = 1.0  # impulse for the initial state
        y = u @ D.T
        start = 0
        for size, coeff in zip(self.sizes, coefficients, strict=True):
            block = slice(start, start + size)
            Bb, Cb, x0b = B[block], C[:, block], x0[block]
            if size == 1:
                g = scipy.signal.lfilter([1.0], [1.0, -coeff[0]], driven, axis=0)
                state = np.zeros((N, 1))
                state[1:] = g[:-1, :-1] @ Bb.T
                state += g[:, -1:] * x0b
            else:
                a1, a2 = coeff
                g = scipy.signal.lfilter([1.0], [1.0, -a1, a2], driven, axis=0)
                adjugate = np.array([[a1, -1.0], [a2, 0.0]])  # adj(A_b) of the companion
                state = np.zeros((N, 2))
                state[1:] += g[:-1, :-1] @ Bb.T
                state[2:] -= g[:-2, :-1] @ (adjugate @ Bb).T
                state += g[:, -1:] * x0b[np.newaxis, :]
                state[1:] -= g[:-1, -1:] * (adjugate @ x0b)[np.newaxis, :]
            y += state @ Cb.T
            start += size
        return y


def _delay(signal: np.ndarray, samples: int) -> np.ndarray:
    """Signal delayed by ``samples`` (zeros shifted in), same shape."""
    out = np.zeros_like(signal)
    out[samples:] = signal[: signal.shape[0] - samples]
    return out


def block_jacobian(structure: BlockDiagonalModel, theta: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Analytic Jacobian d y_hat / d theta, shape (N p, len(theta)), rows ordered (k, q).

    Sensitivities of the block filters: with G = drive / d(z^-1) and
    d = 1 - a1 z^-1 + a2 z^-2, dG/da1 = z^-1 G / d and dG/da2 = -z^-2 G / d.
    """
    coefficients, B, C, _, x0 = structure.unpack(theta)
    N, m = u.shape
    p, n = structure.p, structure.n
    driven = np.zeros((N, m + 1))
    driven[:, :-1] = u
    driven[0, -1] = 1.0
    start = 0
    offset = 0  # index of the block's pole parameters in theta
    B_columns = np.zeros((N, p, n, m))
    C_columns = np.zeros((N, p, p, n))
    x0_columns = np.zeros((N, p, n))
    pole_columns = []
    for size, coeff in zip(structure.sizes, coefficients, strict=True):
        block = slice(start, start + size)
        Bb, Cb, x0b = B[block], C[:, block], x0[block]
        if size == 1:
            a = coeff[0]
            denominator = [1.0, -a]
            G = scipy.signal.lfilter([1.0], denominator, driven, axis=0)
            G2 = scipy.signal.lfilter([1.0], denominator, G, axis=0)
            g, h = G[:, :-1], G[:, -1:]
            state = _delay(g, 1) @ Bb.T + h * x0b
            dG = _delay(G2, 1)
            dstate = _delay(dG[:, :-1], 1) @ Bb.T + dG[:, -1:] * x0b
            t = math.tanh(theta[offset])
            pole_columns.append((dstate @ Cb.T) * POLE_RADIUS_LIMIT * (1.0 - t * t))
            for i in range(m):
                B_columns[:, :, start, i] = np.outer(_delay(g[:, i], 1), Cb[:, 0])
            x0_columns[:, :, start] = h * Cb[:, 0][np.newaxis, :]
        else:
            a1, a2 = coeff
            denominator = [1.0, -a1, a2]
            G = scipy.signal.lfilter([1.0], denominator, driven, axis=0)
            G2 = scipy.signal.lfilter([1.0], denominator, G, axis=0)
            adjugate = np.array([[a1, -1.0], [a2, 0.0]])
            g, h = G[:, :-1], G[:, -1]
            g1, g2, h1 = _delay(g, 1), _delay(g, 2), _delay(h, 1)
            state = (
                g1 @ Bb.T - g2 @ (adjugate @ Bb).T + np.outer(h, x0b) - np.outer(h1, adjugate @ x0b)
            )
            sensitivities = []
            for dG, dadj in (
                (_delay(G2, 1), np.array([[1.0, 0.0], [0.0, 0.0]])),
                (-_delay(G2, 2), np.array([[0.0, 0.0], [1.0, 0.0]])),
            ):
                dg, dh = dG[:, :-1], dG[:, -1]
                dstate = (
                    _delay(dg, 1) @ Bb.T
                    - _delay(dg, 2) @ (adjugate @ Bb).T
                    - g2 @ (dadj @ Bb).T
                    + np.outer(dh, x0b)
                    - np.outer(_delay(dh, 1), adjugate @ x0b)
                    - np.outer(h1, dadj @ x0b)
                )
                sensitivities.append(dstate @ Cb.T)
            r = POLE_RADIUS_LIMIT
            t1, t2 = math.tanh(theta[offset]), math.tanh(theta[offset + 1])
            da2_dq2 = r**2 * (1.0 - t2 * t2)
            da1_dq1 = (r + a2 / r) * (1.0 - t1 * t1)
            da1_dq2 = t1 * da2_dq2 / r
            pole_columns.append(sensitivities[0] * da1_dq1)
            pole_columns.append(sensitivities[0] * da1_dq2 + sensitivities[1] * da2_dq2)
            for s in range(2):
                unit = np.eye(2)[s]
                for i in range(m):
                    dstate = np.outer(g1[:, i], unit) - np.outer(g2[:, i], adjugate @ unit)
                    B_columns[:, :, start + s, i] = dstate @ Cb.T
                dstate = np.outer(h, unit) - np.outer(h1, adjugate @ unit)
                x0_columns[:, :, start + s] = dstate @ Cb.T
        for s in range(size):
            for q in range(p):
                C_columns[:, q, q, start + s] = state[:, s]
        start += size
        offset += size
    blocks = [np.stack(pole_columns, axis=2), B_columns.reshape(N, p, n * m)]
    blocks.append(C_columns.reshape(N, p, p * n))
    if structure.feedthrough:
        D_columns = np.zeros((N, p, p, m))
        for q in range(p):
            D_columns[:, q, q, :] = u
        blocks.append(D_columns.reshape(N, p, p * m))
    blocks.append(x0_columns)
    return np.concatenate(blocks, axis=2).reshape(N * p, -1)


def ssest(
    u: np.ndarray,
    y: np.ndarray,
    order: int,
    dt: float,
    *,
    initial_model: StateSpaceModel | None = None,
    weighting: str = "moesp",
    horizon: int | None = None,
    feedthrough: bool = True,
    max_evaluations: int | None = None,
    separable: bool = False,
) -> StateSpaceModel:
    """Output-error (simulation-focus prediction-error) estimate of a stable state-space model.

    Starts from ``initial_model`` or :func:`n4sid` of the same order (unstable poles
    reflected into the unit circle, B, D, x0 re-fitted), then minimises
    sum_k ||y[k] - y_hat[k]||^2 over a stable block-diagonal parametrisation with the
    initial state as a free parameter (as MATLAB's ``ssest`` with ``Focus='simulation'``
    and ``InitialState='estimate'``). The result is stable by construction.

    Parameters
    ----------
    u, y, order, dt, weighting, horizon, feedthrough
        As :func:`n4sid`.
    initial_model : StateSpaceModel, optional
        Starting model of order ``order`` (e.g. from n4sid with other options).
    max_evaluations : int, optional
        Limit on residual evaluations (default 400).
    separable : bool
        Eliminate B, D and x0 by linear least squares at every step and optimise the
        poles alone (variable projection, module docstring); one output only. Default
        False (all parameters jointly).

    Returns
    -------
    StateSpaceModel
        ``method="ssest"`` (``"ssest-separable"`` with ``separable``); ``info`` holds the
        cost, number of evaluations and status.

    Raises
    ------
    ValueError
        As :func:`n4sid`; a mismatched ``initial_model``; ``separable`` with more than one
        output.
    """
    dt = require_positive("dt", dt, "s")
    order = as_order(order)
    u2, y2 = as_pair(u, y)
    m, p = u2.shape[1], y2.shape[1]
    if separable and p != 1:
        raise ValueError(f"separable=True needs one output (p = 1), got {p} outputs")
    if initial_model is None:
        initial_model = n4sid(
            u2, y2, order, dt, weighting=weighting, horizon=horizon, feedthrough=feedthrough
        )
    elif (
        initial_model.order != order
        or initial_model.num_inputs != m
        or (initial_model.num_outputs != p)
    ):
        raise ValueError(
            f"initial_model must have order {order}, {m} inputs and {p} outputs, got "
            f"{initial_model.order}, {initial_model.num_inputs}, {initial_model.num_outputs}"
        )
    u_scale, y_scale = rms_scale(u2), rms_scale(y2)
    us, ys = u2 / u_scale, y2 / y_scale
    A0 = initial_model.A
    C0 = initial_model.C / y_scale[:, np.newaxis]
    B0 = initial_model.B * u_scale[np.newaxis, :]
    sizes, coefficients, _, C_start, _ = _to_block_form(A0, B0, C0, np.zeros(order))
    coefficients = [_stable_reflect(c) for c in coefficients]
    A_stable = scipy.linalg.block_diag(*[_companion(c) for c in coefficients])
    # re-fit B, D and x0 for the (possibly reflected) poles, keeping the n4sid C
    B_s, D_s, x0_s = least_squares_bdx0(A_stable, C_start, us, ys, feedthrough)
    structure = BlockDiagonalModel(sizes, m, p, feedthrough)
    theta0 = structure.pack(coefficients, B_s, C_start, D_s, x0_s)
    data = ys

    def residual(theta: np.ndarray) -> np.ndarray:
        return (structure.simulate(theta, us) - data).ravel()

    start_cost = float(np.sum(residual(theta0) ** 2))
    if separable:
        result, theta = _separable_refinement(structure, theta0, us, ys, max_evaluations or 400)
    else:
        result = scipy.optimize.least_squares(
            residual,
            theta0,
            jac=lambda theta: block_jacobian(structure, theta, us),
            method="lm",
            x_scale="jac",
            max_nfev=max_evaluations or 400,
            xtol=1e-10,
            ftol=1e-12,
        )
        theta = result.x
    A, B, C, D, x0 = structure.matrices(theta)
    B, C, D = unscale(B, C, D, u_scale, y_scale)
    return StateSpaceModel(
        A,
        B,
        C,
        D,
        dt,
        x0=x0,
        singular_values=initial_model.singular_values,
        horizon=initial_model.horizon,
        method="ssest-separable" if separable else "ssest",
        info={
            "initial_cost": start_cost,
            "cost": float(2.0 * result.cost),
            "evaluations": int(result.nfev),
            "status": int(result.status),
            "message": str(result.message),
        },
    )


def _separable_refinement(
    structure: BlockDiagonalModel,
    theta0: np.ndarray,
    u: np.ndarray,
    y: np.ndarray,
    max_evaluations: int,
):
    """Variable projection over the pole parameters of a one-output ``structure``.

    Each block's C is fixed to [1, 0] (a scalar block's to [1]); for given pole parameters
    q the regressors Phi(q) of (B, D, x0) are the corresponding columns of
    :func:`block_jacobian` (the output is linear in them), theta_lin = Phi^+ y, and the
    residual Phi theta_lin - y goes to Levenberg-Marquardt with Kaufman's Jacobian
    (I - Q Q^T) d y_hat / d q.

    Returns
    -------
    result : scipy.optimize.OptimizeResult
        Of the pole parameters.
    theta : ndarray
        The full parameter vector of ``structure`` at the optimum (poles, B, C, D, x0).
    """
    n, m, p = structure.n, structure.m, structure.p
    C = np.zeros((p, n))
    C[0, np.cumsum([0, *structure.sizes[:-1]])] = 1.0
    poles = slice(0, n)
    linear = np.ones(theta0.size, bool)
    linear[poles] = False
    linear[n + n * m : n + n * m + p * n] = False  # C is fixed
    cache: dict = {}

    def solve(q: np.ndarray) -> dict:
        key = q.tobytes()
        if key not in cache:
            theta = theta0.copy()
            theta[poles] = q
            theta[n + n * m : n + n * m + p * n] = C.ravel()
            theta[linear] = 0.0
            regressors = block_jacobian(structure, theta, u)[:, linear]
            left, values, _ = np.linalg.svd(regressors, full_matrices=False)
            basis = left[:, values > values[0] * 1e-10]
            theta[linear] = np.linalg.lstsq(regressors, y.ravel(), rcond=None)[0]
            cache.clear()
            cache[key] = {"theta": theta, "regressors": regressors, "basis": basis}
        return cache[key]

    def residual(q: np.ndarray) -> np.ndarray:
        entry = solve(q)
        return entry["regressors"] @ entry["theta"][linear] - y.ravel()

    def jacobian(q: np.ndarray) -> np.ndarray:
        entry = solve(q)
        sensitivity = block_jacobian(structure, entry["theta"], u)[:, poles]
        return sensitivity - entry["basis"] @ (entry["basis"].T @ sensitivity)

    result = scipy.optimize.least_squares(
        residual,
        theta0[poles],
        jac=jacobian,
        method="lm",
        x_scale="jac",
        max_nfev=max_evaluations,
        xtol=1e-10,
        ftol=1e-12,
    )
    return result, solve(result.x)["theta"]

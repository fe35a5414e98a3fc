"""The discrete-time LTI model, its simulation and the least-squares initial state.

The model is

    x[k+1] = A x[k] + B u[k],    y[k] = C x[k] + D u[k],    k = 0, 1, ..., N - 1,

with sample period ``dt``. Signals are arrays of shape (N,) for one channel or (N, m) and
(N, p) for several; samples are taken at t = k dt. N is the number of samples, m and p the
numbers of inputs and outputs, n the model order (number of states).

Feedthrough: a sampled record of a smooth input (a wave moment, continuous in time) is
related to the sampled output by a model close to the first-order-hold (triangle-hold)
discretisation, which has D != 0. Both estimators (:func:`~tow_drake.sysid.n4sid`,
:func:`~tow_drake.sysid.ssest`) therefore estimate D by default (``feedthrough=True``);
``feedthrough=False`` gives a strictly proper model (D = 0), the zero-order-hold structure
and MATLAB's default.

Simulation is loop-free: A is diagonalised and each mode filtered by
``scipy.signal.lfilter`` (a Python state recursion only for a near-defective A). For fixed
A and C the output is linear in (B, D, x0), so those follow by linear least squares on the
simulated output (:func:`least_squares_bdx0`, the output-error optimum; the initial state
alone: :func:`estimate_initial_state`, as MATLAB's ``compare``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import scipy.signal

from tow_drake._validation import require_positive
from tow_drake.sysid._checks import as_signal
from tow_drake.sysid._state_space import StateSpaceMatrices

__all__ = [
    "StateSpaceModel",
    "discretize",
    "estimate_initial_state",
    "least_squares_bdx0",
    "simulate",
]

MODAL_CONDITION_LIMIT = 1e8  # eigenvector condition above which simulation loops
RESONANT_DAMPING = 1.0 / math.sqrt(2.0)  # a pole pair's magnitude response peaks only below
DOMINANCE_MEASURES = ("output_std", "removal_loss")


def check_dominance_measure(measure: str, u) -> None:
    """Raise ValueError unless ``measure`` is one of :data:`DOMINANCE_MEASURES` and has the
    input record it needs (``"removal_loss"`` needs ``u``)."""
    if measure not in DOMINANCE_MEASURES:
        raise ValueError(f"measure must be one of {DOMINANCE_MEASURES}, got {measure!r}")
    if measure == "removal_loss" and u is None:
        raise ValueError("measure 'removal_loss' needs an input record u")


def _simulate_loop(A, B, C, D, u, x0) -> np.ndarray:
    """Reference state recursion, shape (N, p); used when A is near-defective."""
    x = np.array(x0, dtype=float)
    y = np.empty((u.shape[0], C.shape[0]))
    for k in range(u.shape[0]):
        y[k] = C @ x + D @ u[k]
        x = A @ x + B @ u[k]
    return y


def simulate(
    A: np.ndarray,
    B: np.ndarray,
    C: np.ndarray,
    D: np.ndarray,
    u: np.ndarray,
    x0: np.ndarray | None = None,
) -> np.ndarray:
    """Simulate ``x[k+1] = A x[k] + B u[k]``, ``y[k] = C x[k] + D u[k]`` from ``x[0] = x0``.

    Loop-free: A is diagonalised and each mode filtered by ``scipy.signal.lfilter``; a
    Python loop is used only when the eigenvectors are ill-conditioned (a near-defective A).

    Parameters
    ----------
    A, B, C, D : ndarray, shapes (n, n), (n, m), (p, n), (p, m)
    u : ndarray, shape (N, m)
    x0 : ndarray, shape (n,), optional
        Initial state; zero if omitted.

    Returns
    -------
    y : ndarray, shape (N, p)
    """
    n = A.shape[0]
    x0 = np.zeros(n) if x0 is None else np.asarray(x0, dtype=float)
    eigenvalues, vectors = np.linalg.eig(A)
    if np.any(np.abs(eigenvalues) > 1.0 + 1e-9) and u.shape[0] > 1:
        growth = np.max(np.abs(eigenvalues)) ** (u.shape[0] - 1)
        if not np.isfinite(growth) or growth > 1e150:
            return _simulate_loop(A, B, C, D, u, x0)
    if np.linalg.cond(vectors) > MODAL_CONDITION_LIMIT:
        return _simulate_loop(A, B, C, D, u, x0)
    inverse = np.linalg.inv(vectors)
    modal_input = u @ (inverse @ B).T  # (N, n) complex
    modal_x0 = inverse @ x0
    modal_states = np.empty((u.shape[0], n), dtype=complex)
    for mode, pole in enumerate(eigenvalues):
        modal_states[:, mode], _ = scipy.signal.lfilter(
            [0.0, 1.0], [1.0, -pole], modal_input[:, mode], zi=[modal_x0[mode]]
        )
    return (modal_states @ (C @ vectors).T).real + u @ D.T


def _output_regressors(A: np.ndarray, C: np.ndarray, u: np.ndarray, feedthrough: bool):
    """Regressors of y on (vec B, vec D, x0) for fixed A and C.

    Returns ``phi`` of shape (N, p, n m + p m + n) with columns ordered as B row-major
    (state r, input i), D row-major (output q, input i) if ``feedthrough``, then x0.
    """
    n, p, m, N = A.shape[0], C.shape[0], u.shape[1], u.shape[0]
    eigenvalues, vectors = np.linalg.eig(A)
    inverse = np.linalg.inv(vectors)
    modal_c = C @ vectors  # (p, n)
    filtered = np.empty((N, n, m), dtype=complex)  # z_j[k] driven by u_i
    for mode, pole in enumerate(eigenvalues):
        filtered[:, mode, :] = scipy.signal.lfilter([0.0, 1.0], [1.0, -pole], u, axis=0)
    # dy_q / dB_ri = Re sum_j modal_c[q, j] inverse[j, r] filtered[:, j, i]
    gain = modal_c[:, :, np.newaxis] * inverse[np.newaxis, :, :]  # (p, n_modes, n)
    phi_b = np.einsum("qjr,kji->kqri", gain, filtered).real.reshape(N, p, n * m)
    powers = eigenvalues[np.newaxis, :] ** np.arange(N)[:, np.newaxis]  # (N, n)
    phi_x0 = np.einsum("qjr,kj->kqr", gain, powers).real
    blocks = [phi_b]
    if feedthrough:
        phi_d = np.zeros((N, p, p * m))
        for q in range(p):
            phi_d[:, q, q * m : (q + 1) * m] = u
        blocks.append(phi_d)
    blocks.append(phi_x0)
    return np.concatenate(blocks, axis=2)


def least_squares_bdx0(A, C, u, y, feedthrough: bool):
    """Output-error least-squares B, D, x0 for fixed A, C (scaled data)."""
    n, p, m = A.shape[0], C.shape[0], u.shape[1]
    phi = _output_regressors(A, C, u, feedthrough)
    theta, *_ = np.linalg.lstsq(phi.reshape(-1, phi.shape[2]), y.reshape(-1), rcond=None)
    B = theta[: n * m].reshape(n, m)
    offset = n * m
    if feedthrough:
        D = theta[offset : offset + p * m].reshape(p, m)
        offset += p * m
    else:
        D = np.zeros((p, m))
    return B, D, theta[offset:]


def estimate_initial_state(A, B, C, D, u, y) -> np.ndarray:
    """Least-squares initial state for a given model, as MATLAB's ``compare``."""
    n = A.shape[0]
    if n == 0:
        return np.zeros(0)
    forced = simulate(A, B, C, D, u)
    free = np.stack(
        [simulate(A, np.zeros_like(B), C, np.zeros_like(D), u, np.eye(n)[r]) for r in range(n)],
        axis=2,
    )  # (N, p, n)
    x0, *_ = np.linalg.lstsq(free.reshape(-1, n), (y - forced).reshape(-1), rcond=None)
    return x0


@dataclass(frozen=True, eq=False)
class StateSpaceModel(StateSpaceMatrices):
    """A discrete-time LTI model ``x[k+1] = A x[k] + B u[k]``, ``y[k] = C x[k] + D u[k]``.

    Attributes
    ----------
    A, B, C, D : ndarray, shapes (n, n), (n, m), (p, n), (p, m)
        State-space matrices in the units of the data (u and y as given).
    dt : float
        Sample period (s).
    x0 : ndarray, shape (n,)
        Initial state estimated on the estimation record (zero if not estimated).
    singular_values : ndarray, shape (i p,)
        Subspace singular values used for the order choice (empty if none).
    horizon : int
        Block-Hankel horizon used by the subspace step (0 if none).
    method : str
        How the model was obtained, e.g. ``"n4sid-moesp"`` or ``"ssest"``.
    info : dict
        Optimiser details for :func:`ssest` (cost, iterations, ...).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    dt: float
    x0: np.ndarray = field(default_factory=lambda: np.zeros(0))
    singular_values: np.ndarray = field(default_factory=lambda: np.zeros(0))
    horizon: int = 0
    method: str = ""
    info: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        A = np.atleast_2d(np.asarray(self.A, dtype=float))
        n = A.shape[0]
        B = np.asarray(self.B, dtype=float).reshape(n, -1)
        C = np.asarray(self.C, dtype=float).reshape(-1, n)
        D = np.asarray(self.D, dtype=float).reshape(C.shape[0], B.shape[1])
        if A.shape != (n, n):
            raise ValueError(f"A must be square, got shape {A.shape}")
        x0 = np.asarray(self.x0, dtype=float).reshape(-1)
        if x0.size == 0:
            x0 = np.zeros(n)
        if x0.shape != (n,):
            raise ValueError(f"x0 must have shape ({n},), got {x0.shape}")
        object.__setattr__(self, "A", A)
        object.__setattr__(self, "B", B)
        object.__setattr__(self, "C", C)
        object.__setattr__(self, "D", D)
        object.__setattr__(self, "x0", x0)
        object.__setattr__(self, "dt", require_positive("dt", self.dt, "s"))
        object.__setattr__(self, "singular_values", np.asarray(self.singular_values, float))

    # --- sizes -------------------------------------------------------------------------
    @property
    def order(self) -> int:
        """Number of states n."""
        return self.A.shape[0]

    def freeze(self) -> StateSpaceModel:
        """Make A, B, C, D and x0 read-only, in place, and return the model.

        For a model that a cache hands to every caller: none of them can change it for
        the others.
        """
        for array in (self.A, self.B, self.C, self.D, self.x0):
            array.setflags(write=False)
        return self

    # --- analysis ----------------------------------------------------------------------
    def poles(self) -> np.ndarray:
        """Eigenvalues of A (discrete poles, z-plane), shape (n,), by decreasing modulus."""
        poles = np.linalg.eigvals(self.A)
        return poles[np.argsort(-np.abs(poles), kind="stable")]

    def zeros(self, output: int | None = None, input: int | None = None) -> np.ndarray:
        """Invariant zeros (z-plane): of channel (output, input), or of a square system.

        Finite generalised eigenvalues of the Rosenbrock pencil [[A, B], [C, D]] -
        z [[I, 0], [0, 0]].
        """
        B, C, D = self.B, self.C, self.D
        if output is not None or input is not None:
            B = B[:, [0 if input is None else input]]
            C = C[[0 if output is None else output], :]
            D = D[[0 if output is None else output]][:, [0 if input is None else input]]
        elif self.num_inputs != self.num_outputs:
            raise ValueError(
                f"zeros() of a non-square system ({self.num_outputs} outputs, "
                f"{self.num_inputs} inputs) needs output= and input= channel indices"
            )
        n = self.order
        pencil = np.block([[self.A, B], [C, D]])
        mass = np.zeros_like(pencil)
        mass[:n, :n] = np.eye(n)
        values = scipy.linalg.eigvals(pencil, mass)
        finite = values[np.isfinite(values) & (np.abs(values) < 1e10)]
        return finite[np.argsort(-np.abs(finite), kind="stable")]

    def is_stable(self) -> bool:
        """True if every pole lies strictly inside the unit circle."""
        return bool(np.all(np.abs(self.poles()) < 1.0))

    def damping(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Natural frequency, damping ratio and continuous pole of each discrete pole.

        The continuous equivalent of a pole z is s = ln(z) / dt; natural frequency |s|
        (rad/s) and damping ratio -Re(s) / |s| (as python-control's ``damp``).

        Returns
        -------
        natural_frequency : ndarray, shape (n,)  (rad/s)
        damping_ratio : ndarray, shape (n,)
        s_poles : ndarray, shape (n,) complex  (1/s)
        """
        s_poles = np.log(self.poles().astype(complex)) / self.dt
        natural_frequency = np.abs(s_poles)
        with np.errstate(invalid="ignore", divide="ignore"):
            damping_ratio = np.where(natural_frequency > 0, -s_poles.real / natural_frequency, -1.0)
        return natural_frequency, damping_ratio, s_poles

    def residues(self) -> np.ndarray:
        """Size of each pole's residue, sqrt(sum over channels |C v|^2 |w B|^2).

        v and w are the right and left eigenvectors: H(z) = sum_j C v_j w_j B / (z - z_j)
        + D. A pole that the data do not excite (a spurious, lightly damped one fitted to
        noise) has a small residue. Same order as :meth:`poles`.
        """
        poles = self.poles()
        eigenvalues, vectors = np.linalg.eig(self.A)
        order = [int(np.argmin(np.abs(eigenvalues - z))) for z in poles]
        vectors = vectors[:, order]
        left = np.linalg.inv(vectors)
        return np.sqrt(
            np.sum(np.abs(self.C @ vectors) ** 2, axis=0)
            * np.sum(np.abs(left @ self.B) ** 2, axis=1)
        )

    def modal_output_std(self, u: np.ndarray) -> np.ndarray:
        """Standard deviation of each pole's contribution to the outputs under input ``u``.

        The forced response is split into the modal terms Re(C v_j z_j[k]) (z_j the modal
        state driven by w_j B u); the value is the RMS over time and outputs. Same order as
        :meth:`poles`. Measures which modes the data actually excite.
        """
        u2 = as_signal("u", u)
        poles = self.poles()
        eigenvalues, vectors = np.linalg.eig(self.A)
        order = [int(np.argmin(np.abs(eigenvalues - z))) for z in poles]
        eigenvalues, vectors = eigenvalues[order], vectors[:, order]
        modal_input = u2 @ (np.linalg.inv(vectors) @ self.B).T
        modal_c = self.C @ vectors
        values = np.empty(poles.size)
        for mode, pole in enumerate(eigenvalues):
            if abs(pole) >= 1.0:
                values[mode] = np.inf
                continue
            state = scipy.signal.lfilter([0.0, 1.0], [1.0, -pole], modal_input[:, mode])
            contribution = np.outer(state, modal_c[:, mode]).real
            values[mode] = float(np.sqrt(np.mean(contribution**2)))
        return values

    def modal_removal_loss(self, u: np.ndarray, candidates: np.ndarray | None = None) -> np.ndarray:
        """Share of the model's response to ``u`` that its other poles cannot stand in for.

        For each pole z_j (with its conjugate if complex) the forced response y_hat to ``u``
        (from rest) is fitted again without it: the remaining modes keep their output
        directions C v_k, their input couplings, D and an initial state are re-fitted by
        linear least squares (:func:`least_squares_bdx0` on the real modal form), and the
        value is ||y_hat - y_refit||^2 / ||y_hat||^2 (each output scaled by its RMS). A
        pole the response needs has a large loss; a near-cancelled pair, or one of several
        poles that share one stretch of the response (an identified pair standing in for a
        cluster of real poles), has a small one, whatever the size of its own modal term
        (:meth:`modal_output_std` counts cancelling terms at full size). Same order as
        :meth:`poles`.

        Parameters
        ----------
        u : ndarray, shape (N,) or (N, m)
            Input record (units of the model's input).
        candidates : ndarray of bool, shape (n,), optional
            The poles (order of :meth:`poles`) to evaluate; the others are NaN. Default all.

        Returns
        -------
        ndarray, shape (n,)
            The loss of each pole, in [0, 1] (-).
        """
        u2 = as_signal("u", u)
        if u2.shape[1] != self.num_inputs:
            raise ValueError(f"u must have {self.num_inputs} channels, got {u2.shape[1]}")
        poles = self.poles()
        wanted = np.ones(poles.size, bool) if candidates is None else np.asarray(candidates)
        if wanted.shape != poles.shape:
            raise ValueError(f"candidates must have shape {poles.shape}, got {wanted.shape}")
        eigenvalues, vectors = np.linalg.eig(self.A)
        response = simulate(self.A, self.B, self.C, self.D, u2)
        scale = np.sqrt(np.mean(response**2, axis=0))
        scale = np.where(scale > 0.0, scale, 1.0)
        target = response / scale
        u_scale = np.sqrt(np.mean(u2**2, axis=0))
        us = u2 / np.where(u_scale > 0.0, u_scale, 1.0)
        feedthrough = bool(np.any(self.D != 0.0))
        losses = np.full(poles.size, np.nan)
        for index in np.flatnonzero(wanted):
            if not np.isnan(losses[index]):
                continue  # the other member of a pair already evaluated
            pole = poles[index]
            removed = np.zeros(eigenvalues.size, bool)
            removed[int(np.argmin(np.abs(eigenvalues - pole)))] = True
            if abs(pole.imag) > 0.0:
                removed[int(np.argmin(np.abs(eigenvalues - np.conj(pole))))] = True
            blocks, columns = [], []
            for value, vector in zip(eigenvalues[~removed], vectors[:, ~removed].T, strict=True):
                if value.imag < 0.0:
                    continue  # its conjugate carries the pair
                if value.imag > 0.0:  # A [Re v, Im v] = [Re v, Im v] [[a, b], [-b, a]]
                    blocks.append(np.array([[value.real, value.imag], [-value.imag, value.real]]))
                    columns += [vector.real, vector.imag]
                else:
                    blocks.append(np.array([[value.real]]))
                    columns.append(vector.real)
            if blocks:
                A = scipy.linalg.block_diag(*blocks)
                C = (self.C @ np.array(columns).T) / scale[:, np.newaxis]
                B, D, x0 = least_squares_bdx0(A, C, us, target, feedthrough)
                fitted = simulate(A, B, C, D, us, x0)
            else:  # nothing left but the feedthrough
                fitted = us @ np.linalg.lstsq(us, target, rcond=None)[0] if feedthrough else 0.0
            loss = float(np.sum((target - fitted) ** 2) / np.sum(target**2))
            losses[index] = loss
            if abs(pole.imag) > 0.0:
                losses[int(np.argmin(np.abs(poles - np.conj(pole))))] = loss
        return losses

    def dominant_mode(
        self,
        u: np.ndarray | None = None,
        *,
        measure: str = "output_std",
        resonant: bool = False,
    ) -> tuple[float, float]:
        """Natural period (s) and damping ratio of the dominant oscillatory pole pair.

        Dominant: the complex pair with the largest :meth:`residues`, or, if an input
        record ``u`` is given, the largest weight under that input among the pairs whose
        natural frequency lies in the input's band (where its Welch power spectrum exceeds
        1 % of its peak; all pairs if none does) — the pole pair that carries the
        response, not a lightly damped or near-cancelled one outside the excited band.
        Natural period 2 pi / |s| with s = ln(z) / dt.

        Parameters
        ----------
        u : ndarray, shape (N,) or (N, m), optional
            Input record.
        measure : {"output_std", "removal_loss"}
            The weight under ``u``: :meth:`modal_output_std` (each mode's own term), or
            :meth:`modal_removal_loss` (what the other poles cannot stand in for; robust to
            mutually cancelling modal terms). ``"removal_loss"`` needs ``u``.
        resonant : bool
            Only resonant pairs: damping ratio below 1 / sqrt(2) (0.707), where a
            second-order pair's magnitude response has a peak; a pair above it responds
            as two real poles do (an identified model puts such pairs where the plant
            has a cluster of overdamped modes).

        Raises
        ------
        ValueError
            If the model has no oscillatory (with ``resonant``: resonant) pole pair, for
            an unknown ``measure``, or for ``"removal_loss"`` without ``u``.
        """
        check_dominance_measure(measure, u)
        natural_frequency, damping_ratio, _ = self.damping()
        oscillatory = np.abs(self.poles().imag) > 1e-9
        if resonant:
            oscillatory &= damping_ratio < RESONANT_DAMPING
        if not oscillatory.any():
            kind = f"resonant (damping ratio < {RESONANT_DAMPING:.3f})" if resonant else ""
            raise ValueError(f"the model has no {kind or 'oscillatory (complex)'} pole pair")
        if u is None:
            weight = self.residues()
        else:
            u2 = as_signal("u", u)
            frequency, power = scipy.signal.welch(
                u2, fs=1.0 / self.dt, axis=0, nperseg=min(512, u2.shape[0])
            )
            excited = 2.0 * math.pi * frequency[power.sum(axis=1) >= 1e-2 * power.sum(axis=1).max()]
            in_band = (natural_frequency >= excited.min()) & (natural_frequency <= excited.max())
            if (oscillatory & in_band).any():
                oscillatory &= in_band
            if measure == "removal_loss":
                weight = self.modal_removal_loss(u2, candidates=oscillatory)
            else:
                weight = self.modal_output_std(u2)
        index = int(np.argmax(np.where(oscillatory, weight, -1.0)))
        return 2.0 * math.pi / natural_frequency[index], float(damping_ratio[index])

    def transfer_function(self, output: int = 0, input: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """Transfer-function coefficients of one channel, in descending powers of z.

        H(z) = (b0 z^n + b1 z^(n-1) + ... + bn) / (z^n + a1 z^(n-1) + ... + an).

        Returns
        -------
        numerator, denominator : ndarray, shape (n + 1,)
        """
        numerator, denominator = scipy.signal.ss2tf(self.A, self.B, self.C, self.D, input=input)
        return np.asarray(numerator[output]), np.asarray(denominator)

    def frequency_response(self, omega: np.ndarray) -> np.ndarray:
        """Complex frequency response H(exp(j omega dt)), shape (len(omega), p, m).

        Parameters
        ----------
        omega : ndarray, shape (K,)
            Angular frequencies (rad/s), up to the Nyquist frequency pi / dt.
        """
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        z = np.exp(1j * omega * self.dt)
        eye = np.eye(self.order)
        return np.stack([self.C @ np.linalg.solve(zk * eye - self.A, self.B) + self.D for zk in z])

    def step_response(self, num_steps: int) -> tuple[np.ndarray, np.ndarray]:
        """Response to unit steps on each input from rest.

        Returns
        -------
        t : ndarray, shape (num_steps,)  (s)
        y : ndarray, shape (num_steps, p, m)  response of output q to a step on input i
        """
        ones = np.ones((num_steps, 1))
        responses = [
            simulate(self.A, self.B[:, [i]], self.C, self.D[:, [i]], ones)
            for i in range(self.num_inputs)
        ]
        return np.arange(num_steps) * self.dt, np.stack(responses, axis=2)

    def simulate(self, u: np.ndarray, x0: np.ndarray | None = None) -> np.ndarray:
        """Output for input ``u`` (shape (N,) or (N, m)) from ``x0`` (default zero).

        Returns shape (N, p), or (N,) when the model has one output and ``u`` is 1-D.
        """
        u2 = as_signal("u", u)
        if u2.shape[1] != self.num_inputs:
            raise ValueError(f"u must have {self.num_inputs} channels, got {u2.shape[1]}")
        y = simulate(self.A, self.B, self.C, self.D, u2, x0)
        return y[:, 0] if (np.ndim(u) == 1 and self.num_outputs == 1) else y

    # --- conversions -------------------------------------------------------------------
    def to_control(self):
        """The model as a python-control ``StateSpace`` with sample time ``dt``."""
        return self._control_ss(self.dt)

    def to_drake(self):
        """The model as a discrete Drake ``LinearSystem`` with ``time_period = dt``.

        Input port ``u0`` (m), output port ``y0`` (p); the discrete update at t = k dt
        samples the input. Set the initial state in the context's discrete state.
        """
        return self._drake_linear_system(time_period=self.dt)

    def to_continuous(
        self, hold: str = "zoh"
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The continuous model (A_c, B_c, C_c, D_c) whose ``hold`` discretisation is this one.

        The inverse of :func:`discretize` (``discretize(model.to_continuous(hold), dt,
        hold)`` gives the model back), by the principal matrix logarithm:

        - ``"zoh"`` (input held between samples): the block exponential
          expm([[A_c, B_c], [0, 0]] dt) = [[A, B], [0, I]], so [A_c, B_c] is the top
          block row of logm([[A, B], [0, I]]) / dt; C_c = C, D_c = D.
        - ``"foh"`` (input linear between samples, triangle hold; the right structure for
          a sampled smooth input): A_c = logm(A) / dt; with Psi_1 B_c and Psi_2 B_c the
          upper blocks of expm([[A_c dt, B_c dt, 0], [0, 0, I], [0, 0, 0]]) (linear in
          B_c), B = (Psi_1 - Psi_2 + A Psi_2) B_c and D = D_c + C Psi_2 B_c, so
          B_c = (Psi_1 - Psi_2 + A Psi_2)^-1 B and D_c = D - C Psi_2 B_c; C_c = C.

        Parameters
        ----------
        hold : {"zoh", "foh"}
            The hold the discrete model stands for.

        Returns
        -------
        A_c, B_c, C_c, D_c : ndarray, shapes (n, n), (n, m), (p, n), (p, m)
            x' = A_c x + B_c u, y = C_c x + D_c u, time in s.

        Raises
        ------
        ValueError
            For another ``hold``, or a pole z on the negative real axis or at zero: its
            logarithm ln(z) has no real value, so no real continuous model samples to it
            (such a pole comes from fitting noise or a too-slow sampling; identify a lower
            order or sample faster).
        """
        holds = ("zoh", "foh")
        if hold not in holds:
            raise ValueError(f"hold must be one of {holds}, got {hold!r}")
        for pole in np.linalg.eigvals(self.A):
            on_axis = abs(pole.imag) <= 1e-12 * max(abs(pole), 1.0)
            if abs(pole) <= 1e-12 or (on_axis and pole.real < 0.0):
                raise ValueError(
                    f"pole z = {complex(pole):.6g} of the discrete model lies on the negative "
                    "real axis or at zero: ln(z) has no real value, so there is no real "
                    "continuous equivalent; accepted: poles off (-inf, 0]"
                )
        n, m = self.B.shape
        if hold == "zoh":
            block = np.zeros((n + m, n + m))
            block[:n, :n] = self.A
            block[:n, n:] = self.B
            block[n:, n:] = np.eye(m)
            # the principal logarithm of a real matrix with no eigenvalue on (-inf, 0] is real
            generator = np.real(scipy.linalg.logm(block)) / self.dt
            return generator[:n, :n], generator[:n, n:], self.C.copy(), self.D.copy()
        a_c = np.real(scipy.linalg.logm(self.A)) / self.dt
        exponent = np.zeros((3 * n, 3 * n))
        exponent[:n, :n] = a_c * self.dt
        exponent[:n, n : 2 * n] = np.eye(n) * self.dt
        exponent[n : 2 * n, 2 * n :] = np.eye(n)
        blocks = scipy.linalg.expm(exponent)
        psi_1, psi_2 = blocks[:n, n : 2 * n], blocks[:n, 2 * n :]
        b_c = np.linalg.solve(psi_1 - psi_2 + self.A @ psi_2, self.B)
        return a_c, b_c, self.C.copy(), self.D - self.C @ psi_2 @ b_c


def discretize(system, dt: float, hold: str = "foh", *, method: str | None = None):
    """A continuous model (A, B, C, D) sampled every ``dt`` as a :class:`StateSpaceModel`.

    ``scipy.signal.cont2discrete`` with ``hold`` "zoh" (input constant between samples,
    D unchanged) or "foh" (input linear between samples, triangle hold: the right discrete
    model of a sampled smooth input, D != 0).

    Parameters
    ----------
    system : tuple of ndarray
        (A, B, C, D) of x' = A x + B u, y = C x + D u.
    dt : float
        Sample period (s), > 0.
    hold : str
        Any ``cont2discrete`` method; default "foh".
    method : str, optional
        The model's ``method`` label; default ``f"continuous-{hold}"``.
    """
    dt = require_positive("dt", dt, "s")
    Ad, Bd, Cd, Dd, _ = scipy.signal.cont2discrete(tuple(system), dt, hold)
    label = f"continuous-{hold}" if method is None else method
    return StateSpaceModel(Ad, Bd, Cd, Dd, dt, method=label)

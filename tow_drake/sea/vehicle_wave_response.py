"""The towing vehicle's wave response identified from simulated runs: its fast stand-in.

:func:`identify_vehicle_wave_response` runs the vehicle under its autopilot (holding
depth, heading north and speed) in a sea (:func:`sample_vehicle_wave_record`), samples
the encountered elevation at its origin (input) and its heave, roll and pitch minus their
calm-water trim (outputs) every 0.25 s, removes the outputs' wave-induced mean and fits,
order by order, a model that is admissible as a physical stand-in by construction
(:func:`fit_band_limited_model`): continuous, strictly proper with relative degree two
(no feedthrough into the outputs or their rates), every pole inside the encountered band
(the sea's components met at the vehicle's speed) with a damping ratio of at least
:data:`DAMPING_FLOOR`, sampled by the first-order hold; the order is chosen by the
validation fit. Its Drake form for a Diagram is
:func:`tow_drake.sea.ship_motion.wave_motion_system` (outputs and their rates; its default
first-order hold gives the continuous model back), driven by :class:`EncounteredElevation`
at the stand-in's track point. A free fit (:func:`tow_drake.sysid.ssest`) fits the record
a little better but puts poles where the data say nothing: an undamped pair at the top
component, pairs near the Nyquist frequency, a feedthrough of several metres per metre
that the rate outputs leave out; run as a stand-in such a model threw the tow point by
metres at 30 m/s within 6 s.

In ``tests/test_hull_wave_loads.py``: in the Hs 2.5 m, Tp 10 s sea of
``scenarios/seaway_ship.yaml`` (the towing vehicle at 2 m/s, 3 m, the waves 45 deg on its
port bow; encountered band 0.45 - 3.0 rad/s) the chosen model has order 7, validation fits
(heave, roll, pitch) 77 %, 69 %, 80 %, poles at 2.5 - 3.0 rad/s with damping 0.997 - 1;
as the stand-in of the towed system (10 elements, 120 s) its tow-point heave has 1.09
times the standard deviation of the simulated vehicle's and a fit of 51 % to it (the
vehicle wanders off the calm-water track and feels the cable's pull, which the record
has not). In a Hs 2 m, Tp 8 s sea (band 0.57 - 4.0 rad/s) it predicts another seed's
heave, roll and pitch with fits of 71 %, 65 %, 75 %, and finds the vehicle's roll mode,
3.42 rad/s (sqrt(W BG / I_eff)), at zeta 0.03.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
import scipy.optimize
import scipy.signal
from numpy.typing import ArrayLike
from pydrake.systems.framework import DiagramBuilder

from tow_drake._validation import (
    require_in_range,
    require_instance,
    require_non_negative,
    require_positive,
    require_vector,
)
from tow_drake.params import VehicleParams, WaterParams
from tow_drake.sea.ship_in_waves import NOISE_FRACTION, SAMPLE_PERIOD
from tow_drake.sea.waves import IrregularSeaParams, WaveField
from tow_drake.signals import VehicleState
from tow_drake.sysid import Record, StateSpaceModel, compare, discretize, make_record

if TYPE_CHECKING:
    from tow_drake.control import AutopilotGains

from tow_drake.sea.hull_wave_loads import add_hull_wave_loads

__all__ = [
    "DAMPING_FLOOR",
    "IDENTIFICATION_SAMPLE_PERIOD",
    "WAVE_RESPONSE_OUTPUTS",
    "fit_band_limited_model",
    "identify_vehicle_wave_response",
    "sample_vehicle_wave_record",
]

WAVE_RESPONSE_OUTPUTS = ("heave", "roll", "pitch")
"""Outputs of :func:`identify_vehicle_wave_response`'s model: deviations from the
calm-water trim about their mean in the sea (m, rad, rad)."""
DAMPING_FLOOR = 0.01
"""Least damping ratio (-) of a pole of :func:`identify_vehicle_wave_response`'s model.

Why 0.01: it lies below every damping the towing vehicle shows at the amplitudes a sea
drives, and well above what a fit to noise or to a single wave component gives. Linearised
about its trim at 2 m/s, 3 m under its autopilot, every mode but one has zeta >= 0.6
(pairs at 0.08 rad/s, zeta 0.69, the depth loop; 0.38, 0.62; 0.47, 0.98; 0.60, 0.65; real
poles at 0.12, 0.86, 1.54, 9.1 and 9.4 rad/s). The exception is roll, 3.43 rad/s
(sqrt(W BG / I_eff) = 3.42 rad/s): the axisymmetric hull has no roll damping, its fins
little, zeta 0.005 linearised and 0.008, 0.015, 0.026 in free decays from 0.6, 2 and 4
deg. A pair below the floor would resonate by more than 50 over a half-power width under
2 % of its frequency, narrower than the spacing of the sea's components at the top of
the band (0.1 - 0.45 rad/s), where no record pins it down: the free fit's pair of zeta
1e-4 sat on the top component. Where the band reaches the roll mode (a Tp 8 s sea) the
fit finds it at 3.42 rad/s, zeta 0.02 - 0.03; in the Tp 10 s sea of
``scenarios/seaway_ship.yaml`` the band stops at 3.0 rad/s and no pole comes near the
floor."""
IDENTIFICATION_SAMPLE_PERIOD = 0.25
"""Sampling of the identification record (s). The top of the encountered band (3.0 rad/s at
2 m/s in the Tp 10 s bow sea of ``scenarios/seaway_ship.yaml``, 4.0 rad/s in a Tp 8 s one)
lies below half the Nyquist frequency (6.3 rad/s; 3.1 rad/s at 0.5 s, which the Tp 8 s sea
exceeds), and the triangle hold interpolates the top component within (omega dt)^2 / 8 =
7 % (28 % at 0.5 s)."""


def sample_vehicle_wave_record(
    sea: IrregularSeaParams,
    vehicle: VehicleParams | None = None,
    water: WaterParams | None = None,
    *,
    speed: float = 2.0,
    depth: float = 3.0,
    tow_force: ArrayLike | None = None,
    gains: AutopilotGains | None = None,
    duration: float = 600.0,
    warmup: float = 60.0,
    sample_period: float = SAMPLE_PERIOD,
    noise_fraction: float = NOISE_FRACTION,
    rng: np.random.Generator | None = None,
    integrator: str = "runge_kutta5",
    accuracy: float = 1e-4,
    name: str = "vehicle in waves",
) -> Record:
    """Simulate a vehicle running straight in a sea and sample its wave response.

    The vehicle (with :class:`HullWaveLoads`) heads north at ``speed`` and ``depth`` under
    a :class:`~tow_drake.control.PdAutopilot` (its reference constant: the depth, heading
    0 and the trim's body surge u, so that in calm water the run is steady), optionally pulled
    by a constant ``tow_force`` at its tow point (a steady cable's pull), from its
    calm-water trim (:func:`~tow_drake.vehicles.trim_straight_run`, the autopilot's
    integrators preloaded). After ``warmup`` (the wave-induced mean pitch builds up over
    about 50 s) the encountered elevation at the vehicle's origin (the ``elevation`` of
    :class:`HullWaveLoads`; the input) and heave z - depth, roll phi and pitch theta -
    theta_trim (the outputs) are sampled; the outputs get white measurement noise of
    ``noise_fraction`` of their standard deviations.

    Parameters
    ----------
    sea : IrregularSeaParams
        The sea (direction from north toward east: pi is a head sea); its seed sets the
        phases.
    vehicle : VehicleParams, optional
        Default :meth:`VehicleParams.towing_vehicle`; it needs a propeller.
    water : WaterParams, optional
        Default still sea water.
    speed : float
        Speed over ground (m/s), in (0, inf). Default 2.
    depth : float
        Depth of the body origin (m), in (0, inf). Default 3.
    tow_force : array_like, shape (3,), optional
        Constant force at the tow point, world NED (N). Default none.
    gains : AutopilotGains, optional
        The autopilot's gains (default :class:`~tow_drake.control.AutopilotGains`).
    duration : float
        Recorded time (s), in (0, inf). Default 600.
    warmup : float
        Simulated time before the record starts (s), in [0, inf). Default 60.
    sample_period : float
        Sampling (s), in (0, inf); also the integrator's largest step. Default 0.5 (the
        identification records' :data:`~tow_drake.sea.ship_in_waves.SAMPLE_PERIOD`).
    noise_fraction : float
        Output noise std over output std, in [0, inf). Default 0.02
        (:data:`~tow_drake.sea.ship_in_waves.NOISE_FRACTION`).
    rng : numpy.random.Generator, optional
        Source of the noise (default ``default_rng(sea.seed)``).
    integrator, accuracy
        Drake integrator name (``ResetIntegratorFromFlags``) and target accuracy. Default
        ``runge_kutta5`` at 1e-4: in a Hs 2 m sea its outputs lie within 2e-4 of their
        standard deviations of a ``runge_kutta3`` run at 1e-6 (100 s), far inside the
        noise, at a seventh of the cost.
    name : str
        The record's name.

    Returns
    -------
    Record
        u (N, 1) elevation (m); y (N, 3) heave (m), roll, pitch (rad); times from 0 (s).
    """
    from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
    from pydrake.systems.primitives import LogVectorOutput

    from tow_drake.control.straight_run import add_autopilot_straight_run
    from tow_drake.vehicles import MarineVehicle

    sea = require_instance("sea", sea, IrregularSeaParams)
    duration = require_positive("duration", duration, "s")
    warmup = require_non_negative("warmup", warmup, "s")
    noise_fraction = require_non_negative("noise_fraction", noise_fraction, "(-)")
    vehicle = VehicleParams.towing_vehicle() if vehicle is None else vehicle
    water = require_instance("water", water, WaterParams, default=True)
    rng = np.random.default_rng(sea.seed) if rng is None else rng

    builder = DiagramBuilder()
    plant = builder.AddNamedSystem("vehicle", MarineVehicle(vehicle, water, wave_wrench_input=True))
    loads = add_hull_wave_loads(builder, plant, WaveField.irregular(sea, water), water)
    run = add_autopilot_straight_run(builder, plant, speed, depth, gains=gains, tow_force=tow_force)
    elevation_log = LogVectorOutput(loads.GetOutputPort("elevation"), builder, sample_period)
    state_log = LogVectorOutput(plant.GetOutputPort("state"), builder, sample_period)
    diagram = builder.Build()

    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    run.set_initial_state(context)
    ResetIntegratorFromFlags(simulator, integrator, sample_period)
    simulator.get_mutable_integrator().set_target_accuracy(accuracy)
    simulator.AdvanceTo(warmup + duration)
    elevation = elevation_log.FindLog(context)
    times = elevation.sample_times()
    keep = times >= warmup - 1e-9
    states = VehicleState(state_log.FindLog(context).data()[:, keep])
    outputs = np.column_stack([states.z - depth, states.phi, states.theta - run.trim.pitch])
    return make_record(
        name, times[keep] - times[keep][0], elevation.data()[0, keep], outputs, rng, noise_fraction
    )


def _encountered_band(wave_field: WaveField, speed: float) -> tuple[float, float]:
    """Lowest and highest encounter frequency of the wave components (rad/s).

    omega_e,i = |omega_i - k_i U cos(mu)| for a vehicle heading north at ``speed`` U (m/s)
    in waves travelling in mu; components of zero amplitude are left out.
    """
    present = np.asarray(wave_field.amplitudes) > 0.0
    encounter = np.abs(
        wave_field.frequencies[present]
        - wave_field.wavenumbers[present] * speed * math.cos(wave_field.direction)
    )
    if encounter.size == 0:
        return 0.0, 0.0
    return float(encounter.min()), float(encounter.max())


def _continuous_blocks(parameters: np.ndarray, num_pairs: int) -> list[np.ndarray]:
    """The modal blocks of A_c: [[0, 1], [-w^2, -2 zeta w]] for each (w, zeta) pair first,
    then [-lambda] for each real pole (parameters [w_1, zeta_1, ..., lambda_1, ...])."""
    blocks = [
        np.array([[0.0, 1.0], [-(w**2), -2.0 * zeta * w]])
        for w, zeta in zip(
            parameters[: 2 * num_pairs : 2], parameters[1 : 2 * num_pairs : 2], strict=True
        )
    ]
    blocks += [np.array([[-rate]]) for rate in parameters[2 * num_pairs :]]
    return blocks


def _input_vector(size: int) -> np.ndarray:
    """B_c of a block: the input drives its last state (controllable companion form)."""
    vector = np.zeros((size, 1))
    vector[-1, 0] = 1.0
    return vector


def _phi_functions(argument: complex) -> tuple[complex, complex, complex]:
    """e^x, phi_1(x) = (e^x - 1) / x and phi_2(x) = (e^x - 1 - x) / x^2 at x != 0."""
    shifted = np.expm1(argument)
    return np.exp(argument), shifted / argument, (shifted - argument) / (argument * argument)


def _sampled_block(block: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """First-order-hold sampling (A, B, D) of x' = A_b x + B_c u, z = x (C = I), in closed form.

    A = e^{A_b dt}, B = (Psi_1 - Psi_2 + A Psi_2) B_c, D = Psi_2 B_c with Psi_j = dt
    phi_j(A_b dt) (:meth:`tow_drake.sysid.StateSpaceModel.to_continuous`;
    :func:`tow_drake.sysid.discretize` gives the same to rounding). For a 2 x 2 block with
    eigenvalues sigma +- i nu, f(A_b) = a_0 I + a_1 A_b with a_1 = Im f(sigma + i nu) / nu
    and a_0 = Re f(sigma + i nu) - a_1 sigma: exact, and at a double pole (zeta = 1) the
    limit, taken at nu = 1e-8 omega (an error of order nu^2). No matrix exponential, so no
    LAPACK call: the fit evaluates this some thousand times.
    """
    if block.shape[0] == 1:
        exponential, first, second = (value.real for value in _phi_functions(block[0, 0] * dt))
        first, second = dt * first, dt * second
        return (
            np.array([[exponential]]),
            np.array([first - second + exponential * second]),
            np.array([second]),
        )
    omega_squared, sigma = -block[1, 0], 0.5 * block[1, 1]
    nu = max(math.sqrt(max(omega_squared - sigma * sigma, 0.0)), 1e-8 * math.sqrt(omega_squared))
    matrices = []
    for scale, value in zip((1.0, dt, dt), _phi_functions(complex(sigma, nu) * dt), strict=True):
        slope = scale * value.imag / nu
        matrices.append((scale * value.real - slope * sigma) * np.eye(2) + slope * block)
    exponential, first, second = matrices
    return exponential, first[:, 1] - second[:, 1] + exponential @ second[:, 1], second[:, 1]


def _block_sequences(block: np.ndarray, dt: float, u: np.ndarray) -> tuple[np.ndarray, ...]:
    """Forced and free sequences of one block x' = A_b x + B_c u sampled by the triangle hold.

    The first-order-hold sampling (:func:`_sampled_block`) is x[k+1] = A x[k] + B u[k],
    z[k] = x[k] + D u[k]. Returns z from rest (N, size) and a basis of the free responses
    of its first state (N, size), each by ``scipy.signal.lfilter`` on det(zI - A) (no
    eigendecomposition: the double pole at zeta = 1 is as good as any).
    """
    A, B, D = _sampled_block(block, dt)
    impulse = np.zeros(u.size)
    impulse[0] = 1.0
    if block.shape[0] == 1:
        denominator = [1.0, -A[0, 0]]
        states = scipy.signal.lfilter([0.0, B[0]], denominator, u)[:, np.newaxis]
        free = scipy.signal.lfilter([1.0], denominator, impulse)[:, np.newaxis]
    else:
        denominator = [1.0, -(A[0, 0] + A[1, 1]), A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]]
        # (zI - A)^-1 = adj(zI - A) / det(zI - A), adj(zI - A) = [[z - a11, a01], [a10, z - a00]]
        states = np.column_stack(
            [
                scipy.signal.lfilter([0.0, B[0], A[0, 1] * B[1] - A[1, 1] * B[0]], denominator, u),
                scipy.signal.lfilter([0.0, B[1], A[1, 0] * B[0] - A[0, 0] * B[1]], denominator, u),
            ]
        )
        free = np.column_stack(
            [
                scipy.signal.lfilter([1.0], denominator, impulse),
                scipy.signal.lfilter([0.0, 1.0], denominator, impulse),
            ]
        )
    return states + np.outer(u, D), free


def _orthonormal_columns(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Q with orthonormal columns spanning ``matrix`` (N, n) numerically, and T, Q = matrix T.

    Shifted Cholesky QR (Fukaya, Kannan, Nakatsukasa, Yamamoto, Yanagisawa 2020, SIAM J.
    Sci. Comput. 42: A477), with the directions the shift has crushed (singular values
    below about 1e-11 of the largest: blocks with the same pole, whose columns coincide
    to rounding) dropped at the second pass, then Cholesky passes until Q^T Q = I to
    1e-13. Gram products and n x n factorisations only: a tall factorisation (``lstsq``,
    QR, SVD) costs up to a thousand times more where a threaded BLAS competes for busy
    cores, and the fit needs thousands. The least-squares fit of ``data`` is Q Q^T data,
    its coefficients T Q^T data.
    """
    count, size = matrix.shape
    norms = np.sqrt(np.einsum("ij,ij->j", matrix, matrix))
    norms[norms == 0.0] = 1.0
    columns = matrix / norms
    gram = columns.T @ columns
    shift = 11.0 * (count * size + size * (size + 1)) * np.finfo(float).eps * np.trace(gram)
    transform = np.diag(1.0 / norms) @ np.linalg.inv(
        np.linalg.cholesky(gram + shift * np.eye(size)).T
    )
    columns = matrix @ transform
    eigenvalues, vectors = np.linalg.eigh(columns.T @ columns)
    keep = eigenvalues > 1e-12 * eigenvalues[-1]
    transform = transform @ (vectors[:, keep] / np.sqrt(eigenvalues[keep]))
    columns = matrix @ transform
    for _ in range(4):
        gram = columns.T @ columns
        if np.max(np.abs(gram - np.eye(gram.shape[0]))) <= 1e-13:
            break
        transform = transform @ np.linalg.inv(np.linalg.cholesky(gram).T)
        columns = matrix @ transform
    return columns, transform


def fit_band_limited_model(
    u: ArrayLike,
    y: ArrayLike,
    order: int,
    dt: float,
    band: tuple[float, float],
    *,
    damping_floor: float = DAMPING_FLOOR,
    starts: Iterable[ArrayLike] = (),
    max_evaluations: int = 400,
) -> StateSpaceModel:
    """Output-error fit of a continuous model of relative degree two, every pole in a band.

    The continuous model x' = A_c x + B_c u, y = C x of one input is modal: a block
    [[0, 1], [-w^2, -2 zeta w]] per pole pair (``order // 2`` of them) and [-lambda] for a
    real pole if ``order`` is odd, the input on each block's last state, C free but for
    C B_c = 0 (with D_c = 0: relative degree two, the outputs' rates C A_c x free of u
    too). Its first-order-hold sampling (the hold of a smooth input sampled; D = C Psi_2
    B_c, so that ``to_continuous("foh")`` gives D_c = 0 back) is fitted to the record: for
    fixed poles the output is linear in C and in the free response (n coefficients per
    output, standing in for the initial state), which linear least squares give; the
    poles are found by ``scipy.optimize.least_squares`` within the bounds

        band[0] <= w, lambda <= band[1],    damping_floor <= zeta <= 1,

    from three spreads of the natural frequencies over the band (geometric, then 0.8 and
    1.25 times that) and any ``starts``, the best kept. The cost is sum_k sum_q ((y_q -
    y_hat_q) / std(y_q))^2.

    Parameters
    ----------
    u : array_like, shape (N,) or (N, 1)
        The input record.
    y : array_like, shape (N,) or (N, p)
        The output record, same sampling.
    order : int
        Number of states n, in [2, inf).
    dt : float
        Sample period (s), in (0, inf).
    band : (float, float)
        Lowest and highest natural frequency a pole may have (rad/s), 0 <= band[0] <
        band[1] <= pi / (2 dt) (half the Nyquist frequency).
    damping_floor : float
        Least damping ratio of a pole pair, in (0, 1). Default :data:`DAMPING_FLOOR`.
    starts : iterable of array_like
        Further starting points, each [w_1, zeta_1, ..., w_m, zeta_m, lambda] (rad/s, -;
        lambda only for an odd order), moved into the bounds; e.g. a lower order's
        ``info["parameters"]`` extended (as :func:`identify_vehicle_wave_response` does).
    max_evaluations : int
        Residual evaluations per start, in [1, inf). Default 400.

    Returns
    -------
    StateSpaceModel
        Discrete (dt), ``method`` "band-limited output error"; ``info`` holds the cost,
        the fitted ``parameters`` (as ``starts``) and the continuous poles by their
        ``natural_frequencies`` (rad/s) and ``damping_ratios`` (1 for a real pole).

    Raises
    ------
    ValueError
        For a bad argument, or a record of another input count than one.
    """
    dt = require_positive("dt", dt, "s")
    u2 = np.asarray(u, dtype=float)
    u2 = u2[:, 0] if u2.ndim == 2 and u2.shape[1] == 1 else u2
    if u2.ndim != 1:
        raise ValueError(f"u must be one input channel, shape (N,) or (N, 1), got {np.shape(u)}")
    y2 = np.asarray(y, dtype=float).reshape(u2.size, -1)
    if isinstance(order, bool) or int(order) != order or order < 2:
        raise ValueError(f"order must be an integer in [2, inf), got {order!r}")
    order = int(order)
    lowest, highest = (float(value) for value in band)
    nyquist_half = 0.5 * math.pi / dt
    if not 0.0 <= lowest < highest <= nyquist_half:
        raise ValueError(
            f"band must satisfy 0 <= band[0] < band[1] <= pi / (2 dt) = {nyquist_half:.4g} "
            f"rad/s, got ({lowest!r}, {highest!r})"
        )
    damping_floor = require_in_range("damping_floor", damping_floor, 0.0, 1.0, "(-)", closed=False)
    if int(max_evaluations) < 1:
        raise ValueError(f"max_evaluations must be in [1, inf), got {max_evaluations!r}")
    num_pairs, num_real = divmod(order, 2)
    scale = np.std(y2, axis=0)
    scale[scale == 0.0] = 1.0
    # C B_c = sum over blocks of C's column at the block's last state = 0: theta = T phi,
    # the first block's last-state coefficient minus the sum of the others
    last_states = np.cumsum([2] * num_pairs + [1] * num_real) - 1
    reduction = np.delete(np.eye(2 * order), last_states[0], axis=1)
    reduction[last_states[0], last_states[1:] - 1] = -1.0

    def regressors(parameters: np.ndarray) -> np.ndarray:
        sequences = [_block_sequences(b, dt, u2) for b in _continuous_blocks(parameters, num_pairs)]
        return np.hstack([forced for forced, _ in sequences] + [free for _, free in sequences])

    def solve(parameters: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Residual and coefficients (C and the free response) of the linear fit."""
        basis, transform = _orthonormal_columns(regressors(parameters) @ reduction)
        projection = basis.T @ y2
        return y2 - basis @ projection, reduction @ (transform @ projection)

    def residual(parameters: np.ndarray) -> np.ndarray:
        return (solve(parameters)[0] / scale).ravel()

    lower = np.array([lowest, damping_floor] * num_pairs + [lowest] * num_real)
    upper = np.array([highest, 1.0] * num_pairs + [highest] * num_real)
    margin = 1e-6 * (upper - lower)
    spread = np.geomspace(max(lowest, 1e-3 * highest), highest, num_pairs + num_real + 2)[1:-1]
    damping_start = 0.5 * (damping_floor + 1.0)
    candidates = [
        np.concatenate(
            [
                np.ravel([[w, damping_start] for w in factor * spread[:num_pairs]]),
                factor * spread[num_pairs:],
            ]
        )
        for factor in (1.0, 0.8, 1.25)
    ]
    for start in starts:
        candidates.append(require_vector("starts[i]", start, lower.size, "rad/s, -"))
    best = None
    for start in candidates:
        start = np.clip(start, lower + margin, upper - margin)
        result = scipy.optimize.least_squares(
            residual,
            start,
            bounds=(lower, upper),
            x_scale="jac",
            max_nfev=int(max_evaluations),
            tr_solver="lsmr",
        )
        if best is None or result.cost < best.cost:
            best = result
    coefficients = solve(best.x)[1]
    blocks = _continuous_blocks(best.x, num_pairs)
    a_c = scipy.linalg.block_diag(*blocks)
    b_c = np.vstack([_input_vector(block.shape[0]) for block in blocks])
    c = coefficients[:order].T
    model = discretize(
        (a_c, b_c, c, np.zeros((c.shape[0], 1))), dt, "foh", method="band-limited output error"
    )
    frequencies = np.concatenate([best.x[: 2 * num_pairs : 2], best.x[2 * num_pairs :]])
    dampings = np.concatenate([best.x[1 : 2 * num_pairs : 2], np.ones(num_real)])
    model.info.update(
        cost=float(2.0 * best.cost),
        evaluations=int(best.nfev),
        parameters=best.x.tolist(),
        natural_frequencies=frequencies.tolist(),
        damping_ratios=dampings.tolist(),
    )
    return model


_IDENTIFIED: dict[str, StateSpaceModel] = {}


def identify_vehicle_wave_response(
    sea: IrregularSeaParams,
    vehicle: VehicleParams | None = None,
    water: WaterParams | None = None,
    *,
    seed: int | None = None,
    speed: float = 2.0,
    sample_period: float | None = None,
    orders: Iterable[int] = range(2, 11),
    order_tolerance: float = 1.0,
    damping_floor: float = DAMPING_FLOOR,
    **record_options,
) -> StateSpaceModel:
    """An LTI model: encountered elevation (m) -> [heave (m), roll, pitch (rad)] deviations.

    Samples a record with :func:`sample_vehicle_wave_record` in ``sea`` with the phases of
    ``seed`` (default ``sea.seed + 1``, so that the record is not the sea of the run the
    model stands in for) every ``sample_period`` and removes each output's mean over the
    record: the wave-induced mean offset (second order in the wave height, about 1 deg of
    pitch at Hs 2 m) is no output of a linear model of the elevation; it is kept in
    ``info["mean_offset"]``.

    Identified once per set of arguments: a second call returns the same model, its
    matrices read-only (:meth:`~tow_drake.sysid.StateSpaceModel.freeze`).

    The model must be physically admissible as a stand-in for the vehicle, so each
    candidate is fitted within these bounds (:func:`fit_band_limited_model`, output error
    on the first half of the record) rather than fitted freely and screened:

    - strictly proper in continuous time with relative degree two (D_c = 0 and C B_c = 0:
      the response to the elevation vanishes at high frequency, as e^{-k d} and the
      averaging along the hull make it, and the motion is integrated twice from the wave
      force, so that neither it nor its rate jumps with the elevation; a stand-in started
      at rest in a running sea starts with zero velocity), sampled by the first-order hold
      that suits the sampled smooth elevation, so that
      :func:`tow_drake.sea.ship_motion.wave_motion_system` (``hold="foh"``, its default)
      gives back D_c = 0 (to rounding) and exact rate outputs;
    - every pole's natural frequency within the encountered band, the lowest to the
      highest encounter frequency |omega - k U cos(mu)| of the sea's components (a pole
      outside it is not determined by the data: below it the fit follows the slow
      second-order drift through the initial state, above it a response where the sea
      has no components), which must lie below half the Nyquist frequency pi / (2 dt);
    - every pole's damping ratio at least ``damping_floor`` (:data:`DAMPING_FLOOR`).

    Each order is judged by its fit on the second half (:func:`tow_drake.sysid.compare`,
    initial state estimated; the mean over the three outputs); the lowest order within
    ``order_tolerance`` points of the best is returned. (Free :func:`tow_drake.sysid.ssest`
    fits of the record of ``scenarios/seaway_ship.yaml``'s sea, orders 2 - 10 with and
    without feedthrough, reach fits up to 2.3 points higher, but not one is admissible:
    each has a pole below or above the band (0.37 rad/s; 4.5 - 12.6 rad/s, up to the
    Nyquist frequency) or a pair below the floor (zeta 1e-4 at 5.9 - 10 rad/s, 1e-3 at
    0.33 rad/s); sampled at 0.5 s the one chosen had an undamped pair at 3.0 rad/s, the
    top component, and a first-order-hold feedthrough D_c of 8 m/m that the rate outputs
    leave out.)

    Parameters
    ----------
    sea : IrregularSeaParams
    vehicle, water
        As :func:`sample_vehicle_wave_record`.
    seed : int, optional
        Seed of the record's phases.
    speed : float
        The vehicle's speed (m/s), in (0, inf), as :func:`sample_vehicle_wave_record`.
        Default 2.
    sample_period : float, optional
        Sampling of the record (s), in (0, pi / (2 omega_max)] for the top omega_max of
        the encountered band. Default :data:`IDENTIFICATION_SAMPLE_PERIOD` (0.25 s), or
        pi / (2 omega_max) if that is shorter (a short sea met head on).
    orders : iterable of int
        Candidate orders, each >= 2. Default 2 .. 10.
    order_tolerance : float
        Points of validation fit (%) a lower order may give up, in [0, inf). Default 1.
    damping_floor : float
        Least damping ratio of a pole, in (0, 1). Default :data:`DAMPING_FLOOR`.
    **record_options
        ``depth``, ``tow_force``, ``gains``, ``duration``, ``warmup``,
        ``noise_fraction``, ``integrator``, ``accuracy`` of
        :func:`sample_vehicle_wave_record`.

    Returns
    -------
    StateSpaceModel
        Input elevation (m); outputs heave (m), roll, pitch (rad) about their means
        (:data:`WAVE_RESPONSE_OUTPUTS`); sample period ``sample_period``; ``method``
        "band-limited output error". ``info`` adds ``validation_fit_percent`` (per output,
        of the chosen model), ``order_fits`` (order -> mean validation fit, %), ``band``
        (rad/s), ``damping_floor``, ``hold`` ("foh"), ``outputs``, ``mean_offset`` (per
        output: its mean deviation from the calm-water trim in the record, m, rad, rad),
        ``record_seed`` and those of :func:`fit_band_limited_model`.

    Raises
    ------
    ValueError
        Bad arguments, or a sea whose encountered band is empty or reaches above half the
        Nyquist frequency of ``sample_period``.
    """
    arguments = {
        "sea": sea,
        "vehicle": vehicle,
        "water": water,
        "seed": seed,
        "speed": speed,
        "sample_period": sample_period,
        "orders": tuple(orders),
        "order_tolerance": order_tolerance,
        "damping_floor": damping_floor,
        **record_options,
    }
    key = repr(sorted(arguments.items()))
    if key not in _IDENTIFIED:
        _IDENTIFIED[key] = _identify_vehicle_wave_response(**arguments).freeze()
    return _IDENTIFIED[key]


def _identify_vehicle_wave_response(
    sea,
    vehicle,
    water,
    seed,
    speed,
    sample_period,
    orders,
    order_tolerance,
    damping_floor,
    **record_options,
) -> StateSpaceModel:
    sea = require_instance("sea", sea, IrregularSeaParams)
    order_tolerance = require_non_negative("order_tolerance", order_tolerance, "%")
    speed = require_positive("speed", speed, "m/s")
    damping_floor = require_in_range("damping_floor", damping_floor, 0.0, 1.0, "(-)", closed=False)
    orders = list(orders)
    candidates = sorted({int(order) for order in orders})
    if not candidates or candidates[0] < 2:
        raise ValueError(f"orders must be integers in [2, inf), got {orders!r}")
    record_seed = sea.seed + 1 if seed is None else int(seed)
    record_sea = dataclasses.replace(sea, seed=record_seed)
    water = require_instance("water", water, WaterParams, default=True)
    band = _encountered_band(WaveField.irregular(record_sea, water), speed)
    if not band[0] < band[1]:
        raise ValueError(
            f"the sea's encountered band {band} rad/s is empty: nothing to identify from"
        )
    if sample_period is None:
        sample_period = min(IDENTIFICATION_SAMPLE_PERIOD, (0.5 - 1e-9) * math.pi / band[1])
    sample_period = require_positive("sample_period", sample_period, "s")
    if band[1] > 0.5 * math.pi / sample_period:
        raise ValueError(
            f"sample_period must be at most pi / (2 omega_max) = {0.5 * math.pi / band[1]:.4g} "
            f"s for the encountered band up to {band[1]:.4g} rad/s, got {sample_period!r}"
        )
    record = sample_vehicle_wave_record(
        record_sea, vehicle, water, speed=speed, sample_period=sample_period, **record_options
    )
    mean_offset = record.y.mean(axis=0)
    half = record.half
    outputs = record.y - mean_offset
    # a pole slower than the estimation half is no mode the record shows
    lowest = max(band[0], 2.0 * math.pi / (half * sample_period))
    models, fits = {}, {}
    for order in candidates:
        # continuation: the order below with one pole more (its real pole doubled, or a
        # real pole at the band's geometric middle)
        below = models.get(order - 1)
        starts = []
        if below is not None:
            parameters = below.info["parameters"]
            extra = [parameters[-1], 1.0] if order % 2 == 0 else [math.sqrt(lowest * band[1])]
            starts.append(parameters[: 2 * ((order - 1) // 2)] + extra)
        model = fit_band_limited_model(
            record.u[:half],
            outputs[:half],
            order,
            sample_period,
            (lowest, band[1]),
            damping_floor=damping_floor,
            starts=starts,
        )
        _, fit, _ = compare(model, record.u[half:], outputs[half:])
        models[order], fits[order] = model, np.asarray(fit, dtype=float)
    mean_fits = {order: float(np.mean(fit)) for order, fit in fits.items()}
    best = max(mean_fits.values())
    chosen = min(order for order in candidates if mean_fits[order] >= best - order_tolerance)
    model = models[chosen]
    model.info.update(
        validation_fit_percent=fits[chosen].tolist(),
        order_fits=mean_fits,
        band=(lowest, band[1]),
        damping_floor=damping_floor,
        hold="foh",
        outputs=list(WAVE_RESPONSE_OUTPUTS),
        mean_offset=mean_offset.tolist(),
        record_seed=record_seed,
    )
    return model

"""Response spectra, spectral estimates of sampled records, tension statistics, ship RAOs.

Convention
----------
Every spectral density here is *one-sided over angular frequency*, as
:func:`tow_drake.sea.waves.jonswap_spectrum`: S(omega) in unit^2 s / rad for omega in
rad/s, omega >= 0, with the variance m0 = int_0^inf S(omega) d omega (m^2 for an
elevation; the JONSWAP spectrum integrates to Hs^2 / 16). A spectrum over frequency f in
Hz converts as S(omega) = S_f(f) / (2 pi), omega = 2 pi f.

Linear response
---------------
A linear system with frequency response H(j omega) driven by a stationary input of spectrum
S(omega) answers with the spectrum S(omega) |H(j omega)|^2 (:func:`response_spectrum`).
For the ship, H is its response amplitude operator (RAO) per metre of wave amplitude
(:func:`ship_motion_rao`): a wave component zeta = Re[a e^{j psi}], psi = omega t + eps, at
the ship's centre loads the ship with Re[a (c - j s) e^{j psi}] (the cos / sin
coefficients c, s of :class:`tow_drake.sea.ship_wave_loads.WaveLoads`, since
c cos(psi) + s sin(psi) = Re[(c - j s) e^{j psi}]), and the heave-roll-pitch model
(:func:`tow_drake.sea.ship_roll.heave_roll_pitch_state_space`, frequency response
G(j omega) = C (j omega I - A)^-1 B + D) answers with Re[a G(j omega) (c - j s) e^{j psi}]:

    RAO(omega) = G(j omega) (c(omega) - j s(omega)),   [heave (m/m), roll, pitch (rad/m)].

Vertical motion of a point on the ship
--------------------------------------
A point at the body-axis lever arm r = (x, y, z) from the ship's centre moves, for small
roll phi and pitch theta, by R r - r ~ (phi, theta, psi) x r, whose NED z component is
y phi - x theta. With the heave z_G (+down):

    z_r = z_G + y phi - x theta.

The signs, checked against the models: :mod:`tow_drake.sea.ship_roll` takes heave z
positive down, roll phi positive starboard down and pitch theta positive bow up (SNAME,
body axes forward-starboard-down); so a point to starboard (y > 0) goes down with positive
roll (+y phi) and a point aft (x < 0) goes down with positive pitch (-x theta > 0).
:mod:`tow_drake.sea.tow_point` gives the same roll term: its p_WT = p_WO + R_x(phi) r has
the z component s y + c z, whose derivative in phi at phi = 0 is y. The lever arm's own z
enters only at second order (z (cos phi cos theta - 1)) and is dropped
(:func:`lever_arm_vertical_gain`).

Spectral estimate
-----------------
:func:`estimate_spectrum` uses Welch's method (``scipy.signal.welch``): the record is cut
into segments of ``segment_duration`` overlapping by half, each is detrended (its mean
removed), windowed (Hann) and transformed, and the segments' periodograms are averaged.
A single periodogram of a random signal has a standard deviation equal to its mean at
every frequency however long the record (a chi-square variable with 2 degrees of
freedom); averaging K segments reduces the variance about K-fold at the cost of
frequency resolution 2 pi / segment_duration. The estimate is then approximately
S chi^2_nu / nu with the equivalent degrees of freedom (Percival & Walden 1993, eq. 292b)

    nu = 2 K / (1 + 2 sum_{m=1}^{K-1} (1 - m / K) rho(m)^2),
    rho(m) = sum_n w_n w_{n + m D} / sum_n w_n^2,

w the window and D the step between segments (for Hann at 50 % overlap rho(1) = 0.167 and
nu ~ 1.89 K). The confidence band of level 1 - alpha on the true spectrum is
[nu S_hat / chi^2_{nu, 1 - alpha/2}, nu S_hat / chi^2_{nu, alpha/2}]. At omega = 0 and at
the Nyquist frequency the periodogram is real and nu halves; the band there is not valid.

Symbols
-------
=========  ===================================================  ==============
symbol     meaning                                              unit
=========  ===================================================  ==============
omega      angular frequency                                    rad/s
S          one-sided spectral density                           unit^2 s/rad
H, G       frequency responses                                  output / input
c, s       cos / sin load coefficients per metre of amplitude   N/m, N m/m
K          number of Welch segments                             -
nu         equivalent degrees of freedom of the estimate        -
x, y, z    lever arm from the ship's centre, body axes          m
=========  ===================================================  ==============
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from tow_drake._validation import (
    require_finite,
    require_in_range,
    require_positive,
    require_vector,
)
from tow_drake.params import WaterParams
from tow_drake.sea.ship_roll import ShipParams, heave_roll_pitch_state_space, ship_and_water
from tow_drake.sea.ship_wave_loads import WaveLoads
from tow_drake.sea.waves import WaveField, water_gravity

__all__ = [
    "DEFAULT_SEGMENT_DURATION",
    "SpectralEstimate",
    "TensionStatistics",
    "energetic_band",
    "estimate_spectrum",
    "lever_arm_vertical_gain",
    "point_vertical_rao",
    "response_spectrum",
    "ship_motion_rao",
    "state_space_frequency_response",
    "steady_state_response",
    "tension_statistics",
    "variance_standard_error",
    "welch_degrees_of_freedom",
]

DEFAULT_SEGMENT_DURATION = 600.0
"""(s) Welch segment length: resolution 2 pi / 600 = 0.0105 rad/s, under a third of the width
sigma omega_p = 0.037 rad/s of a JONSWAP peak at Tp = 12 s. A record of length T gives
K = 1 + floor((T - 600 s) / 300 s) segments at half overlap: 36 (nu = 68) from the 11,195 s
that a default irregular sea (:attr:`WaveField.record_length_limit`) is good for."""

DEFAULT_OVERLAP = 0.5  # fraction of a segment shared by consecutive segments
_MAX_EIGENVECTOR_CONDITION = 1e8  # above it, frequency responses by one solve per frequency


def response_spectrum(
    frequency: ArrayLike,
    sea_spectrum: ArrayLike | Callable[[np.ndarray], ArrayLike],
    transfer: ArrayLike | Callable[[np.ndarray], ArrayLike],
) -> np.ndarray:
    """S_y(omega) = S(omega) |H(j omega)|^2, the spectrum of a linear system's response.

    Parameters
    ----------
    frequency : array_like, shape (K,)
        omega (rad/s).
    sea_spectrum : array_like, shape (K,), or callable
        S(omega) of the input (input unit^2 s/rad), or a function of ``frequency``
        returning it (e.g. ``lambda w: jonswap_spectrum(w, params)``).
    transfer : array_like, shape (K,), or callable
        H(j omega) (complex, output unit / input unit) at ``frequency``, or a function of
        ``frequency`` returning it.

    Returns
    -------
    ndarray, shape (K,)
        S_y (output unit^2 s/rad).
    """
    omega = np.atleast_1d(np.asarray(frequency, dtype=float))
    if omega.ndim != 1 or not np.all(np.isfinite(omega)) or np.any(omega < 0.0):
        raise ValueError(
            "frequency must be a 1-D array of finite values in [0, inf) rad/s, "
            f"got shape {omega.shape}"
        )
    spectrum = np.asarray(sea_spectrum(omega) if callable(sea_spectrum) else sea_spectrum)
    response = np.asarray(transfer(omega) if callable(transfer) else transfer)
    for name, values in (("sea_spectrum", spectrum), ("transfer", response)):
        if values.shape != omega.shape:
            raise ValueError(
                f"{name} must have the shape of frequency {omega.shape}, got {values.shape}"
            )
    if np.any(spectrum.real < 0.0) or np.iscomplexobj(spectrum):
        raise ValueError("sea_spectrum must be real and in [0, inf) unit^2 s/rad")
    return spectrum * np.abs(response) ** 2


def state_space_frequency_response(A, B, C, D, frequency: ArrayLike) -> np.ndarray:
    """H(j omega) = C (j omega I - A)^-1 B + D of a continuous state-space model.

    Parameters
    ----------
    A, B, C, D : array_like
        Shapes (n, n), (n, m), (p, n), (p, m).
    frequency : array_like, shape (K,)
        omega (rad/s).

    Returns
    -------
    ndarray, shape (K, p, m), complex

    Notes
    -----
    Through the eigen-decomposition A = V diag(lambda) V^-1 when V is well conditioned
    (cond(V) <= 1e8): H = (C V) diag(1 / (j omega - lambda)) (V^-1 B) + D, one O(n^3)
    factorisation for all frequencies (relative error ~ cond(V) 1e-16); otherwise one
    linear solve per frequency. A model without states (``A`` of size 0) is its ``D``.
    """
    A, B, C, D = (np.atleast_2d(np.asarray(matrix, dtype=float)) for matrix in (A, B, C, D))
    omega = np.atleast_1d(np.asarray(frequency, dtype=float))
    if not np.all(np.isfinite(omega)):
        raise ValueError("frequency must be finite (rad/s)")
    if A.shape[0] == 0 or A.size == 0:
        return np.broadcast_to(D.astype(complex), (omega.size, *D.shape)).copy()
    eigenvalues, vectors = np.linalg.eig(A)
    if np.linalg.cond(vectors) <= _MAX_EIGENVECTOR_CONDITION:
        output_modes = C @ vectors
        input_modes = np.linalg.solve(vectors, B)
        resolvent = 1.0 / (1j * omega[:, None] - eigenvalues[None, :])
        return np.einsum("pi,ki,im->kpm", output_modes, resolvent, input_modes) + D
    eye = np.eye(A.shape[0])
    return np.stack([C @ np.linalg.solve(1j * w * eye - A, B) + D for w in omega])


@dataclass(frozen=True, eq=False)
class SpectralEstimate:
    """A one-sided Welch spectral estimate with its chi-square confidence band.

    Attributes
    ----------
    frequency : ndarray, shape (F,)
        omega (rad/s), from 0 to the Nyquist frequency pi / sample_period.
    density : ndarray, shape (F,)
        S_hat(omega) (signal unit^2 s/rad).
    sample_period : float
        (s)
    segment_duration : float
        Length of a segment (s); the resolution is 2 pi / segment_duration (rad/s).
    num_segments : int
        K, the number of segments averaged.
    degrees_of_freedom : float
        nu, equivalent degrees of freedom (module docstring).
    confidence : float
        Level 1 - alpha of :attr:`lower` and :attr:`upper` (-).
    lower, upper : ndarray, shape (F,)
        Confidence band on the true spectrum (signal unit^2 s/rad).
    """

    frequency: np.ndarray
    density: np.ndarray
    sample_period: float
    segment_duration: float
    num_segments: int
    degrees_of_freedom: float
    confidence: float
    lower: np.ndarray
    upper: np.ndarray

    @property
    def resolution(self) -> float:
        """Bin spacing 2 pi / segment_duration (rad/s)."""
        return 2.0 * math.pi / self.segment_duration

    @property
    def variance(self) -> float:
        """sum S_hat d omega (signal unit^2): the mean variance of the detrended segments."""
        return float(np.sum(self.density) * self.resolution)

    def ratio_band(self, confidence: float | None = None) -> tuple[float, float]:
        """Band of S_hat / S: (chi^2_{nu, alpha/2}, chi^2_{nu, 1 - alpha/2}) / nu.

        Parameters
        ----------
        confidence : float, optional
            1 - alpha, in (0, 1); default :attr:`confidence`. For a claim on every one of
            M bins at once, 1 - alpha_family / M (Bonferroni).
        """
        level = self.confidence if confidence is None else confidence
        level = require_in_range("confidence", level, 0.0, 1.0, "(-)", closed=False)
        return _ratio_band(self.degrees_of_freedom, level)


def _ratio_band(degrees_of_freedom: float, confidence: float) -> tuple[float, float]:
    from scipy.stats import chi2

    alpha = 1.0 - confidence
    nu = degrees_of_freedom
    return float(chi2.ppf(alpha / 2.0, nu) / nu), float(chi2.ppf(1.0 - alpha / 2.0, nu) / nu)


def welch_degrees_of_freedom(window: np.ndarray, step: int, num_segments: int) -> float:
    """nu = 2 K / (1 + 2 sum_{m=1}^{K-1} (1 - m/K) rho(m)^2) of a Welch average.

    Parameters
    ----------
    window : ndarray, shape (L,)
        The segment window w.
    step : int
        Samples between the starts of consecutive segments D (>= 1).
    num_segments : int
        K (>= 1).

    Returns
    -------
    float
        nu (Percival & Walden 1993, eq. 292b; 2 K for segments that do not overlap).
    """
    window = np.asarray(window, dtype=float)
    if int(step) != step or step < 1:
        raise ValueError(f"step must be an integer in [1, inf) samples, got {step!r}")
    if int(num_segments) != num_segments or num_segments < 1:
        raise ValueError(f"num_segments must be an integer in [1, inf), got {num_segments!r}")
    energy = float(np.sum(window**2))
    correlation_sum = 0.0
    for lag in range(1, int(num_segments)):
        shift = lag * int(step)
        if shift >= window.size:
            break
        rho = float(np.sum(window[:-shift] * window[shift:])) / energy
        correlation_sum += (1.0 - lag / num_segments) * rho**2
    return 2.0 * num_segments / (1.0 + 2.0 * correlation_sum)


def estimate_spectrum(
    signal: ArrayLike,
    sample_period: float,
    *,
    segment_duration: float = DEFAULT_SEGMENT_DURATION,
    overlap: float = DEFAULT_OVERLAP,
    confidence: float = 0.95,
) -> SpectralEstimate:
    """One-sided spectral density of a uniformly sampled record by Welch's method.

    Welch (segment averaging) rather than one periodogram: a periodogram's variance does
    not fall with the record length, the average of K segments' periodograms has about
    1 / K of it (module docstring). Hann window, segments detrended by their mean.

    Parameters
    ----------
    signal : array_like, shape (N,)
        The record, uniformly sampled (signal unit).
    sample_period : float
        (s), in (0, inf).
    segment_duration : float
        Segment length (s), in (0, N sample_period]; rounded to a whole number of samples.
        Default :data:`DEFAULT_SEGMENT_DURATION` (600 s).
    overlap : float
        Fraction of a segment shared by consecutive segments, in [0, 1). Default 0.5.
    confidence : float
        Level of the confidence band, in (0, 1). Default 0.95.

    Returns
    -------
    SpectralEstimate
        omega (rad/s) and S_hat (signal unit^2 s/rad, as
        :func:`~tow_drake.sea.waves.jonswap_spectrum`), K, nu and the band.
    """
    from scipy.signal import get_window, welch

    values = np.asarray(signal, dtype=float)
    if values.ndim != 1 or not np.all(np.isfinite(values)):
        raise ValueError(f"signal must be a finite 1-D array, got shape {values.shape}")
    sample_period = require_positive("sample_period", sample_period, "s")
    record = values.size * sample_period
    segment_duration = require_in_range(
        "segment_duration", segment_duration, 0.0, record, "s (the record's length)"
    )
    overlap = require_finite("overlap", overlap, "-")
    if not 0.0 <= overlap < 1.0:
        raise ValueError(f"overlap must be in [0, 1) (-), got {overlap!r}")
    confidence = require_in_range("confidence", confidence, 0.0, 1.0, "(-)", closed=False)
    segment = round(segment_duration / sample_period)
    if segment < 2:
        raise ValueError(
            f"segment_duration must span at least 2 samples of {sample_period} s, "
            f"got {segment_duration} s"
        )
    segment = min(segment, values.size)
    shared = round(overlap * segment)
    shared = min(shared, segment - 1)
    step = segment - shared
    num_segments = 1 + (values.size - segment) // step
    window = get_window("hann", segment)
    frequency_hz, density_hz = welch(
        values,
        fs=1.0 / sample_period,
        window=window,
        nperseg=segment,
        noverlap=shared,
        detrend="constant",
        scaling="density",
        return_onesided=True,
    )
    density = density_hz / (2.0 * math.pi)
    nu = welch_degrees_of_freedom(window, step, num_segments)
    low, high = _ratio_band(nu, confidence)
    return SpectralEstimate(
        frequency=2.0 * math.pi * frequency_hz,
        density=density,
        sample_period=sample_period,
        segment_duration=segment * sample_period,
        num_segments=int(num_segments),
        degrees_of_freedom=nu,
        confidence=confidence,
        lower=density / high,
        upper=density / low,
    )


def energetic_band(
    frequency: ArrayLike, spectrum: ArrayLike, fraction: float = 0.1
) -> tuple[float, float]:
    """The frequency span where ``spectrum`` is at least ``fraction`` of its peak.

    Parameters
    ----------
    frequency : array_like, shape (K,)
        omega (rad/s), increasing.
    spectrum : array_like, shape (K,)
        S (any unit), non-negative.
    fraction : float
        In (0, 1]. Default 0.1.

    Returns
    -------
    (low, high) : tuple of float
        The lowest and highest omega (rad/s) where S >= fraction max S.
    """
    omega = np.asarray(frequency, dtype=float)
    values = np.asarray(spectrum, dtype=float)
    if omega.shape != values.shape or omega.ndim != 1:
        raise ValueError(
            f"frequency and spectrum must be 1-D of one shape, got {omega.shape}, {values.shape}"
        )
    fraction = require_in_range("fraction", fraction, 0.0, 1.0, "(-)")
    if fraction == 0.0:
        raise ValueError("fraction must be in (0, 1] (-), got 0.0")
    above = np.flatnonzero(values >= fraction * np.max(values))
    return float(omega[above[0]]), float(omega[above[-1]])


def variance_standard_error(frequency: ArrayLike, spectrum: ArrayLike, duration: float) -> float:
    """Standard error of the sample variance of a record of a stationary Gaussian process.

    sigma(m0_hat) = sqrt(2 pi int_0^inf S(omega)^2 d omega / T) for a record of length T
    much longer than the correlation time: var(m0_hat) = (2 / T) int R(tau)^2 d tau with
    R(tau) = int_0^inf S cos(omega tau) d omega, and int R^2 d tau = pi int S^2 d omega
    (Parseval). A random-phase sum of many components (:meth:`WaveField.irregular`) has the
    same standard error, shorter than its ``record_length_limit``: the cross terms of
    the components' products carry it.

    Parameters
    ----------
    frequency : array_like, shape (K,)
        omega (rad/s), increasing, covering the spectrum's support.
    spectrum : array_like, shape (K,)
        S(omega) (unit^2 s/rad).
    duration : float
        T (s), in (0, inf).

    Returns
    -------
    float
        (unit^2)
    """
    omega = np.asarray(frequency, dtype=float)
    values = np.asarray(spectrum, dtype=float)
    if omega.shape != values.shape or omega.ndim != 1:
        raise ValueError(
            f"frequency and spectrum must be 1-D of one shape, got {omega.shape}, {values.shape}"
        )
    duration = require_positive("duration", duration, "s")
    return math.sqrt(2.0 * math.pi * float(np.trapezoid(values**2, omega)) / duration)


def steady_state_response(
    wave_field: WaveField,
    transfer: ArrayLike | Callable[[np.ndarray], ArrayLike],
    time: ArrayLike,
) -> np.ndarray:
    """The steady response of a linear system to a wave field, by superposition.

    y(t) = sum_i a_i Re[H(j omega_i) e^{j (omega_i t + eps_i)}], H the response per metre
    of the elevation at the field's origin (the ship's centre), e.g.
    :func:`point_vertical_rao` times a further linear system's frequency response.

    Parameters
    ----------
    wave_field : WaveField
    transfer : array_like, shape (n,), or callable
        H at the field's n component frequencies (complex, output unit / m), or a function
        of those frequencies (rad/s) returning it.
    time : array_like, shape (N,)
        t (s).

    Returns
    -------
    ndarray, shape (N,)
        y (output unit).
    """
    omega = wave_field.frequencies
    response = np.asarray(transfer(omega) if callable(transfer) else transfer)
    if response.shape != omega.shape:
        raise ValueError(
            f"transfer must have one value per wave component {omega.shape}, got {response.shape}"
        )
    t = np.atleast_1d(np.asarray(time, dtype=float))
    phasors = wave_field.amplitudes * response
    phase = np.multiply.outer(t, omega) + wave_field.phases
    return np.cos(phase) @ phasors.real - np.sin(phase) @ phasors.imag


@dataclass(frozen=True)
class TensionStatistics:
    """Statistics of a cable tension record (:func:`tension_statistics`).

    Attributes
    ----------
    mean, std : float
        Time-weighted mean and standard deviation (N).
    maximum, minimum : float
        Largest and smallest sample (N).
    slack_events : int
        Number of intervals spent below the threshold (each counted once, at its downward
        crossing; a record that starts below counts one).
    slack_time : float
        Total time below the threshold (s).
    slack_threshold : float
        The threshold (N).
    duration : float
        Length of the record (s).
    """

    mean: float
    std: float
    maximum: float
    minimum: float
    slack_events: int
    slack_time: float
    slack_threshold: float
    duration: float


def tension_statistics(
    time: ArrayLike, tension: ArrayLike, slack_threshold: float = 0.0
) -> TensionStatistics:
    """Mean, spread, extremes and slack events of a tension record.

    The record is taken as linear between samples: the mean and standard deviation are
    trapezoidal time averages, (1 / T) int T(t) dt and sqrt((1 / T) int (T - mean)^2 dt)
    (the latter by the exact integral of the squared linear interpolant); the instants
    where the tension crosses ``slack_threshold`` are interpolated linearly in the
    interval that holds them. A slack event is one maximal interval with tension strictly
    below the threshold; it is counted once, where it begins (a downward crossing, or the
    record's start if the first sample is already below). The slack time is the total
    length of those intervals.

    Parameters
    ----------
    time : array_like, shape (N,)
        Strictly increasing sample times (s), N >= 2.
    tension : array_like, shape (N,)
        Tension (N), finite.
    slack_threshold : float
        Below this the cable counts as slack (N). Default 0.0 (no tension left).

    Returns
    -------
    TensionStatistics
    """
    t = np.asarray(time, dtype=float)
    values = np.asarray(tension, dtype=float)
    if t.ndim != 1 or t.size < 2 or values.shape != t.shape:
        raise ValueError(
            "time and tension must be 1-D arrays of one length >= 2, "
            f"got shapes {t.shape} and {values.shape}"
        )
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(values))):
        raise ValueError("time (s) and tension (N) must be finite")
    dt = np.diff(t)
    if np.any(dt <= 0.0):
        raise ValueError("time must be strictly increasing (s)")
    threshold = require_finite("slack_threshold", slack_threshold, "N")
    duration = float(t[-1] - t[0])
    start, end = values[:-1], values[1:]
    mean = float(np.sum(0.5 * (start + end) * dt) / duration)
    a, b = start - mean, end - mean
    variance = float(np.sum((a * a + a * b + b * b) / 3.0 * dt) / duration)

    below = values < threshold
    starts_below = below[:-1]
    ends_below = below[1:]
    # fraction of each interval below the threshold, the interpolant being linear
    fraction = np.where(starts_below & ends_below, 1.0, 0.0)
    crossing = starts_below != ends_below
    low = np.where(starts_below, start, end)
    high = np.where(starts_below, end, start)
    with np.errstate(divide="ignore", invalid="ignore"):
        partial = (threshold - low) / (high - low)
    fraction = np.where(crossing, partial, fraction)
    slack_time = float(np.sum(fraction * dt))
    events = int(np.count_nonzero(~starts_below & ends_below)) + int(below[0])
    return TensionStatistics(
        mean=mean,
        std=math.sqrt(max(variance, 0.0)),
        maximum=float(np.max(values)),
        minimum=float(np.min(values)),
        slack_events=events,
        slack_time=slack_time,
        slack_threshold=threshold,
        duration=duration,
    )


def ship_motion_rao(
    frequency: ArrayLike,
    direction: float,
    ship: ShipParams | None = None,
    water: WaterParams | None = None,
) -> np.ndarray:
    """RAO of the ship's heave, roll and pitch to the wave elevation at its centre.

    RAO(omega) = G(j omega) (c(omega) - j s(omega)) (module docstring): G of
    :func:`~tow_drake.sea.ship_roll.heave_roll_pitch_state_space`, c and s the
    per-metre cos / sin load coefficients of :class:`~tow_drake.sea.ship_wave_loads.WaveLoads`
    for a component of frequency omega travelling in ``direction``. A wave
    zeta = a cos(omega t + eps) at the centre moves the ship by
    Re[a RAO e^{j (omega t + eps)}].

    Parameters
    ----------
    frequency : array_like, shape (K,)
        omega (rad/s), in (0, inf).
    direction : float
        Travel direction mu (rad), as :attr:`tow_drake.sea.waves.WaveField.direction`.
    ship : ShipParams, optional
        Default: the thesis LNG carrier.
    water : WaterParams, optional
        Default sea water.

    Returns
    -------
    ndarray, shape (K, 3), complex
        [heave (m/m, +down), roll (rad/m, +starboard down), pitch (rad/m, +bow up)].
    """
    omega = np.atleast_1d(np.asarray(frequency, dtype=float))
    if omega.ndim != 1 or not np.all(np.isfinite(omega)) or np.any(omega <= 0.0):
        raise ValueError("frequency must be a 1-D array of values in (0, inf) rad/s")
    direction = require_finite("direction", direction, "rad")
    ship, water = ship_and_water(ship, water)
    # components of unit amplitude and zero phase: their load coefficients
    unit = WaveField.deep_water(
        np.ones(omega.size), omega, np.zeros(omega.size), direction, water_gravity(water)
    )
    loads = WaveLoads(unit, ship, water)
    load_phasors = loads.cos_coefficients - 1j * loads.sin_coefficients  # (3, K)
    response = state_space_frequency_response(
        *heave_roll_pitch_state_space(ship, water), omega
    )  # (K, 3, 3)
    return np.einsum("kij,jk->ki", response, load_phasors)


def lever_arm_vertical_gain(lever_arm: ArrayLike) -> np.ndarray:
    """Row g with z_r = g . [heave, roll, pitch] = heave + y phi - x theta (linear).

    Parameters
    ----------
    lever_arm : sequence of 3 float
        (x, y, z) of the point from the ship's centre, body axes (m); z does not enter at
        first order.

    Returns
    -------
    ndarray, shape (3,)
        [1, y, -x] (-, m/rad, m/rad).
    """
    x, y, _ = require_vector("lever_arm", lever_arm, 3, "m")
    return np.array([1.0, y, -x])


def point_vertical_rao(rao: ArrayLike, lever_arm: ArrayLike) -> np.ndarray:
    """RAO of the vertical motion (m/m, +down) of a point on the lever arm.

    Parameters
    ----------
    rao : array_like, shape (K, 3), complex
        [heave, roll, pitch] RAO (:func:`ship_motion_rao`).
    lever_arm : sequence of 3 float
        (x, y, z) from the ship's centre, body axes (m).

    Returns
    -------
    ndarray, shape (K,), complex
        RAO_z = RAO_heave + y RAO_roll - x RAO_pitch.
    """
    motion = np.asarray(rao)
    if motion.ndim != 2 or motion.shape[1] != 3:
        raise ValueError(f"rao must have shape (K, 3), got {motion.shape}")
    return motion @ lever_arm_vertical_gain(lever_arm)

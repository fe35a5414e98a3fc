"""Long-crested deep-water waves, the JONSWAP spectrum, and wave loads on a ship at zero speed.

Wave field
----------
The free surface (elevation positive *up*, i.e. -z in NED) is a sum of components

    zeta(x, y, t) = sum_i a_i cos(omega_i t - k_i (x cos(mu) + y sin(mu)) + eps_i),

with deep-water dispersion omega^2 = g k, so the phase speed is c = omega / k = g / omega.
(x, y) are horizontal coordinates in the ship's body axes (x forward, y starboard) with the
origin at the ship's centre (the ship is at rest: for heading north these are world NED x
and y); mu is the direction the waves travel in, from x toward y: mu = 0 following sea,
mu = pi/2 beam sea from port (travelling to starboard), mu = pi head sea (Fossen's
encounter angle beta). The thesis writes its wave as A sin(k x - omega t):
that is one component with mu = 0 in its own x and eps = pi/2.

- Regular wave: one component. The thesis's Table 1: height 5.5 m, length 288 m,
  k = 2 pi / 288 = 0.02182 rad/m, omega = sqrt(g k) = 0.4626 rad/s, c = 21.21 m/s.
- Irregular sea: JONSWAP spectrum in the DNV-RP-C205 (2010, 3.5.5) / ITTC form

      S(omega) = A_gamma (5/16) Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega/omega_p)^-4)
                 gamma^exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2)),
      A_gamma = 1 - 0.287 ln(gamma), sigma = 0.07 (omega <= omega_p), 0.09 (omega > omega_p),

  sampled on [0.5, 4] omega_p (by default; 99.7 % of the variance for gamma = 3.3) by
  ``num_components`` components with amplitudes a_i = sqrt(2 S(omega_i) d omega_i) and
  phases eps_i uniform on [0, 2 pi) from ``numpy.random.default_rng(seed)``.
  Frequencies are either *equal-area* (each component carries the same variance; no common
  period, the resolution is finest at the peak; default) or *equal-spacing* (integer
  multiples of d omega, so the record repeats exactly after 2 pi / d omega).
  :attr:`WaveField.record_length_limit` states the record length the sampling is good for:
  2 pi / d omega for equal spacing (1,030 s with the defaults' 300 components), 2 pi / d omega
  of the bin that holds the peak for equal area (11,200 s with the defaults).

Wave loads (Froude-Krylov, no diffraction, zero speed; a box-like hull of waterplane length
L_w = Cwp L and breadth B, draft d)
-------------------------------------------------------------------------------------------
The hull numbers (L, B, d, Cwp, m, GM, KG) come from :class:`tow_drake.sea.ship_roll.ShipParams`,
the one model import of this module (the loads depend on the hull; the ship models do not
depend on the waves). Per component (a, omega, k, eps), psi = omega t + eps,
kx = k cos(mu), ky = k sin(mu):

- roll moment (effective wave slope): M4 = -m g GM r k sin(mu) s_x a sin(psi), the
  hydrostatic moment of the water surface slope -d zeta / d y averaged along the length,
  reduced by the IMO effective wave-slope coefficient r = 0.73 + 0.6 OG / d (IMO 2008
  IS Code, Part A, 2.3.4). s_x = sinc(kx L_w / 2) (= 1 in beam sea).
- heave force (+down): F3 = -rho g Awp exp(-k d) s_x s_y a cos(psi), the undisturbed
  pressure at the keel over the waterplane area, s_y = sinc(ky B / 2).
- pitch moment (+bow up): M5 = rho g B exp(-k d) s_y a 2 h^2 f(kx h) sin(psi), h = L_w / 2,
  f(x) = (sin x - x cos x) / x^2 (the first moment of the elevation along the length;
  zero in beam sea).

Symbols
-------
==========  ==============================================  ===========
symbol      meaning                                         unit
==========  ==============================================  ===========
a, H        component amplitude, regular-wave height 2 a    m
omega, k    wave frequency, wavenumber                      rad/s, rad/m
eps         component phase                                 rad
mu          wave travel direction from body x toward y      rad
Hs, Tp      significant wave height, peak period            m, s
omega_p     2 pi / Tp                                       rad/s
gamma       JONSWAP peak-enhancement factor                 -
m0          spectral variance int S d omega = Hs^2 / 16     m^2
r           effective wave-slope coefficient                -
==========  ==============================================  ===========
"""

import dataclasses
import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from tow_drake._validation import (
    require_finite,
    require_in_range,
    require_instance,
    require_non_negative,
    require_positive,
)
from tow_drake.params import GRAVITY, WaterParams
from tow_drake.sea.ship_roll import ShipParams, ship_and_water

__all__ = [
    "FREQUENCY_SPACINGS",
    "IrregularSeaParams",
    "JonswapParams",
    "RegularWaveParams",
    "WaveElevationSource",
    "WaveField",
    "WaveLoadSource",
    "WaveLoads",
    "deep_water_frequency",
    "deep_water_wavenumber",
    "jonswap_spectrum",
    "spectral_moment",
]

FREQUENCY_SPACINGS = ("equal_area", "equal_spacing")
BEAM_SEA_FROM_PORT = math.pi / 2.0  # waves travelling toward starboard (rad)


def deep_water_wavenumber(frequency: ArrayLike, gravity: float = GRAVITY) -> np.ndarray:
    """k = omega^2 / g (rad/m) for ``frequency`` omega (rad/s), scalar or array."""
    return np.asarray(frequency, dtype=float) ** 2 / gravity


def deep_water_frequency(wavenumber: ArrayLike, gravity: float = GRAVITY) -> np.ndarray:
    """omega = sqrt(g k) (rad/s) for ``wavenumber`` k (rad/m), scalar or array."""
    return np.sqrt(gravity * np.asarray(wavenumber, dtype=float))


@dataclass
class RegularWaveParams:
    """A regular (single-component) deep-water wave; defaults: the thesis's Table 1.

    Attributes
    ----------
    height : float
        Crest-to-trough height H = 2 a (m). Default 5.5.
    wavelength : float
        lambda = 2 pi / k (m). Default 288.0.
    direction : float
        Travel direction mu from body x toward starboard (rad). Default pi/2 (beam sea from
        port).
    phase : float
        eps (rad). Default 0; the thesis's A sin(k x - omega t) is eps = pi/2.
    """

    height: float = 5.5
    wavelength: float = 288.0
    direction: float = BEAM_SEA_FROM_PORT
    phase: float = 0.0

    def __post_init__(self) -> None:
        self.height = require_positive("RegularWaveParams.height", self.height, "m")
        self.wavelength = require_positive("RegularWaveParams.wavelength", self.wavelength, "m")
        self.direction = require_finite("RegularWaveParams.direction", self.direction, "rad")
        self.phase = require_finite("RegularWaveParams.phase", self.phase, "rad")

    @property
    def amplitude(self) -> float:
        """a = H / 2 (m)."""
        return 0.5 * self.height

    @property
    def wavenumber(self) -> float:
        """k = 2 pi / lambda (rad/m)."""
        return 2.0 * math.pi / self.wavelength

    def frequency(self, gravity: float = GRAVITY) -> float:
        """omega = sqrt(g k) (rad/s); 0.4626 for the thesis wave."""
        return float(deep_water_frequency(self.wavenumber, gravity))

    def period(self, gravity: float = GRAVITY) -> float:
        """T = 2 pi / omega (s)."""
        return 2.0 * math.pi / self.frequency(gravity)

    def phase_speed(self, gravity: float = GRAVITY) -> float:
        """c = omega / k = g / omega (m/s); 21.21 for the thesis wave."""
        return self.frequency(gravity) / self.wavenumber

    @classmethod
    def from_period(
        cls, height: float, period: float, gravity: float = GRAVITY, **kwargs
    ) -> "RegularWaveParams":
        """A wave of ``height`` (m) and ``period`` (s), lambda = g T^2 / (2 pi)."""
        period = require_positive("period", period, "s")
        return cls(height=height, wavelength=gravity * period**2 / (2.0 * math.pi), **kwargs)


@dataclass
class JonswapParams:
    """A JONSWAP sea state (DNV-RP-C205 form).

    Attributes
    ----------
    significant_height : float
        Hs = 4 sqrt(m0) (m), in [0, inf); 0 is a calm sea (every component of zero
        amplitude). Default 5.5 (the thesis's wave height).
    peak_period : float
        Tp (s), in (0, inf). Default 12.0.
    peak_enhancement : float
        gamma (-), in [1, 7] (the range of DNV's normalisation; 1 is Pierson-Moskowitz).
        Default 3.3.
    """

    significant_height: float = 5.5
    peak_period: float = 12.0
    peak_enhancement: float = 3.3

    def __post_init__(self) -> None:
        self.significant_height = require_non_negative(
            "JonswapParams.significant_height", self.significant_height, "m"
        )
        self.peak_period = require_positive("JonswapParams.peak_period", self.peak_period, "s")
        self.peak_enhancement = require_in_range(
            "JonswapParams.peak_enhancement", self.peak_enhancement, 1.0, 7.0, "(-)"
        )

    @property
    def peak_frequency(self) -> float:
        """omega_p = 2 pi / Tp (rad/s)."""
        return 2.0 * math.pi / self.peak_period


@dataclass
class IrregularSeaParams:
    """A long-crested irregular sea synthesised from a JONSWAP spectrum.

    Attributes
    ----------
    spectrum : JonswapParams
        The sea state. Default Hs 5.5 m, Tp 12 s, gamma 3.3.
    direction : float
        Travel direction mu (rad). Default pi/2 (beam sea from port).
    num_components : int
        Number of components, at least 1. Default 300.
    frequency_spacing : str
        "equal_area" (default) or "equal_spacing".
    min_frequency_ratio, max_frequency_ratio : float
        The sampled band [min, max] omega_p (-). Default 0.5 and 4.0.
    seed : int
        Seed of the phases' ``numpy.random.default_rng``. Default 0.
    """

    spectrum: JonswapParams = field(default_factory=JonswapParams)
    direction: float = BEAM_SEA_FROM_PORT
    num_components: int = 300
    frequency_spacing: str = "equal_area"
    min_frequency_ratio: float = 0.5
    max_frequency_ratio: float = 4.0
    seed: int = 0

    def __post_init__(self) -> None:
        if isinstance(self.spectrum, dict):
            self.spectrum = JonswapParams(**self.spectrum)
        else:
            self.spectrum = JonswapParams(
                significant_height=self.spectrum.significant_height,
                peak_period=self.spectrum.peak_period,
                peak_enhancement=self.spectrum.peak_enhancement,
            )
        self.direction = require_finite("IrregularSeaParams.direction", self.direction, "rad")
        if int(self.num_components) != self.num_components or self.num_components < 1:
            raise ValueError(
                "IrregularSeaParams.num_components must be an integer in [1, inf), "
                f"got {self.num_components!r}"
            )
        self.num_components = int(self.num_components)
        if self.frequency_spacing not in FREQUENCY_SPACINGS:
            raise ValueError(
                f"IrregularSeaParams.frequency_spacing must be one of {FREQUENCY_SPACINGS}, "
                f"got {self.frequency_spacing!r}"
            )
        self.min_frequency_ratio = require_positive(
            "IrregularSeaParams.min_frequency_ratio", self.min_frequency_ratio, "(-)"
        )
        self.max_frequency_ratio = require_finite(
            "IrregularSeaParams.max_frequency_ratio", self.max_frequency_ratio, "(-)"
        )
        if self.max_frequency_ratio <= self.min_frequency_ratio:
            raise ValueError(
                "IrregularSeaParams.max_frequency_ratio must exceed min_frequency_ratio "
                f"({self.min_frequency_ratio}), got {self.max_frequency_ratio}"
            )
        self.seed = int(self.seed)


def jonswap_spectrum(frequency: ArrayLike, params: JonswapParams) -> np.ndarray | float:
    """One-sided JONSWAP spectral density S(omega) (m^2 s / rad), DNV-RP-C205 3.5.5.

    Parameters
    ----------
    frequency : float or ndarray
        omega (rad/s); values <= 0 give 0.
    params : JonswapParams

    Returns
    -------
    float or ndarray, same shape as ``frequency``
    """
    omega = np.asarray(frequency, dtype=float)
    omega_p = params.peak_frequency
    gamma = params.peak_enhancement
    hs = params.significant_height
    positive = omega > 0.0
    w = np.where(positive, omega, 1.0)
    pierson_moskowitz = (
        5.0 / 16.0 * hs**2 * omega_p**4 * w**-5.0 * np.exp(-1.25 * (w / omega_p) ** -4.0)
    )
    sigma = np.where(w <= omega_p, 0.07, 0.09)
    peak_shape = gamma ** np.exp(-0.5 * ((w - omega_p) / (sigma * omega_p)) ** 2)
    normalisation = 1.0 - 0.287 * math.log(gamma)
    density = np.where(positive, normalisation * pierson_moskowitz * peak_shape, 0.0)
    return density if density.ndim else float(density)


def spectral_moment(
    params: JonswapParams, order: int = 0, band: tuple[float, float] | None = None
) -> float:
    """m_n = int omega^n S(omega) d omega over ``band`` (rad/s; default (0, inf)).

    Integrated with ``scipy.integrate.quad`` split at the peak. With DNV's approximate
    normalisation A_gamma, m0 differs from Hs^2 / 16 by at most 0.33 % for gamma in [1, 5.5],
    0.69 % at gamma = 6 and 1.75 % at gamma = 7.
    """
    from scipy.integrate import quad

    low, high = (0.0, math.inf) if band is None else band
    omega_p = params.peak_frequency
    points = sorted({low, min(max(omega_p, low), high), high})
    total = 0.0
    for start, stop in itertools.pairwise(points):
        if stop > start:
            value, _ = quad(
                lambda w: w**order * jonswap_spectrum(w, params), start, stop, limit=200
            )
            total += value
    return total


@dataclass(frozen=True, eq=False)
class WaveField:
    """A long-crested wave field: components (a_i, omega_i, k_i, eps_i) and direction mu.

    Build it with :meth:`regular` or :meth:`irregular`.

    Attributes
    ----------
    amplitudes, frequencies, wavenumbers, phases : ndarray, shape (n,)
        a (m), omega (rad/s), k (rad/m), eps (rad).
    direction : float
        mu (rad).
    bin_widths : ndarray, shape (n,)
        d omega of each component (rad/s); 0 for a regular wave.
    record_length_limit : float
        Record length the frequency sampling is good for (s); inf for a regular wave.
    """

    amplitudes: np.ndarray
    frequencies: np.ndarray
    wavenumbers: np.ndarray
    phases: np.ndarray
    direction: float
    bin_widths: np.ndarray
    record_length_limit: float

    @classmethod
    def regular(
        cls, params: RegularWaveParams | None = None, water: WaterParams | None = None
    ) -> "WaveField":
        """The single component of a regular wave (default: the thesis's Table 1)."""
        params = RegularWaveParams() if params is None else params
        gravity = _gravity(water)
        return cls._deep_water(
            amplitudes=[params.amplitude],
            frequencies=[params.frequency(gravity)],
            phases=[params.phase],
            direction=params.direction,
            gravity=gravity,
        )

    @classmethod
    def irregular(
        cls, params: IrregularSeaParams | None = None, water: WaterParams | None = None
    ) -> "WaveField":
        """Random-phase components of a JONSWAP sea (see the module docstring)."""
        params = IrregularSeaParams() if params is None else params
        spectrum = params.spectrum
        omega_p = spectrum.peak_frequency
        low = params.min_frequency_ratio * omega_p
        high = params.max_frequency_ratio * omega_p
        n = params.num_components
        if params.frequency_spacing == "equal_spacing":
            spacing = (high - low) / n
            # integer multiples of the spacing (a shift of at most half a bin), so that the
            # record repeats exactly after 2 pi / spacing
            first = round((low + 0.5 * spacing) / spacing)
            frequencies = (first + np.arange(n)) * spacing
            widths = np.full(n, spacing)
            amplitudes = np.sqrt(2.0 * jonswap_spectrum(frequencies, spectrum) * widths)
            limit = 2.0 * math.pi / widths[0]
        else:
            from scipy.integrate import cumulative_trapezoid

            grid = np.linspace(low, high, max(20_000, 40 * n))
            # a calm sea (Hs = 0) is partitioned as the sea of Hs = 1 m, its amplitudes zero
            partitioned = spectrum
            if spectrum.significant_height == 0.0:
                partitioned = dataclasses.replace(spectrum, significant_height=1.0)
            density = jonswap_spectrum(grid, partitioned)
            cumulative = cumulative_trapezoid(density, grid, initial=0.0)
            variance = cumulative[-1]
            edges = np.interp(np.linspace(0.0, variance, n + 1), cumulative, grid)
            frequencies = np.interp((np.arange(n) + 0.5) * variance / n, cumulative, grid)
            widths = np.diff(edges)
            amplitudes = np.full(n, math.sqrt(2.0 * variance / n))
            if partitioned is not spectrum:
                amplitudes = np.zeros(n)
            peak_bin = min(int(np.searchsorted(edges, omega_p)) - 1, n - 1)
            limit = 2.0 * math.pi / widths[max(peak_bin, 0)]
        rng = np.random.default_rng(params.seed)
        return cls._deep_water(
            amplitudes=amplitudes,
            frequencies=frequencies,
            phases=rng.uniform(0.0, 2.0 * math.pi, n),
            direction=params.direction,
            gravity=_gravity(water),
            bin_widths=widths,
            record_length_limit=limit,
        )

    @classmethod
    def _deep_water(
        cls,
        amplitudes: ArrayLike,
        frequencies: ArrayLike,
        phases: ArrayLike,
        direction: float,
        gravity: float,
        bin_widths: ArrayLike | None = None,
        record_length_limit: float = math.inf,
    ) -> "WaveField":
        """Components on the deep-water dispersion relation, k_i = omega_i^2 / g.

        Parameters
        ----------
        amplitudes, frequencies, phases : array_like, shape (n,)
            a (m), omega (rad/s), eps (rad).
        direction : float
            mu (rad).
        gravity : float
            g (m/s^2).
        bin_widths : array_like, shape (n,), optional
            d omega of each component (rad/s). Default zero (discrete components).
        record_length_limit : float
            Record length the frequency sampling is good for (s). Default inf.
        """
        frequencies = np.asarray(frequencies, dtype=float)
        widths = np.zeros(frequencies.size) if bin_widths is None else bin_widths
        return cls(
            amplitudes=np.asarray(amplitudes, dtype=float),
            frequencies=frequencies,
            wavenumbers=deep_water_wavenumber(frequencies, gravity),
            phases=np.asarray(phases, dtype=float),
            direction=direction,
            bin_widths=np.asarray(widths, dtype=float),
            record_length_limit=float(record_length_limit),
        )

    @property
    def variance(self) -> float:
        """sum a_i^2 / 2 (m^2), the variance of the synthesised elevation."""
        return float(0.5 * np.sum(self.amplitudes**2))

    def elevation(self, time: ArrayLike, x: float = 0.0, y: float = 0.0) -> np.ndarray:
        """zeta(x, y, t) (m, positive up) at body-axis point (x, y) (m).

        Parameters
        ----------
        time : float or ndarray, shape (N,)
            t (s).

        Returns
        -------
        ndarray, shape (N,) (0-d for a scalar ``time``)
        """
        t = np.asarray(time, dtype=float)
        along = x * math.cos(self.direction) + y * math.sin(self.direction)
        argument = np.multiply.outer(t, self.frequencies) - self.wavenumbers * along + self.phases
        return np.cos(argument) @ self.amplitudes


def _gravity(water: WaterParams | None) -> float:
    water = WaterParams() if water is None else water
    return require_positive("WaterParams.gravity", water.gravity, "m/s^2")


def _sinc(x: np.ndarray) -> np.ndarray:
    """sin(x) / x (unnormalised)."""
    return np.sinc(np.asarray(x) / math.pi)


def _first_moment_shape(x: np.ndarray) -> np.ndarray:
    """(sin x - x cos x) / x^2, odd, ~ x / 3 near 0."""
    x = np.asarray(x, dtype=float)
    small = np.abs(x) < 1e-4
    safe = np.where(small, 1.0, x)
    return np.where(small, x / 3.0, (np.sin(safe) - safe * np.cos(safe)) / safe**2)


class WaveLoads:
    """Froude-Krylov heave force, roll moment and pitch moment of a wave field on a ship.

    Each load is sum_i a_i (c_i cos(psi_i) + s_i sin(psi_i)), psi_i = omega_i t + eps_i,
    with the per-component coefficients of the module docstring.

    Parameters
    ----------
    wave_field : WaveField
    ship : ShipParams, optional
        Default: the thesis LNG carrier.
    water : WaterParams, optional
        Default sea water.

    Attributes
    ----------
    cos_coefficients, sin_coefficients : ndarray, shape (3, n)
        Rows: heave force (N / m), roll moment (N m / m), pitch moment (N m / m) per metre
        of component amplitude.
    """

    NUM_VALUES = 4
    """Length of :meth:`loads_and_elevation`: the three loads, then the elevation."""

    def __init__(
        self,
        wave_field: WaveField,
        ship: ShipParams | None = None,
        water: WaterParams | None = None,
    ) -> None:
        self.wave_field = wave_field
        self.ship, self.water = ship_and_water(ship, water)
        rho = require_positive("WaterParams.density", self.water.density, "kg/m^3")
        gravity = _gravity(self.water)
        k = wave_field.wavenumbers
        kx = k * math.cos(wave_field.direction)
        ky = k * math.sin(wave_field.direction)
        waterplane_length = self.ship.waterplane_coefficient_value(self.water) * self.ship.length
        breadth = self.ship.breadth
        along_length = _sinc(kx * waterplane_length / 2.0)
        across_beam = _sinc(ky * breadth / 2.0)
        keel_pressure = np.exp(-k * self.ship.draft)
        weight = self.ship.displacement_mass * gravity
        slope = self.ship.wave_slope_coefficient_value()
        half = waterplane_length / 2.0
        n = k.size
        self.cos_coefficients = np.zeros((3, n))
        self.sin_coefficients = np.zeros((3, n))
        self.cos_coefficients[0] = (
            -rho
            * gravity
            * self.ship.waterplane_area(self.water)
            * keel_pressure
            * along_length
            * across_beam
        )
        self.sin_coefficients[1] = (
            -weight * self.ship.metacentric_height * slope * ky * along_length
        )
        self.sin_coefficients[2] = (
            rho
            * gravity
            * breadth
            * keel_pressure
            * across_beam
            * 2.0
            * half**2
            * _first_moment_shape(kx * half)
        )
        self._cos_weights = self.cos_coefficients * wave_field.amplitudes
        self._sin_weights = self.sin_coefficients * wave_field.amplitudes
        # (n, 4) tables of loads_and_elevation: the loads' weights, then the elevation's
        # a_i (on cos psi_i alone)
        self._cos_table = np.column_stack([self._cos_weights.T, wave_field.amplitudes])
        self._sin_table = np.column_stack([self._sin_weights.T, np.zeros(n)])

    def _phase(self, time: ArrayLike) -> np.ndarray:
        """psi_i = omega_i t + eps_i (rad), shape ``np.shape(time) + (n,)``."""
        t = np.asarray(time, dtype=float)
        return np.multiply.outer(t, self.wave_field.frequencies) + self.wave_field.phases

    def loads(self, time: ArrayLike) -> np.ndarray:
        """[heave force (N, +down), roll moment (N m), pitch moment (N m, +bow up)].

        Parameters
        ----------
        time : float or ndarray, shape (N,)

        Returns
        -------
        ndarray, shape (3,) for a scalar ``time``, else (N, 3)
        """
        argument = self._phase(time)
        return np.cos(argument) @ self._cos_weights.T + np.sin(argument) @ self._sin_weights.T

    def loads_and_elevation(self, time: float) -> np.ndarray:
        """The three loads of :meth:`loads` and the elevation at the centre, at one time.

        One evaluation of the components' cos psi_i and sin psi_i serves all four.

        Parameters
        ----------
        time : float
            t (s).

        Returns
        -------
        ndarray, shape (4,)
            [heave force (N, +down), roll moment (N m), pitch moment (N m, +bow up),
            elevation (m, positive up)].
        """
        phase = self.wave_field.frequencies * time + self.wave_field.phases
        return np.cos(phase) @ self._cos_table + np.sin(phase) @ self._sin_table

    def load(self, time: ArrayLike, index: int) -> np.ndarray:
        """One load (row ``index`` of :meth:`loads`: 0 heave, 1 roll, 2 pitch), shape of ``time``.

        Evaluates only that row, and only its non-zero cos / sin part.
        """
        argument = self._phase(time)
        total = np.zeros(np.shape(time))
        if np.any(self._cos_weights[index]):
            total = total + np.cos(argument) @ self._cos_weights[index]
        if np.any(self._sin_weights[index]):
            total = total + np.sin(argument) @ self._sin_weights[index]
        return total

    def roll_moment(self, time: ArrayLike) -> np.ndarray:
        """Roll moment (N m) at ``time`` (s), shape of ``time``."""
        return self.load(time, 1)

    def elevation(self, time: ArrayLike) -> np.ndarray:
        """Elevation at the ship's centre (m, positive up)."""
        return self.wave_field.elevation(time)


class WaveElevationSource(LeafSystem):
    """Wave elevation at a fixed point: zeta(x, y, t) = sum_i a_i cos(omega_i t - k_i X + eps_i).

    .. pydrake_system::

        name: WaveElevationSource
        output_ports:
        - elevation

    ``elevation`` (1, m, positive up) at the body-axis point ``position`` (m).
    """

    def __init__(self, wave_field: WaveField, position: tuple[float, float] = (0.0, 0.0)):
        super().__init__()
        self.wave_field = wave_field
        self.position = (
            require_finite("position x", position[0], "m"),
            require_finite("position y", position[1], "m"),
        )
        self._elevation_output = self.DeclareVectorOutputPort(
            "elevation", 1, self._calc_elevation, prerequisites_of_calc={self.time_ticket()}
        )

    def _calc_elevation(self, context, output: BasicVector) -> None:
        x, y = self.position
        output.SetAtIndex(0, float(self.wave_field.elevation(context.get_time(), x, y)))


class WaveLoadSource(LeafSystem):
    """Froude-Krylov wave loads on a ship at zero speed (see :class:`WaveLoads`).

    tau(t) = sum_i a_i (c_i cos(omega_i t + eps_i) + s_i sin(omega_i t + eps_i)).

    .. pydrake_system::

        name: WaveLoadSource
        output_ports:
        - elevation
        - heave_force
        - roll_moment
        - pitch_moment
        - wave_loads

    ``elevation`` (1, m, positive up, at the ship's centre); ``heave_force`` (1, N, +down);
    ``roll_moment`` (1, N m, +starboard down); ``pitch_moment`` (1, N m, +bow up);
    ``wave_loads`` (3: the three loads in that order, for
    :class:`~tow_drake.sea.ship_roll.ShipHeaveRollPitch`).

    The components' cos and sin are evaluated once per time: the four values
    (:meth:`WaveLoads.loads_and_elevation`) are a cache entry of the context, depending on
    its time alone, that every output port reads.

    Parameters
    ----------
    wave_loads : WaveLoads
        The loads of a wave field on a ship, for example
        ``WaveLoads(wave_field, ship, water)``.
    """

    def __init__(self, wave_loads: WaveLoads) -> None:
        super().__init__()
        self.wave_loads = require_instance("wave_loads", wave_loads, WaveLoads)
        self._values_cache = self.DeclareCacheEntry(
            "wave loads and elevation at the context's time",
            ValueProducer(
                allocate=AbstractValue.Make(np.zeros(WaveLoads.NUM_VALUES)).Clone,
                calc=self._calc_values,
            ),
            prerequisites_of_calc={self.time_ticket()},
        )
        values_only = {self._values_cache.ticket()}
        self._elevation_output = self.DeclareVectorOutputPort(
            "elevation", 1, self._make_single_value(3), prerequisites_of_calc=values_only
        )
        self._heave_force_output = self.DeclareVectorOutputPort(
            "heave_force", 1, self._make_single_value(0), prerequisites_of_calc=values_only
        )
        self._roll_moment_output = self.DeclareVectorOutputPort(
            "roll_moment", 1, self._make_single_value(1), prerequisites_of_calc=values_only
        )
        self._pitch_moment_output = self.DeclareVectorOutputPort(
            "pitch_moment", 1, self._make_single_value(2), prerequisites_of_calc=values_only
        )
        self._wave_loads_output = self.DeclareVectorOutputPort(
            "wave_loads", 3, self._calc_wave_loads, prerequisites_of_calc=values_only
        )

    def _calc_values(self, context, value: AbstractValue) -> None:
        value.set_value(self.wave_loads.loads_and_elevation(context.get_time()))

    def _make_single_value(self, index: int):
        """The calc of a one-value port: entry ``index`` of the cached values."""

        def calc(context, output: BasicVector) -> None:
            output.SetAtIndex(0, self._values_cache.Eval(context)[index])

        return calc

    def _calc_wave_loads(self, context, output: BasicVector) -> None:
        output.SetFromVector(self._values_cache.Eval(context)[:3])

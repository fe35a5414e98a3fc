"""Long-crested deep-water waves and the JONSWAP spectrum.

Their Froude-Krylov loads on a ship at zero speed are in :mod:`tow_drake.sea.ship_wave_loads`.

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
==========  ==============================================  ===========
"""

import dataclasses
import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike
from pydrake.systems.framework import BasicVector, LeafSystem

from tow_drake._validation import (
    require_finite,
    require_in_range,
    require_non_negative,
    require_positive,
)
from tow_drake.params import GRAVITY, WaterParams

__all__ = [
    "FREQUENCY_SPACINGS",
    "IrregularSeaParams",
    "JonswapParams",
    "RegularWaveParams",
    "WaveElevationSource",
    "WaveField",
    "deep_water_frequency",
    "deep_water_wavenumber",
    "jonswap_spectrum",
    "spectral_moment",
    "water_gravity",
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
        gravity = water_gravity(water)
        return cls.deep_water(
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
        return cls.deep_water(
            amplitudes=amplitudes,
            frequencies=frequencies,
            phases=rng.uniform(0.0, 2.0 * math.pi, n),
            direction=params.direction,
            gravity=water_gravity(water),
            bin_widths=widths,
            record_length_limit=limit,
        )

    @classmethod
    def deep_water(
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


def water_gravity(water: WaterParams | None) -> float:
    """g (m/s^2) of ``water`` (default: sea water), checked positive."""
    water = WaterParams() if water is None else water
    return require_positive("WaterParams.gravity", water.gravity, "m/s^2")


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

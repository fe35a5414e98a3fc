"""Froude-Krylov wave loads of a :class:`~tow_drake.sea.waves.WaveField` on a ship at zero speed.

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
r           effective wave-slope coefficient                -
==========  ==============================================  ===========

a, omega, k, eps and mu are the wave symbols of :mod:`tow_drake.sea.waves`.
"""

import math

import numpy as np
from numpy.typing import ArrayLike
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from tow_drake._validation import require_instance, require_positive
from tow_drake.params import WaterParams
from tow_drake.sea.ship_roll import ShipParams, ship_and_water
from tow_drake.sea.waves import WaveField, water_gravity

__all__ = [
    "WaveLoadSource",
    "WaveLoads",
]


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
        gravity = water_gravity(self.water)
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

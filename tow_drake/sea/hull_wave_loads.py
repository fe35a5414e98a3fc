"""Wave loads on a submerged slender hull, strip by strip: Froude-Krylov and added mass.

A long-crested linear deep-water wave field (:class:`~tow_drake.sea.waves.WaveField`)
acts on the hull strips of :class:`~tow_drake.vehicles.hull.HullModel` (the Gauss points
the vehicle's drag and buoyancy use) at their CURRENT world positions, so that a vehicle
under way meets the waves at its encounter frequency without any further modelling.

Wave kinematics
---------------
The elevation (positive up) is zeta = sum_i a_i cos(psi_i), psi_i = omega_i t + eps_i -
k_i (x cos(mu) + y sin(mu)), with (x, y) world NED and mu the direction the waves travel
in, from north toward east (the convention of :mod:`tow_drake.sea.waves`, there relative
to the body x of a ship heading north). At depth d (m, +down) the water particle
acceleration of the undisturbed wave is

    a_h = -a omega^2 e^{-k d} sin(psi)    along the travel direction (cos mu, sin mu, 0),
    a_z = +a omega^2 e^{-k d} cos(psi)    downward (NED z),

the gradient of the dynamic pressure p = rho g a e^{-k d} cos(psi): a_w = -grad(p) / rho.

Loads
-----
A strip s at body station x_s on the hull axis, of displaced volume V_s (its geometric
volume pi R^2 ds times the hull's ``buoyancy_scale``, as its buoyancy), at world position
p_s = p_0 + R_nb (x_s, 0, 0), carries in body axes (a_b = R_nb^T a_w at p_s)

    f_s = rho V_s [a_b,x, (1 + C_a) a_b,y, (1 + C_a) a_b,z]

- rho V_s a_w is the Froude-Krylov force: minus the integral of the incident pressure over
  the strip's surface, -int grad(p) dV. Summed over a closed submerged hull it is the
  exact linear Froude-Krylov force (Gauss's theorem); sampling a_w on the axis is exact
  for a circular section in a beam wave (grad(p) is harmonic in the section's plane: its
  mean over the disc is its value at the centre) and within 1 + (k R)^2 / 8 otherwise.
- C_a rho V_s a_w,normal is INCLUDED: the diffraction (added-mass) part of the inertia
  force on the strip in G.I. Taylor's long-wave form, the inertia term of Morison's
  equation (its other part, -C_a rho V_s times the body's own acceleration, is the
  vehicle's added mass M_A). C_a is the section's transverse added-mass coefficient,
  1 for a circle (strip theory; ``added_mass_coefficient``, 0 gives the pure
  Froude-Krylov force). Axially no diffraction term is applied (X_udot / (rho V) is
  about 3 % for the towing vehicle).

The wrench about the body origin is [F, sum_s (x_s, 0, 0) x f_s] = [F_x, F_y, F_z, 0,
-sum x_s f_s,z, sum x_s f_s,y]: a wave gives no roll moment about the axis of an
axisymmetric hull. A strip that pierces the calm surface (z = 0) carries its submerged
fraction (:func:`~tow_drake.vehicles.hull.submerged_fraction`, as its buoyancy) with the
decay of a strip at the surface, e^{-k max(d, 0)}.

Neglected: radiation damping and its memory (the waves the vehicle makes; its added mass
stays the infinite-frequency M_A of deep water), second-order wave drift forces, the
orbital velocity in the crossflow drag and the lift (the drag sees the current only), the
change of the wetted hull with the wave elevation (the free surface piercing: buoyancy
and the fractions above use the calm surface), the fins' wave loads and the diffraction
of the waves by the hull beyond Taylor's long-wave term (valid for k R << 1).

Evaluation
----------
The loads reduce to two complex sums, T_j = sum_s V_s x_s^j sum_i a_i omega_i^2
e^{-k_i d_s} e^{i psi_i(p_s)} (j = 0, 1): a_w summed over the strips (the force) and its
first moment along the hull (the moments). With the hull fully under the calm surface
d_s = z_0 - sin(theta) x_s and the phase are linear in x_s, so

    T_j = sum_i P_i sum_n (-q_i)^n / n! sum_s V_s x_s^(n + j),
    P_i = a_i omega_i^2 e^{-k_i z_0 + i (omega_i t + eps_i - k_i X_0)},
    q_i = k_i (R_31 + i (R_11 cos mu + R_21 sin mu)),

the strips entering through their volume moments once and for all: vectorised over the
components and the terms of the series, which is summed to 1e-16 of its bound (used while
max_i k_i max_s |x_s| <= :data:`SERIES_ARGUMENT_LIMIT`). Otherwise, and whenever a strip
pierces the surface, the sums are evaluated directly, vectorised over strips x
components (the definition; both agree to 1e-12 in ``tests/test_hull_wave_loads.py``).

The vehicle's wave response identified from such runs, its fast stand-in in a towed
system, is in :mod:`tow_drake.sea.vehicle_wave_response`.

Symbols
-------
==========  ==========================================================  ===========
symbol      meaning                                                     unit
==========  ==========================================================  ===========
a, omega    component amplitude, frequency                              m, rad/s
k, eps      wavenumber omega^2 / g, phase                               rad/m, rad
mu          travel direction from north toward east                     rad
d_s, x_s    strip depth (+down), body station (+forward)                m
V_s         strip displaced volume                                      m^3
C_a         transverse added-mass coefficient of a section              -
R_nb        body-to-NED rotation, entries R_ij (row i, column j)        -
==========  ==========================================================  ===========
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike
from pydrake.systems.framework import BasicVector, DiagramBuilder, LeafSystem

from tow_drake._validation import (
    require_instance,
    require_non_negative,
    require_positive,
)
from tow_drake.params import VehicleParams, WaterParams
from tow_drake.sea.waves import WaveField
from tow_drake.signals import NUM_RIGID_STATES
from tow_drake.vehicles.hull import HullModel, submerged_fraction
from tow_drake.vehicles.kinematics import rotation_matrix

__all__ = [
    "SERIES_ARGUMENT_LIMIT",
    "EncounteredElevation",
    "HullWaveLoads",
    "StripWaveLoads",
    "add_hull_wave_loads",
]

SERIES_ARGUMENT_LIMIT = 8.0
"""Largest k_max max|x_s| (-) at which the volume-moment series is used (its terms grow to
about e^8 / sqrt(2 pi 8) ~ 400 before they fall, costing under three digits)."""
_SERIES_TOLERANCE = 1e-16  # truncation of the series, relative to its bound


def _series_length(argument: float) -> int:
    """Number of terms of sum_n z^n / n! (z = ``argument`` >= 0) leaving a tail below 1e-16 e^-z."""
    term, count = 1.0, 0
    while True:
        count += 1
        term *= argument / count
        if count > argument and term / (1.0 - argument / (count + 1)) < _SERIES_TOLERANCE * (
            math.exp(-argument)
        ):
            return count + 1


class StripWaveLoads:
    """Froude-Krylov and Taylor inertia loads of a wave field on a hull's strips (no Drake).

    See the module docstring for the formulation.

    Parameters
    ----------
    wave_field : WaveField
        The waves; their direction mu is a world direction from north toward east (rad).
    vehicle : VehicleParams
        The vehicle whose scaled hull (:class:`~tow_drake.vehicles.hull.HullModel`) carries
        the loads.
    water : WaterParams, optional
        Sea water by default; its density (kg/m^3) scales the loads.
    added_mass_coefficient : float
        C_a, in [0, inf): the transverse added-mass coefficient of a section (1 for a
        circle; 0 for the Froude-Krylov force alone). Default 1.

    Attributes
    ----------
    hull : HullModel
    strip_volume : ndarray, shape (n,)
        V_s (m^3): displaced volume of each strip.
    uses_series : bool
        Whether the volume-moment series serves fully submerged states.
    """

    def __init__(
        self,
        wave_field: WaveField,
        vehicle: VehicleParams,
        water: WaterParams | None = None,
        *,
        added_mass_coefficient: float = 1.0,
    ) -> None:
        self.wave_field = require_instance("wave_field", wave_field, WaveField)
        vehicle = require_instance("vehicle", vehicle, VehicleParams)
        self.water = require_instance("water", water, WaterParams, default=True)
        self.density = require_positive("WaterParams.density", self.water.density, "kg/m^3")
        self.added_mass_coefficient = require_non_negative(
            "added_mass_coefficient", added_mass_coefficient, "(-)"
        )
        self.hull = HullModel.from_params(vehicle, self.water)
        self.station = np.ascontiguousarray(self.hull.station, dtype=float)
        self.strip_volume = self.hull.buoyancy_scale * self.hull.strip_volume
        self._first_moment_volume = self.strip_volume * self.station
        self._wavenumbers = np.asarray(wave_field.wavenumbers, dtype=float)
        self._frequencies = np.asarray(wave_field.frequencies, dtype=float)
        self._phases = np.asarray(wave_field.phases, dtype=float)
        self._acceleration_amplitudes = (
            np.asarray(wave_field.amplitudes, dtype=float) * self._frequencies**2
        )
        self._direction = np.array([math.cos(wave_field.direction), math.sin(wave_field.direction)])
        # body-axis factors of the inertia force: Froude-Krylov axially, (1 + C_a) normally
        normal = 1.0 + self.added_mass_coefficient
        self._inertia_factors = self.density * np.array([1.0, normal, normal])
        station_scale = float(np.max(np.abs(self.station)))
        self._station_reach = station_scale
        self._largest_radius = float(np.max(self.hull.radius))
        argument = float(np.max(self._wavenumbers, initial=0.0)) * station_scale
        self.uses_series = argument <= SERIES_ARGUMENT_LIMIT
        if self.uses_series:
            terms = _series_length(argument)
            scaled = self.station / station_scale
            powers = scaled[np.newaxis, :] ** np.arange(terms + 1)[:, np.newaxis]
            # sum_s V_s x_s^j (x_s / x_scale)^n, n = 0 .. terms - 1 (rows), j = 0, 1 (columns)
            self._moments = np.stack(
                [
                    powers[:-1] @ self.strip_volume,
                    station_scale * (powers[1:] @ self.strip_volume),
                ],
                axis=1,
            )
            # (k_i x_scale)^n / n!, components x terms
            factorials = np.cumprod(np.concatenate([[1.0], np.arange(1, terms)]))
            self._power_table = (
                np.multiply.outer(self._wavenumbers * station_scale, np.ones(terms))
                ** np.arange(terms)
                / factorials
            )
            self._series_exponents = np.arange(terms)

    @property
    def displaced_volume(self) -> float:
        """sum_s V_s (m^3)."""
        return float(np.sum(self.strip_volume))

    def _phase_at(self, time: float, along: float) -> np.ndarray:
        """omega_i t + eps_i - k_i X (rad) at horizontal coordinate X along mu (m)."""
        return self._frequencies * time + self._phases - self._wavenumbers * along

    def _sums_by_series(self, time: float, state: np.ndarray, rotation: np.ndarray):
        """(T_0, T_1) by the volume-moment series (the hull fully submerged).

        With c = R_31 + i (R_11 cos mu + R_21 sin mu) (|c| <= 1) common to all components,
        (-q_i x_s)^n = (-c)^n (k_i x_scale)^n (x_s / x_scale)^n, so T_j = sum_n (-c)^n
        (P K)_n M_jn with the constant table K_in = (k_i x_scale)^n / n! and moments M.
        """
        along = state[0] * self._direction[0] + state[1] * self._direction[1]
        heading_along = rotation[0, 0] * self._direction[0] + rotation[1, 0] * self._direction[1]
        phase = self._phase_at(time, along)
        weights = self._acceleration_amplitudes * np.exp(-self._wavenumbers * state[2])
        real = (weights * np.cos(phase)) @ self._power_table
        imaginary = (weights * np.sin(phase)) @ self._power_table
        powers = np.power(-complex(rotation[2, 0], heading_along), self._series_exponents)
        return ((real + 1j * imaginary) * powers) @ self._moments

    def _sums_directly(self, time: float, state: np.ndarray, rotation: np.ndarray):
        """(T_0, T_1) strip by strip (any state; strips piercing the surface weighted)."""
        positions = state[:3, np.newaxis] + rotation[:, :1] * self.station  # (3, n)
        depth = positions[2]
        volume = self.strip_volume
        first_moment = self._first_moment_volume
        if np.any(depth < self.hull.radius):
            fraction = submerged_fraction(depth, self.hull.radius)
            volume = volume * fraction
            first_moment = first_moment * fraction
            depth = np.maximum(depth, 0.0)
        along = self._direction @ positions[:2]
        decay = np.exp(np.multiply.outer(depth, -self._wavenumbers))
        phase = (self._frequencies * time + self._phases) - np.multiply.outer(
            along, self._wavenumbers
        )
        real = (decay * np.cos(phase)) @ self._acceleration_amplitudes
        imaginary = (decay * np.sin(phase)) @ self._acceleration_amplitudes
        return np.array(
            [
                volume @ real + 1j * (volume @ imaginary),
                first_moment @ real + 1j * (first_moment @ imaginary),
            ]
        )

    def _submerged(self, state: np.ndarray, rotation: np.ndarray) -> bool:
        """Whether every strip's section lies under the calm surface z = 0."""
        # the depth of the hull axis is linear along it: a bound first, the strips if needed
        if state[2] - abs(rotation[2, 0]) * self._station_reach >= self._largest_radius:
            return True
        return bool(np.all(state[2] + rotation[2, 0] * self.station >= self.hull.radius))

    def _sums(self, time: float, state: np.ndarray, rotation: np.ndarray, method: str):
        if method == "auto":
            method = "series" if self.uses_series and self._submerged(state, rotation) else "direct"
        elif method not in ("series", "direct"):
            raise ValueError(f"method must be 'auto', 'series' or 'direct', got {method!r}")
        elif method == "series" and not self.uses_series:
            raise ValueError(
                "the series does not serve this wave field: k_max max|x_s| exceeds "
                f"SERIES_ARGUMENT_LIMIT = {SERIES_ARGUMENT_LIMIT}"
            )
        if method == "series":
            return self._sums_by_series(time, state, rotation)
        return self._sums_directly(time, state, rotation)

    def wrench(self, time: float, state: ArrayLike, *, method: str = "auto") -> np.ndarray:
        """[X, Y, Z, K, M, N] (N, N m): body axes, about the body origin.

        Parameters
        ----------
        time : float
            t (s).
        state : array_like, shape (12,)
            The vehicle's [eta, nu] (:data:`~tow_drake.signals.VehicleState`); nu is not
            used.
        method : {"auto", "series", "direct"}
            How the sums (T_0, T_1) of the module docstring are evaluated. "auto": the
            series when it applies (hull submerged, short waves within
            :data:`SERIES_ARGUMENT_LIMIT`), else direct.

        Returns
        -------
        ndarray, shape (6,)
        """
        state = np.asarray(state, dtype=float)
        rotation = rotation_matrix(state[3], state[4], state[5])
        totals = self._sums(time, state, rotation, method)
        # world accelerations summed: -Im T along the travel direction, Re T downward; in
        # body axes by R^T, the travel direction's body components first
        along_body = rotation[0] * self._direction[0] + rotation[1] * self._direction[1]
        body = np.multiply.outer(along_body, -totals.imag) + np.multiply.outer(
            rotation[2], totals.real
        )  # (3, 2): the force sum and its first moment
        body *= self._inertia_factors[:, np.newaxis]
        return np.array([body[0, 0], body[1, 0], body[2, 0], 0.0, -body[2, 1], body[1, 1]])

    def elevation(self, time: float, x: float, y: float) -> float:
        """zeta (m, positive up) at world (x, y) (m) and time (s)."""
        return float(self.wave_field.elevation(time, x, y))


class HullWaveLoads(LeafSystem):
    """Wave loads on a vehicle's hull strips at their current positions (a Drake system).

    See the module docstring; the loads are :class:`StripWaveLoads`.

    .. pydrake_system::

        name: HullWaveLoads
        input_ports:
        - vehicle_state
        output_ports:
        - wave_wrench
        - elevation

    Ports
    -----
    vehicle_state : input, size 12
        The vehicle's ``state`` [eta, nu] (:data:`~tow_drake.signals.VehicleState`).
    wave_wrench : output, size 6
        [X, Y, Z, K, M, N] in body axes, about the body origin (N, N m): what
        ``MarineVehicle``'s ``wave_wrench`` input takes.
    elevation : output, size 1
        Wave elevation at the vehicle's origin (m, positive up): the encountered wave.

    Both outputs depend on time and ``vehicle_state`` (direct feedthrough); the vehicle's
    ``state`` output depends on its state only, so the loop is not algebraic.

    Parameters
    ----------
    loads : StripWaveLoads
        The strip loads of a wave field on the vehicle's hull, for example
        ``StripWaveLoads(wave_field, vehicle_params, water)``.
    """

    def __init__(self, loads: StripWaveLoads) -> None:
        super().__init__()
        self.loads = require_instance("loads", loads, StripWaveLoads)
        self._state_input = self.DeclareVectorInputPort("vehicle_state", NUM_RIGID_STATES)
        prerequisites = {
            self.time_ticket(),
            self.input_port_ticket(self._state_input.get_index()),
        }
        self.DeclareVectorOutputPort(
            "wave_wrench", 6, self._calc_wave_wrench, prerequisites_of_calc=prerequisites
        )
        self.DeclareVectorOutputPort(
            "elevation", 1, self._calc_elevation, prerequisites_of_calc=prerequisites
        )

    def _calc_wave_wrench(self, context, output: BasicVector) -> None:
        state = self._state_input.Eval(context)
        output.SetFromVector(self.loads.wrench(context.get_time(), state))

    def _calc_elevation(self, context, output: BasicVector) -> None:
        state = self._state_input.Eval(context)
        output.SetAtIndex(0, self.loads.elevation(context.get_time(), state[0], state[1]))


class EncounteredElevation(LeafSystem):
    """Wave elevation at a moving point: zeta(x, y, t) of a :class:`WaveField`.

    .. pydrake_system::

        name: EncounteredElevation
        input_ports:
        - position
        output_ports:
        - elevation

    ``position`` (3, m, world NED; z is not used); ``elevation`` (1, m, positive up), with
    direct feedthrough.
    """

    def __init__(self, wave_field: WaveField) -> None:
        super().__init__()
        self.wave_field = require_instance("wave_field", wave_field, WaveField)
        self._position_input = self.DeclareVectorInputPort("position", 3)
        self.DeclareVectorOutputPort(
            "elevation",
            1,
            self._calc_elevation,
            prerequisites_of_calc={
                self.time_ticket(),
                self.input_port_ticket(self._position_input.get_index()),
            },
        )

    def _calc_elevation(self, context, output: BasicVector) -> None:
        position = self._position_input.Eval(context)
        zeta = self.wave_field.elevation(context.get_time(), position[0], position[1])
        output.SetAtIndex(0, float(zeta))


def add_hull_wave_loads(
    builder: DiagramBuilder,
    vehicle_system,
    wave_field: WaveField,
    water: WaterParams | None = None,
    *,
    added_mass_coefficient: float = 1.0,
) -> HullWaveLoads:
    """Add :class:`HullWaveLoads` for ``vehicle_system`` and wire it both ways.

    ``vehicle_system.state`` -> ``vehicle_state``; ``wave_wrench`` ->
    ``vehicle_system.wave_wrench``. The system is named ``"<vehicle name>_wave_loads"``.

    Parameters
    ----------
    builder : DiagramBuilder
        Holds ``vehicle_system``.
    vehicle_system : MarineVehicle
        Built with ``wave_wrench_input=True``.
    wave_field : WaveField
    water : WaterParams, optional
        Default: the vehicle's own water.
    added_mass_coefficient : float
        C_a, see :class:`StripWaveLoads`.

    Returns
    -------
    HullWaveLoads

    Raises
    ------
    ValueError
        If the vehicle has no ``wave_wrench`` input.
    """
    if not vehicle_system.HasInputPort("wave_wrench"):
        raise ValueError(
            f"vehicle_system '{vehicle_system.get_name()}' has no wave_wrench input: build it "
            "with MarineVehicle(params, water, wave_wrench_input=True)"
        )
    water = vehicle_system.water if water is None else water
    loads = builder.AddNamedSystem(
        f"{vehicle_system.get_name()}_wave_loads",
        HullWaveLoads(
            StripWaveLoads(
                wave_field,
                vehicle_system.params,
                water,
                added_mass_coefficient=added_mass_coefficient,
            )
        ),
    )
    builder.Connect(vehicle_system.GetOutputPort("state"), loads.GetInputPort("vehicle_state"))
    builder.Connect(loads.GetOutputPort("wave_wrench"), vehicle_system.GetInputPort("wave_wrench"))
    return loads

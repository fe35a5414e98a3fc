"""Compiled equations of motion of the 6-DOF marine vehicle, one code for float and AutoDiffXd.

:class:`~tow_drake.vehicles.marine_vehicle.MarineVehicle` evaluates its time derivative
and outputs here. The derivative is split at the tow force, in which it is linear:

    nu' = nu'_free(x, v_c) + M^-1 J^T R^T F,        J = [I_3, -S(r_T)],

where ``nu'_free`` is everything else (hull drag and lift, weight and buoyancy, Coriolis
and Munk terms, thrust) and F the tow force (world NED, N) at the tow point r_T (body).
The tow point's world acceleration is then ``a_free + W F`` with the mobility
``W = R J M^-1 J^T R^T`` (1/kg) and ``a_free`` its acceleration at F = 0.

Kernels (``numba.njit``, fastmath without NaN/inf assumptions) fill output arrays:

- :func:`free_dynamics_kernel`: x -> the ``FREE_SIZE`` buffer laid out below;
- :func:`derivative_from_free`: buffer, tow force, actuator commands -> x';
- :func:`mobility_from_free`: buffer -> [W (row-major, 9), a_free (3)];
- :func:`tow_point_kernel`: x -> tow point position and velocity (world);
- :func:`add_body_wrench`: adds an external body-frame wrench (a wave load) to the buffer's
  nu'_free and a_free, so that the derivative and the tow-point mobility both see it.

Float arrays run them compiled; object arrays (AutoDiffXd, for Drake's ``Linearize``) run
the same code uncompiled (the ``py_func`` code objects with their helpers rebound,
:func:`~tow_drake._compiled.generic_twins`), so both scalar types share one
formulation.

Buffer layout (``FREE_*`` offsets)
----------------------------------
[0:6] eta' (m/s, rad/s); [6:12] nu'_free (m/s^2, rad/s^2); [12:21] R_nb row-major;
[21:24] tow point position, [24:27] its velocity (world NED, m, m/s); [27:30] a_free, the
tow point's acceleration at zero tow force (world NED, m/s^2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from tow_drake._compiled import FASTMATH, generic_twins
from tow_drake.params import VehicleParams, WaterParams
from tow_drake.vehicles.hull import (
    HullModel,
    coriolis_add,
    hydrodynamic_kernel,
    restoring_kernel,
    section_fraction,
)
from tow_drake.vehicles.kinematics import (
    euler_rate_into,
    rotation_into,
    skew,
)

__all__ = [
    "FREE_ACCELERATION",
    "FREE_NU_DOT",
    "FREE_ROTATION",
    "FREE_SIZE",
    "FREE_TOW_POINT",
    "MOBILITY_SIZE",
    "VehicleDynamics",
    "add_body_wrench",
    "derivative_from_free",
    "free_dynamics_kernel",
    "mobility_from_free",
    "tow_point_kernel",
]

NUM_RIGID = 12  # eta (6) and nu (6), as tow_drake.signals.NUM_RIGID_STATES
FREE_NU_DOT = 6
FREE_ROTATION = 12
FREE_TOW_POINT = 21
FREE_ACCELERATION = 27
FREE_SIZE = 30
MOBILITY_SIZE = 12

# layout of VehicleDynamics.coefficients after the hull's 7 force constants
_WEIGHT, _CENTER_OF_MASS, _TOW_POINT, _HAS_PROPELLER = 7, 8, 11, 14


@numba.njit(cache=True, fastmath=FASTMATH)
def _tow_point_into(
    x: np.ndarray, rotation: np.ndarray, tow_point: np.ndarray, out: np.ndarray
) -> None:  # pragma: no cover - compiled
    """``out`` (6,) = world position (m) and velocity (m/s) of the tow point r_T (body)."""
    rx, ry, rz = tow_point[0], tow_point[1], tow_point[2]
    p, q, r = x[9], x[10], x[11]
    # body velocity of the tow point: v + omega x r_T
    bx = x[6] + q * rz - r * ry
    by = x[7] + r * rx - p * rz
    bz = x[8] + p * ry - q * rx
    for i in range(3):
        out[i] = x[i] + rotation[i, 0] * rx + rotation[i, 1] * ry + rotation[i, 2] * rz
        out[3 + i] = rotation[i, 0] * bx + rotation[i, 1] * by + rotation[i, 2] * bz


@numba.njit(cache=True, fastmath=FASTMATH)
def tow_point_kernel(
    x: np.ndarray, tow_point: np.ndarray, out: np.ndarray
) -> None:  # pragma: no cover - compiled
    """``out`` (6,) = the tow point's world position (m) and velocity (m/s) for state x."""
    rotation = np.empty((3, 3), out.dtype)
    rotation_into(x[3], x[4], x[5], rotation)
    _tow_point_into(x, rotation, tow_point, out)


@numba.njit(cache=True, fastmath=FASTMATH)
def free_dynamics_kernel(
    x: np.ndarray,
    current: np.ndarray,
    strips: np.ndarray,
    coefficients: np.ndarray,
    mass_matrices: np.ndarray,
    out: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Fill ``out`` (``FREE_SIZE``,) with the state-dependent part of the derivative.

    Parameters
    ----------
    x : ndarray
        State [eta, nu, actuators] (m, rad, m/s, rad/s, N, rad).
    current : ndarray, shape (3,)
        Current velocity, world NED (m/s).
    strips : ndarray, shape (4, n)
        :meth:`~tow_drake.vehicles.hull.HullModel.strip_table`.
    coefficients : ndarray, shape (15,)
        :attr:`VehicleDynamics.coefficients`.
    mass_matrices : ndarray, shape (3, 6, 6)
        M_RB, M_A and (M_RB + M_A)^-1.
    out : ndarray, shape (FREE_SIZE,)
        The buffer of the module docstring.
    """
    scalar = out.dtype  # float64 compiled; object (AutoDiffXd) in the generic path
    rotation = np.empty((3, 3), scalar)
    rates = np.empty((3, 3), scalar)
    rotation_into(x[3], x[4], x[5], rotation)
    euler_rate_into(x[3], x[4], rates)
    nu = x[6:12]
    current_body = np.empty(3, scalar)
    for i in range(3):
        out[i] = rotation[i, 0] * x[6] + rotation[i, 1] * x[7] + rotation[i, 2] * x[8]
        out[3 + i] = rates[i, 0] * x[9] + rates[i, 1] * x[10] + rates[i, 2] * x[11]
        current_body[i] = (
            rotation[0, i] * current[0] + rotation[1, i] * current[1] + rotation[2, i] * current[2]
        )
    nu_r = np.empty(6, scalar)
    for i in range(3):
        nu_r[i] = x[6 + i] - current_body[i]
        nu_r[3 + i] = x[9 + i]
    if coefficients[_HAS_PROPELLER] > 0.5:
        thrust, rudder, plane = x[NUM_RIGID], x[NUM_RIGID + 1], x[NUM_RIGID + 2]
    else:
        thrust, rudder, plane = 0.0 * x[NUM_RIGID], x[NUM_RIGID], x[NUM_RIGID + 1]
    rhs = np.empty(6, scalar)
    restoring = np.empty(6, scalar)
    hydrodynamic_kernel(nu_r, rudder, plane, strips, coefficients[:7], rhs)
    restoring_kernel(
        rotation,
        x[2],
        strips,
        coefficients[_WEIGHT],
        coefficients[_CENTER_OF_MASS : _CENTER_OF_MASS + 3],
        restoring,
    )
    added_mass = mass_matrices[1]
    # d/dt (R^T v_c) = v_c,body x omega: the added mass's share of the current's frame
    cx = current_body[1] * x[11] - current_body[2] * x[10]
    cy = current_body[2] * x[9] - current_body[0] * x[11]
    cz = current_body[0] * x[10] - current_body[1] * x[9]
    for i in range(6):
        rhs[i] += restoring[i] + added_mass[i, 0] * cx + added_mass[i, 1] * cy
        rhs[i] += added_mass[i, 2] * cz
    coriolis_add(mass_matrices[0], nu, -1.0, rhs)
    coriolis_add(added_mass, nu_r, -1.0, rhs)
    rhs[0] += thrust
    inverse = mass_matrices[2]
    for i in range(6):
        acc = inverse[i, 0] * rhs[0]
        for j in range(1, 6):
            acc += inverse[i, j] * rhs[j]
        out[FREE_NU_DOT + i] = acc
    for i in range(3):
        for j in range(3):
            out[FREE_ROTATION + 3 * i + j] = rotation[i, j]
    tow_point = coefficients[_TOW_POINT : _TOW_POINT + 3]
    _tow_point_into(x, rotation, tow_point, out[FREE_TOW_POINT : FREE_TOW_POINT + 6])
    # a_T = R [(v' + w' x r_T) + w x (v + w x r_T)] at zero tow force
    rx, ry, rz = tow_point[0], tow_point[1], tow_point[2]
    p, q, r = x[9], x[10], x[11]
    bx = x[6] + q * rz - r * ry
    by = x[7] + r * rx - p * rz
    bz = x[8] + p * ry - q * rx
    dp, dq, dr = out[FREE_NU_DOT + 3], out[FREE_NU_DOT + 4], out[FREE_NU_DOT + 5]
    ax = out[FREE_NU_DOT] + dq * rz - dr * ry + q * bz - r * by
    ay = out[FREE_NU_DOT + 1] + dr * rx - dp * rz + r * bx - p * bz
    az = out[FREE_NU_DOT + 2] + dp * ry - dq * rx + p * by - q * bx
    for i in range(3):
        out[FREE_ACCELERATION + i] = rotation[i, 0] * ax + rotation[i, 1] * ay + rotation[i, 2] * az


@numba.njit(cache=True, fastmath=FASTMATH)
def derivative_from_free(
    free: np.ndarray,
    x: np.ndarray,
    command: np.ndarray,
    tow_force: np.ndarray,
    tow_map: np.ndarray,
    actuator_table: np.ndarray,
    out: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """``out`` = x' from the free-dynamics buffer, the tow force and the actuator commands.

    Parameters
    ----------
    free : ndarray, shape (FREE_SIZE,)
        From :func:`free_dynamics_kernel` at the same state.
    x : ndarray
        The state.
    command : ndarray, shape (num_actuators,)
        Actuator commands (N, rad).
    tow_force : ndarray, shape (3,)
        Force at the tow point, world NED (N).
    tow_map : ndarray, shape (6, 3)
        M^-1 J^T: body tow force to nu' (1/kg, 1/(kg m)).
    actuator_table : ndarray, shape (4, num_actuators)
        Command limits low and high, time constants (s), rate limits (N/s, rad/s).
    out : ndarray
        x', the size of x.
    """
    r = free[FREE_ROTATION : FREE_ROTATION + 9]
    f0 = r[0] * tow_force[0] + r[3] * tow_force[1] + r[6] * tow_force[2]
    f1 = r[1] * tow_force[0] + r[4] * tow_force[1] + r[7] * tow_force[2]
    f2 = r[2] * tow_force[0] + r[5] * tow_force[1] + r[8] * tow_force[2]
    for i in range(6):
        out[i] = free[i]
        out[6 + i] = free[FREE_NU_DOT + i] + (
            tow_map[i, 0] * f0 + tow_map[i, 1] * f1 + tow_map[i, 2] * f2
        )
    for k in range(actuator_table.shape[1]):
        target = min(max(command[k], actuator_table[0, k]), actuator_table[1, k])
        rate = (target - x[NUM_RIGID + k]) / actuator_table[2, k]
        limit = actuator_table[3, k]
        out[NUM_RIGID + k] = min(max(rate, -limit), limit)


@numba.njit(cache=True, fastmath=FASTMATH)
def mobility_from_free(
    free: np.ndarray, mobility_body: np.ndarray, out: np.ndarray
) -> None:  # pragma: no cover - compiled
    """``out`` (12,) = [W = R (J M^-1 J^T) R^T row-major (1/kg), a_free (m/s^2)]."""
    r = free[FREE_ROTATION : FREE_ROTATION + 9]
    for i in range(3):
        for j in range(3):
            acc = 0.0 * r[0]
            for k in range(3):
                row = mobility_body[k, 0] * r[3 * j] + mobility_body[k, 1] * r[3 * j + 1]
                row += mobility_body[k, 2] * r[3 * j + 2]
                acc += r[3 * i + k] * row
            out[3 * i + j] = acc
    for i in range(3):
        out[9 + i] = free[FREE_ACCELERATION + i]


@numba.njit(cache=True, fastmath=FASTMATH)
def add_body_wrench(
    free: np.ndarray, wrench: np.ndarray, inverse_mass: np.ndarray, tow_point: np.ndarray
) -> None:  # pragma: no cover - compiled
    """Add a body-frame wrench to a :func:`free_dynamics_kernel` buffer, in place.

    The wrench w = [X, Y, Z, K, M, N] (N, N m, about the body origin) is one more term of
    the generalized forces, so nu'_free gains M^-1 w and the tow point's free acceleration
    a_free gains R (dv' + dw' x r_T) with [dv', dw'] = M^-1 w (the velocity-dependent part
    of a_free does not change).

    Parameters
    ----------
    free : ndarray, shape (FREE_SIZE,)
        The buffer, updated.
    wrench : ndarray, shape (6,)
        [X, Y, Z, K, M, N] in body axes (N, N m).
    inverse_mass : ndarray, shape (6, 6)
        (M_RB + M_A)^-1.
    tow_point : ndarray, shape (3,)
        r_T, body axes (m).
    """
    change = np.empty(6, free.dtype)
    for i in range(6):
        acc = inverse_mass[i, 0] * wrench[0]
        for j in range(1, 6):
            acc += inverse_mass[i, j] * wrench[j]
        change[i] = acc
        free[FREE_NU_DOT + i] += acc
    rx, ry, rz = tow_point[0], tow_point[1], tow_point[2]
    ax = change[0] + change[4] * rz - change[5] * ry
    ay = change[1] + change[5] * rx - change[3] * rz
    az = change[2] + change[3] * ry - change[4] * rx
    for i in range(3):
        row = FREE_ROTATION + 3 * i
        free[FREE_ACCELERATION + i] += free[row] * ax + free[row + 1] * ay + free[row + 2] * az


_GENERIC = generic_twins(
    (
        rotation_into,
        euler_rate_into,
        hydrodynamic_kernel,
        section_fraction,
        restoring_kernel,
        coriolis_add,
        _tow_point_into,
        tow_point_kernel,
        free_dynamics_kernel,
        derivative_from_free,
        mobility_from_free,
        add_body_wrench,
    )
)


def _is_float(array: object) -> bool:
    return type(array) is np.ndarray and array.dtype == np.float64


def rigid_body_mass_matrix(params: VehicleParams) -> np.ndarray:
    """M_RB about the body origin (Fossen 2021, eq. 3.44), from the inertia about the CG.

    Units kg, kg m and kg m^2 in the blocks [[m I, -m S(r_g)], [m S(r_g), I_O]].
    """
    m = params.mass
    S = skew(np.asarray(params.center_of_mass, dtype=float))
    inertia_origin = np.diag(params.inertia) - m * S @ S
    return np.block([[m * np.eye(3), -m * S], [m * S, inertia_origin]])


@dataclass(frozen=True, eq=False)
class VehicleDynamics:
    """The constant tables of one vehicle's kernels, and float/AutoDiff dispatch.

    Build it with :meth:`from_params`. Float arrays (contiguous float64) go to the
    compiled kernels; anything else (object arrays of AutoDiffXd) to their uncompiled
    twins.

    Attributes
    ----------
    strips : ndarray, shape (4, n)
        :meth:`~tow_drake.vehicles.hull.HullModel.strip_table`.
    coefficients : ndarray, shape (15,)
        The hull's 7 force constants (:meth:`HullModel.force_coefficients`), weight m g (N),
        r_g (3, m), r_T (3, m), 1.0 with a propeller else 0.0.
    mass_matrices : ndarray, shape (3, 6, 6)
        M_RB, M_A and M^-1 = (M_RB + M_A)^-1.
    tow_map : ndarray, shape (6, 3)
        M^-1 J^T, J = [I_3, -S(r_T)]: nu' per unit body tow force.
    mobility_body : ndarray, shape (3, 3)
        J M^-1 J^T: the tow point's inverse effective mass in body axes (1/kg).
    actuator_table : ndarray, shape (4, num_actuators)
        Command low and high limits, time constants (s) and rate limits of the actuators.
    """

    strips: np.ndarray
    coefficients: np.ndarray
    mass_matrices: np.ndarray
    tow_map: np.ndarray
    mobility_body: np.ndarray
    actuator_table: np.ndarray

    @classmethod
    def from_params(
        cls, params: VehicleParams, water: WaterParams, hull: HullModel | None = None
    ) -> VehicleDynamics:
        """The tables for ``params`` in ``water`` (``hull`` defaults to its scaled hull)."""
        hull = HullModel.from_params(params, water) if hull is None else hull
        rigid = rigid_body_mass_matrix(params)
        inverse = np.linalg.inv(rigid + hull.added_mass)
        tow_point = np.asarray(params.tow_point, dtype=float)
        jacobian = np.hstack([np.eye(3), -skew(tow_point)])
        tow_map = inverse @ jacobian.T
        mobility = jacobian @ tow_map
        actuators = params.actuators
        low = [-actuators.max_fin_angle] * 2
        high = [actuators.max_fin_angle] * 2
        time_constants = [actuators.fin_time_constant] * 2
        rate_limits = [actuators.max_fin_rate] * 2
        if actuators.has_propeller:
            low = [-actuators.max_reverse_thrust, *low]
            high = [actuators.max_thrust, *high]
            time_constants = [actuators.thrust_time_constant, *time_constants]
            rate_limits = [np.inf, *rate_limits]
        coefficients = np.concatenate(
            [
                hull.force_coefficients(),
                [params.mass * water.gravity],
                np.asarray(params.center_of_mass, dtype=float),
                tow_point,
                [1.0 if actuators.has_propeller else 0.0],
            ]
        )
        return cls(
            strips=hull.strip_table(water),
            coefficients=coefficients,
            mass_matrices=np.ascontiguousarray(np.stack([rigid, hull.added_mass, inverse])),
            tow_map=np.ascontiguousarray(tow_map),
            mobility_body=np.ascontiguousarray(0.5 * (mobility + mobility.T)),
            actuator_table=np.array([low, high, time_constants, rate_limits], dtype=float),
        )

    @property
    def num_states(self) -> int:
        """12 rigid-body states plus one per actuator."""
        return NUM_RIGID + self.actuator_table.shape[1]

    def free_dynamics(self, x, current, out: np.ndarray | None = None) -> np.ndarray:
        """The ``FREE_SIZE`` buffer for state ``x`` and current (world NED, m/s).

        Raises RuntimeError for a float state at the Euler-angle singularity
        (|cos theta| < 1e-6).
        """
        if _is_float(x) and _is_float(current):
            if abs(math.cos(x[4])) < 1e-6:
                raise RuntimeError(
                    f"pitch theta = {np.degrees(x[4]):.3f} deg reached the Euler-angle "
                    "singularity (+-90 deg)"
                )
            out = np.empty(FREE_SIZE) if out is None else out
            free_dynamics_kernel(
                x, current, self.strips, self.coefficients, self.mass_matrices, out
            )
            return out
        out = np.empty(FREE_SIZE, dtype=object) if out is None else out
        _GENERIC["free_dynamics_kernel"](
            np.asarray(x), np.asarray(current), self.strips, self.coefficients,
            self.mass_matrices, out,
        )  # fmt: skip
        return out

    def add_body_wrench(self, free, wrench) -> np.ndarray:
        """Add a body-frame wrench (N, N m, about the origin) to a :meth:`free_dynamics` buffer.

        See :func:`add_body_wrench`; ``free`` is updated in place and returned.
        """
        tow_point = self.coefficients[_TOW_POINT : _TOW_POINT + 3]
        inverse = self.mass_matrices[2]
        if _is_float(free) and _is_float(wrench):
            add_body_wrench(free, wrench, inverse, tow_point)
        else:
            _GENERIC["add_body_wrench"](free, np.asarray(wrench), inverse, tow_point)
        return free

    def derivative_from_free(self, free, x, command, tow_force, out=None) -> np.ndarray:
        """x' from a :meth:`free_dynamics` buffer, the actuator commands and the tow force (N)."""
        if _is_float(free) and _is_float(x) and _is_float(command) and _is_float(tow_force):
            out = np.empty(x.size) if out is None else out
            derivative_from_free(
                free, x, command, tow_force, self.tow_map, self.actuator_table, out
            )
            return out
        out = np.empty(len(x), dtype=object) if out is None else out
        _GENERIC["derivative_from_free"](
            free, np.asarray(x), np.asarray(command), np.asarray(tow_force), self.tow_map,
            self.actuator_table, out,
        )  # fmt: skip
        return out

    def derivative(self, x, command, tow_force, current) -> np.ndarray:
        """x' for state x, actuator commands, tow force (world, N) and current (world, m/s)."""
        x = _as_vector(x)
        free = self.free_dynamics(x, _as_vector(current))
        return self.derivative_from_free(free, x, _as_vector(command), _as_vector(tow_force))

    def mobility(self, free, out: np.ndarray | None = None) -> np.ndarray:
        """[W row-major (1/kg), a_free (m/s^2)] (12,) from a :meth:`free_dynamics` buffer."""
        if _is_float(free):
            out = np.empty(MOBILITY_SIZE) if out is None else out
            mobility_from_free(free, self.mobility_body, out)
            return out
        out = np.empty(MOBILITY_SIZE, dtype=object) if out is None else out
        _GENERIC["mobility_from_free"](free, self.mobility_body, out)
        return out

    def tow_point_kinematics(self, x, out: np.ndarray | None = None) -> np.ndarray:
        """World position (m) and velocity (m/s) of the tow point, NED, for state x."""
        x = _as_vector(x)
        tow_point = self.coefficients[_TOW_POINT : _TOW_POINT + 3]
        if _is_float(x):
            out = np.empty(6) if out is None else out
            tow_point_kernel(x, tow_point, out)
            return out
        out = np.empty(6, dtype=object) if out is None else out
        _GENERIC["tow_point_kernel"](x, tow_point, out)
        return out


def _as_vector(values) -> np.ndarray:
    """A contiguous float64 array if ``values`` are all floats, else an object array."""
    array = np.asarray(values)
    if array.dtype == object:
        return array
    return np.ascontiguousarray(array, dtype=float)

"""Approximate inverse models of the NN adaptive controller's pitch and yaw channels.

The model (f_hat, g_hat) of :class:`~tow_drake.control.NnAdaptiveController`'s dynamic
inversion, x'' = f_hat(state) + g_hat(state) delta per channel.

Built once, at construction, from the NOMINAL ``VehicleParams`` and ``WaterParams`` the
controller is given (never the plant system): a ``MarineVehicle`` of the nominal
parameters is trimmed (a vehicle with a propeller: ``trim_straight_run`` at the design
speed U and depth; a towfish: level at U with its fins at zero, and an optional steady tow
force) and its q' and r' are differentiated there by AutoDiff
(:mod:`tow_drake.vehicles.dynamics`). What is kept:

    f_hat_pitch = c_q + d q'/d(u, w, q, theta) . (u - u_0, w - w_0, q, theta - theta_0)
    f_hat_yaw   = c_r + d r'/d(v, r, phi, p) . (v, r, phi, p)
    g_hat       = (d x''/d delta) max(u, u_0/4)^2 / u_0^2         (fin lift grows with u^2)

with c chosen so that the inverse returns the trim deflection at the design point. What
is neglected: the nonlinear (quadratic crossflow) damping, the speed dependence of f,
the cross-coupling of the channels (other than through the states kept), the Euler-rate
coupling, the actuator lag (hedged only where it saturates), the change of buoyancy near
the surface and any tow force other than the design one. All of these are the network's
Delta. The model is a pure function of the vehicle state, float or AutoDiffXd.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.autodiffutils import ExtractGradient, ExtractValue, InitializeAutoDiff

from tow_drake.params import VehicleParams, WaterParams

__all__ = ["ChannelModel", "design_models"]


@dataclass(frozen=True, eq=False)
class ChannelModel:
    """The affine model x'' = f_hat(state) + g_hat(u) delta of one channel.

    f_hat = constant + gradient . (state[indices] - design[indices]);
    g_hat = control * max(u, u_0/4)^2 / u_0^2.

    Attributes
    ----------
    name : str
        "pitch" or "yaw".
    indices : tuple of int
        Indices into the 12-vector ``VehicleState`` of the states kept.
    design : ndarray, shape (12,)
        The design point's vehicle state (m, rad, m/s, rad/s).
    gradient : ndarray
        d x'' / d state[indices] (SI).
    constant : float
        c (rad/s^2): x'' at the design point with the fin at zero.
    control : float
        d x'' / d delta at the design speed (rad/s^2 per rad).
    trim_deflection : float
        -c / control: the fin the inverse gives at the design point (rad); the trim
        deflection of a vehicle with a propeller.
    speed : float
        u_0, the design surge velocity U cos(theta_0) (m/s).
    """

    name: str
    indices: tuple[int, ...]
    design: np.ndarray
    gradient: np.ndarray
    constant: float
    control: float
    trim_deflection: float
    speed: float

    def f_hat(self, state) -> object:
        """f_hat (rad/s^2) for a 12-vector vehicle state (float or AutoDiffXd)."""
        value = self.constant
        for index, slope in zip(self.indices, self.gradient, strict=True):
            value = value + slope * (state[index] - self.design[index])
        return value

    def g_hat(self, state) -> object:
        """g_hat (rad/s^2 per rad) for a 12-vector vehicle state (float or AutoDiffXd)."""
        u = state[6]
        floor = 0.25 * self.speed
        squared = u * u if u > floor else floor * floor + 0.0 * u
        return self.control * squared / (self.speed * self.speed)


_PITCH_KEEP = (6, 8, 10, 4)  # u, w, q, theta
_YAW_KEEP = (7, 11, 3, 9)  # v, r, phi, p


def design_models(
    params: VehicleParams,
    water: WaterParams,
    speed: float,
    depth: float,
    tow_force=None,
) -> tuple[ChannelModel, ChannelModel, float]:
    """The pitch and yaw models of the nominal vehicle, and its trim thrust (N).

    Parameters
    ----------
    params, water : VehicleParams, WaterParams
        The nominal vehicle and water (not the plant's, necessarily).
    speed : float
        Design speed U (m/s).
    depth : float
        Design depth (m): where a vehicle with a propeller is trimmed.
    tow_force : array_like, shape (3,), optional
        A steady tow force at the tow point (world NED, N) included in the model.

    Returns
    -------
    pitch, yaw : ChannelModel
    thrust : float
        Trim thrust at U (N); 0 without a propeller.
    """
    from tow_drake.vehicles import MarineVehicle, trim_straight_run  # construction only

    vehicle = MarineVehicle(params, water)
    if vehicle.has_propeller:
        trim = trim_straight_run(vehicle, speed, depth)
        eta, nu, actuators = trim.eta, trim.nu, trim.command
        thrust = trim.thrust
    else:
        eta = np.array([0.0, 0.0, depth, 0.0, 0.0, 0.0])
        nu = np.array([speed, 0.0, 0.0, 0.0, 0.0, 0.0])
        actuators = np.zeros(vehicle.num_actuators)
        thrust = 0.0
    x0 = np.concatenate([eta, nu, actuators])
    force = np.zeros(3) if tow_force is None else np.asarray(tow_force, dtype=float)
    x_ad = InitializeAutoDiff(x0).ravel()
    derivative = vehicle.state_derivative(
        x_ad, np.zeros(vehicle.num_actuators), force, np.asarray(water.current, dtype=float)
    )
    values = ExtractValue(derivative).ravel()
    jacobian = ExtractGradient(derivative)
    offset = 12 + (1 if vehicle.has_propeller else 0)  # rudder, then stern plane / elevator
    design = x0[:12].copy()
    models = []
    for name, row, keep, fin in (
        ("pitch", 10, _PITCH_KEEP, offset + 1),
        ("yaw", 11, _YAW_KEEP, offset),
    ):
        control = float(jacobian[row, fin])
        constant = float(values[row]) - control * float(x0[fin])
        models.append(
            ChannelModel(
                name=name,
                indices=keep,
                design=design,
                gradient=np.array([jacobian[row, i] for i in keep]),
                constant=constant,
                control=control,
                trim_deflection=-constant / control,
                speed=float(nu[0]),
            )
        )
    return models[0], models[1], float(thrust)

"""A towing ship in a seaway: its tow point on a lever arm, and its identified wave response.

Tow point
---------
The ship's calm-water reference point O (its centre of gravity; a
:class:`~tow_drake.vehicles.prescribed_track.PrescribedTrack` moves it along the ship's
track: position p_O, level, heading psi, turn rate psi') heaves by zeta_3 (+down) and the
hull rolls and pitches about it by phi and theta. The tow point T at the body-axis lever
arm r from O (forward, starboard, down) is then

    p_T = p_O + [0, 0, zeta_3] + R(phi, theta, psi) r,
    v_T = v_O + [0, 0, zeta_3'] + omega x (R(phi, theta, psi) r),
    omega = psi' e_z + theta' R_z(psi) e_y + phi' R_z(psi) R_y(theta) e_x,

with R = R_z(psi) R_y(theta) R_x(phi) (body to NED, Fossen 2021 eq. 2.18), v_O = R_z(psi)
[u, v, w] the reference point's velocity and omega the hull's angular velocity in world
axes for the Euler-angle rates (phi', theta', psi'). The heading and turn rate come from
the ship's ``ship_state``, the heave, roll and pitch and their rates from its
``wave_motion``.

Wave response as a continuous system
------------------------------------
:func:`identify_ship_motion` identifies the discrete model wave loads -> [zeta_3, phi,
theta] from a sampled record (:func:`tow_drake.sysid.ssest`, with feedthrough: the
first-order-hold structure of a smooth input sampled). :func:`wave_motion_system` turns it
into the continuous model whose first-order-hold discretisation it is
(:meth:`~tow_drake.sysid.StateSpaceModel.to_continuous`), x' = A_c x + B_c u,
y = C x + D_c u, and outputs y and y' = C (A_c x + B_c u): the ``wave_motion`` layout,
smooth in time, with no held steps for a cable to feel.

Symbols
-------
===============  ==================================================  ==========
p_O, v_O         reference point position and velocity, world NED   m, m/s
psi, psi'        heading and turn rate of the calm-water reference   rad, rad/s
u, v, w          reference point velocity, body axes of the level    m/s
                 reference (``ship_state``)
zeta_3, zeta_3'  heave (+down) and its rate                          m, m/s
phi, theta       roll (+starboard down) and pitch (+bow up)          rad
phi', theta'     their rates                                         rad/s
r                tow point lever arm from O, body axes               m
R                body-to-NED rotation R_z(psi) R_y(theta) R_x(phi)   -
omega            hull angular velocity, world axes                   rad/s
p_T, v_T         tow point position and velocity, world NED          m, m/s
===============  ==================================================  ==========
"""

import dataclasses
import math

import numba
import numpy as np
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.primitives import LinearSystem
from pydrake.systems.scalar_conversion import TemplateSystem

from tow_drake import sysid
from tow_drake._compiled import FASTMATH, generic_twins
from tow_drake._validation import require_finite, require_instance, require_positive, require_vector
from tow_drake.params import WaterParams
from tow_drake.sea.ship_in_waves import (
    NOISE_FRACTION,
    SAMPLE_PERIOD,
    add_heave_roll_pitch_in_waves,
)
from tow_drake.sea.ship_roll import ShipParams, ship_and_water
from tow_drake.sea.ship_wave_loads import WaveLoads
from tow_drake.sea.waves import IrregularSeaParams, WaveField
from tow_drake.signals import NUM_RIGID_STATES, VehicleState
from tow_drake.vehicles.kinematics import rotation_into

__all__ = [
    "IDENTIFICATION_DIRECTION",
    "IDENTIFICATION_DURATION",
    "SHIP_MOTION_ORDER",
    "WAVE_MOTION_SIZE",
    "ShipTowPoint",
    "ShipTowPoint_",
    "center_of_gravity_depth",
    "identify_ship_motion",
    "sample_ship_motion_record",
    "wave_motion_system",
]

WAVE_MOTION_SIZE = 6  # heave (m), roll, pitch (rad), then their rates
SHIP_MOTION_ORDER = 6  # three second-order modes: heave, roll, pitch
IDENTIFICATION_DURATION = 2400.0  # s: 1200 s to estimate on, 1200 s to validate on
# bow-quartering waves (travelling aft and to starboard) load heave, roll and pitch at once:
# a beam sea leaves the pitch moment at zero, a head sea the roll moment
IDENTIFICATION_DIRECTION = 3.0 * math.pi / 4.0  # rad


def center_of_gravity_depth(ship: ShipParams | None = None) -> float:
    """Depth of the ship's centre of gravity in calm water, d - KG (m, NED; < 0 above water).

    The reference point about which :class:`~tow_drake.sea.ship_roll.ShipHeaveRollPitch`
    heaves, rolls and pitches: -3.008 m for the thesis LNG carrier (KG 12.329 m, draft
    9.321 m).
    """
    ship, _ = ship_and_water(ship, None)
    return ship.draft - ship.vertical_center_of_gravity


# entries of the ship_state (VehicleState) that the tow point reads
_NORTH, _EAST, _DEPTH, _HEADING, _SURGE, _SWAY, _HEAVE_VELOCITY, _TURN_RATE = (
    VehicleState.get_fields().index(name) for name in ("x", "y", "z", "psi", "u", "v", "w", "r")
)


@numba.njit(cache=True, fastmath=FASTMATH)
def tow_point_kinematics_into(
    ship_state, wave_motion, lever_arm, rotation, out
) -> None:  # pragma: no cover - compiled
    """``out`` (6) = [p_T (m), v_T (m/s)], world NED, by the module docstring's formulas.

    ``ship_state`` (12, :data:`~tow_drake.signals.VehicleState` of the level reference),
    ``wave_motion`` (6: heave m, roll rad, pitch rad, then their rates), ``lever_arm`` r
    (3, m, body axes); ``rotation`` (3, 3) is scratch, left holding R(phi, theta, psi).
    Compiled for float; :data:`_GENERIC` runs the same code on object arrays.
    """
    heave, roll, pitch = wave_motion[0], wave_motion[1], wave_motion[2]
    heave_rate, roll_rate, pitch_rate = wave_motion[3], wave_motion[4], wave_motion[5]
    psi = ship_state[_HEADING]
    rotation_into(roll, pitch, psi, rotation)
    # R r, the lever arm in world axes
    arm_x = (
        rotation[0, 0] * lever_arm[0]
        + rotation[0, 1] * lever_arm[1]
        + rotation[0, 2] * lever_arm[2]
    )
    arm_y = (
        rotation[1, 0] * lever_arm[0]
        + rotation[1, 1] * lever_arm[1]
        + rotation[1, 2] * lever_arm[2]
    )
    arm_z = (
        rotation[2, 0] * lever_arm[0]
        + rotation[2, 1] * lever_arm[1]
        + rotation[2, 2] * lever_arm[2]
    )
    cos_psi, sin_psi = np.cos(psi), np.sin(psi)
    cos_theta, sin_theta = np.cos(pitch), np.sin(pitch)
    # omega = psi' e_z + theta' R_z(psi) e_y + phi' R_z(psi) R_y(theta) e_x, world axes
    omega_x = -sin_psi * pitch_rate + cos_psi * cos_theta * roll_rate
    omega_y = cos_psi * pitch_rate + sin_psi * cos_theta * roll_rate
    omega_z = ship_state[_TURN_RATE] - sin_theta * roll_rate
    surge, sway = ship_state[_SURGE], ship_state[_SWAY]
    out[0] = ship_state[_NORTH] + arm_x
    out[1] = ship_state[_EAST] + arm_y
    out[2] = ship_state[_DEPTH] + heave + arm_z
    # v_O = R_z(psi) [u, v, w], plus the heave rate, plus omega x (R r)
    out[3] = cos_psi * surge - sin_psi * sway + (omega_y * arm_z - omega_z * arm_y)
    out[4] = sin_psi * surge + cos_psi * sway + (omega_z * arm_x - omega_x * arm_z)
    out[5] = ship_state[_HEAVE_VELOCITY] + heave_rate + (omega_x * arm_y - omega_y * arm_x)


_GENERIC = generic_twins((tow_point_kinematics_into, rotation_into))
"""Pure-Python twins of the tow-point kernel (and the rotation it calls), for AutoDiffXd."""


@TemplateSystem.define("ShipTowPoint_")
def ShipTowPoint_(T):
    """Template of :class:`ShipTowPoint` over the scalar type T."""

    class Impl(LeafSystem_[T]):
        """Kinematics of a tow point on a lever arm of a ship heaving, rolling and pitching.

        p_T = p_O + [0, 0, zeta_3] + R r, v_T = v_O + [0, 0, zeta_3'] + omega x (R r)
        (module docstring).

        .. pydrake_system::

            name: ShipTowPoint
            input_ports:
            - ship_state
            - wave_motion
            output_ports:
            - kinematics

        ``ship_state`` (12, :data:`~tow_drake.signals.VehicleState`: the calm-water
        reference point, world NED, body rates; x, y, z, psi, u, v, w and r are used,
        r as psi': the reference is level, so its phi, theta, p and q are not read; a
        :class:`~tow_drake.vehicles.prescribed_track.PrescribedTrack`'s
        ``vehicle_state``); ``wave_motion`` (6: heave m (+down), roll rad, pitch rad, then
        their rates; :class:`~tow_drake.sea.ship_roll.ShipHeaveRollPitch`'s ``state`` or
        :func:`wave_motion_system`'s output); ``kinematics`` (6: p_T in m then v_T in m/s,
        world NED: the cable's ``end_a_kinematics``).

        Parameters
        ----------
        lever_arm : sequence of 3 float
            r, the tow point from the reference point, body axes (m). Default
            [-138, 0, 6]: the stern of the 276 m LNG carrier, 6 m below its centre of
            gravity (3 m below the waterline).
        """

        def _construct(self, lever_arm=(-138.0, 0.0, 6.0), converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._lever_arm = require_vector("lever_arm", lever_arm, 3, "m")
            self._ship_state_input = self.DeclareVectorInputPort("ship_state", NUM_RIGID_STATES)
            self._wave_motion_input = self.DeclareVectorInputPort("wave_motion", WAVE_MOTION_SIZE)
            self.DeclareVectorOutputPort(
                "kinematics",
                BasicVector_[T](6),
                self._calc_kinematics,
                prerequisites_of_calc={
                    self.input_port_ticket(self._ship_state_input.get_index()),
                    self.input_port_ticket(self._wave_motion_input.get_index()),
                },
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._lever_arm, converter=converter)

        @property
        def lever_arm(self) -> np.ndarray:
            """r (m), body axes, shape (3,)."""
            return self._lever_arm.copy()

        def _calc_kinematics(self, context, output) -> None:
            ship_state = self._ship_state_input.Eval(context)
            motion = self._wave_motion_input.Eval(context)
            if T is float:
                if not np.isfinite(motion.sum()):  # NaN or inf anywhere
                    raise ValueError(
                        "ShipTowPoint wave_motion must be finite [m, rad, rad, m/s, rad/s, "
                        f"rad/s], got {motion!r} at t = {context.get_time()} s (a diverging "
                        "wave-response model upstream?)"
                    )
                tow_point_kinematics_into(
                    ship_state,
                    motion,
                    self._lever_arm,
                    np.empty((3, 3)),
                    output.get_mutable_value(),
                )
            else:
                values = np.empty(6, dtype=object)
                _GENERIC["tow_point_kinematics_into"](
                    ship_state, motion, self._lever_arm, np.empty((3, 3), dtype=object), values
                )
                output.SetFromVector(values)

    return Impl


ShipTowPoint = ShipTowPoint_[None]
"""The float instantiation of :func:`ShipTowPoint_`."""


def wave_motion_system(model: sysid.StateSpaceModel, *, hold: str = "foh") -> LinearSystem:
    """An identified wave-response model as a continuous system giving its outputs and rates.

    The continuous model (A_c, B_c, C, D_c) whose ``hold`` discretisation is ``model``
    (:meth:`~tow_drake.sysid.StateSpaceModel.to_continuous`), with outputs

        [y; y'] = [C; C A_c] x + [D_c; C B_c] u,

    so a model of p outputs gives 2 p (three motions -> the six of ``wave_motion``). The
    output is continuous in time for a continuous input (no zero-order-hold steps). The
    rate leaves out D_c u', which needs the input's own rate: exact for a strictly proper
    model, and for a model identified with feedthrough (:func:`identify_ship_motion`)
    D_c u is a fraction of a per cent of y (the estimator's allowance for the hold).

    Parameters
    ----------
    model : tow_drake.sysid.StateSpaceModel
        A discrete model (any sizes), e.g. from :func:`identify_ship_motion`.
    hold : {"foh", "zoh"}
        The hold the discrete model stands for: ``"foh"`` (default) for a model
        identified from a smooth input sampled, ``"zoh"`` for a piecewise-constant one.

    Returns
    -------
    pydrake.systems.primitives.LinearSystem
        Continuous; input port ``u0`` (m: the model's inputs), output port ``y0``
        (2 p: outputs, then their rates), state zero by default (at rest).

    Raises
    ------
    ValueError
        If the model has a pole on (-inf, 0] (no real continuous equivalent) or ``hold``
        is neither "foh" nor "zoh".
    """
    a_c, b_c, c, d_c = model.to_continuous(hold)
    return LinearSystem(a_c, b_c, np.vstack([c, c @ a_c]), np.vstack([d_c, c @ b_c]))


def sample_ship_motion_record(
    name: str,
    wave_field: WaveField,
    duration: float,
    rng: np.random.Generator,
    *,
    ship: ShipParams | None = None,
    water: WaterParams | None = None,
) -> sysid.Record:
    """Drake: wave loads -> heave-roll-pitch, sampled, with measurement noise on the motion.

    :func:`~tow_drake.sea.ship_in_waves.add_heave_roll_pitch_in_waves` in a Diagram of its
    own, simulated for ``duration`` (s) and sampled every
    :data:`~tow_drake.sea.ship_in_waves.SAMPLE_PERIOD` (0.5 s): u is the wave load vector
    (3: heave force N, roll moment N m, pitch moment N m), y the motion (3: heave m, roll
    rad, pitch rad) with white noise of
    :data:`~tow_drake.sea.ship_in_waves.NOISE_FRACTION` (2 %) of each channel's standard
    deviation drawn from ``rng``, as the roll records of
    :func:`~tow_drake.sea.ship_in_waves.sample_roll_record`.
    """
    from pydrake.systems.framework import DiagramBuilder

    builder = DiagramBuilder()
    source, model = add_heave_roll_pitch_in_waves(builder, WaveLoads(wave_field, ship, water))
    return sysid.sample_record(
        name,
        builder,
        [source.GetOutputPort("wave_loads")],
        [model.GetOutputPort("motion")],
        duration,
        SAMPLE_PERIOD,
        rng=rng,
        noise_fraction=NOISE_FRACTION,
    )


_IDENTIFIED: dict[str, sysid.StateSpaceModel] = {}


def identify_ship_motion(
    sea: IrregularSeaParams,
    ship: ShipParams | None = None,
    water: WaterParams | None = None,
    *,
    seed: int,
    duration: float = IDENTIFICATION_DURATION,
    order: int = SHIP_MOTION_ORDER,
    direction: float = IDENTIFICATION_DIRECTION,
) -> sysid.StateSpaceModel:
    """The ship's wave response, wave loads -> [heave, roll, pitch], identified from data.

    The record: ``sea``'s spectrum and sampling with the phases of ``seed`` (a seed other
    than the run's, so the model never sees the run's waves) travelling in ``direction``
    (default bow-quartering, :data:`IDENTIFICATION_DIRECTION`, so that all three loads
    vary: a beam sea has no pitch moment, a head sea no roll moment, and a constant input
    cannot be identified), driving :class:`~tow_drake.sea.ship_roll.ShipHeaveRollPitch`
    for ``duration`` (s), sampled every 0.5 s with 2 % noise on the motion
    (:func:`sample_ship_motion_record`, noise drawn from ``seed``). The model:
    :func:`tow_drake.sysid.ssest` (MIMO, 3 inputs and 3 outputs; output-error, stable by
    construction, feedthrough estimated as suits a smooth input sampled) of ``order``
    states on the first half of the record; the second half judges it: its fit per
    output (MATLAB's compare, %) is ``model.info["validation_fit_percent"]`` against the
    noisy motion, ``"validation_fit_clean_percent"`` against the motion itself. The model
    sees the loads and motions only, never the generating coefficients. Order 6 by
    default: three second-order modes (heave 10.1 s, roll 10.4 s, pitch 9.4 s for the
    thesis carrier).

    Identified models are kept per (sea, ship, water, seed, duration, order, direction):
    a second call returns the same model, its arrays read-only.

    Parameters
    ----------
    sea : IrregularSeaParams
        The sea state of the run (its spectrum and frequency sampling are used).
    ship : ShipParams, optional
        Default: the thesis LNG carrier.
    water : WaterParams, optional
        Default: sea water.
    seed : int
        Seed of the record's wave phases and of its measurement noise.
    duration : float
        Record length (s), in (0, inf), half of it to estimate on. Default 2400.
    order : int
        Model order (states), in [1, inf). Default 6.
    direction : float
        Travel direction of the record's waves from the ship's bow toward starboard (rad).

    Returns
    -------
    tow_drake.sysid.StateSpaceModel
        Discrete (dt 0.5 s), input the wave loads (3: N, N m, N m), output [heave (m,
        +down), roll (rad), pitch (rad)]; ``method`` "ssest".

    Raises
    ------
    ValueError
        If ``sea`` is no IrregularSeaParams, the sea has no waves (significant height so
        small that the spectrum vanishes: nothing to identify from), or for a bad
        duration, order or direction.
    """
    sea = require_instance("sea", sea, IrregularSeaParams)
    duration = require_positive("duration", duration, "s")
    direction = require_finite("direction", direction, "rad")
    ship, water = ship_and_water(ship, water)
    key = repr((sea, ship, water, int(seed), duration, order, direction))
    model = _IDENTIFIED.get(key)
    if model is None:
        model = _identify_ship_motion(sea, ship, water, int(seed), duration, order, direction)
        _IDENTIFIED[key] = model.freeze()
    return model


def _identify_ship_motion(
    sea: IrregularSeaParams,
    ship: ShipParams,
    water: WaterParams,
    seed: int,
    duration: float,
    order: int,
    direction: float,
) -> sysid.StateSpaceModel:
    """:func:`identify_ship_motion` without its store."""
    record_sea = dataclasses.replace(sea, seed=seed, direction=direction)
    field = WaveField.irregular(record_sea, water)
    if not field.variance > 0.0:
        raise ValueError(
            "identify_ship_motion needs waves to identify from: sea.spectrum."
            "significant_height must make a non-zero spectrum (Hs in (0, inf) m, "
            f"got {sea.spectrum.significant_height!r} m, whose elevation variance is 0)"
        )
    rng = np.random.default_rng([seed, 1])  # a stream other than the phases'
    record = sample_ship_motion_record(
        "ship motion in waves", field, duration, rng, ship=ship, water=water
    )
    u, y = record.estimation()
    model = sysid.ssest(u, y, order, SAMPLE_PERIOD)
    u_validation, y_validation = record.validation()
    _, fit, _ = sysid.compare(model, u_validation, y_validation)
    _, clean_fit, _ = sysid.compare(model, u_validation, record.y_clean[record.half :])
    info = {
        **model.info,
        "validation_fit_percent": [float(f) for f in np.atleast_1d(fit)],
        "validation_fit_clean_percent": [float(f) for f in np.atleast_1d(clean_fit)],
    }
    return dataclasses.replace(model, info=info)

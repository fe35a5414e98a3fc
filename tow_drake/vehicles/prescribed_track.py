"""A prescribed track: a tow point moved along commanded heading and speed.

The towing end of towed-cable codes that leave the ship's own dynamics out: the ship (or
its tow point) follows its commands kinematically, turning at a rate limited by its
turning ability,

    psi' = sat((psi_d - psi) / T_psi, r_max),   x' = U cos psi,   y' = U sin psi,
    z = z_d,

with U = u_d the commanded speed (m/s), psi_d the commanded heading (rad), T_psi the
heading time constant (s) and r_max the largest turn rate (rad/s). The tow point moves with
the track's reference point (no lever arm, no roll); a ship's tow point on a lever arm,
heaving, rolling and pitching in waves, is :class:`~tow_drake.sea.ship_motion.ShipTowPoint`
reading this track's ``vehicle_state``.

Limitation: the depth z = z_d follows the reference's depth, but the ``reference`` input
carries values, not rates, so the reported vertical velocity is 0 even while z_d varies
(a depth ramp of rate z_d' moves the tow point at z_d' while reporting vz = 0, and
``vehicle_state`` reports w = 0). The scenarios hold the track's depth constant, where this
is exact; a caller that varies the depth and needs vz must take it from the depth command's
own derivative.
"""

# Drake's yaml loader resolves dataclass field types at run time: no
# `from __future__ import annotations` in this module.
import math
from dataclasses import dataclass

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from tow_drake._validation import positive, validate_fields
from tow_drake.signals import NUM_RIGID_STATES, VehicleState


@dataclass
class TrackParams:
    """Turning of a prescribed track.

    Attributes
    ----------
    heading_time_constant : float
        T_psi (s): how fast the heading follows its command. Default 5.
    max_turn_rate : float
        r_max (rad/s). Default 0.05 (2.9 deg/s: a 90 degree turn in about 30 s).
    """

    heading_time_constant: float = positive(5.0, "s")
    max_turn_rate: float = positive(0.05, "rad/s")

    def __post_init__(self) -> None:
        validate_fields(self)


# where the outputs' entries go in the VehicleState layout (lists filled by index: cheaper
# than a namedview per call)
_NORTH, _EAST, _DEPTH, _HEADING, _SURGE, _TURN_RATE = (
    VehicleState.get_fields().index(name) for name in ("x", "y", "z", "psi", "u", "r")
)


@TemplateSystem.define("PrescribedTrack_", T_list=[float, AutoDiffXd])
def PrescribedTrack_(T):
    """Scalar-type template of :class:`PrescribedTrack`."""

    # float: the math module on Python floats; AutoDiffXd: numpy's dispatch to its methods
    if T is float:
        cos, sin = math.cos, math.sin

        def saturate(value, limit):
            return min(max(value, -limit), limit)

    else:
        cos, sin = np.cos, np.sin

        def saturate(value, limit):
            return np.minimum(np.maximum(value, -limit), limit)

    class Impl(LeafSystem_[T]):
        """A tow point on a prescribed track; see the module docstring.

        .. pydrake_system::

            name: PrescribedTrack
            input_ports:
            - reference
            output_ports:
            - tow_point_kinematics
            - vehicle_state
            - pose_state

        Ports
        -----
        reference : input, size 3
            [depth z_d (m), heading psi_d (rad), speed u_d (m/s)]
            (:data:`~tow_drake.signals.AutopilotReference`).
        tow_point_kinematics : output, size 6
            World position (m) and velocity (m/s) of the tow point, NED
            (:data:`~tow_drake.signals.PointKinematics`); vz = 0 (module docstring).
        vehicle_state : output, size 12
            The track point as a vehicle (:data:`~tow_drake.signals.VehicleState`):
            [x, y, z_d, 0, 0, psi, u_d, 0, 0, 0, 0, psi'] (m, rad, m/s, rad/s), level,
            no sideslip, r = psi' the turn rate of the module docstring.
        pose_state : output, size 12
            [x, y, 0, 0, 0, psi, 0, ..., 0] (m, rad) in the VehicleState layout: the
            position and heading alone, from the state only. A guidance law that reads
            position and heading (:class:`~tow_drake.guidance.LosGuidance`) reads this
            port and feeds ``reference``: ``vehicle_state`` depends on ``reference``
            (depth, speed and turn rate pass straight through), so that loop through it
            would be algebraic.

        Continuous state [x (m), y (m), psi (rad)]; ``tow_point_kinematics`` and
        ``vehicle_state`` depend on the state and on the reference (depth and speed pass
        straight through), ``pose_state`` on the state only.

        Parameters
        ----------
        params : TrackParams
        """

        def _construct(self, params: TrackParams | None = None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self.params = TrackParams() if params is None else params
            self.DeclareContinuousState(3)
            self._reference_input = self.DeclareVectorInputPort("reference", 3)
            self.DeclareVectorOutputPort("tow_point_kinematics", 6, self._calc_kinematics)
            self.DeclareVectorOutputPort("vehicle_state", 12, self._calc_vehicle_state)
            self.DeclareVectorOutputPort(
                "pose_state", 12, self._calc_pose_state, prerequisites_of_calc={self.xc_ticket()}
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.params, converter=converter)

        def set_state(self, context, north: float, east: float, heading: float) -> None:
            """Place the track at (north, east) (m) heading ``heading`` (rad)."""
            context.SetContinuousState([north, east, heading])

        def _pose(self, context) -> list:
            """[north (m), east (m), psi (rad)], the continuous state, as scalars of T."""
            return context.get_continuous_state_vector().CopyToVector().tolist()

        def _reference(self, context) -> list:
            """[depth z_d (m), heading psi_d (rad), speed u_d (m/s)] from ``reference``."""
            return self._reference_input.Eval(context).tolist()

        def _turn_rate(self, psi, heading_command):
            """psi' = sat((psi_d - psi) / T_psi, r_max) (rad/s)."""
            rate = (heading_command - psi) / self.params.heading_time_constant
            return saturate(rate, self.params.max_turn_rate)

        def DoCalcTimeDerivatives(self, context, derivatives):
            _, _, psi = self._pose(context)
            _, heading_command, speed = self._reference(context)
            derivatives.get_mutable_vector().SetFromVector(
                [speed * cos(psi), speed * sin(psi), self._turn_rate(psi, heading_command)]
            )

        def _calc_kinematics(self, context, output: BasicVector_[T]):
            north, east, psi = self._pose(context)
            depth, _, speed = self._reference(context)
            output.SetFromVector(
                [north, east, depth, speed * cos(psi), speed * sin(psi), 0.0 * psi]
            )

        def _calc_vehicle_state(self, context, output: BasicVector_[T]):
            north, east, psi = self._pose(context)
            depth, heading_command, speed = self._reference(context)
            values = [0.0 * psi] * NUM_RIGID_STATES
            values[_NORTH], values[_EAST], values[_HEADING] = north, east, psi
            values[_DEPTH], values[_SURGE] = depth, speed
            values[_TURN_RATE] = self._turn_rate(psi, heading_command)
            output.SetFromVector(values)

        def _calc_pose_state(self, context, output: BasicVector_[T]):
            north, east, psi = self._pose(context)
            values = [0.0 * psi] * NUM_RIGID_STATES
            values[_NORTH], values[_EAST], values[_HEADING] = north, east, psi
            output.SetFromVector(values)

    return Impl


PrescribedTrack = PrescribedTrack_[None]
"""The float instantiation."""

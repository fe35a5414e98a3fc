"""A classical PD autopilot for depth, heading and speed of a marine vehicle.

Cascaded depth control and direct heading control, in the usual AUV form (Fossen 2021,
Section 15.3; Prestero 2001, Section 5):

    theta_d = sat(-k_z (z_d - z) - k_zi ∫ (z_d - z) dt, theta_max)   (depth -> pitch command)
    delta_s = k_theta (theta - theta_d) + k_q q               (stern plane / elevator)
    delta_r = k_psi wrap(psi - psi_d) + k_r r                 (rudder)
    T       = T_ff(u_d) + k_u (u_d - u) + k_i ∫ (u_d - u) dt   (thrust, with a propeller)

The signs follow :class:`~tow_drake.vehicles.MarineVehicle`: a positive stern plane pitches
the nose down, a positive rudder turns to port. T_ff(u) = -X_u|u| u^2 is the hull's own
drag; the integral term takes up the rest (a tow cable's drag). The depth integral takes up
the trim (net buoyancy, the cable's pull). Both integrators stop while their command is
saturated (anti-windup by conditional integration).

Symbols: z, theta, psi, u, q, r as in SNAME; subscript d for a command.
"""

import math
from dataclasses import dataclass

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from tow_drake._validation import non_negative
from tow_drake.control.gains import DepthAndSpeedGains
from tow_drake.control.trim import ControllerTrim
from tow_drake.ports import declare_state_and_reference_inputs
from tow_drake.signals import AutopilotReference, VehicleState


@dataclass
class AutopilotGains(DepthAndSpeedGains):
    """Gains of :class:`PdAutopilot` (SI; angles in rad).

    The depth and speed loops' ``depth`` (k_z), ``depth_integral`` (k_zi),
    ``max_pitch_command`` (theta_max), ``speed`` (k_u) and ``speed_integral`` (k_i) are
    those of :class:`~tow_drake.control.gains.DepthAndSpeedGains`, with its defaults.

    Attributes
    ----------
    pitch : float
        k_theta (-). Default 2.0.
    pitch_rate : float
        k_q (s). Default 2.0.
    heading : float
        k_psi (-). Default 1.5.
    yaw_rate : float
        k_r (s). Default 3.0.
    """

    pitch: float = non_negative(2.0)
    pitch_rate: float = non_negative(2.0, "s")
    heading: float = non_negative(1.5)
    yaw_rate: float = non_negative(3.0, "s")


def _wrap_angle(angle):
    """Wrap to (-pi, pi] for float; AutoDiff values pass through (small errors only)."""
    if isinstance(angle, float | np.floating):
        return (angle + math.pi) % (2 * math.pi) - math.pi
    return angle


@TemplateSystem.define("PdAutopilot_", T_list=[float, AutoDiffXd])
def PdAutopilot_(T):
    """Scalar-type template of :class:`PdAutopilot`."""

    class Impl(LeafSystem_[T]):
        """PD depth and heading autopilot with PI speed control; see the module docstring.

        .. pydrake_system::

            name: PdAutopilot
            input_ports:
            - vehicle_state
            - reference
            output_ports:
            - actuator_command

        Ports
        -----
        vehicle_state : input, size 12
            [eta, nu] from ``MarineVehicle``'s ``state`` output.
        reference : input, size 3
            [depth z_d (m), heading psi_d (rad), speed u_d (m/s)].
        actuator_command : output, size 3 (with propeller) or 2
            For ``MarineVehicle``'s ``actuator_command`` input.

        Parameters
        ----------
        gains : AutopilotGains
        has_propeller : bool
            Whether the vehicle has a thrust command (adds the speed integrator state).
        hull_drag : float
            X_u|u| of the vehicle (kg/m), negative: thrust feedforward.
        max_thrust, max_reverse_thrust : float
            Thrust limits for the anti-windup (N).
        """

        def _construct(
            self,
            gains: AutopilotGains | None = None,
            has_propeller: bool = True,
            hull_drag: float = 0.0,
            max_thrust: float = math.inf,
            max_reverse_thrust: float = math.inf,
            converter=None,
        ):
            LeafSystem_[T].__init__(self, converter)
            self.gains = AutopilotGains() if gains is None else gains
            self.has_propeller = has_propeller
            self.hull_drag = float(hull_drag)
            self.max_thrust = float(max_thrust)
            self.max_reverse_thrust = float(max_reverse_thrust)
            self._state_input, self._reference_input = declare_state_and_reference_inputs(self)
            # integrals of the depth error (m s) and, with a propeller, speed error (m)
            self.DeclareContinuousState(2 if has_propeller else 1)
            self.DeclareVectorOutputPort(
                "actuator_command", 3 if has_propeller else 2, self._calc_command
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(
                self,
                other.gains,
                other.has_propeller,
                other.hull_drag,
                other.max_thrust,
                other.max_reverse_thrust,
                converter=converter,
            )

        @classmethod
        def for_vehicle(cls, vehicle, gains: AutopilotGains | None = None):
            """An autopilot with the feedforward and limits of ``vehicle``."""
            actuators = vehicle.params.actuators
            return cls(
                gains,
                vehicle.has_propeller,
                vehicle.hull.surge_drag,
                actuators.max_thrust,
                actuators.max_reverse_thrust,
            )

        def _integrals(self, context):
            """[depth error integral (m s), speed error integral (m)] from the state."""
            return context.get_continuous_state_vector().CopyToVector()

        def _thrust(self, integrals, x, reference):
            g = self.gains
            u_d = reference.speed
            return (
                -self.hull_drag * u_d * abs(u_d)
                + g.speed * (u_d - x.u)
                + (g.speed_integral * integrals[1])
            )

        def _pitch_command(self, integrals, x, reference):
            g = self.gains
            return -g.depth * (reference.depth - x.z) - g.depth_integral * integrals[0]

        def _inputs(self, context):
            x = VehicleState(self._state_input.Eval(context))
            reference = AutopilotReference(self._reference_input.Eval(context))
            return x, reference, self._integrals(context)

        def _calc_command(self, context, output: BasicVector_[T]):
            g = self.gains
            x, reference, integrals = self._inputs(context)
            pitch_command = self._pitch_command(integrals, x, reference)
            limit = g.max_pitch_command
            pitch_command = min(max(pitch_command, -limit), limit)
            plane = g.pitch * (x.theta - pitch_command) + g.pitch_rate * x.q
            rudder = g.heading * _wrap_angle(x.psi - reference.heading) + g.yaw_rate * x.r
            if self.has_propeller:
                output.SetFromVector([self._thrust(integrals, x, reference), rudder, plane])
            else:
                output.SetFromVector([rudder, plane])

        def DoCalcTimeDerivatives(self, context, derivatives):
            x, reference, integrals = self._inputs(context)
            depth_error = reference.depth - x.z
            pitch_command = self._pitch_command(integrals, x, reference)
            limit = self.gains.max_pitch_command
            depth_saturated = (pitch_command >= limit and depth_error < 0) or (
                pitch_command <= -limit and depth_error > 0
            )
            rates = [0.0 * depth_error if depth_saturated else depth_error]
            if self.has_propeller:
                error = reference.speed - x.u
                thrust = self._thrust(integrals, x, reference)
                saturated = (thrust >= self.max_thrust and error > 0) or (
                    thrust <= -self.max_reverse_thrust and error < 0
                )
                rates.append(0.0 * error if saturated else error)
            derivatives.get_mutable_vector().SetFromVector(rates)

        def set_trim(self, context, trim: ControllerTrim) -> None:
            """Preload the integrators so that the first command is ``trim``.

            At zero depth error and pitch rate the law gives the fin k_theta (theta -
            theta_d) with theta_d = -k_zi I_z: the depth integral I_z takes the pitch
            command at which that is the trimmed fin (zero if k_theta or k_zi is zero);
            the speed integral takes up the thrust beyond the feedforward and the
            proportional term (the cable's drag).
            """
            g = self.gains
            depth_integral = 0.0
            if g.pitch > 0.0 and g.depth_integral > 0.0:
                depth_integral = -(trim.pitch - trim.fin / g.pitch) / g.depth_integral
            speed_integral = 0.0
            if self.has_propeller and g.speed_integral > 0.0:
                speed = trim.surge if trim.speed_command is None else trim.speed_command
                rest = (
                    trim.thrust
                    + self.hull_drag * speed * abs(speed)
                    - g.speed * (speed - trim.surge)
                )
                speed_integral = rest / g.speed_integral
            self.set_integrals(context, depth_integral, speed_integral)

        def set_integrals(self, context, depth_integral: float, speed_integral: float = 0.0):
            """Preload the integrators: depth error (m s) and speed error (m) integrals."""
            values = [depth_integral, speed_integral] if self.has_propeller else [depth_integral]
            context.SetContinuousState(values)

    return Impl


PdAutopilot = PdAutopilot_[None]
"""The float instantiation."""

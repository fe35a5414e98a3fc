"""The thesis's classical controller ("W/O NN"): cascaded PID depth, model-normalised PD
attitude, PI speed.

Per vehicle, two channels (depth & pitch, sway & yaw) and, with a propeller, surge speed:

    outer  theta_c = -(K_p e_z - K_d z' + K_i E_z),   e_z = z_d - z,   E_z' = e_z
           theta_d = sat(theta_c, theta_max)
    inner  q_d     = sat((K_o,theta / K_v,theta) (theta_d - theta), q_max)
           a_theta = K_v,theta (q_d - q)                               (pitch acceleration)
           delta_s = sat(-I_theta a_theta / b_theta(u), delta_max)     (stern plane / elevator)
           r_d     = sat((K_o,psi / K_v,psi) wrap(psi_d - psi), r_max)
           a_psi   = K_v,psi (r_d - r)                                 (yaw acceleration)
           delta_r = sat(-I_psi a_psi / b_psi(u), delta_max)           (rudder)
    speed  T = sat(T_ff(u_d) + k_u (u_d - u) + k_i E_u, [-T_rev, T_max]),   E_u' = u_d - u

with z' = -u sin(theta) + v cos(theta) sin(phi) + w cos(theta) cos(phi) the depth rate
(world), wrap to (-pi, pi], T_ff(u) = -X_u|u| u |u| the hull's own drag (the speed integral
takes up the rest, e.g. a tow cable), and the vehicle's own model (from its
:class:`~tow_drake.params.VehicleParams`, never from the plant system):

    I_theta = 1 / (M^-1)_55,  I_psi = 1 / (M^-1)_66   effective pitch and yaw inertia with
                                                      added mass, M = M_RB + M_A (kg m^2)
    b_theta(u) = rho c_La S_fin |x_fin| s^2,  b_psi(u) = b_theta(u) * rudder effectiveness
                                                      fin moment per radian (N m/rad),
                                                      s = max(u, u_min)

Unsaturated, a_theta = K_o (theta_d - theta) - K_v q: the inner loop asks the attitude for
theta'' = -omega^2 (theta - theta_d) - 2 zeta omega theta' (the fin term alone, restoring
and hydrodynamic moments left as disturbances) whatever the speed: K_o = omega^2, K_v =
2 zeta omega. The rate limits q_max, r_max keep a large attitude error from asking for
more turn rate than the fins, limited to 25 deg and 20 deg/s, can stop without overshoot
(a 10 deg heading step overshot by 75 % without them); near an equilibrium they are
inactive and the law is the PD above. The signs follow
:class:`~tow_drake.vehicles.MarineVehicle`: a positive stern plane pitches the nose down
(q' = -b_theta delta_s / I_theta), a positive rudder turns to port (r' = -b_psi delta_r /
I_psi).

Anti-windup by conditional integration: E_z stops while the pitch command or the stern
plane is saturated in the direction its error drives it; E_u while the thrust is at
``max_thrust`` (or ``-max_reverse_thrust``) and the error asks for more. The limits are the
vehicle's (:class:`~tow_drake.params.ActuatorParams`).

Gain mapping (thesis Tables 2 and 3; the OCR lost most symbol names)
--------------------------------------------------------------------
* Rows 1-3 of "Depth & Pitch" (0.01, 0.005, 0.0002 for the towing vehicle; 0.02, 0.002,
  0.00002 for the towfish) are the outer loop's K_p (rad/m), K_d (rad s/m), K_i
  (rad/(m s)), the order of the towfish's legible labels K_p, K_d, K_i. They are used as
  they are. With theta ~ theta_d the depth loop is (1 + U K_d) s^2 + U K_p s + U K_i = 0:
  at U = 2 m/s omega_n = 0.020 rad/s, zeta = 0.50 for the towing vehicle (the linearised
  closed loop has -0.0074 +- 0.0159j: a 1 m step peaks at 1.36 m after 143 s; a slow
  loop, as the thesis's near-surface towing vehicle only holds depth), and poles at
  -0.001 and -0.039 1/s for the towfish (linearised in a steady tow: -0.0010 and -0.032;
  its depth follows the cable; the integrator takes ~1000 s). Pre-load the integrators at
  a trim (:meth:`set_trim`).
* "K_o 4" and "K_v 2.8" of the towfish (both channels) are the inner loop's omega^2 and
  2 zeta omega: omega = 2 rad/s, zeta = 0.7 (the table's lambda = 0.7).
* The towing vehicle's row 4 is 50 (pitch) and 4 (yaw); it has no K_v row. Yaw: K_o = 4
  as the towfish, K_v = 2 zeta omega = 2.8 with zeta = lambda = 0.7. Pitch: K_o = 50
  (omega = 7.1 rad/s) cannot work on our towing vehicle: its effective pitch inertia
  (46,000 kg m^2 with the scaled REMUS added mass, 12 times the thesis Iyy) makes the
  stern-plane gain I_theta K_o / b_theta = 171 rad/rad at 2 m/s: 0.15 deg of pitch error
  saturates the plane, and a 1 m depth step drives a +-15 deg pitch limit cycle (period
  ~18 s) between the planes' 25 deg and 20 deg/s limits, although the linearisation is
  stable. We use the towfish's omega = 2 rad/s, zeta = 0.7 (K_o = 4, K_v = 2.8,
  stern-plane gain 13.7 rad/rad at 2 m/s) for it too.
* Rows 1-3 of the towing vehicle's "Sway & Yaw" (0.015, 0.02, 0.00002) act on the
  cross-track (sway) error, an outer loop that tow_drake leaves to the guidance:
  :class:`~tow_drake.guidance.LosGuidance` has the proportional gain 1 / Delta and the
  integral gain kappa / Delta^2 on the cross-track error, so Delta = 1 / 0.015 = 66.7 m
  (8 vehicle lengths) and kappa = 0.00002 Delta^2 = 0.089
  (:meth:`~tow_drake.guidance.LosParams.thesis`). The towfish's are empty ("-").
* The rate caps q_max = r_max = 0.05 rad/s are ours (not in the thesis), see above.
* The speed loop is not in the thesis tables: PdAutopilot's k_u = 2000 N s/m, k_i = 200 N/m.
* The rest of Table 3 (activation potentials, Gamma 20, r 20) belongs to the neural-network
  adaptive controller.

Symbols: SNAME (z, phi, theta, psi, u, v, w, q, r); subscript d a command; E an integral.
"""

import math
from dataclasses import dataclass

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from tow_drake._validation import non_negative, positive, require_instance
from tow_drake.control.gains import DepthAndSpeedGains, gains_for_vehicle
from tow_drake.control.trim import ControllerTrim
from tow_drake.params import VehicleParams, WaterParams
from tow_drake.ports import declare_state_and_reference_inputs
from tow_drake.signals import AutopilotReference, VehicleState
from tow_drake.vehicles.dynamics import rigid_body_mass_matrix
from tow_drake.vehicles.hull import HullModel

__all__ = ["PdController", "PdController_", "PdGains"]


@dataclass
class PdGains(DepthAndSpeedGains):
    """Gains of :class:`PdController` (SI; angles in rad); see the module docstring.

    The depth and speed loops' ``depth`` (K_p), ``depth_integral`` (K_i),
    ``max_pitch_command`` (theta_max), ``speed`` (k_u) and ``speed_integral`` (k_i) are
    those of :class:`~tow_drake.control.gains.DepthAndSpeedGains`, with the defaults
    depth 0.01 rad/m and depth_integral 0.0002 rad/(m s) (thesis Table 2).

    Attributes
    ----------
    depth_rate : float
        K_d, pitch command per m/s of depth rate (rad s/m). Default 0.005.
    pitch_stiffness : float
        K_o,theta = omega^2 of the pitch loop (1/s^2). Default 4.
    pitch_damping : float
        K_v,theta = 2 zeta omega of the pitch loop (1/s). Default 2.8.
    yaw_stiffness : float
        K_o,psi (1/s^2). Default 4.
    yaw_damping : float
        K_v,psi (1/s). Default 2.8.
    max_pitch_rate : float
        q_max, the largest pitch rate the inner loop asks for (rad/s). Default 0.05.
    max_yaw_rate : float
        r_max, the largest yaw rate the inner loop asks for (rad/s). Default 0.05.
    min_schedule_speed : float
        u_min, the smallest speed the fin gains are scheduled on (m/s). Default 0.5.

    The defaults are :meth:`thesis_towing_vehicle`.
    """

    depth: float = non_negative(0.01, "rad/m")
    depth_integral: float = non_negative(0.0002, "rad/(m s)")
    depth_rate: float = non_negative(0.005, "rad s/m")
    pitch_stiffness: float = non_negative(4.0, "1/s^2")
    pitch_damping: float = positive(2.8, "1/s")
    yaw_stiffness: float = non_negative(4.0, "1/s^2")
    yaw_damping: float = positive(2.8, "1/s")
    max_pitch_rate: float = positive(0.05, "rad/s")
    max_yaw_rate: float = positive(0.05, "rad/s")
    min_schedule_speed: float = positive(0.5, "m/s")

    @classmethod
    def thesis_towing_vehicle(cls) -> "PdGains":
        """Thesis Table 2 (mother ship), pitch inner loop scaled to omega = 2 rad/s."""
        return cls(depth=0.01, depth_rate=0.005, depth_integral=0.0002)

    @classmethod
    def thesis_towfish(cls) -> "PdGains":
        """Thesis Table 3 (towfish): K_p, K_d, K_i = 0.02, 0.002, 0.00002; K_o 4, K_v 2.8."""
        return cls(depth=0.02, depth_rate=0.002, depth_integral=0.00002)


def _wrap(angle):
    """``angle`` wrapped to (-pi, pi] (rad); for AutoDiffXd the derivatives pass unchanged."""
    value = angle if isinstance(angle, float | np.floating) else angle.value()
    return angle - 2.0 * math.pi * math.floor((value + math.pi) / (2.0 * math.pi))


def _clip(value, low: float, high: float):
    return min(max(value, low), high)


@TemplateSystem.define("PdController_", T_list=[float, AutoDiffXd])
def PdController_(T):
    """Scalar-type template of :class:`PdController`."""

    class Impl(LeafSystem_[T]):
        """The thesis's PD controller ("W/O NN"); see the module docstring.

        .. pydrake_system::

            name: PdController
            input_ports:
            - vehicle_state
            - reference
            output_ports:
            - actuator_command

        The ports are those of every controller of the scenarios' registry (see
        :class:`~tow_drake.control.PdAutopilot`); the speed in ``reference`` is ignored
        without a propeller, and the commands stay within the vehicle's limits.

        Continuous state: [E_z (m s)] and, with a propeller, [E_u (m)].

        Parameters
        ----------
        gains : PdGains, optional
            Default: :meth:`PdGains.thesis_towing_vehicle` with a propeller, else
            :meth:`PdGains.thesis_towfish`.
        params : VehicleParams
            The vehicle controlled (its inertia, fins, drag and actuator limits).
        water : WaterParams, optional
            Its water (density for the fin and drag model). Default sea water.
        """

        def _construct(
            self,
            gains: PdGains | None = None,
            params: VehicleParams | None = None,
            water: WaterParams | None = None,
            converter=None,
        ):
            LeafSystem_[T].__init__(self, converter)
            params = require_instance("params", params, VehicleParams)
            water = require_instance("water", water, WaterParams, default=True)
            actuators = params.actuators
            self.has_propeller = actuators.has_propeller
            gains = gains_for_vehicle(gains, PdGains, self.has_propeller)
            self.gains, self.params, self.water = gains, params, water
            hull = HullModel.from_params(params, water)
            inverse_mass = np.linalg.inv(rigid_body_mass_matrix(params) + hull.added_mass)
            self.pitch_inertia = 1.0 / inverse_mass[4, 4]
            self.yaw_inertia = 1.0 / inverse_mass[5, 5]
            arm = abs(hull.fin_station)
            self.pitch_effectiveness = hull.fin_lift_gain * arm  # b_theta / s^2 (kg)
            self.yaw_effectiveness = hull.rudder_lift_gain * arm  # b_psi / s^2 (kg)
            self.hull_drag = hull.surge_drag
            self.max_fin_angle = actuators.max_fin_angle
            self.max_thrust = actuators.max_thrust
            self.max_reverse_thrust = actuators.max_reverse_thrust

            self._state_input, self._reference_input = declare_state_and_reference_inputs(self)
            self.DeclareContinuousState(2 if self.has_propeller else 1)
            self.DeclareVectorOutputPort(
                "actuator_command", 3 if self.has_propeller else 2, self._calc_command
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.gains, other.params, other.water, converter=converter)

        @classmethod
        def for_vehicle(
            cls,
            params: VehicleParams,
            gains: PdGains | None = None,
            water: WaterParams | None = None,
        ):
            """A controller for the vehicle ``params``: thesis gains by its propeller."""
            return cls(gains, params, water)

        # ---- the law --------------------------------------------------------------
        def _laws(self, context):
            """(command list, depth error, raw pitch command, raw plane, speed error, raw
            thrust) for the context."""
            g = self.gains
            x = VehicleState(self._state_input.Eval(context))
            ref = AutopilotReference(self._reference_input.Eval(context))
            integrals = context.get_continuous_state_vector().CopyToVector()
            depth_error = ref.depth - x.z
            depth_rate = -np.sin(x.theta) * x.u + np.cos(x.theta) * (
                np.sin(x.phi) * x.v + np.cos(x.phi) * x.w
            )
            pitch_command = -(
                g.depth * depth_error - g.depth_rate * depth_rate + g.depth_integral * integrals[0]
            )
            limit = g.max_pitch_command
            theta_d = _clip(pitch_command, -limit, limit)
            speed = max(x.u, g.min_schedule_speed)
            q_max, r_max = g.max_pitch_rate, g.max_yaw_rate
            q_d = _clip(g.pitch_stiffness / g.pitch_damping * (theta_d - x.theta), -q_max, q_max)
            pitch_accel = g.pitch_damping * (q_d - x.q)
            plane = -self.pitch_inertia * pitch_accel / (self.pitch_effectiveness * speed**2)
            r_d = _clip(g.yaw_stiffness / g.yaw_damping * _wrap(ref.heading - x.psi), -r_max, r_max)
            yaw_accel = g.yaw_damping * (r_d - x.r)
            rudder = -self.yaw_inertia * yaw_accel / (self.yaw_effectiveness * speed**2)
            fin = self.max_fin_angle
            command = [_clip(rudder, -fin, fin), _clip(plane, -fin, fin)]
            speed_error, thrust = None, None
            if self.has_propeller:
                u_d = ref.speed
                speed_error = u_d - x.u
                thrust = (
                    -self.hull_drag * u_d * abs(u_d)
                    + g.speed * speed_error
                    + g.speed_integral * integrals[1]
                )
                command.insert(0, _clip(thrust, -self.max_reverse_thrust, self.max_thrust))
            return command, depth_error, pitch_command, plane, speed_error, thrust

        def _calc_command(self, context, output: BasicVector_[T]):
            output.SetFromVector(self._laws(context)[0])

        def DoCalcTimeDerivatives(self, context, derivatives):
            _, error, pitch_command, plane, speed_error, thrust = self._laws(context)
            limit, fin = self.gains.max_pitch_command, self.max_fin_angle
            # E_z up -> theta_d down -> plane up: stop where that direction is saturated
            deeper = error > 0 and (pitch_command <= -limit or plane >= fin)
            shallower = error < 0 and (pitch_command >= limit or plane <= -fin)
            rates = [0.0 * error if (deeper or shallower) else error]
            if self.has_propeller:
                saturated = (thrust >= self.max_thrust and speed_error > 0) or (
                    thrust <= -self.max_reverse_thrust and speed_error < 0
                )
                rates.append(0.0 * speed_error if saturated else speed_error)
            derivatives.get_mutable_vector().SetFromVector(rates)

        # ---- helpers --------------------------------------------------------------
        def set_integrals(self, context, depth_integral: float, speed_integral: float = 0.0):
            """Set E_z (m s) and, with a propeller, E_u (m) in this system's context."""
            values = [depth_integral, speed_integral] if self.has_propeller else [depth_integral]
            context.SetContinuousState(values)

        def trim_integrals(
            self,
            pitch: float,
            stern_plane: float,
            speed: float,
            thrust: float = 0.0,
            speed_command: float | None = None,
        ) -> list[float]:
            """The integrals that hold a level run at the commanded depth and speed.

            Parameters
            ----------
            pitch : float
                Trim pitch theta (rad).
            stern_plane : float
                Trim stern plane or elevator (rad).
            speed : float
                Trim surge speed u (m/s).
            thrust : float
                Trim thrust (N); ignored without a propeller.
            speed_command : float, optional
                The speed command u_d (m/s); default ``speed``.

            Returns
            -------
            list of float
                [E_z (m s)] or [E_z, E_u (m)], for :meth:`set_integrals`.
            """
            g = self.gains
            if g.depth_integral <= 0.0:
                raise ValueError("trim_integrals needs PdGains.depth_integral > 0")
            s = max(speed, g.min_schedule_speed)
            # plane = -I (K_o (theta_d - theta)) / b  at q = 0
            pitch_accel = -stern_plane * self.pitch_effectiveness * s**2 / self.pitch_inertia
            theta_d = pitch + pitch_accel / g.pitch_stiffness
            values = [-theta_d / g.depth_integral]
            if self.has_propeller:
                if g.speed_integral <= 0.0:
                    raise ValueError("trim_integrals needs PdGains.speed_integral > 0")
                u_d = speed if speed_command is None else speed_command
                feedforward = -self.hull_drag * u_d * abs(u_d) + g.speed * (u_d - speed)
                values.append((thrust - feedforward) / g.speed_integral)
            return values

        def set_trim(self, context, trim: ControllerTrim) -> None:
            """Pre-load the integrators with :meth:`trim_integrals` for ``trim``."""
            values = self.trim_integrals(
                trim.pitch, trim.fin, trim.surge, trim.thrust, trim.speed_command
            )
            context.SetContinuousState(values)

    return Impl


PdController = PdController_[None]
"""The float instantiation."""

"""Neural-network adaptive dynamic inversion for the pitch and yaw channels of a vehicle.

The Calise line of adaptive control (Calise & Rysdyk 1998; Johnson & Calise 2003,
pseudo-control hedging), as Kim, Kim, Suk & Kim (2013, "Neural network based adaptive
control for a flying-wing type UAV with wing damage") apply it, for the depth & pitch and
the sway & yaw channels of a :class:`~tow_drake.vehicles.MarineVehicle` (towing vehicle or
towfish), with a PI surge-speed loop (not adaptive) for a vehicle with a propeller.

Channels
--------
Each channel k in {pitch, yaw} controls an angle x (theta or psi) whose rate is taken as
the body rate x' = q or r (small roll and pitch: the Euler-rate coupling is neglected) and
whose acceleration is x'' = q' or r', affine in the channel's fin deflection delta
(stern plane / elevator, rudder):

    x'' = f(state) + g(state) delta.

Outer loop (commands, SI):

    theta_c = sat(theta_0 - k_z (z_d - z) + k_zd z' - k_zi ∫ (z_d - z) dt, +-theta_max)
    psi_c   = psi_d

theta_0 is the design point's trim pitch, z' = -u sin(theta) + (v sin(phi) + w cos(phi))
cos(theta) the depth rate (optional damping, off by default); the depth integral stops
while theta_c is saturated (conditional integration, as :class:`~tow_drake.control.PdAutopilot`).

Reference model (states x_r, x_r'), the desired angle, rate and acceleration:

    nu_crm = omega_n^2 wrap(x_c - x_r) - 2 zeta omega_n x_r'
    x_r''  = nu_crm - nu_h                      (nu_h = 0 with hedging off)

Tracking error (reference minus vehicle), e = wrap(x_r - x), e' = x_r' - x' and the PD

    nu_pd = K_p e + K_d e'

Pseudo-control and approximate inverse (f_hat, g_hat: the model, below):

    nu    = nu_crm + nu_pd - nu_ad
    delta = (nu - f_hat) / g_hat

Pseudo-control hedging (PCH). The controller carries a copy of the fin servo of
``VehicleParams.actuators`` (state delta_m, delta_m' = sat_rate((sat(delta) - delta_m) / tau),
the plant's own servo law), and the deflection the servo can actually follow this instant
is delta_a = delta_m + clip(sat(delta) - delta_m, +-rate_max tau) (angle limit, then the
rate limit). What the saturated actuator achieves, by the model, is
nu_a = f_hat + g_hat delta_a, and the hedge is

    nu_h = nu - nu_a = g_hat (delta - delta_a),

zero while neither limit is reached, so that unsaturated the linear law has no hedge.

Error dynamics. With the true x'' = nu + Delta - nu_h (Delta: the model error, what the
network learns),

    d/dt [e, e'] = A [e, e'] + b (nu_ad - Delta),   A = [[0, 1], [-K_p, -K_d]], b = [0, 1],

and the hedge has dropped out: the network is never asked to make up for a saturated
actuator. P solves A^T P + P A = -I (Lyapunov; for this A, P b = [1 / (2 K_p),
(1 + 1/K_p) / (2 K_d)]) and the training signal is zeta_e = [e, e'] P b.

Neural network (one output, nu_ad, rad/s^2). Six sigmoid hidden neurons with the
thesis's activation potentials a = [1, 2, 4, 8, 16, 32] read as their slopes:
sigma_j = 1 / (1 + exp(-a_j z_j)), z = V^T x_bar, j = 1..6, plus a bias neuron sigma_0 = 1,
so sigma = [1, sigma_1..sigma_6] (7) and

    nu_ad = W^T sigma(V^T x_bar),     W (7,), V (6 inputs, 6 neurons).

The weights start at zero, where identical neurons would stay identical; the distinct
slopes give each neuron its own sensitivity, which breaks that symmetry. sigma' (7 x 6) is
d sigma / d z: row 0 zero, row j a_j sigma_j (1 - sigma_j) in column j. Inputs (each
scaled to order one):

    pitch: x_bar = [1, (theta - theta_0)/theta_max, q/q_s, (w - w_0)/v_s, (u - u_0)/u_s, nu_l/nu_s]
    yaw:   x_bar = [1, v/v_s, r/q_s, phi/phi_s, (u - u_0)/u_s, nu_l/nu_s]

with q_s = 0.1 rad/s, v_s = 0.1 u_0, u_s = 0.25 u_0, phi_s = 0.1 rad, nu_s = 0.1 rad/s^2 and
nu_l = nu_crm + nu_pd, the pseudo-control without the network's share (using nu itself
would make an algebraic loop; nu_l is Calise's input less the network output it feeds).

Update laws (Lyapunov-based, e-modification; W, V are continuous states integrated by
Drake):

    W' = -Gamma_W [(sigma - sigma' V^T x_bar) zeta_e + kappa |zeta_e| W]
    V' = -Gamma_V [x_bar zeta_e W^T sigma' + kappa |zeta_e| V]

The signs make the Lyapunov function e^T P e + W~^T W~ / Gamma_W + tr(V~^T V~) / Gamma_V
decrease outside a compact set for the error dynamics above (Calise & Rysdyk 1998).

Model (f_hat, g_hat): the nominal vehicle linearised, :mod:`~tow_drake.control.nn_models`.

Surge (vehicle with a propeller):
T = T_0 (u_d / u_0)|u_d / u_0| + k_u (u_d - u) + k_ui ∫ (u_d - u) dt, T_0 the trim thrust and
u_0 = U cos(theta_0) the trim surge velocity, the integral stopped while the thrust is
saturated. (u_d is the body surge velocity, as for ``PdAutopilot``.)

With adaptation off (``NnGains.adaptation = False``) nu_ad = 0 and W' = V' = 0: the
controller is exactly its linear law (reference model, PD, inverse and hedge).

Thesis gains (Kim et al. 2013 as used in the thesis) and their mapping
---------------------------------------------------------------------
- "K_o 4", "K 2.8": K_p = 4 1/s^2, K_d = 2.8 1/s, the error dynamics' omega = 2 rad/s
  and damping 0.7 (K_p = omega^2, K_d = 2 zeta omega).
- "lambda 0.7": the damping ratio zeta of the reference models.
- "Gamma 20": Gamma_W = Gamma_V = 20, kept unscaled: the inputs are normalised to order
  one and the errors are angles (rad) as in the UAV's attitude channels, so the law has
  the same units. On a plant 25 % off its model it cuts the pitch tracking error of a
  1 m depth step by 7-15 times within 60 s (``tests/test_nn_adaptive.py``); 5-100 times
  larger rates lowered it further but not the depth error, and made the towfish's worse.
- "r 20": the e-modification gain kappa = 20 (large: it bounds |W| near |sigma|/kappa,
  so nu_ad up to about 7/20 rad/s^2, ample for the model errors of these vehicles).
- "activation potential [1 2 4 8 16 32]": the hidden slopes a_j above.
The reference-model frequencies are not in the thesis table; they are chosen for the fin
authority of each vehicle (:meth:`NnGains.thesis_towfish`,
:meth:`NnGains.thesis_towing_vehicle`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.containers import namedview
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector_, LeafSystem_, ValueProducer
from pydrake.systems.scalar_conversion import TemplateSystem
from scipy.linalg import solve_continuous_lyapunov

from tow_drake._validation import non_negative, positive, require_instance, require_positive
from tow_drake.control.gains import DepthAndSpeedGains, gains_for_vehicle
from tow_drake.control.nn_models import design_models
from tow_drake.control.trim import ControllerTrim
from tow_drake.params import VehicleParams, WaterParams
from tow_drake.ports import declare_state_and_reference_inputs
from tow_drake.signals import AutopilotReference, VehicleState

__all__ = [
    "ACTIVATION_POTENTIALS",
    "NnAdaptation",
    "NnAdaptiveController",
    "NnAdaptiveController_",
    "NnGains",
]

ACTIVATION_POTENTIALS = (1.0, 2.0, 4.0, 8.0, 16.0, 32.0)
"""The thesis's "activation potential [1 2 4 8 16 32]": slopes of the six hidden neurons."""

NUM_INPUTS = 6  # x_bar: bias and five scaled signals per channel
NUM_HIDDEN = 6  # sigmoid neurons; W has one more entry (the bias neuron)

NnAdaptation = namedview(
    "NnAdaptation",
    ["pitch_nu_ad", "pitch_norm_w", "pitch_norm_v", "pitch_nu_h", "pitch_error",
     "yaw_nu_ad", "yaw_norm_w", "yaw_norm_v", "yaw_nu_h", "yaw_error"],
)  # fmt: skip
"""The ``adaptation`` output: per channel (pitch, then yaw) the network output nu_ad
(rad/s^2), ||W|| (Euclidean), ||V|| (Frobenius), the hedge nu_h (rad/s^2) and the
reference-model tracking error e = x_r - x (rad)."""


@dataclass
class NnGains(DepthAndSpeedGains):
    """Gains of :class:`NnAdaptiveController` (SI; angles in rad).

    The depth and speed loops' ``depth`` (k_z), ``depth_integral`` (k_zi),
    ``max_pitch_command`` (theta_max), ``speed`` (k_u) and ``speed_integral`` (k_ui) are
    those of :class:`~tow_drake.control.gains.DepthAndSpeedGains`, with the default
    depth_integral 0.001 rad/(m s) (a quarter of the PD autopilot's: the inverse leaves
    little offset, and a larger integral overshoots a depth step).

    Attributes
    ----------
    depth_rate : float
        k_zd, pitch command per m/s of depth rate (rad s/m). Default 0.
    pitch_frequency, heading_frequency : float
        omega_n of the pitch and heading reference models (rad/s). Default 0.8, 0.5.
    pitch_damping, heading_damping : float
        zeta of the reference models (-): the thesis's lambda = 0.7.
    proportional : float
        K_p on the reference-model tracking error (1/s^2): thesis K_o = 4.
    derivative : float
        K_d (1/s): thesis K = 2.8.
    learning_rate_w, learning_rate_v : float
        Gamma_W, Gamma_V (-): thesis Gamma = 20.
    e_modification : float
        kappa (-): the thesis's r = 20. Zero switches e-modification off.
    activation_potentials : tuple of 6 floats
        Slopes a_j of the hidden sigmoids (-): the thesis's [1, 2, 4, 8, 16, 32].
    adaptation : bool
        Train and use the network. False gives the linear law exactly. Default True.
    hedging : bool
        Pseudo-control hedging of the reference models. Default True.
    """

    depth_integral: float = non_negative(0.001, "rad/(m s)")
    depth_rate: float = non_negative(0.0, "rad s/m")
    pitch_frequency: float = positive(0.8, "rad/s")
    pitch_damping: float = positive(0.7)
    heading_frequency: float = positive(0.5, "rad/s")
    heading_damping: float = positive(0.7)
    proportional: float = positive(4.0, "1/s^2")
    derivative: float = positive(2.8, "1/s")
    learning_rate_w: float = non_negative(20.0)
    learning_rate_v: float = non_negative(20.0)
    e_modification: float = non_negative(20.0)
    activation_potentials: tuple[float, ...] = field(default=ACTIVATION_POTENTIALS)
    adaptation: bool = True
    hedging: bool = True

    def __post_init__(self) -> None:
        super().__post_init__()
        slopes = tuple(float(a) for a in self.activation_potentials)
        if len(slopes) != NUM_HIDDEN or not all(a > 0.0 and math.isfinite(a) for a in slopes):
            raise ValueError(
                f"NnGains.activation_potentials must be {NUM_HIDDEN} positive slopes, "
                f"got {self.activation_potentials!r}"
            )
        self.activation_potentials = slopes
        self.adaptation = bool(self.adaptation)
        self.hedging = bool(self.hedging)

    @classmethod
    def thesis_towfish(cls, **changes) -> NnGains:
        """Thesis gains (K_p 4, K_d 2.8, zeta 0.7, Gamma 20, kappa 20) for the towfish.

        Its elevator gives q' of about 1.1 rad/s^2 per rad at 2 m/s; the reference models
        are 0.8 (pitch) and 0.5 rad/s (heading). ``changes`` override fields.
        """
        return dataclasses.replace(cls(heading_frequency=0.5), **changes)

    @classmethod
    def thesis_towing_vehicle(cls, **changes) -> NnGains:
        """Thesis gains for the towing vehicle, whose fins are four times weaker.

        Its stern planes give q' of about 0.28 rad/s^2 per rad at 2 m/s (the rudder the
        same in r'); the reference models are 0.8 (pitch) and 0.3 rad/s (heading).
        """
        return dataclasses.replace(cls(heading_frequency=0.3), **changes)


def lyapunov_vector(proportional: float, derivative: float) -> np.ndarray:
    """P b for A = [[0, 1], [-K_p, -K_d]], b = [0, 1], A^T P + P A = -I."""
    a = np.array([[0.0, 1.0], [-proportional, -derivative]])
    p = solve_continuous_lyapunov(a.T, -np.eye(2))
    return p @ np.array([0.0, 1.0])


def _wrap_angle(angle):
    """Wrap to (-pi, pi] for float; AutoDiff values pass through (small errors only)."""
    if isinstance(angle, float | np.floating):
        return (angle + math.pi) % (2 * math.pi) - math.pi
    return angle


def _clip(value, low: float, high: float):
    """min(max(value, low), high), keeping the scalar type (float or AutoDiffXd)."""
    if value < low:
        return low + 0.0 * value
    if value > high:
        return high + 0.0 * value
    return value


def _sqrt_or_zero(value):
    """sqrt, with a zero derivative at zero (AutoDiffXd)."""
    return np.sqrt(value) if value > 0.0 else 0.0 * value


# continuous-state layout: scalars, then per channel W (7) and V (6 x 6, row-major)
_NUM_W = NUM_HIDDEN + 1
_NUM_V = NUM_INPUTS * NUM_HIDDEN
_NUM_NETWORK = _NUM_W + _NUM_V


@TemplateSystem.define("NnAdaptiveController_", T_list=[float, AutoDiffXd])
def NnAdaptiveController_(T):
    """Scalar-type template of :class:`NnAdaptiveController`."""
    is_float = T is float

    class Impl(LeafSystem_[T]):
        """NN adaptive dynamic inversion for pitch and yaw; see the module docstring.

        .. pydrake_system::

            name: NnAdaptiveController
            input_ports:
            - vehicle_state
            - reference
            output_ports:
            - actuator_command
            - adaptation

        The ports ``vehicle_state``, ``reference`` and ``actuator_command`` are those of
        every controller of the scenarios' registry (see
        :class:`~tow_drake.control.PdAutopilot`); in addition:

        adaptation : output, size 10
            :data:`NnAdaptation`: per channel (pitch, then yaw) nu_ad (rad/s^2), ||W||,
            ||V||, nu_h (rad/s^2), e (rad).

        Continuous state (see :meth:`state_layout`): depth-error integral (m s), speed-error
        integral (m, with a propeller), pitch reference model [theta_r, theta_r'], heading
        reference model [psi_r, psi_r'], servo copies [rudder, plane] (rad), then per
        channel (pitch, yaw) W (7) and V (6 x 6, row-major).

        Parameters
        ----------
        params : VehicleParams
            The NOMINAL vehicle: the model of the inverse (default the thesis towfish).
        water : WaterParams
            The nominal water (default still sea water).
        gains : NnGains
            Default: ``NnGains.thesis_towfish()`` without a propeller, else
            ``NnGains.thesis_towing_vehicle()``.
        speed : float
            Design speed U (m/s) of the model. Default 2.
        depth : float
            Design depth (m). Default 3.
        tow_force : array_like, shape (3,), optional
            A steady tow force (world NED, N) the model includes.
        """

        def _construct(
            self,
            params: VehicleParams | None = None,
            water: WaterParams | None = None,
            gains: NnGains | None = None,
            speed: float = 2.0,
            depth: float = 3.0,
            tow_force=None,
            converter=None,
            _models=None,
        ):
            LeafSystem_[T].__init__(self, converter)
            self.params = require_instance("params", params, VehicleParams, default=True)
            self.water = require_instance("water", water, WaterParams, default=True)
            self.has_propeller = self.params.actuators.has_propeller
            self.gains = gains_for_vehicle(gains, NnGains, self.has_propeller)
            gains = self.gains
            self.speed = require_positive("speed", speed, "m/s")
            self.depth = float(depth)
            self.tow_force = None if tow_force is None else np.asarray(tow_force, float).copy()
            if _models is None:
                _models = design_models(
                    self.params, self.water, self.speed, self.depth, self.tow_force
                )
            self._models = _models
            self.pitch_model, self.yaw_model, self.trim_thrust = _models
            self.lyapunov = lyapunov_vector(gains.proportional, gains.derivative)
            self.slopes = np.asarray(gains.activation_potentials, dtype=float)
            actuators = self.params.actuators
            self.max_fin_angle = actuators.max_fin_angle
            self.max_fin_rate = actuators.max_fin_rate
            self.fin_time_constant = actuators.fin_time_constant
            self.max_thrust = actuators.max_thrust
            self.max_reverse_thrust = actuators.max_reverse_thrust

            self.num_actuators = 3 if self.has_propeller else 2
            self._scalars = 8 if self.has_propeller else 7
            self.num_states = self._scalars + 2 * _NUM_NETWORK
            self._state_input, self._reference_input = declare_state_and_reference_inputs(self)
            self.DeclareContinuousState(BasicVector_[T](self.default_state()))
            size = self.num_states + self.num_actuators + len(NnAdaptation.get_fields())
            model = np.zeros(size, dtype=float if is_float else object)
            self._law_cache = self.DeclareCacheEntry(
                "law",
                ValueProducer(allocate=AbstractValue.Make(model).Clone, calc=self._calc_law),
            )
            self.DeclareVectorOutputPort(
                "actuator_command",
                self.num_actuators,
                self._calc_command,
                prerequisites_of_calc={self._law_cache.ticket()},
            )
            self.DeclareVectorOutputPort(
                "adaptation",
                len(NnAdaptation.get_fields()),
                self._calc_adaptation,
                prerequisites_of_calc={self._law_cache.ticket()},
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(
                self,
                other.params,
                other.water,
                other.gains,
                other.speed,
                other.depth,
                other.tow_force,
                converter=converter,
                _models=other._models,
            )

        # ---- state layout ---------------------------------------------------------
        def state_layout(self) -> dict[str, slice]:
            """Slices of the continuous state by name."""
            s = 2 if self.has_propeller else 1
            layout = {"depth_integral": slice(0, 1)}
            if self.has_propeller:
                layout["speed_integral"] = slice(1, 2)
            layout.update(
                pitch_reference=slice(s, s + 2),
                yaw_reference=slice(s + 2, s + 4),
                servo=slice(s + 4, s + 6),
            )
            for k, name in enumerate(("pitch", "yaw")):
                start = self._scalars + k * _NUM_NETWORK
                layout[f"{name}_w"] = slice(start, start + _NUM_W)
                layout[f"{name}_v"] = slice(start + _NUM_W, start + _NUM_NETWORK)
            return layout

        def default_state(self) -> np.ndarray:
            """The design point: integrals 0, references and servos at trim, weights 0."""
            x = np.zeros(self.num_states)
            layout = self.state_layout()
            x[layout["pitch_reference"]] = [self.pitch_model.design[4], 0.0]
            x[layout["servo"]] = [self.yaw_model.trim_deflection, self.pitch_model.trim_deflection]
            return x

        def set_trim(self, context, trim: ControllerTrim) -> None:
            """Start at ``trim``: reference models at its state, the servo copy at its fins.

            Rudder zero, the stern plane or elevator at ``trim.fin``; integrals and
            weights zero (:meth:`set_initial_state`).
            """
            self.set_initial_state(context, trim.state, servo=[0.0, trim.fin])

        def set_initial_state(self, context, vehicle_state=None, servo=None) -> None:
            """Start the reference models at a vehicle state and the servos at ``servo``.

            Integrals and weights are zeroed. ``servo`` = [rudder, plane] (rad), the trim
            deflections by default.
            """
            x = self.default_state()
            layout = self.state_layout()
            if vehicle_state is not None:
                s = VehicleState(np.asarray(vehicle_state, dtype=float))
                x[layout["pitch_reference"]] = [s.theta, s.q]
                x[layout["yaw_reference"]] = [s.psi, s.r]
            if servo is not None:
                x[layout["servo"]] = np.asarray(servo, dtype=float)
            context.SetContinuousState(x)

        # ---- the law ----------------------------------------------------------------
        def _network(self, weights, x_bar):
            """nu_ad, sigma (7), sigma' (7 x 6) for W (7), V (6, 6) and inputs x_bar (6)."""
            w = weights[:_NUM_W]
            v = weights[_NUM_W:].reshape(NUM_INPUTS, NUM_HIDDEN)
            z = v.T @ x_bar
            hidden = 1.0 / (1.0 + np.exp(-self.slopes * z))
            sigma = np.concatenate([[1.0 + 0.0 * hidden[0]], hidden])
            slope = self.slopes * hidden * (1.0 - hidden)
            sigma_prime = np.vstack([np.zeros((1, NUM_HIDDEN)) * hidden[0], np.diag(slope)])
            return w @ sigma, sigma, sigma_prime, w, v, z

        def _calc_law(self, context, value: AbstractValue) -> None:
            g = self.gains
            xc = context.get_continuous_state_vector().CopyToVector()
            state = self._state_input.Eval(context)
            s = VehicleState(state)
            ref = AutopilotReference(self._reference_input.Eval(context))
            layout = self.state_layout()
            out = np.zeros(len(value.get_value()), dtype=xc.dtype)
            rates = np.zeros(self.num_states, dtype=xc.dtype) * xc[0]

            # outer loop: depth -> pitch command
            depth_error = ref.depth - s.z
            integral = xc[layout["depth_integral"]][0]
            theta0 = self.pitch_model.design[4]
            depth_rate = -s.u * np.sin(s.theta) + (
                s.v * np.sin(s.phi) + s.w * np.cos(s.phi)
            ) * np.cos(s.theta)
            theta_c = (
                theta0
                - g.depth * depth_error
                + g.depth_rate * depth_rate
                - g.depth_integral * integral
            )
            limit = g.max_pitch_command
            saturated = (theta_c >= limit and depth_error < 0) or (
                theta_c <= -limit and depth_error > 0
            )
            theta_c = _clip(theta_c, -limit, limit)
            rates[layout["depth_integral"]] = 0.0 * depth_error if saturated else depth_error

            u = self.pitch_model.design[6]  # the design surge velocity u_0 (m/s)
            rudder_m, plane_m = xc[layout["servo"]]
            results = {}
            for name, model, command, angle, rate, ref_slice, servo_m, signals in (
                (
                    "pitch",
                    self.pitch_model,
                    theta_c,
                    s.theta,
                    s.q,
                    layout["pitch_reference"],
                    plane_m,
                    [
                        (s.theta - theta0) / limit if limit > 0 else 0.0 * s.theta,
                        s.q / 0.1,
                        (s.w - self.pitch_model.design[8]) / (0.1 * u),
                        (s.u - u) / (0.25 * u),
                    ],
                ),
                (
                    "yaw",
                    self.yaw_model,
                    ref.heading,
                    s.psi,
                    s.r,
                    layout["yaw_reference"],
                    rudder_m,
                    [s.v / (0.1 * u), s.r / 0.1, s.phi / 0.1, (s.u - u) / (0.25 * u)],
                ),
            ):
                x_r, x_r_rate = xc[ref_slice]
                if name == "pitch":
                    omega, zeta = g.pitch_frequency, g.pitch_damping
                else:
                    omega, zeta = g.heading_frequency, g.heading_damping
                nu_crm = omega * omega * _wrap_angle(command - x_r) - 2.0 * zeta * omega * x_r_rate
                angle_error = _wrap_angle(x_r - angle)
                rate_error = x_r_rate - rate
                nu_pd = g.proportional * angle_error + g.derivative * rate_error
                nu_linear = nu_crm + nu_pd
                x_bar = np.array([1.0 + 0.0 * nu_linear, *signals, nu_linear / 0.1])
                w_slice, v_slice = layout[f"{name}_w"], layout[f"{name}_v"]
                weights = np.concatenate([xc[w_slice], xc[v_slice]])
                if g.adaptation:
                    nu_ad, sigma, sigma_prime, w, v, z = self._network(weights, x_bar)
                else:
                    nu_ad = 0.0 * nu_linear
                nu = nu_linear - nu_ad
                f_hat = model.f_hat(state)
                g_hat = model.g_hat(state)
                delta = (nu - f_hat) / g_hat
                # what the servo can follow now: angle limit, then the rate limit
                target = _clip(delta, -self.max_fin_angle, self.max_fin_angle)
                step = self.max_fin_rate * self.fin_time_constant
                achieved = servo_m + _clip(target - servo_m, -step, step)
                nu_h = g_hat * (delta - achieved) if g.hedging else 0.0 * delta
                rates[ref_slice] = [x_r_rate, nu_crm - nu_h]
                servo_rate = _clip(
                    (target - servo_m) / self.fin_time_constant,
                    -self.max_fin_rate,
                    self.max_fin_rate,
                )
                if g.adaptation:
                    zeta_e = self.lyapunov[0] * angle_error + self.lyapunov[1] * rate_error
                    damping = g.e_modification * abs(zeta_e)
                    w_rate = -g.learning_rate_w * ((sigma - sigma_prime @ z) * zeta_e + damping * w)
                    v_rate = -g.learning_rate_v * (
                        np.outer(x_bar, zeta_e * (w @ sigma_prime)) + damping * v
                    )
                    rates[w_slice] = w_rate
                    rates[v_slice] = v_rate.ravel()
                    norm_w = _sqrt_or_zero(w @ w)
                    norm_v = _sqrt_or_zero(np.sum(v * v))
                else:
                    norm_w = _sqrt_or_zero(xc[w_slice] @ xc[w_slice])
                    norm_v = _sqrt_or_zero(xc[v_slice] @ xc[v_slice])
                results[name] = (delta, servo_rate, nu_ad, norm_w, norm_v, nu_h, angle_error)
            servo = layout["servo"]
            rates[servo] = [results["yaw"][1], results["pitch"][1]]
            fins = [results["yaw"][0], results["pitch"][0]]
            if self.has_propeller:
                speed_error = ref.speed - s.u
                ratio = ref.speed / u
                thrust = (
                    self.trim_thrust * ratio * abs(ratio)
                    + g.speed * speed_error
                    + g.speed_integral * xc[layout["speed_integral"]][0]
                )
                saturated = (thrust >= self.max_thrust and speed_error > 0) or (
                    thrust <= -self.max_reverse_thrust and speed_error < 0
                )
                rates[layout["speed_integral"]] = 0.0 * speed_error if saturated else speed_error
                command = [thrust, *fins]
            else:
                command = fins
            n = self.num_states
            out[:n] = rates
            out[n : n + self.num_actuators] = command
            out[n + self.num_actuators :] = [*results["pitch"][2:], *results["yaw"][2:]]
            value.set_value(out)

        def _calc_command(self, context, output: BasicVector_[T]):
            law = self._law_cache.Eval(context)
            n = self.num_states
            output.SetFromVector(law[n : n + self.num_actuators])

        def _calc_adaptation(self, context, output: BasicVector_[T]):
            law = self._law_cache.Eval(context)
            output.SetFromVector(law[self.num_states + self.num_actuators :])

        def DoCalcTimeDerivatives(self, context, derivatives):
            law = self._law_cache.Eval(context)
            derivatives.get_mutable_vector().SetFromVector(law[: self.num_states])

    return Impl


NnAdaptiveController = NnAdaptiveController_[None]
"""The float instantiation: ``NnAdaptiveController(params, water, gains, speed=2.0)``."""

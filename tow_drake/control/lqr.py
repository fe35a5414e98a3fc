"""An LQR for the towfish's depth, pitch and heading, designed on the coupled towed system.

Design (:func:`design_towfish_lqr`)
-----------------------------------
The plant is the LINEARISED COUPLED system about a steady straight tow: towing vehicle
with its own controller, ANCF cable, towfish (with its fin servos), the towfish's loop
broken at its rudder and elevator commands (the model's inputs), its heading command
(pure pursuit of the tow point, a function of the positions) as an output, the steady
motion's neutral modes removed (positions relative to the towing vehicle). In it the
towfish's heading ``psi`` is replaced by the heading error ``e_psi = psi - psi_d(x)``
(a change of coordinates, ``psi_d`` does not depend on ``psi``), and the plant is
augmented with the integrals of the depth and heading errors for offset-free tracking:

    xi_z' = z_d - z,        xi_psi' = wrap(psi_d - psi)          (m s, rad s)

The infinite-horizon LQR ``u = -K [x; xi]`` minimises ``J = int (x^T Q x + u^T R u) dt``
(``control.lqr(..., method="scipy")``, whose solver balances the Hamiltonian: the SI
model needs no rescaling; the Riccati equation's residual is checked against the size of
its terms, below 1e-6, measured 2e-10 at 20 elements). Q and R follow Bryson's rule from
the acceptable values of :class:`LqrDesign`: each weighted signal ``s`` with acceptable
magnitude ``s_max`` gets ``1 / s_max^2`` on the diagonal; Q weights only the towfish's
depth error, roll, pitch, heading error and the two integrals, R the rudder and the
elevator (rad).

Output feedback (what runs in the Diagram)
------------------------------------------
The controller sees only the towfish's own state (its ``vehicle_state`` input, no fin
angles, no cable, no towing vehicle) and its reference. The full-state gain ``K`` is
therefore TRUNCATED to the towfish's own measured states ``[z, phi, theta, psi, u, v, w,
p, q, r]`` (``psi`` as the heading error) and the two integrals; the gains on the cable,
the towing vehicle, the towfish's position along and across track and its servo states
are dropped. The truncated law is a static output feedback, not the optimal one: the
design checks it on the coupled linear model (``A_a - B_a K_truncated``) and refuses
(ValueError) if it is not stable; its eigenvalues are kept
(:attr:`TowfishLqrGains.closed_loop_eigenvalues`).

The law (:class:`LqrController`)
--------------------------------
With the trim ``x_trim`` (the towfish's 12 states in the steady tow) and ``u_trim``
([rudder, elevator] there) from :meth:`LqrController.set_trim`:

    e  = [sat(z - z_d, +-e_max), phi - phi_t, theta - theta_t, wrap(psi - psi_d),
          u - u_t, v - v_t, w - w_t, p - p_t, q - q_t, r - r_t]
    v  = u_trim - K_x e - K_i xi,     command = sat(v, +-delta_max)   ([rudder, elevator])

with ``xi_z' = -sat(z - z_d, +-e_max)``: the depth error is clipped to
``LqrDesign.max_depth_error`` (a bounded pitch for a large depth change, as PD's pitch
command limit). Anti-windup by conditional integration: each integral is tied to its
actuator (depth to the elevator, heading to the rudder) and stops while that actuator's
command ``v`` is beyond its limit and the integral's rate would drive it further out. The
limits are the vehicle's (:class:`~tow_drake.params.ActuatorParams`).

Measured (the defaults of :class:`LqrDesign`, 2 m/s, 20 elements, towing vehicle under
the thesis PD): K_x rudder row 1.17 (phi), -1.97 (psi), 1.05 (v), 0.12 (p), -0.56 (r),
elevator row 0.49 (z), -2.70 (theta), -0.21 (u), -0.54 (w), -0.93 (q); K_i 0.087 1/s
(rudder, heading), -0.035 rad/(m s) (elevator, depth); the truncated law's slowest
closed-loop eigenvalues -0.0067 +- 0.0172j (the towing vehicle's PD depth loop), -0.0158,
-0.0206 1/s (the towfish's integrals with the cable). A 2 m depth step in a straight tow
(10 elements) settles within 0.1 m in 13.7 s, pitch at most 16 deg.

Symbols: SNAME; subscript d a command, t the trim; xi an integral. Units SI, angles rad.
"""

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from tow_drake._validation import Validated, positive, require_instance
from tow_drake.control.trim import ControllerTrim
from tow_drake.linearization.model import LinearModel
from tow_drake.params import VehicleParams
from tow_drake.ports import declare_state_and_reference_inputs
from tow_drake.signals import AutopilotReference, VehicleState

__all__ = [
    "MEASURED_STATES",
    "LqrController",
    "LqrController_",
    "LqrDesign",
    "TowfishLqrGains",
    "design_towfish_lqr",
    "quadratic_cost",
    "remove_states",
]

MEASURED_STATES = ("z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
"""The towfish's states the law feeds back (its ``vehicle_state`` less x and y)."""

COMMANDS = ("rudder", "elevator")
"""The law's outputs, in the towfish's actuator command order (rad)."""

WEIGHTED = ("depth_error", "roll", "pitch", "heading_error", "depth_integral", "heading_integral")
"""The signals Q weights, in :func:`quadratic_cost`'s order."""

RICCATI_TOLERANCE = 1e-6  # Riccati residual accepted, relative to the size of its terms


@dataclass
class LqrDesign(Validated):
    """Bryson's-rule weights of the towfish LQR: the acceptable value of each signal.

    Q = diag(1 / s_max^2) on the weighted signals (zero elsewhere), R = diag(1 /
    delta_max^2) on the fins: a signal at its acceptable value costs 1 per second.

    Attributes
    ----------
    depth_error : float
        Acceptable depth error z - z_d (m). Default 1.0: half the 2 m step the towfish
        is asked for in the tests.
    roll : float
        Acceptable roll phi (rad). Default 0.0873 (5 deg).
    pitch : float
        Acceptable pitch deviation from the trim theta - theta_t (rad). Default 0.0873
        (5 deg): the towfish's sensors want a level platform.
    heading_error : float
        Acceptable heading error psi - psi_d (rad). Default 0.0873 (5 deg).
    depth_integral : float
        Acceptable integral of the depth error (m s). Default 5.0 (0.5 m for 10 s).
    heading_integral : float
        Acceptable integral of the heading error (rad s). Default 2.0 (5 deg for 23 s).
    rudder, elevator : float
        Acceptable fin deflections from the trim (rad). Default 0.1745 (10 deg), 40 % of
        the fins' 25 deg limit.
    max_depth_error : float
        Not a weight: the depth error the law sees (and integrates) is clipped to
        +-max_depth_error (m), so that a large depth change asks for a bounded pitch (the
        LQR's pitch per metre of depth error is about 0.18 rad/m with the defaults: 15 deg
        at 1.5 m), as PD's pitch command limit does. Default 1.5. Inactive near the
        trim: the linear model and the design do not see it.
    """

    depth_error: float = positive(1.0, "m")
    roll: float = positive(0.0873, "rad")
    pitch: float = positive(0.0873, "rad")
    heading_error: float = positive(0.0873, "rad")
    depth_integral: float = positive(5.0, "m s")
    heading_integral: float = positive(2.0, "rad s")
    rudder: float = positive(0.1745, "rad")
    elevator: float = positive(0.1745, "rad")
    max_depth_error: float = positive(1.5, "m")

    @property
    def state_weights(self) -> np.ndarray:
        """Q's diagonal on :data:`WEIGHTED` (1/m^2, 1/rad^2, ..., 1/(m s)^2, 1/(rad s)^2)."""
        return 1.0 / np.array([getattr(self, name) for name in WEIGHTED]) ** 2

    @property
    def input_weights(self) -> np.ndarray:
        """R's diagonal on [rudder, elevator] (1/rad^2)."""
        return 1.0 / np.array([self.rudder, self.elevator]) ** 2


@dataclass
class TowfishLqrGains:
    """A towfish LQR designed by :func:`design_towfish_lqr`.

    Attributes
    ----------
    state_gain : ndarray, shape (2, 10)
        K_x on :data:`MEASURED_STATES` ([rudder, elevator] rows; rad per m, rad per rad,
        rad per m/s, rad per rad/s); the ``psi`` column acts on the heading error.
    integral_gain : ndarray, shape (2, 2)
        K_i on [xi_z (m s), xi_psi (rad s)] (rad/(m s), 1/s).
    trim_state : ndarray, shape (12,)
        The towfish's [eta, nu] at the design's steady tow (m, rad, m/s, rad/s).
    trim_command : ndarray, shape (2,)
        [rudder, elevator] there (rad).
    design : LqrDesign
        The weights.
    Q, R : ndarray
        The weights on the augmented state and on the inputs (the design model's order).
    full_gain : ndarray, shape (2, n + 2)
        The full-state LQR gain on the augmented design model.
    full_eigenvalues : ndarray
        Closed-loop eigenvalues with the full-state gain (1/s).
    closed_loop_eigenvalues : ndarray
        Closed-loop eigenvalues of the coupled linear model with the truncated gains, the
        law that runs (1/s); all in the left half-plane.
    A, B : ndarray
        The augmented design model (heading-error coordinates, integrals last).
    state_names : list of str
        Its states.
    tow_speed : float
        The steady tow's speed of the design (m/s).
    notes : list of str
        How the design was made.
    """

    state_gain: np.ndarray
    integral_gain: np.ndarray
    trim_state: np.ndarray
    trim_command: np.ndarray
    design: LqrDesign
    Q: np.ndarray
    R: np.ndarray
    full_gain: np.ndarray
    full_eigenvalues: np.ndarray
    closed_loop_eigenvalues: np.ndarray
    A: np.ndarray
    B: np.ndarray
    state_names: list[str]
    tow_speed: float = 0.0
    notes: list[str] = field(default_factory=list)

    @property
    def truncated_gain(self) -> np.ndarray:
        """The law's gain on the augmented design model: ``full_gain`` with every column
        but the measured states' and the integrals' set to zero."""
        gain = np.zeros_like(self.full_gain)
        columns = self.measured_columns
        gain[:, columns] = self.full_gain[:, columns]
        return gain

    @property
    def measured_columns(self) -> list[int]:
        """Columns of the design model's state the law uses (measured states, integrals)."""
        names = [f"towfish.{name}" for name in MEASURED_STATES]
        count = len(self.state_names)
        return [self.state_names.index(name) for name in names] + [count - 2, count - 1]

    def slowest_eigenvalues(self, count: int = 6) -> np.ndarray:
        """The ``count`` closed-loop eigenvalues (truncated law) nearest the imaginary axis."""
        values = self.closed_loop_eigenvalues
        return values[np.argsort(-values.real)][:count]


def remove_states(model: LinearModel, prefix: str) -> LinearModel:
    """``model`` without the states whose name starts with ``prefix``.

    Exact only for states that nothing else depends on (e.g. a controller whose output
    has been cut by a broken loop): ValueError if any kept state's or output's equation
    reads them.
    """
    drop = [i for i, name in enumerate(model.state_names) if name.startswith(prefix)]
    keep = [i for i in range(model.num_states) if i not in drop]
    if drop and (np.any(model.A[np.ix_(keep, drop)]) or np.any(model.C[:, drop])):
        raise ValueError(f"the states {prefix!r}* feed the rest of the model: cannot remove them")
    return dataclasses.replace(
        model,
        A=model.A[np.ix_(keep, keep)],
        B=model.B[keep],
        C=model.C[:, keep],
        state_names=[model.state_names[i] for i in keep],
        state_units=[model.state_units[i] for i in keep],
        x0=model.x0[keep],
        drift=model.drift[keep],
        residual=model.residual[keep],
        neutral_modes={name: vector[keep] for name, vector in model.neutral_modes.items()},
        diagram_state_indices=model.diagram_state_indices[keep],
        notes=[*model.notes, f"states {prefix}* removed ({len(drop)})"],
    )


def design_towfish_lqr(plant: LinearModel, design: LqrDesign | None = None) -> TowfishLqrGains:
    """The towfish LQR on the coupled linear model ``plant`` (module docstring).

    Parameters
    ----------
    plant : LinearModel
        The coupled towed system about a steady straight tow with the towfish's loop open:
        inputs ``"towfish_rudder_injected"`` and ``"towfish_elevator_injected"`` (rad, the
        fin commands), states ``"towfish.<state>"`` for every one of
        :data:`MEASURED_STATES` and ``"towfish.rudder"``, ``"towfish.elevator"`` (the
        servos' angles), an output ``"towfish_heading_command"`` (rad, the linearised
        heading reference; zero without pursuit), no neutral modes and no state of a
        controller of the towfish.
    design : LqrDesign, optional
        The weights; default :class:`LqrDesign`.

    Returns
    -------
    TowfishLqrGains

    Raises
    ------
    ValueError
        A plant without the signals above or with neutral modes; a Riccati solution whose
        residual exceeds 1e-6 of its terms; a truncated law that does not stabilise the coupled
        model (its worst eigenvalue named).
    """
    import control

    design = LqrDesign() if design is None else design
    if plant.neutral_modes:
        raise ValueError(
            f"remove the neutral modes {sorted(plant.neutral_modes)} first "
            "(LinearModel.without_neutral_modes): they are not stabilisable"
        )
    inputs = [plant.input_index(f"towfish_{name}_injected") for name in COMMANDS]
    names = list(plant.state_names)
    n = len(names)
    index = {name: plant.state_index(f"towfish.{name}") for name in MEASURED_STATES}
    for servo in COMMANDS:
        plant.state_index(f"towfish.{servo}")
    heading_command = plant.C[plant.output_index("towfish_heading_command")]
    i_z, i_psi = index["z"], index["psi"]
    if abs(heading_command[i_psi]) > 1e-9:
        raise ValueError("the heading command must not depend on the towfish's own heading")
    # heading-error coordinates: x' = T x, row psi -> psi - psi_d(x)
    transform = np.eye(n)
    transform[i_psi] -= heading_command
    inverse = np.linalg.inv(transform)
    a_plant = transform @ plant.A @ inverse
    b_plant = transform @ plant.B[:, inputs]
    names[i_psi] = "towfish.psi"  # now the heading error psi - psi_d
    # augmented with xi_z' = -(z - z_d), xi_psi' = -(psi - psi_d)
    a_aug = np.zeros((n + 2, n + 2))
    a_aug[:n, :n] = a_plant
    a_aug[n, i_z] = -1.0
    a_aug[n + 1, i_psi] = -1.0
    b_aug = np.vstack([b_plant, np.zeros((2, 2))])
    weighted = [i_z, index["phi"], index["theta"], i_psi, n, n + 1]
    q = np.zeros((n + 2, n + 2))
    q[weighted, weighted] = design.state_weights
    r = np.diag(design.input_weights)
    # scipy's solver balances the Hamiltonian itself: on the SI model (no rescaling) the
    # residual is 2e-10 of the equation's terms at 20 elements (slycot is not used: it
    # gave wrong gains on unscaled SI models of this project)
    gain, riccati, _ = control.lqr(a_aug, b_aug, q, r, method="scipy")
    gain, riccati = np.asarray(gain), np.asarray(riccati)
    quadratic = riccati @ b_aug @ np.linalg.solve(r, b_aug.T @ riccati)
    residual = a_aug.T @ riccati + riccati @ a_aug - quadratic + q
    size = 2.0 * np.max(np.abs(a_aug.T @ riccati)) + np.max(np.abs(quadratic)) + np.max(q)
    relative = float(np.max(np.abs(residual)) / size)
    if not relative <= RICCATI_TOLERANCE:
        raise ValueError(
            f"the Riccati solution's relative residual {relative:.3g} exceeds "
            f"{RICCATI_TOLERANCE:g}: rescale the model's states"
        )
    full_eigenvalues = np.linalg.eigvals(a_aug - b_aug @ gain)
    augmented_names = [*names, "xi_z", "xi_psi"]
    gains = TowfishLqrGains(
        state_gain=np.zeros((2, len(MEASURED_STATES))),
        integral_gain=np.zeros((2, 2)),
        trim_state=np.zeros(12),
        trim_command=np.array([plant.x0[plant.state_index(f"towfish.{c}")] for c in COMMANDS]),
        design=design,
        Q=q,
        R=r,
        full_gain=gain,
        full_eigenvalues=full_eigenvalues,
        closed_loop_eigenvalues=np.zeros(0),
        A=a_aug,
        B=b_aug,
        state_names=augmented_names,
        notes=[
            *plant.notes,
            f"LQR (scipy) on {n} + 2 states, relative Riccati residual {relative:.2g}",
            "gains truncated to the towfish's measured states and the integrals",
        ],
    )
    truncated = gains.truncated_gain
    closed = np.linalg.eigvals(a_aug - b_aug @ truncated)
    worst = closed[np.argmax(closed.real)]
    if not worst.real < 0.0:
        raise ValueError(
            "the LQR truncated to the towfish's own states does not stabilise the coupled "
            f"model: eigenvalue {worst:.4g} 1/s; change the LqrDesign weights"
        )
    gains.closed_loop_eigenvalues = closed
    gains.state_gain = truncated[:, [index[name] for name in MEASURED_STATES]]
    gains.integral_gain = truncated[:, [n, n + 1]]
    # the towfish's absolute states at the operating point (positions: x and y are
    # relative after the neutral modes' removal and are not used by the law)
    trim = np.zeros(12)
    for k, name in enumerate(VehicleState.get_fields()):
        if name in index:
            trim[k] = plant.x0[index[name]]
    gains.trim_state = trim
    return gains


def quadratic_cost(
    design: LqrDesign, times: np.ndarray, signals: np.ndarray, fins: np.ndarray
) -> float:
    """``J = int (s^T Q s + d^T R d) dt`` of a run, by the trapezoidal rule.

    Parameters
    ----------
    design : LqrDesign
        Its weights (Bryson's rule).
    times : ndarray, shape (N,)
        Sample times (s).
    signals : ndarray, shape (6, N)
        :data:`WEIGHTED`: depth error (m), roll, pitch deviation, heading error (rad),
        the integrals of the depth error (m s) and of the heading error (rad s).
    fins : ndarray, shape (2, N)
        [rudder, elevator] deviations from the trim (rad).

    Returns
    -------
    float
        J (s: each term is dimensionless per second).
    """
    signals, fins = np.asarray(signals, dtype=float), np.asarray(fins, dtype=float)
    rate = design.state_weights @ signals**2 + design.input_weights @ fins**2
    return float(np.sum(0.5 * (rate[1:] + rate[:-1]) * np.diff(times)))


def _wrap(angle):
    """``angle`` wrapped to (-pi, pi] (rad); for AutoDiffXd the derivatives pass unchanged."""
    value = angle if isinstance(angle, float | np.floating) else angle.value()
    return angle - 2.0 * math.pi * math.floor((value + math.pi) / (2.0 * math.pi))


def _value(x) -> float:
    return float(x) if isinstance(x, float | np.floating | int) else x.value()


@TemplateSystem.define("LqrController_", T_list=[float, AutoDiffXd])
def LqrController_(T):
    """Scalar-type template of :class:`LqrController`."""

    class Impl(LeafSystem_[T]):
        """The towfish LQR (module docstring): depth, pitch and heading by both fins.

        .. pydrake_system::

            name: LqrController
            input_ports:
            - vehicle_state
            - reference
            output_ports:
            - actuator_command

        The ports of every controller of the scenarios' registry; ``reference`` is
        [depth (m), heading (rad), speed (ignored)], ``actuator_command`` [rudder,
        elevator] (rad) within the vehicle's fin limit.

        Continuous state: [xi_z (m s), xi_psi (rad s)]. Numeric parameter (per context,
        :meth:`set_trim`): the trim [x_trim (12), u_trim (2)].

        Parameters
        ----------
        gains : TowfishLqrGains
            From :func:`design_towfish_lqr`; its trim is the parameters' default.
        params : VehicleParams
            The towfish (its fin limit); it must have no propeller.
        """

        def _construct(self, gains: TowfishLqrGains, params: VehicleParams, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self.gains = require_instance("gains", gains, TowfishLqrGains)
            self.params = require_instance("params", params, VehicleParams)
            if params.actuators.has_propeller:
                raise ValueError("LqrController steers a towfish: params must have no propeller")
            self.max_fin_angle = params.actuators.max_fin_angle
            self._state_input, self._reference_input = declare_state_and_reference_inputs(self)
            self.DeclareContinuousState(2)
            default = np.concatenate([gains.trim_state, gains.trim_command])
            self._trim_index = self.DeclareNumericParameter(BasicVector_[T](default))
            self.DeclareVectorOutputPort("actuator_command", 2, self._calc_command)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.gains, other.params, converter=converter)

        def _law(self, context):
            """(unsaturated command [rudder, elevator], integral rates)."""
            x = VehicleState(self._state_input.Eval(context))
            ref = AutopilotReference(self._reference_input.Eval(context))
            trim = context.get_numeric_parameter(self._trim_index).CopyToVector()
            xi = context.get_continuous_state_vector().CopyToVector()
            x_trim, u_trim = trim[:12], trim[12:]
            heading_error = _wrap(x.psi - ref.heading)
            limit = self.gains.design.max_depth_error
            depth_error = min(max(x.z - ref.depth, -limit), limit)
            error = [
                depth_error,
                x.phi - x_trim[3],
                x.theta - x_trim[4],
                heading_error,
                *(x[k] - x_trim[k] for k in range(6, 12)),
            ]
            k_x, k_i = self.gains.state_gain, self.gains.integral_gain
            command = [
                u_trim[j]
                - sum(k_x[j, i] * error[i] for i in range(len(error)))
                - k_i[j, 0] * xi[0]
                - k_i[j, 1] * xi[1]
                for j in range(2)
            ]
            return command, [-depth_error, -heading_error]

        def _calc_command(self, context, output: BasicVector_[T]):
            command, _ = self._law(context)
            limit = self.max_fin_angle
            output.SetFromVector([min(max(c, -limit), limit) for c in command])

        def DoCalcTimeDerivatives(self, context, derivatives):
            command, rates = self._law(context)
            limit, k_i = self.max_fin_angle, self.gains.integral_gain
            result = []
            # integral i drives its actuator j: depth (0) the elevator (1), heading (1)
            # the rudder (0); stop it while j is saturated and it pushes j further out
            for i, j in ((0, 1), (1, 0)):
                push = -k_i[j, i] * _value(rates[i])
                level = _value(command[j])
                saturated = (level >= limit and push > 0.0) or (level <= -limit and push < 0.0)
                result.append(0.0 * rates[i] if saturated else rates[i])
            derivatives.get_mutable_vector().SetFromVector(result)

        def set_trim(self, context, trim: ControllerTrim) -> None:
            """Take the towfish's trim (its 12 states and elevator) and zero the integrals.

            Without ``trim.state`` the design's trim is kept and only the pitch, surge and
            elevator are replaced. The rudder's trim is the design's (0 in a straight tow).
            """
            values = np.concatenate([self.gains.trim_state, self.gains.trim_command])
            if trim.state is not None:
                values[:12] = trim.state
            else:
                values[4], values[6] = trim.pitch, trim.surge
            values[12 + COMMANDS.index("elevator")] = trim.fin
            context.get_mutable_numeric_parameter(self._trim_index).SetFromVector(values)
            context.SetContinuousState(np.zeros(2))

    return Impl


LqrController = LqrController_[None]
"""The float instantiation."""

"""A 6-DOF marine vehicle (towing vehicle or towfish) as a Drake LeafSystem.

Fossen's (2021) equations of motion, with the water moving at the current velocity:

    eta' = J(eta) nu
    M_RB nu' + C_RB(nu) nu + M_A nu_r' + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta)
        = tau_actuators + tau_tow + tau_waves

Symbols
-------
eta = [x, y, z, phi, theta, psi] : NED position (m) and Euler angles zyx (rad)
nu = [u, v, w, p, q, r] : body-frame velocity (m/s, rad/s)
nu_r = nu - [R^T v_c; 0] : velocity relative to the current v_c (world NED, m/s)
M_RB, M_A : rigid-body and added mass matrices about the body origin (kg, kg m, kg m^2)
C_RB, C_A : their Coriolis-centripetal matrices (Fossen 2021, eq. 3.46); C_A(nu_r) nu_r
    holds the Munk moments
D(nu_r) nu_r : drag and lift of hull and fins (:func:`tow_drake.vehicles.hull.hydrodynamic_forces`)
g(eta) : weight and buoyancy (:func:`tow_drake.vehicles.hull.restoring_forces`), buoyancy lost as
    the hull breaks the surface z = 0
tau_waves : an external wrench [X, Y, Z, K, M, N] (body axes, N and N m about the body
    origin) at the optional ``wave_wrench`` input (the wave loads of
    :class:`~tow_drake.sea.hull_wave_loads.HullWaveLoads`); absent by default
J(eta) = diag(R_nb, T_Theta) : Euler-angle kinematics. T_Theta is singular at
    theta = +-90 deg (pitch straight up or down); the derivative raises there. A towed
    vehicle never gets near it; use a quaternion model for vehicles that do.

The actuator states follow their commands with saturated first-order dynamics: thrust
T' = (sat(T_c) - T) / tau_T, deflections delta' = sat_rate((sat(delta_c) - delta) / tau).

The rigid-body inertia from :class:`~tow_drake.params.VehicleParams` is about the centre of
mass and is moved to the body origin by the parallel-axis theorem (Fossen 2021, eq. 3.37).

The equations are evaluated by the compiled kernels of :mod:`tow_drake.vehicles.dynamics`
(float) or the same code uncompiled (AutoDiffXd). The model is linear in the tow force F:
with J = [I_3, -S(r_T)] (tow point r_T, body axes) and M = M_RB + M_A,

    nu' = nu'_free(x, v_c) + M^-1 J^T R^T F,

and the tow point's world acceleration is a_free + W F with the mobility
W = R J M^-1 J^T R^T (1/kg): the ``tow_point_mobility`` output, for an implicit cable tie.
The wave wrench is part of nu'_free, so a_free includes it.
"""

import math

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector_, LeafSystem_, ValueProducer
from pydrake.systems.scalar_conversion import TemplateSystem

from tow_drake.params import VehicleParams, WaterParams
from tow_drake.signals import (
    NUM_RIGID_STATES,
    TowfishActuators,
    TowingVehicleActuators,
    VehicleState,
)
from tow_drake.vehicles.dynamics import (
    FREE_NU_DOT,
    FREE_SIZE,
    MOBILITY_SIZE,
    VehicleDynamics,
    derivative_from_free,
    free_dynamics_kernel,
    mobility_from_free,
    rigid_body_mass_matrix,
    tow_point_kernel,
)
from tow_drake.vehicles.hull import HullModel
from tow_drake.vehicles.kinematics import rotation_matrix

__all__ = ["MarineVehicle", "MarineVehicle_", "rigid_body_mass_matrix"]


@TemplateSystem.define("MarineVehicle_", T_list=[float, AutoDiffXd])
def MarineVehicle_(T):
    """Scalar-type template of :class:`MarineVehicle` (float and AutoDiffXd)."""
    is_float = T is float
    float_vector = BasicVector_[float]

    class Impl(LeafSystem_[T]):
        """A 6-DOF marine vehicle in Fossen's form; see the module docstring.

        .. pydrake_system::

            name: MarineVehicle
            input_ports:
            - actuator_command
            - tow_force
            - current
            - wave_wrench
            output_ports:
            - state
            - tow_point_kinematics
            - actuator_state
            - tow_point_mobility

        Ports
        -----
        actuator_command : input, size 3 with a propeller, else 2
            [thrust (N), rudder (rad), stern plane (rad)], or [rudder, elevator] (rad)
            for a towfish. Zero when unconnected.
        tow_force : input, size 3
            Force on the vehicle at its tow point, world NED (N): what
            ``AncfCable``'s end force outputs give. Zero when unconnected.
        current : input, size 3
            Current velocity, world NED (m/s). ``water.current`` when unconnected.
        wave_wrench : input, size 6, only with ``wave_wrench_input=True``
            [X, Y, Z, K, M, N] in body axes, about the body origin (N, N m), added to the
            generalized forces (and so to the free acceleration of
            ``tow_point_mobility``). Zero when unconnected.
        state : output, size 12
            [eta, nu] = [x, y, z, phi, theta, psi, u, v, w, p, q, r] (m, rad, m/s, rad/s).
        tow_point_kinematics : output, size 6
            World position (m) and velocity (m/s) of the tow point, NED: what
            ``AncfCable``'s end kinematics inputs take.
        actuator_state : output, size 3 or 2
            The actual thrust (N) and deflections (rad).
        tow_point_mobility : output, size 12
            [W (9, row-major, 1/kg), a_free (3, m/s^2)]: the tow point's world-frame
            inverse effective mass W = R J M^-1 J^T R^T (symmetric positive definite)
            and its acceleration with zero tow force (world NED), so that under a tow
            force F (N, world) the tow point accelerates by a_free + W F. Depends on
            the state and the ``current`` and ``wave_wrench`` inputs, not on
            ``tow_force``.

        No output depends directly on ``tow_force`` or ``actuator_command``, and only
        ``tow_point_mobility`` on ``current`` and ``wave_wrench``, so a vehicle-cable-vehicle
        loop is not an algebraic loop, nor a vehicle-wave-load loop.

        Parameters
        ----------
        params : VehicleParams
            The vehicle (default: the thesis towfish).
        water : WaterParams
            The water (default: still sea water).
        wave_wrench_input : bool
            Declare the ``wave_wrench`` input (default False: the vehicle of calm water,
            without the port).
        """

        def _construct(
            self,
            params: VehicleParams | None = None,
            water: WaterParams | None = None,
            wave_wrench_input: bool = False,
            converter=None,
        ):
            LeafSystem_[T].__init__(self, converter)
            self.params = params if params is not None else VehicleParams()
            self.water = water if water is not None else WaterParams()
            if not isinstance(self.params, VehicleParams):
                raise ValueError(f"params must be VehicleParams, got {type(self.params)}")
            if not isinstance(self.water, WaterParams):
                raise ValueError(f"water must be WaterParams, got {type(self.water)}")
            if not isinstance(wave_wrench_input, bool):
                raise ValueError(
                    f"wave_wrench_input must be True or False, got {wave_wrench_input!r}"
                )
            self.wave_wrench_input = wave_wrench_input
            self.hull = HullModel.from_params(self.params, self.water)
            self.rigid_body_mass_matrix = rigid_body_mass_matrix(self.params)
            self.mass_matrix = self.rigid_body_mass_matrix + self.hull.added_mass
            self.dynamics = VehicleDynamics.from_params(self.params, self.water, self.hull)
            self._inverse_mass_matrix = self.dynamics.mass_matrices[2]
            self._center_of_mass = np.asarray(self.params.center_of_mass)
            self._tow_point = np.asarray(self.params.tow_point, dtype=float)
            self._weight = self.params.mass * self.water.gravity
            self._default_current = np.array(self.water.current, dtype=float)
            self.has_propeller = self.params.actuators.has_propeller
            self.actuator_view = TowingVehicleActuators if self.has_propeller else TowfishActuators
            self.actuator_names = self.actuator_view.get_fields()
            num_actuators = len(self.actuator_names)
            self._zero_command = np.zeros(num_actuators)

            self.DeclareContinuousState(NUM_RIGID_STATES + num_actuators)
            self._command_input = self.DeclareVectorInputPort("actuator_command", num_actuators)
            self._tow_force_input = self.DeclareVectorInputPort("tow_force", 3)
            self._current_input = self.DeclareVectorInputPort("current", 3)
            free_prerequisites = {
                self.xc_ticket(),
                self.input_port_ticket(self._current_input.get_index()),
            }
            self._wave_wrench_input = None
            if wave_wrench_input:
                self._wave_wrench_input = self.DeclareVectorInputPort("wave_wrench", 6)
                free_prerequisites.add(self.input_port_ticket(self._wave_wrench_input.get_index()))
            # everything but the tow force and the actuator rates: state, current and the
            # wave wrench only
            model = np.zeros(FREE_SIZE, dtype=float if is_float else object)
            self._free_cache = self.DeclareCacheEntry(
                "free_dynamics",
                ValueProducer(allocate=AbstractValue.Make(model).Clone, calc=self._calc_free),
                prerequisites_of_calc=free_prerequisites,
            )
            state_only = {self.xc_ticket()}
            self.DeclareVectorOutputPort(
                "state",
                NUM_RIGID_STATES,
                self._calc_state,
                prerequisites_of_calc=state_only,
            )
            self.DeclareVectorOutputPort(
                "tow_point_kinematics",
                6,
                self._calc_tow_point_kinematics,
                prerequisites_of_calc=state_only,
            )
            self.DeclareVectorOutputPort(
                "actuator_state",
                num_actuators,
                self._calc_actuator_state,
                prerequisites_of_calc=state_only,
            )
            self.DeclareVectorOutputPort(
                "tow_point_mobility",
                MOBILITY_SIZE,
                self._calc_tow_point_mobility,
                prerequisites_of_calc={self._free_cache.ticket()},
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(
                self, other.params, other.water, other.wave_wrench_input, converter=converter
            )

        # ---- helpers -------------------------------------------------------------
        @property
        def num_actuators(self) -> int:
            """Number of actuator states and commands (3 with a propeller, else 2)."""
            return len(self.actuator_names)

        def set_state(self, context, eta, nu, actuators=None) -> None:
            """Set eta (6), nu (6) and optionally the actuator states in ``context``."""
            eta = np.asarray(eta, dtype=float)
            nu = np.asarray(nu, dtype=float)
            if eta.shape != (6,) or nu.shape != (6,):
                raise ValueError(f"eta and nu must have 6 entries, got {eta.shape}, {nu.shape}")
            if not (np.all(np.isfinite(eta)) and np.all(np.isfinite(nu))):
                raise ValueError(f"eta and nu must be finite, got {eta}, {nu}")
            acts = np.zeros(self.num_actuators) if actuators is None else actuators
            state = np.concatenate([eta, nu, np.asarray(acts, dtype=float)])
            context.SetContinuousState(state)

        def tow_point_kinematics(self, x) -> np.ndarray:
            """World position (m) and velocity (m/s) of the tow point from a state vector x."""
            return self.dynamics.tow_point_kinematics(x)

        def tow_point_mobility(self, x, current=None) -> tuple[np.ndarray, np.ndarray]:
            """The tow point's mobility W (3, 3; 1/kg) and free acceleration (3; m/s^2).

            Parameters
            ----------
            x : array_like
                State [eta, nu, actuators].
            current : array_like, optional
                Current velocity, world NED (m/s); ``water.current`` by default.

            Returns
            -------
            W : ndarray, shape (3, 3)
                World-frame inverse effective mass R J M^-1 J^T R^T of the tow point.
            a_free : ndarray, shape (3,)
                Its world NED acceleration at zero tow force: under a tow force F (N,
                world) it accelerates by a_free + W F.
            """
            current = self._default_current if current is None else current
            free = self.dynamics.free_dynamics(_vector(x), _vector(current))
            mobility = self.dynamics.mobility(free)
            return mobility[:9].reshape(3, 3), mobility[9:]

        def kinetic_energy(self, x) -> float:
            """(1/2) nu^T (M_RB + M_A) nu (J), relative to still water."""
            nu = np.asarray(x[6:12])
            return 0.5 * nu @ self.mass_matrix @ nu

        def potential_energy(self, x) -> float:
            """Gravity plus buoyancy potential (J), valid while the hull is submerged.

            U = -W z_G + B z_B with z positive down; raises ValueError when any part of
            the hull is out of the water (the potential of a partly emerged hull is not
            this simple form).
            """
            s = VehicleState(np.asarray(x[:NUM_RIGID_STATES]))
            rotation = rotation_matrix(s.phi, s.theta, s.psi)
            center_depth = s.z + rotation[2, 0] * self.hull.station
            if np.any(center_depth < self.hull.radius):
                raise ValueError("potential_energy needs the hull fully submerged")
            buoyancy = self.water.density * self.water.gravity * self.hull.displaced_volume
            z_g = s.z + rotation[2, :] @ self._center_of_mass
            z_b = s.z + rotation[2, :] @ self.hull.center_of_buoyancy
            return -self._weight * z_g + buoyancy * z_b

        def generalized_forces(self, x, tow_force, current) -> np.ndarray:
            """nu' (6,) from the state x, the tow force (N) and the current (m/s), world NED."""
            x = _vector(x)
            free = self.dynamics.free_dynamics(x, _vector(current))
            xdot = self.dynamics.derivative_from_free(
                free, x, _vector(np.zeros(self.num_actuators)), _vector(tow_force)
            )
            return xdot[FREE_NU_DOT : FREE_NU_DOT + 6]

        def state_derivative(self, x, command, tow_force, current) -> np.ndarray:
            """x' for state x and inputs (the function the Drake derivative wraps)."""
            return self.dynamics.derivative(x, command, tow_force, current)

        # ---- Drake callbacks ------------------------------------------------------
        def _state(self, context) -> np.ndarray:
            vector = context.get_continuous_state_vector()
            if is_float and type(vector) is float_vector:
                return vector.get_value()  # a read-only view, used within the callback
            return vector.CopyToVector()

        def _current(self, context) -> np.ndarray:
            port = self._current_input
            return port.Eval(context) if port.HasValue(context) else self._default_current

        def _calc_free(self, context, value: AbstractValue) -> None:
            x = self._state(context)
            if is_float and abs(math.cos(x[4])) >= 1e-6:  # else free_dynamics raises
                dynamics = self.dynamics
                free_dynamics_kernel(
                    x,
                    self._current(context),
                    dynamics.strips,
                    dynamics.coefficients,
                    dynamics.mass_matrices,
                    value.get_mutable_value(),
                )
            else:
                self.dynamics.free_dynamics(x, self._current(context), value.get_mutable_value())
            port = self._wave_wrench_input
            if port is not None and port.HasValue(context):
                self.dynamics.add_body_wrench(value.get_mutable_value(), port.Eval(context))

        def DoCalcTimeDerivatives(self, context, derivatives):
            free = self._free_cache.Eval(context)
            x = self._state(context)
            port = self._command_input
            command = port.Eval(context) if port.HasValue(context) else self._zero_command
            port = self._tow_force_input
            tow_force = port.Eval(context) if port.HasValue(context) else _ZERO_FORCE
            vector = derivatives.get_mutable_vector()
            if is_float and type(vector) is float_vector:
                dynamics = self.dynamics
                derivative_from_free(
                    free,
                    x,
                    command,
                    tow_force,
                    dynamics.tow_map,
                    dynamics.actuator_table,
                    vector.get_mutable_value(),
                )
            else:
                vector.SetFromVector(
                    self.dynamics.derivative_from_free(free, x, command, tow_force)
                )

        def _calc_state(self, context, output: BasicVector_[T]):
            x = self._state(context)
            if is_float:
                output.get_mutable_value()[:] = x[:NUM_RIGID_STATES]
            else:
                output.SetFromVector(x[:NUM_RIGID_STATES])

        def _calc_tow_point_kinematics(self, context, output: BasicVector_[T]):
            x = self._state(context)
            if is_float:
                tow_point_kernel(x, self._tow_point, output.get_mutable_value())
            else:
                output.SetFromVector(self.dynamics.tow_point_kinematics(x))

        def _calc_actuator_state(self, context, output: BasicVector_[T]):
            x = self._state(context)
            if is_float:
                output.get_mutable_value()[:] = x[NUM_RIGID_STATES:]
            else:
                output.SetFromVector(x[NUM_RIGID_STATES:])

        def _calc_tow_point_mobility(self, context, output: BasicVector_[T]):
            free = self._free_cache.Eval(context)
            if is_float:
                mobility_from_free(free, self.dynamics.mobility_body, output.get_mutable_value())
            else:
                output.SetFromVector(self.dynamics.mobility(free))

    return Impl


_ZERO_FORCE = np.zeros(3)


def _vector(values) -> np.ndarray:
    """A contiguous float64 array if ``values`` are all floats, else an object array."""
    array = np.asarray(values)
    if array.dtype == object:
        return array
    return np.ascontiguousarray(array, dtype=float)


MarineVehicle = MarineVehicle_[None]
"""The float instantiation: ``MarineVehicle(params, water=WaterParams())``."""

"""Steady straight towing: the equilibrium a towing run starts from.

:func:`solve_statics` finds it, :func:`set_initial_state` puts a built Diagram there;
:func:`trim_towfish` is the towfish's part of it (its pitch, heave velocity and elevator
in a steady level tow, and the cable's pull that holds it).
"""

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from tow_drake.cable import AncfCable, StaticSolution
from tow_drake.control.trim import ControllerTrim
from tow_drake.params import TowedBodyParams
from tow_drake.scenarios.scenario import Scenario
from tow_drake.scenarios.tow_system import TowSystem
from tow_drake.vehicles import MarineVehicle, trim_straight_run
from tow_drake.vehicles.kinematics import rotation_matrix
from tow_drake.vehicles.trim import StraightRunTrim

# the towfish's passive trim is looked for within this pitch (rad), 34 deg
_PITCH_SEARCH = 0.6
_PITCH_SAMPLES = 49
# the fixed point on the tow point and the towfish's depth (m), its largest number of passes
_TOLERANCE = 1e-7
_PASSES = 30


@dataclass(frozen=True)
class TowStatics:
    """Steady straight towing found by :func:`solve_statics`.

    Attributes
    ----------
    tow_point, towed_end : ndarray, shape (3,)
        World positions of the cable's two ends (m).
    velocity : ndarray, shape (3,)
        The steady tow's velocity over ground (m/s, world).
    cable_q : ndarray
        Cable coordinates (moving with the ends at ``velocity``).
    towing_force, towfish_force : ndarray, shape (3,)
        Cable force on the towing end and on the towed body (N, world).
    towing_eta, towing_nu : ndarray, shape (6,), or None
        Towing vehicle pose and velocity (None on a prescribed track).
    towing_command : ndarray, shape (3,), or None
        The towing vehicle's trim [thrust (N), rudder, stern plane (rad)].
    towfish_eta, towfish_nu : ndarray, shape (6,), or None
        Towfish pose [x, y, z (m), 0, theta, psi (rad)] at its trimmed pitch, and body
        velocity [u, 0, w (m/s), 0, 0, 0] = R^T ``velocity`` (None with a clump weight).
    towfish_command : ndarray, shape (2,), or None
        The towfish's trim [rudder, elevator] (rad): its actuator states and commands in
        the steady tow (None with a clump weight).
    """

    tow_point: np.ndarray
    towed_end: np.ndarray
    velocity: np.ndarray
    cable_q: np.ndarray
    towing_force: np.ndarray
    towfish_force: np.ndarray
    towing_eta: np.ndarray | None = None
    towing_nu: np.ndarray | None = None
    towing_command: np.ndarray | None = None
    towfish_eta: np.ndarray | None = None
    towfish_nu: np.ndarray | None = None
    towfish_command: np.ndarray | None = None

    @property
    def towed_depth(self) -> float:
        """Depth of the towed body's reference point (m): the towfish origin or the body."""
        return float(self.towfish_eta[2] if self.towfish_eta is not None else self.towed_end[2])


@dataclass(frozen=True)
class TowfishTrim:
    """The towfish in a steady level tow, found by :func:`trim_towfish`.

    Attributes
    ----------
    pitch : float
        Pitch angle theta (rad), positive nose up.
    elevator : float
        Elevator deflection (rad), the towfish's sign convention (positive nose down).
    nu : ndarray, shape (6,)
        Body velocity [u, 0, w, 0, 0, 0] (m/s) = R^T times the tow velocity.
    tow_force : ndarray, shape (3,)
        The cable's force on the towfish at its tow point that holds it (N, world NED):
        minus its weight, buoyancy, hull and fin forces.
    """

    pitch: float
    elevator: float
    nu: np.ndarray
    tow_force: np.ndarray


def _rotate_about_down(angle: float) -> np.ndarray:
    return rotation_matrix(0.0, 0.0, angle)


class _TowfishBalance:
    """The towfish's steady-tow balance at a pitch and elevator, from its own derivative.

    The derivative is affine in the tow force F (N, world): nu' = nu'_0 + B F. For a pitch
    theta, elevator delta and the level path (nu = R^T v), F is the force that zeroes
    u', v', w' (the three force rows, solved exactly); what is left in q' is the pitch
    moment the trim must cancel.
    """

    def __init__(self, fish: MarineVehicle, velocity: np.ndarray, heading: float) -> None:
        self.fish = fish
        self.velocity = np.asarray(velocity, dtype=float)
        self.heading = heading
        self.context = fish.CreateDefaultContext()
        self.depth = 0.0
        self._elevator_index = list(fish.actuator_names).index("elevator")

    def state(self, theta: float, delta: float):
        rotation = rotation_matrix(0.0, theta, self.heading)
        eta = np.array([0.0, 0.0, self.depth, 0.0, theta, self.heading])
        nu = np.concatenate([rotation.T @ self.velocity, np.zeros(3)])
        command = np.zeros(self.fish.num_actuators)
        command[self._elevator_index] = delta
        return eta, nu, command

    def derivative(self, theta: float, delta: float, force) -> np.ndarray:
        """The towfish's full state derivative with the actuators at their command."""
        eta, nu, command = self.state(theta, delta)
        self.fish.set_state(self.context, eta, nu, command)
        self.fish.GetInputPort("actuator_command").FixValue(self.context, command)
        self.fish.GetInputPort("tow_force").FixValue(self.context, np.asarray(force, float))
        return self.fish.EvalTimeDerivatives(self.context).CopyToVector()

    def balance(self, theta: float, delta: float) -> tuple[np.ndarray, float]:
        """(F that zeroes u', v', w' (N, world); the q' left (rad/s^2))."""
        free = self.derivative(theta, delta, np.zeros(3))[6:12]
        gain = np.column_stack([self.derivative(theta, delta, e)[6:12] - free for e in np.eye(3)])
        force = np.linalg.solve(gain[:3], -free[:3])
        return force, float(free[4] + gain[4] @ force)


def trim_towfish(
    fish: MarineVehicle,
    velocity,
    *,
    heading: float = 0.0,
    depth: float = 50.0,
    pitch: float | None = 0.0,
    elevator: float = 0.0,
) -> TowfishTrim:
    """The towfish's trim in a steady level tow: pitch or elevator, and the pull it needs.

    A towed vehicle moving steadily along a level straight path at ``velocity`` has body
    velocity nu = R(theta)^T v (so z' = 0 by construction) and needs u' = v' = w' = q' = 0.
    Its derivative (:meth:`MarineVehicle.EvalTimeDerivatives`: weight, buoyancy, hull
    drag and lift, Munk moment, fin lift, with the actuator states at their command) is
    affine in the tow force F at the tow point, so for a pitch and elevator the three
    force rows give F exactly (a 3 x 3 solve), and the pitch-moment row leaves one
    equation m(theta, delta) = q' = 0. The steady tow has a one-parameter family of
    trims (the elevator sets where the towfish flies), so one of the two is given:

    - ``pitch`` given (default 0, level): the elevator is the root of m(delta) = 0 (fin
      lift is linear in delta: two evaluations give it, then Brent polishes it), and
      must lie within the fin limit;
    - ``pitch`` None: the elevator is held at ``elevator`` and the pitch is the root of
      m(theta) = 0 within +-34 deg nearest to level (scan, then Brent).

    Parameters
    ----------
    fish : MarineVehicle
        The towfish (no propeller; actuators rudder and elevator).
    velocity : array_like, shape (3,)
        Velocity over ground, world NED (m/s), horizontal; the current is the vehicle's
        ``water.current``.
    heading : float
        Heading psi (rad).
    depth : float
        Depth of the towfish's origin (m): matters only near the surface.
    pitch : float or None
        Pitch to hold (rad), default 0; None to find it with the elevator held.
    elevator : float
        The held elevator (rad) when ``pitch`` is None.

    Returns
    -------
    TowfishTrim

    Raises
    ------
    ValueError
        If no trim exists: no pitch balance within +-34 deg at the held elevator, or the
        elevator needed for ``pitch`` beyond the fin limit (the message gives the speed,
        depth, the elevator needed and the limit).
    """
    balance = _TowfishBalance(fish, velocity, heading)
    balance.depth = depth
    speed = float(np.linalg.norm(velocity))
    limit = fish.params.actuators.max_fin_angle
    if pitch is None:
        if abs(elevator) > limit:
            raise ValueError(
                f"towfish elevator {math.degrees(elevator):.2f} deg is beyond its limit "
                f"+-{math.degrees(limit):.2f} deg"
            )

        def moment(theta):
            return balance.balance(theta, elevator)[1]

        thetas = np.linspace(-_PITCH_SEARCH, _PITCH_SEARCH, _PITCH_SAMPLES)
        values = [moment(t) for t in thetas]
        roots = [
            brentq(moment, a, b, xtol=1e-14, rtol=1e-14)
            for a, b, fa, fb in zip(thetas[:-1], thetas[1:], values[:-1], values[1:], strict=True)
            if fa * fb <= 0.0
        ]
        if not roots:
            raise ValueError(
                f"no towfish trim at {speed} m/s and {depth:.2f} m with the elevator at "
                f"{math.degrees(elevator):.2f} deg: no pitch within +-"
                f"{math.degrees(_PITCH_SEARCH):.0f} deg balances its pitch moment"
            )
        theta = min(roots, key=abs)
        delta = elevator
    else:
        theta = float(pitch)

        def moment(delta):
            return balance.balance(theta, delta)[1]

        # fin lift is linear in the deflection: the elevator needed from two evaluations
        m0, m1 = moment(0.0), moment(limit)
        needed = -m0 * limit / (m1 - m0) if m1 != m0 else math.inf
        if not abs(needed) <= limit:
            raise ValueError(
                f"no towfish trim at {speed} m/s and {depth:.2f} m with pitch "
                f"{math.degrees(theta):.2f} deg within the elevator limits: it needs "
                f"{math.degrees(needed):.2f} deg, the limit is +-{math.degrees(limit):.2f} deg"
            )
        delta = brentq(moment, -limit, limit, xtol=1e-14, rtol=1e-14)
    force, _ = balance.balance(theta, delta)
    _, nu, _ = balance.state(theta, delta)
    return TowfishTrim(float(theta), float(delta), nu, force)


def solve_statics(
    scenario: Scenario, *, towfish_pitch: float | None = 0.0, towfish_elevator: float = 0.0
) -> TowStatics:
    """Steady straight towing: the whole system in equilibrium at the tow speed.

    Method. In the frame moving with the tow the water streams past at the tow speed
    (plus any current); the cable is in static equilibrium in that relative current
    (``AncfCable.solve_static``), end A pinned at the towing end's tow point, end B loaded
    by the towed body. Three parts are balanced together by a fixed-point iteration:

    1. The towed body's load on the cable. A clump weight: its wet weight and drag (the
       cable's lumped end body). The towfish: trimmed by :func:`trim_towfish`, so that at
       its pitch, heave velocity w (level path, nu = R^T v) and elevator its force rows
       (u', v', w') and pitch-moment row (q') vanish under the cable's pull F at its tow
       point; end B then carries -F (a weightless, dragless lumped body with -F as its
       applied force), and the towfish hangs with its tow point at end B (origin = end B
       - R r_T). F depends on the attitude only while the hull is submerged; near the
       surface it depends on the depth, which the iteration updates.
    2. The towing vehicle: trimmed level at its depth (thrust, stern plane, pitch, w from
       u' = w' = q' = z' = 0, as :func:`~tow_drake.vehicles.trim_straight_run`) with the
       cable's force at its tow point (read from the solved cable) in its ``tow_force``
       input, so that the trim includes the cable's drag and pitch moment. Its tow point
       moves with its pitch, and the cable is solved again from there. A prescribed track
       has its tow point at the towing depth; a ship (``towing_end: ship``), or the
       towing vehicle's identified stand-in on a track, at its lever arm r from the
       track point (the ship's centre of gravity in calm water, the vehicle's origin at
       the towing depth), upright: [0, 0, z_track] + R_z(psi) r. The sea is left out: the
       run starts from the still-water tow with the hull at rest in its calm-water pose.
    3. Repeat until the tow point and the towfish's depth move less than 1e-7 m (three to
       four passes; the first uses the towing vehicle's free-running trim).

    The steady tow is a one-parameter family of towfish trims: force and moment balance
    are three equations for the towfish's x, z and pitch at any elevator (its autopilot's
    depth integral then holds whatever depth that gives), so one more condition picks
    the trim. By default the towfish tows level (``towfish_pitch`` = 0, the design
    attitude of a sensor towfish, and the attitude the statics placed it at before they
    trimmed it) and the elevator is trimmed to hold it so; ``towfish_pitch`` holds another
    pitch, and ``towfish_pitch=None`` instead holds the elevator at ``towfish_elevator``
    and trims the pitch (at 0 the towfish's passive trim).

    Both end forces returned are read from the solved cable: the reactions of the cable
    pinned at the two ends in that shape (so the towfish's force equals F to the cable
    solver's tolerance). The tow heads along the heading command at time 0.

    Parameters
    ----------
    scenario : Scenario
    towfish_pitch : float or None
        Pitch the towfish holds (rad), its elevator trimmed; default 0 (level). None:
        the elevator is held at ``towfish_elevator`` and the pitch is trimmed.
    towfish_elevator : float
        The held elevator (rad) when ``towfish_pitch`` is None, default 0.

    Returns
    -------
    TowStatics

    Raises
    ------
    ValueError
        If a vehicle has no trim (the towfish beyond its elevator limit, see
        :func:`trim_towfish`; the towing vehicle beyond its thrust or stern-plane limit),
        or the iteration does not settle.
    """
    s = scenario
    heading = s.heading.value(0.0)
    turn = _rotate_about_down(heading)
    speed = s.speed_schedule.value(0.0)
    velocity = turn @ np.array([speed, 0.0, 0.0])
    relative = dataclasses.replace(s.water, current=list(np.asarray(s.water.current) - velocity))
    n = s.num_elements
    towing = towing_trim = None
    lever_arm = s.towing_lever_arm
    if lever_arm is not None:  # a track carrying a hull: the ship, or the vehicle's stand-in
        track_point = np.array([0.0, 0.0, s.towing_track_depth])
        tow_point = track_point + _track_lever_arm_world(s, heading)
    elif s.towing_end == "vehicle":
        towing = MarineVehicle(s.plant("towing"), _water_at(s.water, s.towing_depth))
        towing_trim = trim_straight_run(towing, speed, s.towing_depth)
        tow_point = _towing_tow_point(towing, towing_trim, heading)
    else:
        tow_point = np.array([0.0, 0.0, s.towing_depth])
    fish = fish_trim = None
    if s.towed_body == "towfish":
        fish = MarineVehicle(s.plant("towfish"), s.water)
        fish_tow_point = np.asarray(s.towfish.tow_point)
        depth = tow_point[2] + 0.5 * s.cable_params.length  # a first guess
    moved = math.inf
    for _ in range(_PASSES):
        if fish is not None:
            if s.water.current_profile is not None:  # the current at the towfish's depth
                fish = MarineVehicle(s.plant("towfish"), _water_at(s.water, depth))
            fish_trim = trim_towfish(
                fish,
                velocity,
                heading=heading,
                depth=depth,
                pitch=towfish_pitch,
                elevator=towfish_elevator,
            )
            solution = _solve_cable(s, relative, tow_point, load=-fish_trim.tow_force)
            end_b = solution.q[6 * n : 6 * n + 3]
            rotation = rotation_matrix(0.0, fish_trim.pitch, heading)
            fish_position = end_b - rotation @ fish_tow_point
            moved = abs(fish_position[2] - depth)
            depth = float(fish_position[2])
        else:
            solution = _solve_cable(s, relative, tow_point, body=s.point_body)
            moved = 0.0
        if towing is not None:
            towing_trim = trim_straight_run(
                towing,
                speed,
                s.towing_depth,
                tow_force=turn.T @ solution.end_a_force,
                guess=towing_trim,
            )
            new_tow_point = _towing_tow_point(towing, towing_trim, heading)
            moved = max(moved, float(np.linalg.norm(new_tow_point - tow_point)))
            tow_point = new_tow_point
        if moved < _TOLERANCE:
            break
    else:
        raise ValueError(
            f"the steady tow at {speed} m/s does not settle: the tow point or the towfish "
            f"still moved {moved:.3g} m after {_PASSES} passes"
        )
    if towing is not None:  # the last pass moved the tow point (< 1e-7 m): cable from there
        load = {"load": -fish_trim.tow_force} if fish is not None else {"body": s.point_body}
        solution = _solve_cable(s, relative, tow_point, **load)
    q = solution.q
    end_b = q[6 * n : 6 * n + 3]
    towing_force, towed_force = _pinned_end_forces(s, relative, tow_point, end_b, q)
    towing_eta = towing_nu = towing_command = None
    if towing is not None:
        towing_eta, towing_nu, towing_command = _towing_state(towing_trim, heading)
    towfish_eta = towfish_nu = towfish_command = None
    if fish is not None:
        rotation = rotation_matrix(0.0, fish_trim.pitch, heading)
        towfish_eta = np.concatenate(
            [end_b - rotation @ fish_tow_point, [0.0, fish_trim.pitch, heading]]
        )
        towfish_nu = fish_trim.nu.copy()
        towfish_command = np.zeros(fish.num_actuators)
        towfish_command[list(fish.actuator_names).index("elevator")] = fish_trim.elevator
    return TowStatics(
        tow_point=tow_point,
        towed_end=end_b.copy(),
        velocity=velocity,
        cable_q=q,
        towing_force=towing_force,
        towfish_force=towed_force,
        towing_eta=towing_eta,
        towing_nu=towing_nu,
        towing_command=towing_command,
        towfish_eta=towfish_eta,
        towfish_nu=towfish_nu,
        towfish_command=towfish_command,
    )


def _water_at(water, depth: float):
    """``water`` with the current it has at ``depth`` (m) as its uniform current."""
    if water.current_profile is None:
        return water
    return dataclasses.replace(water, current=list(water.current_at(depth)), current_profile=None)


def _towing_state(trim: StraightRunTrim, heading: float):
    """(eta, nu, command) of the towing vehicle at ``trim``, turned to ``heading``."""
    eta = trim.eta
    eta[5] = heading
    return eta, trim.nu, trim.command


def _track_lever_arm_world(scenario: Scenario, heading: float) -> np.ndarray:
    """The towing track's lever arm (``Scenario.towing_lever_arm``) in world axes, upright
    at ``heading`` (m)."""
    return _rotate_about_down(heading) @ np.asarray(scenario.towing_lever_arm, dtype=float)


def _towing_tow_point(towing: MarineVehicle, trim: StraightRunTrim, heading: float):
    eta, nu, _ = _towing_state(trim, heading)
    return towing.tow_point_kinematics(np.concatenate([eta, nu]))[:3]


def set_initial_state(system: TowSystem, root_context, statics: TowStatics) -> None:
    """Put the Diagram's state at the steady tow of ``statics``.

    The vehicles' actuator states are set to their trims, and each controller with a
    ``set_trim`` method is told the trim (:class:`~tow_drake.control.trim.ControllerTrim`)
    so that its integrators are preloaded and its first command is that trim.
    """
    s = system.scenario
    speed = float(np.linalg.norm(statics.velocity))
    if system.towing_vehicle is not None:
        towing_ctx = system.towing_vehicle.GetMyMutableContextFromRoot(root_context)
        system.towing_vehicle.set_state(
            towing_ctx, statics.towing_eta, statics.towing_nu, statics.towing_command
        )
        thrust, _, plane = statics.towing_command
        trim = ControllerTrim(
            pitch=float(statics.towing_eta[4]),
            fin=float(plane),
            surge=float(statics.towing_nu[0]),
            thrust=float(thrust),
            speed_command=speed,
            state=tuple(np.concatenate([statics.towing_eta, statics.towing_nu])),
        )
        _tell_trim(system.towing_controller, root_context, trim)
    if system.track is not None:
        heading = s.heading.value(0.0)
        track_point = statics.tow_point
        if s.towing_lever_arm is not None:  # the track moves the hull's point, not the tow point
            track_point = statics.tow_point - _track_lever_arm_world(s, heading)
        system.track.set_state(
            system.track.GetMyMutableContextFromRoot(root_context),
            track_point[0],
            track_point[1],
            heading,
        )
    if system.towfish is not None:
        fish = system.towfish
        fish_ctx = fish.GetMyMutableContextFromRoot(root_context)
        fish.set_state(fish_ctx, statics.towfish_eta, statics.towfish_nu, statics.towfish_command)
        elevator = statics.towfish_command[list(fish.actuator_names).index("elevator")]
        trim = ControllerTrim(
            pitch=float(statics.towfish_eta[4]),
            fin=float(elevator),
            surge=float(statics.towfish_nu[0]),
            state=tuple(np.concatenate([statics.towfish_eta, statics.towfish_nu])),
        )
        _tell_trim(system.towfish_controller, root_context, trim)
    cable_ctx = system.cable.GetMyMutableContextFromRoot(root_context)
    velocity = np.zeros_like(statics.cable_q)
    velocity.reshape(-1, 6)[:, :3] = statics.velocity
    system.cable.set_coordinates(cable_ctx, statics.cable_q, velocity)


def _tell_trim(controller, root_context, trim: ControllerTrim) -> None:
    if hasattr(controller, "set_trim"):
        controller.set_trim(controller.GetMyMutableContextFromRoot(root_context), trim)


def _solve_cable(
    scenario: Scenario,
    water,
    tow_point: np.ndarray,
    *,
    body: TowedBodyParams | None = None,
    load: np.ndarray | None = None,
) -> StaticSolution:
    """The cable's static solution, end A pinned at ``tow_point``, in ``water``.

    End B is the lumped ``body`` (its wet weight and drag), or carries the point ``load``
    (N, world NED): a weightless, dragless end body with ``load`` as its applied force.
    """
    if body is None:
        # neutrally buoyant and dragless; its residual wet weight is taken off the load
        body = TowedBodyParams(
            mass=1.0,
            added_mass=0.0,
            displaced_volume=1.0 / water.density if water.density > 0 else 0.0,
            drag_area=0.0,
        )
    cable = AncfCable(scenario.cable_params, scenario.num_elements, water, end_b=body)
    context = cable.CreateDefaultContext()
    cable.GetInputPort("end_a_kinematics").FixValue(
        context, np.concatenate([tow_point, np.zeros(3)])
    )
    cable.GetInputPort("end_b_kinematics").FixValue(context, np.zeros(6))
    if load is not None:
        applied = np.array(load, dtype=float)
        applied[2] -= body.wet_weight(water)
        cable.GetInputPort("end_b_applied_force").FixValue(context, applied)
    return cable.solve_static(context)


def _pinned_end_forces(
    scenario: Scenario, water, end_a: np.ndarray, end_b: np.ndarray, q: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The forces (N, world) a cable at rest in shape ``q`` applies at its two pinned ends."""
    cable = AncfCable(scenario.cable_params, scenario.num_elements, water)
    context = cable.CreateDefaultContext()
    for port, position in (("end_a_kinematics", end_a), ("end_b_kinematics", end_b)):
        cable.GetInputPort(port).FixValue(context, np.concatenate([position, np.zeros(3)]))
    cable.set_coordinates(context, q, np.zeros_like(q))
    return (
        cable.GetOutputPort("end_a_force").Eval(context).copy(),
        cable.GetOutputPort("end_b_force").Eval(context).copy(),
    )

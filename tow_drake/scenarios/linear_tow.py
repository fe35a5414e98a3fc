"""The linear model of the whole towed system about a steady tow.

:func:`linearize_tow_system` linearises the Diagram of
:func:`~tow_drake.scenarios.tow_system.build_tow_system` (towing vehicle, cable, towfish, their
controllers and guidance) leaf by leaf and assembles it
(:func:`~tow_drake.linearization.assemble.linearize_diagram`), with named inputs and
outputs (:data:`INPUTS`, :data:`OUTPUTS`), in a frame moving with the steady tow.

The moving frame
----------------
A steady tow is no equilibrium: every position advances at the tow velocity U. Every
part of the model is invariant to a uniform horizontal shift of all positions (the
vehicles' dynamics do not depend on x and y, the cable's only on differences of its
nodes, pursuit guidance on the relative position; LOS guidance is invariant only along
its path). So with ``x(t) = x0 + U t + dx(t)`` on the positions (the vehicles' x, y, z
and every free cable node's position; z does not drift in a level tow) and
``x = x0 + dx`` elsewhere, ``d(dx)/dt = f(x0 + dx, u0 + du) - drift`` and the Jacobian at
``x0`` is the Jacobian at any time of the steady motion: ``A``, ``B`` are time-invariant.
The steady tow is checked first: the moving-frame derivative ``f(x0) - drift`` must be
small on every state (``steady_tolerance``, in each state's rate unit, default 1e-2), else
ValueError naming the worst state.

The same invariance makes two modes neutral: a shift of the whole system along track and
across it (``A v = 0``, eigenvalue 0 exactly). They are kept, labelled in
``LinearModel.neutral_modes`` (``"along_track"``, ``"cross_track"``; the latter only when
nothing steers back to an absolute track, i.e. without LOS guidance), and can be removed
by :meth:`~tow_drake.linearization.model.LinearModel.without_neutral_modes`.

The continuous twin
-------------------
The scenarios' default cable is discrete (its own implicit step, ``cable_time_step`` >
0). Drake's ``Linearize`` cannot handle a Diagram mixing continuous and discrete state (it
aborts the process), and a continuous linear model of a sampled cable would not be one of
the physical system. The cable is therefore linearised in its continuous mode (the same
equations, ``M a = f``, without the step; its ends pinned to the tow points): given a
TowSystem with a discrete cable, :func:`linearize_tow_system` builds its continuous twin
(the same scenario with ``cable_time_step=0.0`` and ``integrator="runge_kutta3"``),
copies the state into it (the cable's q and v, every other leaf's state) and linearises
that, saying so in ``LinearModel.notes``; ``continuous_twin=False`` refuses instead.

The ship's motion as inputs
---------------------------
With a hull on a track (``towing_end: ship``, or the towing vehicle's identified
stand-in) the :class:`~tow_drake.sea.ship_motion.ShipTowPoint` reads the hull's wave
motion, [zeta_3, phi, theta, zeta_3', phi', theta'] (heave m +down, roll, pitch rad, their
rates). Its six entries are six inputs (:data:`SHIP_MOTION_INPUTS`), added at the tow
point's ``wave_motion`` input: the value enters the tow point's position, the rate its
velocity (omega x R r on the lever arm). A motion u(t) moves both, so its model is the
value input and the rate input driven together by u and u': ``H(s) = H_u(s) + s H_r(s)``,
which :meth:`~tow_drake.linearization.model.LinearModel.fold_rate_inputs` with
:data:`SHIP_MOTION_RATES` realises as one proper input each (the state shifted by
``B_r u``). The motion is zero in still water (``sea`` None), the operating point to
linearise about; in a sea the hull moves and there is no steady tow.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from tow_drake.cable import AncfCable
from tow_drake.cable.continuous import ContinuousAncfCable
from tow_drake.linearization.assemble import PortEntry, Signal, linearize_diagram
from tow_drake.linearization.model import LinearModel
from tow_drake.scenarios.statics import set_initial_state, solve_statics
from tow_drake.scenarios.tow_system import build_tow_system

__all__ = [
    "BREAK_POINTS",
    "DEFAULT_INPUTS",
    "DEFAULT_OUTPUTS",
    "SHIP_MOTION_INPUTS",
    "SHIP_MOTION_RATES",
    "continuous_twin",
    "linearize_tow_system",
    "steady_tow_system",
    "tow_signals",
]

DEFAULT_INPUTS = (
    "towing_speed_command",
    "towing_heading_command",
    "towing_depth_command",
    "towfish_depth_command",
)
"""The commands: the default inputs (those the system has)."""

DEFAULT_OUTPUTS = ("towfish_depth",)
"""The default output."""

SHIP_MOTION_INPUTS = (
    ("ship_heave", "m"),
    ("ship_roll", "rad"),
    ("ship_pitch", "rad"),
    ("ship_heave_rate", "m/s"),
    ("ship_roll_rate", "rad/s"),
    ("ship_pitch_rate", "rad/s"),
)
"""(name, unit) of the hull's wave-motion inputs, in the ``wave_motion`` layout (module
docstring): heave (+down), roll (+starboard down), pitch (+bow up), then their rates."""

SHIP_MOTION_RATES = {
    "ship_heave": "ship_heave_rate",
    "ship_roll": "ship_roll_rate",
    "ship_pitch": "ship_pitch_rate",
}
"""Value input -> its rate input, for
:meth:`~tow_drake.linearization.model.LinearModel.fold_rate_inputs`."""

BREAK_POINTS = {
    "towfish_elevator": ("towfish", "towfish_controller", "elevator"),
    "towfish_rudder": ("towfish", "towfish_controller", "rudder"),
    "towing_stern_plane": ("towing_vehicle", "towing_controller", "stern_plane"),
    "towing_rudder": ("towing_vehicle", "towing_controller", "rudder"),
    "towing_thrust": ("towing_vehicle", "towing_controller", "thrust"),
}
"""Where a loop may be broken: the vehicle's actuator command entry fed by its controller.

Breaking at ``name`` cuts that one connection (controller -> vehicle actuator command
entry) and adds the input ``"<name>_injected"`` (the vehicle's command entry, now fed only
by it) and the output ``"<name>_controller"`` (what the controller commands there). The
loop transfer function in the negative-feedback convention of ``control.margin`` is
then ``L(s) = -G(s)`` of that input-output pair: closing ``injected = controller`` is the
original (positive) connection."""

STEADY_TOLERANCE = 1e-2  # (state rate units) the moving-frame derivative of a steady tow
NEUTRAL_TOLERANCE = 1e-9  # |A v| / (|A| |v|) below which a shift is a neutral mode

_VEHICLE_STATES = {"x": 0, "y": 1, "z": 2, "roll": 3, "pitch": 4, "heading": 5, "surge": 6}
_AXES = ("north", "east", "down")


def steady_tow_system(scenario, statics=None, *, towfish_depth: float | None = None):
    """A scenario's TowSystem and a root context at its steady straight tow.

    The operating point :func:`linearize_tow_system` linearises about: the Diagram of
    :func:`~tow_drake.scenarios.build_tow_system` and a default context set to the statics
    by :func:`~tow_drake.scenarios.set_initial_state`.

    Parameters
    ----------
    scenario : Scenario
    statics : TowStatics, optional
        The steady tow; default :func:`~tow_drake.scenarios.solve_statics` of ``scenario``.
    towfish_depth : float, optional
        The towfish's depth command (m); default the steady towed depth.

    Returns
    -------
    statics : TowStatics
    system : TowSystem
    context : Context
    """
    statics = solve_statics(scenario) if statics is None else statics
    depth = statics.towed_depth if towfish_depth is None else towfish_depth
    system = build_tow_system(scenario, towfish_depth=depth)
    context = system.diagram.CreateDefaultContext()
    set_initial_state(system, context, statics)
    return statics, system, context


def continuous_twin(system, context):
    """The continuous-cable twin of a TowSystem and a context at the same state.

    Parameters
    ----------
    system : TowSystem
        Built by :func:`~tow_drake.scenarios.build_tow_system` with a discrete cable.
    context : Context
        Its root context.

    Returns
    -------
    twin : TowSystem
        The same scenario with ``cable_time_step=0.0``, ``integrator="runge_kutta3"``
        and the same towfish depth command.
    twin_context : Context
        Its root context with every leaf's state copied (the cable's q and v; discrete
        states such as a LOS segment too) and the same time.
    """
    scenario = dataclasses.replace(system.scenario, cable_time_step=0.0, integrator="runge_kutta3")
    time = context.get_time()
    depth = None
    if system.towfish_reference is not None:
        source = system.towfish_reference
        commanded = source.get_output_port().Eval(source.GetMyContextFromRoot(context))[0]
        depth = float(commanded - scenario.towfish_depth_change.value(time))
    twin = build_tow_system(scenario, towfish_depth=depth)
    twin_context = twin.diagram.CreateDefaultContext()
    twin_context.SetTime(time)
    for leaf in twin.diagram.GetSystems():
        name = leaf.get_name()
        if not system.diagram.HasSubsystemNamed(name):
            continue
        original = system.diagram.GetSubsystemByName(name)
        source_context = original.GetMyContextFromRoot(context)
        target_context = leaf.GetMyMutableContextFromRoot(twin_context)
        if isinstance(leaf, AncfCable):
            q, v = original.get_coordinates(source_context)
            leaf.set_coordinates(target_context, q, v)
            continue
        if leaf.num_continuous_states():
            target_context.SetContinuousState(
                source_context.get_continuous_state_vector().CopyToVector()
            )
        for group in range(target_context.num_discrete_state_groups()):
            target_context.SetDiscreteState(
                group, source_context.get_discrete_state(group).CopyToVector()
            )
    return twin, twin_context


def _state_entries(vehicle, index: int, gain: float = 1.0) -> PortEntry:
    return PortEntry(vehicle, "state", index, "output", gain)


def tow_signals(system, context) -> tuple[dict[str, Signal], dict[str, Signal]]:
    """The named inputs and outputs a TowSystem offers, about ``context``.

    Inputs (all additive perturbations; SI):

    - ``towing_speed_command`` (m/s), ``towing_heading_command`` (rad),
      ``towing_depth_command`` (m): the towing reference source's outputs;
    - ``towfish_depth_command`` (m): the towfish reference's depth;
    - ``current_north``, ``current_east``, ``current_down`` (m/s): a uniform current,
      at the ``current`` inputs of the cable and both vehicles together;
    - ``towing_tow_force_{north,east,down}``, ``towfish_tow_force_{north,east,down}``
      (N, world): a force at the vehicle's tow point, added to the cable's;
    - with a hull on a track (a ship): ``ship_heave`` (m, +down), ``ship_roll``,
      ``ship_pitch`` (rad) and their rates ``ship_heave_rate`` (m/s), ``ship_roll_rate``,
      ``ship_pitch_rate`` (rad/s) (:data:`SHIP_MOTION_INPUTS`), at the tow point's
      ``wave_motion`` input: separate value and rate inputs, to be driven consistently
      (module docstring, :data:`SHIP_MOTION_RATES`).

    Outputs:

    - ``towfish_{depth, x, y}`` (m), ``towfish_{roll, pitch, heading}`` (rad),
      ``towfish_surge`` (m/s), ``towfish_cross_track``, ``towfish_along_track`` (m, across
      and along the steady tow's direction); the same with ``towing_`` for the towing
      vehicle, and ``towing_speed`` (its surge, m/s);
    - ``towing_force_{north,east,down}``, ``towfish_force_{north,east,down}`` (N): the
      interaction forces, the cable's force on each vehicle; ``towing_tension``,
      ``towfish_tension`` (N): their magnitudes;
    - ``towfish_elevator``, ``towfish_rudder``, ``towing_thrust``, ``towing_rudder``,
      ``towing_stern_plane``: the actuators' states (rad, N);
    - with a clump weight instead of the towfish, ``towed_body_depth`` (m).
    """
    inputs: dict[str, Signal] = {}
    outputs: dict[str, Signal] = {}
    velocity = _tow_velocity(system, context)
    heading = float(np.arctan2(velocity[1], velocity[0]))
    along = np.array([np.cos(heading), np.sin(heading)])
    across = np.array([-np.sin(heading), np.cos(heading)])

    source = system.diagram.GetSubsystemByName("towing_reference")
    name = source.get_output_port(0).get_name()
    for index, (signal, unit) in enumerate(
        (
            ("towing_depth_command", "m"),
            ("towing_heading_command", "rad"),
            ("towing_speed_command", "m/s"),
        )
    ):
        inputs[signal] = Signal(signal, (PortEntry(source, name, index, "output"),), unit)
    if system.towfish_reference is not None:
        source = system.towfish_reference
        name = source.get_output_port(0).get_name()
        inputs["towfish_depth_command"] = Signal(
            "towfish_depth_command", (PortEntry(source, name, 0, "output"),), "m"
        )
    if system.ship is not None:
        tow_point = system.ship.tow_point
        for index, (signal, unit) in enumerate(SHIP_MOTION_INPUTS):
            entry = PortEntry(tow_point, "wave_motion", index, "input")
            inputs[signal] = Signal(signal, (entry,), unit)
    vehicles = [
        (role, vehicle)
        for role, vehicle in (("towing", system.towing_vehicle), ("towfish", system.towfish))
        if vehicle is not None
    ]
    for k, axis in enumerate(_AXES):
        entries = [PortEntry(system.cable, "current", k, "input")]
        entries += [PortEntry(vehicle, "current", k, "input") for _, vehicle in vehicles]
        inputs[f"current_{axis}"] = Signal(f"current_{axis}", tuple(entries), "m/s")
        for role, vehicle in vehicles:
            signal = f"{role}_tow_force_{axis}"
            inputs[signal] = Signal(signal, (PortEntry(vehicle, "tow_force", k, "input"),), "N")

    cable = system.cable
    for role, vehicle in vehicles:
        for label, index in _VEHICLE_STATES.items():
            unit = "m" if index < 3 else ("rad" if index < 6 else "m/s")
            key = {"z": "depth"}.get(label, label)
            outputs[f"{role}_{key}"] = Signal(
                f"{role}_{key}", (_state_entries(vehicle, index),), unit
            )
        outputs[f"{role}_cross_track"] = Signal(
            f"{role}_cross_track",
            (_state_entries(vehicle, 0, across[0]), _state_entries(vehicle, 1, across[1])),
            "m",
        )
        outputs[f"{role}_along_track"] = Signal(
            f"{role}_along_track",
            (_state_entries(vehicle, 0, along[0]), _state_entries(vehicle, 1, along[1])),
            "m",
        )
        for k, actuator in enumerate(vehicle.actuator_names):
            outputs[f"{role}_{actuator}"] = Signal(
                f"{role}_{actuator}",
                (PortEntry(vehicle, "actuator_state", k, "output"),),
                "N" if actuator == "thrust" else "rad",
            )
    if system.towing_vehicle is not None:
        outputs["towing_speed"] = Signal(
            "towing_speed", (_state_entries(system.towing_vehicle, 6),), "m/s"
        )
    cable_context = cable.GetMyContextFromRoot(context)
    for role, port in (("towing", "end_a_force"), ("towfish", "end_b_force")):
        force = np.array(cable.GetOutputPort(port).Eval(cable_context), dtype=float)
        for k, axis in enumerate(_AXES):
            outputs[f"{role}_force_{axis}"] = Signal(
                f"{role}_force_{axis}", (PortEntry(cable, port, k, "output"),), "N"
            )
        magnitude = float(np.linalg.norm(force))
        if magnitude > 0.0:
            outputs[f"{role}_tension"] = Signal(
                f"{role}_tension",
                tuple(PortEntry(cable, port, k, "output", force[k] / magnitude) for k in range(3)),
                "N",
            )
    if system.towfish is None:
        z_last = 3 * cable.num_elements + 2
        outputs["towed_body_depth"] = Signal(
            "towed_body_depth", (PortEntry(cable, "node_positions", z_last, "output"),), "m"
        )
    return inputs, outputs


def _tow_velocity(system, context) -> np.ndarray:
    """The steady tow's velocity: the towing end's tow point velocity (m/s, world)."""
    cable = system.cable
    port = cable.GetInputPort("end_a_kinematics")
    kinematics = port.Eval(cable.GetMyContextFromRoot(context))
    return np.array(kinematics[3:6], dtype=float)


def _pick(names, available: dict, kind: str) -> list:
    picked = []
    for name in names:
        if name not in available:
            raise ValueError(
                f"no {kind} named {name!r} in this towed system; the {kind}s are "
                f"{sorted(available)}"
            )
        picked.append(available[name])
    return picked


def linearize_tow_system(
    system,
    context,
    inputs: list[str] | tuple[str, ...] | None = None,
    outputs: list[str] | tuple[str, ...] | None = None,
    *,
    break_loop: str | list[str] | None = None,
    continuous_twin_allowed: bool = True,
    steady_tolerance: float = STEADY_TOLERANCE,
) -> LinearModel:
    """The continuous linear model of the whole towed system about a steady tow.

    The Diagram of :func:`~tow_drake.scenarios.tow_system.build_tow_system` (towing vehicle,
    cable, towfish, controllers, guidance) is linearised leaf by leaf (vehicles,
    controllers and guidance by AutoDiffXd, the cable by its analytic tangents) and
    assembled through its connections
    (:func:`~tow_drake.linearization.assemble.linearize_diagram`), in the frame moving
    with the steady tow (module docstring): ``d(dx)/dt = A dx + B du``, ``dy = C dx +
    D du``, with ``dx`` the deviation from the steady motion.

    The cable must be continuous: a TowSystem with the default discrete cable is
    replaced by its continuous twin (same scenario, ``cable_time_step=0.0``,
    ``integrator="runge_kutta3"``, state copied; see :func:`continuous_twin`), which the
    model's ``notes`` record; Drake's ``Linearize`` is never called (it would abort on
    the mixed continuous/discrete Diagram).

    Parameters
    ----------
    system : TowSystem
        From :func:`~tow_drake.scenarios.build_tow_system`.
    context : Context
        Its root context at a steady tow: :func:`~tow_drake.scenarios.solve_statics`
        then :func:`~tow_drake.scenarios.set_initial_state`.
    inputs : list of str, optional
        Input names (:func:`tow_signals`); default: the commands the system has
        (:data:`DEFAULT_INPUTS`).
    outputs : list of str, optional
        Output names (:func:`tow_signals`); default ``["towfish_depth"]``.
    break_loop : str or list of str, optional
        Keys of :data:`BREAK_POINTS` (e.g. ``"towfish_elevator"``): cut each actuator
        command's connection and add the input ``"<name>_injected"`` and output
        ``"<name>_controller"`` (loop transfer ``L = -G``, see :data:`BREAK_POINTS`).
        These inputs and outputs are appended to ``inputs`` and ``outputs`` unless named
        there. With every fin of a vehicle broken and no input applied, its fins are held
        at their trim: the passive vehicle.
    continuous_twin_allowed : bool
        Linearise a discrete cable's continuous twin (default True); False raises
        ValueError for a discrete cable instead.
    steady_tolerance : float
        Largest moving-frame derivative accepted on any state (its rate unit: m/s,
        m/s^2, rad/s, ...). Default 1e-2 (the statics' steady tow leaves 2.7e-3 m/s on
        the towing autopilot's speed integral, whose command is the speed over ground
        while it regulates the surge velocity u = U cos(theta)).

    Returns
    -------
    LinearModel
        Every state of the coupled system but the cable's prescribed coordinates (272 at
        20 elements), the chosen inputs and outputs, ``x0``, ``drift`` (the tow velocity
        on the positions), ``neutral_modes`` and ``notes``.

    Raises
    ------
    ValueError
        An input or output name that does not exist (the valid ones are listed); a
        context that is not at a steady tow (the worst state, its moving-frame
        derivative and the threshold are named); a discrete cable with
        ``continuous_twin_allowed=False``; a leaf that cannot be linearised.
    """
    notes: list[str] = []
    if not isinstance(system.cable, ContinuousAncfCable):
        if not continuous_twin_allowed:
            raise ValueError(
                f"the cable is discrete (cable_time_step {system.cable.time_step} s): build "
                "the scenario with cable_time_step=0.0 and integrator='runge_kutta3' (its "
                "continuous twin) or allow continuous_twin_allowed; Drake cannot linearise "
                "a Diagram mixing continuous and discrete state"
            )
        system, context = continuous_twin(system, context)
        notes.append(
            "linearised the continuous twin: the cable's discrete step replaced by its "
            "continuous mode (cable_time_step=0.0, runge_kutta3), the state copied"
        )
    available_inputs, available_outputs = tow_signals(system, context)
    if inputs is None:
        inputs = [name for name in DEFAULT_INPUTS if name in available_inputs]
    if outputs is None:
        outputs = list(DEFAULT_OUTPUTS) if "towfish_depth" in available_outputs else []
    breaks = []
    break_inputs, break_outputs = [], []
    points = (
        []
        if break_loop is None
        else ([break_loop] if isinstance(break_loop, str) else list(break_loop))
    )
    for point in points:
        if point not in BREAK_POINTS:
            raise ValueError(
                f"no break point named {point!r}; the break points are {sorted(BREAK_POINTS)}"
            )
        vehicle_name, controller_name, actuator = BREAK_POINTS[point]
        if not system.diagram.HasSubsystemNamed(vehicle_name):
            raise ValueError(f"break point {point!r}: this system has no {vehicle_name}")
        vehicle = system.diagram.GetSubsystemByName(vehicle_name)
        controller = system.diagram.GetSubsystemByName(controller_name)
        if actuator not in vehicle.actuator_names:
            raise ValueError(
                f"break point {point!r}: {vehicle_name} has no {actuator!r} (its "
                f"actuators are {list(vehicle.actuator_names)})"
            )
        k = list(vehicle.actuator_names).index(actuator)
        cut = PortEntry(vehicle, "actuator_command", k, "input")
        breaks.append(cut)
        break_inputs.append(Signal(f"{point}_injected", (cut,), _unit(actuator)))
        break_outputs.append(
            Signal(
                f"{point}_controller",
                (PortEntry(controller, "actuator_command", k, "output"),),
                _unit(actuator),
            )
        )
        notes.append(
            f"loop broken at {vehicle_name}'s {actuator} command: input {point}_injected "
            f"feeds it alone, output {point}_controller is the controller's command; loop "
            "transfer L = -G"
        )
    available_inputs.update({signal.name: signal for signal in break_inputs})
    available_outputs.update({signal.name: signal for signal in break_outputs})
    inputs = list(inputs) + [s.name for s in break_inputs if s.name not in inputs]
    outputs = list(outputs) + [s.name for s in break_outputs if s.name not in outputs]
    input_signals = _pick(inputs, available_inputs, "input")
    output_signals = _pick(outputs, available_outputs, "output")
    extra = [(system.cable, "current")] + [
        (vehicle, port)
        for vehicle in (system.towing_vehicle, system.towfish)
        if vehicle is not None
        for port in ("current",)
    ]
    model, info = linearize_diagram(
        system.diagram,
        context,
        inputs=input_signals,
        outputs=output_signals,
        breaks=breaks,
        extra_input_ports=extra,
    )
    velocity = _tow_velocity(system, context)
    speed = float(np.linalg.norm(velocity[:2]))
    if not speed > 0.0:
        raise ValueError(
            "not a steady tow: the towing end's tow point does not move (velocity "
            f"{velocity} m/s); solve_statics and set_initial_state put the system there"
        )
    drift, along, across = _drift(info["blocks"], velocity, model.num_states)
    residual = info["derivative"] - drift
    worst = int(np.argmax(np.abs(residual)))
    if not np.abs(residual[worst]) <= steady_tolerance:
        raise ValueError(
            "the context is not at a steady tow: in the frame moving at the tow velocity "
            f"{np.round(velocity, 4)} m/s the state {model.state_names[worst]!r} changes at "
            f"{residual[worst]:.4g} {_rate_unit(model.state_units[worst])}, above the "
            f"steady_tolerance {steady_tolerance:g}; start from solve_statics and "
            "set_initial_state"
        )
    neutral = {}
    scale = np.max(np.abs(model.A))
    heading = float(np.arctan2(velocity[1], velocity[0]))
    for name, vector in (("along_track", along), ("cross_track", across)):
        norm = np.linalg.norm(vector)
        if np.linalg.norm(model.A @ vector) <= NEUTRAL_TOLERANCE * scale * norm:
            neutral[name] = vector / norm
    notes.append(
        f"moving frame: positions relative to the steady motion at {speed:.4g} m/s, heading "
        f"{np.degrees(heading):.2f} deg; neutral modes {sorted(neutral)} (eigenvalue 0) kept"
    )
    return dataclasses.replace(
        model,
        drift=drift,
        residual=residual,
        neutral_modes=neutral,
        notes=notes,
        time=context.get_time(),
    )


def _unit(actuator: str) -> str:
    return "N" if actuator == "thrust" else "rad"


def _rate_unit(unit: str) -> str:
    rates = {"m": "m/s", "m/s": "m/s^2", "rad": "rad/s", "rad/s": "rad/s^2", "1/s": "1/s^2"}
    return rates.get(unit, f"({unit})/s")


def _drift(blocks, velocity: np.ndarray, num_states: int):
    """The steady motion's rate on each state and the along/across shift vectors."""
    drift = np.zeros(num_states)
    heading = float(np.arctan2(velocity[1], velocity[0]))
    direction = {
        "along": np.array([np.cos(heading), np.sin(heading), 0.0]),
        "across": np.array([-np.sin(heading), np.cos(heading), 0.0]),
    }
    shifts = {key: np.zeros(num_states) for key in direction}
    offset = 0
    for block in blocks:
        system = block.system
        count = block.A.shape[0]
        axes = np.full(count, -1)
        type_name = type(system).__name__
        if isinstance(system, AncfCable):
            local = block.state_indices
            position = (local < system.num_coordinates) & (local % 6 < 3)
            axes[position] = local[position] % 6
        elif type_name.startswith("MarineVehicle"):
            axes[:3] = np.arange(3)
        elif type_name.startswith("PrescribedTrack"):
            axes[:2] = np.arange(2)
        for i in np.flatnonzero(axes >= 0):
            drift[offset + i] = velocity[axes[i]]
            for key, vector in direction.items():
                shifts[key][offset + i] = vector[axes[i]]
        offset += count
    return drift, shifts["along"], shifts["across"]

"""The towed system as one Drake Diagram: towing vehicle, ANCF tow cable, towfish.

    towing autopilot -> towing vehicle --tow point kinematics--> cable end A
    towfish autopilot -> towfish       --tow point kinematics--> cable end B
    pursuit guidance (towfish state, towing tow point) -> towfish autopilot heading
    cable end A force -> towing vehicle tow_force;  cable end B force -> towfish tow_force

Each vehicle is a 6-DOF :class:`~tow_drake.vehicles.MarineVehicle` steered by the
controller its scenario names (:mod:`~tow_drake.scenarios.controllers`); the towing end may
instead be a :class:`~tow_drake.vehicles.prescribed_track.PrescribedTrack`, or a ship in a
seaway, and the towed body a clump weight at the cable's end B (its lumped end body).
LOS guidance (``Scenario.guidance``) steers the towing end, vehicle, track or ship.

The ship (``towing_end: ship``)::

    commands [-> LOS guidance] -> track --vehicle_state--> ship tow point --> cable end A
    wave loads (JONSWAP) -> ship heave-roll-pitch --wave_motion--> ship tow point

The track moves the ship's calm-water reference point (its centre of gravity); the
:class:`~tow_drake.sea.ship_wave_loads.WaveLoadSource` drives either the true
:class:`~tow_drake.sea.ship_roll.ShipHeaveRollPitch` or the identified LTI model as a
continuous system (:func:`~tow_drake.sea.ship_motion.wave_motion_system`); without a sea
the wave motion is zero. The :class:`~tow_drake.sea.ship_motion.ShipTowPoint` puts the tow
point on its lever arm. The cable is an
:class:`~tow_drake.cable.AncfCable` with both ends pinned to the vehicles' tow points, in
its discrete mode (its own implicit step, forces held over the step) or continuous.
With a depth profile of the current (``WaterParams.current_profile``) each vehicle's
``current`` input is fed by a :class:`~tow_drake.sea.current.CurrentAtDepth` of its own
state (the current at its depth); the cable applies the profile at each of its points.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem, OutputPort
from pydrake.systems.primitives import (
    ConstantVectorSource,
    LogVectorOutput,
    MatrixGain,
    TrajectorySource,
    VectorLogSink,
)

from tow_drake.cable import AncfCable
from tow_drake.guidance import LosGuidance, PursuitGuidance
from tow_drake.scenarios.controllers import build_controller
from tow_drake.scenarios.scenario import Scenario, Schedule, command_trajectory
from tow_drake.sea.current import CurrentAtDepth
from tow_drake.sea.ship_motion import (
    WAVE_MOTION_SIZE,
    ShipTowPoint,
    identify_ship_motion,
    wave_motion_system,
)
from tow_drake.sea.ship_roll import ShipHeaveRollPitch
from tow_drake.sea.ship_wave_loads import WaveLoads, WaveLoadSource
from tow_drake.sea.waves import WaveField
from tow_drake.signals import NUM_RIGID_STATES
from tow_drake.sysid import StateSpaceModel
from tow_drake.vehicles import MarineVehicle
from tow_drake.vehicles.prescribed_track import PrescribedTrack


@dataclass
class ShipParts:
    """A tow point on a hull's lever arm and the wave motion that moves it.

    A ship (``towing_end: ship``), or the towing vehicle's identified stand-in in a sea,
    which runs as a ship on the track.

    Attributes
    ----------
    tow_point : ShipTowPoint
        The tow point on the lever arm (:class:`~tow_drake.sea.ship_motion.ShipTowPoint`).
    motion : LeafSystem
        The system giving the hull's wave motion: the true heave-roll-pitch model, the
        identified model's ``LinearSystem``, or a zero source in still water.
    motion_model : StateSpaceModel or None
        The identified discrete model (``wave_response: identified``, and the stand-in).
    wave_source : WaveLoadSource or None
        The sea's loads on the ship; None in still water and for the stand-in (driven by
        the encountered elevation).
    """

    tow_point: ShipTowPoint
    motion: LeafSystem
    motion_model: StateSpaceModel | None = None
    wave_source: WaveLoadSource | None = None


@dataclass
class TowSystem:
    """The built Diagram and handles to its parts (see :func:`build_tow_system`).

    ``towing_vehicle`` and ``towing_controller`` are None on a prescribed track or a ship
    (then ``track`` is set); ``towfish``, ``towfish_controller`` and ``towfish_reference``
    are None with a clump weight (then the cable's end B is the body). ``ship`` holds the
    tow point and wave motion of a ship or of the towing vehicle's identified stand-in
    (:class:`ShipParts`); ``towing_wave_loads`` is the simulated towing vehicle's hull
    wave loads in a sea (``wave_response: true``).
    """

    scenario: Scenario
    diagram: Diagram
    cable: AncfCable
    loggers: dict[str, VectorLogSink]
    towing_vehicle: MarineVehicle | None = None
    towing_controller: LeafSystem | None = None
    track: LeafSystem | None = None
    towfish: MarineVehicle | None = None
    towfish_controller: LeafSystem | None = None
    towfish_reference: TrajectorySource | None = None
    towing_guidance: LeafSystem | None = None
    ship: ShipParts | None = None
    towing_wave_loads: LeafSystem | None = None


def _commands(scenario: Scenario, depth: Schedule, speed: Schedule) -> TrajectorySource:
    """A source of [depth (m), heading (rad), speed (m/s)] over the run."""
    end = scenario.duration + 1.0
    return TrajectorySource(command_trajectory([depth, scenario.heading, speed], end))


def towfish_depth_schedule(scenario: Scenario, steady_depth: float) -> Schedule:
    """The towfish's depth command (m): its steady-tow depth plus the scheduled change."""
    change = scenario.towfish_depth_change
    return Schedule(
        times=change.times,
        values=[steady_depth + v for v in change.values],
        interpolation=change.interpolation,
    )


def _point_selector(builder: DiagramBuilder, name: str, node: int, num_nodes: int):
    """A MatrixGain picking node ``node``'s position from a cable's node positions."""
    selector = np.zeros((3, 3 * num_nodes))
    selector[:, 3 * node : 3 * node + 3] = np.eye(3)
    return builder.AddNamedSystem(name, MatrixGain(selector))


def _add_steered_vehicle(
    builder: DiagramBuilder,
    scenario: Scenario,
    role: str,
    cable: AncfCable,
    end: int,
    tie: str,
    *,
    wave_wrench_input: bool = False,
):
    """A vehicle and its controller, tied to the cable's end ``end`` (0: A, 1: B).

    Returns the vehicle and its controller; the controller's ``reference`` input is left
    for the caller (guidance may come between). ``wave_wrench_input`` gives the vehicle
    its ``wave_wrench`` input (for the hull's wave loads).
    """
    params, name, controller_name = (
        (scenario.towing_vehicle, "towing_vehicle", scenario.towing_controller)
        if role == "towing"
        else (scenario.towfish, "towfish", scenario.towfish_controller)
    )
    vehicle = builder.AddNamedSystem(
        name,
        MarineVehicle(scenario.plant(role), scenario.water, wave_wrench_input=wave_wrench_input),
    )
    controller = builder.AddNamedSystem(
        f"{role}_controller", build_controller(controller_name, params, scenario, role)
    )
    builder.Connect(vehicle.GetOutputPort("state"), controller.GetInputPort("vehicle_state"))
    builder.Connect(
        controller.GetOutputPort("actuator_command"), vehicle.GetInputPort("actuator_command")
    )
    prefix = ("end_a", "end_b")[end]
    builder.Connect(
        vehicle.GetOutputPort("tow_point_kinematics"), cable.GetInputPort(f"{prefix}_kinematics")
    )
    builder.Connect(cable.GetOutputPort(f"{prefix}_force"), vehicle.GetInputPort("tow_force"))
    if scenario.water.current_profile is not None:  # else the vehicle's water.current
        current = builder.AddNamedSystem(f"{role}_current", CurrentAtDepth(scenario.water))
        builder.Connect(vehicle.GetOutputPort("state"), current.GetInputPort("state"))
        builder.Connect(current.GetOutputPort("current"), vehicle.GetInputPort("current"))
    if tie == "vehicle":
        builder.Connect(
            vehicle.GetOutputPort("tow_point_mobility"), cable.GetInputPort(f"{prefix}_mobility")
        )
    return vehicle, controller


def _add_towing_guidance(
    builder: DiagramBuilder, scenario: Scenario, state_port: OutputPort, commands_port: OutputPort
) -> LeafSystem:
    """LOS guidance reading the towing end's ``state_port`` and passing on its commands."""
    guidance = builder.AddNamedSystem("towing_guidance", LosGuidance(scenario.guidance))
    builder.Connect(state_port, guidance.GetInputPort("vehicle_state"))
    builder.Connect(commands_port, guidance.GetInputPort("reference"))
    return guidance


def _add_tow_point(
    builder: DiagramBuilder, lever_arm, hull_state_port: OutputPort, motion_port: OutputPort
) -> ShipTowPoint:
    """A :class:`ShipTowPoint` on ``lever_arm``, read from a hull's state and wave motion."""
    tow_point = builder.AddNamedSystem("ship_tow_point", ShipTowPoint(lever_arm))
    builder.Connect(hull_state_port, tow_point.GetInputPort("ship_state"))
    builder.Connect(motion_port, tow_point.GetInputPort("wave_motion"))
    return tow_point


def _add_ship(
    builder: DiagramBuilder, scenario: Scenario, ship_state_port: OutputPort
) -> tuple[ShipParts, OutputPort]:
    """The ship's wave motion and its tow point, for ``towing_end: ship``.

    Still water (``sea`` None): zero wave motion. A sea: its wave loads on the ship at
    zero speed drive the true heave-roll-pitch model or the identified one (identified on
    waves of seed ``sea.seed + 1``, run as a continuous system). Returns the
    :class:`ShipParts` and the wave-motion port (6: heave, roll, pitch and their rates).
    """
    s = scenario
    source = model = None
    if s.sea is None:
        motion = builder.AddNamedSystem(
            "ship_motion", ConstantVectorSource(np.zeros(WAVE_MOTION_SIZE))
        )
        motion_port = motion.get_output_port()
    else:
        field = WaveField.irregular(s.sea, s.water)
        source = builder.AddNamedSystem("waves", WaveLoadSource(WaveLoads(field, s.ship, s.water)))
        if s.wave_response == "true":
            motion = builder.AddNamedSystem("ship_motion", ShipHeaveRollPitch(s.ship, s.water))
            motion_port = motion.GetOutputPort("state")
            loads_port = motion.GetInputPort("wave_loads")
        else:
            model = identify_ship_motion(s.sea, s.ship, s.water, seed=s.sea.seed + 1)
            motion = builder.AddNamedSystem("ship_motion", wave_motion_system(model))
            motion_port = motion.get_output_port()
            loads_port = motion.get_input_port()
        builder.Connect(source.GetOutputPort("wave_loads"), loads_port)
    tow_point = _add_tow_point(builder, s.ship_lever_arm, ship_state_port, motion_port)
    return ShipParts(tow_point, motion, model, source), motion_port


def _add_towing_vehicle_in_sea(
    builder: DiagramBuilder,
    scenario: Scenario,
    *,
    vehicle: MarineVehicle | None = None,
    track: PrescribedTrack | None = None,
) -> tuple[dict, OutputPort, OutputPort | None]:
    """The towing VEHICLE in a sea (``towing_end: vehicle`` with ``sea`` set).

    ``wave_response: true`` (pass ``vehicle``, built with its ``wave_wrench`` input): the
    Froude-Krylov strip loads on its hull at its own position and attitude
    (:func:`~tow_drake.sea.hull_wave_loads.add_hull_wave_loads`). ``"identified"`` (pass
    ``track``, the vehicle's stand-in at its depth, speed and heading): the wave elevation
    encountered at the track point (:class:`~tow_drake.sea.hull_wave_loads.
    EncounteredElevation`) drives the vehicle's wave response identified in the same sea
    state on waves of seed ``sea.seed + 1`` (:func:`~tow_drake.sea.vehicle_wave_response.
    identify_vehicle_wave_response`, running straight at ``tow_speed`` and
    ``towing_depth`` without the cable's pull; identified once per sea, vehicle, water, speed
    and depth),
    as a continuous system (:func:`~tow_drake.sea.ship_motion.wave_motion_system`), and a
    :class:`~tow_drake.sea.ship_motion.ShipTowPoint` puts the tow point at the vehicle's
    tow-point lever arm about the track point heaving, rolling and pitching with it
    (about the upright: the vehicle's still-water trim pitch is left out).

    Returns
    -------
    parts : dict
        TowSystem parts: ``towing_wave_loads``, or ``ship`` (:class:`ShipParts`) for the
        stand-in.
    elevation : OutputPort
        The wave elevation at the vehicle (1, m, positive up).
    tow_point : OutputPort or None
        The stand-in's tow-point kinematics (6); None for the simulated vehicle.
    """
    from tow_drake.sea.hull_wave_loads import EncounteredElevation, add_hull_wave_loads
    from tow_drake.sea.vehicle_wave_response import identify_vehicle_wave_response

    s = scenario
    field = WaveField.irregular(s.sea, s.water)
    if vehicle is not None:
        loads = add_hull_wave_loads(builder, vehicle, field, s.water)
        return {"towing_wave_loads": loads}, loads.GetOutputPort("elevation"), None
    plant = s.plant("towing")
    model = identify_vehicle_wave_response(
        s.sea, plant, s.water, seed=s.sea.seed + 1, speed=s.tow_speed, depth=s.towing_depth
    )
    position = builder.AddNamedSystem(
        "towing_track_position", MatrixGain(np.eye(3, NUM_RIGID_STATES))
    )
    builder.Connect(track.GetOutputPort("vehicle_state"), position.get_input_port())
    elevation = builder.AddNamedSystem("towing_encountered_elevation", EncounteredElevation(field))
    builder.Connect(position.get_output_port(), elevation.GetInputPort("position"))
    motion = builder.AddNamedSystem("ship_motion", wave_motion_system(model))
    builder.Connect(elevation.GetOutputPort("elevation"), motion.get_input_port())
    tow_point = _add_tow_point(
        builder, s.towing_lever_arm, track.GetOutputPort("vehicle_state"), motion.get_output_port()
    )
    parts = {"ship": ShipParts(tow_point, motion, model)}
    return parts, elevation.GetOutputPort("elevation"), tow_point.GetOutputPort("kinematics")


def build_tow_system(scenario: Scenario, *, towfish_depth: float | None = None) -> TowSystem:
    """Wire the towed system into a Diagram.

    Parameters
    ----------
    scenario : Scenario
    towfish_depth : float, optional
        The towfish's steady depth (m), to which its scheduled depth change is added;
        :func:`~tow_drake.scenarios.statics.solve_statics` gives it. Default: 50 m.

    Returns
    -------
    TowSystem
        Its loggers: ``tow_point`` (6), ``towing_force``, ``towfish_force`` (3),
        ``cable_nodes``, ``tension``; with a towing vehicle ``towing_state`` (12) and
        ``towing_actuators``; with a hull on a track (a ship, or the towing vehicle's
        identified stand-in) ``ship_state`` (12, the track point as a level vehicle) and
        ``ship_motion`` (6: heave m, roll, pitch rad, then their rates); in a sea
        ``wave_elevation`` (1, m, positive up, at the ship's centre or the vehicle); with
        a towfish ``towfish_state``, ``towfish_actuators``, ``towfish_reference``; with a
        point body ``towed_body_position``; guidance and adaptation logs when present.
    """
    s = scenario
    builder = DiagramBuilder()
    parts: dict = {}
    implicit = s.tie == "implicit" and s.cable_time_step > 0.0
    simulated_towing_vehicle = s.towing_end == "vehicle" and not s.towing_vehicle_stand_in
    end_a = "vehicle" if implicit and simulated_towing_vehicle else "pinned"
    if s.point_body is not None:
        end_b = s.point_body
    else:
        end_b = "vehicle" if implicit else "pinned"
    cable = builder.AddNamedSystem(
        "cable",
        AncfCable(
            s.cable_params,
            s.num_elements,
            s.water,
            time_step=s.cable_time_step,
            end_a=end_a,
            end_b=end_b,
        ),
    )
    towing_commands = builder.AddNamedSystem(
        "towing_reference",
        _commands(s, Schedule.constant(s.towing_track_depth), s.speed_schedule),
    )
    guidance = None
    commands_port = towing_commands.get_output_port()
    wave_motion_port = elevation_port = None
    if simulated_towing_vehicle:
        towing, controller = _add_steered_vehicle(
            builder, s, "towing", cable, 0, end_a, wave_wrench_input=s.sea is not None
        )
        if s.sea is not None:
            sea_parts, elevation_port, _ = _add_towing_vehicle_in_sea(builder, s, vehicle=towing)
            parts.update(sea_parts)
        if s.guidance is not None:
            guidance = _add_towing_guidance(
                builder, s, towing.GetOutputPort("state"), commands_port
            )
            commands_port = guidance.GetOutputPort("reference")
        builder.Connect(commands_port, controller.GetInputPort("reference"))
        tow_point_port = towing.GetOutputPort("tow_point_kinematics")
        parts.update(towing_vehicle=towing, towing_controller=controller)
    else:
        track = builder.AddNamedSystem("towing_track", PrescribedTrack(s.track))
        if s.guidance is not None:  # reads the pose alone: vehicle_state feeds through
            guidance = _add_towing_guidance(
                builder, s, track.GetOutputPort("pose_state"), commands_port
            )
            commands_port = guidance.GetOutputPort("reference")
        builder.Connect(commands_port, track.GetInputPort("reference"))
        if s.towing_end == "ship":
            ship, wave_motion_port = _add_ship(builder, s, track.GetOutputPort("vehicle_state"))
            parts.update(ship=ship)
            tow_point_port = ship.tow_point.GetOutputPort("kinematics")
            if ship.wave_source is not None:
                elevation_port = ship.wave_source.GetOutputPort("elevation")
        elif s.towing_vehicle_stand_in:
            sea_parts, elevation_port, tow_point_port = _add_towing_vehicle_in_sea(
                builder, s, track=track
            )
            parts.update(sea_parts)
            wave_motion_port = parts["ship"].motion.get_output_port()
        else:
            tow_point_port = track.GetOutputPort("tow_point_kinematics")
        builder.Connect(tow_point_port, cable.GetInputPort("end_a_kinematics"))
        parts.update(track=track)
    if guidance is not None:
        parts.update(towing_guidance=guidance)
    period = s.log_period
    loggers = {
        "tow_point": LogVectorOutput(tow_point_port, builder, period),
        "towing_force": LogVectorOutput(cable.GetOutputPort("end_a_force"), builder, period),
        "towfish_force": LogVectorOutput(cable.GetOutputPort("end_b_force"), builder, period),
        "cable_nodes": LogVectorOutput(cable.GetOutputPort("node_positions"), builder, period),
        "tension": LogVectorOutput(cable.GetOutputPort("tension"), builder, period),
    }
    if guidance is not None:
        for name in ("cross_track_error", "active_segment", "reference"):
            loggers[f"towing_guidance_{name}"] = LogVectorOutput(
                guidance.GetOutputPort(name), builder, period
            )
    for role, controller_system in (("towing", parts.get("towing_controller")),):
        if controller_system is not None and controller_system.HasOutputPort("adaptation"):
            loggers[f"{role}_adaptation"] = LogVectorOutput(
                controller_system.GetOutputPort("adaptation"), builder, period
            )
    if simulated_towing_vehicle:
        loggers["towing_state"] = LogVectorOutput(towing.GetOutputPort("state"), builder, period)
        loggers["towing_actuators"] = LogVectorOutput(
            towing.GetOutputPort("actuator_state"), builder, period
        )
    if wave_motion_port is not None:  # a hull on a track: the ship or the vehicle's stand-in
        loggers["ship_state"] = LogVectorOutput(
            parts["track"].GetOutputPort("vehicle_state"), builder, period
        )
        loggers["ship_motion"] = LogVectorOutput(wave_motion_port, builder, period)
    if elevation_port is not None:
        loggers["wave_elevation"] = LogVectorOutput(elevation_port, builder, period)
    if s.towed_body == "towfish":
        fish, fish_controller = _add_steered_vehicle(builder, s, "towfish", cable, 1, end_b)
        steady = 50.0 if towfish_depth is None else towfish_depth
        fish_reference = builder.AddNamedSystem(
            "towfish_reference",
            _commands(s, towfish_depth_schedule(s, steady), Schedule.constant(0.0)),
        )
        fish_reference_port = fish_reference.get_output_port()
        if s.towfish_pursuit:
            pursuit = builder.AddNamedSystem("towfish_guidance", PursuitGuidance())
            tow_point_position = builder.AddNamedSystem(
                "tow_point_position", MatrixGain(np.hstack([np.eye(3), np.zeros((3, 3))]))
            )
            builder.Connect(tow_point_port, tow_point_position.get_input_port())
            builder.Connect(
                tow_point_position.get_output_port(), pursuit.GetInputPort("target_position")
            )
            builder.Connect(fish.GetOutputPort("state"), pursuit.GetInputPort("follower_state"))
            builder.Connect(fish_reference_port, pursuit.GetInputPort("reference"))
            fish_reference_port = pursuit.GetOutputPort("reference")
        builder.Connect(fish_reference_port, fish_controller.GetInputPort("reference"))
        loggers["towfish_state"] = LogVectorOutput(fish.GetOutputPort("state"), builder, period)
        loggers["towfish_actuators"] = LogVectorOutput(
            fish.GetOutputPort("actuator_state"), builder, period
        )
        loggers["towfish_reference"] = LogVectorOutput(fish_reference_port, builder, period)
        if fish_controller.HasOutputPort("adaptation"):
            loggers["towfish_adaptation"] = LogVectorOutput(
                fish_controller.GetOutputPort("adaptation"), builder, period
            )
        parts.update(
            towfish=fish, towfish_controller=fish_controller, towfish_reference=fish_reference
        )
    else:
        num_nodes = s.num_elements + 1
        body = _point_selector(builder, "towed_body_position", s.num_elements, num_nodes)
        builder.Connect(cable.GetOutputPort("node_positions"), body.get_input_port())
        loggers["towed_body_position"] = LogVectorOutput(body.get_output_port(), builder, period)
    diagram = builder.Build()
    diagram.set_name("towed_system")
    return TowSystem(s, diagram, cable, loggers, **parts)

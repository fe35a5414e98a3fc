"""The schema of a towing run: the system, its commands and how to simulate it.

A :class:`Scenario` is a typed dataclass of the parameter dataclasses, loadable from YAML
with Drake's ``pydrake.common.yaml`` (unknown keys rejected, every value validated). Its
manoeuvre is a set of command :class:`Schedule` s (heading, speed, towfish depth change
against time); its parts are chosen by name: the towing end (a 6-DOF vehicle, a
prescribed track, or a ship heaving, rolling and pitching in a seaway), the towed body
(the 6-DOF towfish or a clump weight), and each vehicle's controller from the registry of
:mod:`tow_drake.scenarios.controllers`. A JONSWAP sea (``sea``) moves the towing ship (or
the towing vehicle), by its true wave-response model or by one identified from data.

Units: SI; angles in rad, also in YAML files.
"""

# Drake's yaml loader resolves dataclass field types at run time: no
# `from __future__ import annotations` in this module.
import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from tow_drake._validation import (
    in_range,
    non_negative,
    positive,
    require_vector,
    validate_fields,
)
from tow_drake.control import AutopilotGains, LqrDesign, NnGains, PdGains
from tow_drake.guidance import LosParams
from tow_drake.params import (
    CableParams,
    LineType,
    TowedBodyParams,
    VehicleParams,
    WaterParams,
    load_params,
)
from tow_drake.sea.ship_motion import center_of_gravity_depth
from tow_drake.sea.ship_roll import ShipParams
from tow_drake.sea.waves import IrregularSeaParams
from tow_drake.vehicles.prescribed_track import TrackParams

INTERPOLATIONS = ("linear", "step")
TOWING_ENDS = ("vehicle", "track", "ship")
WAVE_RESPONSES = ("true", "identified")
TOWED_BODIES = ("towfish", "clump_weight", "depressor")
INTEGRATORS = ("runge_kutta2", "runge_kutta3")
TIES = ("implicit", "explicit")


@dataclass
class Schedule:
    """A command against time: values at times, held before the first and after the last.

    Attributes
    ----------
    times : list of float
        Strictly increasing times (s), at least one.
    values : list of float
        The command at each time (its unit is the command's: rad, m/s or m).
    interpolation : {"linear", "step"}
        ``"linear"`` ramps between the points (first-order hold); ``"step"`` holds each
        value until the next time (zero-order hold). Default ``"linear"``.
    """

    times: list[float] = field(default_factory=lambda: [0.0])
    values: list[float] = field(default_factory=lambda: [0.0])
    interpolation: str = "linear"

    def __post_init__(self) -> None:
        times = np.asarray(self.times, dtype=float)
        values = np.asarray(self.values, dtype=float)
        if times.ndim != 1 or times.size < 1 or times.shape != values.shape:
            raise ValueError(
                "Schedule.times and Schedule.values must be lists of the same length >= 1, "
                f"got {len(self.times)} times and {len(self.values)} values"
            )
        if not (np.all(np.isfinite(times)) and np.all(np.isfinite(values))):
            raise ValueError(f"Schedule times and values must be finite, got {self!r}")
        if np.any(np.diff(times) <= 0.0):
            raise ValueError(f"Schedule.times must be strictly increasing (s), got {self.times}")
        if self.interpolation not in INTERPOLATIONS:
            raise ValueError(
                f"Schedule.interpolation must be one of {INTERPOLATIONS}, "
                f"got {self.interpolation!r}"
            )
        self.times = [float(t) for t in times]
        self.values = [float(v) for v in values]

    @classmethod
    def constant(cls, value: float) -> "Schedule":
        """The same command at every time."""
        return cls(times=[0.0], values=[value])

    def value(self, time: float) -> float:
        """The command at ``time`` (s)."""
        times, values = np.asarray(self.times), np.asarray(self.values)
        if self.interpolation == "step":
            return float(values[max(0, np.searchsorted(times, time, side="right") - 1)])
        return float(np.interp(time, times, values))

    def points(self, end_time: float) -> tuple[np.ndarray, np.ndarray]:
        """Breakpoints (times, values) of a first-order hold from 0 to ``end_time`` (s).

        A step becomes a ramp over 1 ms, so that the command stays continuous.
        """
        times, values = [0.0], [self.value(0.0)]
        for t, v in zip(self.times, self.values, strict=True):
            if 0.0 < t < end_time:
                if self.interpolation == "step":
                    times.append(t)
                    values.append(self.value(t - 1e-9))
                    t = t + 1e-3
                times.append(t)
                values.append(v)
        if end_time > times[-1]:
            times.append(end_time)
            values.append(self.value(end_time))
        return np.asarray(times), np.asarray(values)


def command_trajectory(schedules: list[Schedule], end_time: float) -> PiecewisePolynomial:
    """Several schedules as one first-order-hold vector trajectory over [0, end_time] (s)."""
    breaks = sorted({t for s in schedules for t in s.points(end_time)[0]})
    times = np.asarray(breaks)
    rows = []
    for schedule in schedules:
        knot_times, knot_values = schedule.points(end_time)
        rows.append(np.interp(times, knot_times, knot_values))
    if times.size == 1:
        times = np.array([0.0, max(end_time, 1.0)])
        rows = [np.repeat(row, 2) for row in rows]
    return PiecewisePolynomial.FirstOrderHold(times, np.vstack(rows))


def _default_heading() -> Schedule:
    # the 90 degree starboard turn: straight for 30 s, then a 30 s ramp
    return Schedule(times=[0.0, 30.0, 60.0], values=[0.0, 0.0, math.pi / 2])


def _default_depth_change() -> Schedule:
    # the towfish is asked 10 m deeper than its steady-tow depth at 10 s
    return Schedule(times=[0.0, 10.0], values=[0.0, 10.0], interpolation="step")


@dataclass
class Scenario:
    """A towing run: the system, its commands and how to simulate it.

    Attributes
    ----------
    duration : float
        Simulated time (s). Default 120.
    tow_speed : float
        Steady tow speed (m/s): the statics are solved at it, and it is the speed command
        unless ``speed`` is given. Default 2.
    towing_depth : float
        Depth of the towing vehicle's command, or of a prescribed track's tow point (m).
        Default 3: just below the surface. Unused with ``towing_end: ship`` (the ship's
        reference point is its centre of gravity, d - KG below the surface, and its tow
        point ``ship_lever_arm`` from there).
    heading : Schedule
        Heading command of the towing end (rad, 0 north, positive to starboard). Default:
        0 until 30 s, then a ramp to pi/2 at 60 s (the 90 degree turn).
    speed : Schedule or None
        Speed command (m/s); None (default) holds ``tow_speed``.
    towfish_depth_change : Schedule
        Change of the towfish's depth command from its steady-tow depth (m). Default: a
        10 m step at 10 s.
    towing_end : {"vehicle", "track", "ship"}
        The 6-DOF towing vehicle (default); a tow point moved along the commanded
        heading and speed (:class:`~tow_drake.vehicles.prescribed_track.PrescribedTrack`,
        a ship whose own dynamics are not modelled); or ``"ship"``: the ship ``ship``
        whose calm-water reference point (its centre of gravity) follows a prescribed
        track and which heaves, rolls and pitches in ``sea``, the tow point at
        ``ship_lever_arm``
        (:class:`~tow_drake.sea.ship_motion.ShipTowPoint`).
    track : TrackParams
        The prescribed track's turn dynamics (``towing_end: track`` or ``ship``).
    sea : IrregularSeaParams or None
        A long-crested JONSWAP sea (:class:`~tow_drake.sea.waves.IrregularSeaParams`).
        None (default): still water, the run as without waves. With ``towing_end:
        ship`` the Froude-Krylov wave loads of a ship at zero speed
        (:class:`~tow_drake.sea.ship_wave_loads.WaveLoadSource`; ``sea.direction`` is the waves'
        travel direction from the bow toward starboard, fixed to the hull: a course
        change does not turn the sea) drive its heave, roll and pitch. With
        ``towing_end: vehicle`` the Froude-Krylov strip loads on the towing vehicle's
        hull at its position (``sea.direction`` from north toward east, world axes;
        :mod:`tow_drake.sea.hull_wave_loads`). Not with ``towing_end: track`` (a
        prescribed track does not respond to waves). The towfish and the cable feel no
        waves (they run deep).
    ship : ShipParams
        The towing ship (default: the thesis LNG carrier).
    ship_lever_arm : list of float
        The ship's tow point from its centre of gravity, body axes (forward, starboard,
        down; m). Default [-138, 0, 6]: the stern, 3 m below the waterline.
    wave_response : {"true", "identified"}
        How the towing end answers the sea: ``"true"`` (default) the model itself
        (:class:`~tow_drake.sea.ship_roll.ShipHeaveRollPitch` for the ship, the 6-DOF
        vehicle with its hull's wave loads); or ``"identified"``: an LTI model identified
        from a simulated record of that model in the same sea state with other waves
        (seed ``sea.seed + 1``; :func:`~tow_drake.sea.ship_motion.identify_ship_motion`,
        :func:`~tow_drake.sea.vehicle_wave_response.identify_vehicle_wave_response`), run as a
        continuous system (:func:`~tow_drake.sea.ship_motion.wave_motion_system`); the
        towing vehicle is then a prescribed track at its depth, speed and heading with
        the identified heave, roll and pitch about it (its controller unused). Unused
        without a sea.
    towed_body : {"towfish", "clump_weight", "depressor"}
        The 6-DOF towfish (default), or a point body at the cable's end: ``clump_weight``
        or ``depressor`` (a body whose wing's lift pulls down).
    clump_weight : TowedBodyParams
        The point body of ``towed_body: clump_weight``.
    depressor : TowedBodyParams
        The point body of ``towed_body: depressor`` (default
        :meth:`TowedBodyParams.depressor`).
    guidance : LosParams or None
        Line-of-sight path following for the towing end, vehicle, track or ship
        (:class:`~tow_drake.guidance.LosGuidance`: waypoints, lookahead, acceptance
        radius, integral gain): it gives the heading command, and ``heading`` is then
        unused. None (default): the heading schedule.
    towing_controller, towfish_controller : str
        Controller names from :data:`tow_drake.scenarios.controllers.CONTROLLERS`:
        ``"autopilot"`` (default), ``"pd"`` (the thesis's classical controller),
        ``"nn"`` (its neural-network adaptive controller) or ``"lqr"`` (an LQR for the
        towfish designed on the linearised coupled system; the towing vehicle under it
        gets the thesis PD).
    towing_gains, towfish_gains : AutopilotGains
        Gains of the ``"autopilot"`` controllers.
    towing_pd_gains, towfish_pd_gains : PdGains or None
        Gains of the ``"pd"`` controllers; None: the thesis's.
    towing_nn_gains, towfish_nn_gains : NnGains or None
        Gains of the ``"nn"`` controllers; None: the thesis's.
    towfish_lqr : LqrDesign or None
        Bryson's-rule weights (acceptable depth, attitude and heading errors, their
        integrals and fin deflections) of the towfish's ``"lqr"`` controller, designed on
        the linearised coupled system at ``tow_speed``; None: :class:`LqrDesign`'s
        defaults. (``"lqr"`` on the towing vehicle is the PD, ``towing_pd_gains``.)
    towfish_pursuit : bool
        Steer the towfish at the towing end's tow point (:class:`PursuitGuidance`)
        instead of the heading schedule. Default True.
    cable : CableParams
        The tow cable by material (default: the thesis cable).
    line_type : LineType or None
        The tow cable as a line type (mass and wet weight per metre, EA, EI, ...); when
        given it replaces ``cable``.
    num_elements : int
        ANCF elements. Default 20.
    cable_time_step : float
        Period of the cable's implicit step (s); 0 for continuous state. Default 0.05.
    tie : {"implicit", "explicit"}
        How the discrete cable meets the vehicles. ``"implicit"`` (default): each step
        solves the cable with the vehicles' tow-point mobility (``"vehicle"`` ends of
        :class:`~tow_drake.cable.AncfCable`), stable at large steps; ``"explicit"``: the
        cable's ends pinned to the tow points, the force held over the step (stable for
        the towfish only at steps of 20 ms or less).
    integrator : {"runge_kutta2", "runge_kutta3"}
        Drake integrator of the continuous states. ``runge_kutta2`` (default) steps at
        the cable's period (fixed step); ``runge_kutta3`` is error-controlled.
    integrator_accuracy : float
        Target accuracy of ``runge_kutta3`` (-). Default 1e-4.
    water : WaterParams
        The sea (default: still sea water).
    towing_vehicle, towfish : VehicleParams
        The vehicles as their controllers know them (default: the thesis vehicles).
    hydrodynamic_mismatch : float
        How far the simulated vehicles' hydrodynamics (drag, lift and added-mass
        coefficients, :meth:`HullCoefficients.scaled`) are from ``towing_vehicle`` and
        ``towfish``, the models the controllers are given: the plant's coefficients are
        the model's times (1 + mismatch) (-). Default 0: the model is exact.
    log_period : float
        Sampling period of the logs (s). Default 0.2.
    """

    duration: float = positive(120.0, "s")
    tow_speed: float = positive(2.0, "m/s")
    towing_depth: float = positive(3.0, "m")
    heading: Schedule = field(default_factory=_default_heading)
    speed: Schedule | None = None
    towfish_depth_change: Schedule = field(default_factory=_default_depth_change)
    towing_end: str = "vehicle"
    track: TrackParams = field(default_factory=TrackParams)
    sea: IrregularSeaParams | None = None
    ship: ShipParams = field(default_factory=ShipParams)
    ship_lever_arm: list[float] = field(default_factory=lambda: [-138.0, 0.0, 6.0])
    wave_response: str = "true"
    towed_body: str = "towfish"
    clump_weight: TowedBodyParams = field(default_factory=TowedBodyParams)
    depressor: TowedBodyParams = field(default_factory=TowedBodyParams.depressor)
    guidance: LosParams | None = None
    towing_controller: str = "autopilot"
    towfish_controller: str = "autopilot"
    towing_gains: AutopilotGains = field(default_factory=AutopilotGains)
    towfish_gains: AutopilotGains = field(
        default_factory=lambda: AutopilotGains(depth=0.05, pitch=1.0, pitch_rate=1.0)
    )
    towing_pd_gains: PdGains | None = None
    towfish_pd_gains: PdGains | None = None
    towing_nn_gains: NnGains | None = None
    towfish_nn_gains: NnGains | None = None
    towfish_lqr: LqrDesign | None = None
    towfish_pursuit: bool = True
    cable: CableParams = field(default_factory=CableParams)
    line_type: LineType | None = None
    num_elements: int = 20
    cable_time_step: float = non_negative(0.05, "s")
    tie: str = "implicit"
    integrator: str = "runge_kutta2"
    integrator_accuracy: float = positive(1e-4)
    water: WaterParams = field(default_factory=WaterParams)
    towing_vehicle: VehicleParams = field(default_factory=VehicleParams.towing_vehicle)
    towfish: VehicleParams = field(default_factory=VehicleParams.towfish)
    hydrodynamic_mismatch: float = in_range(0.0, -0.9, 10.0)
    log_period: float = positive(0.2, "s")

    def __post_init__(self) -> None:
        validate_fields(self)
        if not isinstance(self.num_elements, int) or self.num_elements < 1:
            raise ValueError(
                f"Scenario.num_elements must be an integer in [1, inf), got {self.num_elements!r}"
            )
        for name, choices in (
            ("towing_end", TOWING_ENDS),
            ("towed_body", TOWED_BODIES),
            ("integrator", INTEGRATORS),
            ("tie", TIES),
            ("wave_response", WAVE_RESPONSES),
        ):
            if getattr(self, name) not in choices:
                raise ValueError(
                    f"Scenario.{name} must be one of {choices}, got {getattr(self, name)!r}"
                )
        if self.integrator == "runge_kutta2" and self.cable_time_step == 0.0:
            raise ValueError(
                "Scenario.integrator runge_kutta2 steps at the cable's period: it needs "
                "cable_time_step in (0, inf) s (or use runge_kutta3 with a continuous cable)"
            )
        # the registry imports the control systems; checked here so a YAML typo fails early
        from tow_drake.scenarios.controllers import CONTROLLERS

        for name in ("towing_controller", "towfish_controller"):
            if getattr(self, name) not in CONTROLLERS:
                raise ValueError(
                    f"Scenario.{name} must be one of {sorted(CONTROLLERS)}, "
                    f"got {getattr(self, name)!r}"
                )
        if self.towfish.actuators.has_propeller:
            raise ValueError("Scenario.towfish must have no propeller (it is towed)")
        if not self.towing_vehicle.actuators.has_propeller:
            raise ValueError("Scenario.towing_vehicle needs a propeller")
        self.ship_lever_arm = [
            float(v) for v in require_vector("Scenario.ship_lever_arm", self.ship_lever_arm, 3, "m")
        ]
        if self.sea is not None and self.towing_end == "track":
            raise ValueError(
                "Scenario.sea moves a ship or a vehicle; a prescribed track does not respond "
                "to waves: towing_end must be 'ship' or 'vehicle' with a sea, got 'track'"
            )
        if self.speed is not None and min(self.speed.values) <= 0.0:
            raise ValueError(
                f"Scenario.speed values must be in (0, inf) m/s, got {self.speed.values}"
            )

    def plant(self, role: str) -> VehicleParams:
        """The simulated vehicle of ``role`` ("towing" or "towfish"): the model with its
        hydrodynamic coefficients off by ``hydrodynamic_mismatch``."""
        model = self.towing_vehicle if role == "towing" else self.towfish
        if self.hydrodynamic_mismatch == 0.0:
            return model
        return dataclasses.replace(model, hull=model.hull.scaled(1.0 + self.hydrodynamic_mismatch))

    @property
    def point_body(self) -> TowedBodyParams | None:
        """The towed point body (clump weight or depressor); None with the towfish."""
        return {"clump_weight": self.clump_weight, "depressor": self.depressor}.get(self.towed_body)

    @property
    def cable_params(self) -> CableParams:
        """The cable as the model takes it: ``line_type`` converted, else ``cable``."""
        if self.line_type is not None:
            return self.line_type.to_cable_params(self.water)
        return self.cable

    @property
    def towing_vehicle_stand_in(self) -> bool:
        """True when the towing vehicle is its identified wave response on a track.

        ``towing_end: vehicle`` with a sea and ``wave_response: identified``.
        """
        return (
            self.towing_end == "vehicle"
            and self.sea is not None
            and self.wave_response == "identified"
        )

    @property
    def towing_track_depth(self) -> float:
        """Depth of the prescribed track's point (m): the ship's centre of gravity (d - KG,
        negative above the water) with ``towing_end: ship``, else ``towing_depth``."""
        if self.towing_end == "ship":
            return center_of_gravity_depth(self.ship)
        return self.towing_depth

    @property
    def towing_lever_arm(self) -> list[float] | None:
        """Tow point from the track point, body axes (m), when the track carries a hull.

        ``ship_lever_arm`` with ``towing_end: ship``; the towing vehicle's tow point
        (``plant("towing").tow_point``) for its stand-in (:attr:`towing_vehicle_stand_in`);
        None for a bare track or a simulated towing vehicle.
        """
        if self.towing_end == "ship":
            return list(self.ship_lever_arm)
        if self.towing_vehicle_stand_in:
            return list(self.plant("towing").tow_point)
        return None

    @property
    def speed_schedule(self) -> Schedule:
        """The speed command (m/s): ``speed``, or ``tow_speed`` held."""
        return self.speed if self.speed is not None else Schedule.constant(self.tow_speed)

    @classmethod
    def from_yaml(cls, path: str | Path) -> "Scenario":
        """Load a scenario from YAML (unknown keys rejected, values validated)."""
        return load_params(cls, filename=path)

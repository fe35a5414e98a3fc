"""A vehicle held on a straight, level run by its PD autopilot, as a Diagram piece.

:func:`add_autopilot_straight_run` wires a :class:`~tow_drake.control.PdAutopilot` to a
:class:`~tow_drake.vehicles.MarineVehicle` already in a builder, with a constant reference
(the depth, heading north and the trimmed body surge) and, if given, a constant tow force;
:meth:`AutopilotStraightRun.set_initial_state` starts both from the straight-run trim
(:func:`~tow_drake.vehicles.trim_straight_run`), so that the run starts in equilibrium and
whatever moves the vehicle (a sea, a force) shows as the response.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import Context, DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from tow_drake._validation import require_positive, require_vector
from tow_drake.control.autopilot import AutopilotGains, PdAutopilot
from tow_drake.control.trim import ControllerTrim
from tow_drake.vehicles import MarineVehicle, StraightRunTrim, trim_straight_run

__all__ = ["AutopilotStraightRun", "add_autopilot_straight_run"]


@dataclass(frozen=True)
class AutopilotStraightRun:
    """The systems :func:`add_autopilot_straight_run` added, and the trim they start from.

    Attributes
    ----------
    vehicle : MarineVehicle
    autopilot : PdAutopilot
    trim : StraightRunTrim
        The vehicle's straight-run trim at the run's speed, depth and tow force.
    """

    vehicle: MarineVehicle
    autopilot: PdAutopilot
    trim: StraightRunTrim

    @property
    def surge(self) -> float:
        """The trimmed body surge u = U cos(theta_trim) the autopilot holds (m/s)."""
        return float(self.trim.nu[0])

    def set_initial_state(self, root_context: Context) -> None:
        """Put the vehicle at its trim and preload the autopilot's integrators with it."""
        trim = self.trim
        vehicle_context = self.vehicle.GetMyMutableContextFromRoot(root_context)
        self.vehicle.set_state(vehicle_context, trim.eta, trim.nu, trim.command)
        self.autopilot.set_trim(
            self.autopilot.GetMyMutableContextFromRoot(root_context),
            ControllerTrim(
                pitch=trim.pitch,
                fin=trim.stern_plane,
                surge=self.surge,
                thrust=trim.thrust,
                speed_command=self.surge,
            ),
        )


def add_autopilot_straight_run(
    builder: DiagramBuilder,
    vehicle: MarineVehicle,
    speed: float,
    depth: float,
    *,
    gains: AutopilotGains | None = None,
    tow_force=None,
) -> AutopilotStraightRun:
    """Add ``vehicle``'s autopilot holding a straight run heading north to ``builder``.

    Parameters
    ----------
    builder : DiagramBuilder
        Holds ``vehicle`` already (its ``wave_wrench`` input, if any, is left to the
        caller).
    vehicle : MarineVehicle
        The vehicle; it needs a propeller (the autopilot holds its speed).
    speed : float
        Speed over ground (m/s), in (0, inf).
    depth : float
        Depth of the body origin (m), in (0, inf).
    gains : AutopilotGains, optional
        The autopilot's gains (default: the thesis gains by the vehicle's propeller).
    tow_force : array_like, shape (3,), optional
        Constant force at the tow point, world NED (N), connected to the vehicle's
        ``tow_force`` input and included in the trim. Default none (the input is left
        unconnected: zero).

    Returns
    -------
    AutopilotStraightRun
        The vehicle, the autopilot and the trim; call its ``set_initial_state`` on the
        built Diagram's context.
    """
    speed = require_positive("speed", speed, "m/s")
    depth = require_positive("depth", depth, "m")
    force = None if tow_force is None else require_vector("tow_force", tow_force, 3, "N")
    trim = trim_straight_run(
        MarineVehicle(vehicle.params, vehicle.water), speed, depth, tow_force=force
    )
    autopilot = builder.AddNamedSystem(
        f"{vehicle.get_name()}_autopilot", PdAutopilot.for_vehicle(vehicle, gains)
    )
    run = AutopilotStraightRun(vehicle, autopilot, trim)
    reference = builder.AddNamedSystem(
        f"{vehicle.get_name()}_reference", ConstantVectorSource(np.array([depth, 0.0, run.surge]))
    )
    builder.Connect(vehicle.GetOutputPort("state"), autopilot.GetInputPort("vehicle_state"))
    builder.Connect(reference.get_output_port(), autopilot.GetInputPort("reference"))
    builder.Connect(
        autopilot.GetOutputPort("actuator_command"), vehicle.GetInputPort("actuator_command")
    )
    if force is not None:
        pull = builder.AddNamedSystem(
            f"{vehicle.get_name()}_tow_force", ConstantVectorSource(force)
        )
        builder.Connect(pull.get_output_port(), vehicle.GetInputPort("tow_force"))
    return run

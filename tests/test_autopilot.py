"""PD autopilot: closed-loop depth, heading and speed reach their commands."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, FirstOrderTaylorApproximation

from tow_drake import AutopilotGains, MarineVehicle, PdAutopilot, VehicleParams


def _closed_loop(reference, duration):
    builder = DiagramBuilder()
    vehicle = builder.AddSystem(MarineVehicle(VehicleParams.towing_vehicle()))
    pilot = builder.AddSystem(PdAutopilot.for_vehicle(vehicle))
    source = builder.AddSystem(ConstantVectorSource(np.asarray(reference, dtype=float)))
    builder.Connect(vehicle.GetOutputPort("state"), pilot.GetInputPort("vehicle_state"))
    builder.Connect(source.get_output_port(), pilot.GetInputPort("reference"))
    builder.Connect(
        pilot.GetOutputPort("actuator_command"), vehicle.GetInputPort("actuator_command")
    )
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    vehicle.set_state(
        vehicle.GetMyMutableContextFromRoot(context), [0, 0, 3, 0, 0, 0], [1.5, 0, 0, 0, 0, 0]
    )
    simulator.AdvanceTo(duration)
    return diagram, vehicle, context


def test_depth_heading_and_speed_commands_are_reached():
    _, vehicle, context = _closed_loop([8.0, 0.5, 2.0], 200.0)
    x = vehicle.GetOutputPort("state").Eval(vehicle.GetMyContextFromRoot(context))
    assert x[2] == pytest.approx(8.0, abs=0.02)  # the depth integral removes the offset
    assert x[5] == pytest.approx(0.5, abs=1e-3)
    assert x[6] == pytest.approx(2.0 * np.cos(x[4]), abs=5e-3)
    assert np.max(np.abs(x[9:12])) < 1e-3  # at rest in rotation


def test_closed_loop_is_stable_by_linearisation():
    # the settled run is an equilibrium of all but the north position (moving), so
    # Drake's FirstOrderTaylorApproximation (AutoDiff through the whole Diagram) gives A;
    # the heading loop removes the open-loop sway-yaw divergence
    diagram, _, context = _closed_loop([8.0, 0.0, 2.0], 200.0)
    linear = FirstOrderTaylorApproximation(diagram, context)
    eigenvalues = np.linalg.eigvals(linear.A())
    stable = eigenvalues[np.abs(eigenvalues) > 1e-8]
    assert np.all(stable.real < 0), stable[stable.real >= 0]
    # x and y are integrators of the motion; everything else decays
    assert np.sum(np.abs(eigenvalues) <= 1e-8) == 2


def test_bad_gains():
    with pytest.raises(ValueError, match=r"AutopilotGains.depth must be in \[0, inf\)"):
        AutopilotGains(depth=-1.0)
    with pytest.raises(ValueError, match=r"max_pitch_command must be in \[0.0, 1.2\] rad"):
        AutopilotGains(max_pitch_command=2.0)

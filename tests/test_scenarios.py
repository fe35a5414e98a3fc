"""The scenario schema: schedules, YAML round trips, bad keys and values, and the parts
a scenario chooses by name (prescribed track, clump weight, line type, controllers)."""

import math

import numpy as np
import pytest
from pydrake.common.yaml import yaml_dump_typed

from tow_drake import CableParams, WaterParams
from tow_drake.cable.steady_tow import solve_steady_tow
from tow_drake.control import PdAutopilot
from tow_drake.params import LineType, TowedBodyParams
from tow_drake.scenarios import (
    CONTROLLERS,
    Scenario,
    Schedule,
    build_tow_system,
    register_controller,
    simulate,
    solve_statics,
)
from tow_drake.scenarios.controllers import build_controller
from tow_drake.vehicles import MarineVehicle


def test_schedule_values_linear_and_step():
    ramp = Schedule(times=[10.0, 20.0], values=[0.0, 1.0])
    assert ramp.value(0.0) == 0.0 and ramp.value(15.0) == 0.5 and ramp.value(30.0) == 1.0
    step = Schedule(times=[0.0, 10.0], values=[2.0, 5.0], interpolation="step")
    assert step.value(9.999) == 2.0 and step.value(10.0) == 5.0
    times, values = step.points(30.0)
    # a step becomes a 1 ms ramp so that the command stays continuous
    assert np.interp(10.0, times, values) == pytest.approx(2.0)
    assert np.interp(10.001, times, values) == pytest.approx(5.0)
    assert times[-1] == 30.0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"times": [0.0, 1.0], "values": [1.0]}, "same length"),
        ({"times": [0.0, 0.0], "values": [1.0, 2.0]}, "strictly increasing"),
        ({"times": [0.0, math.nan], "values": [1.0, 2.0]}, "finite"),
        ({"times": [0.0], "values": [1.0], "interpolation": "cubic"}, "interpolation"),
    ],
    ids=["lengths", "not-increasing", "nan", "interpolation"],
)
def test_bad_schedules_raise(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Schedule(**kwargs)


def test_yaml_round_trip_of_a_scenario_with_every_choice(tmp_path):
    scenario = Scenario(
        duration=30.0,
        heading=Schedule(times=[0.0, 5.0, 15.0], values=[0.0, 0.0, -0.5]),
        speed=Schedule(times=[0.0, 10.0], values=[1.5, 2.5], interpolation="step"),
        towing_end="track",
        towed_body="clump_weight",
        clump_weight=TowedBodyParams(mass=800.0),
        line_type=LineType(length=300.0, mass_per_length=2.0, wet_weight_per_length=5.0),
        integrator="runge_kutta3",
        water=WaterParams(current=[0.2, -0.1, 0.0]),
    )
    path = tmp_path / "scenario.yaml"
    path.write_text(yaml_dump_typed(scenario))
    assert Scenario.from_yaml(path) == scenario


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("duraton: 5.0", "unknown to the schema"),
        ("towing_end: boat", r"Scenario.towing_end must be one of \('vehicle', 'track', 'ship'\)"),
        ("towed_body: kite", "Scenario.towed_body must be one of"),
        (
            "towing_controller: mpc",
            r"Scenario.towing_controller must be one of \['autopilot', 'lqr', 'nn', 'pd'",
        ),
        ("integrator: euler", "Scenario.integrator must be one of"),
        ("cable_time_step: 0.0", "runge_kutta2 steps at the cable's period"),
        ("tow_speed: -1.0", r"Scenario.tow_speed must be in \(0, inf\) m/s"),
        ("speed: {times: [0.0], values: [0.0]}", r"Scenario.speed values must be in \(0, inf\)"),
        ("heading: {times: [0.0, -1.0], values: [0.0, 1.0]}", "strictly increasing"),
        ("line_type: {axial_stiffness: -1.0}", r"LineType.axial_stiffness must be in \(0, inf\) N"),
        ("num_elements: 0", "Scenario.num_elements must be an integer"),
    ],
    ids=[
        "unknown-key",
        "towing-end",
        "towed-body",
        "controller",
        "integrator",
        "rk2-continuous",
        "speed",
        "speed-schedule",
        "heading-times",
        "line-type",
        "elements",
    ],
)
def test_bad_scenario_files_raise_naming_the_field(tmp_path, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text + "\n")
    with pytest.raises(ValueError, match=message):
        Scenario.from_yaml(path)


def test_line_type_of_the_thesis_cable_is_the_thesis_cable():
    """Data-sheet values (1.716 kg/m, 3.56 N/m wet, EA 9.24e6 N) give back Table 1."""
    water = WaterParams()
    cable = LineType().to_cable_params(water)
    thesis = CableParams()
    assert cable.diameter == pytest.approx(thesis.diameter, rel=2e-4)
    assert cable.density == pytest.approx(thesis.density, rel=5e-4)
    assert cable.axial_stiffness == pytest.approx(thesis.axial_stiffness, rel=1e-3)
    assert cable.wet_weight_per_length(water) == pytest.approx(3.56, rel=1e-12)
    with pytest.raises(ValueError, match="must displace water"):
        LineType(wet_weight_per_length=20.0).to_cable_params(water)


def test_registered_controller_is_built_by_name():
    def slow_pd(model, scenario, role):
        return PdAutopilot.for_vehicle(MarineVehicle(model, scenario.water), scenario.towfish_gains)

    register_controller("slow_pd", slow_pd)
    try:
        scenario = Scenario(towfish_controller="slow_pd")
        controller = build_controller("slow_pd", scenario.towfish, scenario, "towfish")
        assert controller.gains == scenario.towfish_gains
        with pytest.raises(ValueError, match="role must be one of"):
            build_controller("slow_pd", scenario.towfish, scenario, "crew")
    finally:
        del CONTROLLERS["slow_pd"]


def test_clump_weight_on_a_prescribed_track_holds_its_static_depth():
    """A 2894 N clump weight towed at 1 m/s from a track: statics, then 20 s of dynamics.

    The statics equal the cable's own steady towing in a 1 m/s current (case 5 seen from
    the tow point); the dynamics keep the body where the statics put it.
    """
    scenario = Scenario(
        duration=20.0,
        tow_speed=1.0,
        towing_depth=5.0,
        heading=Schedule.constant(0.0),
        towing_end="track",
        towed_body="clump_weight",
        clump_weight=TowedBodyParams.reference_end_body(),
        num_elements=10,
        cable_time_step=0.02,
        log_period=0.5,
    )
    statics = solve_statics(scenario)
    assert statics.towing_eta is None and statics.towfish_eta is None
    # the body hangs behind and below the tow point; the cable holds its wet weight
    offset = statics.towed_end - statics.tow_point
    assert offset[0] < -50.0 and offset[2] > 100.0
    assert -statics.towfish_force[2] == pytest.approx(2894.0, rel=1e-6)
    assert statics.towfish_force[0] == pytest.approx(0.5 * 1025.0 * 0.3 * 1.0**2, rel=1e-6)
    run = simulate(scenario, progress=False)
    body = run.logs["towed_body_position"].data()
    tow_point = run.logs["tow_point"].data()
    relative = body[:, -1] - tow_point[:3, -1]
    assert np.linalg.norm(relative - offset) < 0.5
    assert tow_point[0, -1] == pytest.approx(20.0, rel=1e-3)  # 1 m/s for 20 s
    assert run.summary["towed_body"] == "clump_weight"


def test_hydrodynamic_mismatch_changes_the_plant_not_the_controllers_model():
    scenario = Scenario(hydrodynamic_mismatch=0.25, num_elements=4)
    model, plant = scenario.towfish, scenario.plant("towfish")
    assert plant.hull.Z_wdot == pytest.approx(1.25 * model.hull.Z_wdot)
    assert plant.hull.crossflow_drag_coefficient == pytest.approx(
        1.25 * model.hull.crossflow_drag_coefficient
    )
    assert plant.hull.diameter == model.hull.diameter and plant.mass == model.mass
    system = build_tow_system(scenario)
    assert system.towfish.params == plant
    # the towing vehicle's autopilot takes its thrust feedforward from the model's drag
    nominal_drag = MarineVehicle(scenario.towing_vehicle, scenario.water).hull.surge_drag
    assert system.towing_controller.hull_drag == pytest.approx(nominal_drag)
    assert system.towing_vehicle.hull.surge_drag == pytest.approx(1.25 * nominal_drag)


def test_depressor_steady_depth_against_its_force_balance():
    """A depressor towed at 1 m/s from a track: its lift pulls it down to 161 m.

    The force the solved cable applies on it balances its wet weight, its wing's lift and
    the drag of its body and wing, all computed here from its parameters; its depth agrees
    with the independent steady towed-cable ODE started from that load.
    """
    scenario = Scenario(
        tow_speed=1.0,
        towing_end="track",
        towed_body="depressor",
        heading=Schedule.constant(0.0),
        num_elements=20,
    )
    body, water = scenario.depressor, scenario.water
    statics = solve_statics(scenario)
    dynamic_pressure = 0.5 * water.density * 1.0**2  # (Pa) at 1 m/s
    lift = dynamic_pressure * body.lift_coefficient * body.wing_area
    drag = dynamic_pressure * (
        body.drag_coefficient * body.drag_area + body.wing_drag_coefficient * body.wing_area
    )
    assert statics.towfish_force == pytest.approx([drag, 0.0, -(body.wet_weight(water) + lift)])
    ode = solve_steady_tow(scenario.cable_params, water, [-1.0, 0.0, 0.0], -statics.towfish_force)
    depth = statics.towed_end[2] - statics.tow_point[2]
    assert depth == pytest.approx(ode.towed_depth, rel=5e-3)
    assert depth > 120.0  # a deep tow on 200 m of cable

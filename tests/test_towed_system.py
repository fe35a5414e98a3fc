"""The towed system Diagram: statics against force balance, steady towing held dynamically."""

import numpy as np
import pytest
from conftest import assert_result_folder, straight_tow_scenario
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator

from tow_drake import MarineVehicle
from tow_drake.scenarios import (
    Scenario,
    build_tow_system,
    simulate,
    solve_statics,
    steady_tow_system,
)


@pytest.fixture(scope="module")
def straight_tow():
    scenario = straight_tow_scenario(duration=20.0, log_period=0.5)
    return scenario, solve_statics(scenario)


def test_statics_balance_the_towfish_and_hang_it_behind_and_below(straight_tow):
    scenario, statics = straight_tow
    fish = statics.towfish_eta
    # behind and below the towing vehicle, within the cable's reach
    assert fish[0] < -150.0 and 20.0 < fish[2] < 150.0
    tow_point = statics.cable_q[:3]
    end_b = statics.cable_q[6 * scenario.num_elements : 6 * scenario.num_elements + 3]
    assert np.linalg.norm(end_b - tow_point) < scenario.cable.length * 1.001
    # The force read from the solved cable (its reaction at the towfish's tow point)
    # holds the towfish in its trim: with it, the towfish's own derivative has no
    # acceleration (u', w', q'); the cable pulls it forward against its drag and holds up
    # what its hull's lift does not carry of its wet weight (m - rho V) g.
    fish_model = MarineVehicle(scenario.towfish, scenario.water)
    context = fish_model.CreateDefaultContext()
    fish_model.set_state(context, fish, statics.towfish_nu, statics.towfish_command)
    fish_model.GetInputPort("actuator_command").FixValue(context, statics.towfish_command)
    fish_model.GetInputPort("tow_force").FixValue(context, statics.towfish_force)
    nu_dot = fish_model.EvalTimeDerivatives(context).CopyToVector()[6:12]
    assert np.max(np.abs(nu_dot)) < 1e-6
    hull = fish_model.hull
    drag = -hull.surge_drag * scenario.tow_speed**2
    assert statics.towfish_force[0] > 0.9 * drag
    assert statics.towfish_force[2] < 0.0
    assert abs(statics.towfish_force[1]) < 1e-6
    # the towing vehicle is pulled aft by the cable's and towfish's drag
    assert statics.towing_force[0] < -statics.towfish_force[0]


def test_steady_tow_is_held_by_the_dynamics(straight_tow):
    scenario, statics = straight_tow
    _, system, context = steady_tow_system(scenario, statics)
    simulator = Simulator(system.diagram, context)
    ResetIntegratorFromFlags(simulator, "runge_kutta2", scenario.cable_time_step)
    simulator.AdvanceTo(scenario.duration)
    t = system.loggers["towfish_state"].FindLog(context).sample_times()
    fish = system.loggers["towfish_state"].FindLog(context).data()
    towing = system.loggers["towing_state"].FindLog(context).data()
    force = system.loggers["towing_force"].FindLog(context).data()
    # the towing vehicle holds its speed and depth (the statics trim it with the cable's
    # pull and preload its autopilot's integrals); the towfish stays where the statics
    # put it (relative to the towing vehicle) to within 2 cm; the pull within 1 %
    # (tests/test_tow_statics.py measures the slow drift of the speed loop)
    assert np.hypot(towing[6, -1], towing[8, -1]) == pytest.approx(scenario.tow_speed, abs=0.01)
    assert towing[2, -1] == pytest.approx(scenario.towing_depth, abs=0.01)
    relative = fish[:3, -1] - towing[:3, -1]
    assert np.linalg.norm(relative - (statics.towfish_eta[:3] - statics.towing_eta[:3])) < 0.02
    assert np.linalg.norm(force[:, -1]) == pytest.approx(
        np.linalg.norm(statics.towing_force), rel=0.01
    )
    assert t[-1] == pytest.approx(scenario.duration)
    # the straight tow stays in the vertical plane
    assert np.max(np.abs(fish[1])) < 1e-6 and np.max(np.abs(towing[1])) < 1e-6


def test_no_algebraic_loop_and_no_cable_feedthrough(straight_tow):
    scenario, _ = straight_tow
    system = build_tow_system(scenario)
    cable = system.cable
    for end in ("end_a_force", "end_b_force"):
        for kinematics in ("end_a_kinematics", "end_b_kinematics"):
            assert not cable.HasDirectFeedthrough(
                cable.GetInputPort(kinematics).get_index(), cable.GetOutputPort(end).get_index()
            )


def test_scenario_yaml_and_validation(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("duration: 5.0\nnum_elements: 10\ntowfish: {mass: 400.0}\n")
    scenario = Scenario.from_yaml(path)
    assert scenario.duration == 5.0 and scenario.num_elements == 10
    assert scenario.towfish.mass == 400.0
    with pytest.raises(ValueError, match=r"Scenario.tow_speed must be in \(0, inf\) m/s"):
        Scenario(tow_speed=-1.0)
    with pytest.raises(ValueError, match=r"Scenario.num_elements must be an integer"):
        Scenario(num_elements=0)
    path.write_text("duraton: 5.0\n")
    with pytest.raises(ValueError, match=r"unknown to the schema"):
        Scenario.from_yaml(path)


@pytest.fixture(scope="module")
def turn_run():
    """The README's headline scenario through its depth step (10 s) and its turn (30-60 s).

    At 10 elements instead of 20 (the turn is the same; the test takes a third of the time).
    """
    return simulate(Scenario(num_elements=10, log_period=0.5), progress=False)


def test_headline_turn_towfish_cuts_inside_and_dives_toward_its_command(turn_run):
    run = turn_run
    t = run.logs["towing_state"].sample_times()
    towing = run.logs["towing_state"].data()
    fish = run.logs["towfish_state"].data()
    command = run.logs["towfish_reference"].data()[0]
    assert t[-1] == pytest.approx(run.scenario.duration)
    # the towing vehicle makes its 90 degree starboard turn and runs east after it
    assert np.degrees(towing[5, -1]) == pytest.approx(90.0, abs=3.0)
    assert towing[1, -1] > 60.0
    # The towfish follows inside the towing vehicle's path: it never strays to port of
    # the first leg (y >= 0) nor beyond the second (x <= the towing vehicle's largest
    # north), and it turns to starboard itself, by less than the towing vehicle.
    after_turn = t >= run.scenario.heading.times[1]
    assert np.min(fish[1, after_turn]) > -0.5
    assert np.max(fish[0]) < np.max(towing[0])
    assert 10.0 < np.degrees(fish[5, -1]) < 90.0
    # the depth step (10 m at 10 s): the towfish moves toward the new command
    step = np.searchsorted(t, run.scenario.towfish_depth_change.times[1] + 1.0)
    error_after_step = command[step] - fish[2, step]
    assert error_after_step > 9.0
    assert np.all(np.diff(fish[2, step:]) > -0.05)  # it does not climb away from it
    assert command[-1] - fish[2, -1] < 0.6 * error_after_step
    # interaction forces finite and bounded: within twice the steady pull on the towing
    # vehicle (the towfish, dragged across the turn, pulls up to 3.5 times its own), and
    # the cable stays taut (at least half the steady force at each end)
    bound = 2.0 * np.linalg.norm(run.statics.towing_force)
    for name, steady in (
        ("towing_force", run.statics.towing_force),
        ("towfish_force", run.statics.towfish_force),
    ):
        magnitude = np.linalg.norm(run.logs[name].data(), axis=0)
        assert np.all(np.isfinite(magnitude))
        assert np.max(magnitude) < bound
        assert np.min(magnitude) > 0.5 * np.linalg.norm(steady)


def test_script_short_run(tmp_path, script):
    out = tmp_path / "run"
    assert (
        script("diagrams/towed_system.py").main(["--duration", "1.0", "--output-dir", str(out)])
        == 0
    )
    figures = {"trajectories.png", "interaction_forces.png", "states.png", "tension.png"}
    summary = assert_result_folder(out, figures | {"animation.html", "summary.json"})
    assert summary["end_of_run"]["time_s"] == pytest.approx(1.0)
    assert summary["steady_tow"]["towed_body_depth_m"] > 20.0

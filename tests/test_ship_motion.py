"""The towing ship in a seaway: its tow point, its identified wave response, its Diagram.

- ShipTowPoint against finite differences of its own position along a smooth trajectory
  and against hand-worked cases (pure heave; pure roll of a point below the centre of
  gravity; the ship heading east and turning);
- the continuous equivalent of a discrete model (``StateSpaceModel.to_continuous``)
  against the continuous model the discretisation started from;
- the identified LNG-carrier model (never shown the generating coefficients) against the
  true one: its natural periods, and the tow point's vertical motion in a run on waves of
  another seed;
- the built ship Diagram: its parts, a calm sea reproducing still water bit for bit, and
  a short run in a moderate sea.
"""

import dataclasses
import math

import numpy as np
import pytest
from conftest import central_difference, straight_tow_scenario
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.primitives import LinearSystem

from tow_drake import sysid
from tow_drake.cable import AncfCable
from tow_drake.control import PdController
from tow_drake.guidance import LosGuidance, LosParams
from tow_drake.scenarios import Scenario, Schedule, build_tow_system, simulate, steady_tow_system
from tow_drake.sea.ship_motion import (
    ShipTowPoint,
    ShipTowPoint_,
    identify_ship_motion,
    wave_motion_system,
)
from tow_drake.sea.ship_roll import (
    ShipHeaveRollPitch,
    heave_roll_pitch_coefficients,
    heave_roll_pitch_state_space,
)
from tow_drake.sea.ship_wave_loads import WaveLoadSource
from tow_drake.sea.waves import IrregularSeaParams, JonswapParams
from tow_drake.vehicles import MarineVehicle
from tow_drake.vehicles.prescribed_track import PrescribedTrack, TrackParams

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")

LEVER_ARM = np.array([-138.0, 0.0, 6.0])  # m, body axes: the stern, 6 m below the CG
# a moderate bow-quartering sea (waves travelling 135 deg from the bow toward starboard)
SEA = IrregularSeaParams(
    spectrum=JonswapParams(significant_height=2.5, peak_period=10.0),
    direction=3.0 * math.pi / 4.0,
    seed=0,
)


def ship_tow(**fields) -> Scenario:
    """The LNG carrier towing the towfish (PD) on 10 elements, straight and level.

    ``fields`` set any field of the Scenario.
    """
    settings = {"towing_end": "ship", "num_elements": 10, "towfish_controller": "pd"}
    return straight_tow_scenario(**{**settings, **fields})


def tow_point_kinematics(ship_state, wave_motion, lever_arm=LEVER_ARM, system=None):
    system = ShipTowPoint(lever_arm) if system is None else system
    context = system.CreateDefaultContext()
    system.GetInputPort("ship_state").FixValue(context, np.asarray(ship_state))
    system.GetInputPort("wave_motion").FixValue(context, np.asarray(wave_motion))
    return np.array(system.GetOutputPort("kinematics").Eval(context))


def ship_state(x=0.0, y=0.0, z=-3.0, psi=0.0, u=0.0, v=0.0, w=0.0, r=0.0):
    return np.array([x, y, z, 0.0, 0.0, psi, u, v, w, 0.0, 0.0, r])


# --- ShipTowPoint: hand cases --------------------------------------------------------


def test_pure_heave_moves_the_tow_point_straight_down():
    state = ship_state(x=10.0, y=20.0, z=-3.0, u=2.0)
    kinematics = tow_point_kinematics(state, [1.5, 0.0, 0.0, 0.4, 0.0, 0.0])
    np.testing.assert_allclose(kinematics[:3], [10.0 - 138.0, 20.0, -3.0 + 1.5 + 6.0], atol=1e-12)
    np.testing.assert_allclose(kinematics[3:], [2.0, 0.0, 0.4], atol=1e-12)


@pytest.mark.parametrize("roll", [0.2, -0.35])
def test_pure_roll_swings_a_point_below_the_centre_of_gravity_to_the_other_side(roll):
    """Starboard down (phi > 0) swings a point h below the axis to port: R_x(phi) [0, 0, h]
    = [0, -h sin(phi), h cos(phi)], and its velocity phi' e_x x that."""
    depth_below, roll_rate = 6.0, 0.05
    kinematics = tow_point_kinematics(
        ship_state(), [0.0, roll, 0.0, 0.0, roll_rate, 0.0], lever_arm=[0.0, 0.0, depth_below]
    )
    np.testing.assert_allclose(
        kinematics[:3],
        [0.0, -depth_below * math.sin(roll), -3.0 + depth_below * math.cos(roll)],
        atol=1e-12,
    )
    np.testing.assert_allclose(
        kinematics[3:],
        roll_rate * depth_below * np.array([0.0, -math.cos(roll), -math.sin(roll)]),
        atol=1e-12,
    )


def test_heading_east_and_turning_the_stern_is_west_and_swings_north():
    """psi = 90 deg: body x is east, the stern 138 m west; yaw rate r moves it at r 138 m/s
    north (e_z x (-138 e_east) = +138 r e_north), on top of the ship's 2 m/s east."""
    yaw_rate = 0.01
    state = ship_state(psi=math.pi / 2, u=2.0, r=yaw_rate)
    kinematics = tow_point_kinematics(state, np.zeros(6))
    np.testing.assert_allclose(kinematics[:3], [0.0, -138.0, -3.0 + 6.0], atol=1e-12)
    np.testing.assert_allclose(kinematics[3:], [138.0 * yaw_rate, 2.0, 0.0], atol=1e-12)


# --- ShipTowPoint: its velocity is the derivative of its position ---------------------


def reference_path(t):
    """A smooth calm-water reference: position, heading and their rates at time t (s)."""
    position = np.array([2.0 * t + 3.0 * math.sin(0.1 * t), 5.0 * math.cos(0.07 * t), -3.0])
    position[2] += 0.2 * math.sin(0.3 * t)
    velocity = np.array(
        [2.0 + 0.3 * math.cos(0.1 * t), -0.35 * math.sin(0.07 * t), 0.06 * math.cos(0.3 * t)]
    )
    heading = 0.3 + 0.02 * t + 0.1 * math.sin(0.2 * t)
    heading_rate = 0.02 + 0.02 * math.cos(0.2 * t)
    return position, velocity, heading, heading_rate


def wave_motion(t):
    """Heave (m), roll, pitch (rad) and their rates at time t (s)."""
    return np.array(
        [
            1.2 * math.sin(0.6 * t + 0.3),
            0.15 * math.sin(0.55 * t),
            0.05 * math.cos(0.65 * t),
            0.72 * math.cos(0.6 * t + 0.3),
            0.0825 * math.cos(0.55 * t),
            -0.0325 * math.sin(0.65 * t),
        ]
    )


def ship_state_at(t):
    position, velocity, heading, heading_rate = reference_path(t)
    c, s = math.cos(heading), math.sin(heading)
    body_velocity = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]) @ velocity
    return ship_state(*position, heading, *body_velocity, heading_rate)


@pytest.mark.parametrize("time", [0.0, 7.3, 21.0, 55.5])
def test_tow_point_velocity_is_the_derivative_of_its_position(time):
    system = ShipTowPoint(LEVER_ARM)

    def position(t):
        return tow_point_kinematics(ship_state_at(t[0]), wave_motion(t[0]), system=system)[:3]

    derivative = central_difference(position, np.array([time]), 1e-4)[:, 0]
    velocity = tow_point_kinematics(ship_state_at(time), wave_motion(time), system=system)[3:]
    # central-difference truncation: h^2 / 6 |p'''| ~ 1e-9 * 138 m * 0.6^3 rad^3/s^3
    np.testing.assert_allclose(velocity, derivative, atol=1e-7)
    assert np.linalg.norm(velocity) > 1.0  # the case is not trivially still


def test_autodiff_instantiation_gives_the_float_values():
    inputs = ship_state_at(7.3), wave_motion(7.3)
    expected = tow_point_kinematics(*inputs)
    system = ShipTowPoint_[AutoDiffXd](LEVER_ARM)
    context = system.CreateDefaultContext()
    for name, value in zip(("ship_state", "wave_motion"), inputs, strict=True):
        system.GetInputPort(name).FixValue(context, [AutoDiffXd(v) for v in value])
    values = [v.value() for v in system.GetOutputPort("kinematics").Eval(context)]
    np.testing.assert_allclose(values, expected, rtol=1e-14, atol=1e-12)


def test_bad_inputs_raise_clear_errors():
    with pytest.raises(ValueError, match="lever_arm must be a 3-vector"):
        ShipTowPoint([1.0, 2.0])
    with pytest.raises(ValueError, match="wave_motion must be finite"):
        tow_point_kinematics(ship_state(), [np.nan, 0.0, 0.0, 0.0, 0.0, 0.0])


# --- the prescribed track as a vehicle --------------------------------------------------


def test_track_reports_its_state_as_a_level_vehicle_and_its_pose_without_feedthrough():
    track = PrescribedTrack(TrackParams(heading_time_constant=5.0, max_turn_rate=0.05))
    context = track.CreateDefaultContext()
    track.set_state(context, 12.0, -4.0, 0.3)
    track.GetInputPort("reference").FixValue(context, [7.0, 0.45, 2.5])  # depth, heading, speed
    state = track.GetOutputPort("vehicle_state").Eval(context)
    turn_rate = (0.45 - 0.3) / 5.0  # 0.03 rad/s, inside the 0.05 limit
    np.testing.assert_allclose(state, [12, -4, 7, 0, 0, 0.3, 2.5, 0, 0, 0, 0, turn_rate])
    np.testing.assert_allclose(track.EvalTimeDerivatives(context).CopyToVector()[2], turn_rate)
    pose = track.GetOutputPort("pose_state").Eval(context)
    np.testing.assert_allclose(pose, [12, -4, 0, 0, 0, 0.3, 0, 0, 0, 0, 0, 0])
    reference = track.GetInputPort("reference").get_index()
    assert not track.HasDirectFeedthrough(reference, track.GetOutputPort("pose_state").get_index())
    assert track.HasDirectFeedthrough(reference, track.GetOutputPort("vehicle_state").get_index())


def test_los_steers_a_prescribed_track_onto_its_second_leg():
    scenario = straight_tow_scenario(
        towing_end="track",
        duration=120.0,
        num_elements=6,
        towfish_controller="pd",
        guidance=LosParams(waypoints=[[0.0, 0.0], [50.0, 0.0], [150.0, 100.0]], lookahead=40.0),
        log_period=0.5,
    )
    run = simulate(scenario, progress=False)
    tow_point = run.logs["tow_point"].data()
    heading = math.atan2(tow_point[4, -1], tow_point[3, -1])
    assert run.logs["towing_guidance_active_segment"].data()[0, -1] == 1
    assert heading == pytest.approx(math.pi / 4, abs=math.radians(1.0))
    assert abs(run.logs["towing_guidance_cross_track_error"].data()[0, -1]) < 1.0  # m


# --- continuous equivalent of a discrete model ---------------------------------------


@pytest.mark.parametrize("hold", ["zoh", "foh"])
def test_to_continuous_inverts_discretize(hold):
    """The carrier's continuous heave-roll-pitch model (with a feedthrough added, for the
    foh's D) sampled at 0.5 s and brought back."""
    A, B, C, _ = heave_roll_pitch_state_space()
    D = np.diag([1e-9, 2e-11, 3e-13])
    model = sysid.discretize((A, B, C, D), 0.5, hold)
    for recovered, original in zip(model.to_continuous(hold), (A, B, C, D), strict=True):
        np.testing.assert_allclose(
            recovered, original, rtol=1e-9, atol=1e-12 * np.abs(original).max()
        )
    again = sysid.discretize(model.to_continuous(hold), 0.5, hold)
    for name in "ABCD":
        original = getattr(model, name)
        np.testing.assert_allclose(
            getattr(again, name), original, rtol=1e-9, atol=1e-12 * np.abs(original).max()
        )


def test_wave_motion_system_outputs_the_motions_and_their_rates():
    A, B, C, D = heave_roll_pitch_state_space()
    system = wave_motion_system(sysid.discretize((A, B, C, D), 0.5, "foh"))
    assert system.time_period() == 0.0  # continuous: no held steps
    np.testing.assert_allclose(system.A(), A, rtol=1e-9, atol=1e-14)
    scale = np.abs(C @ A).max()
    np.testing.assert_allclose(system.C(), np.vstack([C, C @ A]), atol=1e-9 * scale)
    np.testing.assert_allclose(system.D(), np.vstack([D, C @ B]), atol=1e-18)


def test_to_continuous_refuses_a_pole_on_the_negative_real_axis():
    model = sysid.StateSpaceModel(A=[[-0.5]], B=[[1.0]], C=[[1.0]], D=[[0.0]], dt=0.5)
    with pytest.raises(ValueError, match="negative real axis or at zero"):
        model.to_continuous()
    with pytest.raises(ValueError, match="hold must be one of"):
        dataclasses.replace(model, A=[[0.5]]).to_continuous("tustin")


# --- the identified ship model against the true one -----------------------------------


@pytest.fixture(scope="module")
def identified():
    """The carrier identified on waves of seed 1 (the run below uses seed 0)."""
    return identify_ship_motion(SEA, seed=1)


def test_identified_model_finds_the_three_natural_periods(identified):
    truth = np.sort(heave_roll_pitch_coefficients().natural_periods)  # 9.42, 10.15, 10.42 s
    frequency, _, _ = identified.damping()
    periods = np.unique(np.round(2.0 * math.pi / frequency, 9))
    assert identified.order == 6 and identified.is_stable()
    np.testing.assert_allclose(periods, truth, rtol=0.01)
    # on the half of its record it was not fitted to, against the noisy (2 %) motion
    assert min(identified.info["validation_fit_percent"]) >= 95.0
    assert min(identified.info["validation_fit_clean_percent"]) >= 99.0  # without the noise
    assert identify_ship_motion(SEA, seed=1) is identified  # kept, not identified again
    assert not identified.A.flags.writeable


@pytest.fixture(scope="module")
def ship_runs():
    """The ship towing the towfish in SEA for 120 s, true and identified wave response."""
    base = ship_tow(duration=120.0, sea=SEA, log_period=0.1)
    return {
        response: simulate(dataclasses.replace(base, wave_response=response), progress=False)
        for response in ("true", "identified")
    }


def test_identified_model_moves_the_tow_point_as_the_true_one(ship_runs):
    """Tow point depth and vertical velocity over the run: the identified model (seed 1 =
    sea.seed + 1) against the true model, both driven by the run's waves (seed 0).
    Measured fits 99.2 % and 99.0 % (99.3 % and 98.0-99.2 % with the run on seeds 3, 5
    and 8): the bars leave a point below the lowest."""
    true = ship_runs["true"].logs["tow_point"].data()
    model = ship_runs["identified"].logs["tow_point"].data()
    assert np.std(true[2]) > 0.3  # m: the sea moves the tow point
    assert sysid.fit_percent(true[2], model[2]) >= 98.0
    assert sysid.fit_percent(true[5], model[5]) >= 97.0


# --- the ship Diagram ----------------------------------------------------------------


def test_the_ship_diagram_holds_every_part():
    scenario = ship_tow(
        sea=SEA,
        wave_response="identified",
        guidance=LosParams(waypoints=[[0.0, 0.0], [500.0, 0.0], [1500.0, 400.0]]),
    )
    system = build_tow_system(scenario)
    systems = system.diagram.GetSystems()

    def count(kind):
        return sum(isinstance(part, kind) for part in systems)

    assert count(MarineVehicle) == 1  # the towfish; the towing end is the ship
    assert count(AncfCable) == 1
    assert count(PdController) == 1
    assert count(LosGuidance) == 1
    assert count(PrescribedTrack) == 1
    assert count(WaveLoadSource) == 1
    assert count(ShipTowPoint) == 1
    assert count(ShipHeaveRollPitch) == 0
    # MatrixGain (the pursuit's selector) is a LinearSystem too: the exact type here
    linear = [part for part in systems if type(part) is LinearSystem]
    assert len(linear) == 1 and linear[0] is system.ship.motion
    np.testing.assert_allclose(linear[0].A(), system.ship.motion_model.to_continuous("foh")[0])
    assert {"ship_motion", "wave_elevation", "tow_point", "ship_state"} <= set(system.loggers)


def test_a_calm_sea_reproduces_still_water_bit_for_bit():
    still = ship_tow(
        duration=20.0,
        num_elements=8,
        heading=Schedule(times=[0.0, 5.0, 15.0], values=[0.0, 0.0, 0.3]),
        towfish_depth_change=Schedule(times=[0.0, 10.0], values=[0.0, 10.0], interpolation="step"),
    )
    calm_sea = IrregularSeaParams(spectrum=JonswapParams(significant_height=0.0))
    calm = dataclasses.replace(still, sea=calm_sea)
    runs = [simulate(scenario, progress=False) for scenario in (still, calm)]
    assert not np.any(runs[1].logs["wave_elevation"].data())
    common = set(runs[0].logs) & set(runs[1].logs)
    assert {"tow_point", "towfish_state", "tension", "cable_nodes", "ship_motion"} <= common
    for name in sorted(common):
        np.testing.assert_array_equal(runs[1].logs[name].data(), runs[0].logs[name].data(), name)
    with pytest.raises(ValueError, match="needs waves to identify from"):
        build_tow_system(dataclasses.replace(calm, wave_response="identified"))


def test_a_short_run_in_a_moderate_sea_holds_the_towfish_depth(ship_runs):
    """60 s on 10 elements would do; the 120 s run above serves. The tow point heaves
    metres at the wave periods (~10 s); the 200 m cable, towed at 2 m/s, passes little of
    that to the towfish, and its PD holds the rest: its depth strays by less than a tenth
    of the tow point's vertical range (measured 2.4 %: 0.10 m against 4.3 m)."""
    run = ship_runs["true"]
    for name, log in run.logs.items():
        assert np.all(np.isfinite(log.data())), name
    tow_point_range = np.ptp(run.logs["tow_point"].data()[2])
    depth = run.logs["towfish_state"].data()[2]
    assert tow_point_range > 2.0  # m
    assert np.max(np.abs(depth - run.statics.towed_depth)) < 0.1 * tow_point_range
    # the ship rolls and pitches in this sea, and heaves; the still-water pose is its mean
    motion = run.logs["ship_motion"].data()
    assert np.all(np.std(motion[:3], axis=1) > [0.05, 0.002, 0.002])


def test_statics_put_the_ship_tow_point_on_its_lever_arm():
    scenario = Scenario(towing_end="ship", heading=Schedule.constant(math.pi / 2), num_elements=8)
    statics, system, context = steady_tow_system(scenario)
    # heading east, the lever arm (-138, 0, 6) m about the centre of gravity, which lies
    # KG - d = 12.329 - 9.321 m above the waterline (thesis Table 4): 2.992 m deep
    expected = np.array([0.0, -138.0, 9.321 - 12.329 + 6.0])
    np.testing.assert_allclose(statics.tow_point, expected, atol=1e-12)
    kinematics = system.ship.tow_point.GetOutputPort("kinematics").Eval(
        system.ship.tow_point.GetMyContextFromRoot(context)
    )
    np.testing.assert_allclose(kinematics[:3], statics.tow_point, atol=1e-12)
    np.testing.assert_allclose(kinematics[3:], statics.velocity, atol=1e-12)


def test_a_towing_vehicle_in_a_sea_gets_its_hull_wave_loads():
    from tow_drake.sea.hull_wave_loads import HullWaveLoads

    system = build_tow_system(Scenario(num_elements=6, sea=SEA))
    loads = [part for part in system.diagram.GetSystems() if isinstance(part, HullWaveLoads)]
    assert len(loads) == 1 and loads[0] is system.towing_wave_loads
    assert system.towing_vehicle.HasInputPort("wave_wrench")
    assert not system.towfish.HasInputPort("wave_wrench")  # deep: no waves
    assert "wave_elevation" in system.loggers

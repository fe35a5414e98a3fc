"""Statics of the whole towed system against an independent steady towed-cable ODE.

The reference is :func:`tow_drake.cable.steady_tow.solve_steady_tow`: the tension-angle
ODE along the arc length (no bending, no finite elements), started at the towed end.

- The ODE itself against case 5's published numbers.
- A clump weight (the reference end body) at 1-4 m/s: the ANCF statics agree.
- The full scenario (towing vehicle and towfish trimmed) at 1-4 m/s: the towfish's depth
  and the tow-point tension agree with the ODE started from our force on the towfish,
  and the steady tow's momentum balances. With the default cable's bending stiffness
  (EI = 971 N m^2) the ANCF cable turns less sharply where it leaves the light towfish
  (tension ~300 N, normal drag ~120 N/m: a bend of a few metres' radius, against a
  bending length sqrt(EI / T) ~ 1.8 m), so there the two formulations differ by up to
  0.5 % in depth and 2.6 % in tension (level trim, 20 elements; 0.8 % and 2.5 % for the
  passive trim). The gap is the bending, not the discretisation: for the passive trim
  at 2 m/s the ANCF tension converges to 923.9 N (80 and 160 elements) against the
  ODE's 946.3 N, and with EI = 1 N m^2 to the ODE (946.2 N at 160 elements); with
  EI = 1 N m^2 and 40 elements the two agree to 0.14 % at 1-4 m/s. So the 0.5 % / 1 %
  bars are held with EI = 1 N m^2, and the
  default cable is held to its measured gap.
- The towfish's trim: its derivative with the cable's force is zero.
- Simulations started there stay there: exactly from a prescribed track, and within
  the towing vehicle's speed-loop drift behind the towing vehicle.
"""

import math

import numpy as np
import pytest
from conftest import straight_tow_scenario

from tow_drake.cable import cases
from tow_drake.cable.steady_tow import body_load, critical_angle, solve_steady_tow
from tow_drake.params import CableParams, TowedBodyParams, WaterParams
from tow_drake.scenarios import Scenario, simulate, solve_statics
from tow_drake.scenarios.statics import trim_towfish
from tow_drake.vehicles import MarineVehicle
from tow_drake.vehicles.kinematics import rotation_matrix

SPEEDS = (1.0, 2.0, 3.0, 4.0)  # (m/s)
NEARLY_LIMP = CableParams(bending_stiffness=1.0)  # the default cable with EI = 1 N m^2


def _towfish_scenario(speed: float, **fields) -> Scenario:
    # the towing vehicle has no level trim at 1 m/s and 3 m (its stern planes cannot
    # hold its reserve buoyancy down): tow from a prescribed track there
    return straight_tow_scenario(
        tow_speed=speed, towing_end="vehicle" if speed >= 1.25 else "track", **fields
    )


def _fish_derivative(scenario: Scenario, statics, tow_force) -> np.ndarray:
    fish = MarineVehicle(scenario.towfish, scenario.water)
    context = fish.CreateDefaultContext()
    fish.set_state(context, statics.towfish_eta, statics.towfish_nu, statics.towfish_command)
    fish.GetInputPort("actuator_command").FixValue(context, statics.towfish_command)
    fish.GetInputPort("tow_force").FixValue(context, tow_force)
    return fish.EvalTimeDerivatives(context).CopyToVector()


def _towfish_load(scenario: Scenario, statics) -> np.ndarray:
    """Weight, buoyancy, hull and fin forces on the trimmed towfish (N, world), R (M nu')."""
    fish = MarineVehicle(scenario.towfish, scenario.water)
    nu_dot = _fish_derivative(scenario, statics, np.zeros(3))[6:12]
    return rotation_matrix(*statics.towfish_eta[3:6]) @ (fish.mass_matrix @ nu_dot)[:3]


def _ode_from_statics(scenario: Scenario, statics):
    relative = np.asarray(scenario.water.current) - statics.velocity
    ode = solve_steady_tow(scenario.cable_params, scenario.water, relative, -statics.towfish_force)
    eta = statics.towfish_eta
    offset = rotation_matrix(*eta[3:6]) @ np.asarray(scenario.towfish.tow_point)
    return ode, statics.tow_point[2] + ode.towed_end[2] - offset[2]


def _ancf_drag(scenario: Scenario, statics, points: int = 64) -> np.ndarray:
    """The drag on the solved ANCF shape (N, world), integrated here on its Hermite curve."""
    cable = scenario.cable_params
    rho = scenario.water.density
    c_n = 0.5 * rho * cable.diameter * cable.normal_drag_coefficient
    c_t = 0.5 * rho * math.pi * cable.diameter * cable.tangential_drag_coefficient
    relative = -(np.asarray(scenario.water.current) - statics.velocity)  # cable vs water
    n = scenario.num_elements
    length = cable.length / n
    xi, weights = np.polynomial.legendre.leggauss(points)
    xi, weights = 0.5 * (xi + 1.0), 0.5 * weights
    nodes = statics.cable_q.reshape(n + 1, 2, 3)
    total = np.zeros(3)
    for e in range(n):
        (r_a, g_a), (r_b, g_b) = nodes[e], nodes[e + 1]
        for x, weight in zip(xi, weights, strict=True):
            gradient = (
                (-6 * x + 6 * x**2) / length * r_a
                + (1 - 4 * x + 3 * x**2) * g_a
                + (6 * x - 6 * x**2) / length * r_b
                + (3 * x**2 - 2 * x) * g_b
            )
            stretch = np.linalg.norm(gradient)
            t = gradient / stretch
            v_t = (relative @ t) * t
            v_n = relative - v_t
            drag = -(c_n * np.linalg.norm(v_n) * v_n + c_t * np.linalg.norm(v_t) * v_t)
            total += weight * length * stretch * drag
    return total


# ---- the ODE itself -----------------------------------------------------------------
def test_ode_reproduces_case5_published_numbers():
    cable = CableParams(**cases.TOWING_CASE_CABLE)
    water = WaterParams()
    current = np.array(cases.TOWING_CASE_CURRENT)
    free = solve_steady_tow(cable, water, current, np.zeros(3))
    assert np.linalg.norm(free.towed_end - cases.CASE5_FREE_END) < 2e-3
    assert free.top_tension == pytest.approx(cases.CASE5_FREE_TOP_TENSION, rel=1e-5)
    # the free end sits at Pode's critical angle, and the cable stays nearly straight there
    angle = math.degrees(critical_angle(cable, water, 1.0))
    assert angle == pytest.approx(cases.CASE5_CRITICAL_ANGLE, abs=1e-4)
    assert math.degrees(free.angle[0]) == pytest.approx(angle, abs=1e-6)
    body = TowedBodyParams.reference_end_body(water)
    load = body_load(body, water, current)
    assert load == pytest.approx([cases.CASE5_BODY_DRAG, 0.0, cases.CASE5_BODY_WET_WEIGHT])
    loaded = solve_steady_tow(cable, water, current, load)
    # the published end (ANCF, 40 elements, with bending) within the accuracy bar
    assert np.linalg.norm(loaded.towed_end - cases.CASE5_BODY_END) < cases.CASE5_END_TOLERANCE
    assert loaded.top_tension == pytest.approx(cases.CASE5_BODY_TOP_TENSION, rel=1e-5)
    # momentum: the pull on the tow point is the end load plus the cable's drag and weight
    assert loaded.top_force == pytest.approx(load + loaded.drag + loaded.weight, rel=1e-8)
    assert loaded.top_tension == pytest.approx(np.linalg.norm(loaded.top_force), rel=1e-12)


def test_ode_hangs_straight_in_still_water():
    cable = CableParams()
    water = WaterParams()
    weight = 1000.0
    ode = solve_steady_tow(cable, water, np.zeros(3), [0.0, 0.0, weight])
    w = cable.wet_weight_per_length(water)
    top = weight + w * cable.length
    assert ode.top_tension == pytest.approx(top, rel=1e-10)
    # stretched length: int (1 + T / EA) ds with T linear in s
    stretch = cable.length * (1 + 0.5 * (weight + top) / cable.axial_stiffness)
    assert ode.towed_end == pytest.approx([0.0, 0.0, stretch], rel=1e-10, abs=1e-9)


# ---- (a) clump weight ---------------------------------------------------------------
@pytest.mark.parametrize("speed", SPEEDS)
def test_end_body_statics_agree_with_the_ode(speed):
    scenario = straight_tow_scenario(
        tow_speed=speed,
        towing_end="track",
        towed_body="clump_weight",
        clump_weight=TowedBodyParams.reference_end_body(),
    )
    statics = solve_statics(scenario)
    relative = np.asarray(scenario.water.current) - statics.velocity
    load = body_load(scenario.clump_weight, scenario.water, relative)
    ode = solve_steady_tow(scenario.cable_params, scenario.water, relative, load)
    offset = statics.towed_end - statics.tow_point
    assert offset[2] == pytest.approx(ode.towed_depth, rel=5e-3)
    assert np.linalg.norm(statics.towing_force) == pytest.approx(ode.top_tension, rel=1e-2)
    # measured: within 0.05 % in depth and 0.06 % in tension with the default cable
    assert offset[2] == pytest.approx(ode.towed_depth, rel=1e-3)
    assert offset[0] == pytest.approx(ode.towed_end[0], rel=1e-3)


# ---- (b) the full scenario ------------------------------------------------------------
@pytest.fixture(scope="module", params=SPEEDS, ids=lambda u: f"{u:g}m/s")
def nearly_limp_tow(request):
    scenario = _towfish_scenario(request.param, cable=NEARLY_LIMP, num_elements=40)
    return scenario, solve_statics(scenario)


@pytest.fixture(scope="module", params=SPEEDS, ids=lambda u: f"{u:g}m/s")
def default_tow(request):
    scenario = _towfish_scenario(request.param)
    return scenario, solve_statics(scenario)


def test_towfish_statics_agree_with_the_ode(nearly_limp_tow):
    scenario, statics = nearly_limp_tow
    ode, depth = _ode_from_statics(scenario, statics)
    assert statics.towfish_eta[2] == pytest.approx(depth, rel=5e-3)
    assert np.linalg.norm(statics.towing_force) == pytest.approx(ode.top_tension, rel=1e-2)
    # momentum: pull on the towing vehicle = towfish load + cable drag (ODE) + weight
    balance = _towfish_load(scenario, statics) + ode.drag + ode.weight
    error = np.linalg.norm(statics.towing_force - balance)
    assert error < 1e-2 * np.linalg.norm(statics.towing_force)


def test_default_cable_statics_near_the_ode_and_in_momentum_balance(default_tow):
    scenario, statics = default_tow
    ode, depth = _ode_from_statics(scenario, statics)
    # the bending stiffness's gap (module docstring), measured at most 0.48 % and 2.61 %
    assert statics.towfish_eta[2] == pytest.approx(depth, rel=1e-2)
    assert np.linalg.norm(statics.towing_force) == pytest.approx(ode.top_tension, rel=3e-2)
    # our own momentum balance, the drag integrated on our cable's shape
    balance = _towfish_load(scenario, statics) + _ancf_drag(scenario, statics) + ode.weight
    error = np.linalg.norm(statics.towing_force - balance)
    assert error < 1e-3 * np.linalg.norm(statics.towing_force)


# ---- (c) the trim ----------------------------------------------------------------------
def test_towfish_derivative_vanishes_at_its_trim_under_the_cable(default_tow):
    scenario, statics = default_tow
    xdot = _fish_derivative(scenario, statics, statics.towfish_force)
    force = np.linalg.norm(statics.towfish_force)
    fish = MarineVehicle(scenario.towfish, scenario.water)
    linear_scale = force / fish.mass_matrix[0, 0]  # (m/s^2)
    angular_scale = force * np.linalg.norm(scenario.towfish.tow_point) / fish.mass_matrix[4, 4]
    u_dot, v_dot, w_dot, p_dot, q_dot, r_dot = xdot[6:12]
    assert abs(u_dot) < 1e-6 * linear_scale and abs(w_dot) < 1e-6 * linear_scale
    assert abs(q_dot) < 1e-6 * angular_scale
    assert abs(v_dot) < 1e-9 and abs(p_dot) < 1e-9 and abs(r_dot) < 1e-9
    # level path at the tow speed, actuators at rest at their command
    assert abs(xdot[2]) < 1e-12
    assert xdot[:3] == pytest.approx(statics.velocity, abs=1e-12)
    assert xdot[12:] == pytest.approx(0.0, abs=1e-12)
    # the cable's pull holds up part of the wet weight: the rest is the hull's lift
    assert statics.towfish_force[0] > 0.0 and statics.towfish_force[2] < 0.0


def test_level_towfish_trims_its_elevator_and_a_slow_tow_is_refused():
    scenario = _towfish_scenario(2.0)
    level = solve_statics(scenario)
    assert level.towfish_eta[4] == 0.0 and level.towfish_nu[2] == pytest.approx(0.0)
    elevator = level.towfish_command[1]
    assert 0.0 < elevator < scenario.towfish.actuators.max_fin_angle
    xdot = _fish_derivative(scenario, level, level.towfish_force)
    assert np.max(np.abs(xdot[[6, 8, 10]])) < 1e-6
    # at 0.5 m/s the fins are too weak to hold it level: 57.5 deg needed, 25 deg allowed
    slow = _towfish_scenario(0.5)
    with pytest.raises(ValueError, match=r"0\.5 m/s .* needs 57\.5\d deg, the limit is \+-25"):
        solve_statics(slow, towfish_pitch=0.0)
    fish = MarineVehicle(scenario.towfish, scenario.water)
    with pytest.raises(ValueError, match="elevator"):
        trim_towfish(fish, [2.0, 0.0, 0.0], pitch=None, elevator=0.5)


# ---- (d) a settled simulation -----------------------------------------------------------
def _deviations(run) -> dict:
    statics = run.statics
    fish = run.logs["towfish_state"].data()
    deviations = {
        "depth": np.max(np.abs(fish[2] - statics.towfish_eta[2])),
        "pitch": np.max(np.abs(fish[4] - statics.towfish_eta[4])),
    }
    for name, steady in (
        ("towfish_force", statics.towfish_force),
        ("towing_force", statics.towing_force),
    ):
        error = np.linalg.norm(run.logs[name].data() - steady[:, None], axis=0)
        deviations[name] = np.max(error) / np.linalg.norm(steady)
    return deviations


def test_statics_are_an_equilibrium_of_the_diagram_from_a_track():
    """60 s from a prescribed track (the tow point at exactly the tow speed over ground).

    The Diagram (discrete ANCF cable, towfish, its autopilot with the preloaded depth
    integral, pursuit guidance) stays at the statics: measured 1e-10 in the forces and
    below 1e-8 m in depth over 120 s.
    """
    scenario = straight_tow_scenario(
        duration=60.0, towing_end="track", num_elements=10, log_period=0.5
    )
    deviations = _deviations(simulate(scenario, progress=False))
    assert deviations["depth"] < 1e-6 and deviations["pitch"] < 1e-6
    assert deviations["towfish_force"] < 1e-6 and deviations["towing_force"] < 1e-6


def test_long_straight_run_stays_near_the_statics():
    """60 s of straight towing at 2 m/s behind the towing vehicle (10 elements, ~1 s).

    Measured over the run: towfish depth within 2.1 mm, pitch within 0.09 deg, the forces
    on the towfish and the towing vehicle within 1.1 % and 0.40 %, the towing vehicle's
    depth within 1.5 mm (the cable's pull is in its trim and its autopilot's integrals
    are preloaded, so its depth no longer drifts). What drifts is the speed: the
    autopilot holds the body surge u at the tow speed, while the statics tow at that
    speed over ground (u = U cos theta, theta = -3 deg); over some 200 s it settles 0.13 %
    faster, and the towfish, holding its depth against the faster pull, pitches 0.19 deg
    further nose down with 2.2 % more force (measured at 300 s). From a prescribed track
    (exact ground speed) nothing drifts (the test above). The bounds are about twice the
    60 s values.
    """
    scenario = straight_tow_scenario(duration=60.0, num_elements=10, log_period=0.5)
    run = simulate(scenario, progress=False)
    deviations = _deviations(run)
    assert run.logs["towfish_state"].sample_times()[-1] == pytest.approx(60.0)
    assert deviations["depth"] < 0.005
    assert deviations["pitch"] < math.radians(0.2)
    assert deviations["towfish_force"] < 0.025
    assert deviations["towing_force"] < 0.01
    towing = run.logs["towing_state"].data()
    assert np.max(np.abs(towing[2] - run.statics.towing_eta[2])) < 0.005

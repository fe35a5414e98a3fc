"""NN adaptive dynamic inversion: its linear law, stability, bounded weights and benefit.

Plants: the thesis towing vehicle trimmed level at 2 m/s and 3 m (``trim_straight_run``),
and the thesis towfish in a steady level tow at 2 m/s and 30 m: the constant world-frame
tow force of ``trim_towfish`` at its tow point balances its drag and wet weight (a cable
would pull the same on average; a constant force keeps the test to the vehicle alone).
The off-nominal plants have their hull's lift, crossflow drag and added mass 25 % higher
and their fin lift slope 25 % lower than the controller's model.
"""

import dataclasses

import numpy as np
import pytest
from pydrake.autodiffutils import ExtractGradient, ExtractValue, InitializeAutoDiff
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    FirstOrderTaylorApproximation,
    LinearSystem,
    Sine,
    VectorLogSink,
)

from tow_drake import MarineVehicle, VehicleParams, WaterParams, trim_straight_run
from tow_drake.control.nn_adaptive import (
    ACTIVATION_POTENTIALS,
    NnAdaptation,
    NnAdaptiveController,
    NnGains,
)
from tow_drake.scenarios.statics import trim_towfish

SPEED = 2.0  # m/s
TOWING_DEPTH = 3.0  # m
TOWFISH_DEPTH = 30.0  # m


def _off_nominal(params: VehicleParams, factor: float = 1.25) -> VehicleParams:
    """Lift, crossflow drag and added mass times ``factor``, fin lift slope divided by it."""
    h = params.hull
    hull = dataclasses.replace(
        h,
        crossflow_drag_coefficient=h.crossflow_drag_coefficient * factor,
        body_lift_coefficient=h.body_lift_coefficient * factor,
        fin_lift_slope=h.fin_lift_slope / factor,
        Y_vdot=h.Y_vdot * factor,
        Z_wdot=h.Z_wdot * factor,
        M_qdot=h.M_qdot * factor,
        N_rdot=h.N_rdot * factor,
    )
    return dataclasses.replace(params, hull=hull)


@dataclasses.dataclass
class _Case:
    params: VehicleParams
    x0: np.ndarray  # vehicle state with actuators (m, rad, m/s, rad/s, N)
    servo: list  # [rudder, plane] (rad)
    reference: list  # [depth, heading, surge speed]
    tow_force: np.ndarray | None
    gains: type


def _towing_vehicle() -> _Case:
    params = VehicleParams.towing_vehicle()
    trim = trim_straight_run(MarineVehicle(params), SPEED, TOWING_DEPTH)
    return _Case(
        params,
        np.concatenate([trim.eta, trim.nu, trim.command]),
        [0.0, trim.stern_plane],
        [TOWING_DEPTH, 0.0, trim.nu[0]],
        None,
        NnGains.thesis_towing_vehicle,
    )


def _towfish() -> _Case:
    params = VehicleParams.towfish()
    trim = trim_towfish(MarineVehicle(params), [SPEED, 0.0, 0.0], depth=TOWFISH_DEPTH)
    eta = [0.0, 0.0, TOWFISH_DEPTH, 0.0, trim.pitch, 0.0]
    return _Case(
        params,
        np.concatenate([eta, trim.nu, [0.0, trim.elevator]]),
        [0.0, trim.elevator],
        [TOWFISH_DEPTH, 0.0, SPEED],
        trim.tow_force,
        NnGains.thesis_towfish,
    )


CASES = {"towing_vehicle": _towing_vehicle, "towfish": _towfish}


def _build(case, gains, plant=None, reference=None, sine=None, period=0.5):
    """Plant + controller; ``reference`` None exports the controller's reference input."""
    builder = DiagramBuilder()
    vehicle = builder.AddSystem(MarineVehicle(case.params if plant is None else plant))
    controller = builder.AddSystem(
        NnAdaptiveController(case.params, WaterParams(), gains, tow_force=case.tow_force)
    )
    builder.Connect(vehicle.GetOutputPort("state"), controller.GetInputPort("vehicle_state"))
    builder.Connect(
        controller.GetOutputPort("actuator_command"), vehicle.GetInputPort("actuator_command")
    )
    if reference is None:
        builder.ExportInput(controller.GetInputPort("reference"), "reference")
    else:
        source = builder.AddSystem(ConstantVectorSource(np.asarray(reference, dtype=float)))
        builder.Connect(source.get_output_port(), controller.GetInputPort("reference"))
    force = np.zeros(3) if case.tow_force is None else np.asarray(case.tow_force, dtype=float)
    force_source = builder.AddSystem(ConstantVectorSource(force))
    if sine is None:
        builder.Connect(force_source.get_output_port(), vehicle.GetInputPort("tow_force"))
    else:  # a vertical force (N) at the tow point: a pitching moment
        amplitude, frequency = sine
        wave = builder.AddSystem(Sine([0.0, 0.0, amplitude], [frequency] * 3, [0.0] * 3))
        adder = builder.AddSystem(Adder(2, 3))
        builder.Connect(force_source.get_output_port(), adder.get_input_port(0))
        builder.Connect(wave.get_output_port(0), adder.get_input_port(1))
        builder.Connect(adder.get_output_port(), vehicle.GetInputPort("tow_force"))
    builder.ExportOutput(vehicle.GetOutputPort("state"), "state")
    state_log = builder.AddSystem(VectorLogSink(12, period))
    builder.Connect(vehicle.GetOutputPort("state"), state_log.get_input_port())
    adaptation_log = builder.AddSystem(VectorLogSink(len(NnAdaptation.get_fields()), period))
    builder.Connect(controller.GetOutputPort("adaptation"), adaptation_log.get_input_port())
    diagram = builder.Build()
    return diagram, vehicle, controller, state_log, adaptation_log


def _initialise(case, diagram, vehicle, controller, context):
    x0 = case.x0
    vehicle.set_state(vehicle.GetMyMutableContextFromRoot(context), x0[:6], x0[6:12], x0[12:])
    controller.set_initial_state(
        controller.GetMyMutableContextFromRoot(context), x0[:12], case.servo
    )


def _run(case, gains, reference, duration, plant=None, sine=None, period=0.5):
    """(times, vehicle states (12, n), adaptation outputs (10, n)) of a closed-loop run."""
    diagram, vehicle, controller, state_log, adaptation_log = _build(
        case, gains, plant, reference, sine, period
    )
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    _initialise(case, diagram, vehicle, controller, context)
    simulator.AdvanceTo(duration)
    states = state_log.FindLog(context)
    return states.sample_times(), states.data(), adaptation_log.FindLog(context).data()


# ---- (a) the linear law ------------------------------------------------------------


def _independent_model(case):
    """q', r' rows of the nominal vehicle's Jacobian at the design point, by AutoDiff."""
    vehicle = MarineVehicle(case.params)
    if vehicle.has_propeller:
        x0 = case.x0
    else:  # the towfish's design point: level at the design speed, fins at zero
        x0 = np.concatenate([[0, 0, 3.0, 0, 0, 0], [SPEED, 0, 0, 0, 0, 0], [0.0, 0.0]])
    force = np.zeros(3) if case.tow_force is None else case.tow_force
    derivative = vehicle.state_derivative(
        InitializeAutoDiff(x0).ravel(), np.zeros(vehicle.num_actuators), force, np.zeros(3)
    )
    value, jacobian = ExtractValue(derivative).ravel(), ExtractGradient(derivative)

    def central(row, column, h=1e-6):
        plus, minus = x0.copy(), x0.copy()
        plus[column] += h
        minus[column] -= h
        args = (np.zeros(vehicle.num_actuators), force, np.zeros(3))
        return (
            vehicle.state_derivative(plus, *args)[row] - vehicle.state_derivative(minus, *args)[row]
        ) / (2 * h)

    fin = 12 + (1 if vehicle.has_propeller else 0)  # rudder; the plane follows it
    for row in (10, 11):  # AutoDiff against central differences, independently
        for column in (3, 4, 6, 7, 8, 9, 10, 11, fin, fin + 1):
            assert jacobian[row, column] == pytest.approx(central(row, column), rel=1e-6, abs=1e-7)
    return x0, value, jacobian, fin


def _sat(value, limit):
    return min(max(value, -limit), limit)


@pytest.mark.parametrize("name", list(CASES))
def test_without_adaptation_the_controller_is_exactly_its_linear_law(name):
    case = CASES[name]()
    gains = case.gains(adaptation=False, depth_rate=0.1)
    controller = NnAdaptiveController(case.params, WaterParams(), gains, tow_force=case.tow_force)
    x0, value, jacobian, fin = _independent_model(case)
    rng = np.random.default_rng(7)
    state = x0[:12] + rng.normal(0.0, [0, 0, 0.5, 0.02, 0.02, 0.05, 0.1, 0.05, 0.05, 0.01,
                                      0.01, 0.01])  # fmt: skip
    reference = np.array([x0[2] + 1.5, 2.0, x0[6] + 0.1])  # the heading error saturates
    context = controller.CreateDefaultContext()
    layout = controller.state_layout()
    xc = controller.default_state()
    xc[layout["depth_integral"]] = 2.0
    if "speed_integral" in layout:
        xc[layout["speed_integral"]] = 0.5
    xc[layout["pitch_reference"]] = [x0[4] + 0.01, 0.004]
    xc[layout["yaw_reference"]] = [0.03, 0.002]
    xc[layout["servo"]] = [0.1, x0[fin + 1] - 0.01]
    xc[layout["pitch_w"].start :] = rng.normal(size=xc.size - layout["pitch_w"].start)
    context.SetContinuousState(xc)
    controller.GetInputPort("vehicle_state").FixValue(context, state)
    controller.GetInputPort("reference").FixValue(context, reference)
    command = controller.GetOutputPort("actuator_command").Eval(context)
    rates = controller.EvalTimeDerivatives(context).CopyToVector()
    adaptation = NnAdaptation(controller.GetOutputPort("adaptation").Eval(context))

    # the law written out again from the module docstring
    g, s = gains, state
    actuators = case.params.actuators
    u0, theta0 = x0[6], x0[4]
    z_rate = -s[6] * np.sin(s[4]) + (s[7] * np.sin(s[3]) + s[8] * np.cos(s[3])) * np.cos(s[4])
    theta_c = _sat(
        theta0 - g.depth * (reference[0] - s[2]) + g.depth_rate * z_rate - g.depth_integral * 2.0,
        g.max_pitch_command,
    )
    expected_fins, expected_rates = {}, {}
    channels = {
        "pitch": (theta_c, 4, 10, (6, 8, 10, 4), fin + 1, g.pitch_frequency, g.pitch_damping),
        "yaw": (reference[1], 5, 11, (7, 11, 3, 9), fin, g.heading_frequency, g.heading_damping),
    }
    for channel, (command_c, angle, row, keep, column, omega, zeta) in channels.items():
        x_r, x_r_rate = xc[layout[f"{channel}_reference"]]
        nu_crm = omega**2 * (command_c - x_r) - 2 * zeta * omega * x_r_rate
        nu = nu_crm + g.proportional * (x_r - s[angle]) + g.derivative * (x_r_rate - s[row])
        b = jacobian[row, column]
        f_hat = value[row] - b * x0[column] + sum(jacobian[row, i] * (s[i] - x0[i]) for i in keep)
        g_hat = b * s[6] ** 2 / u0**2
        delta = (nu - f_hat) / g_hat
        servo = xc[layout["servo"]][0 if channel == "yaw" else 1]
        target = _sat(delta, actuators.max_fin_angle)
        step = actuators.max_fin_rate * actuators.fin_time_constant
        achieved = servo + _sat(target - servo, step)
        nu_h = g_hat * (delta - achieved)
        expected_fins[channel] = delta
        expected_rates[channel] = (
            [x_r_rate, nu_crm - nu_h],
            _sat((target - servo) / actuators.fin_time_constant, actuators.max_fin_rate),
            nu_h,
        )
    fins = [expected_fins["yaw"], expected_fins["pitch"]]
    if controller.has_propeller:
        thrust = (
            controller.trim_thrust * (reference[2] / u0) ** 2
            + g.speed * (reference[2] - s[6])
            + g.speed_integral * 0.5
        )
        expected_command = [thrust, *fins]
    else:
        expected_command = fins
    np.testing.assert_allclose(command, expected_command, rtol=1e-12, atol=1e-12)
    for channel in ("pitch", "yaw"):
        reference_rates, servo_rate, nu_h = expected_rates[channel]
        np.testing.assert_allclose(
            rates[layout[f"{channel}_reference"]], reference_rates, rtol=1e-12, atol=1e-12
        )
        index = layout["servo"].start + (0 if channel == "yaw" else 1)
        assert rates[index] == pytest.approx(servo_rate, rel=1e-12, abs=1e-12)
        assert getattr(adaptation, f"{channel}_nu_h") == pytest.approx(nu_h, rel=1e-12, abs=1e-12)
        assert getattr(adaptation, f"{channel}_nu_ad") == 0.0
    assert abs(adaptation.yaw_nu_h) > 0.01  # the hedge was exercised
    assert rates[layout["depth_integral"]][0] == pytest.approx(reference[0] - s[2], rel=1e-12)
    np.testing.assert_array_equal(rates[layout["pitch_w"].start :], 0.0)  # frozen weights


def test_update_law_is_the_stated_one():
    case = _towfish()
    gains = case.gains()
    controller = NnAdaptiveController(case.params, WaterParams(), gains, tow_force=case.tow_force)
    rng = np.random.default_rng(3)
    context = controller.CreateDefaultContext()
    layout = controller.state_layout()
    xc = controller.default_state()
    xc[layout["pitch_reference"]] = [0.05, 0.01]
    xc[layout["pitch_w"].start :] = rng.normal(0.0, 0.3, size=xc.size - layout["pitch_w"].start)
    context.SetContinuousState(xc)
    state = case.x0[:12].copy()
    controller.GetInputPort("vehicle_state").FixValue(context, state)
    controller.GetInputPort("reference").FixValue(context, case.reference)
    rates = controller.EvalTimeDerivatives(context).CopyToVector()
    adaptation = NnAdaptation(controller.GetOutputPort("adaptation").Eval(context))

    w = xc[layout["pitch_w"]]
    v = xc[layout["pitch_v"]].reshape(6, 6)
    a = np.asarray(ACTIVATION_POTENTIALS)
    theta_c = controller.pitch_model.design[4]  # at the commanded depth, integral zero
    omega, zeta = gains.pitch_frequency, gains.pitch_damping
    nu_linear = (
        omega**2 * (theta_c - 0.05)
        - 2 * zeta * omega * 0.01
        + gains.proportional * (0.05 - state[4])
        + gains.derivative * 0.01
    )
    u0 = controller.pitch_model.design[6]
    x_bar = np.array([
        1.0, (state[4] - controller.pitch_model.design[4]) / gains.max_pitch_command,
        state[10] / 0.1, (state[8] - controller.pitch_model.design[8]) / (0.1 * u0),
        (state[6] - u0) / (0.25 * u0), nu_linear / 0.1,
    ])  # fmt: skip
    z = v.T @ x_bar
    hidden = 1 / (1 + np.exp(-a * z))
    sigma = np.concatenate([[1.0], hidden])
    sigma_prime = np.vstack([np.zeros(6), np.diag(a * hidden * (1 - hidden))])
    # P of A^T P + P A = -I for A = [[0, 1], [-4, -2.8]], written out for the 2 x 2 case
    kp, kd = gains.proportional, gains.derivative
    p22 = (1 + 1 / kp) / (2 * kd)
    p12 = 1 / (2 * kp)
    zeta_e = p12 * (0.05 - state[4]) + p22 * 0.01
    kappa = gains.e_modification
    w_rate = -gains.learning_rate_w * (
        (sigma - sigma_prime @ v.T @ x_bar) * zeta_e + kappa * abs(zeta_e) * w
    )
    v_rate = -gains.learning_rate_v * (
        np.outer(x_bar, zeta_e * w @ sigma_prime) + kappa * abs(zeta_e) * v
    )
    np.testing.assert_allclose(rates[layout["pitch_w"]], w_rate, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(rates[layout["pitch_v"]], v_rate.ravel(), rtol=1e-12, atol=1e-14)
    assert adaptation.pitch_nu_ad == pytest.approx(w @ sigma, rel=1e-12)
    assert adaptation.pitch_norm_w == pytest.approx(np.linalg.norm(w), rel=1e-12)
    assert adaptation.pitch_norm_v == pytest.approx(np.linalg.norm(v), rel=1e-12)


# ---- (b) linearisation ------------------------------------------------------------


@pytest.mark.parametrize("name", list(CASES))
def test_linearised_closed_loop_is_stable_and_predicts_a_small_depth_step(name):
    # weights frozen at zero (adaptation off: their rows are zero); the run starts at an
    # equilibrium of everything but the north and east positions, which are dropped
    case = CASES[name]()
    gains = case.gains(adaptation=False)
    diagram, vehicle, controller, _, _ = _build(case, gains, period=0.2)
    context = diagram.CreateDefaultContext()
    diagram.get_input_port(0).FixValue(context, case.reference)
    _initialise(case, diagram, vehicle, controller, context)
    derivatives = diagram.EvalTimeDerivatives(context).CopyToVector()
    assert np.max(np.abs(derivatives[1:])) < 1e-12  # only x moves
    linear = FirstOrderTaylorApproximation(diagram, context)
    n = linear.A().shape[0]
    network = controller.state_layout()["pitch_w"].start
    first_weight = n - controller.num_states + network
    keep = [i for i in range(first_weight) if i not in (0, 1)]
    A = linear.A()[np.ix_(keep, keep)]
    np.testing.assert_array_equal(linear.A()[first_weight:], 0.0)  # frozen weights
    eigenvalues = np.linalg.eigvals(A)
    print(name, "eigenvalues", np.sort_complex(eigenvalues))
    assert np.all(eigenvalues.real < 0), eigenvalues[eigenvalues.real >= 0]

    # 1 m depth step, linear model against the nonlinear Diagram, 60 s
    step = np.array([1.0, 0.0, 0.0])
    model = LinearSystem(A, linear.B()[keep], linear.C()[:, keep], linear.D())
    linear_simulator = Simulator(model)
    linear_context = linear_simulator.get_mutable_context()
    model.get_input_port().FixValue(linear_context, step)
    diagram.get_input_port(0).FixValue(context, np.asarray(case.reference) + step)
    simulator = Simulator(diagram, context)
    times = np.linspace(0.0, 60.0, 121)
    depth_linear, depth_nonlinear = [], []
    for t in times:
        linear_simulator.AdvanceTo(t)
        simulator.AdvanceTo(t)
        depth_linear.append(model.get_output_port().Eval(linear_context)[2])
        depth_nonlinear.append(diagram.get_output_port(0).Eval(context)[2] - case.x0[2])
    difference = np.max(np.abs(np.subtract(depth_linear, depth_nonlinear)))
    print(name, "step: max |linear - nonlinear| =", difference, "m; final", depth_nonlinear[-1])
    assert depth_nonlinear[-1] > 0.9
    assert difference < 0.05 * step[0]


# ---- (c) e-modification -------------------------------------------------------------


def test_e_modification_keeps_the_weights_bounded_under_a_persistent_disturbance():
    # the towing vehicle on a plant 25 % off its model, a 500 N sinusoidal vertical force
    # at its tow point (3.3 m aft: +-1.65 kN m of pitch moment at 0.5 rad/s), 600 s
    case = _towing_vehicle()
    plant = _off_nominal(case.params)
    norms = {}
    for kappa in (20.0, 0.0):
        _, _, adaptation = _run(
            case,
            case.gains(e_modification=kappa),
            case.reference,
            600.0,
            plant=plant,
            sine=(500.0, 0.5),
            period=1.0,
        )
        a = NnAdaptation(adaptation)
        norms[kappa] = (a.pitch_norm_w, a.pitch_norm_v)
        print(f"kappa {kappa}: ||W|| at 0, 100 .. 600 s", a.pitch_norm_w[::100])
        print(f"kappa {kappa}: ||V|| at 0, 100 .. 600 s", a.pitch_norm_v[::100])
    w_mod, v_mod = norms[20.0]
    w_free, v_free = norms[0.0]
    # with e-modification: levelled off (last 100 s grow less than 5 %), and small
    assert np.max(w_mod) < 0.1 and np.max(v_mod) < 0.01
    assert np.max(w_mod[500:]) < 1.05 * np.max(w_mod[:500])
    assert np.max(v_mod[500:]) < 1.05 * np.max(v_mod[:500])
    # without: ||V|| keeps drifting (over 10 % in the last 100 s) and ends far larger
    assert v_free[-1] > 1.1 * v_free[500]
    assert v_free[-1] > 3.0 * v_mod[-1]
    assert np.max(w_free) >= np.max(w_mod)


# ---- (d) pseudo-control hedging --------------------------------------------------


def test_hedging_keeps_a_saturated_actuator_from_driving_the_weights():
    # a 30 m depth step: the pitch command saturates at 15 deg and the stern planes at
    # their angle and rate limits; the plant is 25 % off its model
    case = _towing_vehicle()
    plant = _off_nominal(case.params)
    runs = {}
    for label, step, hedging in (
        ("unsaturated", 0.5, True),
        ("saturated, PCH", 30.0, True),
        ("saturated, no PCH", 30.0, False),
    ):
        reference = np.add(case.reference, [step, 0.0, 0.0])
        _, _, adaptation = _run(case, case.gains(hedging=hedging), reference, 120.0, plant=plant)
        a = NnAdaptation(adaptation)
        runs[label] = (np.max(a.pitch_norm_w), np.max(a.pitch_norm_v), np.max(abs(a.pitch_nu_h)))
        print(label, "max ||W||, ||V||, |nu_h|:", runs[label])
    w0, v0, _ = runs["unsaturated"]
    w_pch, v_pch, hedge = runs["saturated, PCH"]
    w_free, v_free, _ = runs["saturated, no PCH"]
    assert hedge > 0.05  # the actuator did saturate
    assert w_pch < 2.0 * w0 and v_pch < 3.0 * v0  # PCH: within a factor of the small step
    assert w_free > 2.5 * w_pch and v_free > 10.0 * v_pch  # without: the weights run away


# ---- (e) the benefit --------------------------------------------------------------


@pytest.mark.parametrize("name", list(CASES))
def test_adaptation_lowers_the_tracking_error_on_an_off_nominal_plant(name):
    # a 1 m depth step, 60 s, on the plant 25 % off the model. Tracking errors: the pitch
    # reference-model error e = theta_r - theta (the loop the network serves) and the
    # depth against the design response (the same controller on the nominal plant)
    case = CASES[name]()
    reference = np.add(case.reference, [1.0, 0.0, 0.0])
    _, design, _ = _run(case, case.gains(adaptation=False), reference, 60.0, period=0.1)
    plant = _off_nominal(case.params)
    results = {}
    for adaptation_on in (False, True):
        _, states, adaptation = _run(
            case, case.gains(adaptation=adaptation_on), reference, 60.0, plant=plant, period=0.1
        )
        a = NnAdaptation(adaptation)
        results[adaptation_on] = (
            np.sqrt(np.mean(a.pitch_error**2)),
            np.sqrt(np.mean((states[2] - design[2]) ** 2)),
            np.sqrt(np.mean((states[2] - reference[0]) ** 2)),
        )
    print(name, "RMS [pitch error (rad), depth vs design (m), depth error (m)]")
    print("  linear  ", results[False])
    print("  adaptive", results[True])
    assert results[True][0] < 0.5 * results[False][0]
    assert results[True][1] < 0.8 * results[False][1]
    # the depth error to the command is mostly the designed transient (reported only)


# ---- construction ------------------------------------------------------------------


def test_construction_and_validation():
    towing = NnAdaptiveController(VehicleParams.towing_vehicle())
    assert towing.GetOutputPort("actuator_command").size() == 3
    assert towing.gains == NnGains.thesis_towing_vehicle()
    fish = NnAdaptiveController(VehicleParams.towfish(), WaterParams())
    assert fish.GetOutputPort("actuator_command").size() == 2
    assert fish.GetOutputPort("adaptation").size() == 10
    assert fish.pitch_model.control < 0  # a positive elevator pitches the nose down
    assert fish.yaw_model.control < 0  # a positive rudder turns to port
    thesis = NnGains.thesis_towfish()
    assert (thesis.proportional, thesis.derivative) == (4.0, 2.8)
    assert thesis.learning_rate_w == thesis.learning_rate_v == thesis.e_modification == 20.0
    assert thesis.pitch_damping == thesis.heading_damping == 0.7
    assert thesis.activation_potentials == ACTIVATION_POTENTIALS
    with pytest.raises(ValueError, match=r"NnGains.proportional must be in \(0, inf\)"):
        NnGains(proportional=0.0)
    with pytest.raises(ValueError, match="activation_potentials must be 6 positive"):
        NnGains(activation_potentials=(1.0, 2.0))
    with pytest.raises(ValueError, match="params must be VehicleParams"):
        NnAdaptiveController("towfish")

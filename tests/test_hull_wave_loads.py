"""Wave loads on the hull strips against analytic answers; the towing vehicle in a sea.

References, none built from the code under test:

- a slender submerged cylinder (the hull model's strips with the nose and tail shrunk to
  nothing) in a regular head or beam wave: force rho V a omega^2 e^{-kd} (1 + C_a) times
  (1/L) int cos(k x) dx = sinc(k L / 2) over its length, pitch moment from
  int x sin(k x) dx = 2 (sin(kh) - kh cos(kh)) / k^2;
- a small body (k L << 1): rho V a_w with a_w = -grad(p) / rho, the pressure gradient of
  the linear deep-water wave p = rho g a e^{-kz} cos(...) taken by central differences;
- the depth decay e^{-k d} between two depths;
- the vehicle's wave wrench input: nu' changes by M^-1 w, the tow point's free
  acceleration by R (dv' + dw' x r_T), and nothing at all with a zero wrench;
- the band-limited fit: a known two-mode system's steady response to a sum of sinusoids,
  evaluated from its transfer function (no simulation by the code under test);
- the identified stand-in: the band of the sea's components as met by the vehicle, the
  damping floor, and the simulated vehicle's own run in the same waves.
"""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd, ExtractValue, InitializeAutoDiff
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from tow_drake import HullCoefficients, MarineVehicle, VehicleParams, WaterParams
from tow_drake.control.straight_run import add_autopilot_straight_run
from tow_drake.sea.hull_wave_loads import (
    EncounteredElevation,
    HullWaveLoads,
    StripWaveLoads,
    add_hull_wave_loads,
)
from tow_drake.sea.vehicle_wave_response import (
    DAMPING_FLOOR,
    fit_band_limited_model,
    identify_vehicle_wave_response,
    sample_vehicle_wave_record,
)
from tow_drake.sea.waves import IrregularSeaParams, JonswapParams, RegularWaveParams, WaveField
from tow_drake.sysid import compare, fit_percent
from tow_drake.vehicles.kinematics import rotation_matrix

WATER = WaterParams()
RHO = WATER.density
HEAD_SEA = math.pi  # waves travelling south, against a vehicle heading north
BEAM_SEA = math.pi / 2  # travelling east: from port of a vehicle heading north
TEST_SEA = JonswapParams(significant_height=2.0, peak_period=8.0)
CYLINDER_LENGTH, CYLINDER_RADIUS = 20.0, 0.5


def _cylinder(center_x: float = 0.0) -> VehicleParams:
    """A 20 m x 1 m cylinder: the reference hull with nose and tail of 2e-5 m."""
    hull = HullCoefficients(
        reference_length=1.0,
        nose_length=1e-6,
        mid_length=1.0,
        tail_length=1e-6,
        nose_offset=0.0,
        tail_offset=0.0,
        tail_half_angle=0.0,
        diameter=2.0 * CYLINDER_RADIUS / CYLINDER_LENGTH,
    )
    return VehicleParams(
        length=CYLINDER_LENGTH,
        mass=1000.0,
        inertia=[10.0, 100.0, 100.0],
        center_of_mass=[center_x, 0.0, 0.0],
        displaced_volume=None,
        hull=hull,
    )


def _regular(wavelength: float, direction: float, height: float = 2.0, phase: float = 0.3):
    params = RegularWaveParams(
        height=height, wavelength=wavelength, direction=direction, phase=phase
    )
    return params, WaveField.regular(params, WATER)


def _state(x=10.0, y=-5.0, z=6.0, phi=0.0, theta=0.0, psi=0.0) -> np.ndarray:
    state = np.zeros(12)
    state[:6] = [x, y, z, phi, theta, psi]
    return state


def _times(frequency: float, count: int = 12) -> np.ndarray:
    return np.linspace(0.0, 2.0 * math.pi / frequency, count, endpoint=False) + 3.7


@pytest.mark.parametrize("method", ["series", "direct"])
def test_cylinder_in_a_head_wave_matches_the_length_integral(method):
    length, depth = CYLINDER_LENGTH, 6.0
    k = 2.4 / length  # k L / 2 = 1.2: the length factor sinc is 0.777
    params, field = _regular(2.0 * math.pi / k, HEAD_SEA)
    loads = StripWaveLoads(field, _cylinder(), WATER)
    volume = math.pi * CYLINDER_RADIUS**2 * length
    assert loads.displaced_volume == pytest.approx(volume, rel=2e-6)  # the strips' geometry
    a, omega, half = params.amplitude, params.frequency(WATER.gravity), 0.5 * length
    acceleration = a * omega**2 * math.exp(-k * depth)
    sinc = math.sin(k * half) / (k * half)
    first_moment = 2.0 * (math.sin(k * half) - k * half * math.cos(k * half)) / k**2
    state = _state(z=depth)
    for t in _times(omega):
        # along the travel direction (south) the vehicle's origin is at X = -x
        psi = omega * t + params.phase - k * (-state[0])
        wrench = loads.wrench(t, state, method=method)
        scale = RHO * volume * acceleration
        # surge: Froude-Krylov only; heave: (1 + C_a) with C_a = 1
        assert wrench[0] == pytest.approx(scale * sinc * math.sin(psi), abs=1e-5 * scale)
        assert wrench[2] == pytest.approx(2.0 * scale * sinc * math.cos(psi), abs=1e-5 * scale)
        pitch = 2.0 * RHO * math.pi * CYLINDER_RADIUS**2 * acceleration * first_moment
        assert wrench[4] == pytest.approx(pitch * math.sin(psi), abs=1e-5 * scale * half)
        assert wrench[[1, 3, 5]] == pytest.approx(np.zeros(3), abs=1e-9 * scale)


@pytest.mark.parametrize("method", ["series", "direct"])
def test_cylinder_in_a_beam_wave_feels_the_whole_volume_and_no_moment(method):
    depth, k = 6.0, 0.12
    params, field = _regular(2.0 * math.pi / k, BEAM_SEA)
    loads = StripWaveLoads(field, _cylinder(), WATER)
    omega = params.frequency(WATER.gravity)
    volume = math.pi * CYLINDER_RADIUS**2 * CYLINDER_LENGTH
    scale = RHO * volume * 2.0 * params.amplitude * omega**2 * math.exp(-k * depth)
    state = _state(z=depth)
    for t in _times(omega):
        psi = omega * t + params.phase - k * state[1]  # travelling east: X = y
        wrench = loads.wrench(t, state, method=method)
        assert wrench[1] == pytest.approx(-scale * math.sin(psi), abs=1e-5 * scale)
        assert wrench[2] == pytest.approx(scale * math.cos(psi), abs=1e-5 * scale)
        # symmetric about its origin, every strip in phase: no moment at all
        assert wrench[[0, 3, 4, 5]] == pytest.approx(np.zeros(4), abs=1e-9 * scale)


def _pressure_gradient_acceleration(field: WaveField, t: float, point: np.ndarray):
    """-grad(p) / rho of p = rho g a e^{-kz} cos(omega t - k X + eps), central differences."""
    a, k = field.amplitudes[0], field.wavenumbers[0]
    omega, eps = field.frequencies[0], field.phases[0]
    direction = np.array([math.cos(field.direction), math.sin(field.direction), 0.0])

    def pressure_over_rho(p):
        return (
            WATER.gravity * a * math.exp(-k * p[2]) * math.cos(omega * t - k * direction @ p + eps)
        )

    step = 1e-3
    gradient = [
        (pressure_over_rho(point + step * e) - pressure_over_rho(point - step * e)) / (2 * step)
        for e in np.eye(3)
    ]
    return -np.array(gradient)


def test_small_body_feels_rho_v_times_the_water_acceleration():
    # the towing vehicle (8.2 m) in 2 km and 20 km waves: k L = 0.026 and 0.0026; an
    # oblique wave on a tilted body
    params = VehicleParams.towing_vehicle()
    state = _state(x=30.0, y=-40.0, z=12.0, phi=0.2, theta=-0.15, psi=1.1)
    rotation = rotation_matrix(*state[3:6])
    factors = np.array([1.0, 2.0, 2.0])  # Froude-Krylov axially, (1 + C_a) across
    moment_ratios = []
    for wavelength in (2000.0, 20000.0):
        _, field = _regular(wavelength, 0.7, height=3.0)
        loads = StripWaveLoads(field, params, WATER)
        k_length = field.wavenumbers[0] * params.length
        wrenches, forces = [], []
        for t in _times(field.frequencies[0], 64):
            water = _pressure_gradient_acceleration(field, t, state[:3])
            forces.append(RHO * params.displaced_volume * factors * (rotation.T @ water))
            wrenches.append(loads.wrench(t, state))
        wrenches, forces = np.array(wrenches), np.array(forces)
        scale = np.max(np.linalg.norm(forces, axis=1))  # the force's amplitude
        assert np.max(np.abs(wrenches[:, :3] - forces)) <= k_length**2 * scale  # O((k L)^2)
        ratio = np.max(np.abs(wrenches[:, 3:])) / (scale * params.length)
        moment_ratios.append(ratio)
        assert ratio <= 0.1 * k_length  # the volume is centred on the origin
    # ... and the moment vanishes with k L, linearly
    assert moment_ratios[1] / moment_ratios[0] == pytest.approx(0.1, rel=0.01)
    # without the diffraction term the force is the Froude-Krylov force rho V a_w alone
    froude_krylov = StripWaveLoads(field, params, WATER, added_mass_coefficient=0.0)
    water = _pressure_gradient_acceleration(field, 5.0, state[:3])
    expected = RHO * params.displaced_volume * (rotation.T @ water)
    assert np.allclose(froude_krylov.wrench(5.0, state)[:3], expected, rtol=1e-3, atol=0)


def test_pitch_and_yaw_moments_are_the_force_times_its_lever_arm():
    # the cylinder with its volume 3 m ahead of the origin; in a beam wave every strip is
    # in phase, so the moments are exactly the force times the lever arm
    lever = 3.0
    _, field = _regular(100.0, BEAM_SEA)
    loads = StripWaveLoads(field, _cylinder(center_x=lever), WATER)
    state = _state(z=8.0)
    for t in _times(field.frequencies[0]):
        wrench = loads.wrench(t, state)
        force = np.linalg.norm(wrench[:3])
        # force down ahead of the origin pitches the bow down (negative M), to starboard
        # turns it to starboard (positive N)
        assert wrench[4] == pytest.approx(-lever * wrench[2], abs=1e-9 * force * lever)
        assert wrench[5] == pytest.approx(lever * wrench[1], abs=1e-9 * force * lever)
        assert wrench[3] == 0.0
        if abs(wrench[2]) > 0.1 * force:
            assert np.sign(wrench[4]) == -np.sign(wrench[2])


def _amplitude(loads: StripWaveLoads, state: np.ndarray, index: int) -> float:
    """Amplitude of a load in a regular wave: from two times a quarter period apart."""
    quarter = 0.5 * math.pi / loads.wave_field.frequencies[0]
    return math.hypot(loads.wrench(1.0, state)[index], loads.wrench(1.0 + quarter, state)[index])


def test_loads_decay_as_exp_of_minus_k_times_depth():
    params = VehicleParams.towing_vehicle()
    _, field = _regular(100.0, HEAD_SEA)
    loads = StripWaveLoads(field, params, WATER)
    k = field.wavenumbers[0]
    shallow, deep = _state(z=5.0), _state(z=15.0)
    for index in (0, 2, 4):  # surge, heave, pitch
        ratio = _amplitude(loads, deep, index) / _amplitude(loads, shallow, index)
        assert ratio == pytest.approx(math.exp(-k * 10.0), rel=1e-10)


def test_series_and_direct_sums_agree_and_the_surface_is_handled():
    params = VehicleParams.towing_vehicle()
    field = WaveField.irregular(IrregularSeaParams(spectrum=TEST_SEA, direction=2.0), WATER)
    loads = StripWaveLoads(field, params, WATER)
    assert loads.uses_series
    rng = np.random.default_rng(5)
    for _ in range(20):
        # fully submerged: the series' domain
        depth = 5.0 + 5.0 * rng.random()
        state = _state(*rng.normal(0.0, 50.0, 2), depth, *rng.normal(0.0, 0.2, 3))
        t = 1000.0 * rng.random()
        series = loads.wrench(t, state, method="series")
        direct = loads.wrench(t, state, method="direct")
        assert np.max(np.abs(series - direct)) <= 1e-12 * np.max(np.abs(direct))
    # clear of the water: nothing; awash: less than fully submerged at the surface
    assert np.array_equal(loads.wrench(3.0, _state(z=-5.0)), np.zeros(6))
    regular = StripWaveLoads(_regular(100.0, HEAD_SEA)[1], params, WATER)
    awash = _amplitude(regular, _state(z=0.0), 2)
    submerged = _amplitude(regular, _state(z=0.6), 2)
    assert 0.3 * submerged < awash < 0.7 * submerged
    with pytest.raises(ValueError, match="method must be"):
        loads.wrench(0.0, _state(), method="exact")
    with pytest.raises(ValueError, match="added_mass_coefficient must be in \\[0, inf\\)"):
        StripWaveLoads(field, params, WATER, added_mass_coefficient=-1.0)


def _calm(field: WaveField) -> WaveField:
    return dataclasses.replace(field, amplitudes=np.zeros_like(field.amplitudes))


def test_calm_sea_gives_an_exactly_zero_wrench_and_elevation():
    field = _calm(WaveField.irregular(IrregularSeaParams(spectrum=TEST_SEA), WATER))
    system = HullWaveLoads(StripWaveLoads(field, VehicleParams.towing_vehicle(), WATER))
    context = system.CreateDefaultContext()
    system.GetInputPort("vehicle_state").FixValue(context, _state(z=3.0, theta=0.1))
    for t in (0.0, 17.3):
        context.SetTime(t)
        assert np.array_equal(system.GetOutputPort("wave_wrench").Eval(context), np.zeros(6))
        assert system.GetOutputPort("elevation").Eval(context)[0] == 0.0


def test_elevation_outputs_are_the_wave_at_the_moving_point():
    _, field = _regular(150.0, 2.2)
    point = EncounteredElevation(field)
    loads = HullWaveLoads(StripWaveLoads(field, VehicleParams.towing_vehicle(), WATER))
    contexts = point.CreateDefaultContext(), loads.CreateDefaultContext()
    state = _state(x=12.0, y=-7.0, z=3.0)
    point.GetInputPort("position").FixValue(contexts[0], state[:3])
    loads.GetInputPort("vehicle_state").FixValue(contexts[1], state)
    k, omega, eps = field.wavenumbers[0], field.frequencies[0], field.phases[0]
    for t in (0.0, 4.1):
        for context in contexts:
            context.SetTime(t)
        along = 12.0 * math.cos(2.2) - 7.0 * math.sin(2.2)
        expected = field.amplitudes[0] * math.cos(omega * t - k * along + eps)
        assert point.GetOutputPort("elevation").Eval(contexts[0])[0] == pytest.approx(expected)
        assert loads.GetOutputPort("elevation").Eval(contexts[1])[0] == pytest.approx(expected)


# ---- the vehicle's wave wrench input ---------------------------------------------------


def _autopilot_run(vehicle, wave_field=None, duration=20.0, connect_zero=False):
    """The towing vehicle from its trim at 2 m/s, 3 m, under its autopilot: state log."""
    builder = DiagramBuilder()
    builder.AddNamedSystem("vehicle", vehicle)
    if wave_field is not None:
        add_hull_wave_loads(builder, vehicle, wave_field)
    elif connect_zero:
        zero = builder.AddSystem(ConstantVectorSource(np.zeros(6)))
        builder.Connect(zero.get_output_port(), vehicle.GetInputPort("wave_wrench"))
    run = add_autopilot_straight_run(builder, vehicle, 2.0, 3.0)
    logger = LogVectorOutput(vehicle.GetOutputPort("state"), builder, 0.1)
    simulator = Simulator(builder.Build())
    context = simulator.get_mutable_context()
    run.set_initial_state(context)
    ResetIntegratorFromFlags(simulator, "runge_kutta3", 0.1)
    simulator.AdvanceTo(duration)
    log = logger.FindLog(context)
    return log.sample_times(), log.data(), run.trim, simulator


def test_zero_wave_wrench_reproduces_the_default_vehicle_bit_for_bit():
    params = VehicleParams.towing_vehicle()
    default = _autopilot_run(MarineVehicle(params, WATER))[1]
    calm = _calm(WaveField.irregular(IrregularSeaParams(spectrum=TEST_SEA), WATER))
    for kwargs in ({}, {"connect_zero": True}, {"wave_field": calm}):
        vehicle = MarineVehicle(params, WATER, wave_wrench_input=True)
        assert np.array_equal(_autopilot_run(vehicle, **kwargs)[1], default), kwargs
    assert not MarineVehicle(params, WATER).HasInputPort("wave_wrench")


@pytest.mark.parametrize("factory", [VehicleParams.towing_vehicle, VehicleParams.towfish])
def test_wave_wrench_is_a_generalized_force_in_the_derivative_and_the_mobility(factory):
    params = factory()
    plain = MarineVehicle(params, WATER)
    vehicle = MarineVehicle(params, WATER, wave_wrench_input=True)
    rng = np.random.default_rng(2)
    inverse_mass = np.linalg.inv(vehicle.mass_matrix)
    r_t = np.asarray(params.tow_point)
    for _ in range(5):
        eta = rng.normal(0.0, [1.0, 1.0, 1.0, 0.3, 0.3, 0.3]) + np.array([0, 0, 20, 0, 0, 0])
        x = np.concatenate([eta, rng.normal(0, 0.5, 6), np.zeros(vehicle.num_actuators)])
        force, current = rng.normal(0, 500, 3), rng.normal(0, 0.3, 3)
        wrench = rng.normal(0, 1000, 6)
        contexts = plain.CreateDefaultContext(), vehicle.CreateDefaultContext()
        for system, context in zip((plain, vehicle), contexts, strict=True):
            context.SetContinuousState(x)
            system.GetInputPort("tow_force").FixValue(context, force)
            system.GetInputPort("current").FixValue(context, current)
        # unconnected: zero; connected to zero: the plain vehicle exactly
        same = plain.EvalTimeDerivatives(contexts[0]).CopyToVector()
        assert np.array_equal(vehicle.EvalTimeDerivatives(contexts[1]).CopyToVector(), same)
        vehicle.GetInputPort("wave_wrench").FixValue(contexts[1], np.zeros(6))
        assert np.array_equal(vehicle.EvalTimeDerivatives(contexts[1]).CopyToVector(), same)
        mobility = plain.GetOutputPort("tow_point_mobility").Eval(contexts[0])
        assert np.array_equal(
            vehicle.GetOutputPort("tow_point_mobility").Eval(contexts[1]), mobility
        )
        vehicle.GetInputPort("wave_wrench").FixValue(contexts[1], wrench)
        change = vehicle.EvalTimeDerivatives(contexts[1]).CopyToVector() - same
        expected = inverse_mass @ wrench
        assert np.allclose(change[6:12], expected, rtol=1e-12, atol=1e-14 * np.abs(expected).max())
        assert np.array_equal(change[:6], np.zeros(6))
        assert np.array_equal(change[12:], np.zeros(vehicle.num_actuators))
        # the tow point's free acceleration gains R (dv' + dw' x r_T); W does not change
        rotation = rotation_matrix(*x[3:6])
        shift = rotation @ (expected[:3] + np.cross(expected[3:], r_t))
        got = vehicle.GetOutputPort("tow_point_mobility").Eval(contexts[1])
        assert np.array_equal(got[:9], mobility[:9])
        assert np.allclose(got[9:] - mobility[9:], shift, rtol=1e-10, atol=1e-12)
        # the AutoDiff instantiation keeps the port and gives the float values
        ad_vehicle = vehicle.ToAutoDiffXd()
        ad_context = ad_vehicle.CreateDefaultContext()
        ad_context.SetContinuousState(InitializeAutoDiff(x).ravel())
        for name, value in (("tow_force", force), ("current", current), ("wave_wrench", wrench)):
            ad_vehicle.GetInputPort(name).FixValue(ad_context, [AutoDiffXd(v) for v in value])
        ad_xdot = ExtractValue(ad_vehicle.EvalTimeDerivatives(ad_context).CopyToVector()).ravel()
        float_xdot = vehicle.EvalTimeDerivatives(contexts[1]).CopyToVector()
        assert np.allclose(ad_xdot, float_xdot, rtol=1e-12, atol=1e-12 * np.abs(float_xdot).max())
        ad_mobility = ExtractValue(
            ad_vehicle.GetOutputPort("tow_point_mobility").Eval(ad_context)
        ).ravel()
        assert np.allclose(ad_mobility, got, rtol=1e-12, atol=1e-15)
    feedthrough = vehicle.HasDirectFeedthrough(
        vehicle.GetInputPort("wave_wrench").get_index(),
        vehicle.GetOutputPort("tow_point_mobility").get_index(),
    )
    assert feedthrough
    for out in ("state", "tow_point_kinematics", "actuator_state"):
        assert not vehicle.HasDirectFeedthrough(
            vehicle.GetInputPort("wave_wrench").get_index(), vehicle.GetOutputPort(out).get_index()
        )


def test_add_hull_wave_loads_needs_the_wave_wrench_input():
    builder = DiagramBuilder()
    vehicle = builder.AddNamedSystem("towing", MarineVehicle(VehicleParams.towing_vehicle()))
    with pytest.raises(ValueError, match="wave_wrench_input=True"):
        add_hull_wave_loads(builder, vehicle, _regular(100.0, HEAD_SEA)[1])


# ---- the towing vehicle in a JONSWAP sea --------------------------------------------------


def test_towing_vehicle_in_a_head_sea_heaves_and_pitches_one_to_two_times_the_load_estimate():
    params = VehicleParams.towing_vehicle()
    field = WaveField.irregular(IrregularSeaParams(spectrum=TEST_SEA, direction=HEAD_SEA), WATER)
    vehicle = MarineVehicle(params, WATER, wave_wrench_input=True)
    times, x, trim, _ = _autopilot_run(vehicle, field, duration=60.0)
    heave, pitch = x[2] - 3.0, x[4] - trim.pitch
    assert np.all(np.isfinite(x))
    assert np.max(np.abs(heave)) < 2.0 and np.max(np.abs(pitch)) < math.radians(20.0)
    settled = times >= 10.0
    heave_std, pitch_std = np.std(heave[settled]), np.std(pitch[settled])
    # the estimate, per component at its encounter frequency w_e = w + k U (head sea):
    # heave, inertia-dominated (submerged, no heave stiffness): rho V (1 + C_a) a w^2
    # e^{-kd} / ((m + m_a) w_e^2); pitch: the first moment of the strips' force,
    # rho (1 + C_a) a w^2 e^{-kd} k sum V_s x_s^2, over |W BG - (I_yy + I_a) w_e^2|;
    # neither holds the autopilot, the lift nor the Munk moment
    a, omega, k = field.amplitudes, field.frequencies, field.wavenumbers
    encounter = omega + k * 2.0
    inertia_force = RHO * 2.0 * a * omega**2 * np.exp(-k * 3.0)
    heave_estimate = math.sqrt(
        0.5
        * np.sum(
            (params.displaced_volume * inertia_force / (vehicle.mass_matrix[2, 2] * encounter**2))
            ** 2
        )
    )
    loads = StripWaveLoads(field, params, WATER)
    second_moment = np.sum(loads.strip_volume * loads.station**2)
    restoring = params.mass * WATER.gravity * params.center_of_mass[2]
    pitch_estimate = math.sqrt(
        0.5
        * np.sum(
            (
                inertia_force
                * k
                * second_moment
                / np.abs(restoring - vehicle.mass_matrix[4, 4] * encounter**2)
            )
            ** 2
        )
    )
    print(
        f"heave std {heave_std:.3f} m (estimate {heave_estimate:.3f}), pitch std "
        f"{math.degrees(pitch_std):.2f} deg (estimate {math.degrees(pitch_estimate):.2f})"
    )
    # measured 0.368 m against 0.261 m and 3.72 deg against 2.23 deg: the autopilot's
    # depth and pitch loops add to the motion near their natural frequencies. The lower
    # bar of 1 refuses loads of half the size (ratios 0.70 and 0.83: the inertia factor
    # 1 + C_a dropped, say)
    assert 1.0 < heave_std / heave_estimate < 2.0
    assert 1.0 < pitch_std / pitch_estimate < 2.5


# ---- identification -------------------------------------------------------------------------


def _run_stand_in(model, sea: IrregularSeaParams, duration: float, warmup: float = 60.0):
    """wave_motion_system(model) driven by EncounteredElevation on x = 2 t, sampled."""
    from pydrake.systems.primitives import TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    from tow_drake.sea.ship_motion import wave_motion_system

    end = warmup + duration
    builder = DiagramBuilder()
    track = builder.AddSystem(
        TrajectorySource(
            PiecewisePolynomial.FirstOrderHold(
                [0.0, end], np.array([[0.0, 2.0 * end], [0, 0], [3, 3]])
            )
        )
    )
    elevation = builder.AddSystem(EncounteredElevation(WaveField.irregular(sea, WATER)))
    response = builder.AddSystem(wave_motion_system(model))
    builder.Connect(track.get_output_port(), elevation.GetInputPort("position"))
    builder.Connect(elevation.GetOutputPort("elevation"), response.get_input_port())
    logger = LogVectorOutput(response.get_output_port(), builder, model.dt)
    simulator = Simulator(builder.Build())
    ResetIntegratorFromFlags(simulator, "runge_kutta5", model.dt)
    simulator.get_mutable_integrator().set_target_accuracy(1e-6)
    simulator.AdvanceTo(end)
    log = logger.FindLog(simulator.get_context())
    return log.data().T[log.sample_times() >= warmup - 1e-9]


BOW_SEA = 0.75 * math.pi  # waves from the north-west, 45 deg on the port bow
RECORD = dict(duration=400.0)


@pytest.mark.slow
def test_identified_wave_response_predicts_another_seed():
    sea = IrregularSeaParams(spectrum=TEST_SEA, direction=BOW_SEA, seed=0)
    model = identify_vehicle_wave_response(sea, orders=range(4, 10), **RECORD)
    assert model.is_stable()
    assert model.info["record_seed"] == 1  # not the sea of the run (seed 0)
    validation = sample_vehicle_wave_record(
        dataclasses.replace(sea, seed=2), sample_period=model.dt, **RECORD
    )
    motion = validation.y_clean - validation.y_clean.mean(axis=0)
    _, fit, _ = compare(model, validation.u, motion)
    print(
        f"order {model.order}, validation fits (heave, roll, pitch) {np.round(fit, 1)} %, "
        f"mean offset {np.round(model.info['mean_offset'], 4)}"
    )
    # measured: heave 71 %, roll 65 %, pitch 75 % (the free fit of feedthrough: 80 % and
    # 76 % in heave and pitch, but not admissible); the linear model is limited by the
    # autopilot's fins reaching their angle and rate limits in this sea (about 90 % at Hs
    # 0.5 m) and by the causal form, here of relative degree two, of a response the bow
    # feels before the origin
    assert fit[0] >= 66.0 and fit[1] >= 55.0 and fit[2] >= 70.0
    # this band (0.57 - 3.98 rad/s) holds the vehicle's roll mode: sqrt(W BG / I_eff) with
    # I_eff = 1 / (M^-1)_44 (rigid body and added inertia), lightly damped (free decays:
    # zeta 0.015 - 0.026 at 2 - 4 deg)
    params = VehicleParams.towing_vehicle()
    vehicle = MarineVehicle(params, WATER)
    roll_inertia = 1.0 / np.linalg.inv(vehicle.mass_matrix)[3, 3]
    roll_frequency = math.sqrt(
        params.mass * WATER.gravity * params.center_of_mass[2] / roll_inertia
    )
    natural, damping, _ = model.damping()
    lightest = int(np.argmin(damping))
    print(
        f"lightest pair {natural[lightest]:.3f} rad/s, zeta {damping[lightest]:.3f}; "
        f"roll sqrt(W BG / I_eff) = {roll_frequency:.3f} rad/s"
    )
    assert natural[lightest] == pytest.approx(roll_frequency, rel=0.02)
    # measured 0.028; the lower bar is the free decays' least damping, above the fit's
    # own floor DAMPING_FLOOR (0.01), so that a pair stuck on the floor fails
    assert 0.015 <= damping[lightest] <= 0.05
    # the stand-in: the elevation met on the calm-water track x = U t, into the model's
    # continuous Drake form (outputs and their rates), started at rest
    stand_in = _run_stand_in(model, dataclasses.replace(sea, seed=2), RECORD["duration"])
    settled = slice(int(60.0 / model.dt), None)
    stand_in_fit = fit_percent(motion[settled], stand_in[settled, :3])
    std_ratio = np.std(stand_in[settled, :3], axis=0) / np.std(motion[settled], axis=0)
    print(f"stand-in fits {np.round(stand_in_fit, 1)} %, std ratios {np.round(std_ratio, 3)}")
    # the vehicle wanders metres off its track over minutes, so the stand-in loses some of
    # the phase, not the size of the heave and pitch (measured: fits 68 % and 72 %, std
    # within 2 %; its roll, driven through sway and yaw, fares worse: fit 48 %, std +5 %)
    assert np.all(np.abs(std_ratio[[0, 2]] - 1.0) < 0.15)
    assert stand_in_fit[0] >= 60.0 and stand_in_fit[2] >= 60.0


# ---- the band-limited fit and the identified stand-in ---------------------------------------


def _two_mode_response(s):
    """H(s) of a known system, 2 outputs: modes 1 rad/s (zeta 0.3) and 2 rad/s (zeta 0.5),
    relative degree two (the s terms of the second output cancel at high frequency)."""
    slow, fast = s * s + 0.6 * s + 1.0, s * s + 2.0 * s + 4.0
    return np.array([1.0 / slow + 2.0 / fast, 0.5 * s / slow - 0.5 * s / fast])


def test_identification_refuses_bad_arguments_before_recording():
    sea = IrregularSeaParams(spectrum=TEST_SEA, direction=BOW_SEA, seed=0)
    # the Tp 8 s sea met at 2 m/s reaches 3.98 rad/s: above half the Nyquist frequency of 0.5 s
    with pytest.raises(ValueError, match=r"sample_period must be at most pi / \(2 omega_max\)"):
        identify_vehicle_wave_response(sea, sample_period=0.5)
    with pytest.raises(ValueError, match=r"orders must be integers in \[2, inf\)"):
        identify_vehicle_wave_response(sea, orders=[1, 2])
    with pytest.raises(ValueError, match=r"damping_floor must be in \(0.0, 1.0\)"):
        identify_vehicle_wave_response(sea, damping_floor=1.0)


def test_band_limited_fit_recovers_a_known_two_mode_system():
    rng = np.random.default_rng(3)
    count = 60
    frequencies = np.sort(rng.uniform(0.5, 3.0, count))
    amplitudes = rng.uniform(0.5, 1.0, count) / math.sqrt(count)
    phases = rng.uniform(0.0, 2.0 * math.pi, count)
    dt = 0.25
    t = np.arange(2400) * dt
    angles = np.outer(frequencies, t) + phases[:, np.newaxis]
    u = amplitudes @ np.cos(angles)
    response = _two_mode_response(1j * frequencies)  # the steady state, component by component
    y = np.column_stack(
        [(amplitudes * np.abs(h)) @ np.cos(angles + np.angle(h)[:, np.newaxis]) for h in response]
    )
    model = fit_band_limited_model(u[:1200], y[:1200], 4, dt, (0.4, 3.2))
    _, fit, _ = compare(model, u[1200:], y[1200:])
    a_c, b_c, c, d_c = model.to_continuous("foh")
    poles = np.linalg.eigvals(a_c)
    natural = np.abs(poles)
    damping = -poles.real / natural
    order = np.argsort(natural)
    print(f"fits {np.round(fit, 2)} %, poles {natural[order]} rad/s, damping {damping[order]}")
    # measured: 1.00002 and 2.0036 rad/s, zeta 0.30001 and 0.4931; the first-order hold's
    # interpolation of the sinusoids between samples is the bias at 2 rad/s
    assert natural[order][::2] == pytest.approx([1.0, 2.0], rel=5e-3)
    assert damping[order][::2] == pytest.approx([0.3, 0.5], rel=3e-2)
    assert np.all(fit >= 98.0)
    probe = np.array([0.7, 1.0, 1.5, 2.0, 2.5])
    modelled = np.array([c @ np.linalg.solve(1j * w * np.eye(4) - a_c, b_c) for w in probe])
    assert np.max(np.abs(modelled[:, :, 0].T / _two_mode_response(1j * probe) - 1.0)) < 0.03
    # relative degree two: neither the outputs nor their rates feed through
    assert np.max(np.abs(d_c)) < 1e-12 and np.max(np.abs(c @ b_c)) < 1e-12
    with pytest.raises(ValueError, match=r"band must satisfy .* pi / \(2 dt\) = 6.283"):
        fit_band_limited_model(u, y, 4, dt, (0.4, 7.0))
    with pytest.raises(ValueError, match=r"order must be an integer in \[2, inf\)"):
        fit_band_limited_model(u, y, 1, dt, (0.4, 3.2))
    with pytest.raises(ValueError, match=r"damping_floor must be in \(0.0, 1.0\)"):
        fit_band_limited_model(u, y, 4, dt, (0.4, 3.2), damping_floor=0.0)


SEAWAY_VEHICLE = dict(
    towing_end="vehicle",
    towing_controller="pd",
    towfish_controller="pd",
    num_elements=10,
    duration=120.0,
)


@pytest.fixture(scope="module")
def seaway_vehicle_runs():
    """``scenarios/seaway_ship.yaml`` towed by the vehicle: simulated, and its stand-in."""
    from pathlib import Path

    from tow_drake import Scenario, simulate

    path = Path(__file__).resolve().parents[1] / "scenarios" / "seaway_ship.yaml"
    base = dataclasses.replace(Scenario.from_yaml(path), **SEAWAY_VEHICLE)
    runs = {}
    for response in ("true", "identified"):
        scenario = dataclasses.replace(base, wave_response=response)
        runs[response] = simulate(scenario, progress=False)  # the stand-in identifies first
    return runs


def test_identified_stand_in_is_physically_admissible(seaway_vehicle_runs):
    run = seaway_vehicle_runs["identified"]
    model = run.system.ship.motion_model
    sea = dataclasses.replace(run.scenario.sea, seed=model.info["record_seed"])
    # the encountered band: each component of the record's sea as met heading north at U
    field = WaveField.irregular(sea, run.scenario.water)
    met = np.abs(
        field.frequencies - field.wavenumbers * run.scenario.tow_speed * math.cos(sea.direction)
    )
    a_c, b_c, c, d_c = model.to_continuous("foh")
    poles = np.linalg.eigvals(a_c)
    natural, damping = np.abs(poles), -poles.real / np.abs(poles)
    order = np.argsort(natural)
    print(
        f"order {model.order}, dt {model.dt} s, band {met.min():.3f} - {met.max():.3f} rad/s, "
        f"validation fits (heave, roll, pitch) {np.round(model.info['validation_fit_percent'], 1)} "
        f"%, by order { ({k: round(v, 1) for k, v in model.info['order_fits'].items()}) }\n"
        f"continuous poles {np.round(natural[order], 3)} rad/s, damping "
        f"{np.round(damping[order], 3)}"
    )
    # every pole damped above the floor (0.01: under the vehicle's roll damping at sea
    # amplitudes, its least damped mode; the free fit had 1e-4) and inside the excited band,
    # far below the Nyquist frequency
    assert DAMPING_FLOOR == 0.01 and np.all(damping >= DAMPING_FLOOR * (1.0 - 1e-9))
    assert np.all(natural <= met.max() * (1.0 + 1e-9)) and np.all(natural >= met.min() * (1 - 1e-9))
    assert met.max() <= 0.5 * math.pi / model.dt
    # strictly proper with relative degree two: no feedthrough to the motion or its rate
    assert np.max(np.abs(d_c)) < 1e-6 and np.max(np.abs(c @ b_c)) < 1e-6
    # measured: heave 77 %, roll 69 %, pitch 79 % on the second half of the record
    fits = model.info["validation_fit_percent"]
    assert fits[0] >= 70.0 and fits[1] >= 60.0 and fits[2] >= 70.0
    # the Diagram's rates integrate to its outputs (what the cable's end is given): Simpson's
    # rule over two log periods h, within 4 % for a component at 3 rad/s (omega h = 1.5)
    log = run.logs["ship_motion"]
    times, motion = log.sample_times(), log.data()
    step = times[1] - times[0]
    settled = slice(int(20.0 / step), None)
    for index in range(3):
        change = motion[index, 2:] - motion[index, :-2]
        rate = motion[3 + index]
        integral = step / 3.0 * (rate[:-2] + 4.0 * rate[1:-1] + rate[2:])
        assert fit_percent(change[settled], integral[settled]) >= 95.0


def test_stand_in_towed_system_runs_and_heaves_as_the_simulated_vehicle(seaway_vehicle_runs):
    true_run, stand_in = seaway_vehicle_runs["true"], seaway_vehicle_runs["identified"]
    times = true_run.logs["tow_point"].sample_times()
    assert np.array_equal(stand_in.logs["tow_point"].sample_times(), times)
    vehicle = true_run.logs["tow_point"].data()
    model = stand_in.logs["tow_point"].data()
    assert np.all(np.isfinite(model)) and np.all(np.isfinite(stand_in.logs["tension"].data()))
    settled = times >= 20.0  # the vehicle's start from its calm-water trim
    heave = vehicle[2, settled] - vehicle[2, settled].mean()
    heave_model = model[2, settled] - model[2, settled].mean()
    ratio = np.std(heave_model) / np.std(heave)
    fit = fit_percent(heave, heave_model)
    rtf = {name: run.scenario.duration / run.wall_time for name, run in seaway_vehicle_runs.items()}
    print(
        f"tow-point heave std: vehicle {np.std(heave):.3f} m, stand-in "
        f"{np.std(heave_model):.3f} m (ratio {ratio:.3f}), fit {fit:.1f} %; vertical speed "
        f"max {np.abs(vehicle[5]).max():.2f} and {np.abs(model[5]).max():.2f} m/s; "
        f"real-time factors {rtf}"
    )
    # measured: 0.600 m and 0.654 m (ratio 1.09), fit 51 %: the stand-in keeps the size of
    # the tow point's heave; the vehicle's wander off the calm-water track and the cable's
    # pull (the model is identified without it) take part of the phase
    assert 0.8 < ratio < 1.25
    assert fit >= 35.0
    # from rest in a running sea the stand-in's tow point starts without a jump in velocity
    assert abs(model[5, 0]) < 1e-6
    assert np.abs(model[5]).max() < 1.5 * np.abs(vehicle[5]).max()

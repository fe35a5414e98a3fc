"""Tests of the wave kinematics, the JONSWAP spectrum and the wave-load sources."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from tow_drake.params import load_params
from tow_drake.sea.ship_in_waves import add_heave_roll_pitch_in_waves, add_roll_in_waves
from tow_drake.sea.ship_roll import (
    ShipParams,
    heave_roll_pitch_state_space,
    linear_state_space,
    roll_coefficients,
)
from tow_drake.sea.ship_wave_loads import WaveLoads
from tow_drake.sea.waves import (
    FREQUENCY_SPACINGS,
    IrregularSeaParams,
    JonswapParams,
    RegularWaveParams,
    WaveElevationSource,
    WaveField,
    deep_water_frequency,
    deep_water_wavenumber,
    jonswap_spectrum,
    spectral_moment,
)

GRAVITY = 9.81  # m/s^2


def test_thesis_table_1_regular_wave():
    wave = RegularWaveParams()
    assert wave.amplitude == 2.75
    assert wave.wavenumber == pytest.approx(2 * math.pi / 288.0, rel=1e-12)
    assert wave.frequency() == pytest.approx(0.4626, abs=5e-5)  # Table 1: 0.4626 rad/s
    assert wave.phase_speed() == pytest.approx(21.2051, abs=5e-4)  # Table 1: 21.2051 m/s
    # deep water: c = g / omega = omega / k
    assert wave.phase_speed() == pytest.approx(GRAVITY / wave.frequency(), rel=1e-12)


@pytest.mark.parametrize("period", [4.0, 13.58, 25.0], ids=["short", "thesis", "swell"])
def test_dispersion_round_trip(period):
    omega = 2 * math.pi / period
    k = deep_water_wavenumber(omega)
    assert deep_water_frequency(k) == pytest.approx(omega, rel=1e-14)
    wave = RegularWaveParams.from_period(2.0, period)
    assert wave.period() == pytest.approx(period, rel=1e-12)
    # wavelength g T^2 / (2 pi) (deep-water rule of thumb 1.56 T^2)
    assert wave.wavelength == pytest.approx(1.5613 * period**2, rel=1e-4)


@pytest.mark.parametrize(
    ("gamma", "variance_tolerance"),
    [(1.0, 0.01), (2.0, 0.01), (3.3, 0.01), (5.0, 0.01), (7.0, 0.02)],
    ids=["PM", "2", "3.3", "5", "7_DNV_normalisation_limit"],
)
def test_jonswap_variance_and_peak(gamma, variance_tolerance):
    params = JonswapParams(significant_height=4.0, peak_period=10.0, peak_enhancement=gamma)
    m0 = spectral_moment(params)
    assert m0 == pytest.approx(4.0**2 / 16.0, rel=variance_tolerance)
    assert 4.0 * math.sqrt(m0) == pytest.approx(4.0, rel=variance_tolerance / 2)
    omega = np.linspace(0.3, 1.5, 120_001)
    peak = omega[np.argmax(jonswap_spectrum(omega, params))]
    assert peak == pytest.approx(params.peak_frequency, abs=2e-5)


def test_jonswap_peak_value_against_formula():
    params = JonswapParams()
    omega_p = params.peak_frequency
    # at the peak: A_gamma gamma (5/16) Hs^2 / omega_p exp(-5/4)
    expected = (1 - 0.287 * math.log(3.3)) * 3.3 * 5 / 16 * 5.5**2 / omega_p * math.exp(-1.25)
    assert jonswap_spectrum(omega_p, params) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("spacing", FREQUENCY_SPACINGS)
def test_synthesised_sea_variance_matches_m0(spacing):
    params = IrregularSeaParams(num_components=200, frequency_spacing=spacing)
    field = WaveField.irregular(params)
    omega_p = params.spectrum.peak_frequency
    band_m0 = spectral_moment(params.spectrum, band=(0.5 * omega_p, 4.0 * omega_p))
    assert field.variance == pytest.approx(band_m0, rel=2e-3)
    assert band_m0 == pytest.approx(5.5**2 / 16, rel=0.01)
    # time variance over an ensemble of seeds, each record within the valid length
    record = min(1800.0, field.record_length_limit)
    times = np.arange(0.0, record, 1.0)
    seeds = range(12)
    variances = [
        np.var(
            WaveField.irregular(
                IrregularSeaParams(num_components=200, frequency_spacing=spacing, seed=s)
            ).elevation(times)
        )
        for s in seeds
    ]
    # sampling error of a Gaussian sea's time variance: (2 pi / T) int S^2 d omega
    from scipy.integrate import quad

    integral, _ = quad(lambda w: jonswap_spectrum(w, params.spectrum) ** 2, 0.1, 5.0, limit=200)
    standard_error = math.sqrt(2 * math.pi * integral / record / len(seeds))
    assert abs(np.mean(variances) - band_m0) < 3.0 * standard_error
    # Hs from 4 sqrt(m0) of the synthesised record
    assert 4.0 * math.sqrt(np.mean(variances)) == pytest.approx(5.5, rel=0.05)


def test_record_length_limit():
    equal = WaveField.irregular(IrregularSeaParams(frequency_spacing="equal_spacing"))
    spacing = equal.bin_widths[0]
    assert equal.record_length_limit == pytest.approx(2 * math.pi / spacing)
    # equal spacing repeats exactly after the limit
    t = np.array([100.0, 350.0])
    np.testing.assert_allclose(
        equal.elevation(t + equal.record_length_limit), equal.elevation(t), atol=1e-9
    )
    area = WaveField.irregular(IrregularSeaParams())
    assert area.record_length_limit > 3 * 3600.0


def test_phases_are_seeded():
    a = WaveField.irregular(IrregularSeaParams(seed=3))
    b = WaveField.irregular(IrregularSeaParams(seed=3))
    c = WaveField.irregular(IrregularSeaParams(seed=4))
    np.testing.assert_array_equal(a.phases, b.phases)
    assert not np.allclose(a.phases, c.phases)


def test_beam_sea_roll_moment_is_effective_slope_moment():
    wave = RegularWaveParams()
    loads = WaveLoads(WaveField.regular(wave))
    ship = ShipParams()
    omega = wave.frequency()
    times = np.linspace(0.0, 2 * math.pi / omega, 401)
    expected = (
        -84_901_300.0
        * GRAVITY
        * 9.4
        * ship.wave_slope_coefficient_value()
        * wave.wavenumber
        * wave.amplitude
        * np.sin(omega * times)
    )
    np.testing.assert_allclose(loads.roll_moment(times), expected, rtol=1e-12, atol=1e-3)
    # beam sea: no pitch moment; heave force is Froude-Krylov on the waterplane
    assert np.max(np.abs(loads.loads(times)[:, 2])) < 1e-6 * np.max(np.abs(expected))


def test_heave_force_long_wave_limit_is_hydrostatic():
    # a very long wave lifts the ship as a hydrostatic level change: F = -rho g Awp zeta
    wave = RegularWaveParams(height=1.0, wavelength=1.0e6)
    loads = WaveLoads(WaveField.regular(wave))
    ship = ShipParams()
    heave = loads.loads(np.array([0.0]))[0, 0]
    assert heave == pytest.approx(-1025.0 * GRAVITY * ship.waterplane_area() * 0.5, rel=1e-3)


def test_head_sea_pitch_moment_long_wave_limit():
    # head sea: the first moment of a slowly varying surface, rho g B int x zeta dx;
    # at eps = pi/2, zeta(x) ~ a k x cos(mu) for small k, so M5 -> rho g B a k cos(mu) L_w^3/12
    k = 2 * math.pi / 1.0e5
    wave = RegularWaveParams(
        height=2.0, wavelength=2 * math.pi / k, direction=math.pi, phase=math.pi / 2
    )
    loads = WaveLoads(WaveField.regular(wave))
    ship = ShipParams()
    length = ship.waterplane_coefficient_value() * ship.length
    expected = 1025.0 * GRAVITY * ship.breadth * 1.0 * k * math.cos(math.pi) * length**3 / 12
    assert loads.loads(np.array([0.0]))[0, 2] == pytest.approx(expected, rel=1e-3)


def test_elevation_source_matches_field():
    field = WaveField.irregular(IrregularSeaParams(num_components=50))
    builder = DiagramBuilder()
    source = builder.AddSystem(WaveElevationSource(field, (10.0, -5.0)))
    logger = LogVectorOutput(source.GetOutputPort("elevation"), builder, 0.5)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(20.0)
    log = logger.FindLog(simulator.get_context())
    np.testing.assert_allclose(
        log.data()[0], field.elevation(log.sample_times(), 10.0, -5.0), atol=1e-12
    )


def test_regular_wave_drives_roll_to_analytic_amplitude():
    # Diagram: WaveLoadSource -> ShipRoll; steady amplitude vs |H(i omega)| M_a
    wave = RegularWaveParams()
    omega = wave.frequency()
    builder = DiagramBuilder()
    source_system, rolls = add_roll_in_waves(builder, WaveLoads(WaveField.regular(wave)))
    roll = rolls["linear"]
    logger = LogVectorOutput(roll.GetOutputPort("roll_angle"), builder, 0.5)
    simulator = Simulator(builder.Build())
    ResetIntegratorFromFlags(simulator, "runge_kutta5", 0.5)
    simulator.get_mutable_integrator().set_target_accuracy(1e-8)
    c = roll_coefficients()
    settle = 9.0 / (c.damping_ratio * c.natural_frequency)
    simulator.AdvanceTo(settle + 2 * 2 * math.pi / omega)
    log = logger.FindLog(simulator.get_context())
    steady = log.sample_times() > settle
    # amplitude of the least-squares sinusoid at omega through the steady samples
    basis = np.column_stack(
        [np.cos(omega * log.sample_times()[steady]), np.sin(omega * log.sample_times()[steady])]
    )
    fit, *_ = np.linalg.lstsq(basis, log.data()[0][steady], rcond=None)
    measured = np.hypot(*fit)
    moment_amplitude = abs(source_system.wave_loads.sin_coefficients[1, 0]) * wave.amplitude
    # closed form |phi / F| = 1 / |C - (I + J) omega^2 + i N1 omega|
    expected = moment_amplitude / abs(
        c.restoring - c.total_inertia * omega**2 + 1j * c.linear_damping * omega
    )
    assert measured == pytest.approx(expected, rel=5e-4)


def test_yaml_loading():
    params = load_params(
        IrregularSeaParams,
        data="{spectrum: {significant_height: 3.0, peak_period: 9.0}, seed: 7}",
    )
    assert params.spectrum.significant_height == 3.0
    assert params.spectrum.peak_enhancement == 3.3
    assert params.seed == 7
    with pytest.raises(ValueError, match="significant_height"):
        load_params(IrregularSeaParams, data="{spectrum: {significant_height: -3.0}}")
    wave = load_params(RegularWaveParams, data="{height: 2.0}")
    assert wave.wavelength == 288.0


BAD_INPUTS = {
    "hs_negative": (JonswapParams, {"significant_height": -1.0}, "significant_height"),
    "tp_zero": (JonswapParams, {"peak_period": 0.0}, "peak_period"),
    "tp_nan": (JonswapParams, {"peak_period": float("nan")}, "peak_period"),
    "gamma_below_1": (JonswapParams, {"peak_enhancement": 0.9}, "peak_enhancement"),
    "height_nan": (RegularWaveParams, {"height": float("nan")}, "height"),
    "wavelength_negative": (RegularWaveParams, {"wavelength": -288.0}, "wavelength"),
    "no_components": (IrregularSeaParams, {"num_components": 0}, "num_components"),
    "bad_spacing": (IrregularSeaParams, {"frequency_spacing": "random"}, "frequency_spacing"),
    "band_inverted": (IrregularSeaParams, {"max_frequency_ratio": 0.4}, "max_frequency_ratio"),
}


@pytest.mark.parametrize(("schema", "kwargs", "name"), BAD_INPUTS.values(), ids=BAD_INPUTS)
def test_bad_input_raises(schema, kwargs, name):
    with pytest.raises(ValueError, match=name):
        schema(**kwargs)


def test_oblique_wave_keeps_heave_roll_pitch_on_analytic_steady_orbit():
    # start on the steady periodic orbit X = (i omega - A)^-1 B P of the linear model; a
    # correct model and load source stay on it: x(t) = Re(X exp(i omega t))
    wave = RegularWaveParams(height=4.0, wavelength=200.0, direction=3 * math.pi / 4)
    omega = wave.frequency()
    loads = WaveLoads(WaveField.regular(wave))
    phasor = wave.amplitude * (loads.cos_coefficients[:, 0] - 1j * loads.sin_coefficients[:, 0])
    phasor = phasor * np.exp(1j * wave.phase)
    assert np.all(np.abs(phasor) > 0.0)  # oblique sea: all three loads act
    a, b, c, _ = heave_roll_pitch_state_space()
    steady = np.linalg.solve(1j * omega * np.eye(6) - a, b @ phasor)
    builder = DiagramBuilder()
    ship = add_heave_roll_pitch_in_waves(builder, WaveLoads(WaveField.regular(wave))).ship
    logger = LogVectorOutput(ship.GetOutputPort("motion"), builder, 0.25)
    simulator = Simulator(builder.Build())
    simulator.get_mutable_context().SetContinuousState(steady.real)
    simulator.get_mutable_integrator().set_target_accuracy(1e-9)
    simulator.AdvanceTo(2 * 2 * math.pi / omega)
    log = logger.FindLog(simulator.get_context())
    expected = (c @ np.outer(steady, np.exp(1j * omega * log.sample_times()))).real
    amplitude = np.abs(c @ steady)
    # heave (m), roll (rad), pitch (rad): error below 1e-5 of each amplitude
    for channel in range(3):
        error = np.max(np.abs(log.data()[channel] - expected[channel]))
        assert error < 1e-5 * amplitude[channel], channel


def test_jonswap_sea_drives_roll_on_analytic_superposition():
    # linear roll under 300 components, started on the steady orbit: phi(t) equals the sum
    # over components of Re(H(i omega_i) P_i exp(i omega_i t)), H the analytic response
    field = WaveField.irregular(IrregularSeaParams(seed=5))
    loads = WaveLoads(field)
    phasors = field.amplitudes * (loads.cos_coefficients[1] - 1j * loads.sin_coefficients[1])
    phasors = phasors * np.exp(1j * field.phases)
    a, b, c, _ = linear_state_space()
    states = np.stack(
        [
            np.linalg.solve(1j * w * np.eye(2) - a, b[:, 0] * p)
            for w, p in zip(field.frequencies, phasors, strict=True)
        ],
        axis=1,
    )  # (2, n)
    builder = DiagramBuilder()
    roll = add_roll_in_waves(builder, WaveLoads(field)).rolls["linear"]
    logger = LogVectorOutput(roll.GetOutputPort("roll_angle"), builder, 0.5)
    simulator = Simulator(builder.Build())
    simulator.get_mutable_context().SetContinuousState(states.sum(axis=1).real)
    ResetIntegratorFromFlags(simulator, "runge_kutta5", 0.5)
    simulator.get_mutable_integrator().set_target_accuracy(1e-9)
    simulator.AdvanceTo(300.0)
    log = logger.FindLog(simulator.get_context())
    expected = (c[0] @ states @ np.exp(1j * np.outer(field.frequencies, log.sample_times()))).real
    roll_std = np.std(expected)
    assert math.radians(3.0) < roll_std < math.radians(20.0)  # a realistic beam-sea roll
    assert np.max(np.abs(log.data()[0] - expected)) < 1e-6 * roll_std


def test_single_load_rows_equal_the_load_vector():
    field = WaveField.irregular(IrregularSeaParams(num_components=40, direction=2.0))
    loads = WaveLoads(field)
    times = np.linspace(0.0, 100.0, 51)
    all_loads = loads.loads(times)
    for index in range(3):
        np.testing.assert_allclose(loads.load(times, index), all_loads[:, index], rtol=1e-13)
    assert loads.load(3.0, 1) == pytest.approx(loads.loads(3.0)[1], rel=1e-13)


@pytest.mark.parametrize("spacing", ["equal_area", "equal_spacing"])
def test_a_calm_sea_has_the_components_of_a_sea_and_no_amplitude(spacing):
    def field(height):
        spectrum = JonswapParams(significant_height=height, peak_period=10.0)
        return WaveField.irregular(
            IrregularSeaParams(spectrum=spectrum, frequency_spacing=spacing, seed=3)
        )

    calm, sea = field(0.0), field(1.0)
    assert not np.any(calm.amplitudes) and calm.variance == 0.0
    np.testing.assert_array_equal(calm.frequencies, sea.frequencies)
    np.testing.assert_array_equal(calm.phases, sea.phases)
    assert not np.any(calm.elevation(np.linspace(0.0, 100.0, 11)))

"""Spectra, statistics and the spectral-consistency check of the seaway (tow_drake.sea.spectra).

(i) The Welch estimate of a synthesised JONSWAP elevation integrates to the field's
variance and follows ``jonswap_spectrum`` within its chi-square band over the energetic
band. (ii) A linear chain in one Drake Diagram -- wave loads, the LNG carrier's true
heave-roll-pitch model, the vertical motion of a stern tow point, the linearised towed
system -- simulated by Drake: the towfish depth's Welch spectrum against
S_zeta |RAO_z|^2 |H_tow|^2, its variance against the spectrum's, and its time series
against the superposition of the components' steady responses. (iii) Tension statistics
of a hand-made signal with known answers. Besides: the RAO's quasi-static and resonant
limits against hydrostatics, and the lever-arm gain against :class:`TowPoint`.
"""

import math

import numpy as np
import pytest
from conftest import straight_tow_scenario
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, MatrixGain
from scipy.integrate import quad

from tow_drake.scenarios import linearize_tow_system, steady_tow_system
from tow_drake.sea import ShipHeaveRollPitch, ShipParams, TowPoint
from tow_drake.sea.ship_motion import ShipTowPoint
from tow_drake.sea.ship_roll import roll_coefficients
from tow_drake.sea.ship_wave_loads import WaveLoads, WaveLoadSource
from tow_drake.sea.spectra import (
    energetic_band,
    estimate_spectrum,
    lever_arm_vertical_gain,
    point_vertical_rao,
    response_spectrum,
    ship_motion_rao,
    state_space_frequency_response,
    steady_state_response,
    tension_statistics,
    variance_standard_error,
)
from tow_drake.sea.waves import (
    IrregularSeaParams,
    JonswapParams,
    WaveField,
    deep_water_wavenumber,
    jonswap_spectrum,
)

FAMILY_CONFIDENCE = 0.95  # every bin of the band inside at once (Bonferroni over the bins)
ENERGETIC_FRACTION = 0.1  # the energetic band: where the expected spectrum >= 10 % of its peak
VARIANCE_SIGMAS = 3.0  # sample variance against the spectrum's: within 3 standard errors
PARSEVAL_RTOL = 0.01  # the estimate's integral against the record's own variance
M0_RTOL = 0.005  # jonswap_spectrum's integral against Hs^2 / 16 (DNV's A_gamma: 0.24 %)

ELEVATION_SAMPLE_PERIOD = 0.5  # (s) Nyquist 6.3 rad/s, the sea has nothing above 2.1

SEA_DIRECTION = 5.0 * math.pi / 8.0  # waves from the port bow quarter: heave, roll, pitch
STERN_LEVER_ARM = (-138.0, 10.0, -15.0)  # (m) stern of the 276 m hull, 10 m to starboard
CHAIN_STEP = 0.5  # (s) fixed Radau IIA step (the cable is stiff: fastest mode 427 rad/s)
CHAIN_LOG_PERIOD = 0.5  # (s)
FADE_IN = 300.0  # (s) start-up transient discarded (below 1e-3 of the std by then)
RECORD = 3000.0  # (s) kept record, within the field's record_length_limit (11,195 s)
CHAIN_SEGMENT = 300.0  # (s) resolution 0.021 rad/s, a twelfth of the output's energetic band
SUPERPOSITION_RTOL = 0.01  # rms(simulated - superposed) / std, and their variances


def _bins_inside(estimate, expected, band):
    """Bins in ``band``, the Bonferroni ratio band over them, and the ratios S_hat / S."""
    low, high = band
    inside = (estimate.frequency >= low) & (estimate.frequency <= high)
    count = int(np.count_nonzero(inside))
    ratio_low, ratio_high = estimate.ratio_band(1.0 - (1.0 - FAMILY_CONFIDENCE) / count)
    ratios = estimate.density[inside] / expected[inside]
    return ratios, (ratio_low, ratio_high)


# ---- (i) the JONSWAP elevation --------------------------------------------------------


def test_welch_estimate_of_a_jonswap_elevation_matches_the_spectrum():
    sea = JonswapParams()
    # the convention: one-sided over omega (m^2 s/rad), m0 = Hs^2 / 16
    m0, _ = quad(lambda w: jonswap_spectrum(w, sea), 0.0, 20.0, points=[sea.peak_frequency])
    assert m0 == pytest.approx(sea.significant_height**2 / 16.0, rel=M0_RTOL)

    field = WaveField.irregular(IrregularSeaParams(spectrum=sea))
    duration = field.record_length_limit  # 11,195 s
    time = np.arange(0.0, duration, ELEVATION_SAMPLE_PERIOD)
    elevation = field.elevation(time)
    estimate = estimate_spectrum(elevation, ELEVATION_SAMPLE_PERIOD)  # 600 s segments

    assert estimate.num_segments == 36
    assert estimate.variance == pytest.approx(np.var(elevation), rel=PARSEVAL_RTOL)
    grid = np.linspace(0.01, 5.0, 20_000)
    standard_error = variance_standard_error(grid, jonswap_spectrum(grid, sea), duration)
    assert abs(estimate.variance - field.variance) <= VARIANCE_SIGMAS * standard_error

    expected = jonswap_spectrum(estimate.frequency, sea)
    band = energetic_band(estimate.frequency, expected, ENERGETIC_FRACTION)
    ratios, (low, high) = _bins_inside(estimate, expected, band)
    assert ratios.size >= 30
    assert np.all((ratios >= low) & (ratios <= high)), (ratios.min(), ratios.max(), low, high)


# ---- (ii) the linear chain in a Drake Diagram -----------------------------------------


@pytest.fixture(scope="module")
def chain():
    """WaveLoadSource -> ShipHeaveRollPitch -> stern heave -> linearised tow, simulated."""
    scenario = straight_tow_scenario(towing_end="track", num_elements=10, cable_time_step=0.1)
    _, system, context = steady_tow_system(scenario)
    tow = linearize_tow_system(
        system, context, inputs=["towing_depth_command"], outputs=["towfish_depth"]
    ).without_neutral_modes()
    field = WaveField.irregular(IrregularSeaParams(direction=SEA_DIRECTION))
    assert FADE_IN + RECORD <= field.record_length_limit

    x, y, _ = STERN_LEVER_ARM
    builder = DiagramBuilder()
    loads = builder.AddNamedSystem("wave_loads", WaveLoadSource(WaveLoads(field)))
    ship = builder.AddNamedSystem("ship", ShipHeaveRollPitch())
    # small rotations: the tow point's z moves by heave + y phi - x theta (NED, +down)
    stern = builder.AddNamedSystem("stern_heave", MatrixGain(np.array([[1.0, y, -x]])))
    towed = builder.AddNamedSystem("towed_system", tow.to_drake())
    builder.Connect(loads.GetOutputPort("wave_loads"), ship.GetInputPort("wave_loads"))
    builder.Connect(ship.GetOutputPort("motion"), stern.get_input_port())
    builder.Connect(stern.get_output_port(), towed.get_input_port())
    logger = LogVectorOutput(towed.get_output_port(), builder, CHAIN_LOG_PERIOD)
    diagram = builder.Build()

    simulator = Simulator(diagram)
    ResetIntegratorFromFlags(simulator, "radau3", CHAIN_STEP)
    simulator.get_mutable_integrator().set_fixed_step_mode(True)
    simulator.AdvanceTo(FADE_IN + RECORD)
    log = logger.FindLog(simulator.get_context())
    kept = log.sample_times() >= FADE_IN
    time = log.sample_times()[kept]
    depth = log.data()[0][kept]

    def tow_response(omega):
        return state_space_frequency_response(tow.A, tow.B, tow.C, tow.D, omega)[:, 0, 0]

    def chain_response(omega):
        rao_z = point_vertical_rao(ship_motion_rao(omega, SEA_DIRECTION), STERN_LEVER_ARM)
        return rao_z * tow_response(omega)

    return {
        "field": field,
        "time": time,
        "depth": depth,
        "chain_response": chain_response,
        "tow_states": tow.num_states,
    }


def test_towfish_depth_spectrum_is_the_sea_through_the_rao_and_the_tow(chain):
    estimate = estimate_spectrum(chain["depth"], CHAIN_LOG_PERIOD, segment_duration=CHAIN_SEGMENT)
    sea = IrregularSeaParams().spectrum
    omega = np.maximum(estimate.frequency, 1e-6)
    expected = response_spectrum(omega, lambda w: jonswap_spectrum(w, sea), chain["chain_response"])
    band = energetic_band(estimate.frequency, expected, ENERGETIC_FRACTION)
    ratios, (low, high) = _bins_inside(estimate, expected, band)
    assert ratios.size >= 10
    assert np.all((ratios >= low) & (ratios <= high)), (ratios.min(), ratios.max(), low, high)

    grid = np.linspace(0.2, 2.5, 4000)
    expected_fine = response_spectrum(
        grid, lambda w: jonswap_spectrum(w, sea), chain["chain_response"]
    )
    variance = float(np.trapezoid(expected_fine, grid))
    standard_error = variance_standard_error(grid, expected_fine, RECORD)
    assert abs(estimate.variance - variance) <= VARIANCE_SIGMAS * standard_error


def test_towfish_depth_is_the_superposition_of_the_components_steady_responses(chain):
    superposed = steady_state_response(chain["field"], chain["chain_response"], chain["time"])
    simulated = chain["depth"] - np.mean(chain["depth"])
    scale = np.std(superposed)
    assert np.sqrt(np.mean((simulated - superposed) ** 2)) <= SUPERPOSITION_RTOL * scale
    assert np.var(simulated) == pytest.approx(np.var(superposed), rel=SUPERPOSITION_RTOL)


# ---- (iii) tension statistics ---------------------------------------------------------


def test_tension_statistics_of_a_sine_with_two_slack_dips():
    mean, amplitude, period, threshold = 1000.0, 400.0, 10.0, 700.0
    time = np.linspace(0.0, 2.0 * period, 20_001)  # two whole periods, 1 ms samples
    tension = mean + amplitude * np.sin(2.0 * math.pi * time / period)
    statistics = tension_statistics(time, tension, slack_threshold=threshold)
    assert statistics.mean == pytest.approx(mean, rel=1e-9)
    assert statistics.std == pytest.approx(amplitude / math.sqrt(2.0), rel=1e-6)
    assert statistics.maximum == pytest.approx(mean + amplitude, rel=1e-9)
    assert statistics.minimum == pytest.approx(mean - amplitude, rel=1e-9)
    # below 700 N while sin < -3/4: (pi - 2 asin(3/4)) / omega per period, once a period
    depth = (mean - threshold) / amplitude
    per_dip = (math.pi - 2.0 * math.asin(depth)) * period / (2.0 * math.pi)
    assert statistics.slack_events == 2
    assert statistics.slack_time == pytest.approx(2.0 * per_dip, rel=1e-6)


def test_a_record_starting_slack_counts_one_event_and_crossings_interpolate():
    statistics = tension_statistics([0, 1, 2, 3, 4], [-1.0, -1.0, 1.0, -1.0, 1.0])
    assert statistics.slack_events == 2
    assert statistics.slack_time == pytest.approx(1.0 + 0.5 + 0.5 + 0.5)


def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="segment_duration"):
        estimate_spectrum(np.zeros(100), 0.5, segment_duration=100.0)
    with pytest.raises(ValueError, match="strictly increasing"):
        tension_statistics([0.0, 1.0, 1.0], [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="lever_arm"):
        lever_arm_vertical_gain((1.0, 2.0))


# ---- the RAO against hydrostatics, the lever arm against TowPoint ----------------------


def test_rao_quasi_static_limits_follow_the_surface():
    """At omega -> 0 the ship heaves with the surface and rolls with r times its beam slope."""
    ship = ShipParams()
    omega = np.array([1e-3])  # omega / omega_n < 2e-3 for all three modes
    k = float(deep_water_wavenumber(omega)[0])
    heave, roll, _ = ship_motion_rao(omega, math.pi / 2.0, ship)[0]
    assert heave == pytest.approx(-1.0, abs=1e-3)  # z +down: the crest lifts the ship
    # zeta = a cos(omega t - k y + eps): d zeta / d y = a k sin(psi), phasor -j k; the ship
    # lies in r times that slope with its starboard side up: phi = -r d zeta / d y
    assert roll == pytest.approx(1j * ship.wave_slope_coefficient_value() * k, rel=1e-3)
    # head sea (mu = pi): bow up where the surface rises toward the bow
    pitch = ship_motion_rao(omega, math.pi, ship)[0, 2]
    slope = -1j * k * math.cos(math.pi)  # phasor of d zeta / d x at the centre
    ratio = pitch / slope
    assert abs(ratio.imag) <= 1e-3 * abs(ratio) and ratio.real > 0.0


def test_roll_rao_at_resonance_in_beam_sea_is_the_slope_over_twice_the_damping_ratio():
    ship = ShipParams()
    coefficients = roll_coefficients(ship)
    omega_n = coefficients.natural_frequency
    k = float(deep_water_wavenumber(omega_n))
    roll = ship_motion_rao([omega_n], math.pi / 2.0, ship)[0, 1]
    expected = ship.wave_slope_coefficient_value() * k / (2.0 * coefficients.damping_ratio)
    assert abs(roll) == pytest.approx(expected, rel=1e-9)


def test_lever_arm_gain_matches_the_tow_point_kinematics_in_heave_roll_and_pitch():
    lever_arm = np.array(STERN_LEVER_ARM)
    tow_point = TowPoint(lever_arm=lever_arm, roll_axis_point=(0.0, 0.0, 0.0))
    context = tow_point.CreateDefaultContext()
    step = 1e-6

    def depth(roll):
        tow_point.get_input_port().FixValue(context, [roll, 0.0])
        return tow_point.get_output_port().Eval(context)[2]

    gain = lever_arm_vertical_gain(lever_arm)
    assert (depth(step) - depth(-step)) / (2.0 * step) == pytest.approx(gain[1], rel=1e-6)
    # heave, roll and pitch against the ship's tow point on its lever arm, a second model
    ship_point = ShipTowPoint(lever_arm)
    ship_context = ship_point.CreateDefaultContext()
    ship_point.GetInputPort("ship_state").FixValue(ship_context, np.zeros(12))

    def ship_depth(index, value):
        motion = np.zeros(6)
        motion[index] = value
        ship_point.GetInputPort("wave_motion").FixValue(ship_context, motion)
        return ship_point.GetOutputPort("kinematics").Eval(ship_context)[2]

    for index in range(3):
        slope = (ship_depth(index, step) - ship_depth(index, -step)) / (2.0 * step)
        assert slope == pytest.approx(gain[index], rel=1e-6), index

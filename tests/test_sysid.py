"""Tests of tow_drake.sysid against exact discretisations, python-control, Drake and SIPPY."""

import json

import control
import numpy as np
import pytest
import scipy.signal
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from tow_drake import sysid
from tow_drake.sea.ship_in_waves import NOISE_FRACTION, SAMPLE_PERIOD
from tow_drake.sea.waves import JonswapParams, jonswap_spectrum
from tow_drake.sysid.prediction_error import BlockDiagonalModel, block_jacobian

ROLL_NATURAL_FREQUENCY = 0.6032  # rad/s, the LNG carrier's linear roll model
ROLL_DAMPING_RATIO = 0.05
NOISE_FLOOR_FIT = 100.0 * (1.0 - NOISE_FRACTION)  # % fit of the true model on noisy data


def roll_oscillator() -> tuple[np.ndarray, ...]:
    """Continuous (A, B, C, D) of phi'' + 2 zeta wn phi' + wn^2 phi = wn^2 u (u in rad)."""
    wn, zeta = ROLL_NATURAL_FREQUENCY, ROLL_DAMPING_RATIO
    A = np.array([[0.0, 1.0], [-(wn**2), -2.0 * zeta * wn]])
    return A, np.array([[0.0], [wn**2]]), np.array([[1.0, 0.0]]), np.zeros((1, 1))


def first_order_hold_truth() -> sysid.StateSpaceModel:
    """Exact discrete model for an input linear between samples (triangle hold)."""
    Ad, Bd, Cd, Dd, _ = scipy.signal.cont2discrete(roll_oscillator(), SAMPLE_PERIOD, "foh")
    return sysid.StateSpaceModel(Ad, Bd, Cd, Dd, SAMPLE_PERIOD)


def broadband_input(num_samples: int, rng: np.random.Generator) -> np.ndarray:
    """Low-pass filtered white noise (Butterworth, cut-off at half the Nyquist frequency)."""
    b, a = scipy.signal.butter(2, 0.5)
    return scipy.signal.lfilter(b, a, rng.standard_normal(num_samples))


def wave_like_input(num_samples: int, rng: np.random.Generator) -> np.ndarray:
    """Sum of 200 random-phase sinusoids with a JONSWAP shape (peak 0.55 rad/s) in 0.3-1.2 rad/s."""
    t = np.arange(num_samples) * SAMPLE_PERIOD
    omega = np.linspace(0.3, 1.2, 200)
    shape = jonswap_spectrum(omega, JonswapParams(peak_period=2.0 * np.pi / 0.55))
    amplitude = np.sqrt(shape / shape.max())
    phases = rng.uniform(0.0, 2.0 * np.pi, omega.size)
    return (amplitude * np.cos(np.outer(t, omega) + phases)).sum(axis=1) / 10.0


def noisy(y: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    return y + NOISE_FRACTION * np.std(y) * rng.standard_normal(y.shape)


def truth_record(make_input, num_samples: int, seed: int):
    """(u, y_true, y_noisy) of the FOH truth driven by ``make_input(num_samples, rng)``."""
    rng = np.random.default_rng(seed)
    u = make_input(num_samples, rng)
    y_true = first_order_hold_truth().simulate(u)
    return u, y_true, noisy(y_true, rng)


@pytest.fixture(scope="module")
def broadband_record():
    return truth_record(broadband_input, 4000, seed=4)


@pytest.fixture(scope="module")
def wave_record():
    return truth_record(wave_like_input, 7200, seed=5)


def random_mimo(rng: np.random.Generator, order=4, inputs=2, outputs=3):
    """A stable random discrete system with distinct poles in 0.5 < |z| < 0.95."""
    radius = rng.uniform(0.5, 0.95, order // 2)
    angle = rng.uniform(0.2, 2.5, order // 2)
    blocks = [
        r * np.array([[np.cos(a), np.sin(a)], [-np.sin(a), np.cos(a)]])
        for r, a in zip(radius, angle, strict=True)
    ]
    T = rng.standard_normal((order, order))
    A = T @ scipy.linalg.block_diag(*blocks) @ np.linalg.inv(T)
    return (
        A,
        rng.standard_normal((order, inputs)),
        rng.standard_normal((outputs, order)),
        rng.standard_normal((outputs, inputs)),
    )


def assert_same_roots(actual, expected, atol):
    """Each root of ``actual`` has a partner in ``expected`` within ``atol`` (and sizes agree)."""
    actual, expected = np.asarray(actual), np.asarray(expected)
    assert actual.shape == expected.shape
    distance = np.abs(actual[:, np.newaxis] - expected[np.newaxis, :])
    assert distance.min(axis=1).max() < atol
    assert distance.min(axis=0).max() < atol


# --- simulation and fit --------------------------------------------------------------


def test_modal_simulation_matches_state_recursion():
    rng = np.random.default_rng(0)
    A, B, C, D = random_mimo(rng)
    u = rng.standard_normal((300, 2))
    x0 = rng.standard_normal(4)
    reference = np.empty((u.shape[0], C.shape[0]))  # the state recursion itself
    x = x0.copy()
    for k in range(u.shape[0]):
        reference[k] = C @ x + D @ u[k]
        x = A @ x + B @ u[k]
    np.testing.assert_allclose(sysid.simulate(A, B, C, D, u, x0), reference, atol=1e-11)


@pytest.mark.parametrize(
    ("error_scale", "expected_fit"),
    [(0.0, 100.0), (0.1, 90.0), (1.0, 0.0), (2.0, -100.0)],
    ids=["perfect", "ten-percent", "mean-only", "worse-than-mean"],
)
def test_fit_percent_is_matlab_nrmse(error_scale, expected_fit):
    rng = np.random.default_rng(1)
    y = rng.standard_normal((500, 2)) + 3.0
    deviation = y - y.mean(axis=0)
    y_hat = y - error_scale * deviation  # ||y - y_hat|| = scale ||y - mean||
    np.testing.assert_allclose(sysid.fit_percent(y, y_hat), expected_fit, atol=1e-9)
    assert isinstance(sysid.fit_percent(y[:, 0], y_hat[:, 0]), float)


# --- n4sid -----------------------------------------------------------------------------


@pytest.mark.parametrize("weighting", ["moesp", "cva"])
def test_n4sid_recovers_exact_siso_model(weighting):
    rng = np.random.default_rng(2)
    u = broadband_input(2000, rng)
    truth = first_order_hold_truth()
    y = truth.simulate(u, np.array([0.01, -0.002]))
    model = sysid.n4sid(u, y, 2, SAMPLE_PERIOD, weighting=weighting)
    assert_same_roots(model.poles(), truth.poles(), atol=1e-8)
    _, fit, _ = sysid.compare(model, u, y)
    assert fit > 99.9999
    np.testing.assert_allclose(model.D, truth.D, rtol=1e-6)


def test_n4sid_recovers_exact_mimo_model():
    rng = np.random.default_rng(3)
    A, B, C, D = random_mimo(rng)
    u = rng.standard_normal((3000, 2))
    y = sysid.simulate(A, B, C, D, u)
    model = sysid.n4sid(u, y, 4, 1.0)
    assert (model.num_inputs, model.num_outputs, model.order) == (2, 3, 4)
    assert_same_roots(model.poles(), np.linalg.eigvals(A), atol=1e-8)
    _, fit, _ = sysid.compare(model, u, y)
    assert np.all(fit > 99.9999)


@pytest.mark.parametrize("weighting", ["moesp", "cva"])
def test_n4sid_reaches_noise_floor_on_broadband_data(broadband_record, weighting):
    u, _, y = broadband_record
    half = u.size // 2
    model = sysid.n4sid(u[:half], y[:half], 2, SAMPLE_PERIOD, weighting=weighting)
    _, fit, _ = sysid.compare(model, u[half:], y[half:])
    assert fit > NOISE_FLOOR_FIT - 0.5
    period, damping = model.dominant_mode()
    assert period == pytest.approx(2 * np.pi / ROLL_NATURAL_FREQUENCY, rel=0.01)
    assert damping == pytest.approx(ROLL_DAMPING_RATIO, rel=0.10)


def test_n4sid_reaches_noise_floor_per_channel_on_noisy_mimo_data():
    rng = np.random.default_rng(13)
    A, B, C, D = random_mimo(rng)
    u = rng.standard_normal((4000, 2))
    y = noisy(sysid.simulate(A, B, C, D, u), rng)
    model = sysid.n4sid(u[:2000], y[:2000], 4, 1.0)
    _, fit, _ = sysid.compare(model, u[2000:], y[2000:])
    _, truth_fit, _ = sysid.compare(sysid.StateSpaceModel(A, B, C, D, 1.0), u[2000:], y[2000:])
    assert fit.shape == (3,)
    assert np.all(fit > truth_fit - 0.5)  # the noise floor of each channel


def test_singular_values_show_the_order_gap():
    """Exact order-4 data: four values well above zero, then a drop to rounding level."""
    rng = np.random.default_rng(3)
    A, B, C, D = random_mimo(rng)
    u = rng.standard_normal((3000, 2))
    values = sysid.hankel_singular_values(u, sysid.simulate(A, B, C, D, u))
    ratio = values / values[0]
    assert ratio[3] > 1e-3
    assert ratio[4] < 1e-10


def test_n4sid_agrees_with_sippy_on_broadband_data(broadband_record):
    sippy = pytest.importorskip("sippy_unipi")
    u, _, y = broadband_record
    half = u.size // 2
    ours = sysid.n4sid(u[:half], y[:half], 2, SAMPLE_PERIOD)
    theirs = sippy.system_identification(
        y[:half],
        u[:half],
        "N4SID",
        SS_fixed_order=2,
        SS_D_required=True,
        tsample=SAMPLE_PERIOD,
    )
    their_model = sysid.StateSpaceModel(theirs.A, theirs.B, theirs.C, theirs.D, SAMPLE_PERIOD)
    _, our_fit, _ = sysid.compare(ours, u[half:], y[half:])
    _, their_fit, _ = sysid.compare(their_model, u[half:], y[half:])
    assert abs(our_fit - their_fit) < 1.0  # fit points
    assert their_fit > NOISE_FLOOR_FIT - 1.0


# --- ssest -------------------------------------------------------------------------------


def test_ssest_low_order_on_wave_input_from_a_failed_subspace_start(wave_record):
    """On band-limited wave data SIPPY's N4SID fails at order 2; ssest repairs it."""
    sippy = pytest.importorskip("sippy_unipi")
    u, _, y = wave_record
    half = u.size // 2
    failed = sippy.system_identification(
        y[:half], u[:half], "N4SID", SS_fixed_order=2, tsample=SAMPLE_PERIOD
    )
    start = sysid.StateSpaceModel(failed.A, failed.B, failed.C, failed.D, SAMPLE_PERIOD)
    _, start_fit, _ = sysid.compare(start, u[half:], y[half:])
    model = sysid.ssest(u[:half], y[:half], 2, SAMPLE_PERIOD, initial_model=start)
    _, fit, _ = sysid.compare(model, u[half:], y[half:])
    assert start_fit < 80.0
    assert fit >= 95.0
    assert model.is_stable()
    period, damping = model.dominant_mode()
    assert period == pytest.approx(2 * np.pi / ROLL_NATURAL_FREQUENCY, rel=0.01)
    assert damping == pytest.approx(ROLL_DAMPING_RATIO, rel=0.10)


def test_classical_subspace_b_d_step_is_consistent_on_band_limited_input(wave_record):
    """B, D from the LQ factor (no L11 inverse) agree with the truth inside the band.

    A correct classical PO-MOESP estimate does not fail at low order on wave-like
    input: the DC gain and the gain at the roll resonance match the truth, and the
    validation fit is at the noise floor. (SIPPY's N4SID fails on the same data: see
    test_ssest_low_order_on_wave_input_from_a_failed_subspace_start.)
    """
    u, _, y = wave_record
    half = u.size // 2
    plain = sysid.n4sid(u[:half], y[:half], 2, SAMPLE_PERIOD, bd_estimate="subspace")
    truth = first_order_hold_truth()
    omega = np.array([0.0, ROLL_NATURAL_FREQUENCY])
    gain_ratio = np.abs(plain.frequency_response(omega) / truth.frequency_response(omega))
    np.testing.assert_allclose(gain_ratio[:, 0, 0], 1.0, atol=0.05)
    _, fit, _ = sysid.compare(plain, u[half:], y[half:])
    assert fit > NOISE_FLOOR_FIT - 0.5


@pytest.mark.parametrize("order", [2, 3, 4], ids=["order-2", "order-3", "order-4"])
def test_ssest_meets_the_wave_data_acceptance(wave_record, order):
    u, _, y = wave_record
    half = u.size // 2
    model = sysid.ssest(u[:half], y[:half], order, SAMPLE_PERIOD)
    _, fit, _ = sysid.compare(model, u[half:], y[half:])
    assert fit >= 95.0
    assert model.is_stable()
    period, damping = model.dominant_mode()
    assert period == pytest.approx(2 * np.pi / ROLL_NATURAL_FREQUENCY, rel=0.01)
    assert damping == pytest.approx(ROLL_DAMPING_RATIO, rel=0.10)


def test_ssest_jacobian_matches_finite_differences():
    rng = np.random.default_rng(6)
    structure = BlockDiagonalModel([2, 2, 1], 2, 3, True)
    theta = structure.pack(
        [(1.5, 0.9), (0.3, -0.2), (0.5,)],
        rng.standard_normal((5, 2)),
        rng.standard_normal((3, 5)),
        rng.standard_normal((3, 2)),
        rng.standard_normal(5),
    )
    u = rng.standard_normal((80, 2))
    analytic = block_jacobian(structure, theta, u)
    step = 1e-6
    numeric = np.column_stack(
        [
            (
                structure.simulate(theta + step * e, u) - structure.simulate(theta - step * e, u)
            ).ravel()
            / (2 * step)
            for e in np.eye(theta.size)
        ]
    )
    np.testing.assert_allclose(analytic, numeric, atol=1e-6)


def test_compare_estimates_the_initial_state():
    truth = first_order_hold_truth()
    rng = np.random.default_rng(7)
    u = broadband_input(400, rng)
    x0 = np.array([0.05, -0.01])
    y = truth.simulate(u, x0)
    _, fit, estimate = sysid.compare(truth, u, y)
    np.testing.assert_allclose(estimate, x0, atol=1e-10)
    assert fit > 99.99999


# --- model object and conversions -----------------------------------------------------


def test_model_conversions_agree_with_python_control():
    rng = np.random.default_rng(8)
    A, B, C, D = random_mimo(rng, order=4, inputs=1, outputs=1)
    model = sysid.StateSpaceModel(A, B, C, D, 0.2)
    reference = control.ss(A, B, C, D, 0.2)
    assert model.to_control().dt == 0.2
    num, den = model.transfer_function()
    tf = control.ss2tf(reference)
    np.testing.assert_allclose(num, np.atleast_1d(np.squeeze(tf.num[0][0])), atol=1e-10)
    np.testing.assert_allclose(den, np.atleast_1d(np.squeeze(tf.den[0][0])), atol=1e-10)
    assert_same_roots(model.zeros(), np.roots(num), atol=1e-8)
    omega = np.linspace(0.1, np.pi / 0.2, 7)
    response = control.frequency_response(reference, omega)
    expected = response.magnitude * np.exp(1j * response.phase)
    np.testing.assert_allclose(model.frequency_response(omega)[:, 0, 0], expected, atol=1e-10)
    _, step = model.step_response(30)
    expected_step = control.step_response(reference, T=np.arange(30) * 0.2).outputs
    np.testing.assert_allclose(step[:, 0, 0], expected_step, atol=1e-10)
    assert model.is_stable()


def test_drake_linear_system_reproduces_the_model_simulation():
    """The identified model as a discrete Drake LinearSystem in a Diagram, same input."""
    rng = np.random.default_rng(9)
    u = broadband_input(600, rng)
    truth = first_order_hold_truth()
    y = noisy(truth.simulate(u), rng)
    model = sysid.n4sid(u, y, 3, SAMPLE_PERIOD)
    times = np.arange(u.size) * SAMPLE_PERIOD
    hold = PiecewisePolynomial.ZeroOrderHold(
        np.append(times, times[-1] + SAMPLE_PERIOD), np.append(u, u[-1])[np.newaxis, :]
    )
    builder = DiagramBuilder()
    source = builder.AddSystem(TrajectorySource(hold))
    roll_model = builder.AddSystem(model.to_drake())
    builder.Connect(source.get_output_port(), roll_model.GetInputPort("u0"))
    logger = LogVectorOutput(roll_model.GetOutputPort("y0"), builder, SAMPLE_PERIOD)
    simulator = Simulator(builder.Build())
    context = simulator.get_mutable_context()
    roll_context = roll_model.GetMyMutableContextFromRoot(context)
    roll_context.get_mutable_discrete_state_vector().SetFromVector(model.x0)
    simulator.AdvanceTo(times[-1])
    logged = logger.FindLog(simulator.get_context()).data()[0]
    expected = model.simulate(u, model.x0)
    assert np.max(np.abs(logged - expected)) < 1e-9 * np.max(np.abs(expected))


def test_single_sinusoid_is_persistently_exciting_of_order_two():
    t = np.arange(2000) * SAMPLE_PERIOD
    sinusoid = np.sin(0.4626 * t)
    diagnostics = sysid.input_persistency(sinusoid, 10)
    assert diagnostics["numerical_rank"] == 2
    broadband = sysid.input_persistency(broadband_input(2000, np.random.default_rng(10)), 10)
    assert broadband["numerical_rank"] == 10


# --- bad input -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda u, y: (u[:-5], y), "same number of samples"),
        (lambda u, y: (u, np.where(np.arange(y.size) == 7, np.nan, y)), "finite"),
        (lambda u, y: (u, np.zeros_like(y) + 0.3), "zero variance"),
        (lambda u, y: (np.ones_like(u), y), "zero variance"),
    ],
    ids=["mismatched-lengths", "nan-sample", "constant-output", "constant-input"],
)
def test_bad_records_raise(change, message):
    rng = np.random.default_rng(11)
    u = broadband_input(300, rng)
    y = first_order_hold_truth().simulate(u)
    bad_u, bad_y = change(u, y)
    for estimator in (sysid.n4sid, sysid.ssest):
        with pytest.raises(ValueError, match=message):
            estimator(bad_u, bad_y, 2, SAMPLE_PERIOD)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"order": 40}, "larger than the data supports"),
        ({"order": 0}, "order must be an integer"),
        ({"order": 2.5}, "order must be an integer"),
        ({"dt": -0.5}, "dt"),
        ({"weighting": "svd"}, "weighting"),
        ({"horizon": 1}, "horizon"),
    ],
    ids=[
        "order-too-large",
        "order-zero",
        "order-fractional",
        "negative-dt",
        "bad-weighting",
        "horizon-too-short",
    ],
)
def test_bad_options_raise(kwargs, message):
    rng = np.random.default_rng(12)
    u = broadband_input(200, rng)
    y = first_order_hold_truth().simulate(u)
    arguments = {"order": 2, "dt": SAMPLE_PERIOD, **kwargs}
    with pytest.raises(ValueError, match=message):
        sysid.n4sid(u, y, arguments.pop("order"), arguments.pop("dt"), **arguments)


def test_bench_script_memory_grows_linearly_with_the_record(tmp_path):
    """analysis/bench_sysid.py short: 4x the samples costs ~4x the memory (quadratic: 16x)."""
    from conftest import load_script

    module = load_script("analysis/bench_sysid.py")
    output = tmp_path / "bench"
    assert module.main(["--quick", "--no-nfoursid", "--no-sippy", "--output-dir", str(output)]) == 0
    rows = json.loads((output / "bench_sysid.json").read_text())["rows"]
    ours = {r["samples"]: r for r in rows if r["implementation"] == "tow_drake n4sid"}
    assert ours[4000]["peak_memory_mb"] < 6.0 * ours[1000]["peak_memory_mb"]
    for row in ours.values():
        assert row["fit_percent"] > NOISE_FLOOR_FIT - 1.5


def test_sample_diagram_records_ports_at_the_sample_times():
    """A continuous integrator of cos(t) sampled at 0.5 s equals sin(t_k)."""
    from pydrake.systems.primitives import Integrator, Sine

    builder = DiagramBuilder()
    source = builder.AddSystem(Sine(1.0, 1.0, np.pi / 2, 1))  # cos(t)
    integrator = builder.AddSystem(Integrator(1))
    builder.Connect(source.get_output_port(0), integrator.get_input_port())
    times, signals = sysid.sample_diagram(
        builder, {"sine": integrator.get_output_port()}, 10.0, SAMPLE_PERIOD
    )
    np.testing.assert_allclose(times, np.arange(21) * SAMPLE_PERIOD, atol=1e-12)
    np.testing.assert_allclose(signals["sine"][:, 0], np.sin(times), atol=1e-7)


def test_horizon_is_chosen_from_the_data():
    """White-input MIMO data need a short horizon; a noisy output-error record saturates.

    The AIC-best ARX order of an order-4 system with 3 outputs driven by white noise is
    small (the ARX fits it with few lags); on a lightly damped SISO record with output
    noise the ARX keeps improving and the horizon reaches its cap (documented).
    """
    rng = np.random.default_rng(3)
    A, B, C, D = random_mimo(rng)
    u = rng.standard_normal((3000, 2))
    short = sysid.n4sid(u, noisy(sysid.simulate(A, B, C, D, u), rng), 4, 1.0)
    assert 2 <= short.horizon <= 10
    u_siso = broadband_input(2000, rng)
    y_siso = noisy(first_order_hold_truth().simulate(u_siso), rng)
    assert sysid.n4sid(u_siso, y_siso, 2, SAMPLE_PERIOD).horizon == sysid.MAX_HORIZON

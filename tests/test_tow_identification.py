"""Runs analysis/identify_tow_system.py --quick: tow-point heave -> towfish depth, identified
by n4sid and ssest, against the linearisation of the same system at the same steady tow;
and the two identification tools the comparison rests on, on models built to a known
answer.

Record: 3000 s at 1 s of a prescribed track whose depth is band-limited random
(0.003-0.5 rad/s, 0.01 m std), 10 elements, 1 % measurement noise, halves for estimation
and validation; ssest by variable projection (``separable=True``). Compared pole: the
resonant pair (damping ratio < 1/sqrt(2)) in the excited band with the largest modal
removal loss, for the identified and the linear model alike.
"""

import json
import math

import numpy as np
import pytest
import scipy.linalg
from conftest import load_script

from tow_drake import sysid

SSEST_FIT_BAR = 95.0  # (%) validation fit of the chosen ssest model (linear model: ~98 %)
BODE_MAGNITUDE_BAR_DB = 1.5  # ssest against the linearisation over the compared band
BODE_PHASE_BAR_DEG = 10.0
FREQUENCY_BAR = 0.05  # relative, dominant pair's natural frequency
DAMPING_BAR = 0.20  # relative, dominant pair's damping ratio


@pytest.fixture(scope="module")
def summary(tmp_path_factory):
    output = tmp_path_factory.mktemp("identify_tow_system") / "out"
    script = load_script("analysis/identify_tow_system.py")
    assert script.main(["--quick", "--output-dir", str(output)]) == 0
    assert {"bode.png", "poles.md", "orders.md", "summary.json"} <= {
        p.name for p in output.iterdir()
    }
    return json.loads((output / "summary.json").read_text())


def _ssest(summary):
    return next(v for k, v in summary["identified_dominant"].items() if k.startswith("ssest"))


def test_ssest_fits_the_validation_half_and_the_linear_model_explains_the_record(summary):
    assert _ssest(summary)["fit_validation_percent"] >= SSEST_FIT_BAR
    # the linearisation itself predicts the nonlinear run: small-signal excitation
    assert summary["linear_model_fit_validation_percent"] >= SSEST_FIT_BAR


def test_ssest_frequency_response_matches_the_linearisation_over_the_band(summary):
    errors = next(v for k, v in summary["bode_errors"].items() if k.startswith("ssest"))
    assert errors["max_magnitude_error_db"] <= BODE_MAGNITUDE_BAR_DB
    assert errors["max_phase_error_deg"] <= BODE_PHASE_BAR_DEG


def test_chosen_ssest_model_converged(summary):
    order = summary["orders"]["ssest"]
    row = next(r for r in summary["order_table"] if r["method"] == "ssest" and r["order"] == order)
    assert row["optimiser_status"] > 0  # 0: stopped at the evaluation limit


def test_dominant_pole_within_five_percent_frequency_and_twenty_percent_damping(summary):
    # the linear model's compared pair is its towfish heave-pitch mode (named by its
    # participation factors, not by the dominance measure)
    assert summary["linearised_dominant"]["mode"].startswith("towfish heave-pitch")
    row = _ssest(summary)
    assert abs(row["frequency_error"]) <= FREQUENCY_BAR
    assert abs(row["damping_error"]) <= DAMPING_BAR


# --- the tools, on models whose answer is known by construction --------------------------
def _modal_model(pairs) -> sysid.StateSpaceModel:
    """Sum of second-order terms g / (s^2 + 2 zeta wn s + wn^2)-like modal blocks, each
    (wn (rad/s), zeta, gain), sampled at 1 s with a first-order hold."""
    blocks = []
    for wn, zeta, _ in pairs:
        real, imag = -zeta * wn, wn * math.sqrt(1.0 - zeta**2)
        blocks.append(np.array([[real, imag], [-imag, real]]))
    A = scipy.linalg.block_diag(*blocks)
    B = np.tile([[0.0], [1.0]], (len(pairs), 1))
    C = np.concatenate([[gain, 0.0] for _, _, gain in pairs])[np.newaxis, :]
    return sysid.discretize((A, B, C, np.zeros((1, 1))), 1.0, "foh")


def _band_limited(num_samples: int, band=(0.003, 0.5), seed: int = 2) -> np.ndarray:
    rng = np.random.default_rng(seed)
    spectrum = np.fft.rfft(rng.standard_normal(num_samples))
    omega = 2.0 * math.pi * np.fft.rfftfreq(num_samples, 1.0)
    spectrum[(omega < band[0]) | (omega > band[1])] = 0.0
    return np.fft.irfft(spectrum, num_samples)


def _frequency_and_damping(model, u, **options) -> tuple[float, float]:
    period, damping = model.dominant_mode(u, **options)
    return 2.0 * math.pi / period, damping


def test_removal_loss_passes_over_a_near_cancelled_pair_that_its_own_term_prefers():
    # a resonance (0.067 rad/s) that carries the response, and two close pairs whose large
    # terms cancel (their sum is 6 % of the resonance's in RMS)
    model = _modal_model([(0.067, 0.3, 1.0), (0.2, 0.6, 10.0), (0.202, 0.6, -10.0)])
    u = _band_limited(1500)
    assert _frequency_and_damping(model, u)[0] == pytest.approx(0.2, rel=1e-6)
    frequency, damping = _frequency_and_damping(model, u, measure="removal_loss")
    assert frequency == pytest.approx(0.067, rel=1e-6)
    assert damping == pytest.approx(0.3, rel=1e-6)
    loss = model.modal_removal_loss(u)
    assert np.all((loss >= 0.0) & (loss <= 1.0))


def test_resonant_option_passes_over_a_near_critically_damped_pair():
    # a near-critically damped pair (zeta 0.92: no resonant peak) that carries more of the
    # response than the resonance (zeta 0.49)
    model = _modal_model([(0.067, 0.49, 1.0), (0.04, 0.92, 3.0)])
    u = _band_limited(1500)
    assert _frequency_and_damping(model, u, measure="removal_loss")[0] == pytest.approx(0.04)
    frequency, damping = _frequency_and_damping(model, u, measure="removal_loss", resonant=True)
    assert frequency == pytest.approx(0.067, rel=1e-6)
    assert damping == pytest.approx(0.49, rel=1e-6)


def test_bad_dominance_and_separable_options_raise():
    model = _modal_model([(0.067, 0.49, 1.0)])
    u = _band_limited(600)
    with pytest.raises(ValueError, match="measure must be one of"):
        model.dominant_mode(u, measure="largest")
    with pytest.raises(ValueError, match="needs an input record u"):
        model.dominant_mode(measure="removal_loss")
    with pytest.raises(ValueError, match="needs an input record u"):
        sysid.dominant_mode_or_nan(model, measure="removal_loss")
    with pytest.raises(ValueError, match="no resonant"):
        _modal_model([(0.04, 0.92, 1.0)]).dominant_mode(u, resonant=True)
    assert all(
        math.isnan(v)
        for v in sysid.dominant_mode_or_nan(_modal_model([(0.04, 0.92, 1.0)]), u, resonant=True)
    )
    with pytest.raises(ValueError, match="separable=True needs one output"):
        sysid.ssest(u, np.column_stack([u, np.roll(u, 3)]), 2, 1.0, separable=True)

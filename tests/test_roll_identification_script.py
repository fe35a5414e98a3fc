"""Runs analysis/roll_identification.py short and checks its results against the truth."""

import importlib.util
import json
import sys
from pathlib import Path

import pytest

from tow_drake.ship_roll import roll_coefficients

SCRIPT = Path(__file__).resolve().parents[1] / "analysis" / "roll_identification.py"
PERIOD_TOLERANCE = 0.01  # relative, the bar for the roll natural period
DAMPING_TOLERANCE = 0.10  # relative, the bar for the damping ratio


def load_script():
    spec = importlib.util.spec_from_file_location("roll_identification", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses resolve their module by name
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    output = tmp_path_factory.mktemp("roll_identification") / "out"
    assert (
        load_script().main(
            ["--quick", "--duration", "400", "--no-sippy", "--output-dir", str(output)]
        )
        == 0
    )
    return output


def test_writes_every_result_file(short_run):
    expected = {
        "order_table.csv",
        "order_table.md",
        "transfer_functions.csv",
        "transfer_functions.md",
        "pole_zero.png",
        "step_response.png",
        "bode.png",
        "validation_jonswap.png",
        "validation_regular.png",
        "singular_values.png",
        "persistency.md",
        "mimo_table.csv",
        "mimo_table.md",
        "summary.json",
        "summary.md",
    }
    assert expected <= {path.name for path in short_run.iterdir()}
    assert not list(short_run.parent.glob(".out-*"))  # no scratch folder left behind


def test_low_order_ssest_recovers_the_roll_mode(short_run):
    summary = json.loads((short_run / "summary.json").read_text())
    truth = roll_coefficients()
    for row in summary["jonswap_ssest_acceptance"]:
        assert row["fit_validation_percent"] >= 95.0
        assert row["stable"]
        assert row["period_s"] == pytest.approx(truth.natural_period, rel=PERIOD_TOLERANCE)
        assert row["damping_ratio"] == pytest.approx(truth.damping_ratio, rel=DAMPING_TOLERANCE)


def test_first_order_hold_is_the_right_discrete_truth(short_run):
    holds = json.loads((short_run / "summary.json").read_text())["hold_check_fit_percent"]
    for fits in holds.values():
        assert fits["foh"] > 96.5  # noise floor 98 %
        assert fits["zoh"] < fits["foh"] - 5.0


def test_regular_wave_is_persistently_exciting_of_order_two_only(short_run):
    persistency = json.loads((short_run / "summary.json").read_text())["persistency"]
    assert persistency["regular"]["numerical_rank"] == 2
    assert persistency["jonswap"]["numerical_rank"] > 2
    for row in persistency["steady_state_models"]:
        # determined at the wave frequency, not elsewhere
        assert row["gain_ratio_at_wave_frequency"] == pytest.approx(1.0, abs=0.05)
        assert row["fit_on_regular_validation"] > 95.0

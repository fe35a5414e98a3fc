"""The seaway study (``analysis/seaway.py --quick --ship-only``): physics of its runs.

One sea state (Hs 2.5 m, Tp 10 s, from the port bow quarter), the LNG carrier towing the
towfish at 2 m/s on 200 m of cable (10 elements), 240 s: PD, NN, and PD behind the ship's
identified wave response. The run ends before the LOS course change (it starts 500 m on),
so the tow is straight throughout and the still-water statics are the reference.
"""

import numpy as np
import pytest
from conftest import assert_result_folder, load_script

from tow_drake.scenarios import Scenario, solve_statics

FILES = {
    "spectra.png",
    "transfer.png",
    "tension.png",
    "identified_vs_true.png",
    "seaway.md",
    "summary.json",
    "animation.html",
}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("seaway") / "quick"
    module = load_script("analysis/seaway.py")
    module.main(["--quick", "--ship-only", "--output-dir", str(out)])
    return module, out, assert_result_folder(out, FILES)


def _runs(summary: dict) -> dict:
    return {key.split(" / ")[1]: value for key, value in summary["runs"].items()}


def test_the_study_writes_every_result_and_runs_the_three_ship_cases(study):
    _, _, summary = study
    assert set(_runs(summary)) == {"pd", "nn", "pd_identified"}
    assert summary["num_elements"] == 10


def test_mean_tension_is_the_still_water_pull_and_the_cable_never_goes_slack(study):
    """Linear waves add no mean force to first order: the mean tension at the tow point is
    the steady tow's (the still-water statics, solved independently of the run) within
    5 %; in this moderate sea the cable stays taut at both ends."""
    module, _, summary = study
    scenario = Scenario.from_yaml(module.SCENARIO)
    scenario.num_elements = module.QUICK["num_elements"]
    scenario.sea = None
    steady_pull = float(np.linalg.norm(solve_statics(scenario).towing_force))
    for name, run in _runs(summary).items():
        top, bottom = run["tension_towing_end"], run["tension_towfish_end"]
        assert top["mean_n"] == pytest.approx(steady_pull, rel=0.05), name
        assert top["min_n"] > 0.0 and bottom["min_n"] > 0.0, name
        assert top["slack_events"] == 0 and bottom["slack_events"] == 0, name
        # the dynamic tension is forced at the top and spreads into the cable below it
        assert top["std_n"] > bottom["std_n"], name


def test_the_cable_isolates_the_towfish_from_the_ship_heave(study):
    """The stern heaves by most of a metre; the towfish's depth varies by under a seventh
    of that (the 200 m cable and the depth loop)."""
    _, _, summary = study
    for name, run in _runs(summary).items():
        assert run["tow_point_heave_std_m"] > 0.4, name
        assert run["towfish_depth_std_m"] < run["tow_point_heave_std_m"] / 7.0, name


def test_nn_rejects_the_wave_disturbance_better_than_pd(study):
    _, _, summary = study
    runs = _runs(summary)
    assert runs["nn"]["towfish_depth_rms_error_m"] < 0.8 * runs["pd"]["towfish_depth_rms_error_m"]


def test_the_identified_ship_model_moves_the_tow_point_and_the_towfish_as_the_true_one(study):
    """The LTI model identified on other waves of the same sea state, in place of the true
    heave-roll-pitch model, on the same waves: fits of the tow point's heave and the
    towfish's depth over the run."""
    _, _, summary = study
    (comparison,) = summary["identified_against_true"].values()
    assert comparison["tow_point_heave_fit_percent"] >= 97.0
    assert comparison["towfish_depth_fit_percent"] >= 90.0

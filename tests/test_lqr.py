"""The towfish LQR (tow_drake.control.lqr, controller "lqr" of the registry).

Designed on the linearised coupled system (towing vehicle under the thesis's PD, cable,
towfish) at 10 elements, its gains truncated to the towfish's own states: (a) the truncated
law stabilises the coupled linear model, and the Diagram with the LqrController in its
loop, linearised, has exactly those eigenvalues (the implementation is the designed law);
(b) on a 2 m depth step in a straight tow (nonlinear, 60 s, discrete cable) its quadratic
cost is below the thesis PD's; (c) it settles on that step; (d) the U-turn script reports
it.
"""

import dataclasses

import numpy as np
import pytest
from conftest import assert_result_folder, straight_tow_scenario
from pydrake.common.yaml import yaml_dump_typed
from scipy.integrate import cumulative_trapezoid
from test_uturn import FIGURES, METRIC_KEYS

from tow_drake.control import LqrDesign, quadratic_cost
from tow_drake.scenarios import (
    Scenario,
    Schedule,
    linearize_tow_system,
    simulate,
    steady_tow_system,
)
from tow_drake.scenarios.lqr_design import towfish_lqr_gains

NUM_ELEMENTS = 10
STEP = 2.0  # (m) the towfish's depth step, asked at t = 0
DURATION = 60.0  # (s)
SETTLING_TIME = 20.0  # (s) within SETTLING_BAND of the command after it (measured 13.7 s)
SETTLING_BAND = 0.1  # (m) 5 % of the step
STEADY_ERROR = 0.05  # (m) largest error over the last 10 s (measured 0.013 m)
EIGENVALUE_MATCH = 1e-8  # relative: the Diagram's linearisation against the design's


def _straight(**changes) -> Scenario:
    """A straight tow at 10 elements, the towing vehicle under PD, the towfish under LQR."""
    settings = {
        "num_elements": NUM_ELEMENTS,
        "towing_controller": "pd",
        "towfish_controller": "lqr",
    }
    return straight_tow_scenario(**{**settings, **changes})


@pytest.fixture(scope="module")
def gains():
    scenario = _straight()
    return towfish_lqr_gains(scenario.towfish, scenario)


def _wrap(angle):
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


def _cost(run, design: LqrDesign) -> float:
    """J of :func:`quadratic_cost` from a run's logs (the same for every controller)."""
    t = run.logs["towfish_state"].sample_times()
    x = run.logs["towfish_state"].data()
    reference = run.logs["towfish_reference"].data()
    depth_error = x[2] - reference[0]
    heading_error = _wrap(x[5] - reference[1])
    signals = np.vstack(
        [
            depth_error,
            x[3],
            x[4] - run.statics.towfish_eta[4],
            heading_error,
            cumulative_trapezoid(-depth_error, t, initial=0.0),
            cumulative_trapezoid(-heading_error, t, initial=0.0),
        ]
    )
    fins = run.logs["towfish_actuators"].data() - np.asarray(run.statics.towfish_command)[:, None]
    return quadratic_cost(design, t, signals, fins)


@pytest.fixture(scope="module")
def steps():
    """The 2 m depth step under the LQR and under the thesis's PD (towfish)."""
    runs = {}
    for name in ("lqr", "pd"):
        scenario = _straight(
            duration=DURATION,
            towfish_depth_change=Schedule.constant(STEP),
            towfish_controller=name,
            log_period=0.1,
        )
        runs[name] = simulate(scenario, progress=False)
    return runs


def test_truncated_lqr_stabilises_the_coupled_model_and_is_what_runs(gains):
    eigenvalues = gains.closed_loop_eigenvalues
    # measured: slowest -0.0066 +- 0.0173j (the towing vehicle's PD depth loop), then
    # -0.0152, -0.0199 1/s (the towfish's integrals with the cable)
    assert np.max(eigenvalues.real) < -1e-3
    assert gains.state_gain.shape == (2, 10) and gains.integral_gain.shape == (2, 2)
    # the Diagram with the LqrController in its loop (continuous cable), linearised
    _, system, context = steady_tow_system(
        _straight(cable_time_step=0.0, integrator="runge_kutta3")
    )
    closed = linearize_tow_system(system, context).without_neutral_modes().eigenvalues()
    assert closed.size == eigenvalues.size
    distance = np.abs(closed[:, None] - eigenvalues[None, :]).min(axis=1)
    assert np.max(distance) < EIGENVALUE_MATCH * np.max(np.abs(eigenvalues))


def test_lqr_cost_on_a_depth_step_is_below_the_thesis_pd(steps):
    design = LqrDesign()
    costs = {name: _cost(run, design) for name, run in steps.items()}
    # measured: LQR 475, PD 7831 (PD's depth integral takes ~1000 s: 1.44 m left at 60 s)
    assert costs["lqr"] < 0.5 * costs["pd"]


def test_lqr_settles_on_a_two_metre_depth_step(steps):
    run = steps["lqr"]
    t = run.logs["towfish_state"].sample_times()
    error = run.logs["towfish_state"].data()[2] - run.logs["towfish_reference"].data()[0]
    assert error[0] == pytest.approx(-STEP, abs=1e-6)
    outside = np.flatnonzero(np.abs(error) > SETTLING_BAND)
    assert t[outside[-1] + 1] < SETTLING_TIME  # measured 13.7 s
    assert np.max(np.abs(error[t > DURATION - 10.0])) < STEADY_ERROR
    fins = run.logs["towfish_actuators"].data()
    assert np.max(np.abs(fins)) <= run.scenario.towfish.actuators.max_fin_angle + 1e-9


def test_uturn_summary_has_an_lqr_entry(tmp_path, script):
    module = script("diagrams/uturn.py")
    scenario = dataclasses.replace(Scenario.from_yaml(module.SCENARIO), num_elements=NUM_ELEMENTS)
    path = tmp_path / "uturn.yaml"
    path.write_text(yaml_dump_typed(scenario))
    out = tmp_path / "uturn"
    summary = module.main(
        ["--scenario", str(path), "--duration", "6", "--output-dir", str(out), "--no-animation"]
    )
    written = assert_result_folder(out, FIGURES | {"metrics.md", "summary.json"})
    assert set(written["lqr"]) == METRIC_KEYS == set(written["pd"])
    assert written == summary
    assert "LQR" in (out / "metrics.md").read_text()


def test_a_sea_does_not_change_the_design_and_does_not_break_it():
    """The design is at the calm steady tow: a sea (here one whose seed moved the ship
    off its steady tow at the design point) gives the calm sea's gains, designed anew."""
    from tow_drake.scenarios import lqr_design
    from tow_drake.sea import IrregularSeaParams

    calm = Scenario(towing_end="ship", num_elements=8, towfish_controller="lqr")
    rough = dataclasses.replace(calm, sea=IrregularSeaParams(seed=5))
    calm_gains = towfish_lqr_gains(calm.towfish, calm)
    lqr_design._LQR_CACHE.clear()  # the second design from scratch, not from the cache
    rough_gains = towfish_lqr_gains(rough.towfish, rough)
    assert rough_gains is not calm_gains
    np.testing.assert_allclose(rough_gains.state_gain, calm_gains.state_gain, rtol=1e-9)

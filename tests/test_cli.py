"""The ``tow-drake`` command line: each command on a small case, and each error path.

A failed command exits non-zero with one line naming what went wrong (no traceback) and
leaves no output folder; the progress bar is tqdm's, silent with ``--quiet``.
"""

import dataclasses
import io
import json
import shutil
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest
from conftest import assert_result_folder
from typer.testing import CliRunner

from tow_drake.cli import app
from tow_drake.io.logs import load_logs
from tow_drake.scenarios import Scenario, solve_statics

LIBRARY = Path(__file__).resolve().parents[1] / "scenarios"
FIGURES = {"trajectories.png", "interaction_forces.png", "states.png", "tension.png"}

runner = CliRunner()


def _scenario(tmp_path: Path, text: str, name: str = "case.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


SMALL = "duration: 3.0\nnum_elements: 6\nlog_period: 0.25\n"
STRAIGHT = (LIBRARY / "straight_2ms.yaml").read_text() + "num_elements: 6\nlog_period: 0.25\n"
DIVERGING = (
    "# an absurdly stiff cable held explicitly: the cable's step fails within the first second\n"
    "duration: 5.0\nnum_elements: 6\ntie: explicit\ncable: {youngs_modulus: 1.0e+13}\n"
)


@pytest.mark.parametrize(
    "command", [[], ["run"], ["statics"], ["sweep"], ["linearize"], ["identify"]]
)
def test_help_of_every_command(command):
    result = runner.invoke(app, [*command, "--help"])
    assert result.exit_code == 0, result.output
    assert "Usage" in result.output
    if command:
        assert "--help" in result.output
    else:
        for name in ("run", "statics", "sweep", "linearize", "identify"):
            assert name in result.output


def test_run_writes_figures_summary_logs_and_diagram(tmp_path):
    scenario = _scenario(tmp_path, STRAIGHT)
    out = tmp_path / "out"
    result = runner.invoke(
        app, ["run", str(scenario), "--out", str(out), "--duration", "3", "--no-animation"]
    )
    assert result.exit_code == 0, result.output
    # progress on standard error (lines: not a terminal), the summary on standard output
    assert "[run of case.yaml]" in result.stderr and "100.0 %" in result.stderr
    assert "towed_body_depth_m" in result.stdout and "results in" in result.stdout
    expected = FIGURES | {"summary.json", "logs.nc", "diagram.dot"}
    if shutil.which("dot"):
        expected.add("diagram.png")
    summary = assert_result_folder(out, expected)
    assert summary["end_of_run"]["time_s"] == pytest.approx(3.0)
    assert summary["num_elements"] == 6
    assert summary["steady_tow"]["towed_body_depth_m"] > 20.0
    logs = load_logs(out / "logs.nc")
    towfish = logs["towfish_state"].sel(towfish_state_component="z").values
    assert np.all(np.abs(towfish - summary["steady_tow"]["towed_body_depth_m"]) < 1.0)
    assert "towed_system" in (out / "diagram.dot").read_text()


def test_installed_executable_runs_with_the_animation(tmp_path):
    executable = Path(sys.executable).parent / "tow-drake"
    assert executable.exists(), "pip install -e . installs the tow-drake console script"
    scenario = _scenario(tmp_path, SMALL)
    out = tmp_path / "animated"
    done = subprocess.run(
        [str(executable), "run", str(scenario), "--out", str(out), "--quiet"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert {"animation.html", "summary.json", "logs.nc"} <= {p.name for p in out.iterdir()}
    assert "Traceback" not in done.stderr
    assert "[run of" not in done.stderr and done.stdout == ""  # --quiet


def test_unknown_key_names_the_key_and_the_file_and_writes_nothing(tmp_path):
    scenario = _scenario(tmp_path, SMALL + "tow_sped: 2.0\n", "typo.yaml")
    out = tmp_path / "out"
    result = runner.invoke(app, ["run", str(scenario), "--out", str(out)])
    assert result.exit_code == 1
    assert "tow_sped" in result.stderr and "typo.yaml" in result.stderr
    assert "Traceback" not in result.output and isinstance(result.exception, SystemExit)
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["typo.yaml"]  # no scratch left


@pytest.mark.parametrize(
    ("text", "field", "accepted"),
    [
        ("duration: -5.0\n", "Scenario.duration", "(0, inf) s"),
        ("cable: {diameter: 0.0}\n", "CableParams.diameter", "(0, inf) m"),
        ("hydrodynamic_mismatch: 20.0\n", "Scenario.hydrodynamic_mismatch", "-0.9"),
    ],
    ids=["duration", "nested-cable", "mismatch"],
)
def test_value_out_of_range_names_field_value_and_range(tmp_path, text, field, accepted):
    scenario = _scenario(tmp_path, text, "bad.yaml")
    for command in (
        ["run", str(scenario), "--out", str(tmp_path / "out")],
        ["statics", str(scenario)],
    ):
        result = runner.invoke(app, command)
        assert result.exit_code == 1
        message = result.stderr
        assert field in message and accepted in message and "bad.yaml" in message
        assert message.startswith("error: ") and message.count("\n") == 1
    assert not (tmp_path / "out").exists()


def test_duration_option_is_validated_by_the_schema(tmp_path):
    scenario = _scenario(tmp_path, SMALL)
    result = runner.invoke(
        app, ["run", str(scenario), "--out", str(tmp_path / "out"), "--duration", "-1"]
    )
    assert result.exit_code == 1 and "Scenario.duration must be in (0, inf) s" in result.stderr


def test_missing_file_is_a_usage_error(tmp_path):
    result = runner.invoke(app, ["statics", str(tmp_path / "none.yaml")])
    assert result.exit_code == 2 and "does not exist" in result.output


def test_diverging_run_says_when_and_where_and_keeps_the_old_folder(tmp_path):
    scenario = _scenario(tmp_path, DIVERGING, "stiff.yaml")
    out = tmp_path / "out"
    result = runner.invoke(app, ["run", str(scenario), "--out", str(out), "-q"])
    assert result.exit_code == 1
    message = result.stderr
    assert "diverged" in message and "t = " in message and " s" in message
    assert "stiff.yaml" in message and message.count("\n") == 1  # what, one line
    assert not out.exists()
    # an earlier result of the same name stays as it was
    out.mkdir()
    (out / "summary.json").write_text("{}")
    result = runner.invoke(app, ["run", str(scenario), "--out", str(out), "-q"])
    assert result.exit_code == 1
    assert [p.name for p in out.iterdir()] == ["summary.json"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out", "stiff.yaml"]


def test_statics_text_and_json():
    path = LIBRARY / "straight_2ms.yaml"
    result = runner.invoke(app, ["statics", str(path), "--json", "--elements", "6"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    steady = solve_statics(dataclasses.replace(Scenario.from_yaml(path), num_elements=6))
    assert summary["towed_body_depth_m"] == pytest.approx(steady.towed_depth)
    assert summary["tow_speed_m_s"] == pytest.approx(2.0)
    assert summary["tow_point_tension_n"] == pytest.approx(np.linalg.norm(steady.towing_force))
    assert set(summary["towing_vehicle_trim"]) == {
        "pitch_deg",
        "thrust_n",
        "rudder_deg",
        "stern_plane_deg",
    }
    assert summary["towing_vehicle_trim"]["thrust_n"] > 0.0
    assert "elevator_deg" in summary["towfish_trim"]
    text = runner.invoke(app, ["statics", str(LIBRARY / "deep_tow_depressor.yaml")])
    assert text.exit_code == 0 and "towed_body_depth_m: 161" in text.stdout
    assert "towfish_trim" not in text.stdout  # a point body has no trim


def test_sweep_calls_run_sweep_with_the_options(tmp_path, monkeypatch):
    calls = []

    def run_sweep(sweep_path, out_dir, scheduler=None, workers=2, quiet=False):
        import pandas as pd

        calls.append((Path(sweep_path), Path(out_dir), scheduler, workers, quiet))
        return pd.DataFrame({"status": ["ok", "ok", "failed"]})

    try:  # the real one keeps the signature the command calls
        import inspect

        from tow_drake.sweeps import run_sweep as real

        assert list(inspect.signature(real).parameters)[:5] == list(
            inspect.signature(run_sweep).parameters
        )
    except ImportError:
        pass
    monkeypatch.setitem(sys.modules, "tow_drake.sweeps", types.SimpleNamespace(run_sweep=run_sweep))
    sweep = _scenario(tmp_path, "grid: {tow_speed: [1.5, 2.0]}\n", "sweep.yaml")
    out = tmp_path / "sweep"
    result = runner.invoke(
        app,
        ["sweep", str(sweep), "--out", str(out), "--scheduler", "tcp://h:8786", "--workers", "3"],
    )
    assert result.exit_code == 0, result.output
    assert calls == [(sweep, out, "tcp://h:8786", 3, False)]
    assert "3 cases: 2 ok, 1 failed" in result.stdout
    result = runner.invoke(app, ["sweep", str(sweep), "--out", str(out), "-q"])
    assert result.exit_code == 0 and calls[-1] == (sweep, out, None, 2, True)
    result = runner.invoke(app, ["sweep", str(sweep), "--out", str(out), "--workers", "0"])
    assert result.exit_code == 2  # usage error: workers in [1, inf)


def test_linearize_writes_the_model_and_its_modes(tmp_path):
    scenario = _scenario(tmp_path, STRAIGHT)
    out = tmp_path / "lin"
    result = runner.invoke(app, ["linearize", str(scenario), "--out", str(out), "--elements", "4"])
    assert result.exit_code == 0, result.output
    summary = assert_result_folder(
        out, {"linear_model.npz", "modes.md", "modes.csv", "summary.json"}
    )
    assert summary["outputs"] == {"towfish_depth": "m"}
    assert "towfish_depth_command" in summary["inputs"]
    assert summary["neutral_modes"] == ["along_track", "cross_track"]
    assert summary["steady_tow"]["tow_speed_m_s"] == pytest.approx(2.0)
    with np.load(out / "linear_model.npz") as saved:
        n = summary["num_states"]
        assert saved["A"].shape == (n, n) and saved["state_names"].shape == (n,)
        assert np.all(np.isfinite(saved["A"]))
    result = runner.invoke(
        app, ["linearize", str(scenario), "--out", str(out), "--output", "no_such_signal"]
    )
    assert result.exit_code == 1 and "no_such_signal" in result.stderr


def test_identify_recovers_the_roll_mode(tmp_path):
    out = tmp_path / "id"
    result = runner.invoke(app, ["identify", "--out", str(out), "--duration", "300", "-q"])
    assert result.exit_code == 0, result.output
    summary = assert_result_folder(
        out, {"poles.csv", "model.json", "validation.png", "summary.json"}
    )
    assert summary["fit_validation_percent"] >= 95.0 and summary["stable"]
    assert abs(summary["period_error_percent"]) < 1.0
    assert abs(summary["damping_error_percent"]) < 10.0
    assert len(summary["poles"]) == 2
    model = json.loads((out / "model.json").read_text())
    assert np.asarray(model["A"]).shape == (2, 2)


def test_progress_bar_is_tqdm_and_lines_elsewhere():
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource, Integrator

    from tow_drake.simulation import run_with_progress

    def ramp():
        builder = DiagramBuilder()
        integrator = builder.AddSystem(Integrator(1))
        source = builder.AddSystem(ConstantVectorSource([1.0]))
        builder.Connect(source.get_output_port(), integrator.get_input_port())
        return Simulator(builder.Build())

    bar = io.StringIO()
    run_with_progress(ramp(), 2.0, label="ramp", stream=bar, bar=True)
    assert "\r" in bar.getvalue() and "ramp: 100.0 %" in bar.getvalue()
    assert "t = 2.0/2.0 s" in bar.getvalue()
    lines = io.StringIO()  # not a terminal: lines, not a bar
    run_with_progress(ramp(), 2.0, label="ramp", stream=lines)
    assert "\r" not in lines.getvalue() and "[ramp]" in lines.getvalue()


def test_divergence_message_names_the_subsystem():
    from tow_drake.scenarios import Scenario, build_tow_system
    from tow_drake.simulation import locate_state

    system = build_tow_system(Scenario(num_elements=4)).diagram
    context = system.CreateDefaultContext()
    last = context.num_continuous_states() - 1
    assert locate_state(system, context, "continuous", 0).startswith("in system 'towing_vehicle'")
    assert "'towfish_controller'" in locate_state(system, context, "continuous", last)
    assert locate_state(system, context, "discrete", 0).startswith("in system 'cable'")

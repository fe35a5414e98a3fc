"""The vehicle manoeuvre script runs short and writes its results whole."""

import importlib.util
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[1] / "diagrams" / "vehicle_manoeuvre.py"


def _load():
    spec = importlib.util.spec_from_file_location("vehicle_manoeuvre", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_short_run_writes_plots_animation_and_summary(tmp_path):
    out = tmp_path / "run"
    assert _load().main(["--duration", "4", "--output-dir", str(out)]) == 0
    assert (out / "manoeuvre.png").stat().st_size > 10_000
    html = (out / "animation.html").read_text()
    assert "<html" in html.lower() and len(html) > 100_000
    summary = (out / "summary.txt").read_text()
    assert "thrust" in summary and "real time" in summary


def test_bad_duration_is_refused(tmp_path):
    with pytest.raises(SystemExit):
        _load().main(["--duration", "-1", "--output-dir", str(tmp_path / "x")])
    assert not (tmp_path / "x").exists()

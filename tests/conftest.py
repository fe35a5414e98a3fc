"""Shared fixtures for the tow_drake test suite."""

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import matplotlib
import pytest

matplotlib.use("Agg")

from tow_drake import CableParams, VehicleParams, WaterParams
from tow_drake.scenarios import Scenario, Schedule


@pytest.fixture
def sea_water() -> WaterParams:
    """Still sea water, 1025 kg/m^3, g = 9.81 m/s^2."""
    return WaterParams()


@pytest.fixture
def thesis_cable() -> CableParams:
    """The thesis tow cable (Table 1)."""
    return CableParams()


@pytest.fixture
def towing_vehicle_params() -> VehicleParams:
    """The thesis towing vehicle (Table 1)."""
    return VehicleParams.towing_vehicle()


@pytest.fixture
def towfish_params() -> VehicleParams:
    """The thesis towfish (Table 1)."""
    return VehicleParams.towfish()


def straight_tow_scenario(**fields) -> Scenario:
    """A Scenario of a straight, level tow: heading 0 (north) held, no towfish depth change.

    In place of the default scenario's 90 degree turn and 10 m depth step; ``fields`` set
    any field of :class:`~tow_drake.scenarios.Scenario`, these two included.
    """
    straight = {"heading": Schedule.constant(0.0), "towfish_depth_change": Schedule.constant(0.0)}
    return Scenario(**{**straight, **fields})


_REPO = Path(__file__).resolve().parents[1]


def load_script(relative_path: str) -> ModuleType:
    """Import a script such as ``"diagrams/towed_system.py"`` as a module (not run)."""
    path = _REPO / relative_path
    if str(path.parent) not in sys.path:  # the script's own folder, as when it is run
        sys.path.append(str(path.parent))
    spec = importlib.util.spec_from_file_location(path.stem + "_script", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture
def script():
    """``script("diagrams/x.py")`` imports that script; call its ``main(argv)``."""
    return load_script


def assert_result_folder(folder: Path, names: set[str]) -> dict:
    """Check a script's results folder: exactly ``names``, none empty, a Meshcat page.

    Returns the parsed ``summary.json``.
    """
    import json

    assert {p.name for p in folder.iterdir()} == names
    for name in names:
        assert (folder / name).stat().st_size > 0, name
    if "animation.html" in names:
        html = (folder / "animation.html").read_text(encoding="utf-8")
        assert "<html" in html.lower() and "meshcat" in html.lower()
    return json.loads((folder / "summary.json").read_text())


def central_difference(function, x, step: float):
    """Jacobian of ``function`` (array in, array out) at ``x`` by central differences.

    Column i is ``(function(x + step e_i) - function(x - step e_i)) / (2 step)``.
    """
    import numpy as np

    columns = []
    for i in range(x.size):
        offset = np.zeros(x.size)
        offset[i] = step
        columns.append((function(x + offset) - function(x - offset)) / (2 * step))
    return np.stack(columns, axis=1)

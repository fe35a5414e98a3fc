"""Shared fixtures for the tow_drake test suite."""

import matplotlib
import pytest

matplotlib.use("Agg")

from tow_drake import CableParams, VehicleParams, WaterParams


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

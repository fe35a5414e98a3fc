"""Parameter dataclasses: thesis defaults, derived quantities, validation, YAML."""

import math

import pytest

from tow_drake import CableParams, VehicleParams, WaterParams, load_params


def test_thesis_cable_derived_quantities(thesis_cable, sea_water):
    # design brief: A = 1.3203e-3 m^2, EA = 9.2418e6 N, EI = 970.97 N m^2,
    # 1.7163 kg/m, wet weight 3.5617 N/m; by hand from d = 0.041 m, E = 7e9 Pa.
    area = math.pi * 0.041**2 / 4
    assert thesis_cable.area == pytest.approx(1.3203e-3, rel=1e-4)
    assert thesis_cable.axial_stiffness == pytest.approx(9.2418e6, rel=1e-5)
    assert thesis_cable.bending_stiffness_value == pytest.approx(970.97, rel=1e-5)
    assert thesis_cable.mass_per_length == pytest.approx(1.7163, rel=1e-4)
    assert thesis_cable.wet_weight_per_length(sea_water) == pytest.approx(3.5617, rel=1e-4)
    assert thesis_cable.added_mass_per_length(sea_water) == pytest.approx(1025 * area)
    # axial wave speed sqrt(E / rho) = 2320 m/s: the stiff problem the brief names
    assert math.sqrt(7e9 / 1300) == pytest.approx(2320, rel=1e-3)


def test_bending_stiffness_can_be_set_apart_from_e_and_d():
    cable = CableParams(bending_stiffness=0.97097)
    assert cable.bending_stiffness_value == 0.97097
    assert cable.axial_stiffness == pytest.approx(9.2418e6, rel=1e-5)


def test_thesis_vehicles():
    towing = VehicleParams.towing_vehicle()
    fish = VehicleParams.towfish()
    assert (towing.length, towing.mass) == (8.2, 6950.0)
    assert towing.inertia == [397.04, 3969.8, 3069.1]
    assert (fish.length, fish.mass) == (3.3, 416.0)
    assert fish.center_of_mass == [1.0, 0.0, 0.12]


@pytest.mark.parametrize(
    ("factory", "kwargs", "message"),
    [
        (CableParams, {"length": -200.0}, r"CableParams.length must be in \(0, inf\) m"),
        (CableParams, {"diameter": 0.0}, r"CableParams.diameter must be in \(0, inf\)"),
        (CableParams, {"youngs_modulus": math.nan}, r"youngs_modulus must be finite"),
        (CableParams, {"normal_drag_coefficient": -1.0}, r"normal_drag_coefficient"),
        (CableParams, {"bending_stiffness": -1.0}, r"bending_stiffness must be in \[0, inf\)"),
        (WaterParams, {"density": -1.0}, r"WaterParams.density must be in \[0, inf\)"),
        (WaterParams, {"current": [1.0, 0.0]}, r"WaterParams.current must be a 3-vector"),
        (WaterParams, {"current": [math.nan, 0.0, 0.0]}, r"WaterParams.current must be finite"),
        (VehicleParams, {"mass": -5.0}, r"VehicleParams.mass must be in \(0, inf\) kg"),
        (VehicleParams, {"length": math.inf}, r"VehicleParams.length must be finite"),
        (VehicleParams, {"inertia": [1.0, 1.0, 3.0]}, r"triangle inequality"),
        (VehicleParams, {"inertia": [-1.0, 1.0, 1.0]}, r"inertia Ixx must be in \(0, inf\)"),
        (VehicleParams, {"center_of_mass": [0.0, math.nan, 0.0]}, r"center_of_mass"),
    ],
    ids=[
        "negative-length",
        "zero-diameter",
        "nan-modulus",
        "negative-drag",
        "negative-EI",
        "negative-density",
        "short-current",
        "nan-current",
        "negative-mass",
        "infinite-length",
        "inertia-triangle",
        "negative-inertia",
        "nan-com",
    ],
)
def test_bad_values_raise_value_error_naming_the_field(factory, kwargs, message):
    with pytest.raises(ValueError, match=message):
        factory(**kwargs)


def test_yaml_round_trip_and_validation(tmp_path):
    path = tmp_path / "cable.yaml"
    path.write_text("length: 150.0\nbending_stiffness: 0.97\ncurrent_free: 1\n")
    with pytest.raises(ValueError, match=r"unknown to the schema"):
        load_params(CableParams, filename=path)
    path.write_text("length: 150.0\nbending_stiffness: 0.97\n")
    cable = load_params(CableParams, filename=path)
    assert cable.length == 150.0 and cable.bending_stiffness == 0.97
    assert cable.diameter == 0.041  # default kept
    with pytest.raises(ValueError, match=r"CableParams.length must be in \(0, inf\)"):
        load_params(CableParams, data="length: -3.0")
    water = load_params(WaterParams, data="current: [1.0, 0.5, 0.0]")
    assert water.current == [1.0, 0.5, 0.0]
    fish = load_params(VehicleParams, data="mass: 400.0", defaults=VehicleParams.towfish())
    assert fish.mass == 400.0 and fish.length == 3.3


def test_thesis_towing_vehicle_inertia_is_kept_although_not_rigid_body():
    # Table 1 gives Iyy = 3969.8 > Ixx + Izz = 3466.1 kg m^2: kept verbatim, flagged.
    towing = VehicleParams.towing_vehicle()
    assert towing.allow_inertia_triangle_violation
    with pytest.raises(ValueError, match="triangle inequality"):
        VehicleParams(length=8.2, mass=6950.0, inertia=towing.inertia)


def test_nested_vehicle_yaml():
    text = "mass: 400.0\nhull: {crossflow_drag_coefficient: 1.0}\nactuators: {max_fin_angle: 0.3}\n"
    fish = load_params(VehicleParams, data=text, defaults=VehicleParams.towfish())
    assert fish.mass == 400.0 and fish.hull.crossflow_drag_coefficient == 1.0
    assert fish.actuators.max_fin_angle == 0.3 and not fish.actuators.has_propeller
    with pytest.raises(ValueError, match=r"ActuatorParams.max_fin_angle must be in"):
        load_params(VehicleParams, data="actuators: {max_fin_angle: 3.0}")
    with pytest.raises(ValueError, match=r"unknown to the schema"):
        load_params(VehicleParams, data="hull: {diamter: 0.2}")

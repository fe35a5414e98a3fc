"""Tests of the ANCF cable kernel: tangents, mass matrix, bad input."""

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg
from conftest import central_difference
from pydrake.autodiffutils import ExtractGradient, ExtractValue, InitializeAutoDiff

from tow_drake import CableParams, WaterParams
from tow_drake.cable import AncfCableModel, CableEnd, banded_to_dense, fixed_coordinate_mask

FD_STEP = 1e-6  # central-difference step on coordinates (m or -)
TANGENT_RTOL = 1e-6  # relative to the largest entry


def _perturbed_state(model: AncfCableModel, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    q = model.straight_configuration([0.0, 0.0, 0.0], [15.0, 3.0, 8.0])
    scale = np.tile([1.0, 1.0, 1.0, 0.1, 0.1, 0.1], model.num_nodes)
    q = q + 0.3 * rng.standard_normal(q.size) * scale
    v = 0.5 * rng.standard_normal(q.size)
    return q, v


@pytest.fixture
def damped_model() -> AncfCableModel:
    params = CableParams(length=20.0, axial_damping_ratio=0.1, bending_damping_ratio=0.05)
    return AncfCableModel(params, 4, WaterParams(current=[0.5, 0.2, 0.1]))


def test_stiffness_matches_finite_differences(damped_model: AncfCableModel) -> None:
    model = damped_model
    q, v = _perturbed_state(model)
    stiffness = banded_to_dense(model.stiffness_banded(q, v), 11, 11)
    numeric = -central_difference(lambda x: model.generalized_force(x, v), q, FD_STEP)
    assert np.max(np.abs(stiffness - numeric)) <= TANGENT_RTOL * np.max(np.abs(stiffness))


def test_damping_matches_finite_differences(damped_model: AncfCableModel) -> None:
    model = damped_model
    q, v = _perturbed_state(model)
    damping = banded_to_dense(model.damping_banded(q, v), 11, 11)
    numeric = -central_difference(lambda x: model.generalized_force(q, x), v, FD_STEP)
    assert np.max(np.abs(damping - numeric)) <= 1e-5 * np.max(np.abs(damping))


@pytest.mark.parametrize("num_elements", [0, -3, 2.0, "4", True], ids=repr)
def test_bad_element_count(num_elements: object) -> None:
    with pytest.raises(ValueError, match="num_elements"):
        AncfCableModel(CableParams(), num_elements)


def test_mass_matrix_total_mass_and_definiteness() -> None:
    params = CableParams()
    model = AncfCableModel(params, 10, WaterParams())
    mass = banded_to_dense(model.structural_mass_banded)
    for axis in range(3):
        translation = np.zeros(model.num_coordinates)
        translation[axis::6] = 1.0  # node positions move, gradients stay
        assert translation @ mass @ translation == pytest.approx(
            params.mass_per_length * params.length, rel=1e-12
        )
    assert np.allclose(mass, mass.T)
    assert np.linalg.eigvalsh(mass).min() > 0.0


def test_normal_added_mass_acts_only_across_the_cable() -> None:
    params = CableParams()
    water = WaterParams()
    model = AncfCableModel(params, 10, water)
    q = model.straight_configuration([0.0, 0.0, 0.0], [200.0, 0.0, 0.0])
    mass = banded_to_dense(model.mass_matrix_banded(q))
    along = np.zeros(model.num_coordinates)
    along[0::6] = 1.0
    across = np.zeros(model.num_coordinates)
    across[2::6] = 1.0
    total = params.length
    assert along @ mass @ along == pytest.approx(params.mass_per_length * total, rel=1e-12)
    assert across @ mass @ across == pytest.approx(
        (params.mass_per_length + params.added_mass_per_length(water)) * total, rel=1e-12
    )


def test_terminal_sinking_velocity() -> None:
    """Case 6: a horizontal cable sinking at sqrt(2 w / (rho d Cn)) feels no net force."""
    params = CableParams()
    water = WaterParams()
    model = AncfCableModel(params, 8, water)
    w = params.wet_weight_per_length(water)
    terminal = np.sqrt(2.0 * w / (water.density * params.diameter * params.normal_drag_coefficient))
    q = model.straight_configuration([0.0, 0.0, 50.0], [200.0, 0.0, 50.0])
    v = np.zeros(model.num_coordinates)
    v[2::6] = terminal  # every node sinks (NED +z) at the terminal speed
    force = model.generalized_force(q, v)
    weight = float(np.sum(model.gravity_force[2::6]))
    assert weight == pytest.approx(w * params.length, rel=1e-12)
    assert np.max(np.abs(force)) <= 1e-9 * weight
    # Slower: net downward force; faster: net upward.
    assert np.sum(model.generalized_force(q, 0.9 * v)[2::6]) > 0.0
    assert np.sum(model.generalized_force(q, 1.1 * v)[2::6]) < 0.0


def test_point_force_vector_and_positions() -> None:
    model = AncfCableModel(CableParams(length=10.0), 5, WaterParams())
    q = model.straight_configuration([0.0, 0.0, 0.0], [0.0, 8.0, 6.0])
    assert np.allclose(model.node_positions(q)[-1], [0.0, 8.0, 6.0])
    assert np.allclose(model.positions_at(q, [5.0]), [[0.0, 4.0, 3.0]])
    force = model.point_force_vector(3.0, [1.0, 2.0, 3.0])
    # Virtual work of a rigid translation equals the force's.
    translation = np.zeros(model.num_coordinates)
    translation[0::6] = 1.0
    assert force @ translation == pytest.approx(1.0)
    assert np.allclose(model.point_force_vector(10.0, [1.0, 2.0, 3.0])[-6:-3], [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="arc_length"):
        model.point_force_vector(11.0, [1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="start and end"):
        model.straight_configuration([1.0, 1.0, 1.0], [1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match="start"):
        model.straight_configuration([np.nan, 0.0, 0.0], [1.0, 1.0, 1.0])


STRING_FREQUENCY_RTOL = 1e-5  # the issue's 1e-3 %


def test_taut_cable_frequencies() -> None:
    """Case 3: 10 kN taut cable in air, pinned, no gravity, 20 elements."""
    params = CableParams()
    model = AncfCableModel(params, 20, WaterParams(density=0.0, gravity=0.0))
    tension = 1.0e4  # (N)
    strain = tension / model.axial_stiffness
    length = params.length
    q = model.straight_configuration([0.0, 0.0, 0.0], [length * (1 + strain), 0.0, 0.0])
    stiffness = banded_to_dense(model.stiffness_banded(q), 11, 11)
    mass = banded_to_dense(model.structural_mass_banded)
    free = ~fixed_coordinate_mask(20, "pinned", "pinned")
    eigenvalues = scipy.linalg.eigh(
        stiffness[np.ix_(free, free)], mass[np.ix_(free, free)], eigvals_only=True
    )
    frequencies = np.sqrt(eigenvalues) / (2 * np.pi)
    mu, ei = model.mass_per_length, model.bending_stiffness
    modes = np.arange(1, 6)
    # Taut string with bending correction; the string is stretched by `strain`, which
    # lowers every transverse frequency by 1 / sqrt(1 + strain) (0.054 %) against the
    # unstretched formula the issue quotes (0.190829 Hz ...).
    issue = (
        modes
        / (2 * length)
        * np.sqrt(tension / mu)
        * np.sqrt(1 + modes**2 * np.pi**2 * ei / (tension * length**2))
    )
    assert issue[:3] == pytest.approx([0.190829, 0.381672, 0.572542], abs=1e-6)
    expected = issue / np.sqrt(1 + strain)
    transverse = frequencies[0:10:2]  # each transverse mode appears in two planes
    assert np.allclose(frequencies[1:10:2], transverse, rtol=1e-9)
    assert np.allclose(transverse, expected, rtol=STRING_FREQUENCY_RTOL)
    axial_expected = 1 / (2 * length) * np.sqrt(model.axial_stiffness / mu)
    assert axial_expected == pytest.approx(5.80119, abs=1e-5)
    axial = frequencies[np.argmin(np.abs(frequencies - axial_expected))]
    # The assumed strain is linear per element, so the axial modes converge at O(l^2):
    # -4.3e-5 with 20 elements, -1.0e-5 with 40.
    assert axial == pytest.approx(axial_expected, rel=5e-5)


@pytest.mark.parametrize(
    ("added_mass", "transverse_scaled", "axial_scaled"),
    [("normal", True, False), ("isotropic", True, True), ("none", False, False)],
    ids=["normal", "isotropic", "none"],
)
def test_added_mass_models_on_the_taut_cable(
    added_mass: str, transverse_scaled: bool, axial_scaled: bool
) -> None:
    """Normal added mass lowers the transverse frequencies by sqrt(mu / (mu + m_a)) and
    leaves the axial ones; the isotropic approximation lowers both."""
    params = CableParams()
    water = WaterParams(gravity=0.0)  # weightless, to keep the cable straight
    model = AncfCableModel(params, 20, water, added_mass=added_mass)
    strain = 1.0e4 / model.axial_stiffness
    q = model.straight_configuration([0.0, 0.0, 0.0], [params.length * (1 + strain), 0, 0])
    free = ~fixed_coordinate_mask(20, "pinned", "pinned")
    stiffness = banded_to_dense(model.stiffness_banded(q), 11, 11)[np.ix_(free, free)]
    mass = banded_to_dense(model.mass_matrix_banded(q))[np.ix_(free, free)]
    frequencies = np.sqrt(scipy.linalg.eigh(stiffness, mass, eigvals_only=True)) / (2 * np.pi)
    air = AncfCableModel(params, 20, WaterParams(density=0.0, gravity=0.0))
    air_mass = banded_to_dense(air.structural_mass_banded)[np.ix_(free, free)]
    air_frequencies = np.sqrt(scipy.linalg.eigh(stiffness, air_mass, eigvals_only=True)) / (
        2 * np.pi
    )
    ratio = np.sqrt(params.mass_per_length / (params.mass_per_length + model.added_mass_per_length))
    expected_first = air_frequencies[0] * (ratio if transverse_scaled else 1.0)
    assert frequencies[0] == pytest.approx(expected_first, rel=1e-9)
    axial_air = 1 / (2 * params.length) * np.sqrt(model.axial_stiffness / params.mass_per_length)
    axial_expected = axial_air * (ratio if axial_scaled else 1.0)
    nearest = frequencies[np.argmin(np.abs(frequencies - axial_expected))]
    assert nearest == pytest.approx(axial_expected, rel=1e-4)


def test_sinking_cable_reaches_terminal_velocity_in_time() -> None:
    """Case 6 by integration: a horizontal cable released at rest in still water.

    Integrated with scipy's Radau and the analytic tangents as Jacobian; the cable stays
    straight and sinks as a rigid body, so v(t) = v_T tanh(t / tau) with
    tau = (mu + m_a) v_T / w.
    """
    params = CableParams()
    water = WaterParams()
    model = AncfCableModel(params, 4, water)
    w = params.wet_weight_per_length(water)
    terminal = np.sqrt(2.0 * w / (water.density * params.diameter * params.normal_drag_coefficient))
    tau = (params.mass_per_length + model.added_mass_per_length) * terminal / w
    size = model.num_coordinates
    q0 = model.straight_configuration([0.0, 0.0, 0.0], [params.length, 0.0, 0.0])

    def rhs(_t: float, y: np.ndarray) -> np.ndarray:
        q, v = y[:size], y[size:]
        return np.concatenate([v, model.accelerations(q, model.generalized_force(q, v))])

    def jacobian(_t: float, y: np.ndarray) -> np.ndarray:
        stiffness, damping = model.tangents(y[:size], y[size:])
        mass = banded_to_dense(model.mass_matrix_banded(y[:size]))
        top = np.hstack([np.zeros((size, size)), np.eye(size)])
        bottom = -np.linalg.solve(
            mass, np.hstack([banded_to_dense(stiffness, 11, 11), banded_to_dense(damping, 11, 11)])
        )
        return np.vstack([top, bottom])

    times = np.array([0.5, 1.0, 3.0]) * tau
    solution = scipy.integrate.solve_ivp(
        rhs,
        (0.0, times[-1]),
        np.concatenate([q0, np.zeros(size)]),
        method="Radau",
        jac=jacobian,
        t_eval=times,
        rtol=1e-8,
        atol=1e-10,
    )
    assert solution.success
    sink_speed = solution.y[size + 2 :: 6, :]  # z-velocity of every node
    expected = terminal * np.tanh(times / tau)
    assert np.allclose(sink_speed, expected[None, :], rtol=1e-5)


@pytest.mark.parametrize(
    ("end_a", "end_b", "fixed_a", "fixed_b"),
    [("pinned", "free", 3, 0), ("clamped", "free", 6, 0), ("pinned", "pinned", 3, 3)],
    ids=["pinned-free", "clamped-free", "pinned-pinned"],
)
def test_fixed_coordinate_mask(end_a: str, end_b: str, fixed_a: int, fixed_b: int) -> None:
    mask = fixed_coordinate_mask(5, end_a, end_b)
    assert mask.shape == (36,)
    assert mask[:6].sum() == fixed_a and mask[-6:].sum() == fixed_b
    assert not mask[6:-6].any()
    assert mask[:3].all() or fixed_a == 0


def test_cable_end_validation() -> None:
    with pytest.raises(ValueError, match="kind"):
        CableEnd("welded", position=[0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="position"):
        CableEnd("pinned")
    with pytest.raises(ValueError, match="tangent"):
        CableEnd("clamped", position=[0.0, 0.0, 0.0], tangent=[0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="drag_area"):
        CableEnd("free", drag_area=-1.0)
    clamp = CableEnd("clamped", position=[0.0, 0.0, 0.0], tangent=[3.0, 0.0, 4.0])
    assert np.allclose(clamp.tangent, [0.6, 0.0, 0.8])
    with pytest.raises(ValueError, match="end_b"):
        fixed_coordinate_mask(3, "pinned", "glued")


def test_autodiff_force_matches_float_force_and_tangents(damped_model: AncfCableModel) -> None:
    """The generic (object-array) path: same values, derivatives equal to K and D."""
    model = damped_model
    q, v = _perturbed_state(model)
    state = InitializeAutoDiff(np.concatenate([q, v])).ravel()
    force = model.generalized_force(state[: q.size], state[q.size :])
    assert force.dtype == np.dtype(object)
    values = ExtractValue(force).ravel()
    float_force = model.generalized_force(q, v)
    assert np.allclose(values, float_force, rtol=1e-12, atol=1e-9 * np.max(np.abs(float_force)))
    gradient = ExtractGradient(force)
    stiffness, damping = model.tangents(q, v)
    assert np.allclose(-gradient[:, : q.size], banded_to_dense(stiffness, 11, 11), atol=1e-9)
    assert np.allclose(-gradient[:, q.size :], banded_to_dense(damping, 11, 11), atol=1e-9)


def test_potential_energy_is_the_potential_of_the_conservative_forces() -> None:
    """-dV/dq = elastic force + weight less buoyancy, with V = strain energy + gravity."""
    model = AncfCableModel(CableParams(length=20.0), 4, WaterParams())
    q, _ = _perturbed_state(model)
    numeric = central_difference(lambda x: np.array([model.potential_energy(x)]), q, FD_STEP)[0]
    conservative = model.elastic_force(q) + model.gravity_force
    assert np.max(np.abs(-numeric - conservative)) <= 1e-6 * np.max(np.abs(conservative))
    assert model.potential_energy(q) == pytest.approx(
        model.elastic_energy(q) + model.gravity_potential(q), rel=1e-12
    )
    straight = model.straight_configuration([0.0, 0.0, 0.0], [20.0, 0.0, 0.0])
    assert model.elastic_energy(straight) == pytest.approx(0.0, abs=1e-12)


def test_axial_damping_ratio_definition() -> None:
    """zeta_k = zeta_a omega_k / omega_a for the axial modes, omega_a = (pi / l) sqrt(EA / mu)."""
    zeta = 0.05
    params = CableParams(axial_damping_ratio=zeta)
    model = AncfCableModel(params, 20, WaterParams(density=0.0, gravity=0.0))
    strain = 1.0e4 / model.axial_stiffness
    q = model.straight_configuration([0.0, 0.0, 0.0], [params.length * (1 + strain), 0, 0])
    stiffness, damping = model.tangents(q)
    axial = np.zeros(model.num_coordinates, dtype=bool)
    axial[0::3] = True  # x-components of r and r' (the cable lies along x)
    axial &= ~fixed_coordinate_mask(20, "pinned", "pinned")
    pick = np.ix_(axial, axial)
    k = banded_to_dense(stiffness, 11, 11)[pick]
    c = banded_to_dense(damping, 11, 11)[pick]
    m = banded_to_dense(model.structural_mass_banded)[pick]
    omega_squared, shapes = scipy.linalg.eigh(k, m)
    omega = np.sqrt(omega_squared)
    ratios = np.einsum("ik,ij,jk->k", shapes, c, shapes) / (2.0 * omega)  # shapes M-normalised
    omega_element = (
        np.pi / model.element_length * np.sqrt(model.axial_stiffness / params.mass_per_length)
    )
    physical = slice(1, 4)  # skip the stabilised breathing mode (lowest)
    assert np.allclose(ratios[physical], zeta * omega[physical] / omega_element, rtol=1e-6)
    assert omega[1] / (2 * np.pi) == pytest.approx(5.80119, rel=1e-4)

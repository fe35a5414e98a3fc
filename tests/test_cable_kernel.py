"""Tests of the ANCF cable kernel: tangents, mass matrix, bad input."""

import numpy as np
import pytest

from tow_drake import CableParams, WaterParams
from tow_drake.cable import AncfCableModel, banded_to_dense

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
    numeric = np.zeros_like(stiffness)
    for i in range(q.size):
        dq = np.zeros(q.size)
        dq[i] = FD_STEP
        numeric[:, i] = -(model.generalized_force(q + dq, v) - model.generalized_force(q - dq, v))
    numeric /= 2 * FD_STEP
    assert np.max(np.abs(stiffness - numeric)) <= TANGENT_RTOL * np.max(np.abs(stiffness))


def test_damping_matches_finite_differences(damped_model: AncfCableModel) -> None:
    model = damped_model
    q, v = _perturbed_state(model)
    damping = banded_to_dense(model.damping_banded(q, v), 11, 11)
    numeric = np.zeros_like(damping)
    for i in range(q.size):
        dv = np.zeros(q.size)
        dv[i] = FD_STEP
        numeric[:, i] = -(model.generalized_force(q, v + dv) - model.generalized_force(q, v - dv))
    numeric /= 2 * FD_STEP
    assert np.max(np.abs(damping - numeric)) <= 1e-5 * np.max(np.abs(damping))


@pytest.mark.parametrize("num_elements", [0, -3, 2.0, "4", True], ids=repr)
def test_bad_element_count(num_elements: object) -> None:
    with pytest.raises(ValueError, match="num_elements"):
        AncfCableModel(CableParams(), num_elements)

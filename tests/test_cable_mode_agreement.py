"""Both modes of AncfCable against the references of cases 2 and 3 (issue 3).

Case 2: the elastic catenary (level pins 150 m apart, 200 m of cable in sea water, bending
stiffness reduced 1000-fold, 20 elements) by ``solve_static`` in both modes and by a
dynamic run of the discrete mode that settles to it. Case 3: the 10 kN taut cable in air
(pinned, no gravity, 20 elements): the frequencies of ``AncfCable.linearize`` (continuous
mode) and the period of the first transverse mode in a discrete run.
"""

import numpy as np
import pytest
import scipy.linalg
from pydrake.systems.analysis import Simulator
from test_cable_statics import irvine_catenary

from tow_drake import CableParams, WaterParams
from tow_drake.cable import banded_to_dense, fixed_coordinate_mask
from tow_drake.cable.system import AncfCable

NUM_ELEMENTS = 20

# ---- case 2
CATENARY_SPAN = 150.0  # (m) level pins
CATENARY_CABLE = CableParams(bending_stiffness=0.97097)  # EI reduced 1000-fold (N m^2)
CATENARY_SAG_TOL = 1e-3  # (m) issue 3, against Irvine's elastic catenary
CATENARY_H_RTOL = 1e-5  # issue 3 (0.001 %)
# The two modes run the same kernel statics; they differ only in how the end force is read
# (continuous: from the state and inputs; discrete: stored in the state at the solve).
# Measured: identical node positions, H differing by 7e-10 N.
MODES_POSITION_TOL = 1e-9  # (m)
MODES_H_RTOL = 1e-9
STEP = 0.05  # (s) discrete step of the dynamic run
# The dynamic run starts from two straight halves meeting 66.1 m below mid-span (a 7.3 m
# perturbation of the sag) and settles under the quadratic water drag. Measured (20
# elements, 0.05 s, rho_inf 0.8): mid-span within 6.6 mm of the reference over 100-200 s,
# 0.2 mm over 600-800 s. The horizontal tension keeps an oscillation at 2.27 Hz: the
# kernel's axial-stabilisation ("breathing") mode, which moves no node and so is not damped
# by the drag, only by the step's numerical dissipation (amplitude 0.81 % of H over
# 100-200 s, 0.09 % over 500-600 s, 0.03 % over 780-800 s); its mean over a window is H.
SETTLE_DURATION = 800.0  # (s)
SETTLE_WINDOW = 20.0  # (s) sampled at every step at the end of the run (45 breathing periods)
SETTLED_SAG_TOL = 3e-3  # (m) "within a few mm": residual swing plus 0.1 mm discretisation
SETTLED_H_RTOL = 1e-3  # (0.1 %) every sample of the window (breathing-mode amplitude)
SETTLED_MEAN_H_RTOL = 1e-5  # the window mean: the static bar

# ---- case 3
STRING_TENSION = 1.0e4  # (N)
NO_GRAVITY_AIR = WaterParams(density=0.0, gravity=0.0)
STRING_FREQUENCY_RTOL = 1e-5  # issue 3 (1e-3 %), against the stretched string
KERNEL_FREQUENCY_RTOL = 1e-9  # same tangents and mass: round-off (measured 2e-12)
AXIAL_FREQUENCY_RTOL = 5e-5  # the axial modes converge at O(l^2): -4.3e-5 with 20 elements
# Generalized-alpha with rho_inf = 1 (alpha_m = alpha_f = gamma = 1/2, beta = 1/4) is the
# trapezoidal rule for a linear mode: its discrete frequency obeys tan(w_d h / 2) = w h / 2,
# a period elongation of about (w h)^2 / 12 (3.0e-4 for the first mode at 0.05 s) and no
# amplitude error. The bar on the measured elongation, and on its departure from that
# prediction (zero-crossing interpolation, the 5 mm amplitude's tension rise (~1e-6),
# other modes in the initial sine).
MODE_AMPLITUDE = 0.005  # (m) initial transverse displacement at mid-span
PERIOD_ERROR_BOUND = 5e-4  # elongation, discrete against continuous (2.98e-4 at 0.05 s)
PERIOD_PREDICTION_TOL = 1e-5  # |measured - predicted| (measured 6e-7 at 0.05 and 0.025 s)
PERIODS_MEASURED = 10


def _catenary_reference() -> tuple[float, float]:
    """Irvine's (H (N), mid-span sag (m)) for case 2."""
    return irvine_catenary(
        CATENARY_SPAN,
        CATENARY_CABLE.length,
        CATENARY_CABLE.wet_weight_per_length(WaterParams()),
        CATENARY_CABLE.axial_stiffness,
    )


def _catenary_system(time_step: float):
    cable = AncfCable(CATENARY_CABLE, NUM_ELEMENTS, WaterParams(), time_step=time_step)
    context = cable.CreateDefaultContext()
    cable.GetInputPort("end_a_kinematics").FixValue(context, np.zeros(6))
    cable.GetInputPort("end_b_kinematics").FixValue(
        context, np.array([CATENARY_SPAN, 0.0, 0.0, 0.0, 0.0, 0.0])
    )
    return cable, context


def _mid_span(cable: AncfCable, context) -> np.ndarray:
    q, _ = cable.get_coordinates(context)
    return cable.model.positions_at(q, [cable.params.length / 2.0])[0]


def _horizontal_tension(cable: AncfCable, context) -> float:
    return float(cable.GetOutputPort("end_a_force").Eval(context)[0])


def _static_answer(time_step: float) -> tuple[np.ndarray, float, np.ndarray]:
    cable, context = _catenary_system(time_step)
    cable.solve_static(context)
    nodes = cable.GetOutputPort("node_positions").Eval(context).copy()
    return nodes, _horizontal_tension(cable, context), _mid_span(cable, context)


def test_case2_static_catenary_is_the_same_in_both_modes() -> None:
    h_ref, sag_ref = _catenary_reference()
    continuous_nodes, continuous_h, continuous_mid = _static_answer(0.0)
    discrete_nodes, discrete_h, discrete_mid = _static_answer(STEP)
    assert np.max(np.abs(discrete_nodes - continuous_nodes)) <= MODES_POSITION_TOL
    assert discrete_h == pytest.approx(continuous_h, rel=MODES_H_RTOL)
    # Both meet the case-2 bar (measured: sag +0.091 mm, H -1.3e-6 relative).
    for h, mid in ((continuous_h, continuous_mid), (discrete_h, discrete_mid)):
        assert abs(mid[2] - sag_ref) < CATENARY_SAG_TOL
        assert h == pytest.approx(h_ref, rel=CATENARY_H_RTOL)


def _two_straight_halves(cable: AncfCable) -> np.ndarray:
    """Coordinates of the cable as two unstretched straight halves between the pins.

    The halves meet below mid-span at depth sqrt((L / 2)^2 - (span / 2)^2) (m, NED +z).
    """
    half = cable.params.length / 2.0
    bottom = np.array([CATENARY_SPAN / 2.0, 0.0, np.sqrt(half**2 - (CATENARY_SPAN / 2.0) ** 2)])
    far_pin = np.array([CATENARY_SPAN, 0.0, 0.0])
    q = np.zeros(cable.num_coordinates)
    for node, arc in enumerate(cable.model.node_arc_lengths()):
        if arc <= half:
            position, tangent = bottom * arc / half, bottom / half
        else:
            tangent = (far_pin - bottom) / half
            position = bottom + tangent * (arc - half)
        q[6 * node : 6 * node + 3] = position
        q[6 * node + 3 : 6 * node + 6] = tangent
    return q


def test_case2_discrete_run_settles_to_the_catenary() -> None:
    """From two straight halves (sag 66.1 m) the water drag damps the swing to the catenary."""
    h_ref, sag_ref = _catenary_reference()
    static_nodes, _, _ = _static_answer(0.0)
    cable, context = _catenary_system(STEP)
    cable.set_coordinates(context, _two_straight_halves(cable))
    start_sag = _mid_span(cable, context)[2]
    assert start_sag - sag_ref > 7.0  # (m) a large perturbation
    simulator = Simulator(cable, context)
    simulator.AdvanceTo(SETTLE_DURATION - SETTLE_WINDOW)
    window = SETTLE_DURATION - SETTLE_WINDOW + STEP * np.arange(1, round(SETTLE_WINDOW / STEP) + 1)
    tensions = []
    for time in window:
        simulator.AdvanceTo(time)
        tensions.append(_horizontal_tension(cable, context))
    tensions = np.array(tensions)
    mid = _mid_span(cable, context)
    reference_mid = np.array([CATENARY_SPAN / 2.0, 0.0, sag_ref])
    assert np.linalg.norm(mid - reference_mid) < SETTLED_SAG_TOL
    nodes = cable.GetOutputPort("node_positions").Eval(context)
    assert np.max(np.abs(nodes - static_nodes)) < SETTLED_SAG_TOL
    assert np.max(np.abs(tensions / h_ref - 1.0)) < SETTLED_H_RTOL
    assert np.mean(tensions) == pytest.approx(h_ref, rel=SETTLED_MEAN_H_RTOL)


def _taut_cable(time_step: float, spectral_radius: float = 0.8):
    """Case 3: pinned ends stretched to 10 kN along +x, straight and at rest."""
    params = CableParams()
    cable = AncfCable(
        params,
        NUM_ELEMENTS,
        NO_GRAVITY_AIR,
        time_step=time_step,
        spectral_radius=spectral_radius,
    )
    context = cable.CreateDefaultContext()
    strain = STRING_TENSION / cable.model.axial_stiffness
    end_b = np.array([params.length * (1.0 + strain), 0.0, 0.0])
    cable.GetInputPort("end_a_kinematics").FixValue(context, np.zeros(6))
    cable.GetInputPort("end_b_kinematics").FixValue(context, np.concatenate([end_b, np.zeros(3)]))
    cable.set_straight(context, np.zeros(3), end_b)
    return cable, context, strain


def _string_frequencies(cable: AncfCable, strain: float, modes: np.ndarray) -> np.ndarray:
    """Stretched taut string with the bending correction (Hz), as tests/test_cable_kernel.py."""
    length, mu, ei = cable.params.length, cable.model.mass_per_length, cable.model.bending_stiffness
    unstretched = (
        modes
        / (2.0 * length)
        * np.sqrt(STRING_TENSION / mu)
        * np.sqrt(1.0 + modes**2 * np.pi**2 * ei / (STRING_TENSION * length**2))
    )
    return unstretched / np.sqrt(1.0 + strain)


def _kernel_frequencies(cable: AncfCable, context) -> np.ndarray:
    """Generalized eigenvalues of the kernel's K and M on the free coordinates (Hz)."""
    q, _ = cable.get_coordinates(context)
    model = cable.model
    free = ~fixed_coordinate_mask(NUM_ELEMENTS, "pinned", "pinned")
    stiffness = banded_to_dense(model.stiffness_banded(q), 11, 11)[np.ix_(free, free)]
    mass = banded_to_dense(model.structural_mass_banded)[np.ix_(free, free)]
    return np.sqrt(scipy.linalg.eigh(stiffness, mass, eigvals_only=True)) / (2.0 * np.pi)


def _linearized_frequencies(cable: AncfCable, context) -> np.ndarray:
    """Positive imaginary parts of the eigenvalues of A from AncfCable.linearize (Hz)."""
    a_matrix, _ = cable.linearize(context)
    eigenvalues = np.linalg.eigvals(a_matrix)
    oscillating = eigenvalues.imag > 1e-6  # (rad/s) drop the pinned ends' zero rows
    # Undamped in air: the eigenvalues are imaginary (measured |Re| < 1e-12 1/s).
    assert np.max(np.abs(eigenvalues.real)) < 1e-8
    return np.sort(eigenvalues.imag[oscillating]) / (2.0 * np.pi)


def test_case3_linearized_frequencies_match_the_string_and_the_kernel() -> None:
    cable, context, strain = _taut_cable(0.0)
    frequencies = _linearized_frequencies(cable, context)
    transverse = frequencies[0:10:2]  # each transverse mode appears in two planes
    assert np.allclose(frequencies[1:10:2], transverse, rtol=1e-9)
    expected = _string_frequencies(cable, strain, np.arange(1, 6))
    assert np.allclose(transverse, expected, rtol=STRING_FREQUENCY_RTOL)
    kernel = _kernel_frequencies(cable, context)
    assert np.allclose(frequencies[:10], kernel[:10], rtol=KERNEL_FREQUENCY_RTOL)
    axial_expected = np.sqrt(cable.model.axial_stiffness / cable.model.mass_per_length) / (
        2.0 * cable.params.length
    )
    axial = frequencies[np.argmin(np.abs(frequencies - axial_expected))]
    assert axial == pytest.approx(axial_expected, rel=AXIAL_FREQUENCY_RTOL)


def _trapezoidal_period_elongation(frequency: float, time_step: float) -> float:
    """Relative period error of the trapezoidal rule on an undamped linear mode."""
    omega_h = 2.0 * np.pi * frequency * time_step
    return omega_h / (2.0 * np.arctan(omega_h / 2.0)) - 1.0


def _first_mode_period(time_step: float, num_periods: int, period_guess: float) -> float:
    """Period of mid-span transverse motion (s) from a half-sine start, rho_inf = 1.

    Zero crossings of the mid-span node's y, linearly interpolated between steps.
    """
    cable, context, _ = _taut_cable(time_step, spectral_radius=1.0)
    q, _ = cable.get_coordinates(context)
    length = cable.params.length
    arc = cable.model.node_arc_lengths()
    q[1::6] += MODE_AMPLITUDE * np.sin(np.pi * arc / length)  # y of each node
    q[4::6] += MODE_AMPLITUDE * np.pi / length * np.cos(np.pi * arc / length)  # dy/dx
    cable.set_coordinates(context, q)
    mid_y = 6 * (NUM_ELEMENTS // 2) + 1
    simulator = Simulator(cable, context)
    times = time_step * np.arange(round(num_periods * period_guess / time_step) + 1)
    displacement = [q[mid_y]]
    for time in times[1:]:
        simulator.AdvanceTo(time)
        displacement.append(cable.get_coordinates(context)[0][mid_y])
    displacement = np.array(displacement)
    crossing = np.flatnonzero(np.sign(displacement[:-1]) != np.sign(displacement[1:]))
    crossing_times = times[crossing] - displacement[crossing] * time_step / (
        displacement[crossing + 1] - displacement[crossing]
    )
    assert crossing.size >= 2 * num_periods - 1
    return 2.0 * (crossing_times[-1] - crossing_times[0]) / (crossing.size - 1)


@pytest.mark.parametrize("time_step", [0.05, 0.025], ids=["50ms", "25ms"])
def test_case3_discrete_first_mode_period(time_step: float) -> None:
    """The discrete mode's first transverse period against the continuous frequency."""
    cable, context, _ = _taut_cable(0.0)
    frequency = _linearized_frequencies(cable, context)[0]
    period = _first_mode_period(time_step, PERIODS_MEASURED, 1.0 / frequency)
    elongation = period * frequency - 1.0
    predicted = _trapezoidal_period_elongation(frequency, time_step)
    assert 0.0 < elongation < PERIOD_ERROR_BOUND
    assert abs(elongation - predicted) < PERIOD_PREDICTION_TOL

"""The ship's wave motion as inputs of the linear towed system (tow_drake.scenarios.linear_tow).

(a) folding a value input and its rate input into one: a base-excited mass-spring-damper
against its transfer function (c s + k) / (m s^2 + c s + k), and a rate with feedthrough
refused; (b) the six inputs exist on a ship tow only; (c) the linear model of the ship
tow in still water against the nonlinear Diagram, its zero wave-motion source replaced by
a small sinusoidal heave, roll and pitch with their rates.
"""

import dataclasses

import control
import numpy as np
import pytest
from conftest import straight_tow_scenario
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import BasicVector, LeafSystem

from tow_drake.linearization import LinearModel
from tow_drake.scenarios import (
    SHIP_MOTION_INPUTS,
    SHIP_MOTION_RATES,
    build_tow_system,
    configure_integrator,
    linearize_tow_system,
    set_initial_state,
    steady_tow_system,
    tow_signals,
)
from tow_drake.scenarios import tow_system as tow_system_module
from tow_drake.sea.ship_motion import WAVE_MOTION_SIZE

SINE_TOL = 0.05  # linear against nonlinear towfish depth, 120 s, of its largest excursion
# (measured 2.7 %; 2.0 % against the continuous cable, the nonlinearity at these
# amplitudes, the rest the explicit tie's force held over its 20 ms step)
FOLD_RTOL = 1e-9  # folded transfer against H_value + s H_rate of the six-input model
# Small motions at wave frequencies (SS4's band 0.42-0.70 rad/s): the stern moves 2.5 cm
# vertically by the heave, 2.8 cm by the pitch on its 138 m lever arm (and 1.2 mm along
# track), 1.8 cm sideways by the roll on its 6 m drop below the centre of gravity. Each
# starts at zero (its rate does not), as the nonlinear run starts at the steady tow.
AMPLITUDES = np.array([0.025, 0.003, 2e-4])  # heave (m), roll, pitch (rad)
FREQUENCIES = np.array([0.6, 0.45, 0.5])  # (rad/s)
PHASES = np.zeros(3)  # (rad)
NONLINEAR_CABLE = {"tie": "explicit", "cable_time_step": 0.02}  # ends pinned, as linearised


class SinusoidalShipMotion(LeafSystem):
    """[a sin(w t + p), a w cos(w t + p)]: heave (m), roll, pitch (rad), then their rates.

    A wave-motion source (the ``wave_motion`` layout of
    :class:`~tow_drake.sea.ship_motion.ShipTowPoint`) whose rates are the derivatives of
    its values.
    """

    def __init__(self, amplitudes, frequencies, phases):
        super().__init__()
        self._amplitudes = np.asarray(amplitudes, dtype=float)
        self._frequencies = np.asarray(frequencies, dtype=float)
        self._phases = np.asarray(phases, dtype=float)
        self.DeclareVectorOutputPort("wave_motion", WAVE_MOTION_SIZE, self._calc)

    def values(self, time: np.ndarray) -> np.ndarray:
        """Heave, roll and pitch at ``time`` (s), shape (len(time), 3)."""
        arguments = self._frequencies * np.asarray(time)[:, None] + self._phases
        return self._amplitudes * np.sin(arguments)

    def _calc(self, context, output: BasicVector) -> None:
        argument = self._frequencies * context.get_time() + self._phases
        output.SetFromVector(
            np.concatenate(
                [
                    self._amplitudes * np.sin(argument),
                    self._amplitudes * self._frequencies * np.cos(argument),
                ]
            )
        )


# ---- (a) folding a rate input ---------------------------------------------------------


def test_folded_rate_input_is_the_base_excited_oscillator():
    """m x'' = -k (x - u) - c (x' - u'): base position u and base velocity u' as two inputs,
    folded into one, give (c s + k) / (m s^2 + c s + k) exactly."""
    mass, stiffness, damping = 2.0, 50.0, 3.0
    model = LinearModel(
        A=[[0.0, 1.0], [-stiffness / mass, -damping / mass]],
        B=[[0.0, 0.0], [stiffness / mass, damping / mass]],
        C=[[1.0, 0.0]],
        D=[[0.0, 0.0]],
        state_names=["x", "v"],
        input_names=["base", "base_rate"],
        output_names=["x"],
        input_units=["m", "m/s"],
    )
    folded = model.fold_rate_inputs({"base": "base_rate"})
    assert folded.input_names == ["base"] and folded.input_units == ["m"]
    assert folded.state_names == ["x", "v (shifted)"]
    s = 1j * np.array([0.1, 1.0, 5.0, 20.0])
    expected = (damping * s + stiffness) / (mass * s**2 + damping * s + stiffness)
    response = folded.to_control()(s, squeeze=False)[0, 0]
    np.testing.assert_allclose(response, expected, rtol=1e-12)


def test_folding_refuses_a_rate_with_feedthrough_and_unknown_names():
    model = LinearModel(
        A=[[-1.0]],
        B=[[1.0, 2.0]],
        C=[[1.0], [0.0]],
        D=[[0.0, 0.0], [0.0, 0.5]],
        state_names=["x"],
        input_names=["u", "u_rate"],
        output_names=["x", "force"],
    )
    with pytest.raises(ValueError, match=r"rate inputs feed the outputs \['force'\]"):
        model.fold_rate_inputs({"u": "u_rate"})
    with pytest.raises(ValueError, match=r"no input named 'w_rate'"):
        model.fold_rate_inputs({"u": "w_rate"})
    with pytest.raises(ValueError, match=r"distinct inputs"):
        model.fold_rate_inputs({"u": "u"})


# ---- (b) the inputs ---------------------------------------------------------------------


@pytest.fixture(scope="module")
def ship_tow():
    return steady_tow_system(straight_tow_scenario(towing_end="ship", num_elements=10))


def test_the_ship_motion_inputs_exist_on_a_ship_tow_only(ship_tow):
    _, system, context = ship_tow
    names = [name for name, _ in SHIP_MOTION_INPUTS]
    inputs, _ = tow_signals(system, context)
    assert set(names) <= set(inputs)
    assert set(SHIP_MOTION_RATES) | set(SHIP_MOTION_RATES.values()) == set(names)
    _, track, track_context = steady_tow_system(
        straight_tow_scenario(towing_end="track", towing_depth=3.0, num_elements=4)
    )
    assert not set(names) & set(tow_signals(track, track_context)[0])


# ---- (c) against the nonlinear Diagram --------------------------------------------------


def test_linear_ship_tow_predicts_the_towfish_depth_under_sinusoidal_ship_motion(
    ship_tow, monkeypatch
):
    """Heave, roll and pitch, each a sinusoid at its own wave frequency, from t = 0 at the
    steady tow: the folded linear model (inputs heave, roll, pitch) against the nonlinear
    Diagram over 120 s, within :data:`SINE_TOL` of the largest depth excursion; the
    nonlinear cable discrete with its ends pinned to the tow points (explicit tie, 20 ms),
    as the linearised continuous cable's are. The pitch moves the towfish through the tow
    point's heave and surge on the lever arm; to first order the roll does not move it at
    all (the steady tow is symmetric port to starboard). The folded model's transfer is the
    six-input one's H_value + s H_rate."""
    statics, system, context = ship_tow
    linear = linearize_tow_system(
        system,
        context,
        inputs=[name for name, _ in SHIP_MOTION_INPUTS],
        outputs=["towfish_depth"],
    )
    folded = linear.without_neutral_modes().fold_rate_inputs(SHIP_MOTION_RATES)
    s = 1j * FREQUENCIES
    response = folded.to_control()(s, squeeze=False)[0]  # (heave, roll, pitch) x frequency
    six = linear.without_neutral_modes().to_control()(s, squeeze=False)[0]
    np.testing.assert_allclose(response, six[:3] + s * six[3:], rtol=FOLD_RTOL)
    assert np.all(np.abs(response[1]) < 1e-9 * np.abs(response[0]))  # roll: no linear path
    source = SinusoidalShipMotion(AMPLITUDES, FREQUENCIES, PHASES)
    real_source = tow_system_module.ConstantVectorSource

    def wave_motion_source(value):
        if np.shape(value) == (WAVE_MOTION_SIZE,) and not np.any(value):
            return source
        return real_source(value)

    monkeypatch.setattr(tow_system_module, "ConstantVectorSource", wave_motion_source)
    scenario = dataclasses.replace(system.scenario, **NONLINEAR_CABLE)
    driven = build_tow_system(scenario, towfish_depth=statics.towed_depth)
    monkeypatch.undo()
    assert driven.ship.motion is source, "the zero wave-motion source was not replaced"
    simulator = Simulator(driven.diagram)
    driven_context = simulator.get_mutable_context()
    set_initial_state(driven, driven_context, statics)
    configure_integrator(simulator, driven.scenario)
    times = np.arange(0.0, 120.0 + 1e-9, 0.5)
    fish = driven.towfish
    fish_context = fish.GetMyContextFromRoot(driven_context)
    nonlinear = []
    for time in times:
        simulator.AdvanceTo(time)
        nonlinear.append(fish.GetOutputPort("state").Eval(fish_context)[2])
    nonlinear = np.array(nonlinear) - statics.towfish_eta[2]
    values = source.values(times)
    predicted = np.ravel(control.forced_response(folded.to_control(), times, values.T).outputs)
    error = np.max(np.abs(predicted - nonlinear))
    excursion = np.max(np.abs(nonlinear))
    print(f"towfish depth: largest excursion {excursion:.4g} m, max |lin - nonlin| {error:.3g} m")
    assert excursion > 1e-3  # (m) the towfish moves
    assert error < SINE_TOL * excursion

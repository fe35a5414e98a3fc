"""The linear model of the whole towed system (tow_drake.scenarios.linear_tow).

(a) a Diagram of LTI systems linearises to its own A, B, C, D; (b) the linear model's
response to small steps against the nonlinear Diagram; (c) the assembled model against
central differences of the whole Diagram's derivative; (d) the cable's transverse and
axial families through the same assembly against the string and rod references; (e) bad
input; (f) the closed loop with the default controllers is stable but for its neutral
modes.
"""

import dataclasses

import control
import numpy as np
import pytest
from conftest import straight_tow_scenario
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, OutputPortIndex
from pydrake.systems.primitives import (
    ConstantVectorSource,
    Demultiplexer,
    LinearSystem,
    MatrixGain,
    Multiplexer,
)
from test_cable_mode_agreement import (
    AXIAL_FREQUENCY_RTOL,
    NO_GRAVITY_AIR,
    STRING_FREQUENCY_RTOL,
    STRING_TENSION,
)

from tow_drake import CableParams
from tow_drake.cable import AncfCable
from tow_drake.linearization import drake_linearize, linearize_diagram, modal_analysis
from tow_drake.scenarios import (
    Schedule,
    configure_integrator,
    linearize_tow_system,
    solve_statics,
    steady_tow_system,
)

FD_RTOL = 1e-5  # the bar: assembled model against central differences
STEP_TOL = 0.05  # the bar: linear against nonlinear step response, 60 s
NEUTRAL_TOL = 1e-7  # (1/s) |lambda| of the neutral modes (measured below 1e-13)


def _steady(num_elements: int, **changes):
    scenario = straight_tow_scenario(
        cable_time_step=0.0,
        integrator="runge_kutta3",
        num_elements=num_elements,
        **changes,
    )
    statics = solve_statics(scenario)
    return scenario, statics


def _built(scenario, statics, depth_offset: float = 0.0):
    _, system, context = steady_tow_system(
        scenario, statics, towfish_depth=statics.towed_depth + depth_offset
    )
    return system, context


@pytest.fixture(scope="module")
def ten():
    scenario, statics = _steady(10)
    return scenario, statics


# ---- (a) round trip ---------------------------------------------------------------


def test_a_diagram_of_linear_systems_linearises_to_its_own_matrices():
    """A plant in a loop with a controller (direct feedthrough), an input gain and an
    output filter with feedthrough: against Drake's Linearize and python-control."""
    rng = np.random.default_rng(3)
    plant = LinearSystem(
        rng.normal(size=(3, 3)) - 3 * np.eye(3),
        rng.normal(size=(3, 2)),
        rng.normal(size=(2, 3)),
        np.zeros((2, 2)),
    )
    controller = LinearSystem(
        rng.normal(size=(2, 2)) - 2 * np.eye(2),
        rng.normal(size=(2, 1)),
        rng.normal(size=(1, 2)),
        np.array([[0.7]]),
    )
    output_filter = LinearSystem([[-1.5]], [[1.0]], [[2.0]], [[0.5]])
    builder = DiagramBuilder()
    p = builder.AddNamedSystem("plant", plant)
    k = builder.AddNamedSystem("controller", controller)
    f = builder.AddNamedSystem("filter", output_filter)
    g = builder.AddNamedSystem("gain", MatrixGain(np.array([[2.0]])))
    mux = builder.AddNamedSystem("mux", Multiplexer([1, 1]))
    demux = builder.AddNamedSystem("demux", Demultiplexer(2, 1))
    builder.Connect(p.get_output_port(), demux.get_input_port())
    builder.Connect(demux.get_output_port(0), k.get_input_port())
    builder.Connect(demux.get_output_port(1), f.get_input_port())
    builder.Connect(k.get_output_port(), mux.get_input_port(0))
    builder.Connect(g.get_output_port(), mux.get_input_port(1))
    builder.Connect(mux.get_output_port(), p.get_input_port())
    builder.ExportInput(g.get_input_port(), "w")
    builder.ExportOutput(f.get_output_port(), "y")
    builder.ExportOutput(k.get_output_port(), "command")
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    diagram.get_input_port(0).FixValue(context, [0.3])
    context.SetContinuousState(rng.normal(size=6))
    model, _ = linearize_diagram(diagram, context)
    assert model.input_names == ["u0[0]"] and model.output_names == ["y0[0]", "y1[0]"]
    for port in range(2):  # Drake's Linearize takes one output port at a time
        reference = drake_linearize(
            diagram,
            context,
            output_port_index=OutputPortIndex(port),
            equilibrium_check_tolerance=np.inf,
        )
        for ours, theirs in (
            (model.A, reference.A()),
            (model.B, reference.B()),
            (model.C[[port]], reference.C()),
            (model.D[[port]], reference.D()),
        ):
            np.testing.assert_allclose(ours, theirs, rtol=1e-12, atol=1e-12)
    # python-control's interconnection, the states in the same order
    closed = control.interconnect(
        [
            control.ss(
                plant.A(),
                plant.B(),
                plant.C(),
                plant.D(),
                inputs=["u0", "u1"],
                outputs=["y0", "y1"],
                name="p",
            ),
            control.ss(
                controller.A(),
                controller.B(),
                controller.C(),
                controller.D(),
                inputs=["y0"],
                outputs=["u0"],
                name="k",
            ),
            control.ss([[-1.5]], [[1.0]], [[2.0]], [[0.5]], inputs=["y1"], outputs=["z"], name="f"),
            control.ss([], [], [], [[2.0]], inputs=["w"], outputs=["u1"], name="g"),
        ],
        inplist=["w"],
        outlist=["z", "u0"],
    )
    for ours, theirs in (
        (model.A, closed.A),
        (model.B, closed.B),
        (model.C, closed.C),
        (model.D, closed.D),
    ):
        np.testing.assert_allclose(ours, theirs, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(model.to_drake().A(), model.A)
    np.testing.assert_array_equal(model.to_control().A, model.A)


# ---- (b) step responses against the nonlinear Diagram -----------------------------


def test_b_linear_step_response_matches_the_nonlinear_diagram(ten):
    """A 1 m towfish depth command step and a 0.05 m/s east current together, 60 s.

    The nonlinear run starts at the steady tow with both steps applied at t = 0; the
    linear model gets the same inputs plus its affine residual (the towing autopilot's
    speed integral drifting at 2.7e-3 m/s at the statics' steady tow). Outputs: the
    towfish's depth (the command step) and cross-track position (the current pushes the
    whole system east along its neutral cross-track mode: a ramp in both models).
    """
    scenario, statics = ten
    depth_step, current = 1.0, 0.05
    system, context = _built(scenario, statics, depth_offset=depth_step)
    model = linearize_tow_system(
        *_built(scenario, statics),
        inputs=["towfish_depth_command", "current_east"],
        outputs=["towfish_depth", "towfish_cross_track"],
    )
    for vehicle in (system.cable, system.towing_vehicle, system.towfish):
        vehicle.GetInputPort("current").FixValue(
            vehicle.GetMyMutableContextFromRoot(context), [0.0, current, 0.0]
        )
    simulator = Simulator(system.diagram, context)
    configure_integrator(simulator, scenario)
    times = np.linspace(0.0, 60.0, 61)
    fish = system.towfish
    nonlinear = []
    for t in times:
        simulator.AdvanceTo(t)
        state = fish.GetOutputPort("state").Eval(fish.GetMyContextFromRoot(context))
        nonlinear.append([state[2] - statics.towfish_eta[2], state[1] - statics.towfish_eta[1]])
    nonlinear = np.array(nonlinear)
    augmented = control.ss(
        model.A, np.column_stack([model.B, model.residual]), model.C, np.zeros((2, 3))
    )
    inputs = np.tile([[depth_step], [current], [1.0]], times.size)
    linear = control.forced_response(augmented, times, inputs).outputs.T
    depth_error = np.max(np.abs(linear[:, 0] - nonlinear[:, 0]))
    cross_error = np.max(np.abs(linear[:, 1] - nonlinear[:, 1]))
    print("depth: max |lin - nonlin|", depth_error, "m; nonlinear at 60 s", nonlinear[-1, 0])
    print("cross: max |lin - nonlin|", cross_error, "m; nonlinear at 60 s", nonlinear[-1, 1])
    assert nonlinear[-1, 0] > 0.5 * depth_step  # it responds
    assert depth_error < STEP_TOL * np.max(np.abs(nonlinear[:, 0]))
    assert np.max(np.abs(nonlinear[:, 1])) > 1.0  # (m) it drifts with the current
    assert cross_error < STEP_TOL * np.max(np.abs(nonlinear[:, 1]))


# ---- (c) against central differences ------------------------------------------------


def test_c_assembled_model_matches_central_differences_of_the_diagram(ten):
    scenario, statics = ten
    system, context = _built(scenario, statics)
    inputs = ["towfish_depth_command", "towing_speed_command", "current_north", "current_east"]
    outputs = ["towfish_depth", "towfish_force_north", "towfish_force_down", "towing_tension"]
    model = linearize_tow_system(system, context, inputs=inputs, outputs=outputs)
    diagram, cable = system.diagram, system.cable
    index = model.diagram_state_indices
    assert np.all(index >= 0)

    def evaluate(sys, ctx):
        fish_ctx = sys.towfish.GetMyContextFromRoot(ctx)
        cable_ctx = sys.cable.GetMyContextFromRoot(ctx)
        towing = sys.cable.GetOutputPort("end_a_force").Eval(cable_ctx)
        fish = sys.cable.GetOutputPort("end_b_force").Eval(cable_ctx)
        y = [
            sys.towfish.GetOutputPort("state").Eval(fish_ctx)[2],
            fish[0],
            fish[2],
            np.linalg.norm(towing),
        ]
        return sys.diagram.EvalTimeDerivatives(ctx).CopyToVector()[index], np.array(y)

    x0 = context.get_continuous_state_vector().CopyToVector()
    work = diagram.CreateDefaultContext()
    work.SetTimeStateAndParametersFrom(context)
    a_fd, c_fd = np.zeros_like(model.A), np.zeros_like(model.C)
    for j, i in enumerate(index):
        h = 1e-6 * max(1.0, abs(x0[i]))
        plus, minus = x0.copy(), x0.copy()
        plus[i] += h
        minus[i] -= h
        work.SetContinuousState(plus)
        fp, yp = evaluate(system, work)
        work.SetContinuousState(minus)
        fm, ym = evaluate(system, work)
        a_fd[:, j], c_fd[:, j] = (fp - fm) / (2 * h), (yp - ym) / (2 * h)
    b_fd, d_fd = np.zeros_like(model.B), np.zeros_like(model.D)
    # the commands by rebuilding with a shifted source; the current at the open ports.
    # Its step is small: the vehicles' quadratic crossflow drag has a kink at zero sway
    # velocity, where central differences converge only at O(h) (1e-4 off at 1e-4 m/s).
    h = 1e-4

    def shifted(j, e):
        if inputs[j] == "towfish_depth_command":
            return _built(scenario, statics, depth_offset=e)
        if inputs[j] == "towing_speed_command":
            changed = dataclasses.replace(scenario, speed=Schedule.constant(2.0 + e))
            return _built(changed, statics)
        sys, ctx = _built(scenario, statics)
        flow = np.zeros(3)
        flow[0 if inputs[j] == "current_north" else 1] = e
        for part in (sys.cable, sys.towing_vehicle, sys.towfish):
            part.GetInputPort("current").FixValue(part.GetMyMutableContextFromRoot(ctx), flow)
        return sys, ctx

    for j, name in enumerate(inputs):
        step = 1e-7 if name.startswith("current") else h
        fp, yp = evaluate(*shifted(j, step))
        fm, ym = evaluate(*shifted(j, -step))
        b_fd[:, j], d_fd[:, j] = (fp - fm) / (2 * step), (yp - ym) / (2 * step)
    # columns whose entries are all tiny (below 1e-6 of the matrix's largest, where the
    # differences' round-off dominates) are held to that absolute floor
    for name, analytic, reference in (
        ("A", model.A, a_fd),
        ("B", model.B, b_fd),
        ("C", model.C, c_fd),
        ("D", model.D, d_fd),
    ):
        floor = 1e-6 * np.max(np.abs(reference))
        scale = np.maximum(np.max(np.abs(reference), axis=0), floor)
        error = np.max(np.abs(analytic - reference), axis=0) / np.where(scale > 0, scale, 1.0)
        print(name, "worst column relative error", error.max())
        assert error.max() < FD_RTOL, (name, np.argmax(error))
    assert cable.num_elements == 10


# ---- (d) the cable's families through the same assembly ---------------------------


def test_d_cable_families_match_the_string_and_the_rod():
    """Case 3 (10 kN taut cable in air, pinned, no gravity, 20 elements) as a Diagram:
    the cable with its ends held by constant sources, linearised by linearize_diagram and
    its modes named by modal_analysis."""
    params = CableParams()
    builder = DiagramBuilder()
    cable = builder.AddNamedSystem("cable", AncfCable(params, 20, NO_GRAVITY_AIR, time_step=0.0))
    strain = STRING_TENSION / cable.model.axial_stiffness
    end_b = np.array([params.length * (1.0 + strain), 0.0, 0.0])
    for name, position in (("end_a", np.zeros(3)), ("end_b", end_b)):
        source = builder.AddNamedSystem(
            f"{name}_pin", ConstantVectorSource(np.concatenate([position, np.zeros(3)]))
        )
        builder.Connect(source.get_output_port(), cable.GetInputPort(f"{name}_kinematics"))
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    cable.set_straight(cable.GetMyMutableContextFromRoot(context), np.zeros(3), end_b)
    model, _ = linearize_diagram(diagram, context, inputs=[], outputs=[])
    assert model.num_states == 2 * (6 * 21 - 6)  # the pinned positions are no states
    modes = modal_analysis(model)
    length, mu, ei = params.length, cable.model.mass_per_length, cable.model.bending_stiffness
    k = np.arange(1, 6)
    string = (
        k
        / (2 * length)
        * np.sqrt(STRING_TENSION / mu)
        * np.sqrt(1 + k**2 * np.pi**2 * ei / (STRING_TENSION * length**2))
        / np.sqrt(1 + strain)
    )
    for family in ("cable transverse in-plane", "cable transverse out-of-plane"):
        found = np.array([m.natural_frequency_hz for m in modes.family(family)[:5]])
        np.testing.assert_allclose(found, string, rtol=STRING_FREQUENCY_RTOL)
        assert all(m.damping_ratio < 1e-8 for m in modes.family(family)[:5])
    rod = np.sqrt(cable.model.axial_stiffness / mu) / (2 * length)
    axial = modes.family("cable axial")
    assert axial[0].natural_frequency_hz == pytest.approx(rod, rel=AXIAL_FREQUENCY_RTOL)


# ---- (e) bad input ----------------------------------------------------------------


def test_e_bad_inputs_are_refused_clearly(ten):
    scenario, statics = ten
    system, context = _built(scenario, statics)
    with pytest.raises(ValueError, match=r"no input named 'towfish_speed'.*current_east"):
        linearize_tow_system(system, context, inputs=["towfish_speed"])
    with pytest.raises(ValueError, match=r"no output named 'depth'.*towfish_depth"):
        linearize_tow_system(system, context, outputs=["depth"])
    with pytest.raises(ValueError, match=r"no break point named 'elevator'"):
        linearize_tow_system(system, context, break_loop="elevator")
    # not at a steady tow: the towfish heaving at 0.5 m/s
    moved = system.diagram.CreateDefaultContext()
    moved.SetTimeStateAndParametersFrom(context)
    fish = system.towfish.GetMyMutableContextFromRoot(moved)
    state = fish.get_continuous_state_vector().CopyToVector()
    state[8] += 0.5  # heave velocity (m/s)
    fish.SetContinuousState(state)
    with pytest.raises(
        ValueError, match=r"not at a steady tow.* changes at .* above the steady_tolerance"
    ):
        linearize_tow_system(system, moved)
    # the default (discrete) cable: refused when asked, never Drake's abort
    discrete = dataclasses.replace(scenario, cable_time_step=0.05, integrator="runge_kutta2")
    system_d, context_d = _built(discrete, statics)
    with pytest.raises(ValueError, match=r"cable is discrete.*cable_time_step=0.0"):
        linearize_tow_system(system_d, context_d, continuous_twin_allowed=False)
    with pytest.raises(ValueError, match=r"mixes continuous .* and discrete"):
        drake_linearize(system_d.diagram, context_d)
    with pytest.raises(ValueError, match=r"cable 'cable' is discrete"):
        linearize_diagram(system_d.diagram, context_d)
    with pytest.raises(ValueError, match=r"AutoDiffXd"):
        drake_linearize(system.diagram, context)
    # ... and by default its continuous twin, which is the continuous Diagram's model
    twin = linearize_tow_system(system_d, context_d)
    direct = linearize_tow_system(system, context)
    assert any("continuous twin" in note for note in twin.notes)
    assert twin.state_names == direct.state_names
    np.testing.assert_allclose(twin.A, direct.A, rtol=1e-9, atol=1e-9 * np.abs(direct.A).max())


# ---- (f) stability of the closed loop -----------------------------------------------


def test_f_closed_loop_is_stable_but_for_the_neutral_modes():
    scenario, statics = _steady(20)
    system, context = _built(scenario, statics)
    model = linearize_tow_system(system, context)
    assert model.num_states == 272
    assert sorted(model.neutral_modes) == ["along_track", "cross_track"]
    for vector in model.neutral_modes.values():  # a uniform shift is an exact null vector
        assert np.linalg.norm(model.A @ vector) < 1e-9 * np.abs(model.A).max()
    eigenvalues = np.linalg.eigvals(model.A)
    neutral = np.abs(eigenvalues) < NEUTRAL_TOL
    assert neutral.sum() == 2
    assert np.all(eigenvalues[~neutral].real < 0), eigenvalues[~neutral].real.max()
    reduced = model.without_neutral_modes()
    assert reduced.num_states == 270
    assert np.all(np.linalg.eigvals(reduced.A).real < 0)
    modes = modal_analysis(model)
    assert {"towing vehicle roll", "towfish heave-pitch", "cable axial"} <= set(modes.names())
    assert sorted(m.name for m in modes.modes if m.name.startswith("neutral")) == [
        "neutral along-track",
        "neutral cross-track",
    ]

"""Linearise one leaf system of a Diagram: its block ``(A, B, C, D)`` over chosen ports.

A leaf block (:class:`LeafBlock`) is the linear model of one leaf system about its
values in the root context, its input ports held at the values they see there:
``xdot = A x + B u``, ``y = C x + D u`` with ``u`` the leaf's chosen input ports and ``y``
its chosen output ports, stacked in the given order (the block keeps their port
indices, so that the assembly in :mod:`~tow_drake.linearization.assemble` can place
each port's slice), and ``x`` the kept entries of the leaf's continuous state.
:func:`linearize_leaf` computes it; :func:`leaf_state_names` names a leaf's states.

Method
------
- a continuous :class:`~tow_drake.cable.AncfCable` by its analytic tangents
  (:meth:`~tow_drake.cable.continuous.ContinuousAncfCable.linearize_end_forces`: A, B
  over the end kinematics, C, D of the end forces); the columns of its ``current`` input
  follow from the drag's dependence on the velocity relative to the water only (a
  uniform current ``c`` acts as every node's velocity shifted by ``-c``), the rows of
  ``node_positions`` and ``node_velocities`` are selections. Its prescribed coordinates
  (the pinned ends' positions and velocities, overwritten by the inputs) are no states
  of the model: they have zero rows and columns;
- every other leaf by automatic differentiation: the leaf converted to AutoDiffXd
  (``System.ToAutoDiffXd``, the vehicles and controllers are TemplateSystems), its
  state and its included input ports seeded together, its derivatives and output ports
  evaluated once (this is what Drake's ``FirstOrderTaylorApproximation`` does for one
  input and one output port; here for all ports of the leaf at once).

A leaf with discrete or abstract state is refused (ValueError) unless it is one whose
discrete state is a held mode (:class:`~tow_drake.guidance.LosGuidance`'s active
segment, ``FROZEN_DISCRETE``), which is frozen. Finite differences are not used (they
are the tests' check).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pydrake.autodiffutils import InitializeAutoDiff

from tow_drake.cable import AncfCable, fixed_coordinate_mask
from tow_drake.cable.continuous import ContinuousAncfCable

__all__ = ["LeafBlock", "linearize_leaf"]

# leaves whose discrete state is a held mode (frozen in a linearisation), by class name
FROZEN_DISCRETE = ("LosGuidance",)


@dataclass
class LeafBlock:
    """One leaf's linear model, ports stacked in the given order.

    ``xdot = A x + B u``, ``y = C x + D u`` with ``u`` the stacked ``input_ports`` and
    ``y`` the stacked ``output_ports``; ``x`` are the kept states ``state_indices`` of
    the leaf's continuous state vector.
    """

    system: object
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    input_ports: list[int]
    output_ports: list[int]
    state_indices: np.ndarray
    derivative: np.ndarray = field(default_factory=lambda: np.zeros(0))


# ---------------------------------------------------------------------------- leaves
def default_input_value(system, port) -> np.ndarray:
    """Operating value of an unconnected input port: ``water.current`` for a ``current``
    port of a system with ``water``, else zeros."""
    if port.get_name() == "current" and hasattr(system, "water"):
        return np.array(system.water.current, dtype=float)
    return np.zeros(port.size())


def _cable_block(cable, context, inputs: list[int], outputs: list[int]) -> LeafBlock:
    """The analytic block of a continuous AncfCable (module docstring)."""
    a_matrix, b_matrix, c_matrix, d_matrix = cable.linearize_end_forces(context)
    n = cable.num_coordinates
    kinds = ["pinned" if kind in ("pinned", "vehicle") else "free" for kind in cable.end_kinds]
    free_q = ~fixed_coordinate_mask(cable.num_elements, *kinds)
    pinned_ends = [end for end in range(2) if kinds[end] == "pinned"]
    keep = np.concatenate([np.flatnonzero(free_q), n + np.flatnonzero(free_q)])
    position = np.arange(cable.num_nodes)[:, None] * 6 + np.arange(3)[None, :]

    def current_columns(state_matrix, input_matrix):
        # a uniform current c: every node's velocity relative to the water shifted by -c
        # (the pinned nodes' velocity columns of the state matrix are zero: they are inputs)
        columns = -state_matrix[:, n + position].sum(axis=1)
        for end in pinned_ends:
            columns -= input_matrix[:, 6 * end + 3 : 6 * end + 6]
        if state_matrix.shape[0] == 2 * n:
            columns[:n] = 0.0  # dq/dt = v: the kinematic rows see no current
        return columns

    blocks_b, blocks_d = [], []
    force_c, force_d = c_matrix, d_matrix
    for port in inputs:
        name = cable.get_input_port(port).get_name()
        if name == "end_a_kinematics":
            blocks_b.append(b_matrix[:, :6])
            blocks_d.append(("kin", 0))
        elif name == "end_b_kinematics":
            blocks_b.append(b_matrix[:, 6:])
            blocks_d.append(("kin", 1))
        elif name == "current":
            blocks_b.append(current_columns(a_matrix, b_matrix))
            blocks_d.append(("current", None))
        elif name in ("end_a_mobility", "end_b_mobility"):
            blocks_b.append(np.zeros((2 * n, 12)))  # not read in the continuous mode
            blocks_d.append(("zero", 12))
        else:
            raise ValueError(
                f"the cable's linearisation has no columns for its input {name!r} "
                "(supported: end_a_kinematics, end_b_kinematics, current)"
            )
    rows_c, rows_d = [], []
    for port in outputs:
        name = cable.get_output_port(port).get_name()
        if name in ("end_a_force", "end_b_force"):
            end = 0 if name == "end_a_force" else 1
            c_rows = force_c[3 * end : 3 * end + 3]
            d_kin = force_d[3 * end : 3 * end + 3]
            d_current = current_columns(c_rows, d_kin)
        elif name in ("node_positions", "node_velocities"):
            offset = 0 if name == "node_positions" else n
            size = 3 * cable.num_nodes
            c_rows = np.zeros((size, 2 * n))
            d_kin = np.zeros((size, 12))
            for node in range(cable.num_nodes):
                for k in range(3):
                    index = position[node, k]
                    if free_q[index]:
                        c_rows[3 * node + k, offset + index] = 1.0
                    else:
                        end = 0 if node == 0 else 1
                        d_kin[3 * node + k, 6 * end + k + (3 if offset else 0)] = 1.0
            d_current = np.zeros((size, 3))
        else:
            raise ValueError(
                f"the cable's linearisation has no rows for its output {name!r} (supported: "
                "end_a_force, end_b_force, node_positions, node_velocities)"
            )
        rows_c.append(c_rows)
        row_d = []
        for kind, which in blocks_d:
            if kind == "kin":
                row_d.append(d_kin[:, 6 * which : 6 * which + 6])
            elif kind == "current":
                row_d.append(d_current)
            else:
                row_d.append(np.zeros((c_rows.shape[0], which)))
        rows_d.append(np.hstack(row_d) if row_d else np.zeros((c_rows.shape[0], 0)))
    b_full = np.hstack(blocks_b) if blocks_b else np.zeros((2 * n, 0))
    c_full = np.vstack(rows_c) if rows_c else np.zeros((0, 2 * n))
    d_full = np.vstack(rows_d) if rows_d else np.zeros((0, b_full.shape[1]))
    derivative = cable.EvalTimeDerivatives(context).CopyToVector()
    return LeafBlock(
        cable,
        a_matrix[np.ix_(keep, keep)],
        b_full[keep],
        c_full[:, keep],
        d_full,
        list(inputs),
        list(outputs),
        keep,
        derivative[keep],
    )


def _autodiff_block(system, context, inputs, values, outputs) -> LeafBlock:
    """A leaf's block by AutoDiffXd (module docstring)."""
    try:
        converted = system.ToAutoDiffXd()
    except Exception as error:  # Drake raises RuntimeError for unsupported conversion
        raise ValueError(
            f"system {system.get_name()!r} ({type(system).__name__}) cannot be linearised: "
            f"it has no AutoDiffXd instance ({error}); only AutoDiffXd-convertible leaves "
            "and the continuous AncfCable are supported"
        ) from None
    ad_context = converted.CreateDefaultContext()
    ad_context.SetTimeStateAndParametersFrom(context)
    x0 = context.get_continuous_state_vector().CopyToVector()
    nx = x0.size
    seeds = InitializeAutoDiff(np.concatenate([x0, *values]) if values else x0).ravel()
    if nx:
        ad_context.SetContinuousState(seeds[:nx])
    offset = nx
    for port, value in zip(inputs, values, strict=True):
        converted.get_input_port(port).FixValue(ad_context, seeds[offset : offset + value.size])
        offset += value.size
    nz = offset
    if nx:
        derivative = converted.EvalTimeDerivatives(ad_context).CopyToVector()
        jacobian = _gradient(derivative, nz)
        a_matrix, b_matrix = jacobian[:, :nx], jacobian[:, nx:]
        value = np.array([d.value() for d in derivative])
    else:
        a_matrix, b_matrix, value = np.zeros((0, 0)), np.zeros((0, nz)), np.zeros(0)
    rows = []
    for port in outputs:
        rows.append(_gradient(converted.get_output_port(port).Eval(ad_context), nz))
    jacobian = np.vstack(rows) if rows else np.zeros((0, nz))
    return LeafBlock(
        system,
        a_matrix,
        b_matrix,
        jacobian[:, :nx],
        jacobian[:, nx:],
        list(inputs),
        list(outputs),
        np.arange(nx),
        value,
    )


def _gradient(values, size: int) -> np.ndarray:
    values = np.asarray(values).ravel()
    out = np.zeros((values.size, size))
    for i, entry in enumerate(values):
        derivatives = entry.derivatives()
        if derivatives.size:
            out[i, : derivatives.size] = derivatives
    return out


def linearize_leaf(system, context, inputs, values, outputs) -> LeafBlock:
    """One leaf's block about its subcontext ``context`` (of the root context).

    Parameters
    ----------
    system : LeafSystem
    context : Context
        The leaf's context (``system.GetMyContextFromRoot(root)``).
    inputs : list of int
        Input ports to give columns, in order.
    values : list of ndarray
        Their operating values (what the ports see).
    outputs : list of int
        Output ports to give rows, in order.

    Returns
    -------
    LeafBlock

    Raises
    ------
    ValueError
        For a discrete cable, a leaf with discrete or abstract state (but the held modes
        of ``FROZEN_DISCRETE``), or a leaf with no AutoDiffXd instance.
    """
    if isinstance(system, AncfCable):
        if not isinstance(system, ContinuousAncfCable):
            raise ValueError(
                f"the cable {system.get_name()!r} is discrete (time_step "
                f"{system.time_step} s): linearise its continuous twin (build the scenario "
                "with cable_time_step=0.0 and integrator='runge_kutta3'); Drake cannot "
                "linearise a Diagram mixing continuous and discrete state"
            )
        return _cable_block(system, context, inputs, outputs)
    discrete = context.num_discrete_state_groups() > 0 or context.num_abstract_states() > 0
    if discrete and not type(system).__name__.startswith(FROZEN_DISCRETE):
        raise ValueError(
            f"system {system.get_name()!r} ({type(system).__name__}) has discrete or "
            "abstract state: a continuous linear model cannot hold it (Drake's Linearize "
            "would abort on a Diagram mixing continuous and discrete state)"
        )
    return _autodiff_block(system, context, inputs, values, outputs)


# ---------------------------------------------------------------------------- names
_NODE_COORDINATES = ("x", "y", "z", "x'", "y'", "z'")


def leaf_state_names(system) -> tuple[list[str], list[str]]:
    """Names and units of a leaf's continuous states (generic ``x{i}`` if unknown)."""
    n = system.num_continuous_states()
    if isinstance(system, AncfCable):
        names, units = [], []
        for prefix, unit_r, unit_s in (("", "m", "-"), ("d/dt ", "m/s", "1/s")):
            for node in range(system.num_nodes):
                for k, coordinate in enumerate(_NODE_COORDINATES):
                    names.append(f"{prefix}node{node}.{coordinate}")
                    units.append(unit_r if k < 3 else unit_s)
        return names, units
    type_name = type(system).__name__
    if type_name.startswith("MarineVehicle"):
        from tow_drake.signals import VehicleState

        fields = list(VehicleState.get_fields())
        units = ["m"] * 3 + ["rad"] * 3 + ["m/s"] * 3 + ["rad/s"] * 3
        actuators = list(system.actuator_names)
        act_units = ["N" if a == "thrust" else "rad" for a in actuators]
        return fields + actuators, units + act_units
    if type_name.startswith(("PdAutopilot", "PdController")) and n in (1, 2):
        return ["depth_integral", "speed_integral"][:n], ["m s", "m"][:n]
    if type_name.startswith("LosGuidance") and n == 1:
        return ["cross_track_integral"], ["m"]
    if type_name.startswith("PrescribedTrack") and n == 3:
        return ["x", "y", "psi"], ["m", "m", "rad"]
    return [f"x{i}" for i in range(n)], ["-"] * n

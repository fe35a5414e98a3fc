"""Linearise a Drake Diagram leaf by leaf and assemble the blocks through its connections.

Method
------
Each leaf system ``i`` of the (flattened) Diagram is linearised on its own about its
values in the root context, its input ports held at the values they see there
(:mod:`~tow_drake.linearization.leaves`: a continuous cable by its analytic tangents,
every other leaf by AutoDiffXd; a leaf with discrete or abstract state is refused but
for held modes); a source (no state, no input) has zero blocks: its outputs are held,
and an input of the linear model may be injected there; a sink (no output, no state) is
left out.

The blocks ``(A_i, B_i, C_i, D_i)`` are then stacked: ``xdot = A x + B u_L``,
``y_L = C x + D u_L + G_y w`` with ``u_L``, ``y_L`` all leaves' included input and output
ports, and the connections ``u_L = M y_L + G_u w`` (``w`` the linear model's inputs,
injected additively at a leaf's input or output entries). Eliminating the ports,

    y_L = (I - D M)^-1 (C x + (D G_u + G_y) w),

which exists when the Diagram has no algebraic loop (direct feedthrough, such as the
cable's force outputs on its kinematics inputs, is fine as long as no loop of
feedthrough closes; a singular ``I - D M`` raises ValueError). Finite differences are not
used (they are the tests' check).

Drake's own ``Linearize`` is never called here; for it, use :func:`drake_linearize`,
which refuses the Diagrams Drake cannot linearise (a mix of continuous and discrete
state makes Drake abort the process) instead of calling it.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import Diagram, InputPortIndex, OutputPortIndex

from tow_drake.cable import AncfCable
from tow_drake.linearization.leaves import (
    LeafBlock,
    default_input_value,
    leaf_state_names,
    linearize_leaf,
)
from tow_drake.linearization.model import LinearModel

__all__ = [
    "PortEntry",
    "Signal",
    "drake_linearize",
    "flatten_diagram",
    "linearize_diagram",
]


@dataclass(frozen=True)
class PortEntry:
    """One entry of a leaf's port vector.

    Attributes
    ----------
    system : System
        The leaf system (a subsystem of the Diagram).
    port : str
        The port's name.
    index : int
        The entry in the port's vector.
    kind : {"input", "output", "state"}
        An input port, an output port, or (``port`` ignored) the leaf's continuous state.
    gain : float
        Weight of the entry (1 by default).
    """

    system: object
    port: str
    index: int
    kind: str = "output"
    gain: float = 1.0


@dataclass(frozen=True)
class Signal:
    """An input or output of the linear model: a weighted sum of port entries.

    As an input ``w``, ``gain * w`` is added to each entry (an input-port entry: added to
    what its connection brings; an output-port entry: added to the leaf's output, so every
    downstream port sees it). As an output, it is the sum of ``gain * value`` over its
    entries (input, output or state entries).
    """

    name: str
    entries: tuple[PortEntry, ...]
    unit: str = "-"


# ---------------------------------------------------------------------------- flattening
def flatten_diagram(diagram: Diagram):
    """The leaves of ``diagram`` (nested Diagrams opened) and their connections.

    Returns
    -------
    leaves : list of System
        In the order of the root's continuous state vector.
    connections : dict
        (leaf, input port index) -> (leaf, output port index).
    exported_inputs : dict
        Root input port index -> list of (leaf, input port index).
    exported_outputs : dict
        Root output port index -> (leaf, output port index).
    """
    leaves: list = []

    def collect(system) -> None:
        if isinstance(system, Diagram):
            for sub in system.GetSystems():
                collect(sub)
        else:
            leaves.append(system)

    collect(diagram)

    def resolve_output(system, index):
        while isinstance(system, Diagram):
            system, index = system.get_output_port_locator(OutputPortIndex(int(index)))
        return system, int(index)

    def resolve_inputs(system, index) -> list:
        if not isinstance(system, Diagram):
            return [(system, int(index))]
        out = []
        for sub, sub_index in system.GetInputPortLocators(InputPortIndex(int(index))):
            out.extend(resolve_inputs(sub, sub_index))
        return out

    connections: dict = {}

    def wire(system) -> None:
        if not isinstance(system, Diagram):
            return
        for (sink, sink_index), (source, source_index) in system.connection_map().items():
            upstream = resolve_output(source, source_index)
            for leaf_input in resolve_inputs(sink, sink_index):
                connections[leaf_input] = upstream
        for sub in system.GetSystems():
            wire(sub)

    wire(diagram)
    exported_inputs = {i: resolve_inputs(diagram, i) for i in range(diagram.num_input_ports())}
    exported_outputs = {i: resolve_output(diagram, i) for i in range(diagram.num_output_ports())}
    return leaves, connections, exported_inputs, exported_outputs


# ---------------------------------------------------------------------------- assembly
def _port_index(system, name: str, kind: str) -> int:
    has = system.HasInputPort if kind == "input" else system.HasOutputPort
    if not has(name):
        count = system.num_input_ports() if kind == "input" else system.num_output_ports()
        get = system.get_input_port if kind == "input" else system.get_output_port
        names = [get(i).get_name() for i in range(count)]
        raise ValueError(
            f"system {system.get_name()!r} has no {kind} port {name!r}; its {kind} ports "
            f"are {names}"
        )
    get = system.GetInputPort if kind == "input" else system.GetOutputPort
    return int(get(name).get_index())


def _is_sink(system) -> bool:
    return system.num_output_ports() == 0 and system.num_continuous_states() == 0


def linearize_diagram(
    diagram: Diagram,
    context,
    *,
    inputs: list[Signal] | None = None,
    outputs: list[Signal] | None = None,
    breaks: list[PortEntry] = (),
    extra_input_ports: list[tuple[object, str]] = (),
) -> tuple[LinearModel, dict]:
    """The linear model of ``diagram`` about ``context``, assembled from its leaves.

    Parameters
    ----------
    diagram : Diagram
        A Diagram of continuous-time leaves (module docstring for what each may be).
    context : Context
        Its root context: the operating point (states, fixed input values, time).
    inputs : list of Signal, optional
        The model's inputs; default: one a root input port entry (``"u{i}[{k}]"``), each
        injected at the leaf inputs the port feeds.
    outputs : list of Signal, optional
        The model's outputs; default: one a root output port entry (``"y{i}[{k}]"``).
    breaks : list of PortEntry
        Leaf input entries whose connection is cut (the entry then sees only what an
        input injects there): to open a loop for its loop transfer function.
    extra_input_ports : list of (System, str)
        Unconnected leaf input ports to linearise about their operating values (e.g. a
        ``current`` port), so that a later selection may inject there.

    Returns
    -------
    model : LinearModel
        States: every leaf's kept continuous states, named ``"<leaf>.<state>"``.
    info : dict
        ``blocks`` (the LeafBlocks), ``leaf_state_offsets`` (leaf -> its offset in the
        Diagram's state vector), ``derivative`` (the Diagram's derivative on the model's
        states at the operating point).

    Raises
    ------
    ValueError
        A leaf that cannot be linearised (see :func:`linearize_leaf`), a port or entry
        that does not exist, or an algebraic loop.
    """
    leaves, connections, exported_inputs, exported_outputs = flatten_diagram(diagram)
    if inputs is None:
        inputs = []
        for i, targets in exported_inputs.items():
            size = diagram.get_input_port(i).size()
            for k in range(size):
                entries = tuple(
                    PortEntry(leaf, leaf.get_input_port(p).get_name(), k, "input")
                    for leaf, p in targets
                )
                inputs.append(Signal(f"u{i}[{k}]", entries))
    if outputs is None:
        outputs = []
        for i, (leaf, p) in exported_outputs.items():
            size = diagram.get_output_port(i).size()
            for k in range(size):
                entry = PortEntry(leaf, leaf.get_output_port(p).get_name(), k, "output")
                outputs.append(Signal(f"y{i}[{k}]", (entry,)))
    _check_unique([s.name for s in inputs], "input")
    _check_unique([s.name for s in outputs], "output")
    members = {id(leaf) for leaf in leaves}

    def check_member(system, what):
        if id(system) not in members:
            raise ValueError(f"{what}: system {system!r} is not a leaf of the Diagram")

    # which leaf ports take part
    wanted_inputs: dict[int, set[int]] = {id(leaf): set() for leaf in leaves}
    wanted_outputs: dict[int, set[int]] = {id(leaf): set() for leaf in leaves}
    for (leaf, p), (source, q) in connections.items():
        if _is_sink(leaf):
            continue
        wanted_inputs[id(leaf)].add(p)
        wanted_outputs[id(source)].add(q)
    for targets in exported_inputs.values():
        for leaf, p in targets:
            if not _is_sink(leaf):
                wanted_inputs[id(leaf)].add(p)
    for system, name in extra_input_ports:
        check_member(system, "extra input port")
        wanted_inputs[id(system)].add(_port_index(system, name, "input"))
    for signal in [*inputs, *outputs]:
        for entry in signal.entries:
            check_member(entry.system, f"signal {signal.name!r}")
            if entry.kind == "input":
                wanted_inputs[id(entry.system)].add(_port_index(entry.system, entry.port, "input"))
            elif entry.kind == "output":
                wanted_outputs[id(entry.system)].add(
                    _port_index(entry.system, entry.port, "output")
                )
            elif entry.kind != "state":
                raise ValueError(
                    f"PortEntry.kind must be input, output or state, got {entry.kind!r}"
                )
    for entry in breaks:
        check_member(entry.system, "break")
        wanted_inputs[id(entry.system)].add(_port_index(entry.system, entry.port, "input"))

    # leaf blocks
    blocks: list[LeafBlock] = []
    state_offset = 0
    leaf_state_offsets = {}
    for leaf in leaves:
        leaf_state_offsets[id(leaf)] = state_offset
        state_offset += leaf.num_continuous_states()
        if _is_sink(leaf):
            continue
        leaf_context = leaf.GetMyContextFromRoot(context)
        in_ports = sorted(wanted_inputs[id(leaf)])
        values = []
        for p in in_ports:
            port = leaf.get_input_port(p)
            if port.HasValue(leaf_context):
                values.append(np.array(port.Eval(leaf_context), dtype=float))
            else:
                values.append(default_input_value(leaf, port))
        out_ports = sorted(wanted_outputs[id(leaf)])
        if leaf.num_continuous_states() == 0 and leaf.num_input_ports() == 0:
            # a source: its outputs are held
            sizes = sum(leaf.get_output_port(q).size() for q in out_ports)
            block = LeafBlock(
                leaf,
                np.zeros((0, 0)),
                np.zeros((0, 0)),
                np.zeros((sizes, 0)),
                np.zeros((sizes, 0)),
                [],
                out_ports,
                np.zeros(0, dtype=int),
            )
        else:
            block = linearize_leaf(leaf, leaf_context, in_ports, values, out_ports)
        blocks.append(block)

    # global indices
    x_offset, u_offset, y_offset = {}, {}, {}
    nx = nu = ny = 0
    for block in blocks:
        key = id(block.system)
        x_offset[key] = nx
        nx += block.A.shape[0]
        for p in block.input_ports:
            u_offset[(key, p)] = nu
            nu += block.system.get_input_port(p).size()
        for q in block.output_ports:
            y_offset[(key, q)] = ny
            ny += block.system.get_output_port(q).size()
    a_blk = np.zeros((nx, nx))
    b_blk = np.zeros((nx, nu))
    c_blk = np.zeros((ny, nx))
    d_blk = np.zeros((ny, nu))
    derivative = np.zeros(nx)
    state_names: list[str] = []
    state_units: list[str] = []
    diagram_indices = []
    for block in blocks:
        key = id(block.system)
        xs = slice(x_offset[key], x_offset[key] + block.A.shape[0])
        us = [
            np.arange(
                u_offset[(key, p)], u_offset[(key, p)] + block.system.get_input_port(p).size()
            )
            for p in block.input_ports
        ]
        ys = [
            np.arange(
                y_offset[(key, q)], y_offset[(key, q)] + block.system.get_output_port(q).size()
            )
            for q in block.output_ports
        ]
        ucols = np.concatenate(us) if us else np.zeros(0, dtype=int)
        yrows = np.concatenate(ys) if ys else np.zeros(0, dtype=int)
        a_blk[xs, xs] = block.A
        b_blk[xs, ucols] = block.B
        c_blk[yrows, xs] = block.C
        d_blk[np.ix_(yrows, ucols)] = block.D
        derivative[xs] = block.derivative
        names, units = leaf_state_names(block.system)
        state_names += [f"{block.system.get_name()}.{names[i]}" for i in block.state_indices]
        state_units += [units[i] for i in block.state_indices]
        diagram_indices += list(leaf_state_offsets[key] + block.state_indices)

    # connections u = M y + G_u w
    connect = np.zeros((nu, ny))
    broken = {(id(e.system), _port_index(e.system, e.port, "input"), e.index) for e in breaks}
    for (leaf, p), (source, q) in connections.items():
        if (id(leaf), p) not in u_offset:
            continue
        size = leaf.get_input_port(p).size()
        for k in range(size):
            if (id(leaf), p, k) in broken:
                continue
            connect[u_offset[(id(leaf), p)] + k, y_offset[(id(source), q)] + k] = 1.0

    def entry_position(entry: PortEntry) -> tuple[str, int]:
        system = entry.system
        if entry.kind == "state":
            block = next(b for b in blocks if b.system is system)
            where = np.flatnonzero(block.state_indices == entry.index)
            if where.size == 0:
                raise ValueError(
                    f"state {entry.index} of {system.get_name()!r} is not a state of the "
                    "linear model"
                )
            return "x", x_offset[id(system)] + int(where[0])
        port = _port_index(system, entry.port, entry.kind)
        size = (system.get_input_port if entry.kind == "input" else system.get_output_port)(
            port
        ).size()
        if not 0 <= entry.index < size:
            raise ValueError(
                f"entry {entry.index} of {entry.kind} port {entry.port!r} of "
                f"{system.get_name()!r} is out of range (size {size})"
            )
        if entry.kind == "input":
            return "u", u_offset[(id(system), port)] + entry.index
        return "y", y_offset[(id(system), port)] + entry.index

    def entry_positions(signals: list[Signal]) -> Iterator[tuple[int, Signal, str, int, float]]:
        """(signal number, signal, where, index, gain) of each entry of each signal."""
        for j, signal in enumerate(signals):
            for entry in signal.entries:
                yield j, signal, *entry_position(entry), entry.gain

    m = len(inputs)
    g_u = np.zeros((nu, m))
    g_y = np.zeros((ny, m))
    for j, signal, where, index, gain in entry_positions(inputs):
        if where == "x":
            raise ValueError(f"input {signal.name!r}: a state cannot be an input")
        (g_u if where == "u" else g_y)[index, j] += gain

    # eliminate the ports
    loop = np.eye(ny) - d_blk @ connect
    try:
        solved = np.linalg.solve(loop, np.hstack([c_blk, d_blk @ g_u + g_y]))
    except np.linalg.LinAlgError:
        raise ValueError(
            "the Diagram has an algebraic loop (I - D M singular): a loop of direct "
            "feedthrough cannot be assembled"
        ) from None
    y_x, y_w = solved[:, :nx], solved[:, nx:]
    u_x = connect @ y_x
    u_w = connect @ y_w + g_u
    a_matrix = a_blk + b_blk @ u_x
    b_matrix = b_blk @ u_w

    p = len(outputs)
    c_matrix = np.zeros((p, nx))
    d_matrix = np.zeros((p, m))
    for i, _, where, index, gain in entry_positions(outputs):
        if where == "x":
            c_matrix[i, index] += gain
        elif where == "u":
            c_matrix[i] += gain * u_x[index]
            d_matrix[i] += gain * u_w[index]
        else:
            c_matrix[i] += gain * y_x[index]
            d_matrix[i] += gain * y_w[index]

    x0 = context.get_continuous_state_vector().CopyToVector()[np.asarray(diagram_indices, int)]
    model = LinearModel(
        A=a_matrix,
        B=b_matrix,
        C=c_matrix,
        D=d_matrix,
        state_names=state_names,
        input_names=[s.name for s in inputs],
        output_names=[s.name for s in outputs],
        state_units=state_units,
        input_units=[s.unit for s in inputs],
        output_units=[s.unit for s in outputs],
        x0=x0,
        y0=np.array([_signal_value(s, context) for s in outputs]),
        time=context.get_time(),
        diagram_state_indices=np.asarray(diagram_indices, dtype=int),
    )
    info = {
        "blocks": blocks,
        "leaf_state_offsets": leaf_state_offsets,
        "derivative": derivative,
        "leaves": leaves,
    }
    return model, info


def _signal_value(signal: Signal, context) -> float:
    total = 0.0
    for entry in signal.entries:
        leaf_context = entry.system.GetMyContextFromRoot(context)
        if entry.kind == "state":
            value = leaf_context.get_continuous_state_vector().CopyToVector()[entry.index]
        elif entry.kind == "output":
            value = entry.system.GetOutputPort(entry.port).Eval(leaf_context)[entry.index]
        else:
            port = entry.system.GetInputPort(entry.port)
            value = (
                port.Eval(leaf_context)[entry.index]
                if port.HasValue(leaf_context)
                else default_input_value(entry.system, port)[entry.index]
            )
        total += entry.gain * float(value)
    return total


def _check_unique(names: list[str], kind: str) -> None:
    seen = set()
    for name in names:
        if name in seen:
            raise ValueError(f"{kind} name {name!r} given twice")
        seen.add(name)


# ---------------------------------------------------------------------------- Drake
def drake_linearize(system, context, **kwargs):
    """Drake's ``Linearize``, refused (ValueError) where Drake would abort or cannot apply.

    Drake aborts the whole process when asked to linearise a system whose context mixes
    continuous and discrete state; this checks first. Systems without an AutoDiffXd
    instance (the cable) are refused too.

    Parameters
    ----------
    system : System
    context : Context
    **kwargs
        Passed to ``pydrake.systems.primitives.Linearize``.

    Returns
    -------
    LinearSystem
    """
    from pydrake.systems.primitives import Linearize

    if context.num_continuous_states() > 0 and context.num_discrete_state_groups() > 0:
        raise ValueError(
            f"{system.get_name()!r} mixes continuous ({context.num_continuous_states()}) and "
            f"discrete ({context.num_discrete_state_groups()} groups) state: Drake's "
            "Linearize cannot handle it (it aborts); use "
            "tow_drake.linearization.linearize_diagram with a continuous cable"
        )
    leaves = flatten_diagram(system)[0] if isinstance(system, Diagram) else [system]
    for leaf in leaves:
        if isinstance(leaf, AncfCable):
            raise ValueError(
                "Drake's Linearize needs AutoDiffXd, which the AncfCable's compiled kernel "
                "has not: use tow_drake.linearization.linearize_diagram (analytic cable "
                "tangents) instead"
            )
    return Linearize(system, context, **kwargs)

"""Running a Diagram with progress reports and a guard against divergence.

:func:`run_with_progress` advances a Drake ``Simulator`` while a monitor
(``Simulator.set_monitor``) reports progress (a `tqdm <https://tqdm.github.io>`_ bar on a
terminal, plain lines otherwise) and stops the run as soon as the state turns non-finite,
raising :class:`SimulationDiverged` with the time, the state entry and the subsystem where
it happened, so that no result is written from a blown-up run.
"""

import shutil
import sys
import time
from typing import Literal, TextIO

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Diagram, EventStatus, System
from tqdm import tqdm


class SimulationDiverged(RuntimeError):
    """The simulated state became non-finite or exceeded its bound."""


def _leaves(system: System) -> list[System]:
    """The leaf systems of ``system`` depth first, in the order a Diagram stacks states."""
    if isinstance(system, Diagram):
        return [leaf for sub in system.GetSystems() for leaf in _leaves(sub)]
    return [system]


def locate_state(system: System, root_context, kind: str, index: int) -> str:
    """Which leaf system owns entry ``index`` of the root's continuous or discrete state.

    A Diagram's continuous state is [q, v, z], each the concatenation of its leaves'
    (depth first); its discrete groups are its leaves' groups in the same order.

    Parameters
    ----------
    system : System
        The simulated (root) system.
    root_context : Context
        Its context.
    kind : {"continuous", "discrete"}
        The kind of state; for ``"discrete"``, ``index`` is the group's index.
    index : int
        The entry (continuous) or group (discrete) index.

    Returns
    -------
    str
        For example ``"in system 'towfish' (its continuous state entry 5)"``, or an empty
        string if the system is a leaf or the entry cannot be placed.
    """
    if not isinstance(system, Diagram):
        return ""
    leaves = _leaves(system)
    contexts = [system.GetSubsystemContext(leaf, root_context) for leaf in leaves]
    if kind == "discrete":
        for leaf, context in zip(leaves, contexts, strict=True):
            groups = context.num_discrete_state_groups()
            if index < groups:
                return f"in system '{leaf.get_name()}' (its discrete group {index})"
            index -= groups
        return ""
    sizes = [
        (
            context.get_continuous_state().num_q(),
            context.get_continuous_state().num_v(),
            context.get_continuous_state().num_z(),
        )
        for context in contexts
    ]
    offset = 0
    for block in range(3):  # q, then v, then z; within each, leaves in order
        for leaf, size in zip(leaves, sizes, strict=True):
            if index < offset + size[block]:
                local = sum(size[:block]) + index - offset
                return f"in system '{leaf.get_name()}' (its continuous state entry {local})"
            offset += size[block]
    return ""


def run_with_progress(
    simulator: Simulator,
    duration: float,
    *,
    label: str = "simulation",
    report_every: float = 0.1,
    state_bound: float = 1e9,
    stream: TextIO | Literal["stderr"] | None = "stderr",
    bar: bool | None = None,
) -> float:
    """Advance ``simulator`` to ``duration`` (s), reporting progress.

    Parameters
    ----------
    simulator : Simulator
        Initialised simulator; its context's time is the start time.
    duration : float
        Final simulated time (s); must be after the start.
    label : str
        Name shown in the progress lines and in error messages.
    report_every : float
        Fraction of the run between progress lines (0, 1] (lines only; the bar refreshes
        itself ten times a second).
    state_bound : float
        Any continuous or discrete state entry larger than this in magnitude counts as
        divergence.
    stream : file-like, "stderr" or None
        Where progress goes: the standard error of the moment of the call (default), a
        stream, or nowhere (None).
    bar : bool or None
        Report with a ``tqdm`` progress bar (simulated seconds done, wall time, time
        left) instead of lines. None (default): a bar when ``stream`` is a terminal,
        lines otherwise (a log file gets lines, not carriage returns).

    Returns
    -------
    float
        Wall-clock seconds taken.

    Raises
    ------
    SimulationDiverged
        With the simulated time, the first offending state entry and the subsystem that
        owns it.
    ValueError
        If ``duration`` is not after the current time.
    """
    context = simulator.get_context()
    start = context.get_time()
    if not np.isfinite(duration) or duration <= start:
        raise ValueError(f"duration must be a finite time after {start} s, got {duration!r}")
    if stream == "stderr":
        stream = sys.stderr
    if stream is not None and bar is None:
        isatty = getattr(stream, "isatty", None)
        bar = bool(isatty is not None and isatty())
    progress = None
    if stream is not None and bar:
        progress = tqdm(
            total=duration - start,
            desc=label,
            unit="s",
            file=stream,
            ncols=shutil.get_terminal_size().columns,  # 80 where the terminal says 0
            bar_format="{desc}: {percentage:5.1f} %|{bar}| t = {n:.1f}/{total:.1f} s "
            "[wall {elapsed}, left {remaining}]",
        )
    wall_start = time.perf_counter()
    next_report = [report_every]
    done = [start]
    problem: list[str] = []
    system = simulator.get_system()

    def monitor(root_context):
        t = root_context.get_time()
        state = root_context.get_continuous_state_vector().CopyToVector()
        discrete = [
            root_context.get_discrete_state(i).get_value()
            for i in range(root_context.num_discrete_state_groups())
        ]
        for kind, group, values in [("continuous", 0, state)] + [
            ("discrete", i, v) for i, v in enumerate(discrete)
        ]:
            bad = np.nonzero(~np.isfinite(values) | (np.abs(values) > state_bound))[0]
            if bad.size:
                what = "continuous" if kind == "continuous" else f"discrete group {group}"
                where = locate_state(
                    system, root_context, kind, int(bad[0]) if kind == "continuous" else group
                )
                problem.append(
                    f"{label} diverged at t = {t:.4f} s: {what} state entry {bad[0]} = "
                    f"{float(values[bad[0]]):.6g} (bound {state_bound:g})"
                    + (f", {where}" if where else "")
                )
                return EventStatus.ReachedTermination(None, problem[-1])
        if progress is not None:
            progress.update(min(t, duration) - done[0])
            done[0] = min(t, duration)
            return EventStatus.DidNothing()
        fraction = (t - start) / (duration - start)
        if stream is not None and fraction >= next_report[0] - 1e-12:
            elapsed = time.perf_counter() - wall_start
            stream.write(
                f"[{label}] t = {t:8.2f} s ({100 * fraction:5.1f} %), wall {elapsed:7.1f} s\n"
            )
            stream.flush()
            while next_report[0] <= fraction + 1e-12:
                next_report[0] += report_every
        return EventStatus.DidNothing()

    simulator.set_monitor(monitor)
    try:
        simulator.AdvanceTo(duration)
    except RuntimeError as error:
        t = simulator.get_context().get_time()
        raise SimulationDiverged(f"{label} failed at t = {t:.4f} s: {error}") from error
    finally:
        simulator.clear_monitor()
        if progress is not None:
            progress.close()
    if problem:
        raise SimulationDiverged(problem[-1])
    return time.perf_counter() - wall_start

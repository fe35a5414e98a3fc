"""Running a Diagram with progress reports and a guard against divergence.

:func:`run_with_progress` advances a Drake ``Simulator`` while a monitor
(``Simulator.set_monitor``) prints progress to the terminal and stops the run as soon as
the state turns non-finite, raising :class:`SimulationDiverged` with the time and the
state entry where it happened, so that no result is written from a blown-up run.
"""

import sys
import time
from typing import TextIO

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import EventStatus


class SimulationDiverged(RuntimeError):
    """The simulated state became non-finite or exceeded its bound."""


def run_with_progress(
    simulator: Simulator,
    duration: float,
    *,
    label: str = "simulation",
    report_every: float = 0.1,
    state_bound: float = 1e9,
    stream: TextIO | None = sys.stderr,
) -> float:
    """Advance ``simulator`` to ``duration`` (s), reporting progress.

    Parameters
    ----------
    simulator : Simulator
        Initialised simulator; its context's time is the start time.
    duration : float
        Final simulated time (s); must be after the start.
    label : str
        Name shown in the progress lines.
    report_every : float
        Fraction of the run between progress lines (0, 1].
    state_bound : float
        Any continuous or discrete state entry larger than this in magnitude counts as
        divergence.
    stream : file-like or None
        Where progress goes (None: silent).

    Returns
    -------
    float
        Wall-clock seconds taken.

    Raises
    ------
    SimulationDiverged
        With the simulated time and the first offending state entry.
    ValueError
        If ``duration`` is not after the current time.
    """
    context = simulator.get_context()
    start = context.get_time()
    if not np.isfinite(duration) or duration <= start:
        raise ValueError(f"duration must be a finite time after {start} s, got {duration!r}")
    wall_start = time.perf_counter()
    next_report = [report_every]
    problem: list[str] = []

    def monitor(root_context):
        t = root_context.get_time()
        state = root_context.get_continuous_state_vector().CopyToVector()
        discrete = [
            root_context.get_discrete_state(i).get_value()
            for i in range(root_context.num_discrete_state_groups())
        ]
        for kind, values in [("continuous", state)] + [
            (f"discrete group {i}", v) for i, v in enumerate(discrete)
        ]:
            bad = np.nonzero(~np.isfinite(values) | (np.abs(values) > state_bound))[0]
            if bad.size:
                problem.append(
                    f"{label} diverged at t = {t:.4f} s: {kind} state entry {bad[0]} = "
                    f"{float(values[bad[0]]):.6g} (bound {state_bound:g})"
                )
                return EventStatus.ReachedTermination(None, problem[-1])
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
    if problem:
        raise SimulationDiverged(problem[-1])
    return time.perf_counter() - wall_start

"""One call for one towing run: build the Diagram, solve the statics, start there, simulate.

:func:`simulate` is the sequence every towed-system script used to repeat: the statics
(:func:`~tow_drake.scenarios.statics.solve_statics`), the Diagram built with the towfish's
steady depth as its depth command, the initial state, the integrator chosen for the
cable's mode, and Drake's Simulator with progress and divergence monitoring.
"""

import sys
from dataclasses import dataclass
from typing import Any, TextIO

import numpy as np
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
from pydrake.systems.primitives import VectorLog

from tow_drake.scenarios.scenario import Scenario
from tow_drake.scenarios.statics import TowStatics, set_initial_state, solve_statics
from tow_drake.scenarios.tow_system import TowSystem, build_tow_system
from tow_drake.simulation import run_with_progress


@dataclass
class TowRun:
    """A finished towing run (see :func:`simulate`).

    Attributes
    ----------
    scenario : Scenario
    statics : TowStatics
        The steady tow the run started from.
    system : TowSystem
        The Diagram and handles to its parts.
    simulator : Simulator
        Drake's simulator, its context at the end of the run.
    logs : dict of str to VectorLog
        The logged ports by name (``TowSystem.loggers``), each with ``sample_times()`` and
        ``data()`` (one column a sample).
    wall_time : float
        Wall-clock time of the simulation itself (s).
    """

    scenario: Scenario
    statics: TowStatics
    system: TowSystem
    simulator: Simulator
    logs: dict[str, VectorLog]
    wall_time: float

    def towed_positions(self) -> np.ndarray:
        """The towed body's reference point over the run, shape (3, N) (m, world NED)."""
        if "towfish_state" in self.logs:
            return self.logs["towfish_state"].data()[:3]
        return self.logs["towed_body_position"].data()

    @property
    def summary(self) -> dict[str, Any]:
        """Key figures of the run (SI; JSON-serialisable)."""
        s, st = self.scenario, self.statics
        t = self.logs["tow_point"].sample_times()
        tow_point = self.logs["tow_point"].data()
        towed = self.towed_positions()
        force_a = self.logs["towing_force"].data()
        force_b = self.logs["towfish_force"].data()
        simulated = float(t[-1])
        speed = float(np.linalg.norm(st.velocity))
        behind = float(-(st.towed_end - st.tow_point) @ st.velocity / speed)
        end_of_run = {
            "time_s": simulated,
            "tow_point_m": np.round(tow_point[:3, -1], 3).tolist(),
            "towed_body_m": np.round(towed[:, -1], 3).tolist(),
        }
        if "towing_state" in self.logs:
            heading = self.logs["towing_state"].data()[5, -1]
            end_of_run["towing_vehicle_heading_deg"] = float(np.degrees(heading))
        return {
            "towing_end": s.towing_end,
            "towed_body": s.towed_body,
            "steady_tow": {
                "tow_speed_m_s": speed,
                "towed_body_behind_m": behind,
                "towed_body_depth_m": st.towed_depth,
                "towing_end_force_n": np.round(st.towing_force, 3).tolist(),
                "towed_body_force_n": np.round(st.towfish_force, 3).tolist(),
            },
            "end_of_run": end_of_run,
            "peak_towing_end_force_n": float(np.max(np.linalg.norm(force_a, axis=0))),
            "peak_towed_body_force_n": float(np.max(np.linalg.norm(force_b, axis=0))),
            "wall_time_s": self.wall_time,
            "real_time_factor": simulated / self.wall_time if self.wall_time > 0 else None,
            "cable_time_step_s": s.cable_time_step,
            "num_elements": s.num_elements,
        }


def configure_integrator(simulator: Simulator, scenario: Scenario) -> None:
    """Set Drake's integrator as the scenario asks.

    ``runge_kutta2``: fixed steps at the cable's period; the vehicles' fastest dynamics
    (fin servos, 10 1/s) are far slower than the cable step, so second-order Runge-Kutta
    at that step is stable and accurate. ``runge_kutta3``: error-controlled at
    ``scenario.integrator_accuracy``, steps up to the cable's period (or 0.1 s).
    """
    if scenario.integrator == "runge_kutta2":
        ResetIntegratorFromFlags(simulator, "runge_kutta2", scenario.cable_time_step)
    else:
        max_step = scenario.cable_time_step if scenario.cable_time_step > 0 else 0.1
        ResetIntegratorFromFlags(simulator, "runge_kutta3", max_step)
        simulator.get_mutable_integrator().set_target_accuracy(scenario.integrator_accuracy)


def prepare_simulator(scenario: Scenario) -> tuple[Simulator, TowSystem, TowStatics]:
    """Drake's Simulator of ``scenario`` at its steady tow, its integrator set, not yet run.

    :func:`solve_statics`, :func:`build_tow_system` at the towed depth,
    :func:`set_initial_state` and :func:`configure_integrator`: what :func:`simulate` runs.

    Returns
    -------
    simulator : Simulator
    system : TowSystem
    statics : TowStatics
    """
    statics = solve_statics(scenario)
    system = build_tow_system(scenario, towfish_depth=statics.towed_depth)
    simulator = Simulator(system.diagram)
    set_initial_state(system, simulator.get_mutable_context(), statics)
    configure_integrator(simulator, scenario)
    return simulator, system, statics


def simulate(
    scenario: Scenario,
    *,
    label: str = "towed system",
    progress: bool = True,
    stream: TextIO | None = None,
) -> TowRun:
    """Build, solve the statics, set the initial state and run one scenario.

    Parameters
    ----------
    scenario : Scenario
    label : str
        Name of the run in progress and error messages.
    progress : bool
        Print progress lines (to ``stream``, default standard error).
    stream : file, optional

    Returns
    -------
    TowRun

    Raises
    ------
    tow_drake.simulation.SimulationDiverged
        If a state turns non-finite; the message says when.
    """
    simulator, system, statics = prepare_simulator(scenario)
    context = simulator.get_mutable_context()
    wall = run_with_progress(
        simulator,
        scenario.duration,
        label=label,
        stream=(stream or sys.stderr) if progress else None,
    )
    logs = {name: logger.FindLog(context) for name, logger in system.loggers.items()}
    return TowRun(scenario, statics, system, simulator, logs, wall)

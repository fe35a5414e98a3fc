"""Benchmark of the towing run in a seaway: its real-time factor and where a step's time goes.

Runs ``scenarios/seaway_ship.yaml`` (the LNG carrier heaving, rolling and pitching under
the Froude-Krylov loads of a JONSWAP sea, its centre of gravity on a track steered by LOS,
the tow point on its stern lever arm; 200 m of cable in 20 elements stepped at 50 ms with
the implicit tie; the towfish under PD; RK2 at 50 ms) and writes into ``--output-dir``
``bench_seaway.md`` and ``summary.json``:

1. the real-time factor of ``--repeats`` runs of the whole scenario (600 s): simulated
   seconds per wall second of the simulation (:attr:`tow_drake.scenarios.TowRun.wall_time`'s
   measure) and per CPU second of this thread (what the run costs, whatever else the
   machine runs), median, min and max, with the load average before and after;
2. where a 50 ms step's time goes: cProfile's own time of each function in a 120 s run,
   grouped by the part of the Diagram its file belongs to, as a share of the profiled time
   and in microseconds per step scaled to the unprofiled CPU time (cProfile slows Python
   functions more than compiled code: the shares are indicative).

The statics, the Diagram and the initial state are built as :func:`tow_drake.simulate`
builds them; only the simulation itself is timed and profiled. ``--quick`` runs 30 s
once and profiles 20 s, for a smoke test.
"""

import cProfile
import dataclasses
import os
import pstats
import statistics
import time
from pathlib import Path

import _single_thread  # noqa: F401  (first: one thread per numerical library)

from tow_drake.io.benchmark import bench_parser
from tow_drake.io.markdown import markdown_table
from tow_drake.io.results import write_table_results
from tow_drake.scenarios import Scenario
from tow_drake.scenarios.run import prepare_simulator
from tow_drake.simulation import run_with_progress

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "seaway_ship.yaml"
PROFILE_DURATION = 120.0  # s
PARTS = {  # the part of the Diagram -> cProfile file-name fragments (first match wins)
    "wave loads (WaveLoadSource)": ("sea/ship_wave_loads.py", "sea/waves.py"),
    "ship heave-roll-pitch (ShipHeaveRollPitch)": ("sea/ship_roll.py",),
    "ship tow point (ShipTowPoint)": ("sea/ship_motion.py",),
    "track (PrescribedTrack)": ("vehicles/prescribed_track.py",),
    "LOS guidance": ("guidance/los.py",),
    "towfish controller (PD) and pursuit guidance": ("control/", "guidance/pursuit.py"),
    "towfish (MarineVehicle, compiled dynamics)": ("vehicles/",),
    "cable step (Newton, kernels, banded LU)": ("cable/",),
    "divergence monitor": ("tow_drake/simulation.py",),
    "namedview access (pydrake containers)": ("pydrake/common/containers.py",),
}
DRAKE = "Drake (C++ loop, port evaluation, loggers), numpy"


def timed_run(scenario: Scenario) -> dict[str, float]:
    """One run's wall and CPU seconds of the simulation, and the real-time factors."""
    simulator, _, _ = prepare_simulator(scenario)
    cpu_start = time.thread_time()
    wall = run_with_progress(simulator, scenario.duration, stream=None)
    cpu = time.thread_time() - cpu_start
    return {
        "wall_s": wall,
        "cpu_s": cpu,
        "real_time_factor": scenario.duration / wall,
        "cpu_real_time_factor": scenario.duration / cpu,
    }


def profile(scenario: Scenario) -> dict[str, dict[str, float]]:
    """Each part's share of the profiled own time and its microseconds per step."""
    simulator, _, _ = prepare_simulator(scenario)
    cpu = timed_run(scenario)["cpu_s"]  # the same run unprofiled, for the scale
    profiler = cProfile.Profile()
    profiler.enable()
    run_with_progress(simulator, scenario.duration, stream=None)
    profiler.disable()
    totals = dict.fromkeys([*PARTS, DRAKE], 0.0)
    for (filename, _, _), (_, _, own_time, _, _) in pstats.Stats(profiler).stats.items():
        path = filename.replace(os.sep, "/")
        part = next(
            (name for name, fragments in PARTS.items() if any(f in path for f in fragments)),
            DRAKE,
        )
        totals[part] += own_time
    profiled = sum(totals.values())
    steps = scenario.duration / scenario.cable_time_step
    return {
        name: {"share": value / profiled, "us_per_step": 1e6 * cpu / steps * value / profiled}
        for name, value in totals.items()
    }


def _spread(values: list[float]) -> dict[str, float]:
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


def main(argv: list[str] | None = None) -> dict:
    parser = bench_parser(__doc__.splitlines()[0], "output/bench_seaway", "bench_seaway.md")
    parser.add_argument(
        "--repeats", type=int, default=5, help="runs of the whole scenario (default 5)"
    )
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error(f"--repeats must be an integer in [1, inf), got {args.repeats}")
    base = Scenario.from_yaml(SCENARIO)
    duration, repeats = (30.0, 1) if args.quick else (base.duration, args.repeats)
    scenario = dataclasses.replace(base, duration=duration)
    load_start = os.getloadavg()
    runs = [timed_run(scenario) for _ in range(repeats)]
    load_end = os.getloadavg()
    parts = profile(dataclasses.replace(base, duration=20.0 if args.quick else PROFILE_DURATION))
    rtf = _spread([run["real_time_factor"] for run in runs])
    cpu_rtf = _spread([run["cpu_real_time_factor"] for run in runs])
    steps = duration / scenario.cable_time_step
    cpu_per_step = _spread([1e6 * run["cpu_s"] / steps for run in runs])
    lines = [
        f"# Towing in a seaway: {duration:g} s, {scenario.num_elements} elements, "
        f"{scenario.cable_time_step * 1e3:g} ms steps",
        "",
        f"Runs: {repeats}; load average (1, 5, 15 min) "
        f"{', '.join(f'{v:.2f}' for v in load_start)} before, "
        f"{', '.join(f'{v:.2f}' for v in load_end)} after, on {os.cpu_count()} cores.",
        "",
    ]
    lines += markdown_table(
        ["measure", "median", "min", "max"],
        [
            [label, *(f"{spread[key]:{fmt}}" for key in ("median", "min", "max"))]
            for label, spread, fmt in (
                ("real-time factor (wall)", rtf, ".1f"),
                ("real-time factor (CPU of the run)", cpu_rtf, ".1f"),
                ("CPU per step (us)", cpu_per_step, ".0f"),
            )
        ],
    )
    lines.append("")
    lines += markdown_table(
        ["part of a step", "share of the profiled time (%)", "microseconds per step"],
        [
            [name, f"{100 * value['share']:.1f}", f"{value['us_per_step']:.0f}"]
            for name, value in sorted(parts.items(), key=lambda item: -item[1]["share"])
        ],
    )
    summary = {
        "duration_s": duration,
        "num_elements": scenario.num_elements,
        "runs": runs,
        "real_time_factor": rtf,
        "cpu_real_time_factor": cpu_rtf,
        "cpu_us_per_step": cpu_per_step,
        "load_average": {"before": list(load_start), "after": list(load_end)},
        "profile": parts,
    }
    write_table_results(Path(args.output_dir), "bench_seaway.md", lines, summary)
    return summary


if __name__ == "__main__":
    main()

"""Reliability campaign: do random towing scenarios complete, or stop with a clear error?

The sweep ``sweeps/reliability.yaml`` (:mod:`tow_drake.sweeps`): 200 seeded random
scenarios over cable length 50-1000 m, 10-80 elements, tow speed 0.5-5 m/s, a current of
up to 1.5 m/s in a random horizontal direction, every controller on either vehicle
(``autopilot``, ``pd``, ``nn``), both towed bodies (towfish, clump weight) and both towing
ends (the 6-DOF vehicle, a prescribed track), 60 s each, run on a Dask cluster. Every
case must either complete with finite logs, or stop with a clear error: one of the
package's own (``ValueError`` with its message, such as the towing vehicle's missing trim
below 1.5 m/s; ``SimulationDiverged``; ``CableDivergenceError``). The report counts the
completed runs, the stopped ones grouped by their message's type (numbers blanked), the
runs whose logs hold a NaN or an infinity (the bar: none), and anything else as an
unexpected error.

Writes the sweep's table (``results.csv``, ``results.json``, ``figures/``),
``reliability.md`` and ``summary.json`` into ``--output-dir`` (default
``output/reliability``); running again resumes the sweep. ``--quick``: 10 cases of 10 s
on 4-8 elements, for the test suite.
"""

import argparse
import dataclasses
import json
import math
import re
import sys
import time
from pathlib import Path

import pandas as pd

from tow_drake.io.arguments import positive_float, positive_int
from tow_drake.io.results import write_text_atomically
from tow_drake.sweeps import (
    STATUS_OK,
    RandomField,
    SweepSpec,
    run_sweep,
)

REPO = Path(__file__).resolve().parents[1]
SWEEP = REPO / "sweeps" / "reliability.yaml"
#: the errors that are a clear stop: the package's own, with a message saying why
CLEAR_ERRORS = ("ValueError", "StaticDidNotConverge", "SimulationDiverged", "CableDivergenceError")
QUICK_CASES = 10
QUICK_DURATION = 10.0  # (s)
QUICK_ELEMENTS = (4, 8)
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def message_type(message: str) -> str:
    """An error message with its numbers blanked and its details cut: its type.

    ``"no level trim at 0.93 m/s and 3.0 m within the actuator limits (thrust ...)"``
    becomes ``"no level trim at # m/s and # m within the actuator limits"``.
    """
    text = _NUMBER.sub("#", " ".join(str(message).split()))
    cuts = [i for i in (text.find(" ("), text.find(": ")) if i > 0]
    text = text[: min(cuts)] if cuts else text
    return text[:160]


def quick_spec(spec: SweepSpec) -> SweepSpec:
    """The campaign cut to ``QUICK_CASES`` cases of ``QUICK_DURATION`` on few elements."""
    fields = dict(spec.random.fields)
    fields["num_elements"] = RandomField(low=QUICK_ELEMENTS[0], high=QUICK_ELEMENTS[1])
    return dataclasses.replace(
        spec,
        name=f"{spec.name}_quick",
        base=dict(spec.base, duration=QUICK_DURATION, log_period=1.0),
        random=dataclasses.replace(spec.random, count=QUICK_CASES, fields=fields),
    )


def report(
    table: pd.DataFrame, spec: SweepSpec, wall_time: float, workers: str, cases_run: int | None
) -> dict:
    """The campaign's counts from its results table (module docstring).

    Parameters
    ----------
    table : pandas.DataFrame
        The sweep's results (:func:`tow_drake.sweeps.run_sweep`).
    spec : SweepSpec
        The sweep.
    wall_time : float
        Wall time of this call (s), which ran ``cases_run`` of the cases (the others were
        in the table already).
    workers : str
        The cluster, in words.
    cases_run : int or None

    Returns
    -------
    dict
        ``cases``, ``completed``, ``stopped_with_clear_error``, ``unexpected_errors``,
        ``completed_with_nan`` (NaN or inf in a completed run's logs), the stops grouped
        by error type and message type, and timing.
    """
    ok = table[table["status"] == STATUS_OK]
    failed = table[table["status"] != STATUS_OK]
    clear = failed[failed["error_type"].isin(CLEAR_ERRORS) & (failed["error"].str.len() > 0)]
    unexpected = failed.drop(clear.index)
    groups: dict[tuple[str, str], dict] = {}
    for _, row in failed.iterrows():
        key = (row["error_type"], message_type(row["error"]))
        group = groups.setdefault(
            key,
            {
                "error_type": key[0],
                "message_type": key[1],
                "count": 0,
                "failed_at": [],
                "example": row["error"][:300],
            },
        )
        group["count"] += 1
        group["failed_at"] = sorted(set(group["failed_at"]) | {row["failed_at"]})
    by_type = sorted(groups.values(), key=lambda g: -g["count"])
    for group in by_type:
        group["clear"] = group["error_type"] in CLEAR_ERRORS
    nan_runs = int(ok["nan_in_logs"].astype(bool).sum())
    # where the missing trims stop: at a low speed through the water, tow speed less the
    # current's north component (the steady tow heads north)
    water_speed = _water_speed(table)
    level = failed["error"].str.startswith("no level trim")
    fish = failed["error"].str.startswith("no towfish trim")
    vehicle_ok = ok[ok["towing_end"] == "vehicle"]
    case_walls = pd.to_numeric(table["wall_time_s"], errors="coerce")
    summary = {
        "sweep": spec.name,
        "cases": len(table),
        "cases_run_now": cases_run,
        "completed": len(ok),
        "stopped_with_clear_error": len(clear),
        "unexpected_errors": len(unexpected),
        "completed_with_nan_in_logs": nan_runs,
        "stops_by_message_type": by_type,
        "level_trim_stops": {
            "count": int(level.sum()),
            "all_with_the_towing_vehicle": bool((failed[level]["towing_end"] == "vehicle").all()),
            "max_water_speed_m_s": _max(water_speed[failed[level].index]),
            "completed_vehicle_runs_min_water_speed_m_s": _min(water_speed[vehicle_ok.index]),
        },
        "towfish_trim_stops": {
            "count": int(fish.sum()),
            "max_water_speed_m_s": _max(water_speed[failed[fish].index]),
            "completed_towfish_runs_min_water_speed_m_s": _min(
                water_speed[ok[ok["towed_body"] == "towfish"].index]
            ),
        },
        "completed_by": {
            column: {str(k): int(v) for k, v in ok[column].value_counts().sort_index().items()}
            for column in (
                "towing_end",
                "towed_body",
                "towing_controller",
                "towfish_controller",
            )
            if column in ok
        },
        "timing": {
            "cluster": workers,
            "wall_time_this_call_s": wall_time,
            "case_wall_time_s": {
                "sum": float(case_walls.sum()),
                "median": float(case_walls.median()),
                "max": float(case_walls.max()),
            },
            "completed_real_time_factor_median": (
                float(pd.to_numeric(ok["real_time_factor"]).median()) if len(ok) else None
            ),
        },
    }
    return summary


def _water_speed(table: pd.DataFrame) -> pd.Series:
    """Tow speed less the current's north component (m/s): the steady tow's water speed."""
    speed = pd.to_numeric(table["tow_speed"], errors="coerce")
    if "water.current.0" in table:
        speed = speed - pd.to_numeric(table["water.current.0"], errors="coerce")
    return speed


def _max(values: pd.Series) -> float | None:
    return float(values.max()) if len(values) else None


def _min(values: pd.Series) -> float | None:
    return float(values.min()) if len(values) else None


def _fmt(value: float | None) -> str:
    return "-" if value is None else f"{value:.2f}"


def markdown(summary: dict) -> str:
    """The report as Markdown."""
    timing = summary["timing"]
    lines = [
        f"# Reliability campaign `{summary['sweep']}`",
        "",
        f"- cases: {summary['cases']}",
        f"- completed: {summary['completed']}",
        f"- stopped with a clear error: {summary['stopped_with_clear_error']}",
        f"- unexpected errors: {summary['unexpected_errors']}",
        f"- completed runs with NaN or inf in a log: {summary['completed_with_nan_in_logs']}",
        f"- this call ran {summary['cases_run_now']} cases in "
        f"{timing['wall_time_this_call_s']:.1f} s on {timing['cluster']} "
        f"(all cases: sum {timing['case_wall_time_s']['sum']:.1f} s, median "
        f"{timing['case_wall_time_s']['median']:.2f} s, max "
        f"{timing['case_wall_time_s']['max']:.1f} s)",
        "",
        "## Stops by message type",
        "",
        "| count | error | message type | where | clear |",
        "| ---: | --- | --- | --- | --- |",
    ]
    for group in summary["stops_by_message_type"]:
        lines.append(
            f"| {group['count']} | {group['error_type']} | {group['message_type']} | "
            f"{', '.join(group['failed_at'])} | {'yes' if group['clear'] else 'NO'} |"
        )
    lines += ["", "## Completed runs by choice", ""]
    for column, counts in summary["completed_by"].items():
        lines.append(f"- {column}: " + ", ".join(f"{k} {v}" for k, v in counts.items()))
    level, fish = summary["level_trim_stops"], summary["towfish_trim_stops"]
    lines += [
        "",
        "Speeds through the water are the tow speed less the current's north component.",
        "",
        f"- towing vehicle without a level trim: {level['count']} stops (all with the "
        f"towing vehicle: {level['all_with_the_towing_vehicle']}), at most "
        f"{_fmt(level['max_water_speed_m_s'])} m/s through the water; the completed "
        f"vehicle runs from {_fmt(level['completed_vehicle_runs_min_water_speed_m_s'])} m/s",
        f"- towfish without a trim: {fish['count']} stops, at most "
        f"{_fmt(fish['max_water_speed_m_s'])} m/s through the water; the completed towfish "
        f"runs from {_fmt(fish['completed_towfish_runs_min_water_speed_m_s'])} m/s",
        "",
        "The towing vehicle's controller is unused with a prescribed track (towing_end "
        "track); it is counted as drawn.",
    ]
    return "\n".join(lines) + "\n"


def parse_arguments(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output-dir", type=Path, default=Path("output/reliability"))
    parser.add_argument("--sweep", type=Path, default=SWEEP, help="the campaign's sweep file")
    parser.add_argument(
        "--quick", action="store_true", help=f"{QUICK_CASES} cases of {QUICK_DURATION:g} s"
    )
    parser.add_argument("--count", type=positive_int, default=None, help="number of cases")
    parser.add_argument("--duration", type=positive_float, default=None, help="each case (s)")
    parser.add_argument("--workers", type=positive_int, default=2, help="local worker processes")
    parser.add_argument("--scheduler", default=None, help="address of a running Dask scheduler")
    parser.add_argument("--quiet", action="store_true", help="no progress lines")
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> dict:
    """Run (or resume) the campaign and write its report; returns the summary."""
    args = parse_arguments(argv)
    spec = SweepSpec.from_yaml(args.sweep)
    if args.quick:
        spec = quick_spec(spec)
    if args.count is not None:
        spec = dataclasses.replace(spec, random=dataclasses.replace(spec.random, count=args.count))
    if args.duration is not None:
        spec = dataclasses.replace(spec, base=dict(spec.base, duration=args.duration))
    start = time.perf_counter()
    table = run_sweep(
        spec, args.output_dir, scheduler=args.scheduler, workers=args.workers, quiet=args.quiet
    )
    wall = time.perf_counter() - start
    cluster = args.scheduler or f"a local cluster of {args.workers} workers"
    summary = report(table, spec, wall, cluster, table.attrs.get("cases_run"))
    text = json.dumps(summary, indent=2, allow_nan=False, default=_json_default)
    write_text_atomically(args.output_dir / "summary.json", text + "\n")
    write_text_atomically(args.output_dir / "reliability.md", markdown(summary))
    sys.stdout.write(markdown(summary))
    sys.stdout.write(f"results in {args.output_dir}/\n")
    return json.loads(text)


def _json_default(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if hasattr(value, "item"):
        return value.item()
    raise TypeError(f"not JSON-serialisable: {value!r}")


if __name__ == "__main__":
    main()
    raise SystemExit(0)

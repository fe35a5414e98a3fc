"""Steady straight tow over tow speed and cable length: the towfish's depth, the pull.

For each (tow speed, cable length) of a grid, the steady straight tow of
:func:`tow_drake.scenarios.solve_statics` (the ANCF cable's static solution with the
towing vehicle and the towfish trimmed): the towfish's steady depth and the tension at
the tow point (the magnitude of the cable's force on the towing vehicle). Statics only,
no simulation: a few hundredths of a second a point.

The base scenario is that of ``sweeps/speed_length.yaml`` (``--sweep``: the towing
vehicle 3 m deep on a straight heading, the towfish holding its steady depth), the grid a
finer one than the sweep's: 1.5-4 m/s by 0.25 m/s and 100-1000 m by 50 m, 20 elements;
``--quick`` takes the sweep file's own grid on 10 elements. A point whose statics fail
(no trim, no convergence) is left blank in the map and listed in the summary.

Writes ``speed_length_map.png`` (filled contours of both), ``speed_length_map.md`` (the
tables) and ``summary.json`` into ``--output-dir`` (default ``output/speed_length_map``).
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from tow_drake.io.arguments import positive_int, study_parser
from tow_drake.io.markdown import markdown_table
from tow_drake.io.results import write_results
from tow_drake.scenarios import solve_statics
from tow_drake.sweeps import SweepSpec, apply_overrides

REPO = Path(__file__).resolve().parents[1]
SWEEP = REPO / "sweeps" / "speed_length.yaml"
SPEEDS = tuple(np.round(np.arange(1.5, 4.0 + 1e-9, 0.25), 3))  # (m/s)
LENGTHS = tuple(np.arange(100.0, 1000.0 + 1e-9, 50.0))  # (m)
ELEMENTS = 20
QUICK_ELEMENTS = 10


def statics_point(base, speed: float, length: float, elements: int) -> dict:
    """The steady tow at ``speed`` (m/s) on ``length`` (m) of cable: depth, tension, time.

    Returns
    -------
    dict
        ``towfish_depth_m``, ``tow_point_tension_n``, ``towed_body_behind_m`` and
        ``solve_time_s``; ``error`` (the message) instead if the statics failed.
    """
    point = {"speed_m_s": float(speed), "cable_length_m": float(length)}
    start = time.perf_counter()
    try:
        scenario = apply_overrides(
            base,
            {"tow_speed": float(speed), "cable.length": float(length), "num_elements": elements},
        )
        statics = solve_statics(scenario)
    except Exception as error:  # a point that fails is a blank in the map, not a stop
        point.update(error=f"{type(error).__name__}: {error}", solve_time_s=None)
        return point
    velocity = statics.velocity / np.linalg.norm(statics.velocity)
    point.update(
        towfish_depth_m=statics.towed_depth,
        tow_point_tension_n=float(np.linalg.norm(statics.towing_force)),
        towed_body_behind_m=float(-(statics.towed_end - statics.tow_point) @ velocity),
        solve_time_s=time.perf_counter() - start,
        error=None,
    )
    return point


def grid_of(points: list[dict], key: str, speeds, lengths) -> np.ndarray:
    """``key`` of the points as an array (len(lengths), len(speeds)); NaN where failed."""
    values = np.full((len(lengths), len(speeds)), np.nan)
    for p in points:
        if p.get("error") is None:
            i = lengths.index(p["cable_length_m"])
            j = speeds.index(p["speed_m_s"])
            values[i, j] = p[key]
    return values


def plot_map(path: Path, speeds, lengths, depth: np.ndarray, tension: np.ndarray) -> None:
    """Filled contours of the towfish's depth and the tow-point tension."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11.0, 4.6), layout="constrained")
    axes = fig.subplots(1, 2)
    x, y = np.meshgrid(speeds, lengths)
    for ax, values, title, unit, cmap in (
        (axes[0], depth, "towfish steady depth", "m", "viridis_r"),
        (axes[1], tension / 1e3, "tension at the tow point", "kN", "magma"),
    ):
        masked = np.ma.masked_invalid(values)
        if min(values.shape) >= 2:
            filled = ax.contourf(x, y, masked, levels=14, cmap=cmap)
            lines = ax.contour(x, y, masked, levels=7, colors="k", linewidths=0.5)
            ax.clabel(lines, fontsize=7, fmt="%.3g")
        else:
            filled = ax.pcolormesh(x, y, masked, cmap=cmap, shading="nearest")
        fig.colorbar(filled, ax=ax, label=f"{title} ({unit})")
        ax.plot(x.ravel(), y.ravel(), "k.", markersize=1.5, alpha=0.4)
        ax.set_xlabel("tow speed (m/s)")
        ax.set_ylabel("cable length (m)")
        ax.set_title(title)
    fig.suptitle("Steady straight tow (statics), towing vehicle 3 m deep")
    fig.savefig(path, dpi=120)


def markdown(speeds, lengths, depth: np.ndarray, tension: np.ndarray, elements: int) -> str:
    """The two maps as Markdown tables (rows: cable length, columns: tow speed)."""
    lines = [f"# Steady straight tow over speed and cable length ({elements} elements)", ""]
    header = ["length (m)", *(f"{s:g} m/s" for s in speeds)]
    for title, values, fmt in (
        ("Towfish steady depth (m)", depth, "{:.1f}"),
        ("Tension at the tow point (N)", tension, "{:.0f}"),
    ):
        rows = [
            [f"{length:g}", *("-" if np.isnan(v) else fmt.format(v) for v in values[i])]
            for i, length in enumerate(lengths)
        ]
        lines += [f"## {title}", "", *markdown_table(header, rows), ""]
    return "\n".join(lines)


def parse_arguments(argv: list[str] | None) -> argparse.Namespace:
    parser = study_parser(
        __doc__.split("\n\n")[0],
        output_dir="output/speed_length_map",
        quick="the sweep file's grid on 10 elements",
    )
    parser.add_argument("--sweep", type=Path, default=SWEEP, help="sweep file of the base")
    parser.add_argument("--num-elements", type=positive_int, default=None, help="ANCF elements")
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> dict:
    """Run the map; returns the summary (also in ``summary.json``)."""
    args = parse_arguments(argv)
    spec = SweepSpec.from_yaml(args.sweep)
    base = spec.base_scenario()
    if args.quick:
        speeds = tuple(float(v) for v in spec.grid["tow_speed"])
        lengths = tuple(float(v) for v in spec.grid["cable.length"])
    else:
        speeds, lengths = tuple(map(float, SPEEDS)), tuple(map(float, LENGTHS))
    elements = args.num_elements or (QUICK_ELEMENTS if args.quick else ELEMENTS)
    start = time.perf_counter()
    points = [statics_point(base, s, length, elements) for length in lengths for s in speeds]
    total = time.perf_counter() - start
    depth = grid_of(points, "towfish_depth_m", speeds, lengths)
    tension = grid_of(points, "tow_point_tension_n", speeds, lengths)
    failures = [p for p in points if p["error"] is not None]
    summary = {
        "sweep": str(args.sweep),
        "num_elements": elements,
        "speeds_m_s": list(speeds),
        "cable_lengths_m": list(lengths),
        "points": len(points),
        "failed_points": len(failures),
        "failures": failures,
        "towfish_depth_range_m": [float(np.nanmin(depth)), float(np.nanmax(depth))],
        "tow_point_tension_range_n": [float(np.nanmin(tension)), float(np.nanmax(tension))],
        "statics_wall_time_s": total,
        "results": [p for p in points if p["error"] is None],
    }
    table = markdown(speeds, lengths, depth, tension, elements)
    write_results(
        args.output_dir,
        {
            "speed_length_map.png": lambda path: plot_map(path, speeds, lengths, depth, tension),
            "speed_length_map.md": lambda path: path.write_text(table + "\n", encoding="utf-8"),
        },
        summary,
        stream=None,
    )
    sys.stdout.write(
        f"{len(points) - len(failures)} of {len(points)} points solved in {total:.1f} s; "
        f"towfish depth {summary['towfish_depth_range_m'][0]:.1f}-"
        f"{summary['towfish_depth_range_m'][1]:.1f} m, tension "
        f"{summary['tow_point_tension_range_n'][0]:.0f}-"
        f"{summary['tow_point_tension_range_n'][1]:.0f} N; results in {args.output_dir}/\n"
    )
    return summary


if __name__ == "__main__":
    main()
    raise SystemExit(0)

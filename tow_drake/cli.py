"""The ``tow-drake`` command line: run, statics, sweep, linearize, identify.

Built on `Typer <https://typer.tiangolo.com>`_; ``tow-drake --help`` and
``tow-drake COMMAND --help`` list the options. Each command reads a YAML file
(:class:`~tow_drake.scenarios.Scenario`, or a sweep of :mod:`tow_drake.sweeps`), runs the
package on it and writes its results folder whole or not at all
(:func:`tow_drake.io.results.write_results`): a run that fails leaves no folder (and an old
folder of the same name as it was).

A user's mistake ends the command with exit code 1 and one line on standard error, no
traceback: an unknown key (its name and the file), a value out of range (the field, the
value and the accepted range), a missing file, a run that diverged (what, when and
where). Usage errors (a missing argument, an option of the wrong type) exit with 2.

Each command imports what it needs (matplotlib, xarray, Dask, the linearisation) when it
runs; ``--help`` costs what ``import tow_drake`` costs (the package's ``__init__`` imports
Drake and the models).
"""

import contextlib
import dataclasses
import json
import math
import shutil
import subprocess
import sys
from collections.abc import Iterator
from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any, NoReturn

import typer

app = typer.Typer(
    name="tow-drake",
    help="Simulate, linearise and identify underwater towed systems (Drake).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

EXIT_USER_ERROR = 1
DOT_TIMEOUT = 120.0  # (s) the longest the Graphviz picture of a Diagram may take


class UserError(Exception):
    """A mistake the user can fix; its message is printed without a traceback."""


def _fail(message: str) -> NoReturn:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code=EXIT_USER_ERROR)


@contextlib.contextmanager
def _reported(out: Path | None = None) -> Iterator[None]:
    """Turn the package's errors into one line on standard error and exit code 1."""
    from tow_drake.cable import CableDivergenceError
    from tow_drake.cable.stepper import StepDidNotConverge
    from tow_drake.simulation import SimulationDiverged

    nothing = f"; nothing written to {out}" if out is not None else ""
    try:
        yield
    except (SimulationDiverged, CableDivergenceError, StepDidNotConverge) as error:
        _fail(f"the run diverged: {error}{nothing}")
    except (UserError, ValueError, FileNotFoundError) as error:
        _fail(f"{error}{nothing}")


def _load_scenario(path: Path, duration: float | None = None, elements: int | None = None):
    """The scenario of ``path``, with the command line's overrides, validated."""
    from tow_drake.scenarios import Scenario

    try:
        scenario = Scenario.from_yaml(path)
        changes: dict[str, Any] = {}
        if duration is not None:
            changes["duration"] = duration
            if duration > 0.0:  # the logs keep at least 20 samples of a short run
                changes["log_period"] = min(scenario.log_period, duration / 20.0)
        if elements is not None:
            changes["num_elements"] = elements
        return dataclasses.replace(scenario, **changes) if changes else scenario
    except ValueError as error:
        message = str(error)
        raise UserError(message if str(path) in message else f"{path}: {message}") from error


def _yaml_argument(metavar: str, help: str):
    """The type of a command's argument: an existing, readable YAML file."""
    return Annotated[
        Path,
        typer.Argument(
            exists=True,
            dir_okay=False,
            readable=True,
            metavar=metavar,
            help=help,
            show_default=False,
        ),
    ]


def _out_option(help: str):
    """The type of a command's ``--out``/``-o`` option: a folder."""
    return Annotated[
        Path, typer.Option("--out", "-o", file_okay=False, help=help, show_default=False)
    ]


def _names_option(flag: str, help: str):
    """The type of a repeatable option of signal names (None: the command's default)."""
    return Annotated[list[str] | None, typer.Option(flag, help=help, show_default=False)]


ScenarioArgument = _yaml_argument("SCENARIO", "Scenario YAML (tow_drake.Scenario; see scenarios/).")
OutOption = _out_option("Results folder; written whole or not at all (an old one is replaced).")
ElementsOption = Annotated[
    int | None,
    typer.Option(
        "--elements", min=1, help="Cable elements, instead of the scenario's num_elements."
    ),
]
QuietOption = Annotated[
    bool, typer.Option("--quiet", "-q", help="No progress bar or summary; errors only.")
]


# ---------------------------------------------------------------------------------------
# run
# ---------------------------------------------------------------------------------------


def run_writers(run, *, animation: bool = True) -> dict:
    """File name -> writer of every file ``tow-drake run`` puts in its folder.

    Figures (:func:`tow_drake.viz.tow_plots.writers`), the animation unless
    ``animation`` is False, ``logs.nc`` (:func:`tow_drake.io.logs.write_logs`), the
    Diagram as Graphviz text ``diagram.dot`` and, where the ``dot`` program exists, its
    picture ``diagram.png``. ``summary.json`` is added by
    :func:`~tow_drake.io.results.write_results`.
    """
    from tow_drake.io.logs import write_logs
    from tow_drake.viz import tow_plots

    graph = run.system.diagram.GetGraphvizString()
    writers = dict(tow_plots.writers(run, animation=animation))
    writers["logs.nc"] = lambda path: write_logs(run, path)
    writers["diagram.dot"] = lambda path: path.write_text(graph, encoding="utf-8")
    dot = shutil.which("dot")
    if dot is not None:
        writers["diagram.png"] = lambda path: subprocess.run(
            [dot, "-Tpng", "-o", str(path)],
            input=graph,
            text=True,
            check=True,
            capture_output=True,
            timeout=DOT_TIMEOUT,
        )
    return writers


@app.command()
def run(
    scenario: ScenarioArgument,
    out: OutOption,
    duration: Annotated[
        float | None, typer.Option(help="Simulated time (s), instead of the scenario's.")
    ] = None,
    elements: ElementsOption = None,
    quiet: QuietOption = False,
    no_animation: Annotated[
        bool, typer.Option("--no-animation", help="Skip the 3-D animation (animation.html).")
    ] = False,
) -> None:
    """Simulate a scenario and write its figures, logs and summary.

    Writes into OUT: trajectories.png, interaction_forces.png, states.png, tension.png,
    animation.html (Meshcat), summary.json, logs.nc (every log, NetCDF; read it with
    xarray), diagram.dot (the Drake Diagram, Graphviz) and diagram.png where Graphviz's
    dot is installed.
    """
    import matplotlib

    matplotlib.use("Agg")
    from tow_drake.io.results import write_results
    from tow_drake.scenarios import simulate

    with _reported(out):
        case = _load_scenario(scenario, duration, elements)
        result = simulate(
            case, label=f"run of {scenario.name}", progress=not quiet, stream=sys.stderr
        )
        write_results(
            out,
            run_writers(result, animation=not no_animation),
            result.summary,
            stream=None if quiet else sys.stdout,
        )


# ---------------------------------------------------------------------------------------
# statics
# ---------------------------------------------------------------------------------------


def statics_summary(scenario, statics) -> dict[str, Any]:
    """The steady tow of ``scenario`` as JSON-ready key figures (SI; angles in deg).

    Parameters
    ----------
    scenario : Scenario
    statics : TowStatics
        From :func:`tow_drake.scenarios.solve_statics`.

    Returns
    -------
    dict
        Tow speed, towed depth, layback, the cable's force on each end, the tension and
        cable angle at the tow point, and the trims of the vehicles the scenario has.
    """
    import numpy as np

    speed = float(np.linalg.norm(statics.velocity))
    direction = statics.velocity / speed
    offset = statics.towed_end - statics.tow_point
    force = np.asarray(statics.towing_force)
    summary: dict[str, Any] = {
        "towing_end": scenario.towing_end,
        "towed_body": scenario.towed_body,
        "num_elements": scenario.num_elements,
        "tow_speed_m_s": speed,
        "tow_point_depth_m": float(statics.tow_point[2]),
        "towed_body_depth_m": statics.towed_depth,
        "towed_body_behind_m": float(-offset @ direction),
        "tow_point_tension_n": float(np.linalg.norm(force)),
        "cable_angle_at_tow_point_deg": math.degrees(
            math.atan2(force[2], math.hypot(force[0], force[1]))
        ),
        "towing_end_force_n": np.round(force, 3).tolist(),
        "towed_body_force_n": np.round(statics.towfish_force, 3).tolist(),
    }
    if statics.towing_eta is not None and statics.towing_command is not None:
        thrust, rudder, stern_plane = statics.towing_command
        summary["towing_vehicle_trim"] = {
            "pitch_deg": math.degrees(statics.towing_eta[4]),
            "thrust_n": float(thrust),
            "rudder_deg": math.degrees(rudder),
            "stern_plane_deg": math.degrees(stern_plane),
        }
    if statics.towfish_eta is not None and statics.towfish_command is not None:
        rudder, elevator = statics.towfish_command
        summary["towfish_trim"] = {
            "pitch_deg": math.degrees(statics.towfish_eta[4]),
            "rudder_deg": math.degrees(rudder),
            "elevator_deg": math.degrees(elevator),
        }
    return summary


@app.command()
def statics(
    scenario: ScenarioArgument,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON instead of text.")] = False,
    elements: ElementsOption = None,
) -> None:
    """Print the steady straight tow a scenario starts from.

    The towed body's depth and layback, the cable's force on both ends, the tension and
    cable angle at the tow point, and the vehicles' trims (pitch, thrust, fins).
    """
    from tow_drake.io.results import format_summary
    from tow_drake.scenarios import solve_statics

    with _reported():
        case = _load_scenario(scenario, elements=elements)
        summary = statics_summary(case, solve_statics(case))
    if as_json:
        typer.echo(json.dumps(summary, indent=2, allow_nan=False))
    else:
        typer.echo(f"steady tow of {scenario}")
        typer.echo(format_summary(summary, indent="  ").rstrip("\n"))


# ---------------------------------------------------------------------------------------
# sweep
# ---------------------------------------------------------------------------------------


@app.command()
def sweep(
    sweep_file: _yaml_argument("SWEEP", "Sweep YAML (tow_drake.sweeps; see sweeps/)."),
    out: _out_option("Sweep folder: results.csv, results.json, figures/; a sweep resumes there."),
    scheduler: Annotated[
        str | None,
        typer.Option(help="Address of a running Dask scheduler (tcp://host:8786)."),
    ] = None,
    workers: Annotated[
        int, typer.Option(min=1, help="Worker processes of the local Dask cluster.")
    ] = 2,
    quiet: QuietOption = False,
) -> None:
    """Run a parameter sweep on a Dask cluster (local, or --scheduler).

    Each case is the sweep's base scenario with its overrides; a failed case is a row of
    the table, not an error. Cases already in OUT's table are not run again.
    """
    try:
        from tow_drake.sweeps import run_sweep
    except ImportError as error:
        _fail(f"tow-drake sweep needs tow_drake.sweeps.run_sweep: {error}")
    with _reported():
        table = run_sweep(sweep_file, out, scheduler=scheduler, workers=workers, quiet=quiet)
    if not quiet:  # one line on standard output (run_sweep's progress is on standard error)
        done = ""
        if "status" in getattr(table, "columns", ()):
            counts = table["status"].value_counts().to_dict()
            done = ": " + ", ".join(f"{count} {status}" for status, count in counts.items())
        typer.echo(f"{len(table)} cases{done}; results in {out}/")


# ---------------------------------------------------------------------------------------
# linearize
# ---------------------------------------------------------------------------------------


def _write_rows(path: Path, rows: list[dict]) -> None:
    import csv

    with open(path, "w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]) if rows else ["empty"])
        writer.writeheader()
        writer.writerows(rows)


def _save_linear_model(model, path: Path) -> None:
    """A LinearModel's matrices, operating point and signal names and units as ``.npz``."""
    import numpy as np

    arrays = {
        name: np.asarray(getattr(model, name), dtype=float)
        for name in ("A", "B", "C", "D", "x0", "drift", "u0", "y0")
    }
    for kind in ("state", "input", "output"):
        arrays[f"{kind}_names"] = np.asarray(getattr(model, f"{kind}_names"), dtype=str)
        arrays[f"{kind}_units"] = np.asarray(getattr(model, f"{kind}_units"), dtype=str)
    with open(path, "wb") as handle:  # np.savez would append .npz to a bare name
        np.savez(handle, **arrays)


def linearization_summary(model, analysis) -> dict[str, Any]:
    """Key figures of a linearised towed system and its modes (JSON-ready, SI).

    Parameters
    ----------
    model : LinearModel
        From :func:`tow_drake.scenarios.linearize_tow_system`.
    analysis : ModalAnalysis
        From :func:`tow_drake.linearization.modal_analysis`.

    Returns
    -------
    dict
        Sizes, the inputs and outputs with their units, the notes, the neutral modes,
        stability of the other modes, the least damped modes and a count by family.
    """
    from collections import Counter

    modes = [m for m in analysis.modes if not m.name.startswith("neutral")]
    families = Counter(m.name for m in analysis.modes)
    return {
        "num_states": model.num_states,
        "num_inputs": model.num_inputs,
        "num_outputs": model.num_outputs,
        "inputs": dict(zip(model.input_names, model.input_units, strict=True)),
        "outputs": dict(zip(model.output_names, model.output_units, strict=True)),
        "notes": list(model.notes),
        "neutral_modes": sorted(model.neutral_modes),
        "stable_apart_from_neutral_modes": all(m.eigenvalue.real < 0.0 for m in modes),
        "least_damped_mode": analysis.least_damped().as_dict() if modes else None,
        "lowest_damping_ratio_mode": analysis.lowest_damping_ratio().as_dict() if modes else None,
        "modes_by_family": dict(sorted(families.items())),
    }


@app.command()
def linearize(
    scenario: ScenarioArgument,
    out: OutOption,
    inputs: _names_option("--input", "An input by name (repeat it); default the commands.") = None,
    outputs: _names_option(
        "--output", "An output by name (repeat it); default towfish_depth."
    ) = None,
    elements: ElementsOption = None,
) -> None:
    """Linearise the whole towed system about its steady tow, and name its modes.

    Uses tow_drake.scenarios.linearize_tow_system (the continuous linear model in the
    frame moving with the tow) and modal_analysis. Writes into OUT: linear_model.npz (A,
    B, C, D, the operating point, the signals' names and units), modes.md and modes.csv
    (every mode: eigenvalue, frequency, damping, name), summary.json (sizes, stability,
    the least damped modes, the steady tow).
    """
    from tow_drake.io.results import write_results
    from tow_drake.linearization import modal_analysis
    from tow_drake.scenarios import linearize_tow_system, steady_tow_system

    with _reported(out):
        case = _load_scenario(scenario, elements=elements)
        steady, system, context = steady_tow_system(case)
        model = linearize_tow_system(system, context, inputs=inputs, outputs=outputs)
        analysis = modal_analysis(model)
        summary = {
            "scenario": str(scenario),
            **linearization_summary(model, analysis),
            "steady_tow": statics_summary(case, steady),
        }
        rows = []
        for mode in analysis.modes:
            row = mode.as_dict()
            row["shares"] = "; ".join(f"{k} {v:.2f}" for k, v in row["shares"].items())
            rows.append(row)
        write_results(
            out,
            {
                "linear_model.npz": lambda path: _save_linear_model(model, path),
                "modes.md": lambda path: path.write_text(analysis.table(), encoding="utf-8"),
                "modes.csv": lambda path: _write_rows(path, rows),
            },
            summary,
            stream=None,
        )
    stable = summary["stable_apart_from_neutral_modes"]
    typer.echo(
        f"{model.num_states} states, {model.num_inputs} inputs, {model.num_outputs} outputs; "
        f"{'stable' if stable else 'UNSTABLE'} apart from the neutral modes "
        f"{', '.join(summary['neutral_modes']) or '(none)'}; results in {out}/"
    )


# ---------------------------------------------------------------------------------------
# identify
# ---------------------------------------------------------------------------------------


class Method(StrEnum):
    """Identification methods of :mod:`tow_drake.sysid`."""

    ssest = "ssest"
    n4sid = "n4sid"


def _plot_validation(times, measured, simulated, fit: float, path: Path) -> None:
    import matplotlib.pyplot as plt
    import numpy as np

    from tow_drake.viz.plots import save_figure

    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(times, np.degrees(measured), "k.", markersize=2, label="measured (noisy)")
    ax.plot(times, np.degrees(simulated), label=f"identified model: fit {fit:.1f} %")
    ax.set(xlabel="time (s)", ylabel="roll (deg)", title="Validation half of the record")
    ax.legend()
    save_figure(fig, path, dpi=120)


@app.command()
def identify(
    out: OutOption,
    duration: Annotated[
        float, typer.Option(min=60.0, help="Length of the simulated record (s).")
    ] = 3600.0,
    order: Annotated[int, typer.Option(min=1, max=20, help="Model order.")] = 2,
    method: Annotated[Method, typer.Option(help="Identification method.")] = Method.ssest,
    seed: Annotated[int, typer.Option(help="Seed of the sea and of the noise.")] = 0,
    quiet: QuietOption = False,
) -> None:
    """Identify the LNG carrier's wave-moment-to-roll model from JONSWAP data.

    Simulates the linear roll model under a JONSWAP sea with Drake, sampled every 0.5 s
    with 2 % measurement noise, identifies an LTI model on the first half of the record
    and judges it on the second (as analysis/roll_identification.py). Writes into OUT:
    poles.csv, model.json (A, B, C, D, dt), validation.png and summary.json (fit, poles,
    dominant period and damping against the true roll mode).
    """
    import matplotlib

    matplotlib.use("Agg")
    import numpy as np

    from tow_drake import sysid
    from tow_drake.io.results import write_results
    from tow_drake.sea.ship_in_waves import NOISE_FRACTION, SAMPLE_PERIOD, sample_roll_record
    from tow_drake.sea.ship_roll import roll_coefficients
    from tow_drake.sea.waves import IrregularSeaParams, WaveField

    with _reported(out):
        rng = np.random.default_rng(seed)
        field = WaveField.irregular(IrregularSeaParams(seed=seed + 1))
        if not quiet:
            typer.echo(f"simulating {duration:g} s of JONSWAP sea ...", err=True)
        record = sample_roll_record("JONSWAP", field, duration, rng)
        u, y = record.estimation()
        if method is Method.ssest:
            model = sysid.ssest(u, y, order, SAMPLE_PERIOD)
        else:
            model = sysid.n4sid(u, y, order, SAMPLE_PERIOD)
        u_val, y_val = record.validation()
        y_hat, fit, _ = sysid.compare(model, u_val, y_val)
        described = sysid.describe_model(model, u_val, y_val)
        truth = roll_coefficients()
        poles = model.poles()
        pole_rows = []
        for pole in poles:
            s = complex(np.log(complex(pole)) / SAMPLE_PERIOD)  # the continuous-time pole
            pole_rows.append(
                {
                    "real": float(pole.real),
                    "imag": float(pole.imag),
                    "modulus": float(abs(pole)),
                    "natural_frequency_rad_s": abs(s),
                    "damping_ratio": -s.real / abs(s) if abs(s) > 0 else math.nan,
                }
            )
        period = float(described["dominant_period_s"])
        damping = float(described["dominant_damping_ratio"])
        summary = {
            "record": "JONSWAP",
            "duration_s": duration,
            "sample_period_s": SAMPLE_PERIOD,
            "noise_fraction": NOISE_FRACTION,
            "seed": seed,
            "method": method.value,
            "order": order,
            "fit_validation_percent": float(np.min(fit)),
            "stable": bool(model.is_stable()),
            "poles": [[r["real"], r["imag"]] for r in pole_rows],
            "dominant_period_s": period,
            "dominant_damping_ratio": damping,
            "truth": {
                "natural_period_s": truth.natural_period,
                "damping_ratio": truth.damping_ratio,
            },
            "period_error_percent": 100.0 * (period / truth.natural_period - 1.0),
            "damping_error_percent": 100.0 * (damping / truth.damping_ratio - 1.0),
        }
        summary = json.loads(json.dumps(summary).replace("NaN", "null"))
        matrices = {
            "A": np.asarray(model.A).tolist(),
            "B": np.asarray(model.B).tolist(),
            "C": np.asarray(model.C).tolist(),
            "D": np.asarray(model.D).tolist(),
            "dt": model.dt,
            "input": "wave roll moment (N m)",
            "output": "roll angle (rad)",
        }
        times = record.times[record.half :]
        write_results(
            out,
            {
                "poles.csv": lambda path: _write_rows(path, pole_rows),
                "model.json": lambda path: path.write_text(json.dumps(matrices, indent=2)),
                "validation.png": lambda path: _plot_validation(
                    times, y_val[:, 0], y_hat[:, 0], float(np.min(fit)), path
                ),
            },
            summary,
            stream=None,
        )
    if not quiet:
        typer.echo(
            f"{method.value} order {order}: fit {summary['fit_validation_percent']:.2f} %, "
            f"{'stable' if summary['stable'] else 'unstable'}, dominant period "
            f"{period:.4f} s (true {truth.natural_period:.4f} s), damping {damping:.4f} "
            f"(true {truth.damping_ratio:.4f}); results in {out}/"
        )


def main() -> None:
    """Entry point of ``python -m tow_drake.cli``."""
    app()


if __name__ == "__main__":
    main()

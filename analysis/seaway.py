"""Towing in a seaway: the towfish's response, the cable tension, PD against NN, and the
identified wave-response models against the true ones, over three sea states.

Each sea state of :data:`SEA_STATES` (long-crested JONSWAP, the waves' direction and seed of
the scenario file) is run on the scenario (default ``scenarios/seaway_ship.yaml``: the LNG
carrier tows the towfish at 2 m/s on 200 m of cable, 20 elements, LOS through a gentle
course change) three times:

- ``pd``: the ship's true heave-roll-pitch model, the towfish under the thesis PD;
- ``nn``: the same sea, the towfish under the NN adaptive controller;
- ``pd_identified``: the ship's wave response identified from a record of other waves of
  the same sea state (:func:`~tow_drake.sea.ship_motion.identify_ship_motion`), the
  towfish under PD: the identified model's error as the towfish sees it.

In the middle sea state the semi-submersible towing vehicle tows instead of the ship, with
the Froude-Krylov strip loads on its hull (``vehicle``) and with its identified wave
response on its calm-water track as a stand-in (``vehicle_identified``).

Every statistic is taken after :data:`SETTLE` s (the start from the still-water steady tow
with the waves at full height). What is computed:

- spectra (:func:`~tow_drake.sea.spectra.estimate_spectrum`, Welch): the sea's elevation at
  the ship against the JONSWAP spectrum, the tow point's heave, the towfish's depth and
  pitch;
- the transfer from tow-point heave to towfish depth: identified from the ``pd`` run by
  :func:`tow_drake.sysid.n4sid` (both records band-passed by one zero-phase filter about
  the heave's band; order by validation fit on the record's second half) and
  from the linearisation (:func:`~tow_drake.scenarios.linearize_tow_system` of the same
  ship tow in still water, inputs the ship's heave, roll and pitch with their rates folded
  in, :data:`~tow_drake.scenarios.SHIP_MOTION_RATES`: its heave column is the
  tow-point heave transfer, the tow point then moving purely vertically); the run's tow
  point also surges and sways with the ship's pitch and roll, which the single-input
  transfer leaves out, so the sharper check is the linear model's prediction of the
  towfish depth from the run's logged heave, roll and pitch (all three inputs) against the
  run's towfish depth, band-passed as the identification, as a fit (%), beside the
  prediction by the heave column alone from the tow-point heave;
- cable tension at both ends (the tension at the first and last Gauss points,
  :func:`~tow_drake.sea.spectra.tension_statistics`: mean, standard deviation, extremes,
  slack events below 0 N);
- PD against NN: the towfish's depth error (RMS and largest) and pitch standard deviation
  over the whole record (the course change included), and the standard deviations of the
  depth error and pitch in the sea's band (what the waves cause);
- identified against true: the tow point's heave and the towfish's depth of the two runs
  on the same waves, as a fit (100 (1 - |y_id - y| / |y - mean y|), %);
- the real-time factor of every run.

Writes into ``--output-dir``: ``spectra.png``, ``transfer.png``, ``tension.png``,
``identified_vs_true.png``, ``seaway.md`` (the tables), ``summary.json`` and
``animation.html`` (the middle sea state's ``pd`` run in 3-D).

Usage::

    python analysis/seaway.py [--scenario FILE] [--output-dir DIR] [--quick] [--ship-only]
                              [--no-animation]

``--quick``: the middle sea state only, 240 s, 10 elements (a smoke test).
"""

import dataclasses
import math
import sys
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import _single_thread  # noqa: F401  (first: one thread per numerical library)
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from tow_drake import sysid
from tow_drake.io.markdown import markdown_table
from tow_drake.io.results import write_results
from tow_drake.linearization import LinearModel
from tow_drake.scenarios import (
    SHIP_MOTION_INPUTS,
    SHIP_MOTION_RATES,
    Scenario,
    Schedule,
    linearize_tow_system,
    simulate,
    steady_tow_system,
)
from tow_drake.scenarios.run import TowRun
from tow_drake.sea.spectra import (
    energetic_band,
    estimate_spectrum,
    state_space_frequency_response,
    tension_statistics,
)
from tow_drake.sea.waves import JonswapParams, jonswap_spectrum
from tow_drake.viz import tow_plots
from tow_drake.viz.plots import save_figure

SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "seaway_ship.yaml"
SEA_STATES = {
    "SS3 slight": JonswapParams(significant_height=1.0, peak_period=7.0),
    "SS4 moderate": JonswapParams(significant_height=2.5, peak_period=10.0),
    "SS5 rough": JonswapParams(significant_height=4.0, peak_period=12.0),
}
"""Name -> JONSWAP sea state (Hs in m, Tp in s, gamma 3.3); the WMO sea-state codes."""
VEHICLE_SEA_STATE = "SS4 moderate"
"""The sea state of the towing-vehicle runs."""
SETTLE = 100.0  # (s) start-up discarded from every statistic
SEGMENT = 200.0  # (s) Welch segment (resolution 0.031 rad/s; 4 segments in 500 s at 50 %)
ORDERS = (2, 4, 6, 8)  # n4sid orders tried for the run's transfer
ORDER_FIT_MARGIN = 0.5  # (fit points) lowest order within this of the best validation fit
TRANSFER_BAND_FRACTION = 0.1  # the transfer is compared where the heave spectrum is >= 10 %
PREFILTER_ORDER = 4  # Butterworth band-pass on both records before identification
PREFILTER_WIDENING = 2.0  # the pass band: the compared band, twice as wide each side
QUICK = {"duration": 240.0, "num_elements": 10, "settle": 60.0, "segment": 90.0}


def parse_arguments(argv: list[str] | None):
    from tow_drake.io.arguments import run_parser

    parser = run_parser(__doc__.splitlines()[0], output_dir="output/seaway", duration=None)
    parser.add_argument("--scenario", type=Path, default=SCENARIO, help="Scenario YAML")
    parser.add_argument(
        "--quick", action="store_true", help="the middle sea state only, 240 s, 10 elements"
    )
    parser.add_argument("--ship-only", action="store_true", help="skip the towing-vehicle runs")
    return parser.parse_args(argv)


def runs_of(base: Scenario, sea_states: dict[str, JonswapParams], *, vehicle: bool = True) -> dict:
    """Every run's Scenario: (sea state, run name) -> Scenario (module docstring).

    ``vehicle``: with the towing-vehicle runs (in :data:`VEHICLE_SEA_STATE`, or in the
    only sea state).
    """
    cases = {}
    for name, spectrum in sea_states.items():
        sea = dataclasses.replace(base.sea, spectrum=spectrum)
        ship = dataclasses.replace(base, sea=sea, towing_end="ship", wave_response="true")
        cases[(name, "pd")] = dataclasses.replace(ship, towfish_controller="pd")
        cases[(name, "nn")] = dataclasses.replace(ship, towfish_controller="nn")
        cases[(name, "pd_identified")] = dataclasses.replace(
            ship, towfish_controller="pd", wave_response="identified"
        )
        if vehicle and (name == VEHICLE_SEA_STATE or len(sea_states) == 1):
            vehicle = dataclasses.replace(
                ship, towing_end="vehicle", towing_controller="pd", towfish_controller="pd"
            )
            cases[(name, "vehicle")] = vehicle
            cases[(name, "vehicle_identified")] = dataclasses.replace(
                vehicle, wave_response="identified"
            )
    return cases


def settled(run: TowRun, name: str, settle: float) -> tuple[np.ndarray, np.ndarray]:
    """Times (s) and data of log ``name`` after ``settle`` s."""
    log = run.logs[name]
    keep = log.sample_times() >= settle
    return log.sample_times()[keep], log.data()[:, keep]


def response_signals(run: TowRun, settle: float) -> dict[str, np.ndarray]:
    """The settled records a seaway statistic uses (m, rad, N)."""
    t, fish = settled(run, "towfish_state", settle)
    _, reference = settled(run, "towfish_reference", settle)
    _, tow_point = settled(run, "tow_point", settle)
    _, tension = settled(run, "tension", settle)
    signals = {
        "time": t,
        "tow_point_heave": tow_point[2],
        "towfish_depth": fish[2],
        "towfish_depth_error": fish[2] - reference[0],
        "towfish_pitch": fish[4],
        "tension_towing_end": tension[0],
        "tension_towfish_end": tension[-1],
    }
    if "wave_elevation" in run.logs:
        signals["elevation"] = settled(run, "wave_elevation", settle)[1][0]
    return signals


def sea_band(spectrum: JonswapParams) -> tuple[float, float]:
    """The sea's energetic band (rad/s): where its JONSWAP density is at least
    :data:`TRANSFER_BAND_FRACTION` of the peak."""
    omega = np.linspace(0.05, 5.0, 4000)
    return energetic_band(omega, jonswap_spectrum(omega, spectrum), TRANSFER_BAND_FRACTION)


def run_statistics(run: TowRun, settle: float) -> dict:
    """Depth, pitch and tension statistics of one run (SI, JSON-serialisable).

    Besides the whole record's figures, the towfish's depth error and pitch in the sea's
    band (:func:`sea_band`, through :func:`wave_band_filter`): what the waves cause, apart
    from the course change and slow drift.
    """
    s = response_signals(run, settle)
    t = s["time"]
    error = s["towfish_depth_error"]
    dt = float(np.mean(np.diff(t)))
    band_pass = wave_band_filter(dt, sea_band(run.scenario.sea.spectrum))
    out = {
        "tow_point_heave_std_m": float(np.std(s["tow_point_heave"])),
        "towfish_depth_wave_band_error_std_m": float(np.std(band_pass(error))),
        "towfish_pitch_wave_band_std_deg": float(np.degrees(np.std(band_pass(s["towfish_pitch"])))),
        "towfish_depth_std_m": float(np.std(s["towfish_depth"])),
        "towfish_depth_rms_error_m": float(np.sqrt(np.mean(error**2))),
        "towfish_depth_max_error_m": float(np.max(np.abs(error))),
        "towfish_pitch_std_deg": float(np.degrees(np.std(s["towfish_pitch"]))),
        "real_time_factor": float(run.logs["tow_point"].sample_times()[-1] / run.wall_time),
    }
    if "elevation" in s:
        out["elevation_std_m"] = float(np.std(s["elevation"]))
    for end in ("towing_end", "towfish_end"):
        stats = tension_statistics(t, s[f"tension_{end}"])
        out[f"tension_{end}"] = {
            "mean_n": stats.mean,
            "std_n": stats.std,
            "max_n": stats.maximum,
            "min_n": stats.minimum,
            "slack_events": stats.slack_events,
            "slack_time_s": stats.slack_time,
        }
    return out


def identified_against_true(true: TowRun, identified: TowRun, settle: float) -> dict:
    """Fits of the identified run's tow-point heave and towfish depth to the true run's."""
    a, b = response_signals(true, settle), response_signals(identified, settle)
    n = min(a["time"].size, b["time"].size)
    return {
        "tow_point_heave_fit_percent": sysid.fit_percent(
            a["tow_point_heave"][:n], b["tow_point_heave"][:n]
        ),
        "towfish_depth_fit_percent": sysid.fit_percent(
            a["towfish_depth"][:n], b["towfish_depth"][:n]
        ),
        "towfish_depth_rms_difference_m": float(
            np.sqrt(np.mean((b["towfish_depth"][:n] - a["towfish_depth"][:n]) ** 2))
        ),
    }


_LINEAR_MODELS: dict[str, LinearModel] = {}


def linearised_transfer(run: TowRun) -> LinearModel:
    """The linear ship-motion -> towfish depth model of the run's steady tow.

    The run's ship tow in still water (``sea`` None: no wave motion, the operating point),
    no guidance, its heading held at the run's initial heading (without a current the
    model does not depend on the heading), linearised with the six wave-motion inputs
    (:data:`~tow_drake.scenarios.SHIP_MOTION_INPUTS`) and its value and rate inputs
    folded (:meth:`~tow_drake.linearization.LinearModel.fold_rate_inputs`: H = H_value +
    s H_rate), neutral modes removed. Inputs ``ship_heave`` (m, +down), ``ship_roll``,
    ``ship_pitch`` (rad); output ``towfish_depth`` (m). With roll and pitch zero the tow
    point moves by the heave alone, vertically: the ``ship_heave`` column is the
    tow-point heave transfer.

    Raises
    ------
    ValueError
        If the run's towing end is not the ship.
    """
    s = run.scenario
    if s.towing_end != "ship":
        raise ValueError(
            f"linearised_transfer needs a run towed by the ship, got towing_end {s.towing_end!r}"
        )
    still = dataclasses.replace(
        s, sea=None, guidance=None, heading=Schedule.constant(s.heading.value(0.0))
    )
    key = repr(still)  # the sea states' runs share their still-water tow: one model
    if key not in _LINEAR_MODELS:
        _, system, context = steady_tow_system(still)
        model = linearize_tow_system(
            system,
            context,
            inputs=[name for name, _ in SHIP_MOTION_INPUTS],
            outputs=["towfish_depth"],
        )
        _LINEAR_MODELS[key] = model.without_neutral_modes().fold_rate_inputs(SHIP_MOTION_RATES)
    return _LINEAR_MODELS[key]


def wave_band_filter(dt: float, band: tuple[float, float]):
    """The zero-phase band-pass of the transfer study: ``x -> filtered x - mean x``.

    Butterworth of order :data:`PREFILTER_ORDER` (forward and backward), pass band
    ``band`` (rad/s) widened :data:`PREFILTER_WIDENING` times each side, its upper edge at
    most 0.95 of the Nyquist frequency of the sample period ``dt`` (s).
    """
    from scipy.signal import butter, sosfiltfilt

    low, high = band[0] / PREFILTER_WIDENING, band[1] * PREFILTER_WIDENING
    nyquist = math.pi / dt
    sos = butter(
        PREFILTER_ORDER, [low / nyquist, min(high / nyquist, 0.95)], "bandpass", output="sos"
    )
    return lambda x: sosfiltfilt(sos, np.asarray(x) - np.mean(x))


def identified_transfer(
    run: TowRun, settle: float, band: tuple[float, float]
) -> tuple[sysid.StateSpaceModel, float]:
    """n4sid of tow-point heave -> towfish depth on the run's record; its validation fit.

    Both records pass the same zero-phase band-pass filter (:func:`wave_band_filter`):
    one filter on input and output leaves their transfer unchanged, and it removes what
    the tow-point heave does not cause at wave frequencies (the slow depth changes of the
    course change, the controller's drift), which would otherwise dominate the fit.
    """
    s = response_signals(run, settle)
    dt = float(np.mean(np.diff(s["time"])))
    band_pass = wave_band_filter(dt, band)
    u = band_pass(s["tow_point_heave"])
    y = band_pass(s["towfish_depth"])
    half = u.size // 2
    fits, models = {}, {}
    for order in ORDERS:
        model = sysid.n4sid(u[:half], y[:half], order, dt)
        models[order] = model
        fits[order] = float(sysid.compare(model, u[half:], y[half:])[1])
    best = max(fits.values())
    order = min(o for o, f in fits.items() if f >= best - ORDER_FIT_MARGIN)
    return models[order], fits[order]


def linear_prediction(
    run: TowRun, linear: LinearModel, settle: float, band: tuple[float, float]
) -> dict:
    """The linear model's towfish depth from the run's logged motions against the run's.

    The model (:func:`linearised_transfer`) starts at rest at the steady tow with the run
    (whose ship starts at rest: the folded model's state is the Diagram's deviation when the
    motion is zero) and is driven over the whole record (linear between samples) by (1) the
    ship's logged
    heave, roll and pitch (``ship_motion``) and (2) its heave column alone by the logged
    tow-point heave (less its initial value). Each prediction and the run's towfish
    depth pass :func:`wave_band_filter`; fits (%, :func:`tow_drake.sysid.fit_percent`)
    after ``settle``.
    """
    import control

    time = run.logs["ship_motion"].sample_times()
    motion = run.logs["ship_motion"].data()[:3]
    depth = run.logs["towfish_state"].data()[2]
    heave = run.logs["tow_point"].data()[2]
    if not (depth.size == heave.size == time.size):
        raise ValueError(
            "the ship_motion, towfish_state and tow_point logs must share their sample "
            f"times, got {time.size}, {depth.size} and {heave.size} samples"
        )
    keep = time >= settle
    band_pass = wave_band_filter(float(np.mean(np.diff(time))), band)
    names = [name for name, _ in SHIP_MOTION_INPUTS[:3]]
    ship = control.forced_response(linear.select(inputs=names).to_control(), time, motion)
    heave_only = control.forced_response(
        linear.select(inputs=["ship_heave"]).to_control(), time, heave - heave[0]
    )
    run_depth = band_pass(depth[keep])
    predicted = band_pass(np.ravel(ship.outputs)[keep])
    predicted_heave_only = band_pass(np.ravel(heave_only.outputs)[keep])
    return {
        "prediction_time": time[keep],
        "prediction_run": run_depth,
        "prediction_linear": predicted,
        "ship_motion_prediction_fit_percent": sysid.fit_percent(run_depth, predicted),
        "heave_only_prediction_fit_percent": sysid.fit_percent(run_depth, predicted_heave_only),
        "band_passed_depth_std_m": float(np.std(run_depth)),
        "band_passed_prediction_std_m": float(np.std(predicted)),
    }


def transfer_comparison(run: TowRun, settle: float, segment: float) -> dict:
    """Identified and linearised transfers over the heave's energetic band, and the linear
    prediction of the towfish depth from the run's motions (:func:`linear_prediction`)."""
    s = response_signals(run, settle)
    dt = float(np.mean(np.diff(s["time"])))
    heave = estimate_spectrum(s["tow_point_heave"], dt, segment_duration=segment)
    peak = np.max(heave.density[1:])
    band = heave.frequency[(heave.density >= TRANSFER_BAND_FRACTION * peak) & (heave.frequency > 0)]
    omega = np.linspace(band.min(), band.max(), 60)
    linear = linearised_transfer(run)
    linear_response = state_space_frequency_response(linear.A, linear.B, linear.C, linear.D, omega)[
        :, 0, linear.input_index("ship_heave")
    ]
    band_edges = (float(band.min()), float(band.max()))
    model, fit = identified_transfer(run, settle, band_edges)
    identified_response = model.frequency_response(omega)[:, 0, 0]
    ratio = identified_response / linear_response
    return {
        "omega": omega,
        "linear": linear_response,
        "identified": identified_response,
        "band_rad_s": [float(omega[0]), float(omega[-1])],
        "identified_order": model.order,
        "identified_validation_fit_percent": fit,
        "max_magnitude_difference_db": float(np.max(np.abs(20 * np.log10(np.abs(ratio))))),
        "max_phase_difference_deg": float(np.max(np.abs(np.degrees(np.angle(ratio))))),
        "linear_gain_at_band_centre": float(np.abs(linear_response[omega.size // 2])),
        **linear_prediction(run, linear, settle, band_edges),
    }


TRANSFER_ARRAYS = (
    "omega",
    "linear",
    "identified",
    "prediction_time",
    "prediction_run",
    "prediction_linear",
)
"""The keys of a :func:`transfer_comparison` that are arrays (left out of the summary)."""


def plot_spectra(runs: dict, sea_states: dict, settle: float, segment: float, path: Path):
    """Rows: sea states; columns: elevation, tow-point heave, towfish depth, towfish pitch."""
    columns = (
        ("elevation", "sea elevation (m^2 s/rad)"),
        ("tow_point_heave", "tow-point heave (m^2 s/rad)"),
        ("towfish_depth", "towfish depth (m^2 s/rad)"),
        ("towfish_pitch", "towfish pitch (rad^2 s/rad)"),
    )
    fig, axes = plt.subplots(
        len(sea_states), len(columns), figsize=(16, 3.4 * len(sea_states)), squeeze=False
    )
    for row, (sea_name, spectrum) in enumerate(sea_states.items()):
        for col, (key, label) in enumerate(columns):
            ax = axes[row, col]
            for run_name, style in (("pd", "-"), ("nn", "--")):
                s = response_signals(runs[(sea_name, run_name)], settle)
                if key not in s or (key in ("elevation", "tow_point_heave") and run_name != "pd"):
                    continue
                dt = float(np.mean(np.diff(s["time"])))
                estimate = estimate_spectrum(s[key], dt, segment_duration=segment)
                ax.semilogy(
                    estimate.frequency[1:], estimate.density[1:], style, label=f"{run_name} (Welch)"
                )
            if key == "elevation":
                omega = np.linspace(0.05, 3.0, 400)
                ax.semilogy(omega, jonswap_spectrum(omega, spectrum), "k:", label="JONSWAP")
            ax.set_xlim(0.0, 2.0)
            # scaled to the wave band's peak (the course change's slow content runs higher)
            peak = max(
                np.max(np.asarray(line.get_ydata())[np.asarray(line.get_xdata()) > 0.2])
                for line in ax.get_lines()
            )
            ax.set_ylim(peak * 1e-4, peak * 30.0)
            ax.set_xlabel("omega (rad/s)")
            ax.set_ylabel(label)
            ax.set_title(
                f"{sea_name}: Hs {spectrum.significant_height:g} m, Tp {spectrum.peak_period:g} s",
                fontsize=9,
            )
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
    save_figure(fig, path, dpi=110)


def plot_transfer(transfers: dict, path: Path) -> None:
    """|H| and phase of tow-point heave -> towfish depth, identified against linearised;
    below, each sea state's band-passed towfish depth against the linear prediction from the
    ship's logged motion."""
    fig = plt.figure(figsize=(10, 6.5 + 2.4 * len(transfers)))
    grid = fig.add_gridspec(2 + len(transfers), 1)
    ax_mag = fig.add_subplot(grid[0])
    ax_phase = fig.add_subplot(grid[1], sharex=ax_mag)
    for index, (sea_name, tr) in enumerate(transfers.items()):
        color = f"C{index}"
        ax_mag.semilogy(tr["omega"], np.abs(tr["identified"]), "--", color=color)
        ax_phase.plot(tr["omega"], np.degrees(np.angle(tr["identified"])), "--", color=color)
        ax_mag.semilogy(tr["omega"], np.abs(tr["linear"]), "-", color=color, label=sea_name)
        ax_phase.plot(tr["omega"], np.degrees(np.angle(tr["linear"])), "-", color=color)
        ax = fig.add_subplot(grid[2 + index])
        fit = tr["ship_motion_prediction_fit_percent"]
        ax.plot(tr["prediction_time"], tr["prediction_run"] * 1e3, color=color, lw=0.9, label="run")
        ax.plot(
            tr["prediction_time"],
            tr["prediction_linear"] * 1e3,
            "k--",
            lw=0.8,
            label=f"linear, from heave, roll and pitch (fit {fit:.0f} %)",
        )
        ax.set_title(f"{sea_name}: towfish depth, band-passed", fontsize=9)
        ax.set_ylabel("(mm, down)")
        ax.set_xlabel("time (s)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    ax_mag.set_ylabel("|towfish depth / tow-point heave| (m/m)")
    ax_mag.set_title(
        "Tow-point heave -> towfish depth: linearised (solid), identified from the run (dashed)",
        fontsize=10,
    )
    ax_mag.legend(fontsize=8)
    ax_phase.set_ylabel("phase (deg)")
    ax_phase.set_xlabel("omega (rad/s)")
    for ax in (ax_mag, ax_phase):
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    save_figure(fig, path, dpi=120)


def plot_tension(runs: dict, sea_states: dict, settle: float, path: Path) -> None:
    """Tension at both cable ends over time, each sea state (PD runs)."""
    fig, axes = plt.subplots(2, 1, figsize=(11, 6.5), sharex=True)
    for index, sea_name in enumerate(sea_states):
        s = response_signals(runs[(sea_name, "pd")], settle)
        for ax, end in zip(axes, ("towing_end", "towfish_end"), strict=True):
            ax.plot(s["time"], s[f"tension_{end}"] / 1e3, color=f"C{index}", lw=0.8, label=sea_name)
    for ax, title in zip(axes, ("at the tow point", "at the towfish"), strict=True):
        ax.set_ylabel("tension (kN)")
        ax.set_title(f"Cable tension {title}", fontsize=10)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1].set_xlabel("time (s)")
    save_figure(fig, path, dpi=120)


def plot_identified(runs: dict, pairs: list[tuple], settle: float, path: Path) -> None:
    """Tow-point heave and towfish depth: identified against true, each compared pair."""
    fig, axes = plt.subplots(len(pairs), 2, figsize=(14, 3.2 * len(pairs)), squeeze=False)
    for row, (sea_name, true_name, identified_name) in enumerate(pairs):
        a = response_signals(runs[(sea_name, true_name)], settle)
        b = response_signals(runs[(sea_name, identified_name)], settle)
        for ax, key, unit in zip(
            axes[row], ("tow_point_heave", "towfish_depth"), ("m", "m"), strict=True
        ):
            ax.plot(a["time"], a[key], lw=0.9, label=f"{true_name} (true model)")
            ax.plot(b["time"], b[key], "--", lw=0.9, label=identified_name)
            ax.set_title(f"{sea_name}: {key.replace('_', ' ')}", fontsize=9)
            ax.set_ylabel(f"({unit}, down)")
            ax.invert_yaxis()
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    save_figure(fig, path, dpi=110)


def record_table(
    key_titles: Sequence[str],
    columns: Sequence[tuple[str, str, str | Callable[[Any], str]]],
    records: Mapping[Any, Mapping[str, Any]],
) -> list[str]:
    """A Markdown table with one row per record: the parts of its key, then its fields.

    Parameters
    ----------
    key_titles : sequence of str
        The titles of the key's columns: one for a key that is a name, one per part for a
        key that is a tuple (such as (sea state, run)).
    columns : sequence of (title, field, format)
        One column per field of the records: its title, the field's name, and either a
        format specification (``format(value, spec)``, as in an f-string) or a function
        from the value to its cell.
    records : mapping
        Key -> record (field name -> value), in the rows' order.

    Returns
    -------
    list of str
        The lines of :func:`~tow_drake.io.markdown.markdown_table`.
    """
    header = [*key_titles, *(title for title, _, _ in columns)]
    rows = []
    for key, record in records.items():
        cells = list(key) if isinstance(key, tuple) else [key]
        for _, field, style in columns:
            value = record[field]
            cells.append(style(value) if callable(style) else format(value, style))
        rows.append(cells)
    return markdown_table(header, rows)


def report(statistics: dict, comparisons: dict, transfers: dict, sea_states: dict) -> str:
    """The Markdown tables of ``seaway.md``."""
    lines = ["# Towing in a seaway", "", "## Sea states", ""]
    lines += markdown_table(
        ["sea state", "Hs (m)", "Tp (s)", "elevation std (m)", "Hs / 4 (m)"],
        [
            [
                name,
                f"{sp.significant_height:g}",
                f"{sp.peak_period:g}",
                f"{statistics[(name, 'pd')].get('elevation_std_m', math.nan):.3f}",
                f"{sp.significant_height / 4:.3f}",
            ]
            for name, sp in sea_states.items()
        ],
    )
    lines += ["", "## Cable tension at both ends (kN; slack: below 0 N)", ""]
    rows = []
    for (sea_name, run_name), st in statistics.items():
        cells = [sea_name, run_name]
        for end in ("towing_end", "towfish_end"):
            t = st[f"tension_{end}"]
            cells += [
                f"{t['mean_n'] / 1e3:.3f}",
                f"{t['std_n'] / 1e3:.3f}",
                f"{t['max_n'] / 1e3:.3f}",
                f"{t['min_n'] / 1e3:.3f}",
                f"{t['slack_events']}",
            ]
        rows.append(cells)
    header = ["sea state", "run"]
    for end in ("tow point", "towfish"):
        header += [f"{end} mean", "std", "max", "min", "slack events"]
    lines += markdown_table(header, rows)
    lines += ["", "## PD against NN: towfish disturbance rejection", ""]
    rows = []
    for sea_name in sea_states:
        pd, nn = statistics[(sea_name, "pd")], statistics[(sea_name, "nn")]
        rows.append(
            [
                sea_name,
                f"{pd['tow_point_heave_std_m']:.3f}",
                f"{pd['towfish_depth_rms_error_m']:.4f}",
                f"{nn['towfish_depth_rms_error_m']:.4f}",
                f"{pd['towfish_depth_max_error_m']:.4f}",
                f"{nn['towfish_depth_max_error_m']:.4f}",
                f"{pd['towfish_pitch_std_deg']:.3f}",
                f"{nn['towfish_pitch_std_deg']:.3f}",
                f"{1e3 * pd['towfish_depth_wave_band_error_std_m']:.2f}",
                f"{1e3 * nn['towfish_depth_wave_band_error_std_m']:.2f}",
                f"{pd['towfish_pitch_wave_band_std_deg']:.3f}",
                f"{nn['towfish_pitch_wave_band_std_deg']:.3f}",
            ]
        )
    lines += markdown_table(
        [
            "sea state",
            "tow-point heave std (m)",
            "depth RMS error PD (m)",
            "NN (m)",
            "max error PD (m)",
            "NN (m)",
            "pitch std PD (deg)",
            "NN (deg)",
            "wave-band depth error std PD (mm)",
            "NN (mm)",
            "wave-band pitch std PD (deg)",
            "NN (deg)",
        ],
        rows,
    )
    lines += ["", "## Identified against true wave response", ""]
    lines += record_table(
        ["sea state", "towing end"],
        [
            ("tow-point heave fit (%)", "tow_point_heave_fit_percent", ".1f"),
            ("towfish depth fit (%)", "towfish_depth_fit_percent", ".1f"),
        ],
        comparisons,
    )
    lines += ["", "## Tow-point heave -> towfish depth, identified (n4sid) against linearised", ""]
    lines += [
        "Linearised: the ship tow in still water, inputs heave, roll and pitch with their "
        "rates folded in; its heave column is the tow-point heave transfer. Prediction fits: "
        "the linear model driven by the run's logged heave, roll and pitch, and by the "
        "tow-point heave alone (heave column), against the run's towfish depth, all "
        "band-passed as the identification.",
        "",
    ]
    lines += record_table(
        ["sea state"],
        [
            ("band (rad/s)", "band_rad_s", lambda band: f"{band[0]:.2f}-{band[1]:.2f}"),
            ("order", "identified_order", ""),
            ("validation fit (%)", "identified_validation_fit_percent", ".1f"),
            ("gain, linearised (m/m)", "linear_gain_at_band_centre", ".4f"),
            ("largest magnitude difference (dB)", "max_magnitude_difference_db", ".2f"),
            ("max phase difference (deg)", "max_phase_difference_deg", ".1f"),
            ("prediction fit, heave-roll-pitch (%)", "ship_motion_prediction_fit_percent", ".1f"),
            ("heave only (%)", "heave_only_prediction_fit_percent", ".1f"),
        ],
        transfers,
    )
    lines += ["", "## Real-time factors", ""]
    lines += record_table(
        ["sea state", "run"], [("real-time factor", "real_time_factor", ".1f")], statistics
    )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> dict:
    args = parse_arguments(argv)
    base = Scenario.from_yaml(args.scenario)
    if base.sea is None:
        raise ValueError(f"{args.scenario}: the seaway study needs a scenario with a sea")
    sea_states = SEA_STATES
    settle, segment = SETTLE, SEGMENT
    if args.quick:
        sea_states = {VEHICLE_SEA_STATE: SEA_STATES[VEHICLE_SEA_STATE]}
        base = dataclasses.replace(
            base, duration=QUICK["duration"], num_elements=QUICK["num_elements"]
        )
        settle, segment = QUICK["settle"], QUICK["segment"]
    if args.duration is not None:
        base = dataclasses.replace(base, duration=args.duration)
    if base.duration < settle + 2.0 * segment:
        raise ValueError(
            f"duration must be at least {settle + 2 * segment:g} s (settling {settle:g} s and "
            f"two spectral segments of {segment:g} s), got {base.duration:g} s"
        )
    runs = {
        key: simulate(case, label=f"seaway {key[0]}, {key[1]}")
        for key, case in runs_of(base, sea_states, vehicle=not args.ship_only).items()
    }
    statistics = {key: run_statistics(run, settle) for key, run in runs.items()}
    pairs = [(name, "pd", "pd_identified") for name in sea_states]
    pairs += [
        (name, "vehicle", "vehicle_identified") for name in sea_states if (name, "vehicle") in runs
    ]
    comparisons = {
        (sea_name, "ship" if true_name == "pd" else "vehicle"): identified_against_true(
            runs[(sea_name, true_name)], runs[(sea_name, identified_name)], settle
        )
        for sea_name, true_name, identified_name in pairs
    }
    transfers = {
        name: transfer_comparison(runs[(name, "pd")], settle, segment) for name in sea_states
    }
    table = report(statistics, comparisons, transfers, sea_states)
    animated = runs[(VEHICLE_SEA_STATE, "pd")]
    writers = {
        "spectra.png": lambda path: plot_spectra(runs, sea_states, settle, segment, path),
        "transfer.png": lambda path: plot_transfer(transfers, path),
        "tension.png": lambda path: plot_tension(runs, sea_states, settle, path),
        "identified_vs_true.png": lambda path: plot_identified(runs, pairs, settle, path),
        "seaway.md": lambda path: path.write_text(table, encoding="utf-8"),
        "animation.html": None
        if args.no_animation
        else (lambda path: tow_plots.animate(animated, path)),
    }
    summary = {
        "scenario": str(args.scenario),
        "settle_s": settle,
        "sea_states": {
            name: {"significant_height_m": sp.significant_height, "peak_period_s": sp.peak_period}
            for name, sp in sea_states.items()
        },
        "runs": {f"{sea} / {run}": st for (sea, run), st in statistics.items()},
        "identified_against_true": {f"{sea} / {kind}": c for (sea, kind), c in comparisons.items()},
        "transfer": {
            name: {k: v for k, v in tr.items() if k not in TRANSFER_ARRAYS}
            for name, tr in transfers.items()
        },
        "num_elements": base.num_elements,
        "duration_s": base.duration,
    }
    write_results(args.output_dir, writers, summary)
    return summary


if __name__ == "__main__":
    sys.exit(0 if main() else 1)

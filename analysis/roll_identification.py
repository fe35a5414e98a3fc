"""Identify the LNG carrier's wave-to-roll LTI model from simulated records (thesis 2).

Simulates the linear roll model (:class:`tow_drake.sea.ship_roll.ShipRoll`) with Drake under
the thesis's regular wave and under a JONSWAP sea
(:class:`tow_drake.sea.ship_wave_loads.WaveLoadSource`), samples the roll moment and roll angle
every 0.5 s, adds seeded white measurement noise (2 % of the roll standard deviation),
identifies models of order 2-12 by
:func:`tow_drake.sysid.n4sid` and :func:`tow_drake.sysid.ssest` on the first half of each
record and judges them on the second half, as the thesis's Tables 10-11. It also writes the
persistency-of-excitation analysis of the regular wave, the hold (ZOH / FOH) check, and a
MIMO identification of the heave-roll-pitch model
(:class:`tow_drake.sea.ship_roll.ShipHeaveRollPitch`).

Hold: the truth is simulated in continuous time with the continuous wave moment as input;
sampled, that input is closest to one linear between samples, so the right discrete truth
is the first-order-hold (FOH) discretisation (which has D != 0), not zero-order hold.

Usage::

    python analysis/roll_identification.py [--quick] [--output-dir DIR] [--seed N]

Everything is written into the output folder at once (scratch folder, then rename).
"""

import argparse
import csv
import json
import math
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from pydrake.systems.framework import DiagramBuilder

from tow_drake import sysid
from tow_drake.io.results import atomic_output_dir
from tow_drake.sea.ship_in_waves import (
    NOISE_FRACTION,
    SAMPLE_PERIOD,
    add_heave_roll_pitch_in_waves,
    sample_roll_record,
)
from tow_drake.sea.ship_roll import linear_state_space, roll_coefficients, roll_frequency_response
from tow_drake.sea.ship_wave_loads import WaveLoads
from tow_drake.sea.waves import IrregularSeaParams, RegularWaveParams, WaveField
from tow_drake.sysid import Record
from tow_drake.viz import sysid_plots
from tow_drake.viz.plots import save_figure
from tow_drake.viz.sysid_plots import plot_bode_comparison

THESIS_HIGH_ORDER_FIT = 79.5  # %, thesis Table 11
THESIS_LOW_ORDER_FIT = 50.0  # %, thesis Table 11
STEADY_STATE_START = 300.0  # s, regular-wave transient decays as exp(-zeta wn t): 1e-4 here
BOW_QUARTERING = 3.0 * math.pi / 4.0  # rad, wave direction with heave, roll and pitch loads
PLAIN_SUBSPACE = "n4sid, B and D from the LQ factor"  # the classical PO-MOESP B, D step
NONLINEAR_RECORD = "regular wave, nonlinear roll"


def heave_roll_pitch_record(name: str, field: WaveField, duration: float, rng) -> Record:
    """Drake: wave loads -> 3-DOF ship; u = [elevation, roll moment], y = motion (noisy)."""
    builder = DiagramBuilder()
    source, ship = add_heave_roll_pitch_in_waves(builder, WaveLoads(field))
    return sysid.sample_record(
        name,
        builder,
        [source.GetOutputPort("elevation"), source.GetOutputPort("roll_moment")],
        [ship.GetOutputPort("motion")],
        duration,
        SAMPLE_PERIOD,
        rng=rng,
        noise_fraction=NOISE_FRACTION,
    )


def discretised_truth(method: str) -> sysid.StateSpaceModel:
    """The true linear roll model discretised with ``method`` ('zoh' or 'foh')."""
    return sysid.discretize(linear_state_space(), SAMPLE_PERIOD, method, method=f"truth-{method}")


def describe(model: sysid.StateSpaceModel, record: Record, label: str, order: int) -> dict:
    """Row of the order table: validation fit, stability, poles, step character."""
    row = {"record": record.name, "method": label, "order": order}
    row.update(sysid.describe_model(model, *record.validation()))
    return row


def estimators(quick: bool, use_sippy: bool) -> dict:
    """n4sid, the MATLAB-default-like n4sid, ssest (and SIPPY's N4SID): label -> (u, y, n)."""
    dt = SAMPLE_PERIOD
    candidates = {
        "n4sid": lambda u, y, n: sysid.n4sid(u, y, n, dt),
        "n4sid D=0, unstabilised": lambda u, y, n: sysid.n4sid(
            u, y, n, dt, feedthrough=False, stabilize=False
        ),
        PLAIN_SUBSPACE: lambda u, y, n: sysid.n4sid(
            u, y, n, dt, bd_estimate="subspace", stabilize=False
        ),
        "ssest": lambda u, y, n: sysid.ssest(u, y, n, dt, max_evaluations=60 if quick else 400),
    }
    if use_sippy:
        try:
            import sippy_unipi as sippy
        except ImportError:
            return candidates

        def run_sippy(u, y, n):
            result = sippy.system_identification(
                y[:, 0], u[:, 0], "N4SID", SS_fixed_order=n, tsample=dt
            )
            return sysid.StateSpaceModel(result.A, result.B, result.C, result.D, dt, method="sippy")

        candidates["SIPPY N4SID"] = run_sippy
    return candidates


# ---------------------------------------------------------------------------------------
# Writers and plots
# ---------------------------------------------------------------------------------------

TABLE_COLUMNS = [
    "record",
    "method",
    "order",
    "fit_validation_percent",
    "stable",
    "dominant_period_s",
    "dominant_damping_ratio",
    "max_pole_modulus",
    "step_response",
    "settling_time_s",
    "time_s",
    "poles",
]


def _format(value) -> str:
    if isinstance(value, bool):
        return "stable" if value else "unstable"
    if isinstance(value, float):
        if not math.isfinite(value):
            return str(value)
        return f"{value:.4g}" if abs(value) < 1e4 else f"{value:.3e}"
    return str(value)


def write_table(rows: list[dict], folder: Path, stem: str, columns=TABLE_COLUMNS) -> None:
    with open(folder / f"{stem}.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)
    shown = [c for c in columns if c != "poles"]
    lines = ["| " + " | ".join(shown) + " |", "|" + "---|" * len(shown)]
    for row in rows:
        lines.append("| " + " | ".join(_format(row.get(c, "")) for c in shown) + " |")
    (folder / f"{stem}.md").write_text("\n".join(lines) + "\n")


def write_transfer_functions(models: dict, folder: Path) -> None:
    """Coefficients of H(z) in descending powers of z, as the thesis's Table 6."""
    lines = ["# Transfer-function coefficients H(z) = B(z) / A(z), descending powers of z", ""]
    with open(folder / "transfer_functions.csv", "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["model", "power_of_z", "numerator_b", "denominator_a"])
        for name, model in models.items():
            numerator, denominator = model.transfer_function()
            lines += [f"## {name}", "", "| power of z | b | a |", "|---|---|---|"]
            for k, (b, a) in enumerate(zip(numerator, denominator, strict=True)):
                power = model.order - k
                writer.writerow([name, power, f"{b:.6e}", f"{a:.6e}"])
                lines.append(f"| z^{power} | {b:+.6e} | {a:+.6e} |")
            lines.append("")
    (folder / "transfer_functions.md").write_text("\n".join(lines))


def plot_pole_zero(models: dict, path: Path) -> None:
    fig, ax = plt.subplots(figsize=(6, 6))
    angle = np.linspace(0, 2 * np.pi, 400)
    ax.plot(np.cos(angle), np.sin(angle), "k-", linewidth=0.8)
    for (name, model), color in zip(models.items(), plt.cm.tab10.colors, strict=False):
        poles = model.poles()
        zeros = model.zeros(output=0, input=0)
        ax.plot(poles.real, poles.imag, "x", color=color, markersize=8, label=f"{name} poles")
        ax.plot(zeros.real, zeros.imag, "o", color=color, mfc="none", label=f"{name} zeros")
    ax.set_aspect("equal")
    ax.set_xlim(-1.3, 1.6)
    ax.set_ylim(-1.3, 1.3)
    ax.set_xlabel("Re z")
    ax.set_ylabel("Im z")
    ax.set_title("Pole-zero map (z-plane)")
    ax.legend(fontsize=7, loc="lower left")
    save_figure(fig, path, dpi=120)


def plot_steps(models: dict, path: Path, duration: float = 300.0) -> None:
    fig, ax = plt.subplots(figsize=(7, 4))
    for name, model in models.items():
        t, y = model.step_response(int(duration / model.dt))
        ax.plot(t, np.degrees(y[:, 0, 0]) * 1e9, label=name)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("roll per unit moment (deg / GN m)")
    ax.set_title("Step response")
    ax.legend(fontsize=8)
    save_figure(fig, path, dpi=120)


def plot_bode(models: dict, path: Path, band=(0.26, 2.1), wave_frequency=None) -> None:
    omega = np.logspace(-1.5, math.log10(math.pi / SAMPLE_PERIOD), 400)
    truth = roll_frequency_response(omega)
    fig, (ax_mag, ax_phase) = plot_bode_comparison(
        omega, truth, "true linear model", models, ((*band, "tab:blue"),)
    )
    if wave_frequency is not None:
        for ax in (ax_mag, ax_phase):
            ax.axvline(wave_frequency, color="tab:red", linestyle=":")
    ax_mag.set_ylabel("|H| (rad / N m)")
    ax_mag.set_title("Bode: identified vs true (shaded: JONSWAP band; dotted: regular wave)")
    ax_mag.legend(fontsize=8)
    save_figure(fig, path, dpi=120)


def plot_validation(record: Record, models: dict, path: Path, window: float = 300.0) -> None:
    u_val, y_val = record.validation()
    t = record.times[record.half :]
    shown = t < t[0] + window
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(t[shown], np.degrees(y_val[shown, 0]), "k.", markersize=2, label="measured (noisy)")
    for name, model in models.items():
        y_hat, fit, _ = sysid.compare(model, u_val, y_val)
        ax.plot(t[shown], np.degrees(y_hat[shown, 0]), label=f"{name}: fit {np.min(fit):.1f} %")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("roll (deg)")
    ax.set_title(f"Validation ({record.name}, second half of the record)")
    ax.legend(fontsize=8)
    save_figure(fig, path, dpi=120)


def plot_singular_values(records: list[Record], path: Path) -> None:
    fig, ax = plt.subplots(figsize=(7, 4))
    sysid_plots.plot_singular_values(
        {record.name: sysid.hankel_singular_values(*record.estimation()) for record in records},
        order=2,
        ax=ax,
    )
    save_figure(fig, path, dpi=120)


# ---------------------------------------------------------------------------------------
# Analyses
# ---------------------------------------------------------------------------------------


def hold_check(record: Record) -> dict:
    """Validation fits of the exact model discretised by zero- and first-order hold."""
    u_val, y_val = record.validation()
    return {
        method: float(np.min(sysid.compare(discretised_truth(method), u_val, y_val)[1]))
        for method in ("zoh", "foh")
    }


def persistency_analysis(regular: Record, jonswap: Record, wave_frequency: float) -> dict:
    """Why a single regular wave cannot determine the model (persistency of excitation)."""
    depth = 20
    regular_pe = sysid.input_persistency(regular.u, depth)
    jonswap_pe = sysid.input_persistency(jonswap.u, depth)
    steady = regular.times >= STEADY_STATE_START
    u_steady, y_steady = regular.u[steady], regular.y[steady]
    half = u_steady.shape[0] // 2
    truth_response = roll_frequency_response(
        np.array([wave_frequency, roll_coefficients().natural_frequency])
    )
    models, rows = {}, []
    for order in (2, 4):
        model = sysid.n4sid(u_steady[:half], y_steady[:half], order, SAMPLE_PERIOD)
        models[f"steady regular, n4sid order {order}"] = model
    for name, model in models.items():
        _, fit_regular, _ = sysid.compare(model, u_steady[half:], y_steady[half:])
        _, fit_jonswap, _ = sysid.compare(model, *jonswap.validation())
        response = model.frequency_response(
            np.array([wave_frequency, roll_coefficients().natural_frequency])
        )[:, 0, 0]
        period, damping = sysid.dominant_mode_or_nan(model, jonswap.validation()[0])
        rows.append(
            {
                "model": name,
                "fit_on_regular_validation": float(np.min(fit_regular)),
                "fit_on_jonswap_validation": float(np.min(fit_jonswap)),
                "gain_ratio_at_wave_frequency": float(abs(response[0] / truth_response[0])),
                "phase_error_at_wave_frequency_deg": float(
                    np.degrees(np.angle(response[0] / truth_response[0]))
                ),
                "gain_ratio_at_roll_natural_frequency": float(abs(response[1] / truth_response[1])),
                "dominant_period_s": period,
                "dominant_damping_ratio": damping,
                "stable": model.is_stable(),
            }
        )
    return {
        "depth": depth,
        "regular": {k: v for k, v in regular_pe.items() if k != "singular_values"},
        "jonswap": {k: v for k, v in jonswap_pe.items() if k != "singular_values"},
        "regular_singular_values": regular_pe["singular_values"].tolist(),
        "jonswap_singular_values": jonswap_pe["singular_values"].tolist(),
        "steady_state_models": rows,
        "models": models,
    }


def subspace_comparison(rows: list[dict], low_orders: list[int]) -> list[str]:
    """Sentences on the low-order subspace results, each built from the numbers."""

    def fits(label: str) -> list[float]:
        return [
            r["fit_validation_percent"]
            for r in rows
            if r["record"] == "JONSWAP" and r["method"] == label and r["order"] in low_orders
        ]

    floor = 100.0 * (1.0 - NOISE_FRACTION) - 3.0
    ours, plain, sippy = fits("n4sid"), fits(PLAIN_SUBSPACE), fits("SIPPY N4SID")
    lines = []
    if ours and plain and min(ours + plain) >= floor:
        lines.append(
            "tow_drake's subspace step reaches the noise floor at every low order with either "
            f"B, D step (simulation least squares: {min(ours):.1f} % or more; the classical "
            f"LQ-factor step: {min(plain):.1f} % or more). A correct plain subspace "
            "estimate does not fail on this band-limited record."
        )
    elif plain:
        lines.append(
            f"The classical LQ-factor B, D step fits {min(plain):.1f}-{max(plain):.1f} % at "
            f"orders {low_orders}, the simulation least-squares step {min(ours):.1f} % or more."
        )
    if sippy:
        verdict = "fails" if max(sippy) < 50.0 else "does not fail"
        listed = ", ".join(f"{f:.1f}" for f in sippy)
        lines.append(
            f"SIPPY's N4SID on the same data {verdict} at low order ({listed} % at orders "
            f"{low_orders}): the issue's 'plain low-order subspace' failure is that "
            "implementation's, and ssest repairs it (tests/test_sysid.py starts ssest from "
            "SIPPY's order-2 model)."
        )
    return lines


def write_persistency(
    result: dict,
    fits_regular: list[dict],
    fits_nonlinear: list[dict],
    nonlinear_amplitude: float,
    holds: dict,
    wave_frequency: float,
    folder: Path,
) -> None:
    """persistency.md: the regular-wave analysis, every sentence built from the numbers."""
    regular, jonswap = result["regular"], result["jonswap"]
    floor = 100.0 * (1.0 - NOISE_FRACTION)
    ours = [r for r in fits_regular if r["method"] in ("n4sid", "ssest")]
    low = min(r["fit_validation_percent"] for r in ours)
    high = max(r["fit_validation_percent"] for r in ours)
    models = result["steady_state_models"]
    worst_jonswap = max(r["fit_on_jonswap_validation"] for r in models)
    off_gain = [r["gain_ratio_at_roll_natural_frequency"] for r in models]
    on_gain = [r["gain_ratio_at_wave_frequency"] for r in models]
    determined_on = all(abs(g - 1.0) < 0.05 for g in on_gain)
    wrong_off = all(abs(g - 1.0) > 0.3 for g in off_gain)
    zoh = holds["regular wave"]["zoh"]
    nl_fits = [
        r["fit_validation_percent"] for r in fits_nonlinear if r["method"] in ("n4sid", "ssest")
    ]
    plain_best = max(
        r["fit_validation_percent"] for r in fits_regular if r["method"] == PLAIN_SUBSPACE
    )
    lines = [
        "# Regular wave: persistency of excitation",
        "",
        f"The thesis's regular wave is one sinusoid, omega = {wave_frequency:.4f} rad/s. Its "
        f"input Hankel matrix with {result['depth']} lags has numerical rank "
        f"{regular['numerical_rank']} (singular values above 1e-8 of the largest; condition "
        f"number {regular['condition_number']:.3e}); the JONSWAP input's has rank "
        f"{jonswap['numerical_rank']} (condition {jonswap['condition_number']:.3e}). "
        + (
            "A sinusoid is persistently exciting of order 2 only: in steady state the data "
            "fix two real numbers of the frequency response, gain and phase at omega."
            if regular["numerical_rank"] == 2
            else "Unexpected: the regular-wave input is not of rank 2."
        ),
        "",
        f"Fit on the whole regular-wave record (start-up transient included), validation "
        f"half, n4sid and ssest at every order: {low:.1f} to {high:.1f} % (noise floor "
        f"{floor:.0f} %). The thesis's {THESIS_HIGH_ORDER_FIT} % (high order) and "
        f"{THESIS_LOW_ORDER_FIT} % (low order) "
        + (
            "are not reproduced with this linear truth: every order fits within 3 points of "
            "the noise floor, so on one sinusoid the fit does not rank models."
            if low >= floor - 3.0
            else f"compare with {low:.1f} % at the worst order here."
        )
        + f" A zero-order-hold structure (the exact model discretised by ZOH) fits "
        f"{zoh:.1f} % on this record, against {holds['regular wave']['foh']:.1f} % for FOH. "
        f"The nonlinear roll model (quadratic damping, softening GZ) under the same wave, "
        f"steady amplitude {np.degrees(nonlinear_amplitude):.1f} deg, fits "
        f"{min(nl_fits):.1f} to {max(nl_fits):.1f} % with n4sid and ssest"
        + (
            ": at this amplitude the nonlinearity does not lower the fit."
            if min(nl_fits) >= floor - 3.0
            else ": the nonlinearity lowers the fit."
        )
        + f" The classical LQ-factor B, D step fits at best {plain_best:.1f} %. The CFD "
        "ship's own effects are not modelled here.",
        "",
        f"Two models identified on the steady-state part only (t >= {STEADY_STATE_START:.0f} s):",
        "",
        "| model | fit, regular validation (%) | fit, JONSWAP validation (%) | gain ratio at "
        "wave omega | phase error at wave omega (deg) | gain ratio at roll omega_n | "
        "dominant period (s) | damping ratio | stable |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for row in models:
        lines.append(
            f"| {row['model']} | {row['fit_on_regular_validation']:.1f} | "
            f"{row['fit_on_jonswap_validation']:.1f} | "
            f"{row['gain_ratio_at_wave_frequency']:.3f} | "
            f"{row['phase_error_at_wave_frequency_deg']:.2f} | "
            f"{row['gain_ratio_at_roll_natural_frequency']:.3f} | "
            f"{row['dominant_period_s']:.3f} | {row['dominant_damping_ratio']:.4f} | "
            f"{row['stable']} |"
        )
    lines.append("")
    if determined_on and wrong_off:
        lines.append(
            "Both match the truth at the wave frequency (gain ratios "
            + ", ".join(f"{g:.3f}" for g in on_gain)
            + ") and fit the regular-wave validation, yet their gain at the roll natural "
            "frequency is "
            + ", ".join(f"{g:.3f}" for g in off_gain)
            + f" of the truth's, and on the JONSWAP validation they fit at best "
            f"{worst_jonswap:.1f} %: the model is determined only at the excitation "
            "frequency."
        )
    else:
        lines.append(
            "With these numbers the steady-state models are not clearly wrong off the "
            "excitation frequency (gain ratios on/off: "
            + ", ".join(f"{a:.3f}/{b:.3f}" for a, b in zip(on_gain, off_gain, strict=True))
            + ")."
        )
    lines.append("")
    (folder / "persistency.md").write_text("\n".join(lines))


def mimo_analysis(duration: float, rng: np.random.Generator, orders, quick: bool) -> dict:
    """Wave elevation and roll moment -> heave, roll, pitch of the 3-DOF ship model."""
    field = WaveField.irregular(IrregularSeaParams(direction=BOW_QUARTERING, seed=11))
    record = heave_roll_pitch_record("mimo bow-quartering JONSWAP", field, duration, rng)
    rows = []
    for order in orders:
        for label, estimate in (
            ("n4sid", lambda o=order: sysid.n4sid(*record.estimation(), o, SAMPLE_PERIOD)),
            (
                "ssest",
                lambda o=order: sysid.ssest(
                    *record.estimation(), o, SAMPLE_PERIOD, max_evaluations=40 if quick else 200
                ),
            ),
        ):
            start = time.perf_counter()
            model = estimate()
            _, fit, _ = sysid.compare(model, *record.validation())
            rows.append(
                {
                    "method": label,
                    "order": order,
                    "fit_heave_percent": float(fit[0]),
                    "fit_roll_percent": float(fit[1]),
                    "fit_pitch_percent": float(fit[2]),
                    "stable": model.is_stable(),
                    "time_s": time.perf_counter() - start,
                }
            )
    return {"rows": rows, "record": record}


# ---------------------------------------------------------------------------------------
# Main
# ---------------------------------------------------------------------------------------


def parse_arguments(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output-dir", type=Path, default=Path("output/roll_identification"))
    parser.add_argument("--quick", action="store_true", help="short records, three orders")
    parser.add_argument(
        "--duration",
        type=float,
        default=None,
        help="record length (s); default 3600, 900 with --quick",
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of the noise and the sea")
    parser.add_argument("--no-sippy", action="store_true", help="skip SIPPY's N4SID rows")
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_arguments(argv)
    duration = args.duration or (900.0 if args.quick else 3600.0)
    orders = [2, 4, 8] if args.quick else list(range(2, 13))
    mimo_orders = [6] if args.quick else [6, 8, 10]
    rng = np.random.default_rng(args.seed)
    coefficients = roll_coefficients()
    wave = RegularWaveParams()
    wave_frequency = wave.frequency()
    started = time.perf_counter()

    print(f"simulating {duration:.0f} s of regular wave and JONSWAP sea with Drake ...")
    regular = sample_roll_record("regular wave", WaveField.regular(wave), duration, rng)
    jonswap = sample_roll_record(
        "JONSWAP", WaveField.irregular(IrregularSeaParams(seed=args.seed + 1)), duration, rng
    )
    records = [jonswap, regular]
    nonlinear = sample_roll_record(
        NONLINEAR_RECORD, WaveField.regular(wave), duration, rng, variant="nonlinear"
    )

    rows, all_models = [], {}
    for record in records:
        print(f"identifying orders {orders} on {record.name} ...")
        record_rows, models = sysid.order_table(
            record, estimators(args.quick, use_sippy=not args.no_sippy), orders
        )
        rows += record_rows
        all_models[record.name] = models
    nonlinear_orders = sorted({2, max(orders)})
    print(f"identifying orders {nonlinear_orders} on {nonlinear.name} ...")
    nonlinear_rows, _ = sysid.order_table(
        nonlinear, estimators(args.quick, use_sippy=False), nonlinear_orders
    )
    rows += nonlinear_rows
    holds = {record.name: hold_check(record) for record in records}
    truth_rows = [
        describe(discretised_truth("foh"), record, "true model (FOH)", 2) for record in records
    ]
    persistency = persistency_analysis(regular, jonswap, wave_frequency)
    print("MIMO identification on the heave-roll-pitch model ...")
    mimo = mimo_analysis(duration, rng, mimo_orders, args.quick)

    acceptance_rows = [
        r
        for r in rows
        if r["record"] == "JONSWAP" and r["method"] == "ssest" and 2 <= r["order"] <= 4
    ]
    acceptance = []
    for row in acceptance_rows:
        period_error = row["dominant_period_s"] / coefficients.natural_period - 1.0
        damping_error = row["dominant_damping_ratio"] / coefficients.damping_ratio - 1.0
        acceptance.append(
            {
                "order": row["order"],
                "fit_validation_percent": row["fit_validation_percent"],
                "stable": row["stable"],
                "period_s": row["dominant_period_s"],
                "period_error_percent": 100.0 * period_error,
                "damping_ratio": row["dominant_damping_ratio"],
                "damping_error_percent": 100.0 * damping_error,
                "passes": bool(
                    row["fit_validation_percent"] >= 95.0
                    and row["stable"]
                    and abs(period_error) <= 0.01
                    and abs(damping_error) <= 0.10
                ),
            }
        )

    with atomic_output_dir(args.output_dir) as folder:
        write_table(truth_rows + rows, folder, "order_table")
        low = all_models["JONSWAP"][("ssest", 2)]
        high = all_models["JONSWAP"][("n4sid", max(orders))]
        chosen = {
            "ssest order 2 (JONSWAP)": low,
            f"n4sid order {max(orders)} (JONSWAP)": high,
            "true model, FOH": discretised_truth("foh"),
        }
        write_transfer_functions(chosen, folder)
        plot_pole_zero(chosen, folder / "pole_zero.png")
        plot_steps(chosen, folder / "step_response.png")
        plot_bode(
            {**chosen, **persistency["models"]},
            folder / "bode.png",
            wave_frequency=wave_frequency,
        )
        plot_validation(
            jonswap,
            {k: v for k, v in chosen.items() if "true" not in k},
            folder / "validation_jonswap.png",
        )
        plot_validation(
            regular,
            {
                f"n4sid order {o} (regular)": all_models["regular wave"][("n4sid", o)]
                for o in (2, max(orders))
            },
            folder / "validation_regular.png",
        )
        plot_singular_values(records, folder / "singular_values.png")
        write_persistency(
            persistency,
            [r for r in rows if r["record"] == "regular wave"],
            [r for r in rows if r["record"] == NONLINEAR_RECORD],
            float(np.max(np.abs(nonlinear.y_clean[nonlinear.half :]))),
            holds,
            wave_frequency,
            folder,
        )
        write_table(
            mimo["rows"],
            folder,
            "mimo_table",
            columns=[
                "method",
                "order",
                "fit_heave_percent",
                "fit_roll_percent",
                "fit_pitch_percent",
                "stable",
                "time_s",
            ],
        )
        summary = {
            "duration_s": duration,
            "sample_period_s": SAMPLE_PERIOD,
            "noise_fraction": NOISE_FRACTION,
            "noise_floor_fit_percent": 100.0 * (1.0 - NOISE_FRACTION),
            "thesis_fits_percent": {
                "high_order": THESIS_HIGH_ORDER_FIT,
                "low_order": THESIS_LOW_ORDER_FIT,
            },
            "truth": {
                "natural_period_s": coefficients.natural_period,
                "damping_ratio": coefficients.damping_ratio,
            },
            "hold_check_fit_percent": holds,
            "jonswap_ssest_acceptance": acceptance,
            "persistency": {k: v for k, v in persistency.items() if k != "models"},
            "mimo": mimo["rows"],
            "order_table": rows,
            "wall_time_s": time.perf_counter() - started,
        }
        (folder / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
        lines = [
            "# Roll identification summary",
            "",
            f"Records: {duration:.0f} s sampled at {SAMPLE_PERIOD} s, noise "
            f"{100 * NOISE_FRACTION:.0f} % of the roll std (noise floor "
            f"{100 * (1 - NOISE_FRACTION):.0f} % fit); first half estimation, second half "
            "validation.",
            f"Truth: natural period {coefficients.natural_period:.4f} s, damping ratio "
            f"{coefficients.damping_ratio:.3f}.",
            "",
            "Hold check (validation fit of the exact model discretised):",
        ]
        for name, fits in holds.items():
            lines.append(f"- {name}: ZOH {fits['zoh']:.1f} %, FOH {fits['foh']:.1f} %")
        lines += [
            "",
            "JONSWAP, ssest at orders 2-4 (acceptance: fit >= 95 %, stable, period "
            "within 1 %, damping within 10 %):",
        ]
        for a in acceptance:
            lines.append(
                f"- order {a['order']}: fit {a['fit_validation_percent']:.2f} %, stable "
                f"{a['stable']}, period {a['period_s']:.4f} s ({a['period_error_percent']:+.3f}"
                f" %), damping {a['damping_ratio']:.4f} ({a['damping_error_percent']:+.2f} %)"
                f" -> {'pass' if a['passes'] else 'FAIL'}"
            )
        lines += ["", "Low-order subspace identification on JONSWAP (validation fit, %):"]
        low_orders = [o for o in orders if o <= 4]
        for label in ("n4sid", PLAIN_SUBSPACE, "n4sid D=0, unstabilised", "SIPPY N4SID", "ssest"):
            fits = [
                r["fit_validation_percent"]
                for r in rows
                if r["record"] == "JONSWAP" and r["method"] == label and r["order"] in low_orders
            ]
            if fits:
                text = ", ".join(f"{f:.1f}" for f in fits)
                lines.append(f"- {label} at orders {low_orders}: {text}")
        lines += ["", *subspace_comparison(rows, low_orders)]
        lines += [
            "",
            "MIMO (elevation, roll moment -> heave, roll, pitch), validation fits "
            f"(noise floor {100 * (1 - NOISE_FRACTION):.0f} % per channel):",
        ]
        for r in mimo["rows"]:
            lines.append(
                f"- {r['method']} order {r['order']}: heave {r['fit_heave_percent']:.1f} %, "
                f"roll {r['fit_roll_percent']:.1f} %, pitch {r['fit_pitch_percent']:.1f} %"
            )
        lines += ["", "Order table: order_table.md; regular wave: persistency.md."]
        (folder / "summary.md").write_text("\n".join(lines) + "\n")
    print((args.output_dir / "summary.md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())

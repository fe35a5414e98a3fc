"""Identify the towed system's tow-point heave -> towfish depth model and compare it with the
linearisation.

Experiment. The towing end is a prescribed track (``Scenario(towing_end="track")``)
running straight at the tow speed; its depth command, and with it the tow point's depth
(the track sets ``z = z_d``), is a seeded band-limited random signal about the steady depth
(flat spectrum between :data:`BAND`, standard deviation :data:`HEAVE_STD`, faded in over
the first :data:`FADE_IN`), so the tow point heaves. The towfish holds its depth command
with its autopilot. The run starts from the steady tow
(:func:`~tow_drake.scenarios.solve_statics`), is logged every :data:`SAMPLE_PERIOD`, and
white measurement noise (:data:`NOISE_FRACTION` of its standard deviation) is added to the
towfish depth. Input: the logged tow-point depth; output: the towfish depth, both as
deviations from the operating point. First half: estimation; second half: validation.
The heave is small-signal on purpose: what the linearisation leaves out grows with the
amplitude (cable drag and the towfish's hydrodynamics are quadratic); at five times
:data:`HEAVE_STD` it doubles what the linear model misses near the towfish's heave-pitch
mode, and the identified poles move with it.

Identification: :func:`tow_drake.sysid.n4sid` and :func:`tow_drake.sysid.ssest` at each
order of :data:`ORDERS` with a block-Hankel horizon of :data:`HORIZON` samples (the
automatic choice, at most 30 samples, spans less than a third of the dominant mode's
period); the order of each method is the lowest whose validation fit is within
:data:`ORDER_FIT_MARGIN` points of that method's best. ``ssest`` refines by variable
projection (``separable=True``): the joint refinement of poles, B, C, D and initial state
stops at its evaluation limit far from the optimum on this record (poles of a slow
system sampled at 1 s crowd near z = 1), with validation fits within 0.1 point of each
other and an identified heave-pitch pair that moves by 10 % with the noise realisation,
and even with the rounding of the linear algebra; the separable one converges.

Linearisation: :func:`~tow_drake.scenarios.linearize_tow_system` of the same scenario
at the same steady tow, input ``towing_depth_command`` (on a track it IS the tow-point
depth), output ``towfish_depth``; neutral modes removed.

The compared pole. In the excited band the linear model has one resonant pole pair, the
towfish heave-pitch mode; the other modes there are overdamped (real) cable modes, whose
modal terms in the towfish depth are far larger than the depth itself and cancel each
other. An identified model of order 8-14 stands in for clusters of those real poles with
near-critically damped pairs whose own modal terms are as large, so the pair with the
largest own term (:meth:`~tow_drake.sysid.StateSpaceModel.modal_output_std`) is one of
them, not the resonance, and which one changes with the order and the noise. The
dominant pair is therefore, for the linear model (on its first-order-hold discretisation)
and the identified models alike, :meth:`~tow_drake.sysid.StateSpaceModel.dominant_mode`
with :data:`DOMINANCE`: among the resonant pairs (damping ratio below 1 / sqrt(2), where
a pair's magnitude response has a peak) in the band of the estimation input, the one
with the largest :meth:`~tow_drake.sysid.StateSpaceModel.modal_removal_loss`, the share
of the model's response to that input that its other poles cannot reproduce without it.
Compared: its natural frequency and damping ratio against the bars :data:`FREQUENCY_BAR`
and :data:`DAMPING_BAR`; the linear pair's name (by
:func:`~tow_drake.linearization.modal_analysis`); every identified pole against the
nearest linear mode, with its removal loss and its own modal term; the frequency responses
over :data:`BODE_BAND`.

Writes into ``--output-dir``: ``bode.png``, ``poles.md``, ``orders.md``, ``summary.json``.

Usage::

    python analysis/identify_tow_system.py [--quick] [--output-dir DIR] [--seed N]

``--quick``: 10 elements instead of 20 and orders 8-12 only (same record length).
"""

import argparse
import math
import sys
import time
from pathlib import Path

import _single_thread  # noqa: F401  (first: one thread per numerical library)
import matplotlib

matplotlib.use("Agg")
import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.trajectories import PiecewisePolynomial

from tow_drake import Scenario, sysid
from tow_drake.io.results import write_results
from tow_drake.linearization import modal_analysis
from tow_drake.scenarios import (
    Schedule,
    build_tow_system,
    linearize_tow_system,
    set_initial_state,
    solve_statics,
    steady_tow_system,
)
from tow_drake.scenarios.run import configure_integrator
from tow_drake.viz.plots import save_figure
from tow_drake.viz.sysid_plots import plot_bode_comparison

SAMPLE_PERIOD = 1.0  # (s) log and identification period; the input has nothing above 0.5 rad/s
DURATION = 3000.0  # (s) 3000 samples: about 30 periods of the dominant mode
HEAVE_STD = 0.01  # (m) tow-point heave, small-signal (module docstring)
BAND = (0.003, 0.5)  # (rad/s) flat band of the heave
FADE_IN = 100.0  # (s) raised-cosine fade-in of the heave
NOISE_FRACTION = 0.01  # measurement noise on the towfish depth, of its standard deviation
HORIZON = 60  # (samples) block-Hankel horizon of n4sid
ORDERS = tuple(range(4, 15))
QUICK_ORDERS = tuple(range(8, 13))
ORDER_FIT_MARGIN = 0.5  # (fit points) lowest order within this of the method's best
CABLE_TIME_STEP = 0.1  # (s) the implicit tie is stable and accurate at 100 ms
FREQUENCY_BAR = 0.05  # relative, dominant natural frequency
DAMPING_BAR = 0.20  # relative, dominant damping ratio
BODE_BAND = (0.005, 0.3)  # (rad/s) where the response is compared (the response's band)
DOMINANCE = {"measure": "removal_loss", "resonant": True}  # dominant_mode's options


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--output-dir",
        type=Path,
        default=Path("output/identify_tow_system"),
        help="results folder",
    )
    parser.add_argument("--quick", action="store_true", help="10 elements, orders 8-12")
    parser.add_argument("--seed", type=int, default=1, help="seed of excitation and noise")
    return parser.parse_args(argv)


def tow_scenario(num_elements: int, duration: float = DURATION) -> Scenario:
    """A straight tow from a prescribed track, commands constant, logged every sample.

    Parameters
    ----------
    num_elements : int
        ANCF elements of the cable.
    duration : float
        Simulated time (s).

    Returns
    -------
    Scenario
    """
    return Scenario(
        towing_end="track",
        num_elements=num_elements,
        heading=Schedule.constant(0.0),
        towfish_depth_change=Schedule.constant(0.0),
        duration=duration,
        log_period=SAMPLE_PERIOD,
        cable_time_step=CABLE_TIME_STEP,
    )


def band_limited_heave(times: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A flat-spectrum random signal in :data:`BAND` with standard deviation :data:`HEAVE_STD`.

    Parameters
    ----------
    times : ndarray
        Uniform sample times (s).
    rng : numpy.random.Generator

    Returns
    -------
    ndarray
        The heave (m) at ``times``, faded in over :data:`FADE_IN` from zero.
    """
    n = times.size
    spectrum = np.fft.rfft(rng.standard_normal(n))
    omega = 2.0 * math.pi * np.fft.rfftfreq(n, times[1] - times[0])
    spectrum[(omega < BAND[0]) | (omega > BAND[1])] = 0.0
    heave = np.fft.irfft(spectrum, n)
    heave *= HEAVE_STD / np.std(heave)
    # faded in from zero: the run starts at the steady tow, tow point at its steady depth
    # (a jump of the pinned cable end at t = 0 sets off a violent transient)
    ramp = np.clip((times - times[0]) / FADE_IN, 0.0, 1.0)
    return heave * 0.5 * (1.0 - np.cos(math.pi * ramp))


def simulate_heave(scenario: Scenario, rng: np.random.Generator) -> dict:
    """Run the tow with the heaving tow point; sampled tow-point and towfish depths.

    The hook: after :func:`~tow_drake.scenarios.build_tow_system` the towing reference
    source's trajectory ([depth, heading, speed]) is replaced
    (``TrajectorySource.UpdateTrajectory``) by the steady commands plus the heave on the
    depth, linear between samples.

    Returns
    -------
    dict
        ``times`` (s), ``tow_point_depth`` and ``towfish_depth`` (m, absolute),
        ``operating_point`` (their steady values, m), ``statics`` and ``wall_time_s``.
    """
    statics = solve_statics(scenario)
    system = build_tow_system(scenario, towfish_depth=statics.towed_depth)
    times = np.arange(0.0, scenario.duration + 2.0 * SAMPLE_PERIOD, SAMPLE_PERIOD)
    heave = band_limited_heave(times, rng)
    commands = np.vstack(
        [
            scenario.towing_depth + heave,
            np.zeros(times.size),
            np.full(times.size, scenario.tow_speed),
        ]
    )
    source = system.diagram.GetSubsystemByName("towing_reference")
    source.UpdateTrajectory(PiecewisePolynomial.FirstOrderHold(times, commands))
    simulator = Simulator(system.diagram)
    context = simulator.get_mutable_context()
    set_initial_state(system, context, statics)
    configure_integrator(simulator, scenario)
    started = time.perf_counter()
    simulator.AdvanceTo(scenario.duration)
    wall = time.perf_counter() - started
    tow_point = system.loggers["tow_point"].FindLog(context)
    fish = system.loggers["towfish_state"].FindLog(context)
    return {
        "times": tow_point.sample_times(),
        "tow_point_depth": tow_point.data()[2].copy(),
        "towfish_depth": fish.data()[2].copy(),
        "operating_point": (scenario.towing_depth, statics.towed_depth),
        "statics": statics,
        "wall_time_s": wall,
    }


def linearised_model(scenario: Scenario):
    """The linear model tow-point depth -> towfish depth at the steady tow.

    Returns
    -------
    model : LinearModel
        Input ``towing_depth_command`` (the track's tow-point depth), output
        ``towfish_depth``, neutral modes removed.
    modes : ModalAnalysis
        Of the full model (names of the modes).
    wall_time : float
        (s)
    """
    started = time.perf_counter()
    _, system, context = steady_tow_system(scenario)
    full = linearize_tow_system(
        system, context, inputs=["towing_depth_command"], outputs=["towfish_depth"]
    )
    modes = modal_analysis(full)
    return full.without_neutral_modes(), modes, time.perf_counter() - started


def continuous_poles(model: sysid.StateSpaceModel, u: np.ndarray) -> list[dict]:
    """Continuous equivalents s = ln(z) / dt of a model's poles, one row a pole or pair.

    Each row also holds the pole's :meth:`~tow_drake.sysid.StateSpaceModel.modal_removal_loss`
    and :meth:`~tow_drake.sysid.StateSpaceModel.modal_output_std` (m) under input ``u``.
    """
    natural, damping, s_poles = model.damping()
    removal = model.modal_removal_loss(u)
    own_term = model.modal_output_std(u)
    rows, seen = [], []
    for wn, zeta, s, loss, std in zip(natural, damping, s_poles, removal, own_term, strict=True):
        if s.imag < -1e-12 or any(abs(s - t) < 1e-12 for t in seen):
            continue
        seen.append(s)
        rows.append(
            {
                "s": s,
                "omega_n": float(wn),
                "zeta": float(zeta),
                "removal_loss": float(loss),
                "own_term_std_m": float(std),
            }
        )
    return sorted(rows, key=lambda r: r["omega_n"])


def nearest_mode(s: complex, modes) -> tuple[str, complex]:
    """The linear mode nearest ``s`` in the s-plane (relative to |s|): name, eigenvalue."""
    best = min(
        (m for m in modes.modes if abs(m.eigenvalue) > 1e-9),
        key=lambda m: abs(m.eigenvalue - s) / max(abs(s), 1e-12),
    )
    return best.label, best.eigenvalue


def identify(record: dict, orders, rng: np.random.Generator) -> dict:
    """n4sid and ssest at each order; validation fits; the chosen order of each."""
    u0, y0 = record["operating_point"]
    u = record["tow_point_depth"] - u0
    y_clean = record["towfish_depth"] - y0
    y = sysid.add_output_noise(y_clean, NOISE_FRACTION, rng)
    half = u.size // 2
    ue, ye, uv, yv = u[:half], y[:half], u[half:], y[half:]
    estimators = {
        "n4sid": lambda n: sysid.n4sid(ue, ye, n, SAMPLE_PERIOD, horizon=HORIZON),
        "ssest": lambda n: sysid.ssest(ue, ye, n, SAMPLE_PERIOD, horizon=HORIZON, separable=True),
    }
    rows, models = [], {}
    for order in orders:
        for method, estimate in estimators.items():
            started = time.perf_counter()
            model = estimate(order)
            elapsed = time.perf_counter() - started
            fit = float(sysid.compare(model, uv, yv)[1])
            models[(method, order)] = model
            rows.append(
                {
                    "method": method,
                    "order": order,
                    "fit_validation_percent": fit,
                    "stable": model.is_stable(),
                    "time_s": elapsed,
                    # least_squares status of ssest: 0 = stopped at the evaluation limit
                    "optimiser_status": model.info.get("status"),
                }
            )
    chosen = {}
    for method in estimators:
        fits = {r["order"]: r["fit_validation_percent"] for r in rows if r["method"] == method}
        best = max(fits.values())
        chosen[method] = min(o for o, f in fits.items() if f >= best - ORDER_FIT_MARGIN)
    singular_values = sysid.hankel_singular_values(ue, ye, horizon=HORIZON)
    return {
        "rows": rows,
        "models": models,
        "chosen": chosen,
        "singular_values": singular_values,
        "u": (ue, uv),
        "y": (ye, yv),
    }


def dominant(model: sysid.StateSpaceModel, u: np.ndarray) -> dict:
    """Dominant pole pair under input ``u`` (:data:`DOMINANCE`): natural frequency (rad/s),
    damping ratio, and its continuous pole s (1/s, upper half-plane)."""
    period, zeta = sysid.dominant_mode_or_nan(model, u, **DOMINANCE)
    omega_n = 2.0 * math.pi / period
    pole = complex(-zeta * omega_n, omega_n * math.sqrt(max(1.0 - zeta**2, 0.0)))
    return {"omega_n_rad_s": omega_n, "damping_ratio": zeta, "s": pole}


def linear_response(model, omega: np.ndarray) -> np.ndarray:
    """Complex response of the SISO LinearModel at ``omega`` (rad/s)."""
    n = model.A.shape[0]
    b, c, d = model.B[:, 0], model.C[0], model.D[0, 0]
    return np.array([c @ np.linalg.solve(1j * w * np.eye(n) - model.A, b) + d for w in omega])


def bode_comparison(models: dict, linear, omega: np.ndarray) -> dict:
    """Magnitude ratio (dB) and phase difference (deg) of each model against the linear."""
    reference = linear_response(linear, omega)
    out = {}
    for name, model in models.items():
        ratio = model.frequency_response(omega)[:, 0, 0] / reference
        out[name] = {
            "max_magnitude_error_db": float(np.max(np.abs(20.0 * np.log10(np.abs(ratio))))),
            "max_phase_error_deg": float(np.max(np.abs(np.degrees(np.angle(ratio))))),
        }
    return out


def plot_bode(models: dict, linear, path: Path) -> None:
    """Bode magnitude and phase: identified models against the linearisation."""
    omega = np.logspace(-3, math.log10(math.pi / SAMPLE_PERIOD), 400)
    truth = linear_response(linear, omega)
    bands = ((*BAND, "tab:blue"), (*BODE_BAND, "tab:green"))
    fig, (ax_mag, _) = plot_bode_comparison(omega, truth, "linearised", models, bands)
    ax_mag.set_ylabel("|towfish depth / tow-point depth| (m/m)")
    ax_mag.set_title("Tow-point heave -> towfish depth (blue: excited; green: compared)")
    ax_mag.legend(fontsize=8)
    save_figure(fig, path, dpi=120)


def pole_table(
    chosen_models: dict, linear_dominant: dict, dominants: dict, modes, u: np.ndarray
) -> str:
    """Markdown: dominant pairs against the bars, then every identified pole."""
    lines = [
        "# Poles: identified vs linearised",
        "",
        f"Dominant pair: the resonant pair (damping ratio < 0.707) in the excited band with "
        f"the largest removal loss (bars: frequency {100 * FREQUENCY_BAR:.0f} %, damping "
        f"{100 * DAMPING_BAR:.0f} %)",
        "",
        "| model | omega_n (rad/s) | zeta | frequency error | damping error | within bars |",
        "| --- | --- | --- | --- | --- | --- |",
        f"| linearised ({linear_dominant['mode']}) | {linear_dominant['omega_n_rad_s']:.4f} | "
        f"{linear_dominant['damping_ratio']:.3f} | - | - | - |",
    ]
    for name, row in dominants.items():
        lines.append(
            f"| {name} | {row['omega_n_rad_s']:.4f} | {row['damping_ratio']:.3f} | "
            f"{100 * row['frequency_error']:+.1f} % | {100 * row['damping_error']:+.1f} % | "
            f"{'yes' if row['within_bars'] else 'NO'} |"
        )
    lines += [
        "",
        "Every identified pole (continuous equivalent), its removal loss and own modal term "
        "under the estimation input, and the nearest linear mode",
        "",
        "| model | omega_n (rad/s) | zeta | removal loss | own term std (m) | nearest linear "
        "mode | its omega_n | its zeta |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name, model in chosen_models.items():
        for pole in continuous_poles(model, u):
            label, eigenvalue = nearest_mode(pole["s"], modes)
            lines.append(
                f"| {name} | {pole['omega_n']:.4f} | {pole['zeta']:.3f} | "
                f"{pole['removal_loss']:.3f} | {pole['own_term_std_m']:.2e} | {label} | "
                f"{abs(eigenvalue):.4f} | {-eigenvalue.real / abs(eigenvalue):.3f} |"
            )
    return "\n".join(lines) + "\n"


def order_table(rows: list[dict], singular_values: np.ndarray) -> str:
    """Markdown: validation fit of each method and order; the singular values."""
    lines = [
        "| method | order | validation fit (%) | stable | converged | time (s) |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for r in rows:
        status = r["optimiser_status"]
        converged = "-" if status is None else ("yes" if status > 0 else "NO (evaluation limit)")
        lines.append(
            f"| {r['method']} | {r['order']} | {r['fit_validation_percent']:.2f} | "
            f"{r['stable']} | {converged} | {r['time_s']:.2f} |"
        )
    values = ", ".join(f"{v:.3g}" for v in singular_values[:16])
    lines += ["", f"Hankel singular values (horizon {HORIZON}): {values}"]
    return "\n".join(lines) + "\n"


def run(quick: bool, seed: int) -> dict:
    """Simulate, identify, linearise, compare; everything the writers need."""
    scenario = tow_scenario(10 if quick else 20)
    rng = np.random.default_rng(seed)
    record = simulate_heave(scenario, rng)
    started = time.perf_counter()
    ident = identify(record, QUICK_ORDERS if quick else ORDERS, rng)
    identification_time = time.perf_counter() - started
    linear, modes, linearisation_time = linearised_model(scenario)
    ue, uv = ident["u"]
    _, yv = ident["y"]
    discrete = sysid.discretize((linear.A, linear.B, linear.C, linear.D), SAMPLE_PERIOD, "foh")
    linear_dominant = dominant(discrete, ue)
    linear_dominant["mode"] = nearest_mode(linear_dominant["s"], modes)[0]
    linear_fit = float(sysid.compare(discrete, uv, yv)[1])
    chosen_models = {
        f"{method} order {order}": ident["models"][(method, order)]
        for method, order in ident["chosen"].items()
    }
    dominants = {}
    for name, model in chosen_models.items():
        row = dominant(model, ue)
        row["frequency_error"] = row["omega_n_rad_s"] / linear_dominant["omega_n_rad_s"] - 1.0
        row["damping_error"] = row["damping_ratio"] / linear_dominant["damping_ratio"] - 1.0
        row["within_bars"] = bool(
            abs(row["frequency_error"]) <= FREQUENCY_BAR
            and abs(row["damping_error"]) <= DAMPING_BAR
        )
        row["fit_validation_percent"] = float(sysid.compare(model, uv, yv)[1])
        dominants[name] = row
    omega = np.logspace(math.log10(BODE_BAND[0]), math.log10(BODE_BAND[1]), 60)
    return {
        "scenario": scenario,
        "record": record,
        "ident": ident,
        "identification_time_s": identification_time,
        "linear": linear,
        "modes": modes,
        "linearisation_time_s": linearisation_time,
        "linear_dominant": linear_dominant,
        "linear_fit_validation_percent": linear_fit,
        "chosen_models": chosen_models,
        "dominants": dominants,
        "bode": bode_comparison(chosen_models, linear, omega),
    }


def _without_pole(row: dict) -> dict:
    """A dominant-pair row for JSON: the complex pole s dropped (its frequency and damping
    are in the row)."""
    return {k: v for k, v in row.items() if k != "s"}


def summary_of(result: dict) -> dict:
    """The JSON summary (SI, units in the keys)."""
    scenario, record = result["scenario"], result["record"]
    u0, y0 = record["operating_point"]
    return {
        "excitation": {
            "kind": "band-limited random tow-point depth (prescribed track)",
            "band_rad_s": list(BAND),
            "std_m": HEAVE_STD,
            "tow_point_mean_depth_m": u0,
        },
        "num_elements": scenario.num_elements,
        "cable_time_step_s": scenario.cable_time_step,
        "duration_s": scenario.duration,
        "sample_period_s": SAMPLE_PERIOD,
        "samples": int(record["times"].size),
        "noise_fraction": NOISE_FRACTION,
        "towfish_steady_depth_m": y0,
        "towfish_depth_std_m": float(np.std(record["towfish_depth"])),
        "horizon_samples": HORIZON,
        "orders": {k: int(v) for k, v in result["ident"]["chosen"].items()},
        "order_table": result["ident"]["rows"],
        "dominance": (
            "resonant pole pair (damping ratio < 1/sqrt(2)) in the band of the estimation "
            "input with the largest modal removal loss"
        ),
        "linearised_dominant": _without_pole(result["linear_dominant"]),
        "linear_model_fit_validation_percent": result["linear_fit_validation_percent"],
        "identified_dominant": {k: _without_pole(v) for k, v in result["dominants"].items()},
        "bars": {"frequency_relative": FREQUENCY_BAR, "damping_relative": DAMPING_BAR},
        "bode_band_rad_s": list(BODE_BAND),
        "bode_errors": result["bode"],
        "simulation_wall_time_s": record["wall_time_s"],
        "identification_time_s": result["identification_time_s"],
        "linearisation_time_s": result["linearisation_time_s"],
    }


def main(argv=None) -> int:
    """Run the study and write its results; 0 on success."""
    args = parse_args(sys.argv[1:] if argv is None else argv)
    result = run(args.quick, args.seed)
    summary = summary_of(result)
    poles = pole_table(
        result["chosen_models"],
        result["linear_dominant"],
        result["dominants"],
        result["modes"],
        result["ident"]["u"][0],
    )
    orders = order_table(result["ident"]["rows"], result["ident"]["singular_values"])
    write_results(
        args.output_dir,
        {
            "bode.png": lambda p: plot_bode(result["chosen_models"], result["linear"], p),
            "poles.md": lambda p: p.write_text(poles),
            "orders.md": lambda p: p.write_text(orders),
        },
        summary,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())

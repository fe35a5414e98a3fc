"""Benchmark tow_drake.sysid.n4sid against SIPPY's N4SID (and nfoursid) at order 10.

Same data for every implementation: the LNG carrier's FOH-discretised linear roll model
driven by a JONSWAP-shaped wave moment (sum of random-phase sinusoids), 2 % output noise,
0.5 s sampling, 7,200 and 20,000 samples. Reports wall time (best of ``--repeats``, after
one warm-up call) and the peak memory traced by ``tracemalloc`` during one call, plus the
validation fit of each model (second half of the record, initial state estimated).

The machine may be shared: the script prints the load average with the table. Wall times
on a loaded machine are noisy; the best of several repeats is the least noisy estimate.

Usage::

    python analysis/bench_sysid.py [--quick] [--repeats N] [--no-nfoursid]
        [--output-dir output/bench_sysid/]
"""

import json
import os
import sys
import time
import tracemalloc

import _single_thread  # noqa: F401  (first: one thread per numerical library)
import numpy as np

from tow_drake import sysid
from tow_drake.io.arguments import study_parser
from tow_drake.io.results import atomic_output_dir
from tow_drake.sea.ship_in_waves import NOISE_FRACTION, SAMPLE_PERIOD
from tow_drake.sea.ship_roll import linear_state_space
from tow_drake.sea.waves import JonswapParams, jonswap_spectrum

ORDER = 10  # states, the benchmark order


def make_data(num_samples: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Wave-moment input (N m) and noisy roll (rad), shape (N,) each."""
    rng = np.random.default_rng(seed)
    t = np.arange(num_samples) * SAMPLE_PERIOD
    omega = np.linspace(0.3, 1.2, 300)
    spectrum = jonswap_spectrum(omega, JonswapParams(peak_period=2.0 * np.pi / 0.52))
    amplitude = 4e8 * np.sqrt(spectrum / spectrum.max())
    phases = rng.uniform(0, 2 * np.pi, omega.size)
    u = np.zeros(num_samples)
    for a, w, phase in zip(amplitude, omega, phases, strict=True):
        u += a * np.cos(w * t + phase)
    y = sysid.discretize(linear_state_space(), SAMPLE_PERIOD, "foh").simulate(u)
    return u, sysid.add_output_noise(y, NOISE_FRACTION, rng)


def run_ours(u, y):
    return sysid.n4sid(u, y, ORDER, SAMPLE_PERIOD)


def run_sippy(u, y):
    import sippy_unipi

    result = sippy_unipi.system_identification(
        y, u, "N4SID", SS_fixed_order=ORDER, SS_D_required=True, tsample=SAMPLE_PERIOD
    )
    return sysid.StateSpaceModel(result.A, result.B, result.C, result.D, SAMPLE_PERIOD)


def run_nfoursid(u, y):
    import pandas as pd
    from nfoursid.nfoursid import NFourSID

    frame = pd.DataFrame({"u": u, "y": y})
    identifier = NFourSID(frame, output_columns=["y"], input_columns=["u"], num_block_rows=20)
    identifier.subspace_identification()
    model, _ = identifier.system_identification(rank=ORDER)
    return sysid.StateSpaceModel(model.a, model.b, model.c, model.d, SAMPLE_PERIOD)


def measure(function, u, y, repeats: int) -> dict:
    """Best wall time of ``repeats`` calls (after a warm-up) and traced peak memory."""
    model = function(u, y)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function(u, y)
        times.append(time.perf_counter() - start)
    tracemalloc.start()
    function(u, y)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    half = u.size // 2
    with np.errstate(all="ignore"):
        _, fit, _ = sysid.compare(model, u[half:], y[half:])
    return {
        "best_time_s": min(times),
        "median_time_s": float(np.median(times)),
        "peak_memory_mb": peak / 1e6,
        "peak_memory_mb_per_1000_samples": peak / 1e6 / (u.size / 1000),
        "fit_percent": float(fit),
        "stable": model.is_stable(),
    }


def verdicts(rows: list[dict]) -> list[str]:
    """The issue's two speed bars, and memory linearity, as pass/fail lines."""
    best = {(r["implementation"], r["samples"]): r for r in rows}
    lines = []
    if ("tow_drake n4sid", 7200) in best and ("SIPPY N4SID", 7200) in best:
        ours = best[("tow_drake n4sid", 7200)]["best_time_s"]
        theirs = best[("SIPPY N4SID", 7200)]["best_time_s"]
        verdict = "PASS" if ours <= theirs else "FAIL"
        lines.append(
            f"- n4sid at least as fast as SIPPY on 7,200 samples: {ours:.3f} s vs "
            f"{theirs:.3f} s -> {verdict}"
        )
    if ("tow_drake n4sid", 20000) in best:
        ours = best[("tow_drake n4sid", 20000)]["best_time_s"]
        lines.append(
            f"- n4sid under 1 s on 20,000 samples at order {ORDER}: {ours:.3f} s -> "
            f"{'PASS' if ours < 1.0 else 'FAIL'}"
        )
    sizes = sorted(size for name, size in best if name == "tow_drake n4sid")
    if len(sizes) >= 2:
        small, large = (best[("tow_drake n4sid", size)] for size in (sizes[0], sizes[-1]))
        growth = large["peak_memory_mb"] / small["peak_memory_mb"]
        lines.append(
            f"- n4sid peak memory x{growth:.2f} for x{sizes[-1] / sizes[0]:.2f} the "
            "samples (linear)"
        )
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = study_parser(
        "n4sid vs SIPPY (and nfoursid) benchmark",
        output_dir="output/bench_sysid",
        quick="1,000 and 4,000 samples, 1 repeat",
    )
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--no-nfoursid", action="store_true")
    parser.add_argument("--no-sippy", action="store_true")
    args = parser.parse_args(argv)
    sizes = [1000, 4000] if args.quick else [7200, 20000]
    repeats = 1 if args.quick else args.repeats
    implementations = {"tow_drake n4sid": run_ours}
    if not args.no_sippy:
        implementations["SIPPY N4SID"] = run_sippy
    if not args.no_nfoursid:
        implementations["nfoursid"] = run_nfoursid
    rows = []
    for size in sizes:
        u, y = make_data(size)
        for name, function in implementations.items():
            try:
                result = measure(function, u, y, repeats if name != "nfoursid" else 1)
            except ImportError as error:
                print(f"skipping {name}: {error}")
                continue
            rows.append({"implementation": name, "samples": size, **result})
            print(
                f"{name:16s} N={size:6d}: best {result['best_time_s']:.3f} s, median "
                f"{result['median_time_s']:.3f} s, peak {result['peak_memory_mb']:.1f} MB, "
                f"fit {result['fit_percent']:.2f} %, stable {result['stable']}",
                flush=True,
            )
    load = os.getloadavg()
    lines = [
        f"order {ORDER}, {SAMPLE_PERIOD} s sampling, {100 * NOISE_FRACTION:.0f} % noise; "
        f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on {os.cpu_count()} cores; "
        f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS')}",
        "",
        "| implementation | samples | best time (s) | median time (s) | peak memory (MB) | "
        "MB per 1000 samples | fit (%) | stable |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        lines.append(
            f"| {row['implementation']} | {row['samples']} | {row['best_time_s']:.3f} | "
            f"{row['median_time_s']:.3f} | {row['peak_memory_mb']:.1f} | "
            f"{row['peak_memory_mb_per_1000_samples']:.2f} | "
            f"{row['fit_percent']:.2f} | {row['stable']} |"
        )
    lines += ["", *verdicts(rows)]
    table = "\n".join(lines) + "\n"
    print(table)
    with atomic_output_dir(args.output_dir) as folder:
        (folder / "bench_sysid.md").write_text(table)
        (folder / "bench_sysid.json").write_text(
            json.dumps({"load_average": load, "rows": rows}, indent=2)
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Smoke test of analysis/bench_cable_kernel.py (run short)."""

import csv
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import numpy as np


def test_bench_cable_kernel_runs_quick(tmp_path: Path, script: Callable[[str], ModuleType]) -> None:
    bench = script("analysis/bench_cable_kernel.py")
    rows = bench.main(["--output-dir", str(tmp_path), "--quick"])
    with (tmp_path / "kernel_timings.csv").open() as handle:
        written = list(csv.DictReader(handle))
    assert [int(row["num_elements"]) for row in written] == list(bench.ELEMENT_COUNTS)
    for row, saved in zip(rows, written, strict=True):
        for key in ("force_us", "tangents_us", "mass_us"):
            assert float(saved[key]) == row[key]
            assert np.isfinite(row[key]) and row[key] > 0.0
    assert (tmp_path / "kernel_timings.png").stat().st_size > 0

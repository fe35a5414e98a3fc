"""Smoke test of analysis/bench_cable_kernel.py (run short)."""

import csv
import importlib.util
from pathlib import Path

import numpy as np

SCRIPT = Path(__file__).resolve().parents[1] / "analysis" / "bench_cable_kernel.py"


def test_bench_cable_kernel_runs_quick(tmp_path: Path) -> None:
    spec = importlib.util.spec_from_file_location("bench_cable_kernel", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    rows = module.main(["--output-dir", str(tmp_path), "--quick"])
    with (tmp_path / "kernel_timings.csv").open() as handle:
        written = list(csv.DictReader(handle))
    assert [int(row["num_elements"]) for row in written] == list(module.ELEMENT_COUNTS)
    for row, saved in zip(rows, written, strict=True):
        for key in ("force_us", "tangents_us", "mass_us"):
            assert float(saved[key]) == row[key]
            assert np.isfinite(row[key]) and row[key] > 0.0
    assert (tmp_path / "kernel_timings.png").stat().st_size > 0

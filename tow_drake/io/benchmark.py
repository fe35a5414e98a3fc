"""Timing helpers shared by the benchmark scripts in ``analysis/``."""

import argparse
import time
from collections.abc import Callable

import numpy as np

from tow_drake.io.arguments import study_parser


def best_time(function: Callable[[], object], calls: int, repeats: int) -> float:
    """Best mean wall time of ``calls`` calls over ``repeats`` repeats (s), after a warm-up."""
    for _ in range(min(calls, 50)):
        function()
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(calls):
            function()
        best = min(best, (time.perf_counter() - start) / calls)
    return best


def bench_parser(description: str, output_dir: str, writes: str) -> argparse.ArgumentParser:
    """A benchmark script's parser: ``--output-dir`` (default ``output_dir``) and ``--quick``.

    ``writes`` names what the script writes there, for ``--help``.
    """
    return study_parser(
        description,
        output_dir=output_dir,
        quick="few calls, for a smoke test",
        output_help=f"where to write {writes}",
    )

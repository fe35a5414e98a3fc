"""Command-line arguments shared by the scripts in ``diagrams/`` and ``analysis/``.

Every run script takes ``--duration`` (s), ``--output-dir`` and ``--no-animation``
(:func:`run_parser`); every study or benchmark script ``--output-dir`` and ``--quick``
(:func:`study_parser`). A bad value stops with argparse's usage message naming the flag
and the accepted range, before anything runs or is written.
"""

import argparse
import math
from pathlib import Path


def positive_float(text: str) -> float:
    """An argparse type: a finite number in (0, inf)."""
    try:
        value = float(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from error
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"must be in (0, inf), got {text}")
    return value


def positive_int(text: str) -> int:
    """An argparse type: an integer in [1, inf)."""
    try:
        value = int(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from error
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be an integer in [1, inf), got {text}")
    return value


def run_parser(
    description: str, *, output_dir: str, duration: float | None
) -> argparse.ArgumentParser:
    """A parser with ``--duration`` (s), ``--output-dir`` and ``--no-animation``.

    Parameters
    ----------
    description : str
        The script's one-line description.
    output_dir : str
        Default results folder.
    duration : float or None
        Default simulated time (s); None leaves it to the scenario.
    """
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument(
        "--duration", type=positive_float, default=duration, help="simulated time (s)"
    )
    parser.add_argument("--output-dir", type=Path, default=Path(output_dir), help="results folder")
    parser.add_argument("--no-animation", action="store_true", help="skip the Meshcat HTML")
    return parser


def study_parser(
    description: str, *, output_dir: str, quick: str, output_help: str = "results folder"
) -> argparse.ArgumentParser:
    """A parser with ``--output-dir`` and ``--quick`` (a short run for a smoke test).

    ``description`` and ``output_dir`` are those of :func:`run_parser`.

    Parameters
    ----------
    quick : str
        What ``--quick`` does, for ``--help``.
    output_help : str
        What the results folder holds, for ``--help``.
    """
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--output-dir", type=Path, default=Path(output_dir), help=output_help)
    parser.add_argument("--quick", action="store_true", help=quick)
    return parser

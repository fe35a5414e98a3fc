"""Running a sweep: one case on a worker, and all of them on a Dask cluster.

:func:`run_case` runs one case and returns its result, a failure included;
:func:`run_sweep` loads a sweep, skips the cases already in its folder's table, runs the
others on a Dask ``distributed`` cluster (after warming up its workers), rewrites the
table as each case finishes, prints progress lines and draws the figures. The sweep
file's format and the folder's contents are in the :mod:`tow_drake.sweeps` docstring.
"""

import os
import sys
import time
import uuid
from collections.abc import Mapping
from pathlib import Path
from typing import Any, TextIO

import pandas as pd

from tow_drake.io.results import atomic_output_dir
from tow_drake.sweeps.figures import plot_figures
from tow_drake.sweeps.overrides import apply_overrides
from tow_drake.sweeps.results import (
    FIGURES,
    STATUS_FAILED,
    STATUS_OK,
    flatten,
    logs_have_nan,
    read_results,
    table_row,
    write_table,
)
from tow_drake.sweeps.spec import SweepSpec, _plain, case_id


def _warm_up() -> None:
    """Import the scenarios (pydrake, numba kernels) on a worker before its first case."""
    import tow_drake.scenarios  # noqa: F401


def run_case(base: Any, overrides: Mapping[str, Any], index: int = 0) -> dict[str, Any]:
    """Run one case and return its row; never raises for the case's own failure.

    Parameters
    ----------
    base : Scenario
        The base scenario.
    overrides : mapping
        The case's overrides (:func:`apply_overrides`).
    index : int
        The case's place in the design.

    Returns
    -------
    dict
        ``case_index``, ``case_id``, ``run_id`` (new at every run), ``status`` (``ok`` or
        ``failed``), ``failed_at`` (``scenario``: the schema refused a value; ``run``:
        the statics or the simulation stopped), ``error_type``, ``error``,
        ``wall_time_s`` (the whole case), ``nan_in_logs`` (a completed run's logs hold a
        NaN or an infinity), ``worker_pid``, ``inputs`` (the overrides) and ``summary``
        (the run's key figures, empty if it failed).
    """
    from tow_drake.scenarios import simulate

    start = time.perf_counter()
    row: dict[str, Any] = {
        "case_index": index,
        "case_id": case_id(overrides),
        "run_id": uuid.uuid4().hex[:12],
        "status": STATUS_FAILED,
        "failed_at": "",
        "error_type": "",
        "error": "",
        "wall_time_s": float("nan"),
        "nan_in_logs": None,
        "worker_pid": os.getpid(),
        "inputs": _plain(dict(overrides)),
        "summary": {},
    }
    stage = "scenario"
    try:
        scenario = apply_overrides(base, overrides)
        stage = "run"
        run = simulate(scenario, label=f"case {row['case_id']}", progress=False)
        row["summary"] = _plain(run.summary)
        row["nan_in_logs"] = logs_have_nan(run.logs)
        row["status"] = STATUS_OK
    except Exception as error:  # a case's failure is its result, never the sweep's
        row["failed_at"] = stage
        row["error_type"] = type(error).__name__
        row["error"] = " ".join(str(error).split()) or repr(error)
    row["wall_time_s"] = time.perf_counter() - start
    return row


def _progress(stream: TextIO | None, text: str) -> None:
    if stream is not None:
        stream.write(text + "\n")
        stream.flush()


def _brief(overrides: Mapping[str, Any]) -> str:
    parts = []
    for key, value in overrides.items():
        parts.append(f"{key}={value:.4g}" if isinstance(value, float) else f"{key}={value}")
    return " ".join(parts)


def run_sweep(
    sweep_path: "str | Path | SweepSpec",
    out_dir: str | Path,
    scheduler: str | None = None,
    workers: int = 2,
    quiet: bool = False,
) -> pd.DataFrame:
    """Run a sweep on a Dask cluster, resuming from what ``out_dir`` already holds.

    Parameters
    ----------
    sweep_path : str, Path or SweepSpec
        The sweep file (YAML, module docstring), or a sweep already loaded.
    out_dir : str or Path
        The sweep's folder: ``results.csv``, ``results.json`` and ``figures/``. Cases
        whose id is already in its table are not run again.
    scheduler : str or None
        Address of a running Dask scheduler (``tcp://host:8786``); None (default): a
        :class:`~distributed.LocalCluster` of ``workers`` processes, one thread each,
        started for this sweep and closed at its end.
    workers : int
        Worker processes of the local cluster (ignored with ``scheduler``). Default 2.
    quiet : bool
        No progress lines (one per finished case, on standard error).

    Returns
    -------
    pandas.DataFrame
        The results table (also in ``results.csv``), one row per case, in design order;
        ``table.attrs["cases_run"]`` is the number of cases this call ran.

    Raises
    ------
    ValueError
        If the sweep file is invalid, or ``out_dir`` holds a sweep of another base
        scenario. A case's own failure is never raised: it is a row with status
        ``failed``.
    """
    from distributed import Client, LocalCluster, as_completed

    spec = sweep_path if isinstance(sweep_path, SweepSpec) else SweepSpec.from_yaml(sweep_path)
    if scheduler is None and (isinstance(workers, bool) or int(workers) < 1):
        raise ValueError(f"workers must be an integer in [1, inf), got {workers!r}")
    stream = None if quiet else sys.stderr
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    base = spec.base_scenario()
    fingerprint = spec.fingerprint()
    header, rows = read_results(out_dir)
    if rows and header.get("base_fingerprint") not in (None, fingerprint):
        raise ValueError(
            f"{out_dir} holds results of sweep {header.get('name')!r} on another base "
            f"scenario (fingerprint {header.get('base_fingerprint')}, this one {fingerprint}):"
            " give a new output folder"
        )
    cases = spec.cases()
    done = {row["case_id"] for row in rows}
    todo = [case for case in cases if case.case_id not in done]
    meta = {
        "name": spec.name,
        "base_fingerprint": fingerprint,
        "swept_fields": spec.swept_fields,
        "design_cases": len(cases),
    }
    input_columns = list(flatten(cases[0].overrides)) if cases else []
    table = write_table(out_dir, rows, meta, input_columns)
    _progress(
        stream,
        f"sweep {spec.name}: {len(cases)} cases, {len(cases) - len(todo)} already done, "
        f"{len(todo)} to run",
    )
    started = time.perf_counter()
    if todo:
        cluster = None
        if scheduler is None:
            cluster = LocalCluster(
                n_workers=int(workers),
                threads_per_worker=1,
                processes=True,
                dashboard_address=":0",
                silence_logs=40,  # logging.ERROR
            )
        client = Client(scheduler if scheduler is not None else cluster)
        futures = []
        try:
            _progress(stream, f"sweep {spec.name}: on {client.scheduler.address}")
            client.run(_warm_up)  # imports on every worker, outside the cases' wall times
            futures = [
                client.submit(
                    run_case,
                    base,
                    case.overrides,
                    case.index,
                    key=f"sweep-case-{case.case_id}-{uuid.uuid4().hex[:8]}",
                    pure=False,
                )
                for case in todo
            ]
            by_key = {future.key: case for future, case in zip(futures, todo, strict=True)}
            for count, future in enumerate(as_completed(futures), start=1):
                case = by_key[future.key]
                try:
                    result = future.result()
                except Exception as error:  # the worker died (KilledWorker) or the like
                    result = {
                        "case_index": case.index,
                        "case_id": case.case_id,
                        "run_id": uuid.uuid4().hex[:12],
                        "status": STATUS_FAILED,
                        "failed_at": "worker",
                        "error_type": type(error).__name__,
                        "error": " ".join(str(error).split()) or repr(error),
                        "inputs": case.overrides,
                    }
                rows.append(table_row(result))
                table = write_table(out_dir, rows, meta, input_columns)
                message = result["status"]
                if result["status"] != STATUS_OK:
                    message += f" ({result['error_type']}: {result['error'][:100]})"
                wall = result.get("wall_time_s")
                _progress(
                    stream,
                    f"[{count}/{len(todo)}] case {case.index} {case.case_id} "
                    f"{_brief(case.overrides)}: {message}"
                    + (f", {wall:.2f} s" if isinstance(wall, float) else ""),
                )
        finally:
            for future in futures:
                if not future.done():
                    future.cancel()
            client.close()
            if cluster is not None:
                cluster.close()
    with atomic_output_dir(out_dir / FIGURES) as scratch:
        plot_figures(table, spec, scratch)
    ok = int((table["status"] == STATUS_OK).sum()) if len(table) else 0
    _progress(
        stream,
        f"sweep {spec.name}: ran {len(todo)} cases in {time.perf_counter() - started:.1f} s; "
        f"table {len(table)} rows, {ok} ok, {len(table) - ok} failed; results in {out_dir}/",
    )
    table.attrs["cases_run"] = len(todo)
    return table

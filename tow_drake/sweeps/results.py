"""The results table of a sweep: its rows, its files and reading them back.

:func:`table_row` flattens a case's result (:func:`flatten`; :func:`logs_have_nan` gives
its ``nan_in_logs``) into one row with the :data:`META_COLUMNS` first;
:func:`write_table` writes ``results.json`` and ``results.csv`` atomically, and
:func:`read_results` and :func:`load_results` read a sweep folder back. It also holds the
output file names (:data:`RESULTS_CSV`, :data:`RESULTS_JSON`, :data:`FIGURES`) and the
case statuses (:data:`STATUS_OK`, :data:`STATUS_FAILED`).
"""

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from tow_drake.io.results import write_text_atomically
from tow_drake.sweeps.spec import _plain

RESULTS_CSV = "results.csv"
RESULTS_JSON = "results.json"
FIGURES = "figures"
STATUS_OK = "ok"
STATUS_FAILED = "failed"

#: The columns every row has, before its inputs and key figures.
META_COLUMNS = (
    "case_index",
    "case_id",
    "run_id",
    "status",
    "failed_at",
    "error_type",
    "error",
    "wall_time_s",
    "nan_in_logs",
    "worker_pid",
)


def flatten(value: Any, prefix: str = "") -> dict[str, Any]:
    """A nested mapping as one level of dotted keys; lists of scalars by index.

    ``{"a": {"b": [1, 2]}}`` becomes ``{"a.b.0": 1, "a.b.1": 2}``; a list holding lists
    or mappings is kept whole as JSON text.
    """
    value = _plain(value)
    if isinstance(value, Mapping):
        flat: dict[str, Any] = {}
        for key, item in value.items():
            flat.update(flatten(item, f"{prefix}.{key}" if prefix else str(key)))
        return flat
    if isinstance(value, list):
        if all(not isinstance(v, list | Mapping) for v in value):
            return {f"{prefix}.{i}": v for i, v in enumerate(value)}
        return {prefix: json.dumps(value)}
    return {prefix: value}


def logs_have_nan(logs: Mapping[str, Any]) -> bool:
    """True if any logged value (every ``VectorLog``'s data and times) is NaN or infinite."""
    for log in logs.values():
        if not (np.all(np.isfinite(log.data())) and np.all(np.isfinite(log.sample_times()))):
            return True
    return False


def table_row(result: Mapping[str, Any]) -> dict[str, Any]:
    """A result of :func:`run_case` as one flat row of the table.

    Inputs are flattened (``water.current.0``); summary keys too
    (``steady_tow.towed_body_depth_m``), a summary key that an input or a meta column
    already uses getting the prefix ``summary.`` (``summary.wall_time_s``: the
    simulation's own wall time).
    """
    row = {name: result.get(name) for name in META_COLUMNS}
    row.update(flatten(result.get("inputs", {})))
    for key, value in flatten(result.get("summary", {})).items():
        row[f"summary.{key}" if key in row else key] = value
    return row


def _json_value(value: Any) -> Any:
    value = _plain(value)
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _table(rows: list[dict[str, Any]], input_columns: list[str]) -> pd.DataFrame:
    rows = sorted(rows, key=lambda r: (r.get("case_index") is None, r.get("case_index") or 0))
    columns = list(META_COLUMNS)
    for name in input_columns:
        if name not in columns:
            columns.append(name)
    for row in rows:
        for name in row:
            if name not in columns:
                columns.append(name)
    return pd.DataFrame(rows, columns=columns)


def write_table(
    out_dir: Path, rows: list[dict[str, Any]], meta: dict[str, Any], input_columns: list[str]
) -> pd.DataFrame:
    """Write ``results.json`` and ``results.csv`` atomically; return the table."""
    table = _table(rows, input_columns)
    records = [
        {key: _json_value(value) for key, value in row.items()}
        for row in table.to_dict(orient="records")
    ]
    document = dict(meta, rows=records)
    text = json.dumps(document, indent=1, allow_nan=False) + "\n"
    write_text_atomically(out_dir / RESULTS_JSON, text)
    write_text_atomically(out_dir / RESULTS_CSV, table.to_csv(index=False))
    return table


def read_results(out_dir: str | Path) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """A sweep folder's ``results.json``: its header and its rows (empty if none yet)."""
    path = Path(out_dir) / RESULTS_JSON
    if not path.exists():
        return {}, []
    document = json.loads(path.read_text(encoding="utf-8"))
    rows = document.pop("rows", [])
    return document, rows


def load_results(out_dir: str | Path) -> pd.DataFrame:
    """The results table of a sweep folder as a DataFrame (empty if none yet)."""
    _, rows = read_results(out_dir)
    return _table(rows, [])

"""Summaries of identified models: step-response character, dominant mode, order tables.

:func:`describe_model` judges a model on a validation record (fit as MATLAB's ``compare``,
stability, poles, the dominant oscillatory mode, the step-response character);
:func:`order_table` runs several estimators at several orders on one :class:`Record` and
describes each result, as the order tables of an identification study.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Mapping

import numpy as np

from tow_drake.sysid.metrics import compare
from tow_drake.sysid.model import StateSpaceModel, check_dominance_measure
from tow_drake.sysid.records import Record

__all__ = ["describe_model", "dominant_mode_or_nan", "order_table", "step_character"]

SETTLING_BAND = 0.05  # fraction of the response scale that counts as settled
LONG_TERM_SETTLING = 60.0  # s, settling time above which a response is "long-term"


def step_character(model: StateSpaceModel, duration: float = 600.0) -> dict:
    """Step-response features of input 0 to output 0 over ``duration`` (s).

    Final value (the static gain H(1)), overshoot max(y) / final - 1, and the 5 % settling
    time (last time the response is outside 5 % of max(|final|, max |y|) around the final
    value); ``character`` "long-term response" if that exceeds 60 s, "short-term
    response" otherwise, "not settled in the window" if it never settles, "divergent
    (unstable)" for an unstable model (then only ``character`` and ``settling_time``).
    """
    if not model.is_stable():
        return {"character": "divergent (unstable)", "settling_time": math.inf}
    t, y = model.step_response(int(duration / model.dt))
    response = y[:, 0, 0]
    final = float(np.real(model.frequency_response([0.0])[0, 0, 0]))
    scale = max(abs(final), np.max(np.abs(response)), 1e-300)
    outside = np.flatnonzero(np.abs(response - final) > SETTLING_BAND * scale)
    settling = float(t[outside[-1]]) if outside.size else 0.0
    overshoot = float(np.max(response) / final - 1.0) if final > 0 else math.nan
    character = "long-term response" if settling > LONG_TERM_SETTLING else "short-term response"
    if settling >= t[-1]:
        character = "not settled in the window"
    return {
        "character": character,
        "settling_time": settling,
        "overshoot": overshoot,
        "static_gain": final,
    }


def dominant_mode_or_nan(
    model: StateSpaceModel,
    u: np.ndarray | None = None,
    *,
    measure: str = "output_std",
    resonant: bool = False,
) -> tuple[float, float]:
    """:meth:`StateSpaceModel.dominant_mode` (period s, damping ratio), or (nan, nan).

    ``measure`` and ``resonant`` as :meth:`StateSpaceModel.dominant_mode`. NaN when the
    model has no oscillatory (with ``resonant``: resonant) pole pair; a bad ``measure``
    still raises ValueError.
    """
    check_dominance_measure(measure, u)
    try:
        return model.dominant_mode(u, measure=measure, resonant=resonant)
    except ValueError:
        return math.nan, math.nan


def describe_model(model: StateSpaceModel, u: np.ndarray, y: np.ndarray) -> dict:
    """Validation fit, stability, poles, dominant mode and step character of a model.

    Parameters
    ----------
    model : StateSpaceModel
    u, y : ndarray
        The validation record; the dominant mode is the one this input excites most.

    Returns
    -------
    dict with ``fit_validation_percent`` (worst output channel), ``stable``,
    ``max_pole_modulus``, ``dominant_period_s``, ``dominant_damping_ratio``,
    ``step_response`` (character), ``settling_time_s`` and ``poles`` (text).
    """
    _, fit, _ = compare(model, u, y)
    period, damping = dominant_mode_or_nan(model, u)
    poles = model.poles()
    step = step_character(model)
    return {
        "fit_validation_percent": float(np.min(fit)),
        "stable": model.is_stable(),
        "max_pole_modulus": float(np.max(np.abs(poles))),
        "dominant_period_s": period,
        "dominant_damping_ratio": damping,
        "step_response": step["character"],
        "settling_time_s": step["settling_time"],
        "poles": " ".join(f"{p.real:+.4f}{p.imag:+.4f}j" for p in poles),
    }


def order_table(
    record: Record,
    estimators: Mapping[str, Callable[[np.ndarray, np.ndarray, int], StateSpaceModel]],
    orders: Iterable[int],
) -> tuple[list[dict], dict[tuple[str, int], StateSpaceModel]]:
    """Identify on the estimation half at each order with each estimator, judge on the rest.

    Parameters
    ----------
    record : Record
    estimators : mapping of label -> callable(u, y, order) returning a StateSpaceModel
    orders : iterable of int

    Returns
    -------
    rows : list of dict
        Per (order, estimator): ``record``, ``method``, ``order``, the
        :func:`describe_model` entries and ``time_s`` (wall time of estimate and
        description, s).
    models : dict of (label, order) -> StateSpaceModel
    """
    u_est, y_est = record.estimation()
    rows, models = [], {}
    for order in orders:
        for label, estimate in estimators.items():
            start = time.perf_counter()
            with np.errstate(all="ignore"):
                model = estimate(u_est, y_est, order)
                row = {"record": record.name, "method": label, "order": order}
                row.update(describe_model(model, *record.validation()))
            row["time_s"] = time.perf_counter() - start
            rows.append(row)
            models[(label, order)] = model
    return rows, models

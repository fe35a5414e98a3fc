"""Checks shared by the parameter dataclasses and the systems.

Every check raises :class:`ValueError` naming the parameter, its value, its unit and the
accepted range, so that a user reading the message knows what to change.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


def require_finite(name: str, value: float, unit: str = "") -> float:
    """Return ``value`` as float, or raise if it is NaN or infinite."""
    try:
        number = float(value)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{name} must be a real number [{unit}], got {value!r}") from error
    if not math.isfinite(number):
        raise ValueError(f"{name} must be finite [{unit}], got {value!r}")
    return number


def require_positive(name: str, value: float, unit: str = "") -> float:
    """Return ``value`` as float, or raise unless it lies in (0, inf)."""
    number = require_finite(name, value, unit)
    if number <= 0.0:
        raise ValueError(f"{name} must be in (0, inf) {unit}, got {number!r}")
    return number


def require_non_negative(name: str, value: float, unit: str = "") -> float:
    """Return ``value`` as float, or raise unless it lies in [0, inf)."""
    number = require_finite(name, value, unit)
    if number < 0.0:
        raise ValueError(f"{name} must be in [0, inf) {unit}, got {number!r}")
    return number


def require_in_range(
    name: str, value: float, low: float, high: float, unit: str = "", *, closed: bool = True
) -> float:
    """Return ``value`` as float, or raise unless ``low <= value <= high``."""
    number = require_finite(name, value, unit)
    inside = low <= number <= high if closed else low < number < high
    if not inside:
        brackets = ("[", "]") if closed else ("(", ")")
        raise ValueError(
            f"{name} must be in {brackets[0]}{low}, {high}{brackets[1]} {unit}, got {number!r}"
        )
    return number


def require_vector(name: str, value: Sequence[float], size: int, unit: str = "") -> np.ndarray:
    """Return ``value`` as a float array of shape ``(size,)``, or raise."""
    array = np.asarray(value, dtype=float)
    if array.shape != (size,):
        raise ValueError(
            f"{name} must be a {size}-vector [{unit}], got shape {array.shape}: {value!r}"
        )
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite [{unit}], got {value!r}")
    return array

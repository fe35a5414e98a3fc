"""Checks shared by the parameter dataclasses and the systems.

Every check raises :class:`ValueError` naming the parameter, its value, its unit and the
accepted range, so that a user reading the message knows what to change.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any, TypeVar

import numpy as np

InstanceType = TypeVar("InstanceType")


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


def require_instance(
    name: str, value: Any, kind: type[InstanceType], *, default: bool = False
) -> InstanceType:
    """Return ``value``, or raise unless it is a ``kind`` (a parameter class, say).

    With ``default``, None gives ``kind()``: the class's defaults.
    """
    if value is None and default:
        return kind()
    if not isinstance(value, kind):
        raise ValueError(f"{name} must be {kind.__name__}, got {type(value).__name__}")
    return value


def require_non_positive(name: str, value: float, unit: str = "") -> float:
    """Return ``value`` as float, or raise unless it lies in (-inf, 0]."""
    number = require_finite(name, value, unit)
    if number > 0.0:
        raise ValueError(f"{name} must be in (-inf, 0] {unit}, got {number!r}")
    return number


_CHECKS = {
    "positive": require_positive,
    "non_negative": require_non_negative,
    "non_positive": require_non_positive,
    "finite": require_finite,
}


def checked(default: Any, check: str, unit: str = "", *, optional: bool = False) -> Any:
    """A dataclass field whose value :func:`validate_fields` checks and converts.

    Parameters
    ----------
    default : float or None
        The field's default.
    check : {"positive", "non_negative", "non_positive", "finite"}
        Accepted range: (0, inf), [0, inf), (-inf, 0] or any finite number.
    unit : str
        Unit named in the error message.
    optional : bool
        None is also accepted (and left as is).
    """
    if check not in _CHECKS:
        raise ValueError(f"check must be one of {sorted(_CHECKS)}, got {check!r}")
    return dataclasses.field(
        default=default, metadata={"check": check, "unit": unit, "optional": optional}
    )


def positive(default: float, unit: str = "") -> Any:
    """A dataclass field in (0, inf) (see :func:`checked`)."""
    return checked(default, "positive", unit)


def non_negative(default: float, unit: str = "") -> Any:
    """A dataclass field in [0, inf) (see :func:`checked`)."""
    return checked(default, "non_negative", unit)


def finite(default: float, unit: str = "") -> Any:
    """A finite dataclass field (see :func:`checked`)."""
    return checked(default, "finite", unit)


def in_range(default: float, low: float, high: float, unit: str = "") -> Any:
    """A dataclass field in the closed interval [low, high] (see :func:`validate_fields`)."""
    return dataclasses.field(
        default=default,
        metadata={"check": "in_range", "unit": unit, "optional": False, "range": (low, high)},
    )


def validate_fields(instance: object) -> None:
    """Check and convert, in place, every field of ``instance`` declared by :func:`checked`.

    Raises
    ------
    ValueError
        Naming the first field out of range (``Class.field``), its value, its unit and
        the accepted range.
    """
    owner = type(instance).__name__
    for entry in dataclasses.fields(instance):
        check = entry.metadata.get("check")
        if check is None:
            continue
        value = getattr(instance, entry.name)
        if value is None and entry.metadata["optional"]:
            continue
        name, unit = f"{owner}.{entry.name}", entry.metadata["unit"]
        if check == "in_range":
            number = require_in_range(name, value, *entry.metadata["range"], unit)
        else:
            number = _CHECKS[check](name, value, unit)
        setattr(instance, entry.name, number)


class Validated:
    """Base of the parameter dataclasses: checks their fields when an instance is made.

    A dataclass deriving from it runs :func:`validate_fields` in ``__post_init__``, so that
    every field declared by :func:`checked` (or :func:`positive`, :func:`in_range`, ...) is
    checked and converted. A class that checks more extends ``__post_init__`` and calls
    ``super().__post_init__()`` first.
    """

    def __post_init__(self) -> None:
        validate_fields(self)

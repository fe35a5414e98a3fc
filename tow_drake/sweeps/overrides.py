"""Overrides of (nested) dataclasses by dotted path.

:func:`resolve_path` finds the value (and its type hint) that a dotted path such as
``cable.length`` or ``water.current.0`` names in a dataclass, and :func:`apply_overrides`
returns a copy with such paths set, each changed level rebuilt through its constructor so
the schema validates the new values; the private helpers read and unwrap type hints
(``X | None``, list elements, integer and float fields).
"""

import dataclasses
import types
import typing
from collections.abc import Mapping, Sequence
from typing import Any


def _unwrap_optional(hint: Any) -> Any:
    """``X`` of ``X | None`` (or ``Optional[X]``); any other hint unchanged."""
    if typing.get_origin(hint) in (typing.Union, types.UnionType):
        args = [arg for arg in typing.get_args(hint) if arg is not type(None)]
        if len(args) == 1:
            return args[0]
    return hint


def _field_hints(obj: Any) -> dict[str, Any]:
    try:
        return typing.get_type_hints(type(obj))
    except Exception:  # an unresolvable annotation: no types, no coercion
        return {f.name: Any for f in dataclasses.fields(obj)}


def _element_hint(hint: Any) -> Any:
    args = typing.get_args(_unwrap_optional(hint))
    return args[0] if args else Any


def _dataclass_type(hint: Any) -> type | None:
    hint = _unwrap_optional(hint)
    return hint if isinstance(hint, type) and dataclasses.is_dataclass(hint) else None


def _is_int_hint(hint: Any) -> bool:
    return _unwrap_optional(hint) is int


def _coerce(value: Any, hint: Any) -> Any:
    """An integer given for a float field as a float (YAML writes 100 for 100.0)."""
    if _unwrap_optional(hint) is float and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    return value


def _index(part: str, sequence: Sequence, path: str) -> int:
    try:
        index = int(part)
    except ValueError:
        raise ValueError(f"override {path!r}: {part!r} is not an index of a list") from None
    if not -len(sequence) <= index < len(sequence):
        raise ValueError(
            f"override {path!r}: index {index} out of range for a list of {len(sequence)}"
        )
    return index


def resolve_path(obj: Any, path: str) -> tuple[Any, Any]:
    """The value a dotted path names in a (nested) dataclass, and its type hint.

    Parameters
    ----------
    obj : dataclass instance
        For example a :class:`~tow_drake.scenarios.Scenario`.
    path : str
        Field names joined by dots; an integer part indexes a list (``water.current.0``).

    Returns
    -------
    value : object
        The value at ``path``.
    hint : type
        Its type annotation (``typing.Any`` where unknown).

    Raises
    ------
    ValueError
        If a part names no field, an index is out of range, or the path goes below a
        value that is None or not a dataclass or list.
    """
    value, hint = obj, type(obj)
    for part in path.split("."):
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            names = [f.name for f in dataclasses.fields(value)]
            if part not in names:
                raise ValueError(
                    f"override {path!r}: {type(value).__name__} has no field {part!r}; "
                    f"its fields: {', '.join(names)}"
                )
            hint = _field_hints(value).get(part, Any)
            value = getattr(value, part)
        elif isinstance(value, list | tuple):
            hint = _element_hint(hint)
            value = value[_index(part, value, path)]
        elif value is None:
            raise ValueError(
                f"override {path!r}: the field above {part!r} is None; give it as a whole"
            )
        else:
            raise ValueError(
                f"override {path!r}: {part!r} is below a value of type {type(value).__name__}"
            )
    return value, hint


def _split(overrides: Mapping[str, Any]) -> list[tuple[list[str], Any]]:
    items = []
    for path, value in overrides.items():
        if not isinstance(path, str) or not path or any(p == "" for p in path.split(".")):
            raise ValueError(f"override paths must be dotted field names, got {path!r}")
        items.append((path.split("."), value))
    return items


def _grouped(items: list[tuple[list[str], Any]]) -> dict[str, list[tuple[list[str], Any]]]:
    groups: dict[str, list[tuple[list[str], Any]]] = {}
    for parts, value in items:
        groups.setdefault(parts[0], []).append((parts[1:], value))
    return groups


def _apply(obj: Any, hint: Any, items: list[tuple[list[str], Any]], path: str) -> Any:
    """``obj`` with the (relative path, value) ``items`` set, each level rebuilt once."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        names = [f.name for f in dataclasses.fields(obj)]
        hints = _field_hints(obj)
        changes = {}
        for name, sub_items in _grouped(items).items():
            where = f"{path}.{name}" if path else name
            if name not in names:
                raise ValueError(
                    f"override {where!r}: {type(obj).__name__} has no field {name!r}; "
                    f"its fields: {', '.join(names)}"
                )
            changes[name] = _apply_field(getattr(obj, name), hints.get(name, Any), sub_items, where)
        # the constructor runs again: the schema's checks see the new values together
        return dataclasses.replace(obj, **changes)
    if isinstance(obj, list | tuple):
        values = list(obj)
        element = _element_hint(hint)
        for part, sub_items in _grouped(items).items():
            where = f"{path}.{part}"
            index = _index(part, values, where)
            values[index] = _apply_field(values[index], element, sub_items, where)
        return type(obj)(values)
    if obj is None:
        below = ", ".join(repr(f"{path}.{'.'.join(parts)}") for parts, _ in items)
        raise ValueError(f"override {below}: {path!r} is None; give {path!r} as a whole")
    raise ValueError(f"override {path!r}: cannot set a part of a {type(obj).__name__} value")


def _apply_field(current: Any, hint: Any, items: list[tuple[list[str], Any]], path: str) -> Any:
    """A field's new value: whole values first (the last one wins), then nested parts."""
    nested = []
    for parts, value in items:
        if parts:
            nested.append((parts, value))
            continue
        schema = _dataclass_type(hint)
        if isinstance(value, Mapping) and (dataclasses.is_dataclass(current) or schema):
            # a mapping onto a dataclass field changes the keys it names
            if current is None:
                try:
                    current = schema()
                except TypeError:  # no defaults: the mapping is the whole value
                    current = schema(**value)
                    continue
            nested.extend((parts, v) for parts, v in _split(value))
        else:
            current = _coerce(value, hint)
    if nested:
        current = _apply(current, hint, nested, path)
    return current


def apply_overrides(obj: Any, overrides: Mapping[str, Any]) -> Any:
    """A copy of a (nested) dataclass with fields set by dotted path, validated.

    Each changed level is rebuilt once by :func:`dataclasses.replace`, whose constructor
    runs the schema's checks on the new values together (so ``integrator`` and
    ``cable_time_step`` may change in one go). A mapping given for a dataclass field
    changes only the keys it names (``water: {current: [0, 0.5, 0]}``); an integer given
    for a float field becomes a float.

    Parameters
    ----------
    obj : dataclass instance
        For example the base :class:`~tow_drake.scenarios.Scenario` (not modified).
    overrides : mapping of str to object
        Dotted path -> value (``{"cable.length": 500.0, "water.current.1": 0.3}``).

    Returns
    -------
    dataclass instance
        The new object.

    Raises
    ------
    ValueError
        A path that names nothing, or the schema's message for a value it refuses.

    Examples
    --------
    >>> from tow_drake.scenarios import Scenario
    >>> apply_overrides(Scenario(), {"cable.length": 500}).cable.length
    500.0
    """
    if not overrides:
        return obj
    return _apply(obj, type(obj), _split(overrides), "")

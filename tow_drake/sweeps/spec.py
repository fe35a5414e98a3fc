"""The sweep file: its designs, its cases and the sweep they describe.

:class:`SweepSpec` is a sweep as loaded from its YAML file (the format is in the
:mod:`tow_drake.sweeps` docstring): a base scenario, overrides shared by every case and
either a full-factorial grid or a seeded :class:`RandomDesign` of :class:`RandomField`
draws; it lists its :class:`SweepCase` objects, each identified by :func:`case_id`, a hash
of its overrides in canonical form. It also holds :data:`DEFAULT_FIGURES`, the key figures
plotted unless the sweep file names others, the keys a sweep file accepts, and the
conversion of numpy values to plain Python ones that the table and the runs use too.
"""

import dataclasses
import hashlib
import itertools
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from tow_drake.sweeps.overrides import _is_int_hint, apply_overrides, resolve_path

#: The key figures plotted against the swept fields unless the sweep file names others.
DEFAULT_FIGURES = (
    "steady_tow.towed_body_depth_m",
    "peak_towing_end_force_n",
    "peak_towed_body_force_n",
)

_SPEC_KEYS = {"name", "scenario", "base", "grid", "random", "figures"}


def _plain(value: Any) -> Any:
    """numpy scalars and tuples as plain Python values (JSON, YAML, hashing)."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple | np.ndarray):
        return [_plain(v) for v in value]
    return value


def _canonical(value: Any) -> Any:
    """Numbers as floats, so that 100 and 100.0 give one case id."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, int | float):
        return float(value)
    if isinstance(value, Mapping):
        return {str(k): _canonical(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_canonical(v) for v in value]
    return str(value)


def case_id(overrides: Mapping[str, Any]) -> str:
    """The stable id of a case: 12 hex digits of the SHA-1 of its overrides.

    The overrides are hashed as canonical JSON (sorted keys, numbers as floats), so the
    id does not depend on their order nor on ``100`` against ``100.0``.
    """
    text = json.dumps(_canonical(_plain(overrides)), sort_keys=True, separators=(",", ":"))
    return hashlib.sha1(text.encode("utf-8")).hexdigest()[:12]


@dataclass(frozen=True)
class SweepCase:
    """One case of a sweep: the base scenario with ``overrides``.

    Attributes
    ----------
    index : int
        Its place in the design (0-based).
    overrides : dict of str to object
        Dotted path -> value.
    """

    index: int
    overrides: dict[str, Any]

    @property
    def case_id(self) -> str:
        """Its stable id (:func:`case_id`)."""
        return case_id(self.overrides)


@dataclass(frozen=True)
class RandomField:
    """How one field of a random design is drawn.

    Attributes
    ----------
    low, high : float or None
        Bounds of a uniform draw, ``low <= high``; an integer field draws integers in
        ``[low, high]`` (both ends included).
    choices : list or None
        Values drawn with equal probability (instead of ``low`` and ``high``).
    integer : bool or None
        Draw integers; None (default): when the field's type is ``int``.
    """

    low: float | None = None
    high: float | None = None
    choices: list[Any] | None = None
    integer: bool | None = None

    def __post_init__(self) -> None:
        bounded = self.low is not None or self.high is not None
        if bounded == (self.choices is not None):
            raise ValueError(
                "a random field needs either low and high or choices, "
                f"got low={self.low!r}, high={self.high!r}, choices={self.choices!r}"
            )
        if self.choices is not None:
            if not isinstance(self.choices, list) or not self.choices:
                raise ValueError(f"choices must be a non-empty list, got {self.choices!r}")
            return
        for name in ("low", "high"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ValueError(f"a random field's {name} must be a number, got {value!r}")
            if not math.isfinite(value):
                raise ValueError(f"a random field's {name} must be finite, got {value!r}")
        if self.low > self.high:
            raise ValueError(f"a random field needs low <= high, got [{self.low}, {self.high}]")

    def draw(self, rng: np.random.Generator, integer: bool = False) -> Any:
        """One value drawn with ``rng`` (integers if ``integer`` or ``self.integer``)."""
        if self.choices is not None:
            return _plain(self.choices[int(rng.integers(len(self.choices)))])
        if self.integer if self.integer is not None else integer:
            return int(rng.integers(math.ceil(self.low), math.floor(self.high), endpoint=True))
        return float(rng.uniform(self.low, self.high))


@dataclass(frozen=True)
class RandomDesign:
    """A seeded random design: ``count`` cases, each field drawn independently.

    Attributes
    ----------
    seed : int
        Seed of :func:`numpy.random.default_rng`.
    count : int
        Number of cases, at least 1.
    fields : dict of str to RandomField
        Dotted path -> how it is drawn (in this order, case after case).
    """

    seed: int
    count: int
    fields: dict[str, RandomField]

    def __post_init__(self) -> None:
        if isinstance(self.seed, bool) or not isinstance(self.seed, int):
            raise ValueError(f"random.seed must be an integer, got {self.seed!r}")
        if isinstance(self.count, bool) or not isinstance(self.count, int) or self.count < 1:
            raise ValueError(f"random.count must be an integer in [1, inf), got {self.count!r}")
        if not self.fields:
            raise ValueError("random.fields must name at least one field")


def _load_scenario(path: Path):
    from tow_drake.scenarios import Scenario

    return Scenario.from_yaml(path)


@dataclass(frozen=True)
class SweepSpec:
    """A sweep: a base scenario and a design of overrides (module docstring).

    Attributes
    ----------
    name : str
        The sweep's name (progress lines, figure titles).
    scenario : Path or None
        Base scenario YAML (absolute); None: the default
        :class:`~tow_drake.scenarios.Scenario`.
    base : dict of str to object
        Overrides of the base scenario shared by every case (dotted paths or nested
        mappings).
    grid : dict of str to list, or None
        Full factorial: every combination of the listed values (the first field varies
        slowest).
    random : RandomDesign or None
        A seeded random design. Exactly one of ``grid`` and ``random`` is given.
    figures : list of str
        Key figures (flattened summary keys) plotted against the swept fields.
    """

    name: str = "sweep"
    scenario: Path | None = None
    base: dict[str, Any] = field(default_factory=dict)
    grid: dict[str, list[Any]] | None = None
    random: RandomDesign | None = None
    figures: list[str] = field(default_factory=lambda: list(DEFAULT_FIGURES))

    def __post_init__(self) -> None:
        if (self.grid is None) == (self.random is None):
            raise ValueError("a sweep needs exactly one of grid and random")
        if self.grid is not None:
            if not isinstance(self.grid, Mapping) or not self.grid:
                raise ValueError(f"grid must map field paths to lists, got {self.grid!r}")
            for path, values in self.grid.items():
                if not isinstance(values, list) or not values:
                    raise ValueError(
                        f"grid.{path} must be a non-empty list of values, got {values!r}"
                    )
        if not isinstance(self.base, Mapping):
            raise ValueError(f"base must be a mapping of overrides, got {self.base!r}")
        base = self.base_scenario()  # raises on a bad base: that is the sweep's error
        for path in self.swept_fields:
            resolve_path(base, path)  # a typo fails the sweep, not every case

    @property
    def swept_fields(self) -> list[str]:
        """The dotted paths the design changes, in its order."""
        if self.grid is not None:
            return list(self.grid)
        return list(self.random.fields)

    def base_scenario(self):
        """The base :class:`~tow_drake.scenarios.Scenario`: the file's, with ``base`` set.

        Raises
        ------
        ValueError
            If the scenario file or the base overrides do not validate.
        """
        from tow_drake.scenarios import Scenario

        scenario = Scenario() if self.scenario is None else _load_scenario(self.scenario)
        try:
            return apply_overrides(scenario, self.base)
        except ValueError as error:
            raise ValueError(f"sweep {self.name!r}: the base scenario: {error}") from error

    def cases(self) -> list[SweepCase]:
        """The design's cases in order, each with its own overrides only.

        A grid gives every combination (``itertools.product``, first field slowest); a
        random design draws ``count`` cases from one generator seeded with ``seed``, each
        case's fields in order, so the first cases do not depend on ``count``.
        """
        if self.grid is not None:
            paths = list(self.grid)
            combos = itertools.product(*(self.grid[p] for p in paths))
            designs = [dict(zip(paths, map(_plain, combo), strict=True)) for combo in combos]
        else:
            base = self.base_scenario()
            integer = {p: _is_int_hint(resolve_path(base, p)[1]) for p in self.random.fields}
            rng = np.random.default_rng(self.random.seed)
            designs = [
                {p: spec.draw(rng, integer[p]) for p, spec in self.random.fields.items()}
                for _ in range(self.random.count)
            ]
        cases, seen = [], set()
        for overrides in designs:  # a repeated combination runs once
            case = SweepCase(len(cases), overrides)
            if case.case_id not in seen:
                seen.add(case.case_id)
                cases.append(case)
        return cases

    def fingerprint(self) -> str:
        """A hash of the base scenario (resolved): a resumed sweep must have the same."""
        base = dataclasses.asdict(self.base_scenario())
        text = json.dumps(_canonical(_plain(base)), sort_keys=True, default=str)
        return hashlib.sha1(text.encode("utf-8")).hexdigest()[:12]

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], root: str | Path = ".") -> "SweepSpec":
        """A sweep from its parsed YAML; a relative ``scenario`` path is taken from ``root``.

        Raises
        ------
        ValueError
            On an unknown key, a badly formed design, or a path that names no field.
        """
        if not isinstance(data, Mapping):
            raise ValueError(f"a sweep file must hold a mapping, got {type(data).__name__}")
        unknown = set(data) - _SPEC_KEYS
        if unknown:
            raise ValueError(
                f"unknown sweep keys {sorted(unknown)}; accepted: {sorted(_SPEC_KEYS)}"
            )
        kwargs: dict[str, Any] = {}
        if "name" in data:
            kwargs["name"] = str(data["name"])
        scenario = data.get("scenario")
        base = data.get("base") or {}
        if isinstance(base, str):  # `base: path.yaml`, the base scenario's file
            scenario, base = base, {}
        if scenario is not None:
            path = Path(scenario)
            kwargs["scenario"] = (path if path.is_absolute() else Path(root) / path).resolve()
        kwargs["base"] = dict(base) if isinstance(base, Mapping) else base
        if data.get("grid") is not None:
            kwargs["grid"] = dict(data["grid"])
        random = data.get("random")
        if random is not None:
            if not isinstance(random, Mapping) or set(random) - {"seed", "count", "fields"}:
                raise ValueError(f"random takes seed, count and fields, got {random!r}")
            fields = random.get("fields") or {}
            if not isinstance(fields, Mapping):
                raise ValueError(f"random.fields must be a mapping, got {fields!r}")
            drawn = {}
            for path, spec in fields.items():
                if not isinstance(spec, Mapping):
                    raise ValueError(
                        f"random.fields.{path} must be {{low, high}} or {{choices}}, got {spec!r}"
                    )
                unknown = set(spec) - {"low", "high", "choices", "integer"}
                if unknown:
                    raise ValueError(f"random.fields.{path}: unknown keys {sorted(unknown)}")
                try:
                    drawn[path] = RandomField(**spec)
                except ValueError as error:
                    raise ValueError(f"random.fields.{path}: {error}") from error
            kwargs["random"] = RandomDesign(
                seed=random.get("seed", 0), count=random.get("count", 0), fields=drawn
            )
        if "figures" in data:
            figures = data["figures"]
            if not isinstance(figures, list) or not all(isinstance(f, str) for f in figures):
                raise ValueError(f"figures must be a list of summary keys, got {figures!r}")
            kwargs["figures"] = figures
        return cls(**kwargs)

    @classmethod
    def from_yaml(cls, path: str | Path) -> "SweepSpec":
        """Load a sweep file (YAML; the module docstring gives its format).

        Parameters
        ----------
        path : str or Path
            The sweep file; its ``scenario`` path is relative to its folder.

        Returns
        -------
        SweepSpec

        Raises
        ------
        ValueError
            If the file does not parse or does not describe a valid sweep.
        """
        path = Path(path)
        try:
            data = yaml.safe_load(path.read_text(encoding="utf-8"))
        except yaml.YAMLError as error:
            raise ValueError(f"cannot parse the sweep file {path}: {error}") from error
        data = dict(data or {})
        data.setdefault("name", path.stem)
        try:
            return cls.from_dict(data, root=path.parent)
        except ValueError as error:
            raise ValueError(f"sweep file {path}: {error}") from error

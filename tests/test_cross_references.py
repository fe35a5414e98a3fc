"""Every cross-reference to ``tow_drake`` in the docstrings and the README resolves.

A reference is a role such as ``:func:`~tow_drake.scenarios.simulate``` or
``:class:`tow_drake.cable.AncfCable```; after a module moves, a stale one would send a
reader to a name that no longer exists.
"""

import importlib
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ROLE = re.compile(
    r":(?:func|class|mod|data|meth|attr|obj):`~?(tow_drake(?:\.[A-Za-z_][A-Za-z0-9_]*)+)`"
)
SOURCES = sorted(
    [
        *(ROOT / "tow_drake").rglob("*.py"),
        *(ROOT / "diagrams").glob("*.py"),
        *(ROOT / "analysis").glob("*.py"),
        ROOT / "README.md",
    ]
)


def _resolves(reference: str) -> bool:
    """Whether the dotted ``reference`` names a module, or an attribute reached from one.

    A dataclass field or an annotated attribute of a class counts as its attribute.
    """
    parts = reference.split(".")
    for split in range(len(parts), 0, -1):
        try:
            target = importlib.import_module(".".join(parts[:split]))
        except ImportError:
            continue
        for index, name in enumerate(parts[split:], start=split):
            if hasattr(target, name):
                target = getattr(target, name)
            else:
                fields = getattr(target, "__annotations__", {})
                return index == len(parts) - 1 and name in fields
        return True
    return False


def _references() -> dict[str, list[str]]:
    found: dict[str, list[str]] = {}
    for path in SOURCES:
        for match in ROLE.finditer(path.read_text(encoding="utf-8")):
            found.setdefault(match.group(1), []).append(str(path.relative_to(ROOT)))
    return found


def test_every_reference_resolves():
    references = _references()
    assert len(references) > 100  # the reader finds them: about 160 distinct targets
    stale = [
        f"{reference} (in {', '.join(sorted(set(where)))})"
        for reference, where in sorted(references.items())
        if not _resolves(reference)
    ]
    assert not stale, "these name nothing:\n" + "\n".join(stale)


def test_a_stale_reference_is_caught():
    assert _resolves("tow_drake.vehicles.prescribed_track.PrescribedTrack")
    assert _resolves("tow_drake.scenarios.Scenario.heading")  # a field with a default factory
    assert not _resolves("tow_drake.vehicles.PrescribedTrack")  # not exported there
    assert not _resolves("tow_drake.linearization.tow.SHIP_MOTION_RATES")  # moved

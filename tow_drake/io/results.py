"""Result files written whole or not at all.

:func:`atomic_output_dir` gives a scratch folder beside the target; when the block ends
without an exception the scratch folder replaces the target in one rename, otherwise it
is removed and the target keeps its previous content. A run that fails half-way therefore
never leaves half its plots next to an old animation. :func:`write_results` writes a run's
files and its ``summary.json`` that way; :func:`write_table_results` a Markdown report and
its summary; :func:`write_text_atomically` one text file.
"""

import contextlib
import json
import os
import shutil
import sys
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any, Literal, TextIO


@contextlib.contextmanager
def atomic_output_dir(target: str | Path) -> Iterator[Path]:
    """Write a folder of results atomically.

    Parameters
    ----------
    target : str or Path
        The folder that will hold the results.

    Yields
    ------
    Path
        A scratch folder on the same file system; write everything into it.

    Examples
    --------
    >>> with atomic_output_dir("output/run") as scratch:  # doctest: +SKIP
    ...     (scratch / "summary.json").write_text("{}")
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(prefix=f".{target.name}-", dir=target.parent))
    try:
        yield scratch
    except BaseException:
        shutil.rmtree(scratch, ignore_errors=True)
        raise
    scratch.chmod(0o755)  # mkdtemp makes it private; results are for everyone to read
    old = None
    if target.exists():
        old = target.with_name(f".{target.name}-old-{scratch.name}")
        target.rename(old)
    scratch.rename(target)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def write_text_atomically(path: str | Path, text: str) -> None:
    """Write ``text`` to the file ``path`` whole or not at all.

    The text goes to a temporary file beside ``path`` that is renamed over it, so that a
    reader sees the old file or the new one, never half of it.
    """
    path = Path(path)
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}-", dir=path.parent)
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as stream:
            stream.write(text)
        os.chmod(temporary, 0o644)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def format_summary(summary: dict[str, Any], indent: str = "") -> str:
    """The summary as indented ``key: value`` lines, for a terminal."""
    lines = []
    for key, value in summary.items():
        if isinstance(value, dict):
            lines.append(f"{indent}{key}:")
            lines.append(format_summary(value, indent + "  ").rstrip("\n"))
        elif isinstance(value, float):
            lines.append(f"{indent}{key}: {value:.6g}")
        else:
            lines.append(f"{indent}{key}: {value}")
    return "\n".join(lines) + "\n"


def write_results(
    output_dir: str | Path,
    writers: dict[str, Callable[[Path], object] | None],
    summary: dict[str, Any],
    *,
    stream: TextIO | Literal["stdout"] | None = "stdout",
) -> Path:
    """Write a run's files and its ``summary.json`` into ``output_dir``, whole or not at all.

    Every script writes its key figures the same way: ``summary.json``, a JSON object
    with SI values whose keys carry their unit (``..._m``, ``..._n``, ``..._s``).

    Parameters
    ----------
    output_dir : str or Path
        The results folder (replaced as a whole).
    writers : dict
        File name -> function that writes that file at the path it is given; a value of
        None skips the file (an animation the user turned off, say).
    summary : dict
        Key figures (JSON-serialisable), written as ``summary.json`` and printed to
        ``stream`` as indented lines.
    stream : file-like, "stdout" or None
        Where the summary and the folder's name are printed: the standard output of the
        moment of the call (default), a stream, or nowhere.

    Returns
    -------
    Path
        The results folder.
    """
    output_dir = Path(output_dir)
    text = json.dumps(summary, indent=2, allow_nan=False)
    with atomic_output_dir(output_dir) as scratch:
        for name, writer in writers.items():
            if writer is not None:
                writer(scratch / name)
        (scratch / "summary.json").write_text(text + "\n", encoding="utf-8")
    if stream == "stdout":
        stream = sys.stdout
    if stream is not None:
        stream.write(format_summary(summary))
        stream.write(f"results in {output_dir}/\n")
    return output_dir


def write_table_results(
    output_dir: str | Path, name: str, lines: list[str], summary: dict[str, Any]
) -> str:
    """Write a Markdown report and its ``summary.json``, whole or not at all; print it.

    Parameters
    ----------
    output_dir : str or Path
        The results folder (replaced as a whole, :func:`write_results`).
    name : str
        File name of the report, e.g. ``"bench_tow_system.md"``.
    lines : list of str
        The report's lines (tables, headings, a closing remark), joined with newlines.
    summary : dict
        Key figures (JSON-serialisable), written as ``summary.json`` (not printed).

    Returns
    -------
    str
        The report's text, as written and printed to standard output.
    """
    text = "\n".join(lines) + "\n"
    write_results(
        output_dir,
        {name: lambda path: path.write_text(text, encoding="utf-8")},
        summary,
        stream=None,
    )
    print(text)
    return text

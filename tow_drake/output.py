"""Result files written whole or not at all.

:func:`atomic_output_dir` gives a scratch folder beside the target; when the block ends
without an exception the scratch folder replaces the target in one rename, otherwise it
is removed and the target keeps its previous content. A run that fails half-way therefore
never leaves half its plots next to an old animation.
"""

import contextlib
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path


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
    ...     (scratch / "summary.txt").write_text("ok")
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

"""Markdown tables for the scripts' reports."""

from collections.abc import Iterable, Sequence


def markdown_table(header: Sequence[str], rows: Iterable[Sequence[str]]) -> list[str]:
    """The lines of a Markdown table whose columns are right-aligned (numbers).

    Parameters
    ----------
    header : sequence of str
        The column titles.
    rows : iterable of sequences of str
        The cells, already formatted, one sequence per row, as many as ``header``.

    Returns
    -------
    list of str
        The header line, the alignment rule and one line per row.

    Raises
    ------
    ValueError
        If a row has not as many cells as ``header``.
    """
    lines = ["| " + " | ".join(header) + " |", "|" + " ---: |" * len(header)]
    for row in rows:
        if len(row) != len(header):
            raise ValueError(
                f"rows must have {len(header)} cells as the header, got {len(row)}: {row!r}"
            )
        lines.append("| " + " | ".join(row) + " |")
    return lines

"""The sweep's figures: each key figure against each numeric swept field.

:func:`plot_figures` draws, from the completed cases of a results table, one PNG per
(numeric swept input, key figure) pair: lines per value of a second swept input of a
grid, or a scatter coloured by it.
"""

from pathlib import Path

import numpy as np
import pandas as pd

from tow_drake.sweeps.results import STATUS_OK
from tow_drake.sweeps.spec import SweepSpec


def _numeric(series: pd.Series) -> pd.Series | None:
    values = pd.to_numeric(series, errors="coerce")
    if values.isna().any() or values.nunique() < 2:
        return None
    return values.astype(float)


def plot_figures(table: pd.DataFrame, spec: SweepSpec, folder: Path) -> list[Path]:
    """One PNG per (numeric swept input column, key figure) pair, completed cases only.

    With exactly two numeric swept inputs of which the other has at most 8 values (a
    grid), one line per value of the other; otherwise a scatter coloured by the other
    numeric input (if any).

    Returns
    -------
    list of Path
        The files written into ``folder``.
    """
    from matplotlib.figure import Figure

    folder.mkdir(parents=True, exist_ok=True)
    ok = table[table["status"] == STATUS_OK] if len(table) else table
    if ok.empty:
        return []
    swept = [
        column
        for path in spec.swept_fields
        for column in ok.columns
        if column == path or column.startswith(path + ".")
    ]
    numeric = {c: v for c in dict.fromkeys(swept) if (v := _numeric(ok[c])) is not None}
    written = []
    for figure_name in spec.figures:
        if figure_name not in ok.columns:
            continue
        y = pd.to_numeric(ok[figure_name], errors="coerce")
        for x_name, x in numeric.items():
            others = [c for c in numeric if c != x_name]
            fig = Figure(figsize=(6.4, 4.4), layout="constrained")
            ax = fig.subplots()
            other = numeric[others[0]] if others else None
            if other is not None and len(others) == 1 and other.nunique() <= 8:
                for value in sorted(other.unique()):
                    pick = (other == value).to_numpy()
                    order = np.argsort(x[pick].to_numpy())
                    ax.plot(
                        x[pick].to_numpy()[order],
                        y[pick].to_numpy()[order],
                        "o-",
                        label=f"{others[0]} = {value:g}",
                    )
                ax.legend(fontsize="small")
            elif other is not None:
                points = ax.scatter(x, y, c=other, s=18, cmap="viridis")
                fig.colorbar(points, ax=ax, label=others[0])
            else:
                ax.plot(x.sort_values(), y[x.sort_values().index], "o-")
            ax.set_xlabel(x_name)
            ax.set_ylabel(figure_name)
            ax.set_title(f"{spec.name}: {len(ok)} completed cases", fontsize="medium")
            ax.grid(True, alpha=0.3)
            path = folder / f"{figure_name}_vs_{x_name}.png".replace("/", "_")
            fig.savefig(path, dpi=110)
            written.append(path)
    return written

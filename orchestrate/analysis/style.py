"""Common look of the analysis figures (matplotlib, Agg: no display needed)."""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

DPI = 130
#: One colour per signal, used in every figure.
COLORS = {"y_S": "black", "y_R": "tab:green", "y_A": "tab:blue", "v_R": "tab:green",
          "a_A": "tab:purple", "x1": "tab:green", "x2": "tab:red", "u": "tab:gray"}


def new_figure(rows: int = 1, cols: int = 1, size: tuple[float, float] = (8.0, 5.0),
               **kwargs) -> tuple[Figure, object]:
    """A figure (not registered with pyplot) and its axes."""
    figure = Figure(figsize=size, dpi=DPI, layout="constrained")
    axes = figure.subplots(rows, cols, squeeze=False, **kwargs)
    return figure, axes


def save(figure: Figure, directory: Path, name: str) -> str:
    """Write ``figure`` as ``directory/name`` (PNG); return the file name."""
    directory.mkdir(parents=True, exist_ok=True)
    for ax in figure.axes:
        ax.grid(True, which="both", alpha=0.3)
    figure.savefig(directory / name)
    return name

"""Common look of every figure (matplotlib Figure objects, no pyplot state, no display)."""

from __future__ import annotations

from pathlib import Path

from .extras import require_extra

require_extra("plot", "orchestrate's figures")

from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.legend import Legend  # noqa: E402

from .files import atomic_path  # noqa: E402

DPI = 130
#: One colour per signal, used in every figure.
COLORS = {"y_S": "black", "y_R": "tab:green", "y_A": "tab:blue", "v_R": "tab:green",
          "v_A": "tab:blue", "a_A": "tab:purple", "x1": "tab:green", "x2": "tab:red",
          "u": "tab:gray", "deflection": "tab:orange", "F_tyre": "tab:brown"}


def new_figure(rows: int = 1, cols: int = 1, size: tuple[float, float] = (8.0, 5.0),
               **kwargs) -> tuple[Figure, object]:
    """A figure (not registered with pyplot) and its 2-D array of axes."""
    figure = Figure(figsize=size, dpi=DPI, layout="constrained")
    axes = figure.subplots(rows, cols, squeeze=False, **kwargs)
    return figure, axes


def legend_outside(ax: Axes, fontsize: float = 8) -> Legend:
    """The axes' legend to the right of its plotting area, where it covers no curve."""
    return ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
                     fontsize=fontsize)


def save_figure(figure: Figure, path: str | Path) -> Path:
    """Write ``figure`` as PNG to ``path`` atomically (grid on every axis); return the path."""
    path = Path(path)
    for ax in figure.axes:
        if ax.get_label() != "<colorbar>":
            ax.grid(True, which="both", alpha=0.3)
    with atomic_path(path) as tmp:
        figure.savefig(tmp, format="png")
    return path

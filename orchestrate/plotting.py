"""Common look of every figure (matplotlib Figure objects, no pyplot state, no display)."""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from pathlib import Path

from .extras import require_extra

require_extra("plot", "orchestrate's figures")

from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.legend import Legend  # noqa: E402

from .files import atomic_path  # noqa: E402

DPI = 130
#: Number of colours in matplotlib's default cycle (``C0`` to ``C9``).
CYCLE_LENGTH = 10


def signal_colors(names: Sequence[str], mapping: Mapping[str, str] | None = None) -> dict[str, str]:
    """One colour per signal: from ``mapping`` if it has one, else the next of the cycle.

    Parameters
    ----------
    names : sequence of str
        Signals, e.g. ``instance.variable`` columns of a result.
    mapping : mapping, optional
        Colours by full name or by variable name (the part after the last dot), e.g.
        :data:`orchestrate.course.studies.colors.COLORS`.

    Returns
    -------
    dict
        Colour of each name: its mapped one, or matplotlib's ``C0``, ``C1``, ... in
        turn for the names ``mapping`` does not cover.
    """
    mapping = mapping or {}
    cycle = (f"C{i % CYCLE_LENGTH}" for i in itertools.count())
    colors: dict[str, str] = {}
    for name in names:
        mapped = mapping.get(name, mapping.get(name.rpartition(".")[2]))
        colors[name] = mapped if mapped is not None else next(cycle)
    return colors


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

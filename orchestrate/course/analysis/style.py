"""Common look of the analysis figures: the project's figure style (:mod:`orchestrate.plotting`)."""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from ...plotting import new_figure, save_figure
from ..studies.colors import COLORS

__all__ = ["COLORS", "new_figure", "save"]


def save(figure: Figure, directory: Path, name: str) -> str:
    """Write ``figure`` as ``directory/name`` (PNG, atomically); return the file name."""
    save_figure(figure, Path(directory) / name)
    return name

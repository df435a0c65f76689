"""What the explorer says about its last simulation, in words and numbers.

Shared by the window (:mod:`.view`) and the notebook widget (:mod:`.widgets`):
the status line after a re-simulation or a refused change, and the range of
each plotted signal (what the notebook page shows under its plots).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .model import ExplorerModel

#: Longest status line [characters].
STATUS_LENGTH = 160


def status_text(model: ExplorerModel) -> str:
    """One line after a re-simulation: its wall time, the experiment and why the run ended early."""
    ended = "" if model.result.status == "completed" else f"; {model.result.message}"
    return (f"re-simulated through the FMUs in {1000 * model.update_seconds:.0f} ms "
            f"({model.experiment_in_words()}, {model.experiment.algorithm}){ended}"
            )[:STATUS_LENGTH]


def refused_text(error: Exception) -> str:
    """One line after a change the model refused (it kept its values)."""
    return f"not applied: {error}"[:STATUS_LENGTH]


@dataclass(frozen=True)
class SignalRange:
    """The range of one plotted signal over the last simulation.

    Attributes
    ----------
    column : str
        ``instance.variable``.
    label : str
        Its legend label (``tyre path y_R``).
    unit : str
        Its unit (empty when the FMU states none).
    minimum, maximum : float
        Smallest and largest recorded value [unit].
    final : float
        Last recorded value [unit].
    """

    column: str
    label: str
    unit: str
    minimum: float
    maximum: float
    final: float


def signal_ranges(model: ExplorerModel) -> list[SignalRange]:
    """The range of every signal the live plots draw, in plot order."""
    result = model.result
    ranges = []
    for plot in model.setup.plots:
        for column, label in plot.columns:
            values = result[column]
            ranges.append(SignalRange(column, label, result.units.get(column, ""),
                                      float(np.min(values)), float(np.max(values)),
                                      float(values[-1])))
    return ranges

"""A scene: the drawing of the system beside its time plots, for one model.

Shared by the interactive explorer (full curves, a moving time cursor) and the
animation writer (curves drawn progressively up to the current time).
"""

from __future__ import annotations

import math

import numpy as np

from ...plotting import signal_colors
from ..studies.colors import COLORS
from .drawing import PredatorPreyDrawing, QuarterCarDrawing
from .model import ExplorerModel


class Scene:
    """Drawing and live plots of an :class:`ExplorerModel`'s last result.

    Parameters
    ----------
    figure : matplotlib Figure
    model : ExplorerModel
    drawing_rect : (left, bottom, width, height)
        Figure coordinates of the drawing.
    plot_rects : list of (left, bottom, width, height)
        Figure coordinates of the time plots, one per ``model.setup.plots``.
    progressive : bool
        Draw the curves only up to the current time (animations).
    exaggeration : float
        quarter_car: factor on the drawn displacements.

    Attributes
    ----------
    lines : dict
        ``instance.variable`` -> Line2D of its time plot.
    """

    def __init__(self, figure, model: ExplorerModel, drawing_rect, plot_rects,
                 progressive: bool = False, exaggeration: float = 1.0, fontsize: float = 9) -> None:
        self.figure, self.model, self.progressive = figure, model, progressive
        setup = model.setup
        drawing_ax = figure.add_axes(drawing_rect)
        if setup.unit == "quarter_car":
            self.drawing = QuarterCarDrawing(drawing_ax, exaggeration)
        else:
            self.drawing = PredatorPreyDrawing(drawing_ax)
        self.drawing_ax = drawing_ax
        self.axes = []
        self.lines = {}
        self.cursors = []
        for index, (plot, rect) in enumerate(zip(setup.plots, plot_rects)):
            ax = figure.add_axes(rect, sharex=self.axes[0] if self.axes else None)
            ax.set_title(plot.title, fontsize=fontsize + 1)
            ax.set_ylabel(plot.ylabel, fontsize=fontsize)
            ax.tick_params(labelsize=fontsize - 1)
            ax.grid(True, alpha=0.3)
            colors = signal_colors([column for column, _ in plot.columns], COLORS)
            for column, label in plot.columns:
                style = {"drawstyle": "steps-post"} if column == "fishing_input.u" else {}
                self.lines[column], = ax.plot([], [], color=colors[column], lw=1.4, label=label,
                                              **style)
            self.cursors.append(ax.axvline(model.experiment.start_time, color="0.4", lw=0.9, ls=":"))
            if index == len(setup.plots) - 1:
                ax.set_xlabel(f"time [{setup.time_unit}]", fontsize=fontsize)
            else:
                ax.tick_params(labelbottom=False)
            self.axes.append(ax)
        self.t = model.experiment.start_time
        self.refresh()

    # -- data -----------------------------------------------------------------------
    def _visible(self, column: str) -> bool:
        if column.startswith("quarter_car.") and column.endswith("_A"):
            return not self.model.fixed_body
        return True

    def _cap(self) -> float | None:
        """predator_prey: the population above which the plots stop scaling (blow-ups)."""
        if self.model.unit != "predator_prey":
            return None
        v = self.model.values["predator_prey"]
        candidates = [float(v["x1_0"]), float(v["x2_0"])]
        if float(v["b1"]) > 0 and float(v["b2"]) > 0:
            candidates += [float(v["c2"]) / float(v["b2"]),
                           (float(v["a1"]) - float(v["c1"])) / float(v["b1"])]
        finite = [c for c in candidates if math.isfinite(c) and c > 0]
        return 4.0 * max(finite or [1.0])

    def refresh(self) -> None:
        """Show the model's current result (after a re-simulation)."""
        model, result = self.model, self.model.result
        if result is None:
            return
        if model.unit == "quarter_car":
            self.drawing.set_result(result, model.fixed_body)
        else:
            self.drawing.set_result(result, model.values["predator_prey"], self._cap())
        cap = self._cap()
        for ax, plot in zip(self.axes, model.setup.plots):
            low, high = math.inf, -math.inf
            for column, label in plot.columns:
                line = self.lines[column]
                line.set_visible(self._visible(column))
                line.set_label(label if self._visible(column) else "_" + label)
                if not self.progressive:
                    line.set_data(result.time, result[column])
                if self._visible(column):
                    data = result[column]
                    low, high = min(low, float(np.min(data))), max(high, float(np.max(data)))
            if cap is not None:
                high = min(high, cap)
            if any(column == "fishing_input.u" for column, _ in plot.columns):
                low, high = min(low, 0.0), max(high, 1.0)
            pad = 0.08 * (high - low) if high > low else max(abs(high), 1.0) * 0.1
            ax.set_ylim(low - pad, high + pad)
            shown = tuple(self._visible(column) for column, _ in plot.columns)
            if getattr(ax, "_explore_shown", None) != shown:  # a legend costs a few ms
                ax.legend(loc="upper right", fontsize=7)
                ax._explore_shown = shown
        self.axes[0].set_xlim(model.experiment.start_time, model.experiment.stop_time)
        self.show(min(max(self.t, model.experiment.start_time), float(result.time[-1])))

    def show(self, t: float) -> list:
        """Move the drawing and the cursors to time ``t``; return the changed artists."""
        self.t = t
        result = self.model.result
        changed = list(self.drawing.show(t))
        for cursor in self.cursors:
            cursor.set_xdata([t, t])
            changed.append(cursor)
        if self.progressive and result is not None:
            n = int(np.searchsorted(result.time, t, side="right"))
            for column, line in self.lines.items():
                line.set_data(result.time[:n], result[column][:n])
                changed.append(line)
        return changed

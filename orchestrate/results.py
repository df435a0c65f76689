"""Simulation results: arrays by ``instance.variable``, export and import.

CSV files have a ``time`` column then one column per ``instance.variable``,
numbers only (booleans as 0/1), so that pandas and ``fmpy.util.read_csv`` read
them, and fmpy can use one as an ``--input-file``.  Units and run information
go to a JSON file beside the CSV (``result.csv`` -> ``result.json``).
"""

from __future__ import annotations

import html
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .extras import require_extra
from .files import atomic_path

#: How many rows of the data the notebook view shows at each end of the run.
HTML_PREVIEW_ROWS = 3

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


@dataclass
class Result:
    """The recorded trajectories of one run.

    Attributes
    ----------
    time : ndarray
        Recorded communication times.
    columns : list of str
        ``instance.variable`` names, one per column of ``values``.
    values : ndarray
        Shape (len(time), len(columns)).
    units : dict
        Unit of each column (absent when the FMU states none).
    status : str
        ``"completed"``, or ``"terminated"`` when an FMU ended the run early.
    message : str
        Why the run ended early (the FMU's own words), else empty.
    info : dict
        Run information: algorithm, step size, FMU step counts, wall time.
    """

    time: np.ndarray
    columns: list[str]
    values: np.ndarray
    units: dict[str, str] = field(default_factory=dict)
    status: str = "completed"
    message: str = ""
    info: dict[str, object] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "time":
            return self.time
        try:
            return self.values[:, self.columns.index(name)]
        except ValueError:
            raise KeyError(f"no column {name!r} in the result; columns: "
                           f"{', '.join(self.columns)}") from None

    def __contains__(self, name: str) -> bool:
        return name == "time" or name in self.columns

    def to_pandas(self) -> pd.DataFrame:
        """The result as a pandas DataFrame indexed by time; units in ``df.attrs['units']``."""
        require_extra("plot", "Result.to_pandas")
        import pandas as pd

        frame = pd.DataFrame(self.values, columns=self.columns, index=pd.Index(self.time, name="time"))
        frame.attrs["units"] = dict(self.units)
        return frame

    def to_csv(self, path: str | Path) -> Path:
        """Write the CSV (and its JSON sidecar) atomically; return the CSV path."""
        path = Path(path)
        header = ",".join(["time", *self.columns])
        table = np.column_stack([self.time, self.values]) if len(self.columns) else self.time[:, None]
        with atomic_path(path) as tmp:
            np.savetxt(tmp, table, delimiter=",", header=header, comments="", fmt="%.17g")
        with atomic_path(path.with_suffix(".json")) as tmp:
            tmp.write_text(json.dumps({
                "columns": ["time", *self.columns],
                "units": {"time": self.info.get("time_unit", "s"), **self.units},
                "status": self.status, "message": self.message, "info": self.info,
            }, indent=2, default=str))
        return path

    @classmethod
    def read_csv(cls, path: str | Path) -> "Result":
        """Read a CSV written by :meth:`to_csv` (the JSON sidecar is optional)."""
        path = Path(path)
        with open(path, encoding="utf-8") as handle:
            columns = handle.readline().strip().split(",")
        table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        meta = {}
        sidecar = path.with_suffix(".json")
        if sidecar.exists():
            meta = json.loads(sidecar.read_text())
        units = {k: v for k, v in meta.get("units", {}).items() if k != "time"}
        return cls(table[:, 0], columns[1:], table[:, 1:], units, meta.get("status", "completed"),
                   meta.get("message", ""), meta.get("info", {}))

    def _repr_html_(self) -> str:
        """The result in a notebook: status, time range, each variable with its unit and range, the first and last rows."""
        return result_html(self)

    def label(self, name: str) -> str:
        """Axis label of a column: ``name [unit]``."""
        unit = self.units.get(name)
        return f"{name} [{unit}]" if unit else name

    def plot(self, variables: list[str] | None = None, ax: Axes | None = None,
             colors: dict[str, str] | None = None) -> Figure:
        """Plot columns over time (all by default); return the matplotlib Figure.

        ``colors`` maps full or variable names to colours (e.g.
        :data:`orchestrate.course.studies.colors.COLORS`); the other columns take the
        colours of matplotlib's cycle in turn (:func:`orchestrate.plotting.signal_colors`).
        """
        require_extra("plot", "Result.plot")
        import matplotlib.pyplot as plt

        from .plotting import signal_colors

        variables = variables or self.columns
        line_colors = signal_colors(variables, colors)
        if ax is None:
            fig, ax = plt.subplots(figsize=(8, 4.5))
        else:
            fig = ax.figure
        for name in variables:
            ax.plot(self.time, self[name], label=self.label(name), color=line_colors[name])
        ax.set_xlabel(f"time [{self.info.get('time_unit', 's')}]")
        ax.grid(True, alpha=0.3)
        ax.legend()
        return fig


def _number(value: float) -> str:
    return f"{value:.6g}"


def _table(header: list[str], rows: list[list[str]]) -> str:
    head = "".join(f"<th>{html.escape(cell)}</th>" for cell in header)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(cell)}</td>" for cell in row) + "</tr>"
                   for row in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def result_html(result: Result) -> str:
    """HTML of a result for a notebook: what :meth:`Result._repr_html_` shows.

    A heading line (status, why an FMU ended the run, time range [time unit],
    number of samples, algorithm), one row per variable (unit, first, last,
    minimum and maximum value) and the first and last
    :data:`HTML_PREVIEW_ROWS` rows of the data.
    """
    time_unit = str(result.info.get("time_unit", "s"))
    if len(result.time):
        span = f"t = {_number(result.time[0])} … {_number(result.time[-1])} {time_unit}"
    else:
        span = "no samples"
    heading = f"Result: {result.status}, {span}, {len(result.time)} samples"
    if result.info.get("algorithm"):
        heading += f", {result.info['algorithm']}"
    parts = [f"<p><strong>{html.escape(heading)}</strong></p>"]
    if result.message:
        parts.append(f"<p>{html.escape(result.message)}</p>")
    variables = []
    for index, name in enumerate(result.columns):
        column = result.values[:, index] if len(result.time) else np.array([])
        numbers = ([_number(column[0]), _number(column[-1]), _number(np.nanmin(column)),
                    _number(np.nanmax(column))] if column.size else ["", "", "", ""])
        variables.append([name, result.units.get(name, ""), *numbers])
    parts.append(_table(["variable", "unit", "first", "last", "min", "max"], variables))
    if len(result.time):
        n = len(result.time)
        shown = (list(range(n)) if n <= 2 * HTML_PREVIEW_ROWS
                 else [*range(HTML_PREVIEW_ROWS), *range(n - HTML_PREVIEW_ROWS, n)])
        rows = []
        for position, row in enumerate(shown):
            if position == HTML_PREVIEW_ROWS and len(shown) < n:
                rows.append(["…"] * (len(result.columns) + 1))
            rows.append([_number(result.time[row]),
                         *(_number(v) for v in result.values[row])])
        header = [f"time [{time_unit}]", *(result.label(name) for name in result.columns)]
        parts.append(_table(header, rows))
    return "<div class=\"orchestrate-result\">" + "".join(parts) + "</div>"

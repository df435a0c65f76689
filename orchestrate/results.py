"""Simulation results: arrays by ``instance.variable``, export and import.

CSV files have a ``time`` column then one column per ``instance.variable``,
numbers only (booleans as 0/1), so that pandas and ``fmpy.util.read_csv`` read
them, and fmpy can use one as an ``--input-file``.  Units and run information
go to a JSON file beside the CSV (``result.csv`` -> ``result.json``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .extras import require_extra
from .files import atomic_path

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

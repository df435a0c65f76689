"""A sweep's output folder: durable per-run rows, resumable, tables assembled atomically.

::

    DIR/sweep.json                 what is swept: base case, axes, metrics, every run's
                                   parameters, FMU GUIDs (written before the first run)
    DIR/runs/run_000012.json       one finished run (its table row and wall time),
                                   written atomically as soon as the run ends
    DIR/trajectories/run_000012.csv   full trajectory (optional; with a .json sidecar)
    DIR/results.csv, results.parquet  one row per run, written atomically at the end

A sweep started again on the same DIR with the same definition skips every run
that has a file in ``runs/`` (except runs lost with a worker, status ``lost``);
another definition is refused, so rows of two different sweeps never mix.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import OrchestrateError
from ..files import atomic_path
from .runs import Record, Run

if TYPE_CHECKING:
    import pandas as pd

    from ..results import Result


DEFINITION = "sweep.json"
TABLE_CSV = "results.csv"
TABLE_PARQUET = "results.parquet"


class SweepError(OrchestrateError):
    """A sweep that cannot start (bad definition, unreachable scheduler); nothing was run."""


class SweepDirectoryError(SweepError):
    """The output folder holds something this sweep must not overwrite."""


def _canonical(data) -> object:
    return json.loads(json.dumps(data, default=str))


def row_misfit(row: dict, run: Run, metric_columns: list[str]) -> str:
    """What makes a stored row unfit to be run ``run``'s row ("" when it fits).

    Parameters
    ----------
    row : dict
        The row read back from a run file.
    run : Run
        The run it claims to be.
    metric_columns : list of str
        Columns that must hold a number (or NaN).
    """
    for name, value in run.parameters.items():
        if name not in row:
            return f"has no value of {name}"
        if row[name] != value:
            return f"has {name} = {row[name]!r} where the sweep sets {value!r}"
    for column in (*metric_columns, "end_time"):
        value = row.get(column)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return f"has {column} = {value!r}, not a number"
    for column in ("status", "message"):
        if not isinstance(row.get(column), str):
            return f"has no text in {column}"
    return ""


class SweepStore:
    """The files of one sweep in ``root``."""

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        self.runs_dir = self.root / "runs"
        self.trajectories_dir = self.root / "trajectories"

    def run_file(self, index: int) -> Path:
        return self.runs_dir / f"run_{index:06d}.json"

    def check(self, definition: dict) -> None:
        """Refuse a folder that holds another sweep or other files (nothing is written)."""
        if self.root.exists() and not self.root.is_dir():
            raise SweepDirectoryError(f"output {self.root} is a file: give a folder with -o DIR")
        existing = self.root / DEFINITION
        if existing.exists():
            try:
                stored = json.loads(existing.read_text())
            except (OSError, ValueError) as error:
                raise SweepDirectoryError(f"{existing} cannot be read ({error}): remove it or "
                                          "choose another folder") from None
            if stored != _canonical(definition):
                raise SweepDirectoryError(
                    f"{self.root} holds a different sweep (its {DEFINITION} differs): choose "
                    "another folder, or remove it to start over")
        elif self.root.is_dir() and any(p for p in self.root.iterdir() if p.name != "figures"):
            raise SweepDirectoryError(f"{self.root} is not empty and holds no {DEFINITION}: "
                                      "choose an empty or new folder")

    def begin(self, definition: dict) -> None:
        """Create the folder and write the definition (once)."""
        self.runs_dir.mkdir(parents=True, exist_ok=True)
        target = self.root / DEFINITION
        if not target.exists():
            with atomic_path(target) as tmp:
                tmp.write_text(json.dumps(_canonical(definition), indent=1))

    def finished(self) -> dict[int, Record]:
        """Records of the runs already finished, by index (unreadable files are ignored)."""
        done = {}
        if not self.runs_dir.is_dir():
            return done
        for path in self.runs_dir.glob("run_*.json"):
            try:
                stored = json.loads(path.read_text())
                record = Record(stored["row"], stored["wall_time_s"], pid=stored["pid"])
                done[int(record.index)] = record
            except (OSError, ValueError, KeyError, TypeError):
                continue
        return done

    def kept_rows(self, runs: list[Run], metric_columns: list[str]) -> tuple[dict[int, dict], list[str]]:
        """Rows of the finished runs a resumed sweep keeps, by index, and why others are redone.

        A lost run is redone; so is a run whose file does not fit the sweep (edited
        or written by another version: other parameters, a metric that is not a
        number, columns missing), each such file named in the notes returned.

        Parameters
        ----------
        runs : list of Run
            The runs of the sweep; records of other indices are ignored.
        metric_columns : list of str
            Columns whose values must be numbers (NaN allowed).
        """
        by_index = {run.index: run for run in runs}
        kept, notes = {}, []
        for index, record in sorted(self.finished().items()):
            run = by_index.get(index)
            if run is None or record.row.get("status") == "lost":
                continue
            problem = row_misfit(record.row, run, metric_columns)
            if problem:
                notes.append(f"{self.run_file(index)} {problem}: run {index} is done again")
                continue
            kept[index] = record.row
        return kept, notes

    def write_trajectory(self, index: int, result: Result) -> Path:
        """Write run ``index``'s trajectory (a :class:`~orchestrate.results.Result`) as CSV."""
        self.trajectories_dir.mkdir(parents=True, exist_ok=True)
        return result.to_csv(self.trajectories_dir / f"run_{index:06d}.csv")

    def write_run(self, record: Record) -> None:
        """Write one finished run durably (atomic rename): its row, wall time and process."""
        with atomic_path(self.run_file(record.index)) as tmp:
            tmp.write_text(json.dumps(record.stored(), allow_nan=True))

    def write_tables(self, frame: pd.DataFrame) -> tuple[Path, Path]:
        """Write the results table as CSV and Parquet, each atomically."""
        csv_path, parquet_path = self.root / TABLE_CSV, self.root / TABLE_PARQUET
        with atomic_path(parquet_path) as tmp:
            frame.to_parquet(tmp, index=False)
        with atomic_path(csv_path) as tmp:
            frame.to_csv(tmp, index=False)
        return csv_path, parquet_path

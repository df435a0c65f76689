"""The runs of a sweep and what one run does, wherever it runs.

A :class:`Run` is an index and the parameter values it sets; a :class:`Job` is
what every run of a sweep shares (the base case, the metrics, the variables to
record), small and picklable.  A :class:`RunExecutor` executes a job's runs
where it is called, in the sweep's process or a Dask worker, the base system
checked once, and returns each run's :class:`Record`:
the row of the results table, the wall time and, when trajectories are kept,
the run's :class:`~orchestrate.results.Result`.  A run never raises: a failure
is a row with ``status`` ``failed`` and the error in ``message``.
"""

from __future__ import annotations

import copy
import math
import os
import time
from dataclasses import dataclass, replace
from pathlib import Path

from ..case import Case
from ..execution import Execution
from ..results import Result
from ..structure import CheckedSystem
from .pool import process_pool


@dataclass(frozen=True)
class Run:
    """One run of a sweep: its index and the parameter values it sets."""

    index: int
    parameters: dict


@dataclass(frozen=True)
class Job:
    """What every run of a sweep needs; the part of a sweep shipped to the workers.

    Attributes
    ----------
    base : Case
        The case every run starts from.
    metrics : list of Metric
        The reducers of each run's trajectory (see :mod:`.metrics`).
    variables : list of str or None
        ``instance.variable`` each run records (None: every output).
    keep_trajectory : bool
        Whether a run's record keeps its :class:`~orchestrate.results.Result`.
    """

    base: Case
    metrics: list
    variables: list | None
    keep_trajectory: bool

    def with_fmu_paths(self, paths: dict[str, Path]) -> "Job":
        """This job with the base system's FMU files at ``paths`` (instance name -> file)."""
        system = copy.deepcopy(self.base.system)
        for instance, path in paths.items():
            system.instances[instance].path = path
        return replace(self, base=self.base.replace(system=system))


@dataclass
class Record:
    """What one run gives back: its row of the results table and how it ran.

    Attributes
    ----------
    row : dict
        Column -> JSON-able value: ``run``, the parameters, the metrics, ``status``,
        ``end_time`` [time unit of the models] and ``message``.
    wall_time_s : float
        How long the run took [s] (NaN for a run that was lost).
    result : Result or None
        The run's trajectory when the sweep keeps them, otherwise None.
    pid : int or None
        The process that ran it (None for a run that was lost).
    """

    row: dict
    wall_time_s: float
    result: Result | None = None
    pid: int | None = None

    @property
    def index(self) -> int:
        """The run's index."""
        return self.row["run"]

    def stored(self) -> dict:
        """The JSON-able record a sweep's store keeps (``runs/run_NNNNNN.json``): all but the result."""
        return {"row": self.row, "wall_time_s": self.wall_time_s, "pid": self.pid}


def one_line(text: str) -> str:
    """``text`` on one line (its non-empty lines joined with ' | ')."""
    return " | ".join(line.strip() for line in str(text).splitlines() if line.strip())


def empty_row(job: Job, run: Run) -> dict:
    """Run ``run``'s row before it is executed: its index, parameters and NaN metrics."""
    return {"run": run.index, **run.parameters, **{m.column: math.nan for m in job.metrics}}


def clean_value(value: object) -> object:
    """A JSON-able scalar (numpy scalars to Python; NaN kept)."""
    if hasattr(value, "item"):
        value = value.item()
    if isinstance(value, float) and math.isnan(value):
        return math.nan
    return value


def _clean_row(row: dict) -> dict:
    """``row`` with JSON-able values (see :func:`clean_value`)."""
    return {k: clean_value(v) for k, v in row.items()}


def lost_record(run: Run, job: Job, reason: str) -> Record:
    """The record of a run whose worker died (or was cancelled): status ``lost``, retried on resume."""
    row = {**empty_row(job, run), "status": "lost", "end_time": math.nan,
           "message": one_line(reason)}
    return Record(_clean_row(row), math.nan)


class RunExecutor:
    """Executes the runs of one job in this process, its base system checked once.

    Each run then checks only the start values it sets
    (:meth:`orchestrate.structure.CheckedSystem.with_values`) and takes its FMU
    instances from the process's :class:`~.pool.SlavePool`.

    Parameters
    ----------
    job : Job
        What the runs share.
    base : CheckedSystem, optional
        ``job.base.system`` checked in this process already; None: it is checked
        at the first run (a base that has problems here fails every run, each
        record saying why).
    """

    def __init__(self, job: Job, base: CheckedSystem | None = None) -> None:
        self.job = job
        self.base = base

    def __call__(self, run: Run) -> Record:
        """Execute ``run`` (never raises: a failure is a record of status ``failed``)."""
        job = self.job
        began = time.perf_counter()
        row = empty_row(job, run)
        result = None
        try:
            if self.base is None:
                self.base = job.base.system.check()
            execution = Execution(self.base.with_values(run.parameters), job.base.experiment,
                                  variables=job.variables, progress=False,
                                  slave_pool=process_pool(), inputs=job.base.inputs)
            result = execution.run()
            status, message = result.status, one_line(result.message)
            errors = []
            for metric in job.metrics:
                try:
                    row[metric.column] = metric.evaluate(result)
                except Exception as error:  # a metric that cannot be computed for this run
                    errors.append(f"{metric.column}: {error}")
            if errors:
                status, message = "failed", one_line("; ".join(errors))
            end_time = float(result.info.get("end_time",
                                             result.time[-1] if len(result.time) else math.nan))
        except Exception as error:  # recorded in the table; the sweep goes on
            partial = getattr(error, "result", None)
            status, message = "failed", one_line(f"{type(error).__name__}: {error}")
            end_time = float(partial.time[-1]) if partial is not None and len(partial.time) else math.nan
            result = partial
        row.update(status=status, end_time=end_time, message=message)
        return Record(_clean_row(row), time.perf_counter() - began,
                      result if job.keep_trajectory else None, os.getpid())


def execute_run(job: Job, run: Run, base: CheckedSystem | None = None) -> Record:
    """Execute one run where this is called (a worker process or here); never raises.

    Parameters
    ----------
    job : Job
        What the sweep's runs share.
    run : Run
        The run to execute.
    base : CheckedSystem, optional
        ``job.base.system`` checked already (None: checked for this run); to
        execute many runs, keep one :class:`RunExecutor`.

    Returns
    -------
    Record
        The run's row (``status`` ``failed`` and the error in ``message`` if it failed).
    """
    return RunExecutor(job, base)(run)

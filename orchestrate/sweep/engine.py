"""The sweep engine: a base case, runs, one task per run, rows in a durable table.

    sweep = Sweep(base, axes=["car.k=8000:40000:5"], metrics=["rms:car.a"])
    outcome = run_sweep(sweep, "out/", scheduler="local")     # or "serial", "tcp://host:port"
    outcome.table                                             # pandas DataFrame, one row per run

A *base case* is a System plus its experiment (start, stop, step, algorithm,
output interval); it can come from a scenario case, an SSP file or code.  Each
run sets its parameters on a copy of the base system, runs it with the
process's :class:`~orchestrate.sweep.pool.SlavePool` (FMUs extracted once per
process, instances reused with fmi2Reset) and reduces the trajectory to the
metrics.  A run that fails is a row with ``status`` ``failed`` and its error in
``message``; the sweep goes on.  Rows do not depend on where a run ran: a
serial sweep and a Dask sweep give identical tables.  Runs go to Dask through
:mod:`.cluster`; ``--serial`` runs them here, stopping between steps on Ctrl-C
(:mod:`orchestrate.interrupts`).
"""

from __future__ import annotations

import copy
import math
import os
import sys
import time
from contextlib import nullcontext
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from ..errors import OrchestrateError
from ..algorithms import make_algorithm
from ..execution import Execution
from ..experiment import Experiment, HoldsExperiment
from ..fmu import FMUFile
from ..inputs import InputSource, bind_inputs, read_table
from ..interrupts import Interrupts, defer_interrupts
from ..parameter_sets import resolve_parameters
from ..references import UnknownReferenceError, find_instance, find_variable, split_reference
from ..structure import System
from .metrics import as_metric
from .params import (Axis, ParameterError, as_axis, check_axes, check_size, grid, grid_size,
                     random_sample)
from .pool import process_pool
from .store import SweepError, SweepStore, clean_value

if TYPE_CHECKING:
    import pandas as pd

#: Run-level columns after the parameters and metrics.
STATUS_COLUMNS = ("status", "end_time", "message")


@dataclass(init=False)
class BaseCase(HoldsExperiment):
    """A system and its experiment: what every run of a sweep starts from.

    Parameters
    ----------
    system : System
        What every run simulates (each run sets its parameters on a copy).
    stop_time, step_size, start_time, algorithm, output_interval, algorithm_options : optional
        The experiment as keywords, a convenience that builds ``experiment``.
    name : str
        Name of the case.
    inputs : optional
        Inputs from a table for every run (see :mod:`orchestrate.inputs`), or None.
    experiment : Experiment, optional
        The experiment in one value (instead of the keywords).
    """

    system: System
    experiment: Experiment
    name: str
    inputs: InputSource | None

    def __init__(self, system: System, stop_time: float | None = None,
                 step_size: float | None = None, start_time: float | None = None,
                 algorithm: str = "jacobi", output_interval: float | None = None,
                 algorithm_options: dict | None = None, name: str = "case",
                 inputs: InputSource | None = None, experiment: Experiment | None = None) -> None:
        self.system, self.name, self.inputs = system, name, inputs
        self.experiment = experiment if experiment is not None else Experiment(
            start_time, stop_time, step_size, algorithm, algorithm_options or {}, output_interval)

    @classmethod
    def from_case(cls, case) -> "BaseCase":
        """A base case from a scenario case (or any object with ``system`` and ``experiment``)."""
        return cls(case.system, name=case.name, inputs=case.inputs, experiment=case.experiment)

    @classmethod
    def from_ssp(cls, path: str | Path) -> "BaseCase":
        """A base case from an SSP file (needs :mod:`orchestrate.ssp`)."""
        try:
            from ..ssp import load_ssp
        except ImportError:
            raise SweepError("SSP files need orchestrate.ssp, which this installation does "
                             "not have yet") from None
        system, info = load_ssp(path)
        return cls(system, name=Path(path).stem, experiment=info.experiment)

    def describe(self) -> dict:
        """JSON-able description (also fingerprints the FMU builds by GUID)."""
        instances = {}
        for name, spec in self.system.instances.items():
            fmu = FMUFile.open(spec.path)
            # the file name and GUID, not the folder: an SSP file unpacks to a new temporary
            # folder each time it is loaded, and a resumed sweep must still match
            instances[name] = {"fmu": Path(spec.path).name, "guid": fmu.description.guid,
                               "parameter_set": spec.parameter_set,
                               "parameters": {k: clean_value(v) for k, v in spec.parameters.items()}}
        return {"name": self.name, "instances": instances,
                "connections": [[c.source, c.sink] for c in self.system.connections],
                "start_time": self.start_time, "stop_time": self.stop_time,
                "step_size": self.step_size, "algorithm": str(self.algorithm),
                "output_interval": self.output_interval,
                "algorithm_options": dict(self.algorithm_options),
                **({} if self.inputs is None else {"inputs": read_table(self.inputs).fingerprint()})}


@dataclass(frozen=True)
class Run:
    """One run of a sweep: its index and the parameter values it sets."""

    index: int
    parameters: dict


@dataclass
class Sweep:
    """What to sweep: a base case, parameter axes, metrics and a plan.

    Parameters
    ----------
    base : BaseCase
        The case every run starts from.
    axes : list of Axis or str
        Swept parameters (``"car.k=8000:40000:5"``, see :mod:`.params`).
    metrics : list of Metric or str
        Reducers (``"rms:car.a"``, see :mod:`.metrics`).
    samples : int, optional
        Random sample of this many runs instead of the grid.
    seed : int
        Seed of the random sample.
    sampling : str
        ``uniform`` (independent draws) or ``lhs`` (Latin hypercube), for ``samples``.
    trajectories : bool or list of str
        Keep each run's full trajectory (every output, or the listed variables).
    points : list of dict, optional
        Explicit runs (``{"model.v1": 0.1, "model.v2": 0.0}``, all with
        the same keys) instead of a grid or sample of ``axes``.
    """

    base: BaseCase
    axes: list = field(default_factory=list)
    metrics: list = field(default_factory=list)
    samples: int | None = None
    seed: int = 0
    sampling: str = "uniform"
    trajectories: bool | list = False
    points: list | None = None

    def __post_init__(self) -> None:
        if self.points is not None:
            if self.axes or self.samples is not None:
                raise SweepError("give either points or axes (and samples), not both")
            keys = list(self.points[0]) if self.points else []
            if any(list(p) != keys for p in self.points):
                raise SweepError("every point must set the same parameters, in the same order")
            self.axes = [Axis(k, values=tuple(p[k] for p in self.points)) for k in keys]
        self.axes = [as_axis(a) for a in self.axes]
        self.metrics = [as_metric(m) for m in self.metrics]
        self._runs: list[Run] | None = None

    # -- checking ----------------------------------------------------------------
    def check(self) -> list[Run]:
        """Check everything against the FMUs and return the runs; raise SweepError."""
        if self._runs is not None:
            return self._runs
        self._check_base()
        self._check_experiment()
        points = self._points()
        self._check_outputs()
        self._runs = [Run(i, p) for i, p in enumerate(points)]
        return self._runs

    def _check_base(self) -> None:
        """Refuse a base system with problems, or inputs it cannot take."""
        system = self.base.system
        try:
            problems = system.validate()
        except OrchestrateError as error:
            raise SweepError(str(error)) from None
        if problems:
            raise SweepError("the base case has problems: " + "; ".join(str(p) for p in problems))
        if self.base.inputs is not None:
            try:
                bind_inputs(self.base.inputs, system, system.load())
            except OrchestrateError as error:
                raise SweepError(f"--input-file: {error}") from None

    def _points(self) -> list[dict]:
        """The parameter values of every run: the explicit points, a random sample or the grid."""
        try:
            if self.samples is not None:
                check_size(self.samples, "random sample")
            elif self.points is None:
                check_size(grid_size(self.axes), "grid")
            infos = check_axes(self.axes, self.base.system)
            if self.points is not None:
                points = [{a.reference: v for a, v in zip(self.axes, values)}
                          for values in zip(*(grid([a], infos) for a in self.axes))]
                return [{k: v for d in p.values() for k, v in d.items()} for p in points]
            if self.samples is not None:
                return random_sample(self.axes, infos, self.samples, self.seed, self.sampling)
            return grid(self.axes, infos)
        except ParameterError as error:
            raise SweepError(str(error)) from None

    def _check_outputs(self) -> None:
        """Refuse a metric column used twice, or a metric or trajectory variable no run records."""
        seen = {a.reference for a in self.axes} | {"run", *STATUS_COLUMNS}
        for metric in self.metrics:
            if metric.column in seen:
                raise SweepError(f"metric column {metric.column!r} is used twice: name one, "
                                 f"e.g. other={metric.text}")
            seen.add(metric.column)
            self._check_variable(metric.variable, f"metric {metric.text!r}")
        if isinstance(self.trajectories, (list, tuple)):
            for ref in self.trajectories:
                self._check_variable(ref, "trajectory variable")

    def _check_experiment(self) -> None:
        """Refuse a stop time, step size or algorithm no run could use (as Execution would)."""
        base = self.base
        try:
            fmus = base.system.check().fmus
            experiment = base.experiment.with_defaults(fmus)
            make_algorithm(experiment.algorithm, experiment.step_size,
                           **experiment.algorithm_options)
        except (OrchestrateError, TypeError) as error:
            raise SweepError(f"experiment of {base.name}: {error}") from None

    def _check_variable(self, ref: str, what: str) -> None:
        instance, name = split_reference(ref)
        system = self.base.system
        try:
            find_instance(instance, system.instances)
            info = find_variable(FMUFile.open(system.instances[instance].path), name, "output")
        except UnknownReferenceError as error:
            raise SweepError(f"{what}: {error}") from None
        if info.type == "String":
            raise SweepError(f"{what}: {ref} is a String and cannot be reduced or recorded")

    @property
    def runs(self) -> list[Run]:
        return self.check()

    def columns(self) -> list[str]:
        """Columns of the results table, in order."""
        return ["run", *(a.reference for a in self.axes), *(m.column for m in self.metrics),
                *STATUS_COLUMNS]

    def recorded_variables(self) -> list[str] | None:
        """Variables every run records (None: every output)."""
        if self.trajectories is True:
            return None
        wanted = [m.variable for m in self.metrics]
        if isinstance(self.trajectories, (list, tuple)):
            wanted += list(self.trajectories)
        return list(dict.fromkeys(wanted))

    def definition(self) -> dict:
        """JSON-able definition, stored in ``sweep.json`` and compared on resume."""
        return {"base": self.base.describe(), "axes": [a.describe() for a in self.axes],
                "metrics": [{"column": m.column, "metric": m.text} for m in self.metrics],
                "samples": self.samples, "seed": self.seed if self.samples else None,
                "sampling": ("points" if self.points is not None else
                             self.sampling if self.samples else "grid"),
                "trajectories": self.trajectories,
                "runs": [{k: clean_value(v) for k, v in r.parameters.items()} for r in self.runs]}

    def job(self) -> "Job":
        """What a worker needs to execute runs (small and picklable)."""
        return Job(self.base, self.metrics, self.recorded_variables(), bool(self.trajectories))

    def remote_job(self) -> "Job":
        """The job for workers that see none of this machine's files or packages.

        Parameter sets are resolved here into explicit values (read from the FMUs'
        ``resources/<set>.ssv``), so a worker reads no parameter set files.
        """
        base = copy.deepcopy(self.base)
        for spec in base.system.instances.values():
            if spec.parameter_set:
                fmu = FMUFile.open(spec.path)
                spec.parameters = resolve_parameters(fmu, spec.parameter_set, spec.parameters)
                spec.parameter_set = None
        return replace(self.job(), base=base)


@dataclass(frozen=True)
class Job:
    """The part of a sweep shipped to the workers."""

    base: BaseCase
    metrics: list
    variables: list | None
    keep_trajectory: bool


def one_line(text: str) -> str:
    """``text`` on one line (its non-empty lines joined with ' | ')."""
    return " | ".join(line.strip() for line in str(text).splitlines() if line.strip())


def execute_run(job: Job, run: Run, fmu_paths: dict[str, Path] | None = None) -> dict:
    """Execute one run where this is called (a worker process or here); never raises.

    ``fmu_paths`` (instance name -> file) replaces the base system's FMU paths.
    Returns ``{"row": {...}, "wall_time_s": float, "result": Result or None}``.
    """
    began = time.perf_counter()
    row = _empty_row(job, run)
    result = None
    try:
        system = copy.deepcopy(job.base.system)
        for instance, path in (fmu_paths or {}).items():
            system.instances[instance].path = path
        for reference, value in run.parameters.items():
            system.set(reference, value)
        base = job.base
        execution = Execution(system.check(), base.experiment, variables=job.variables,
                              progress=False, slave_pool=process_pool(), inputs=base.inputs)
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
        end_time = float(result.info.get("end_time", result.time[-1] if len(result.time) else math.nan))
    except Exception as error:  # recorded in the table; the sweep goes on
        partial = getattr(error, "result", None)
        status, message = "failed", one_line(f"{type(error).__name__}: {error}")
        end_time = float(partial.time[-1]) if partial is not None and len(partial.time) else math.nan
        result = partial
    row.update(status=status, end_time=end_time, message=message)
    return {"row": _clean_row(row), "wall_time_s": time.perf_counter() - began,
            "pid": os.getpid(), "result": result if job.keep_trajectory else None}


def _empty_row(job: Job, run: Run) -> dict:
    """Run ``run``'s row before it is executed: its index, parameters and NaN metrics."""
    return {"run": run.index, **run.parameters, **{m.column: math.nan for m in job.metrics}}


def _clean_row(row: dict) -> dict:
    """``row`` with JSON-able values (see :func:`.store.clean_value`)."""
    return {k: clean_value(v) for k, v in row.items()}


def lost_record(run: Run, job: Job, reason: str) -> dict:
    """The record of a run whose worker died (or was cancelled): status ``lost``, retried on resume."""
    row = {**_empty_row(job, run), "status": "lost", "end_time": math.nan,
           "message": one_line(reason)}
    return {"row": _clean_row(row), "wall_time_s": math.nan, "pid": None, "result": None}


# -- executors ------------------------------------------------------------------------
def _serial(job: Job, runs: list[Run], interrupts: Interrupts):
    for run in runs:
        interrupts.check()
        yield execute_run(job, run)


@dataclass
class SweepOutcome:
    """What :func:`run_sweep` did."""

    table: object
    executed: int
    skipped: int
    failed: int
    lost: int
    wall_time_s: float
    csv: Path | None = None
    parquet: Path | None = None
    run_wall_times: list = field(default_factory=list)
    #: Why the sweep stopped early (empty when every run was executed).
    message: str = ""


def _progress_bar(total: int, enabled: bool | None):
    from tqdm import tqdm

    enabled = sys.stderr.isatty() if enabled is None else enabled
    return tqdm(total=total, desc="sweep", unit="run", disable=not enabled, leave=False)


def assemble(sweep: Sweep, rows: dict[int, dict]) -> pd.DataFrame:
    """The results table (pandas DataFrame) from rows by run index."""
    import pandas as pd

    columns = sweep.columns()
    frame = pd.DataFrame([rows[i] for i in sorted(rows)], columns=columns)
    for column in ("status", "message"):
        frame[column] = frame[column].astype(str)
    return frame


def run_sweep(sweep: Sweep, out_dir: str | Path | None = None, scheduler=None, workers: int = 2,
              progress: bool | None = None, timeout: float = 5.0,
              on_record: Callable[[dict], None] | None = None,
              worker_timeout: float = 60.0) -> SweepOutcome:
    """Run a sweep and return its table; with ``out_dir``, durably and resumably.

    Parameters
    ----------
    sweep : Sweep
        What to run.
    out_dir : path, optional
        Folder for ``sweep.json``, ``runs/``, ``results.csv``, ``results.parquet``
        (and ``trajectories/``).  A folder holding the same sweep is resumed.
    scheduler : None, "local", "serial", str or distributed.Client
        None or ``"local"``: a LocalCluster of ``workers`` processes on this machine;
        ``"serial"``: in this process; an address (``tcp://host:port``): that Dask
        cluster; a Client: use it as is.
    workers : int
        Worker processes of the local cluster.
    progress : bool, optional
        Progress bar over finished runs (None: only when stderr is a terminal).
    timeout : float
        Seconds to wait for a remote scheduler and its first worker.
    on_record : callable, optional
        Called with each finished run's record (``{"row", "wall_time_s", ...}``).
    worker_timeout : float
        Seconds a Dask cluster may have no worker before the sweep gives up; the
        runs not done are then ``lost`` (redone on resume), see ``outcome.message``.

    Raises
    ------
    SweepError
        Bad definition, a folder holding another sweep, unreachable scheduler,
        workers lacking what the runs need: raised before anything is written or run.
    KeyboardInterrupt
        Ctrl-C: raised between runs (between steps inside a serial run); the
        finished runs are kept and the others are redone on resume.
    """
    began = time.perf_counter()
    runs = sweep.check()
    store = SweepStore(out_dir) if out_dir is not None else None
    definition = sweep.definition() if store is not None else None
    if store is not None:
        store.check(definition)
    rows = store.kept_rows(len(runs)) if store is not None else {}
    skipped = len(rows)
    todo = [r for r in runs if r.index not in rows]
    wall_times: list = []
    notes: list[str] = []
    with defer_interrupts() as interrupts, _executor(scheduler if todo else "serial", workers,
                                                    timeout) as client:
        if store is not None:
            store.begin(definition)
        records = _records(sweep, todo, client, interrupts, worker_timeout, notes)
        with _progress_bar(len(todo), progress) as bar:
            for record in records:
                _keep(record, store, rows)
                wall_times.append(record["wall_time_s"])
                bar.update(1)
                if on_record is not None:
                    on_record(record)
    return _outcome(sweep, rows, store, skipped, wall_times, notes, time.perf_counter() - began)


def _executor(scheduler, workers: int, timeout: float):
    """A context giving the Dask client the runs go to, or None to run them here.

    ``scheduler`` ``"serial"``: None; otherwise :func:`.cluster.dask_client`
    (workers checked; what it opened is closed on leaving).
    """
    if scheduler == "serial":
        return nullcontext(None)
    from .cluster import dask_client

    return dask_client(scheduler, workers, timeout)


def _records(sweep: Sweep, todo: list[Run], client, interrupts: Interrupts, worker_timeout: float,
             notes: list[str]):
    """The records of the runs ``todo`` as they finish, here (``client`` None) or on Dask."""
    if client is None:
        return _serial(sweep.job(), todo, interrupts)
    from .cluster import execute_on_cluster

    return execute_on_cluster(sweep.remote_job(), todo, client, interrupts, worker_timeout, notes)


def _keep(record: dict, store: SweepStore | None, rows: dict[int, dict]) -> None:
    """Keep a finished run's row in ``rows``; with a store, write its record and trajectory."""
    result = record.pop("result", None)
    index = record["row"]["run"]
    if store is not None:
        if result is not None and len(getattr(result, "time", ())):
            store.write_trajectory(index, result)
        store.write_run(record)
    rows[index] = record["row"]


def _outcome(sweep: Sweep, rows: dict[int, dict], store: SweepStore | None, skipped: int,
             wall_times: list, notes: list[str], wall_time_s: float) -> SweepOutcome:
    """The table of every row (written as CSV and Parquet with a store) and the counts."""
    table = assemble(sweep, rows)
    csv_path = parquet_path = None
    if store is not None:
        csv_path, parquet_path = store.write_tables(table)
    statuses = table["status"]
    return SweepOutcome(table, len(wall_times), skipped, int((statuses == "failed").sum()),
                        int((statuses == "lost").sum()), wall_time_s, csv_path, parquet_path,
                        wall_times, " ".join(notes))

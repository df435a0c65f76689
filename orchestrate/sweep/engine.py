"""The sweep engine: a base case, runs, one task per run, rows in a durable table.

    sweep = Sweep(base, axes=["car.k=8000:40000:5"], metrics=["rms:car.a"])
    outcome = run_sweep(sweep, "out/", scheduler="local")     # or "serial", "tcp://host:port"
    outcome.table                                             # pandas DataFrame, one row per run

A *base case* is an :class:`orchestrate.case.Case` (a System, its Experiment,
its inputs); it comes from a scenario, an SSP file
(:func:`orchestrate.ssp.load_case`) or code.  The
base system is checked once per process; each run sets its parameters on a
copy of it, checking only those values, runs it with the process's
:class:`~orchestrate.sweep.pool.SlavePool` (FMUs extracted once per process,
instances reused with fmi2Reset) and reduces the trajectory to the metrics
(:mod:`.runs`).  A run that fails is a row with ``status`` ``failed`` and its error in
``message``; the sweep goes on.  Rows do not depend on where a run ran: a
serial sweep and a Dask sweep give identical tables.  Runs go to Dask through
:mod:`.cluster`; ``--serial`` runs them here, stopping between steps on Ctrl-C
(:mod:`orchestrate.interrupts`).
"""

from __future__ import annotations

import copy
import sys
import time
from collections.abc import Iterator
from contextlib import nullcontext
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from ..algorithms import make_algorithm
from ..case import Case
from ..errors import OrchestrateError, ValidationError
from ..fmu import FMUFile
from ..inputs import bind_inputs, read_table
from ..interrupts import Interrupts, defer_interrupts
from ..references import UnknownReferenceError, find_instance, find_variable, split_reference
from ..structure import CheckedSystem
from .cluster import dask_client, execute_on_cluster
from .metrics import as_metric
from .params import (Axis, ParameterError, as_axis, check_axes, check_size, grid, grid_size,
                     random_sample)
from .runs import Job, Record, Run, RunExecutor, clean_value
from .store import SweepError, SweepStore

if TYPE_CHECKING:
    import pandas as pd

#: Run-level columns after the parameters and metrics.
STATUS_COLUMNS = ("status", "end_time", "message")


def describe_case(case: Case) -> dict:
    """The JSON-able description of a sweep's base case, stored in ``sweep.json``.

    It fingerprints the FMU builds by GUID: a resumed sweep must match it.

    Parameters
    ----------
    case : Case
        The base case.

    Returns
    -------
    dict
        Its name, each instance's FMU file name, GUID, parameter set and
        parameters, the connections, the experiment's settings (times in the
        models' time unit) and, with inputs, a digest of their table.
    """
    system, experiment = case.system, case.experiment
    instances = {}
    for name, spec in system.instances.items():
        fmu = FMUFile.open(spec.path)
        # the file name and GUID, not the folder: an SSP file unpacks to a new temporary
        # folder each time it is loaded, and a resumed sweep must still match
        instances[name] = {"fmu": Path(spec.path).name, "guid": fmu.description.guid,
                           "parameter_set": spec.parameter_set,
                           "parameters": {k: clean_value(v) for k, v in spec.parameters.items()}}
    return {"name": case.name, "instances": instances,
            "connections": [[c.source, c.sink] for c in system.connections],
            "start_time": experiment.start_time, "stop_time": experiment.stop_time,
            "step_size": experiment.step_size, "algorithm": str(experiment.algorithm),
            "output_interval": experiment.output_interval,
            "algorithm_options": dict(experiment.algorithm_options),
            **({} if case.inputs is None else {"inputs": read_table(case.inputs).fingerprint()})}


@dataclass
class Sweep:
    """What to sweep: a base case, parameter axes, metrics and a plan.

    Parameters
    ----------
    base : Case
        The case every run starts from (each run sets its parameters on a copy
        of its system).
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

    base: Case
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
        self._checked: CheckedSystem | None = None

    # -- checking ----------------------------------------------------------------
    def check(self) -> list[Run]:
        """Check everything against the FMUs and return the runs; raise SweepError."""
        if self._runs is not None:
            return self._runs
        self._checked = self._check_base()
        self._check_experiment()
        points = self._points()
        self._check_outputs()
        self._runs = [Run(i, p) for i, p in enumerate(points)]
        return self._runs

    def _check_base(self) -> CheckedSystem:
        """The base system checked once (for every run here); refuse problems, or inputs it cannot take."""
        system = self.base.system
        try:
            checked = system.check()
        except ValidationError as error:
            raise SweepError("the base case has problems: "
                             + "; ".join(str(p) for p in error.problems)) from None
        except OrchestrateError as error:
            raise SweepError(str(error)) from None
        if self.base.inputs is not None:
            try:
                bind_inputs(self.base.inputs, system, checked.fmus)
            except OrchestrateError as error:
                raise SweepError(f"--input-file: {error}") from None
        return checked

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
            experiment = base.experiment.with_defaults(self._checked.fmus)
            make_algorithm(experiment.algorithm, experiment.step_size,
                           **experiment.algorithm_options)
        except (OrchestrateError, TypeError) as error:
            raise SweepError(f"experiment of {base.name}: {error}") from None
        for metric in self.metrics:
            if metric.outside(experiment.start_time, experiment.stop_time):
                raise SweepError(f"metric {metric.text!r}: the window {metric.window_text()} lies "
                                 f"outside the run from {experiment.start_time:g} to "
                                 f"{experiment.stop_time:g}: choose FROM and TO within the run")

    def _check_variable(self, ref: str, what: str) -> None:
        instance, name = split_reference(ref)
        system = self.base.system
        try:
            find_instance(instance, system.instances)
            info = find_variable(self._checked.fmus[instance], name, "output")
        except UnknownReferenceError as error:
            raise SweepError(f"{what}: {error}") from None
        if info.type == "String":
            raise SweepError(f"{what}: {ref} is a String and cannot be reduced or recorded")

    @property
    def runs(self) -> list[Run]:
        return self.check()

    def checked_base(self) -> CheckedSystem:
        """The base system as :meth:`check` checked it (FMUs opened, start values resolved)."""
        self.check()
        return self._checked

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
        return {"base": describe_case(self.base), "axes": [a.describe() for a in self.axes],
                "metrics": [{"column": m.column, "metric": m.text} for m in self.metrics],
                "samples": self.samples, "seed": self.seed if self.samples else None,
                "sampling": ("points" if self.points is not None else
                             self.sampling if self.samples else "grid"),
                "trajectories": self.trajectories,
                "runs": [{k: clean_value(v) for k, v in r.parameters.items()} for r in self.runs]}

    def job(self) -> Job:
        """What a worker needs to execute runs (small and picklable).

        Its base case's inputs are read here, once, rather than by every run.
        """
        base = self.base
        if base.inputs is not None:
            base = base.replace(inputs=read_table(base.inputs))
        return Job(base, self.metrics, self.recorded_variables(), bool(self.trajectories))

    def remote_job(self) -> Job:
        """The job for workers that see none of this machine's files or packages.

        Parameter sets are resolved here into explicit values (those :meth:`check`
        read from the FMUs' ``resources/<set>.ssv``), so a worker reads no parameter
        set files.
        """
        job = self.job()
        start_values = self.checked_base().start_values
        system = copy.deepcopy(job.base.system)
        for name, spec in system.instances.items():
            if spec.parameter_set:
                spec.parameters = dict(start_values[name])
                spec.parameter_set = None
        return replace(job, base=job.base.replace(system=system))


# -- executors ------------------------------------------------------------------------
def _serial(sweep: Sweep, runs: list[Run], interrupts: Interrupts) -> Iterator[Record]:
    """Execute ``runs`` here, one after the other, reusing the sweep's check of its base system."""
    execute = RunExecutor(sweep.job(), sweep.checked_base())
    for run in runs:
        interrupts.check()
        yield execute(run)


@dataclass
class SweepOutcome:
    """What :func:`run_sweep` did: runs ``executed`` here (lost ones not counted), ``skipped``
    (already in the store), and of all of them those ``failed`` and ``lost``."""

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
              on_record: Callable[[Record], None] | None = None,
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
        Called with each finished run's :class:`~.runs.Record`.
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
    rows, notes = (store.kept_rows(runs, [m.column for m in sweep.metrics]) if store is not None
                   else ({}, []))
    skipped = len(rows)
    todo = [r for r in runs if r.index not in rows]
    wall_times: list = []
    with defer_interrupts() as interrupts, _executor(scheduler if todo else "serial", workers,
                                                    timeout) as client:
        if store is not None:
            store.begin(definition)
        records = _records(sweep, todo, client, interrupts, worker_timeout, notes)
        with _progress_bar(len(todo), progress) as bar:
            for record in records:
                _keep(record, store, rows)
                if record.row.get("status") != "lost":  # a lost run was not executed
                    wall_times.append(record.wall_time_s)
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
    return dask_client(scheduler, workers, timeout)


def _records(sweep: Sweep, todo: list[Run], client, interrupts: Interrupts, worker_timeout: float,
             notes: list[str]) -> Iterator[Record]:
    """The records of the runs ``todo`` as they finish, here (``client`` None) or on Dask."""
    if client is None:
        return _serial(sweep, todo, interrupts)
    return execute_on_cluster(sweep.remote_job(), todo, client, interrupts, worker_timeout, notes)


def _keep(record: Record, store: SweepStore | None, rows: dict[int, dict]) -> None:
    """Keep a finished run's row in ``rows``; with a store, write its record and trajectory."""
    if store is not None:
        if record.result is not None and len(record.result.time):
            store.write_trajectory(record.index, record.result)
        store.write_run(record)
    rows[record.index] = record.row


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

"""Parameter studies at scale: grids and random samples of runs, on Dask.

>>> from orchestrate import Case, Experiment                          # doctest: +SKIP
>>> from orchestrate.sweep import Sweep, run_sweep                    # doctest: +SKIP
>>> sweep = Sweep(Case(system, Experiment(stop_time=10, step_size=1e-3)),
...               axes=["car.k=8000:40000:5", "car.d=500:4000:5"],
...               metrics=["rms:car.a@5", "peak:car.a@5"])
>>> outcome = run_sweep(sweep, "out/sweep")                           # doctest: +SKIP
>>> outcome.table                                                     # doctest: +SKIP

See docs/sweeps.md.  :mod:`.params` (axes), :mod:`.metrics` (reducers),
:mod:`.runs` (runs, jobs, what one run does), :mod:`.engine` (checking a
sweep, executing its runs, resuming, the table), :mod:`.store` (output folder, resume),
:mod:`.pool` (instance reuse), :mod:`.cluster` (Dask: scheduler, bounded batches),
:mod:`.shipping` and :mod:`.payload` (the FMU files sent to the workers),
:mod:`.worker_check` (worker environments), :mod:`.study` (named studies: default
axes, metrics and a report), :mod:`.command` (``orchestrate sweep``; the course's studies
are in :mod:`orchestrate.course.studies`).
"""

from ..extras import require_extra

require_extra("sweep", "orchestrate.sweep")

from .engine import Sweep, SweepError, SweepOutcome, run_sweep
from .metrics import Metric, MetricError, parse_metric
from .params import Axis, ParameterError, parse_axis
from .pool import SlavePool
from .runs import Record, Run, execute_run
from .study import Study

__all__ = ["Axis", "Metric", "MetricError", "ParameterError", "Record", "Run", "SlavePool",
           "Study", "Sweep", "SweepError", "SweepOutcome", "execute_run", "parse_axis", "parse_metric",
           "run_sweep"]

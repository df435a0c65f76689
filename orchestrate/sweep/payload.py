"""What a Dask sweep sends to its workers, once: the job and the FMU files (a worker plugin).

See :mod:`orchestrate.sweep.shipping`.  The scheduler keeps the plugin while the
sweep runs and gives it to every worker, including workers that start later;
:func:`execute_shipped` runs one run from it.  Registering a plugin, rather than
scattering the data, means the data never depends on one worker staying alive.
"""

from __future__ import annotations

from pathlib import Path

from distributed.diagnostics.plugin import WorkerPlugin

from .runs import Job, Record, Run, RunExecutor
from .shipping import FOLDER, read_fmus, store_fmus

#: Payloads set up in this worker process, by name: the executor of their runs.
_PAYLOADS: dict[str, RunExecutor] = {}


class SweepPayload(WorkerPlugin):
    """A sweep's job and FMU bytes; on each worker, the FMUs written to its local directory.

    Parameters
    ----------
    job : Job
        What every run needs; the FMU files of its base system are read here, once
        each (its FMU paths are the client's and are not used on the workers).
    name : str
        Unique name of this sweep's payload.
    """

    def __init__(self, job: Job, name: str) -> None:
        self.job = job
        self.name = name
        self.shipped, self.blobs = read_fmus(job.base.system)

    @property
    def sent_bytes(self) -> int:
        """Bytes of FMU files the payload carries [bytes]."""
        return sum(len(data) for data in self.blobs.values())

    def setup(self, worker) -> None:
        paths = store_fmus(self.shipped, self.blobs, Path(worker.local_directory) / FOLDER)
        _PAYLOADS[self.name] = RunExecutor(self.job.with_fmu_paths(paths))

    def teardown(self, worker) -> None:
        _PAYLOADS.pop(self.name, None)


def execute_shipped(name: str, run: Run) -> Record:
    """Execute ``run`` of the sweep whose payload is ``name``, on this worker.

    Raises
    ------
    LookupError
        This worker has not set the payload up (the client then records the run
        as lost, to be redone on resume).
    """
    if name not in _PAYLOADS:
        raise LookupError(f"sweep payload {name} is not set up on this worker")
    return _PAYLOADS[name](run)

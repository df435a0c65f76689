"""Sweeps on Dask: reaching a scheduler, the local cluster, and running runs in bounded batches.

:func:`execute_on_cluster` sends the job and the FMU files once (a worker plugin,
:mod:`.payload`), keeps a bounded number of runs submitted, yields each run's
record as it ends, notices Ctrl-C, and gives up when the cluster has had no worker
for a while.  :func:`open_client` gives the Client for ``run_sweep``'s
``scheduler`` argument; :func:`check_address` refuses an address up front.
"""

from __future__ import annotations

import logging
import os
import signal
import socket
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING

from ..interrupts import Interrupts
from .pool import close_process_pool
from .runs import Job, Record, Run, lost_record, one_line
from .store import SweepError
from .worker_check import check_workers

if TYPE_CHECKING:
    from distributed import Client, LocalCluster

__all__ = ["check_address", "connect", "dask_client", "execute_on_cluster",
           "free_worker_instances", "in_flight_limit", "local_cluster", "open_client"]


def check_address(scheduler: str, timeout: float = 5.0) -> None:
    """Refuse a malformed scheduler address, or a TCP one nothing listens on (SweepError).

    Checked before a Client exists: a Client whose connection failed times out
    again while it is garbage collected, with a traceback.
    """
    from distributed.comm import parse_address
    from distributed.comm.addressing import parse_host_port

    example = "give it as tcp://HOST:PORT, e.g. tcp://127.0.0.1:8786"
    try:
        scheme, location = parse_address(scheduler)
        host, port = parse_host_port(location)
    except (ValueError, TypeError) as error:
        raise SweepError(f"--scheduler {scheduler!r} is not a Dask scheduler address "
                         f"({one_line(str(error))}): {example}") from None
    if scheme != "tcp":
        return
    try:
        socket.create_connection((host, port), timeout=timeout).close()
    except OSError as error:
        raise SweepError(f"cannot reach the Dask scheduler at {scheduler} within {timeout:g} s "
                         f"({error.strerror or type(error).__name__}): is `dask scheduler` "
                         "running there? " + example) from None


def connect(scheduler: str, timeout: float = 5.0) -> Client:
    """A distributed Client for ``scheduler`` (an address); SweepError if unreachable."""
    from distributed import Client

    check_address(scheduler, timeout)
    try:
        client = Client(scheduler, timeout=f"{timeout}s", set_as_default=False)
    except (OSError, TimeoutError, ValueError) as error:
        reason = one_line(str(error)) or type(error).__name__
        raise SweepError(f"cannot reach the Dask scheduler at {scheduler} within {timeout:g} s "
                         f"({reason[:160]})") from None
    try:
        client.wait_for_workers(1, timeout=timeout)
    except (TimeoutError, OSError):
        client.close()
        raise SweepError(f"the Dask scheduler at {scheduler} has no workers (waited "
                         f"{timeout:g} s): start some with `dask worker {scheduler}`") from None
    return client


def local_cluster(workers: int = 2) -> LocalCluster:
    """LocalCluster of ``workers`` worker processes, one thread each, on this machine.

    The worker processes ignore SIGINT: a Ctrl-C in the terminal stops the sweep
    from this process, not each worker with a traceback of its own.
    """
    from distributed import LocalCluster

    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    try:  # the processes started now inherit the ignored signal
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                            dashboard_address=":0", silence_logs=logging.ERROR)
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)


def open_client(scheduler: str | Client | None, workers: int,
                timeout: float) -> tuple[Client, LocalCluster | None, bool]:
    """(client, local cluster or None, whether the client is ours to close) for ``scheduler``."""
    if scheduler is None or scheduler == "local":
        from distributed import Client

        cluster = local_cluster(workers)
        return Client(cluster, set_as_default=False), cluster, True
    if isinstance(scheduler, str):
        return connect(scheduler, timeout), None, True
    return scheduler, None, False


@contextmanager
def dask_client(scheduler: str | Client | None, workers: int, timeout: float) -> Iterator[Client]:
    """The checked Client for ``scheduler``; on leaving, what was opened here is closed.

    Parameters are those of :func:`open_client`.  The workers of a cluster not
    started here are checked for what the runs need (:func:`.worker_check.check_workers`);
    a local cluster's workers free their FMU instances before it stops.
    """
    client, cluster, owned = open_client(scheduler, workers, timeout)
    try:
        if cluster is None:
            check_workers(client)
        yield client
    finally:
        if cluster is not None:
            free_worker_instances(client)
        if owned:
            client.close()
        if cluster is not None:
            cluster.close()


def free_worker_instances(client: Client) -> None:
    """Free the FMU instances on every worker of a cluster about to stop."""
    try:
        client.run(close_process_pool)
    except Exception:  # a worker that is gone has nothing left to free
        pass


def in_flight_limit(client: Client) -> int:
    """How many runs to keep submitted at once: four per worker thread, at least 16."""
    threads = sum(w.get("nthreads", 1) for w in client.scheduler_info().get("workers", {}).values())
    return max(16, 4 * threads)


def _workers(client: Client) -> int:
    return len(client.scheduler_info().get("workers", {}))


class _WorkerWatch:
    """How long a cluster has had no worker: ``gone()`` is true after ``timeout`` seconds without one."""

    def __init__(self, client, timeout: float) -> None:
        self._client, self._timeout = client, timeout
        self._since: float | None = None

    def gone(self) -> bool:
        if _workers(self._client):
            self._since = None
        elif self._since is None:
            self._since = time.monotonic()
        return self._since is not None and time.monotonic() - self._since > self._timeout


class _Submissions:
    """The runs of a sweep submitted to a cluster, at most ``limit`` at a time."""

    def __init__(self, client, payload_name: str, runs: list[Run], limit: int) -> None:
        from distributed import as_completed

        self._client, self._payload_name = client, payload_name
        self._queue = iter(runs)
        self.pending: dict = {}  # future -> run
        # results are gathered in the background: a gather that waits on a dead worker must not
        # block the loop that notices the cluster has no worker left
        self._completed = as_completed(loop=client.loop, with_results=True, raise_errors=False)
        for _ in range(limit):
            self.submit_next()

    def submit_next(self) -> None:
        """Submit the next run of the queue, if any is left."""
        from .payload import execute_shipped  # imports distributed: only once runs go to Dask

        run = next(self._queue, None)
        if run is not None:
            future = self._client.submit(execute_shipped, self._payload_name, run, pure=False,
                                         key=f"sweep-run-{run.index}-{os.urandom(4).hex()}")
            self.pending[future] = run
            self._completed.add(future)

    def finished(self) -> list[tuple[Run, object]]:
        """(run, record or exception) of the runs ended since the last call; others submitted in
        their place."""
        ended = []
        for future, outcome in self._completed.next_batch(block=False):
            ended.append((self.pending.pop(future), outcome))
            future.release()
            self.submit_next()
        return ended

    def unfinished(self) -> list[Run]:
        """The runs submitted and not ended, then those never submitted."""
        return [*self.pending.values(), *self._queue]

    def cancel(self) -> None:
        for future in self.pending:
            future.cancel()


def _ship(job: Job, client):
    """Register the sweep's worker plugin (the job and its FMU files) on the cluster."""
    from .payload import SweepPayload  # imports distributed: only once runs go to Dask

    payload = SweepPayload(job, f"orchestrate-sweep-{os.urandom(8).hex()}")
    try:
        client.register_plugin(payload, name=payload.name)
    except Exception as error:  # a worker that cannot write the files (disk full, permissions)
        raise SweepError(f"the Dask workers could not take the sweep's FMU files: "
                         f"{one_line(f'{type(error).__name__}: {error}')}") from None
    return payload


def _unship(payload, client) -> None:
    try:
        client.unregister_worker_plugin(payload.name)
    except Exception:  # workers gone or the scheduler unreachable: nothing left to free
        pass


def execute_on_cluster(job: Job, runs: list[Run], client: Client, interrupts: Interrupts, worker_timeout: float,
                       notes: list[str], in_flight: int | None = None) -> Iterator[Record]:
    """Run on a Dask cluster, ``in_flight`` runs submitted at a time; yield records as runs end.

    Gives up when the cluster has had no worker for ``worker_timeout`` seconds: every
    run not done is then a ``lost`` record (redone on resume) and ``notes`` says why.
    """
    payload = _ship(job, client)
    submissions = _Submissions(client, payload.name, runs, in_flight or in_flight_limit(client))
    watch = _WorkerWatch(client, worker_timeout)
    try:
        while submissions.pending:
            interrupts.check()
            ended = submissions.finished()
            if not ended:
                if watch.gone():
                    break
                time.sleep(0.02)
            for run, outcome in ended:
                if isinstance(outcome, Record):
                    yield outcome
                else:  # the task's exception (its worker died, or it was cancelled)
                    yield lost_record(run, job, f"{type(outcome).__name__}: {outcome}")
        if submissions.pending:
            reason = (f"the Dask cluster had no worker for {worker_timeout:g} s (all workers "
                      "gone); run again with workers to redo these runs")
            notes.append(f"gave up: {reason}")
            for run in submissions.unfinished():
                yield lost_record(run, job, reason)
    finally:
        submissions.cancel()
        _unship(payload, client)

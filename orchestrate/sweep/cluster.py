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
from contextlib import contextmanager

from ..interrupts import Interrupts
from .engine import Job, Run, lost_record, one_line
from .store import SweepError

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


def connect(scheduler: str, timeout: float = 5.0):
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


def local_cluster(workers: int = 2):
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


def open_client(scheduler, workers: int, timeout: float):
    """(client, local cluster or None, whether the client is ours to close) for ``scheduler``."""
    if scheduler is None or scheduler == "local":
        from distributed import Client

        cluster = local_cluster(workers)
        return Client(cluster, set_as_default=False), cluster, True
    if isinstance(scheduler, str):
        return connect(scheduler, timeout), None, True
    return scheduler, None, False


@contextmanager
def dask_client(scheduler, workers: int, timeout: float):
    """The checked Client for ``scheduler``; on leaving, what was opened here is closed.

    Parameters are those of :func:`open_client`.  The workers of a cluster not
    started here are checked for what the runs need (:func:`.worker_check.check_workers`);
    a local cluster's workers free their FMU instances before it stops.
    """
    from .worker_check import check_workers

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


def free_worker_instances(client) -> None:
    """Free the FMU instances on every worker of a cluster about to stop."""
    from .pool import close_process_pool

    try:
        client.run(close_process_pool)
    except Exception:  # a worker that is gone has nothing left to free
        pass


def in_flight_limit(client) -> int:
    """How many runs to keep submitted at once: four per worker thread, at least 16."""
    threads = sum(w.get("nthreads", 1) for w in client.scheduler_info().get("workers", {}).values())
    return max(16, 4 * threads)


def _workers(client) -> int:
    return len(client.scheduler_info().get("workers", {}))


def execute_on_cluster(job: Job, runs: list[Run], client, interrupts: Interrupts, worker_timeout: float,
          notes: list[str], in_flight: int | None = None):
    """Run on a Dask cluster, ``in_flight`` runs submitted at a time; yield records as runs end.

    Gives up when the cluster has had no worker for ``worker_timeout`` seconds: every
    run not done is then a ``lost`` record (redone on resume) and ``notes`` says why.
    """
    from distributed import as_completed

    from .payload import SweepPayload, execute_shipped

    payload = SweepPayload(job, f"orchestrate-sweep-{os.urandom(8).hex()}")
    try:
        client.register_plugin(payload, name=payload.name)
    except Exception as error:  # a worker that cannot write the files (disk full, permissions)
        raise SweepError(f"the Dask workers could not take the sweep's FMU files: "
                         f"{one_line(f'{type(error).__name__}: {error}')}") from None
    limit = in_flight or in_flight_limit(client)
    queue = iter(runs)
    futures: dict = {}
    # results are gathered in the background: a gather that waits on a dead worker must not
    # block the loop that notices the cluster has no worker left
    completed = as_completed(loop=client.loop, with_results=True, raise_errors=False)

    def submit_next() -> None:
        run = next(queue, None)
        if run is not None:
            future = client.submit(execute_shipped, payload.name, run, pure=False,
                                   key=f"sweep-run-{run.index}-{os.urandom(4).hex()}")
            futures[future] = run
            completed.add(future)

    for _ in range(limit):
        submit_next()
    no_worker_since = None
    try:
        while futures:
            interrupts.check()
            batch = completed.next_batch(block=False)
            if not batch:
                if _workers(client):
                    no_worker_since = None
                elif no_worker_since is None:
                    no_worker_since = time.monotonic()
                elif time.monotonic() - no_worker_since > worker_timeout:
                    break
                time.sleep(0.02)
                continue
            for future, outcome in batch:
                run = futures.pop(future)
                if isinstance(outcome, dict):
                    yield outcome
                else:  # the task's exception (its worker died, or it was cancelled)
                    yield lost_record(run, job, f"{type(outcome).__name__}: {outcome}")
                future.release()
                submit_next()
        if futures:
            reason = (f"the Dask cluster had no worker for {worker_timeout:g} s (all workers "
                      "gone); run again with workers to redo these runs")
            notes.append(f"gave up: {reason}")
            for run in [*futures.values(), *queue]:
                yield lost_record(run, job, reason)
    finally:
        for future in futures:
            future.cancel()
        try:
            client.unregister_worker_plugin(payload.name)
        except Exception:  # workers gone or the scheduler unreachable: nothing left to free
            pass

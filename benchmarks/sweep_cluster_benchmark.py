"""Sweeps on a cluster started by hand against a local cluster: per-run overhead, bytes sent.

    python benchmarks/sweep_cluster_benchmark.py [--runs 64] [--workers 2] [--stop-time 0.2]

Runs the same sweep (road_profile -> two-mass quarter car, short runs so that the
per-run cost of the machinery shows) on a LocalCluster and on a `dask scheduler`
with `dask worker` processes started as separate programs, from a working
directory that is not the project's (the remote path: FMUs and job travel in the
sweep's worker plugin).  Prints runs/s of each, their ratio, the difference per run,
and the bytes a sweep sends, as distributed serializes them: the worker plugin
(job and FMU files) once per worker, and the small per-run task.  Not a test: the numbers depend on the machine and its load.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.helpers.dask_processes import DaskProcesses  # noqa: E402  (the tests' hand-started cluster)


def message_bytes(sweep, workers: int) -> dict:
    """Bytes of what a sweep sends, as distributed's pickle serializes it [bytes].

    The plugin goes client -> scheduler once and scheduler -> each worker once; each
    run's task carries the payload's name and the run (the function by reference).
    ``job_per_task`` is what each task would carry if the job travelled with it.
    """
    from distributed.protocol.pickle import dumps

    from orchestrate.sweep.payload import SweepPayload, execute_shipped

    job = sweep.remote_job()
    payload = SweepPayload(job, "orchestrate-sweep-benchmark")
    run = sweep.runs[0]
    return {"fmus": payload.sent_bytes, "plugin": len(dumps(payload)),
            "task": len(dumps((execute_shipped, payload.name, run))),
            "job_per_task": len(dumps((job, run))), "copies": 1 + workers}


def timed(sweep, client, rounds: int):
    """Best wall time of ``rounds`` sweeps on ``client`` [s], and the last outcome."""
    from orchestrate.sweep import run_sweep

    best, outcome = float("inf"), None
    for _ in range(rounds):
        outcome = run_sweep(sweep, scheduler=client, progress=False)
        best = min(best, outcome.wall_time_s)
    return best, outcome


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=64)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--stop-time", type=float, default=0.2)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()

    from distributed import Client

    from orchestrate.sweep import Sweep
    from orchestrate.sweep.cluster import local_cluster
    from orchestrate.course.studies.suspension_design import suspension_design_case

    base = suspension_design_case(stop_time=args.stop_time)
    metrics = ["rms:quarter_car.a_A", "rms:quarter_car.F_tyre"]

    def sweep(runs: int) -> Sweep:
        return Sweep(base, [f"quarter_car.c_A=8000:40000:{runs}"], metrics)

    print(f"load average before: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores (a shared "
          "machine slows either path at random: compare within one run of this script)")
    print(f"workload: {args.runs} runs of {args.stop_time:g} s, "
          f"{int(round(args.stop_time / base.experiment.step_size))} steps each, {args.workers} workers")

    cluster = local_cluster(args.workers)
    local = Client(cluster, set_as_default=False)
    folder = Path(tempfile.mkdtemp(prefix="sweep-cluster-"))
    hand_started = DaskProcesses(folder)
    for k in range(args.workers):
        hand_started.worker(f"worker{k}", cwd=folder)
    remote = Client(hand_started.address, set_as_default=False, timeout="30s")
    try:
        remote.wait_for_workers(args.workers, timeout=60)
        for client in (local, remote):
            timed(sweep(4), client, 1)  # warm-up: imports, extraction, first instances
        local_s, local_outcome = timed(sweep(args.runs), local, args.repeat)
        remote_s, remote_outcome = timed(sweep(args.runs), remote, args.repeat)
        assert remote_outcome.table.equals(local_outcome.table), "tables differ"
    finally:
        remote.close()
        local.close()
        cluster.close()
        hand_started.stop()
    n = args.runs
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    print(f"local cluster            : {n / local_s:7.2f} runs/s ({local_s / n * 1e3:6.1f} ms/run)")
    print(f"scheduler + workers      : {n / remote_s:7.2f} runs/s ({remote_s / n * 1e3:6.1f} ms/run)")
    print(f"remote / local wall time : {remote_s / local_s:5.2f}x "
          f"({(remote_s - local_s) / n * 1e3:+.1f} ms per run)")
    sizes = message_bytes(sweep(n), args.workers)
    once = sizes["plugin"] * sizes["copies"]
    print(f"FMU files of the sweep    : {sizes['fmus']} bytes; the plugin (job + FMUs) pickles to "
          f"{sizes['plugin']} bytes, sent {sizes['copies']} times (client -> scheduler, "
          f"scheduler -> each of {args.workers} workers) = {once} bytes per sweep")
    print(f"per run                   : {sizes['task']} bytes of task arguments (with the job in "
          f"each task it would be {sizes['job_per_task']})")
    for runs in (n, 10_000, 1_000_000):
        total = once + runs * sizes["task"]
        print(f"  {runs:>9} runs: {total / 1e6:9.1f} MB in all, {total / runs:9.0f} bytes per run")

if __name__ == "__main__":
    main()

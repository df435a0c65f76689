"""Sweeps on a real Dask cluster: a scheduler and two workers as separate processes on loopback.

The table must equal a serial run's row for row; a worker killed in the middle of
the sweep must not lose a row.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import signal
import time
from pathlib import Path

import pandas as pd
import pytest

from orchestrate import Case, Experiment, System
from orchestrate.course.studies import suspension_design  # noqa: F401 (adds the rms_wk reducer)
from orchestrate.sweep import Sweep, SweepError, run_sweep

pytestmark = pytest.mark.dask

from tests.helpers.dask_processes import DaskProcesses

REPO = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def dask_address(fmu_paths, tmp_path_factory):
    """Address of a `dask scheduler --port 0` with two `dask worker` processes (1 thread each)."""
    cluster = DaskProcesses(tmp_path_factory.mktemp("dask"))
    try:
        for k in range(2):
            cluster.worker(f"worker{k}", cwd=REPO)
        cluster.wait_for_workers(2)
        yield cluster.address
    finally:
        cluster.stop()


def hidden(*folders: Path, empty: Path) -> tuple[str, ...]:
    """Command prefix: run in a mount namespace where each folder is an empty directory."""
    mounts = " && ".join(f"mount --bind '{empty}' '{folder}'" for folder in folders)
    return ("unshare", "--mount", "--propagation", "private", "sh", "-c", f'{mounts} && exec "$@"', "sh")


@pytest.fixture(scope="module")
def isolated_address(fmu_paths, tmp_path_factory):
    """A scheduler and one worker that sees neither the FMU files nor the `fmus` package.

    The worker runs in its own mount namespace (``unshare --mount``, needs root, as in
    CI) with an empty directory mounted over the project's ``fmus/`` folder, from a
    working directory of its own.  If that isolation cannot be set up the test fails.
    """
    folder = tmp_path_factory.mktemp("isolated")
    (folder / "empty").mkdir()
    (folder / "cwd").mkdir()
    cluster = DaskProcesses(folder)
    fmu_dir = Path(fmu_paths["quarter_car"]).parent
    try:
        cluster.worker("no-fmus", prefix=hidden(fmu_dir, empty=folder / "empty"), cwd=folder / "cwd")
        cluster.wait_for_workers(1, timeout=60)
        yield cluster.address, fmu_dir
    finally:
        cluster.stop()


def _sweep(paths, values="0,8000,16000,24000,32000,40000", stop_time=1.5) -> Sweep:
    system = System()
    system.add("road_profile", paths["road_profile"], {"kind": "iso8608", "speed": 20.0, "seed": 2})
    system.add("quarter_car", paths["quarter_car"], parameter_set="passenger_car")
    system.connect("road_profile.y_S", "quarter_car.y_S")
    system.connect("road_profile.dy_S", "quarter_car.dy_S")
    return Sweep(Case(system, Experiment(stop_time=stop_time, step_size=0.001)),
                 [f"quarter_car.c_A={values}", "quarter_car.d=800,2000"],
                 ["rms:quarter_car.a_A@0.5", "rms_wk:quarter_car.a_A", "max:quarter_car.deflection",
                  "t_up=first_time:quarter_car.y_A>0.005"])


@pytest.fixture(scope="module")
def serial_table(fmu_paths):
    return run_sweep(_sweep(fmu_paths), scheduler="serial", progress=False).table


def _worker_pids(address) -> dict:
    from distributed import Client

    with Client(address, timeout="10s") as client:
        return client.run(os.getpid)


def test_cluster_table_equals_serial_table(fmu_paths, dask_address, serial_table, tmp_path):
    outcome = run_sweep(_sweep(fmu_paths), tmp_path / "out", scheduler=dask_address, progress=False)
    pd.testing.assert_frame_equal(outcome.table, serial_table)
    assert (outcome.table["status"] == "failed").sum() == 2  # c_A = 0 is refused by the FMU
    assert (outcome.table["status"] == "completed").sum() == 10
    # the files hold the same rows, bit for bit
    parquet = pd.read_parquet(tmp_path / "out" / "results.parquet")
    pd.testing.assert_frame_equal(parquet, serial_table)
    csv = pd.read_csv(tmp_path / "out" / "results.csv", keep_default_na=False,
                      na_values=[""], dtype={"message": str})
    pd.testing.assert_frame_equal(csv.drop(columns="message"), serial_table.drop(columns="message"))
    pids = {json.loads(p.read_text())["pid"] for p in (tmp_path / "out" / "runs").iterdir()}
    assert pids <= set(_worker_pids(dask_address).values()) and len(pids) == 2


def test_killed_worker_loses_no_row(fmu_paths, dask_address, serial_table, tmp_path):
    before = _worker_pids(dask_address)
    killed = []

    def kill_one(record):
        if not killed:
            victim = next(pid for pid in before.values() if pid != record.pid)
            os.kill(victim, signal.SIGKILL)  # that worker is in the middle of its next run
            killed.append(victim)

    outcome = run_sweep(_sweep(fmu_paths), tmp_path / "out", scheduler=dask_address,
                        progress=False, on_record=kill_one)
    assert killed
    with pytest.raises(ProcessLookupError):
        os.kill(killed[0], 0)
    assert outcome.lost == 0 and len(outcome.table) == 12
    pd.testing.assert_frame_equal(outcome.table, serial_table)
    assert len(list((tmp_path / "out" / "runs").iterdir())) == 12


def test_local_cluster_default(fmu_paths, serial_table):
    outcome = run_sweep(_sweep(fmu_paths, values="16000,24000", stop_time=1.5), scheduler="local",
                        workers=2, progress=False)
    expected = serial_table[serial_table["quarter_car.c_A"].isin([16000.0, 24000.0])]
    pd.testing.assert_frame_equal(outcome.table.drop(columns="run"),
                                  expected.drop(columns="run").reset_index(drop=True))


def test_worker_without_the_fmu_files_or_fmus_package_gives_the_serial_table(
        fmu_paths, isolated_address, serial_table, tmp_path):
    from distributed import Client

    address, fmu_dir = isolated_address
    with Client(address, timeout="10s") as client:
        seen = client.run(os.listdir, str(fmu_dir))
        cwd = client.run(os.getcwd)
    assert list(seen.values()) == [[]], "the worker must not see the FMU folder's files"
    assert all(Path(c).name == "cwd" for c in cwd.values())
    outcome = run_sweep(_sweep(fmu_paths), tmp_path / "out", scheduler=address, progress=False)
    pd.testing.assert_frame_equal(outcome.table, serial_table)
    assert outcome.lost == 0


def test_fmus_are_sent_once_per_sweep_not_once_per_run(fmu_paths, isolated_address):
    from distributed import Client

    from orchestrate.sweep.shipping import read_fmus

    address, _ = isolated_address
    sweep = _sweep(fmu_paths)
    shipped, blobs = read_fmus(sweep.base.system)
    assert {s.name for s in shipped.values()} == {"road_profile.fmu", "quarter_car.fmu"}
    sizes = {key: len(data) for key, data in blobs.items()}
    with Client(address, timeout="10s") as client:
        run_sweep(sweep, scheduler=client, progress=False)
        (local,) = client.run(lambda dask_worker: dask_worker.local_directory).values()
    # the worker keeps each FMU once in its local folder (on this machine), named by its SHA-256
    kept = {p.parent.name: p for p in Path(local).glob("orchestrate-fmus/*/*.fmu")}
    assert {sha: p.stat().st_size for sha, p in kept.items()} == sizes
    for sha, path in kept.items():
        assert hashlib.sha256(path.read_bytes()).hexdigest() == sha
        assert path.read_bytes() == Path(fmu_paths[path.stem]).read_bytes()


def test_worker_lacking_orchestrate_is_named_before_any_run(fmu_paths, tmp_path):
    (tmp_path / "empty").mkdir()
    cluster = DaskProcesses(tmp_path)
    try:
        cluster.worker("no-orchestrate", cwd=tmp_path / "empty",
                       prefix=hidden(REPO / "orchestrate", empty=tmp_path / "empty"))
        cluster.wait_for_workers(1)
        with pytest.raises(SweepError, match=r"worker no-orchestrate \(tcp://127\.0\.0\.1:\d+, "
                                             r".*\): cannot import orchestrate"):
            run_sweep(_sweep(fmu_paths), tmp_path / "out", scheduler=cluster.address, progress=False)
        assert not (tmp_path / "out").exists()
    finally:
        cluster.stop()


def test_worker_dying_during_the_check_is_named_with_what_to_do(fmu_paths, tmp_path, monkeypatch):
    from orchestrate.sweep import worker_check

    client_pid = os.getpid()
    answer = worker_check.worker_environment

    def dies_on_the_worker():
        if os.getpid() != client_pid:
            os._exit(3)
        return answer()

    monkeypatch.setattr(worker_check, "worker_environment", dies_on_the_worker)
    cluster = DaskProcesses(tmp_path)
    try:
        cluster.worker("fragile", nanny=False, cwd=REPO)
        cluster.wait_for_workers(1)
        with pytest.raises(SweepError) as raised:
            run_sweep(_sweep(fmu_paths), tmp_path / "out", scheduler=cluster.address, progress=False)
        message = str(raised.value)
        assert re.search(r"worker fragile \(tcp://127\.0\.0\.1:\d+\) ended while it was asked "
                         r"what it has installed", message), message
        assert "restart it" in message and "\n" not in message
        assert not (tmp_path / "out").exists()
    finally:
        cluster.stop()


def test_sweep_whose_workers_are_all_gone_gives_up_and_resumes(fmu_paths, serial_table, tmp_path):
    cluster = DaskProcesses(tmp_path)
    try:
        worker = cluster.worker("mortal", nanny=False, cwd=REPO)
        cluster.wait_for_workers(1)

        def kill_worker(record):
            if worker.poll() is None:
                worker.kill()

        began = time.monotonic()
        outcome = run_sweep(_sweep(fmu_paths), tmp_path / "out", scheduler=cluster.address,
                            progress=False, worker_timeout=2, on_record=kill_worker)
        assert time.monotonic() - began < 60
        assert "no worker for 2 s" in outcome.message
        # all but the runs that ended before the kill took effect (how many depends on timing)
        lost = outcome.lost
        assert 1 <= lost <= 11 and (outcome.table["status"] == "lost").sum() == lost
        assert len(outcome.table) == 12
        assert outcome.executed == 12 - lost  # the lost runs are not counted as executed
        cluster.worker("replacement", cwd=REPO)
        cluster.wait_for_workers(1)
        resumed = run_sweep(_sweep(fmu_paths), tmp_path / "out", scheduler=cluster.address,
                            progress=False)
        assert resumed.skipped == 12 - lost and resumed.executed == lost
        pd.testing.assert_frame_equal(resumed.table, serial_table)
    finally:
        cluster.stop()


def test_runs_are_submitted_in_bounded_batches(fmu_paths, dask_address, serial_table, monkeypatch):
    from distributed import Client

    from orchestrate.sweep import cluster

    monkeypatch.setattr(cluster, "in_flight_limit", lambda client: 3)
    with Client(dask_address, timeout="10s") as client:
        in_flight = []

        def count_tasks(record):
            in_flight.append(client.run_on_scheduler(lambda dask_scheduler: sum(
                1 for key in dask_scheduler.tasks if str(key).startswith("sweep-run-"))))

        outcome = run_sweep(_sweep(fmu_paths), scheduler=client, progress=False,
                            on_record=count_tasks)
    # 3 submitted, plus at most a release or two still on its way to the scheduler; not 12
    assert len(in_flight) == 12 and max(in_flight) <= 5
    pd.testing.assert_frame_equal(outcome.table, serial_table)


def test_ssp_sweep_on_a_worker_without_the_fmu_files(fmu_paths, isolated_address, tmp_path):
    from orchestrate import ssp

    address, _ = isolated_address
    base = _sweep(fmu_paths).base
    package = ssp.export_ssp(base.system, tmp_path / "car.ssp", stop_time=0.3, step_size=0.001)

    def sweep() -> Sweep:
        return Sweep(ssp.load_case(package), ["quarter_car.d=800,1600,3200"],
                     ["rms:quarter_car.a_A", "max:quarter_car.deflection"])

    serial = run_sweep(sweep(), scheduler="serial", progress=False)
    remote = run_sweep(sweep(), tmp_path / "out", scheduler=address, progress=False)
    assert list(remote.table["status"]) == ["completed"] * 3
    pd.testing.assert_frame_equal(remote.table, serial.table)

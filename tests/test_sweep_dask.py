"""Sweeps on a real Dask cluster: a scheduler and two workers as separate processes on loopback.

The table must equal a serial run's row for row; a worker killed in the middle of
the sweep must not lose a row.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from orchestrate import System
from orchestrate.sweep import BaseCase, Sweep, run_sweep

DASK = str(Path(sys.executable).with_name("dask"))


@pytest.fixture(scope="module")
def dask_address(fmu_paths, tmp_path_factory):
    """Address of a `dask scheduler --port 0` with two `dask worker` processes (1 thread each)."""
    folder = tmp_path_factory.mktemp("dask")
    scheduler_file = folder / "scheduler.json"
    logs = [open(folder / f"{n}.log", "w") for n in ("scheduler", "worker0", "worker1")]
    processes = [subprocess.Popen(
        [DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
         "--scheduler-file", str(scheduler_file)], stdout=logs[0], stderr=subprocess.STDOUT)]
    try:
        deadline = time.monotonic() + 30
        while not scheduler_file.exists() or not scheduler_file.read_text().strip():
            assert time.monotonic() < deadline, "dask scheduler did not start"
            time.sleep(0.1)
        time.sleep(0.2)
        address = json.loads(scheduler_file.read_text())["address"]
        for log in logs[1:]:
            processes.append(subprocess.Popen(
                [DASK, "worker", address, "--host", "127.0.0.1", "--nthreads", "1", "--nworkers", "1",
                 "--no-dashboard", "--death-timeout", "30"], stdout=log, stderr=subprocess.STDOUT,
                cwd=str(Path(__file__).resolve().parents[1])))
        from distributed import Client

        with Client(address, timeout="20s") as client:
            client.wait_for_workers(2, timeout=60)
        yield address
    finally:
        for process in reversed(processes):
            process.terminate()
        for process in processes:
            try:
                process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                process.kill()
        for log in logs:
            log.close()


def _sweep(paths, values="0,8000,16000,24000,32000,40000", stop_time=1.5) -> Sweep:
    system = System()
    system.add("road_profile", paths["road_profile"], {"kind": "iso8608", "speed": 20.0, "seed": 2})
    system.add("quarter_car", paths["quarter_car"], parameter_set="passenger_car")
    system.connect("road_profile.y_S", "quarter_car.y_S")
    system.connect("road_profile.dy_S", "quarter_car.dy_S")
    return Sweep(BaseCase(system, stop_time=stop_time, step_size=0.001),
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
            victim = next(pid for pid in before.values() if pid != record["pid"])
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

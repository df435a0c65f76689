"""Ctrl-C (SIGINT sent to a child process) stops a run or a sweep cleanly, with status 130.

Without deferring the signal, the KeyboardInterrupt lands inside the FMU's Python
``do_step`` most of the time and comes back as fmi2Fatal (a "failed" run, exit
status 1).  Each test repeats the interrupt at varied moments to catch that race.
"""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pandas as pd
import pytest

from orchestrate.interrupts import defer_interrupts

ORCHESTRATE = str(Path(sys.executable).with_name("orchestrate"))
ENV = {**os.environ, "MPLBACKEND": "Agg"}
RUNS = 160  # 30 s of model time each: the sweep still runs when the signal comes, whichever executor
SWEEP = ["sweep", "quarter_car_step", "--param", f"quarter_car.d=1000:3000:{RUNS}",
         "--metric", "max:quarter_car.y_R", "--stop-time", "30", "--serial", "--progress"]


def _interrupt(argv: list[str], delay: float) -> subprocess.CompletedProcess:
    """Run ``orchestrate argv``; once its progress bar appears, wait ``delay`` s and send SIGINT."""
    process = subprocess.Popen([ORCHESTRATE, *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               env=ENV)
    first = process.stderr.read(1)  # the progress bar: stepping has begun
    time.sleep(delay)
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=120)
    return subprocess.CompletedProcess(argv, process.returncode, out.decode(),
                                       (first + err).decode(errors="replace"))


def _trials(argv_for, count: int, delays: tuple[float, float]) -> list:
    rng = random.Random(13)
    cases = [(argv_for(k), rng.uniform(*delays)) for k in range(count)]
    with ThreadPoolExecutor(3) as pool:
        return list(pool.map(lambda case: _interrupt(*case), cases))


def test_interrupted_run_exits_130_not_as_an_fmu_failure(tmp_path):
    # 2e7 steps of 1 ms: seconds of stepping even for the compiled executor, so the signal comes mid-run
    argv = lambda k: ["run", "quarter_car_step", "--stop", "20000", "--output-interval", "10",  # noqa: E731
                      "--no-figures", "--progress", "-o", str(tmp_path / f"out{k}")]
    for trial in _trials(argv, 15, (0.05, 1.0)):
        assert trial.returncode == 130, trial.stderr[-2000:]
        assert "orchestrate run: error: interrupted" in trial.stderr
        assert "fatal" not in trial.stderr.lower() and "Traceback" not in trial.stderr
        assert "completed at" not in trial.stdout  # it was stopped, not run to the end


def _finished_rows(folder: Path) -> list[dict]:
    return [json.loads(p.read_text())["row"] for p in sorted((folder / "runs").glob("run_*.json"))]


def test_interrupted_serial_sweep_keeps_finished_runs_and_resumes(tmp_path):
    argv = lambda k: [*SWEEP, "-o", str(tmp_path / f"out{k}")]  # noqa: E731
    trials = _trials(argv, 12, (0.05, 1.5))
    for trial in trials:
        assert trial.returncode == 130, trial.stderr[-2000:]
        assert "interrupted; finished runs are kept" in trial.stderr
        assert "Traceback" not in trial.stderr and "fatal" not in trial.stderr.lower()
    folders = [tmp_path / f"out{k}" for k in range(len(trials))]
    for folder in folders:
        assert all(row["status"] == "completed" for row in _finished_rows(folder)), folder
        assert not (folder / "results.csv").exists()
    reference = subprocess.run([ORCHESTRATE, *SWEEP, "--no-progress", "-o", str(tmp_path / "whole")],
                               capture_output=True, text=True, env=ENV, timeout=300)
    assert reference.returncode == 0, reference.stderr
    expected = pd.read_csv(tmp_path / "whole" / "results.csv")
    partly_done = max(folders, key=lambda f: len(_finished_rows(f)))
    kept = len(_finished_rows(partly_done))
    resumed = subprocess.run([ORCHESTRATE, *SWEEP, "--no-progress", "-o", str(partly_done)],
                             capture_output=True, text=True, env=ENV, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert f"({RUNS - kept} executed, {kept} already in" in resumed.stdout
    pd.testing.assert_frame_equal(pd.read_csv(partly_done / "results.csv"), expected)


def test_deferred_interrupt_is_raised_at_the_check_and_at_the_end():
    steps = []
    with pytest.raises(KeyboardInterrupt):
        with defer_interrupts() as interrupts:
            os.kill(os.getpid(), signal.SIGINT)  # delivered here, but only noted
            steps.append("after the signal")
            interrupts.check()
            steps.append("never")
    assert steps == ["after the signal"]
    with pytest.raises(KeyboardInterrupt):
        with defer_interrupts():
            os.kill(os.getpid(), signal.SIGINT)
            steps.append("block ends")
    assert steps[-1] == "block ends"
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


@pytest.mark.dask
def test_interrupted_dask_sweep_exits_130_without_worker_tracebacks(tmp_path):
    argv = [*SWEEP[:-2], "--workers", "2", "--progress", "-o", str(tmp_path / "out")]
    trial = _interrupt(argv, 1.0)
    assert trial.returncode == 130, trial.stderr[-2000:]
    assert "interrupted; finished runs are kept" in trial.stderr
    assert "Traceback" not in trial.stderr and "KeyboardInterrupt" not in trial.stderr
    assert all(row["status"] == "completed" for row in _finished_rows(tmp_path / "out"))

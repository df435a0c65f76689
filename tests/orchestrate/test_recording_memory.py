"""Runaway runs: recordings that cannot fit are refused up front, memory grows with the
samples actually taken, and a step far too long for the dynamics ends with the reason."""

from __future__ import annotations

import re
import time

import numpy as np
import pytest

from orchestrate import System, simulate
from orchestrate.errors import OrchestrateError
from orchestrate.execution import Execution
from orchestrate.experiment import Experiment
from orchestrate.observers import Recorder, available_memory, check_recording_fits
from orchestrate.course.scenarios import get_scenario
from fmus import fmu_path
from tests.helpers.cli import orchestrate


def test_a_recording_larger_than_memory_is_refused_before_anything_runs(fmu_paths, tmp_path):
    out = tmp_path / "out"
    began = time.perf_counter()
    # 1e9 samples (the most a run may take) of 11 values: 96 GB, more than this machine has
    run = orchestrate("run", "quarter_car_step", "--stop", "1e5", "--step", "1e-4", "-o", str(out),
                      "--no-figures")
    assert time.perf_counter() - began < 60
    assert run.returncode == 2 and "Traceback" not in run.stderr
    for words in ("1e+09 samples", "GiB", "memory available", "--output-interval", "variables="):
        assert words in run.stderr, run.stderr
    assert not out.exists() or list(out.iterdir()) == []


def test_the_suggested_output_interval_fits_in_the_memory_available():
    available, columns, span = 2.0e6, 11, 1.0e6  # bytes, values per sample, s
    rows = 10**9
    with pytest.raises(OrchestrateError) as refused:
        check_recording_fits(rows, columns, span, available=available)
    interval = float(re.search(r"--output-interval ([0-9.e+-]+)", str(refused.value)).group(1))
    check_recording_fits(int(np.ceil(span / interval)) + 3, columns, span, available=available)
    check_recording_fits(10**4, columns, span, available=available)  # 1.8 MB: fits
    assert available_memory() > 0


def _prey_run(stop_time: float) -> Execution:
    """predator_prey that ends the run itself within 12 months (max_population reached)."""
    system = System()
    system.add("predator_prey", fmu_path("predator_prey"), parameter_set="report_text",
               parameters={"max_population": 6.1})
    return Execution(system.check(), Experiment(stop_time=stop_time, step_size=0.01))


def test_memory_grows_with_the_samples_taken_not_with_the_stop_time(fmu_paths):
    short, far = _prey_run(12.0), _prey_run(1.0e6)   # 1e8 samples of 13 values: 10 GB if preallocated
    a, b = short.run(), far.run()
    assert a.status == b.status == "terminated"
    np.testing.assert_array_equal(a.time, b.time)
    np.testing.assert_array_equal(a.values, b.values)
    row_bytes = 8 * (len(b.columns) + 1)
    assert far.recorder.nbytes <= row_bytes * Recorder.CHUNK_ROWS


def test_samples_across_many_chunks_are_kept_in_order(fmu_paths, monkeypatch):
    system = get_scenario("quarter_car_step").cases()[0].system
    whole = simulate(system, stop_time=1.0, step_size=1e-3)
    monkeypatch.setattr(Recorder, "CHUNK_ROWS", 7)   # 1001 samples: 143 chunks
    chunked = simulate(system, stop_time=1.0, step_size=1e-3)
    np.testing.assert_array_equal(chunked.time, whole.time)
    np.testing.assert_array_equal(chunked.values, whole.values)
    assert len(chunked.time) == 1001


def test_a_step_far_too_long_for_the_dynamics_ends_with_the_reason_and_the_fix(fmu_paths):
    system = get_scenario("fishing_steady").cases()[0].system
    began = time.perf_counter()
    result = simulate(system, stop_time=1e9, step_size=1e8)                 # months
    assert time.perf_counter() - began < 120             # not hours
    assert result.status == "terminated"
    assert "too long" in result.message and "communication steps of at most" in result.message
    advised = float(re.search(r"at most ([0-9.e+]+) month", result.message).group(1))
    followed = simulate(system, stop_time=2 * advised, step_size=advised)
    assert followed.status == "completed" and followed.time[-1] == pytest.approx(2 * advised)

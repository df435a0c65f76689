"""The exit guard for pythonfmu binaries (orchestrate.pythonfmu_exit)."""

from __future__ import annotations

import subprocess
import sys

from orchestrate import System, simulate
from orchestrate.pythonfmu_exit import loaded_libraries, release_pythonfmu_states


def test_release_finds_the_loaded_binaries_and_fmus_still_work(fmu_paths):
    system = System().add("fishing_input", fmu_paths["fishing_input"])
    first = simulate(system, stop_time=1.0, step_size=0.1, progress=False)
    assert any(path.endswith("fishing_input.so") for path in loaded_libraries())
    assert release_pythonfmu_states() >= 1
    # a new instance after the release makes its own interpreter state again
    second = simulate(system, stop_time=1.0, step_size=0.1, progress=False)
    assert (first.values == second.values).all()


def test_a_process_that_ran_every_unit_exits_cleanly(fmu_paths):
    """Run all four units through fmpy and orchestrate in a child that exits normally."""
    script = f"""
import orchestrate
from fmpy import simulate_fmu
for path in {[str(p) for p in fmu_paths.values()]!r}:
    simulate_fmu(path, stop_time=0.1)
"""
    for _ in range(3):
        completed = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                                   timeout=120)
        assert completed.returncode == 0, completed.stderr[-2000:]

"""The exit guard for pythonfmu binaries (orchestrate.pythonfmu_exit)."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

from fmpy import platform, sharedLibraryExtension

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


def _pythonfmu_binary_only(fmu: Path, target: Path) -> Path:
    """A copy of ``fmu`` whose binary is pythonfmu's own, without the project's front end."""
    name = fmu.stem
    front_end = f"binaries/{platform}/{name}{sharedLibraryExtension}"
    core = f"binaries/{platform}/{name}_pythonfmu{sharedLibraryExtension}"
    with zipfile.ZipFile(fmu) as old, zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as new:
        members = old.namelist()
        for item in old.infolist():
            if item.filename == front_end and core in members:
                new.writestr(item, old.read(core))
            elif item.filename != core:
                new.writestr(item, old.read(item.filename))
    return target


#: Runs the FMUs given on the command line with orchestrate, two instances each, and
#: prints "released <n>" when the exit guard runs.
RUN_AND_WATCH_THE_GUARD = """
import sys
from orchestrate import System, pythonfmu_exit, simulate

release = pythonfmu_exit.release_pythonfmu_states
def announce():
    print("released", release(), flush=True)
pythonfmu_exit.release_pythonfmu_states = announce
for path in sys.argv[1:]:
    system = System().add("a", path).add("b", path)
    simulate(system, stop_time=0.2, step_size=0.1, progress=False)
print("ran", len(sys.argv) - 1, flush=True)
"""


def _run_and_watch(*fmus: Path) -> list[str]:
    done = subprocess.run([sys.executable, "-c", RUN_AND_WATCH_THE_GUARD, *map(str, fmus)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout.splitlines()


def test_the_guard_is_installed_once_by_the_first_pythonfmu_instance(fmu_paths, tmp_path):
    plain = _pythonfmu_binary_only(fmu_paths["fishing_input"], tmp_path / "fishing_input.fmu")
    assert _run_and_watch() == ["ran 0"]  # no FMU, no guard
    assert _run_and_watch(fmu_paths["road_profile"]) == ["ran 1"]  # the front end releases it
    # one guard, for two instances of the plain FMU, releases every pythonfmu binary mapped:
    # the plain one and the core behind road_profile's front end
    assert _run_and_watch(fmu_paths["road_profile"], plain) == ["ran 2", "released 2"]


def test_a_process_that_ran_every_unit_exits_cleanly(fmu_paths, tmp_path):
    """Run all four units through orchestrate and fmpy in a child that exits normally."""
    plain = _pythonfmu_binary_only(fmu_paths["fishing_input"], tmp_path / "fishing_input.fmu")
    script = f"""
from fmpy import simulate_fmu
from orchestrate import System, simulate
simulate(System().add("fishing_input", {str(plain)!r}), stop_time=0.1, step_size=0.05, progress=False)
for path in {[str(p) for p in fmu_paths.values()]!r}:
    simulate_fmu(path, stop_time=0.1)
"""
    for _ in range(3):
        completed = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                                   timeout=120)
        assert completed.returncode == 0, completed.stderr[-2000:]

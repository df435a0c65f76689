"""Instantiating and freeing a unit again and again keeps memory bounded.

pythonfmu 0.7.0 leaked about 1.2 KB of Python objects per fmi2Instantiate
(fmus/runtime/pythonfmu_refs.py says which); tracemalloc counts every Python
allocation still alive after the cycles.
"""

from __future__ import annotations

import gc
import sys
import tracemalloc

import pytest

from fmus import UNITS

CYCLES = 1000
#: Bytes per cycle still allocated after CYCLES cycles: the leak was about 1200.  A
#: window in which a long-lived container happens to grow shows a one-off jump, so
#: the smaller of two consecutive windows is what the cycles keep.
BOUND = 100


def _grown(cycle, cycles: int) -> float:
    """Bytes per cycle that ``cycles`` calls of ``cycle`` leave allocated."""
    gc.collect()
    before = tracemalloc.take_snapshot()
    for _ in range(cycles):
        cycle()
    gc.collect()
    after = tracemalloc.take_snapshot()
    return sum(stat.size_diff for stat in after.compare_to(before, "filename")) / cycles


@pytest.mark.parametrize("name", UNITS)
def test_instantiate_free_cycles_do_not_grow_python_memory(fmu_paths, name):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    path = str(fmu_paths[name])
    description = read_model_description(path)
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=extract(path),
                    modelIdentifier=name, instanceName=name)

    def cycle() -> None:
        fmu.instantiate(loggingOn=False)
        fmu.fmi2FreeInstance(fmu.component)

    for _ in range(20):  # first imports, caches
        cycle()
    path_entries = len(sys.path)
    tracemalloc.start()
    try:
        grown = min(_grown(cycle, CYCLES), _grown(cycle, CYCLES))
    finally:
        tracemalloc.stop()
    assert grown < BOUND, f"{grown:.0f} bytes per instantiate/free cycle"
    assert len(sys.path) == path_entries  # the resources folder is not added again and again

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

CYCLES = 2000
#: Bytes per cycle still allocated after CYCLES cycles: the leak was about 1200.
BOUND = 40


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
    gc.collect()
    path_entries = len(sys.path)
    tracemalloc.start()
    try:
        before = tracemalloc.take_snapshot()
        for _ in range(CYCLES):
            cycle()
        gc.collect()
        after = tracemalloc.take_snapshot()
    finally:
        tracemalloc.stop()
    grown = sum(stat.size_diff for stat in after.compare_to(before, "filename"))
    assert grown / CYCLES < BOUND, f"{grown / CYCLES:.0f} bytes per instantiate/free cycle"
    assert len(sys.path) == path_entries  # the resources folder is not added again and again

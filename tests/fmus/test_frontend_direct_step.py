"""fmi2DoStep called by the Linux front end directly (fmus/frontend, runtime/fmi_slave.py).

The front end calls the unit's own step function through the CPython C API instead
of pythonfmu's dispatch; a counter (``fmu_course_direct_steps``) shows which steps
went that way.  Everything a host sees of a step must be what pythonfmu gives
(FMU_COURSE_PURE_PYTHONFMU=1): the statuses, the messages, fmi2Terminated and
fmi2LastSuccessfulTime, the values, bit for bit.
"""

from __future__ import annotations

import ctypes
import sys

import pytest

from tests.helpers.front_end import PURE, Unit, direct_steps

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"),
                                reason="the front end is the Linux binary")

FMI2_TERMINATED, FMI2_LAST_SUCCESSFUL_TIME = 3, 2


def step_statuses(unit: Unit) -> tuple[bool, float]:
    """fmi2GetBooleanStatus(fmi2Terminated) and fmi2GetRealStatus(fmi2LastSuccessfulTime)."""
    terminated, time = ctypes.c_int(-1), ctypes.c_double(-1.0)
    assert unit.dll.fmi2GetBooleanStatus(unit.component, FMI2_TERMINATED, ctypes.byref(terminated)) == 0
    assert unit.dll.fmi2GetRealStatus(unit.component, FMI2_LAST_SUCCESSFUL_TIME, ctypes.byref(time)) == 0
    return bool(terminated.value), time.value


def run_until_the_unit_ends_it(fmu_paths, capfd) -> dict:
    """predator_prey with a population bound the prey passes: what a host sees of the run."""
    unit = Unit(fmu_paths)
    unit.fmu.setupExperiment(startTime=0.0)
    unit.fmu.setReal([unit.vr["a1"], unit.vr["max_population"]], [10.0, 6.5])
    unit.fmu.enterInitializationMode()
    unit.fmu.exitInitializationMode()
    t, h, statuses, last_start = 0.0, 0.01, [], None
    while (not statuses or statuses[-1] == 0) and t < 12.0:
        last_start = t
        statuses.append(unit.dll.fmi2DoStep(unit.component, t, h, 1))
        t += h
    seen = {"statuses": statuses, "last_start": last_start, "after": step_statuses(unit),
            "x1": unit.real("x1").hex(), "direct": direct_steps(unit.dll, unit.component),
            "messages": capfd.readouterr().out}
    unit.free()
    return seen


def test_a_run_the_unit_ends_looks_the_same_to_the_host_both_ways(fmu_paths, monkeypatch, capfd):
    monkeypatch.delenv(PURE, raising=False)
    direct = run_until_the_unit_ends_it(fmu_paths, capfd)
    monkeypatch.setenv(PURE, "1")
    pure = run_until_the_unit_ends_it(fmu_paths, capfd)
    assert direct["direct"] == len(direct["statuses"]) and pure["direct"] == 0
    assert direct["statuses"][-1] == 2 and set(direct["statuses"][:-1]) == {0}  # fmi2Discard at the end
    # fmi2Terminated is set and the last successful time is the start of the refused step
    assert direct["after"] == (True, direct["last_start"])
    assert "6.5" in direct["messages"]  # the unit says which bound was passed
    for key in ("statuses", "last_start", "after", "x1", "messages"):
        assert direct[key] == pure[key], key


def test_the_step_statuses_after_steps_that_went_well(fmu_paths):
    """fmi2LastSuccessfulTime is the end of the last step, fmi2Terminated false."""
    unit = Unit(fmu_paths)
    unit.initialize()
    h = 1.0 / 64.0  # exact in binary: the sum of the steps is exact
    for k in range(10):
        assert unit.dll.fmi2DoStep(unit.component, k * h, h, 1) == 0
    assert step_statuses(unit) == (False, 10 * h)
    assert direct_steps(unit.dll, unit.component) == 10
    unit.free()

"""The FMI 3.0 test FMUs of ``tests/helpers/fmi3_fmus.py`` against their analytic behaviour.

Each FMU is run through ``fmpy.fmi3.FMU3Slave`` alone (no master of ours), so
these tests say what the FMUs do, not what orchestrate does with them.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from tests.helpers.fmi3_fmus import NAMES, fmi3_fmu, free, run, slave  # noqa: F401 - fixture

EVENT_TIMES = (0.3, 0.7, 1.5, 2.0)
LEVELS = (0.0, 1.5, -2.0, 4.25, 0.5)


@pytest.mark.parametrize("name", NAMES)
def test_every_fmu_validates(fmi3_fmu, name):
    assert validate_fmu(str(fmi3_fmu(name))) == []


def _level(t: float) -> tuple[float, int]:
    n = sum(1 for e in EVENT_TIMES if e <= t + 1e-9)
    return LEVELS[n], n


# -- time_events ---------------------------------------------------------------------------
def test_time_events_without_event_mode_apply_events_at_the_communication_point(fmi3_fmu):
    result = run(fmi3_fmu("time_events"), 2.5, 0.1, ["y", "n"])
    assert len(result.time) == 26 and result.status == "completed"
    for t, y, n in zip(result.time, result.values["y"], result.values["n"]):
        assert (y, n) == _level(t)
    assert result.values["y"][-1] == 0.5 and result.values["n"][-1] == 4


def test_time_events_in_event_mode_give_rows_before_and_after_each_event(fmi3_fmu):
    # step 0.25: the events 0.3 and 0.7 lie inside steps, the master shortens its steps
    # to the published next event time; 1.5 and 2.0 are communication points
    result = run(fmi3_fmu("time_events"), 2.5, 0.25, ["y", "n"], event_mode=True)
    rows = list(zip(result.time, result.values["y"], result.values["n"]))
    for j, event in enumerate(EVENT_TIMES):
        at = [(y, n) for t, y, n in rows if abs(t - event) < 1e-12]
        assert at == [(LEVELS[j], j), (LEVELS[j + 1], j + 1)], event
    distinct = sorted(set(np.round(result.time, 12)))
    assert distinct == sorted(set(np.round(np.arange(11) * 0.25, 12)) | {0.3, 0.7})
    assert len(result.time) == len(distinct) + len(EVENT_TIMES)   # one more row per event
    assert result.early_returns == []


def test_time_events_publish_the_next_event_time(fmi3_fmu):
    fmu = slave(fmi3_fmu("time_events"), event_mode=True)
    try:
        fmu.enterInitializationMode(startTime=0.0)
        fmu.exitInitializationMode()
        assert fmu.updateDiscreteStates() == (False, False, False, False, True, 0.3)
        fmu.enterStepMode()
        published = []
        time = 0.0
        for event in EVENT_TIMES:
            event_needed, terminate, early, last = fmu.doStep(time, event - time)
            assert (event_needed, terminate, early, last) == (True, False, False, event)
            assert fmu.getFloat64([1]) == [_level(event - 1e-6)[0]]     # before the event
            fmu.enterEventMode()
            need, _, _, _, defined, next_time = fmu.updateDiscreteStates()
            assert not need and fmu.getFloat64([1]) == [_level(event)[0]]
            published.append(next_time if defined else None)
            fmu.enterStepMode()
            time = event
        assert published == [0.7, 1.5, 2.0, None]
    finally:
        free(fmu)


def test_time_events_return_early_at_an_event_inside_the_step(fmi3_fmu):
    fmu = slave(fmi3_fmu("time_events"), event_mode=True, early_return=True)
    try:
        fmu.enterInitializationMode(startTime=0.0)
        fmu.exitInitializationMode()
        fmu.updateDiscreteStates()
        fmu.enterStepMode()
        assert fmu.doStep(0.0, 1.0) == (True, False, True, 0.3)
        assert fmu.getFloat64([1]) == [0.0] and fmu.getInt32([2]) == [0]
        fmu.enterEventMode()
        assert fmu.updateDiscreteStates()[4:] == (True, 0.7)
        assert fmu.getFloat64([1]) == [1.5] and fmu.getInt32([2]) == [1]
        fmu.enterStepMode()
        assert fmu.doStep(0.3, 0.2) == (False, False, False, 0.5)   # no event in (0.3, 0.5]
    finally:
        free(fmu)


def test_time_events_without_early_return_report_a_passed_event_at_the_step_end(fmi3_fmu):
    fmu = slave(fmi3_fmu("time_events"), event_mode=True, early_return=False)
    try:
        fmu.enterInitializationMode(startTime=0.0)
        fmu.exitInitializationMode()
        fmu.updateDiscreteStates()
        fmu.enterStepMode()
        assert fmu.doStep(0.0, 1.0) == (True, False, False, 1.0)
        fmu.enterEventMode()
        fmu.updateDiscreteStates()
        assert fmu.getInt32([2]) == [2] and fmu.getFloat64([1]) == [-2.0]    # 0.3 and 0.7, late
    finally:
        free(fmu)


def test_time_events_refuse_event_mode_when_not_asked_for(fmi3_fmu):
    messages = []
    fmu = slave(fmi3_fmu("time_events"), logger=lambda status, text: messages.append((status, text)))
    try:
        fmu.enterInitializationMode(startTime=0.0)
        fmu.exitInitializationMode()
        with pytest.raises(FMICallException):
            fmu.enterEventMode()
        assert messages == [(3, "fmi3EnterEventMode: instantiated with eventModeUsed=false")]
    finally:
        free(fmu)

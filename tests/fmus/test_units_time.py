"""The units' time: an FMI 2.0 independent variable ``time`` in the unit the unit counts in.

FMI 2.0 (section 2.2.7) allows one variable of causality ``independent``: Real,
continuous, without start, its unit defined in UnitDefinitions.  Its value is
the time the instance has reached: the start time after fmi2SetupExperiment,
``t + h`` after fmi2DoStep(t, h), the saved time after fmi2SetFMUstate.  The
quarter car and the road count seconds, the predator-prey model and the fishing
schedule months (the report's units).  A get of ``time`` gives that value with
the Linux front end serving it from C and with every call in Python
(FMU_COURSE_PURE_PYTHONFMU=1).
"""

from __future__ import annotations

import sys

import pytest
from fmpy import read_model_description

from fmus import UNITS
from tests.helpers.front_end import PURE, python_entries, set_mode

#: The unit of each unit's clock, as the report states it.
TIME_UNITS = {"quarter_car": "s", "road_profile": "s", "predator_prey": "month",
              "fishing_input": "month"}
#: Seconds per month: 1/12 of a Julian year of 365.25 days.
SECONDS_PER_MONTH = 365.25 * 86400 / 12


def test_every_unit_has_a_known_time_unit():
    assert set(TIME_UNITS) == set(UNITS)


@pytest.mark.parametrize("name", UNITS)
def test_time_is_the_independent_variable_in_the_units_time_unit(fmu_paths, name):
    md = read_model_description(str(fmu_paths[name]))
    independent = [v for v in md.modelVariables if v.causality == "independent"]
    assert [v.name for v in independent] == ["time"]
    time = independent[0]
    assert (time.type, time.variability, time.start, time.initial) == ("Real", "continuous", None, None)
    assert time.unit == TIME_UNITS[name]
    definition = next(u for u in md.unitDefinitions if u.name == time.unit)
    assert definition.baseUnit.s == 1
    expected_factor = {"s": 1.0, "month": SECONDS_PER_MONTH}[time.unit]
    assert definition.baseUnit.factor == pytest.approx(expected_factor, rel=1e-15)
    # time is neither an output nor an initial unknown
    indices = [u.variable.name for u in (*md.outputs, *md.initialUnknowns)]
    assert "time" not in indices


@pytest.mark.parametrize("pure", [False, True], ids=["front end", "pure pythonfmu"])
@pytest.mark.parametrize("name", UNITS)
def test_a_get_of_time_returns_the_time_reached(open_unit, monkeypatch, name, pure):
    set_mode(monkeypatch, pure)
    unit = open_unit(name)
    start, h = 2.5, 0.125  # binary fractions: t + h is exact
    assert unit.initialize(start_time=start) == 0
    assert unit.real("time") == start
    t = start
    for _ in range(8):
        assert unit.step(t, h) == 0
        t += h
        assert unit.real("time") == t
    saved = unit.fmu.getFMUstate()
    assert unit.step(t, 4 * h) == 0
    assert unit.real("time") == t + 4 * h
    unit.fmu.setFMUstate(saved)
    unit.fmu.freeFMUstate(saved)
    assert unit.real("time") == t
    # a get of time with the outputs, in one call
    outputs = [v.name for v in unit.description.modelVariables
               if v.causality == "output" and v.type == "Real"]
    values = unit.get("time", *outputs)
    assert values["time"] == t
    assert {k: v for k, v in values.items() if k != "time"} == unit.get(*outputs)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the front end is the Linux binary")
@pytest.mark.parametrize("name", UNITS)
def test_the_front_end_serves_time_without_entering_python(open_unit, monkeypatch, name):
    monkeypatch.delenv(PURE, raising=False)
    unit = open_unit(name)
    assert unit.initialize() == 0
    assert unit.step(0.0, 0.5) == 0
    before = python_entries(unit.fmu.dll, unit.fmu.component)
    assert [unit.real("time") for _ in range(3)] == [0.5] * 3
    assert python_entries(unit.fmu.dll, unit.fmu.component) == before

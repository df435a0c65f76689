"""A Result and an orchestrate error as a notebook shows them: the result's HTML
(status, time range, variables with units, first and last rows) and an error's
lines in place of a traceback (a validation error: one line per problem)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from fmus import fmu_path
from orchestrate import Result, System, ValidationError, simulate
from tests.helpers.systems import car_system, step_road


def test_a_run_shows_its_status_time_range_units_and_rows(fmu_paths):
    result = simulate(car_system(step_road(1.0, 4.0)), stop_time=2.0, step_size=0.01,
                      variables=["road_profile.y_S", "quarter_car.y_R"])
    page = result._repr_html_()
    assert "Result: completed, t = 0 … 2 s, 201 samples" in page
    # one row per variable: name, unit, first, last, min, max
    row = re.search(r"<tr><td>road_profile\.y_S</td><td>m</td>(.*?)</tr>", page)
    assert row is not None
    cells = re.findall(r"<td>(.*?)</td>", row.group(1))
    assert [float(c) for c in cells] == [0.0, 0.1, 0.0, 0.1]
    # the data: the first three and the last three samples, with a gap between
    assert "<th>quarter_car.y_R [m]</th>" in page and "<th>time [s]</th>" in page
    times = re.findall(r"<tr><td>([0-9.e+-]+)</td><td>[0-9.e+-]+</td><td>", page)
    assert [float(t) for t in times] == [0.0, 0.01, 0.02, 1.98, 1.99, 2.0]
    assert page.count("<td>…</td>") == 3


def test_a_run_an_fmu_ended_shows_why_and_its_names_are_escaped():
    result = Result(np.array([0.0, 1.0]), ["a.<x>"], np.array([[1.0], [2.0]]),
                    {"a.<x>": "month"}, "terminated", "the prey died out & the run ends",
                    {"time_unit": "month"})
    page = result._repr_html_()
    assert "Result: terminated, t = 0 … 1 month, 2 samples" in page
    assert "the prey died out &amp; the run ends" in page
    assert "<td>a.&lt;x&gt;</td><td>month</td>" in page
    assert "<x>" not in page


def test_a_validation_error_shows_as_its_list_of_problems(fmu_paths):
    system = System()
    system.add("quarter_car", fmu_path("quarter_car"))
    system.connect("quarter_car.y_A", "quarter_car.no_such_input")
    system.connect("nowhere.y", "quarter_car.y_S")
    with pytest.raises(ValidationError) as caught:
        system.check()
    lines = caught.value._render_traceback_()
    problems = caught.value.problems
    assert len(problems) >= 2
    assert lines[0] == f"ValidationError: the system has {len(problems)} problem(s):"
    assert lines[1:] == [f"  - {p}" for p in problems]
    assert not any("Traceback" in line or "File " in line for line in lines)

"""Values served by the Linux front end without entering Python (fmus/frontend, runtime/exchange.py).

Outputs are read from a buffer the unit publishes, inputs are kept there until the
next fmi2DoStep.  A counter in the front end (``fmu_course_python_entries``) shows
which calls entered Python; FMU_COURSE_PURE_PYTHONFMU=1 keeps every call in Python,
which is the reference the served values are compared with, bit for bit.
"""

from __future__ import annotations

import math
import shutil
import sys

import numpy as np
import pytest

from fmus.build import RUNTIME_DIR, build_unit
from fmus.runtime import predator_prey as pp
from tests.helpers.front_end import (PURE, Unit, c_steps, direct_steps, set_mode,
                                     stepped_quarter_car_step)

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"),
                                reason="the front end is the Linux binary")


@pytest.mark.parametrize("pure", [False, True])
def test_in_quarter_car_step_no_step_enters_python(monkeypatch, pure):
    """Pure pythonfmu: 2 doSteps, 2 gets of the outputs and 1 set of the road height a step.
    C path: both steps are made in C; the quarter car's enters Python only for the matrices
    of a step size it has not seen (a grid's steps t_{n+1} - t_n round to a few), the road
    profile's never."""
    set_mode(monkeypatch, pure)
    steps = 1500
    execution, _, entries = stepped_quarter_car_step(steps)
    slaves = execution.slaves
    direct = {name: direct_steps(s.dll, s.component) for name, s in slaves.items()}
    in_c = {name: c_steps(s.dll, s.component) for name, s in slaves.items()}
    execution.close()
    if pure:
        assert sum(entries.values()) == 5 * steps
        assert direct == in_c == {"road_profile": 0, "quarter_car": 0}
    else:
        assert entries["road_profile"] == 0 and entries["quarter_car"] <= 10
        assert direct == {"road_profile": 0, "quarter_car": 0}
        assert in_c == {"road_profile": steps, "quarter_car": steps}


def test_served_values_are_the_pure_pythonfmu_values_bit_for_bit(monkeypatch):
    """The whole quarter_car_step run (road step at 1 s inside it) both ways."""
    results = {}
    for pure in (False, True):
        if pure:
            monkeypatch.setenv(PURE, "1")
        execution, t, _ = stepped_quarter_car_step(1500)
        assert t == pytest.approx(1.5)
        results[pure] = execution.recorder.data()
        execution.close()
    (times_c, values_c), (times_py, values_py) = results[False], results[True]
    assert np.array_equal(times_c, times_py)
    assert values_c.tobytes() == values_py.tobytes()
    assert np.ptp(values_c[:, 0]) > 0.0  # something moved: the road step was seen


def check_feedthrough_after_an_input_set(unit: Unit) -> int:
    """dx1 = a1 x1 - b1 x1 x2 - c1 x1 - v1 u read right after u is set; the entries it took."""
    unit.initialize()
    p = pp.PARAMETER_SETS["report_text"]
    x1, x2 = unit.real("x1"), unit.real("x2")
    assert (x1, x2) == (p["x1_0"], p["x2_0"])
    unit.set_real("u", 50.0)
    before = unit.entries()
    dx1 = unit.real("dx1")
    entries = unit.entries() - before
    expected = p["a1"] * x1 - p["b1"] * x1 * x2 - p["c1"] * x1 - p["v1"] * 50.0
    assert math.isclose(dx1, expected, rel_tol=1e-15)
    before = unit.entries()
    assert unit.real("dx1") == dx1 and unit.real("x1") == x1
    assert unit.entries() == before  # the input is handed over (or never left): served
    unit.free()
    return entries


def test_an_affine_feedthrough_output_is_computed_in_c_from_the_new_input(fmu_paths):
    assert check_feedthrough_after_an_input_set(Unit(fmu_paths)) == 0


def test_a_feedthrough_output_without_affine_form_is_read_through_python(tmp_path):
    """A unit that does not publish the form: the read hands u over and asks Python."""
    runtime = tmp_path / "runtime"
    shutil.copytree(RUNTIME_DIR, runtime, ignore=shutil.ignore_patterns("__pycache__"))
    with open(runtime / "predator_prey.py", "a", encoding="utf-8") as source:
        source.write("\nPredatorPreyModel.affine_outputs = lambda self: {}\n"
                     "for i, name in enumerate(('dx1', 'dx2')):\n"
                     "    setattr(PredatorPreyModel, name, property(lambda self, i=i: derivatives(\n"
                     "        self.x, self.u, self._p, self.alive)[i]))\n")
    fmu = build_unit("predator_prey", tmp_path / "out", runtime_dir=runtime).path
    assert check_feedthrough_after_an_input_set(Unit({"predator_prey": fmu})) == 2  # set, get


def test_an_input_set_in_c_is_taken_by_the_next_step(fmu_paths):
    """With u = 0 the coexistence point is at rest; fishing moves it by -v1 u, -v2 u per month."""
    unit = Unit(fmu_paths)
    p = pp.PARAMETER_SETS["report_text"]
    x1_eq, x2_eq = pp.coexistence_equilibrium(p)
    for name, value in (("x1_0", x1_eq), ("x2_0", x2_eq)):
        unit.fmu.setReal([unit.vr[name]], [value])
    unit.initialize()
    unit.set_real("u", 1.0)
    before = unit.entries()
    assert unit.dll.fmi2DoStep(unit.component, 0.0, 1e-4, 1) == 0
    assert unit.entries() == before + 1
    h = 1e-4  # to first order in h the state moves by h * (-v1 u, -v2 u)
    assert unit.real("x1") == pytest.approx(x1_eq - h * p["v1"], abs=1e-9)
    assert unit.real("x2") == pytest.approx(x2_eq - h * p["v2"], abs=1e-9)
    unit.free()


def test_calls_outside_the_stepping_mode_go_to_python(fmu_paths):
    """Before initialization ends, after terminate and for non-inputs the unit decides."""
    unit = Unit(fmu_paths)
    unit.fmu.setupExperiment(startTime=0.0)
    unit.fmu.enterInitializationMode()
    for call in (lambda: unit.set_real("u", 0.0), lambda: unit.real("x1"),
                 lambda: unit.set_real("a1", 1.5)):
        before = unit.entries()
        call()
        assert unit.entries() == before + 1
    unit.fmu.exitInitializationMode()
    before = unit.entries()
    unit.set_real("u", 0.5)
    unit.real("x1")
    assert unit.entries() == before  # both served
    unit.set_real("a1", 1.5)  # a parameter: Python says whether it may change now
    assert unit.entries() > before
    before = unit.entries()
    assert unit.real("u") == 0.5 and unit.real("a1") == 1.5  # inputs and parameters served
    assert unit.entries() == before
    unit.fmu.terminate()
    before = unit.entries()
    unit.set_real("u", 0.0)
    assert unit.entries() == before + 1  # after terminate the unit decides
    unit.real("x1")
    assert unit.entries() == before + 1  # the last outputs are still served
    unit.free()


def test_a_step_refused_by_the_unit_sends_values_back_to_python(fmu_paths):
    unit = Unit(fmu_paths)
    unit.fmu.setupExperiment(startTime=0.0)
    unit.fmu.setReal([unit.vr["a1"], unit.vr["max_population"]], [10.0, 6.5])  # prey grows past it
    unit.fmu.enterInitializationMode()
    unit.fmu.exitInitializationMode()
    t, status = 0.0, 0
    while status == 0 and t < 12.0:
        status = unit.dll.fmi2DoStep(unit.component, t, 0.01, 1)
        t += 0.01
    assert status == 2  # fmi2Discard: the unit ended the run
    before = unit.entries()
    unit.set_real("u", 1.0)
    assert unit.entries() == before + 1
    unit.free()


def test_reset_starts_over_and_serves_again(fmu_paths):
    unit = Unit(fmu_paths)
    unit.initialize()
    for k in range(10):
        unit.dll.fmi2DoStep(unit.component, k * 0.01, 0.01, 1)
    unit.set_real("u", 3.0)  # pending, then dropped by the reset
    assert unit.dll.fmi2Reset(unit.component) == 0
    unit.initialize()
    p = pp.PARAMETER_SETS["report_text"]
    before = unit.entries()
    assert (unit.real("x1"), unit.real("x2")) == (p["x1_0"], p["x2_0"])
    assert unit.real("dx1") == pp.derivatives([p["x1_0"], p["x2_0"]], 0.0, p)[0]
    assert unit.entries() == before
    assert unit.dll.fmi2DoStep(unit.component, 0.0, 0.01, 1) == 0
    assert direct_steps(unit.dll, unit.component) == 11  # the new object is stepped directly too
    assert unit.real("x1") != p["x1_0"]
    unit.free()

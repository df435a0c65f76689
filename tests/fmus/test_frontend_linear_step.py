"""The quarter car's fmi2DoStep made in C by the Linux front end (fmus/frontend, runtime/linear_exchange.py).

The front end advances the exactly discretized state with the Python step's
operations in its order; a counter (``fmu_course_c_steps``) shows which steps were
made there.  Everything a host sees must be what the Python step gives
(FMU_COURSE_PURE_PYTHONFMU=1): values bit for bit, statuses, messages, FMU states.
"""

from __future__ import annotations

import ctypes
import random
import sys

import pytest

from fmus.runtime import quarter_car as qc
from tests.helpers.front_end import Unit, both_ways, c_steps

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"),
                                reason="the front end is the Linux binary")

OUTPUTS = ("y_A", "y_R", "v_A", "v_R", "a_A", "deflection", "F_tyre")


def drive(fmu_paths, parameters: dict[str, object], capfd) -> dict:
    """The quarter car with random road inputs, changing step sizes, a saved and restored
    FMU state and a serialized one: every output after every step, as hex."""
    unit = Unit(fmu_paths, "quarter_car")
    unit.fmu.setupExperiment(startTime=0.0)
    for name, value in parameters.items():
        if isinstance(value, bool):
            unit.fmu.setBoolean([unit.vr[name]], [value])
        else:
            unit.fmu.setReal([unit.vr[name]], [float(value)])
    unit.fmu.enterInitializationMode()
    unit.fmu.exitInitializationMode()
    rng = random.Random(7)
    outputs = [unit.vr[name] for name in OUTPUTS]
    seen, t, saved = [], 0.0, None
    sizes = [1e-3] * 40 + [2.5e-4] * 20 + [1e-3 / 3] * 20 + [0.0] + [0.01] * 10 + [1e-3] * 60
    for k, h in enumerate(sizes):
        unit.fmu.setReal([unit.vr["y_S"], unit.vr["dy_S"]], [rng.uniform(-0.1, 0.1), rng.uniform(-1, 1)])
        if k == 50:
            saved = unit.fmu.getFMUstate()
            t_saved = t
        if k == 120:  # back to step 50: the same steps must follow
            unit.fmu.setFMUstate(saved)
            t = t_saved
            seen.append("restored")
        status = unit.dll.fmi2DoStep(unit.component, t, h, 1)
        t += h
        seen.append((status, [v.hex() for v in unit.fmu.getReal(outputs)]))
    unit.fmu.freeFMUstate(saved)
    state = unit.fmu.getFMUstate()
    serialized = bytes(unit.fmu.serializeFMUstate(state))
    unit.fmu.freeFMUstate(state)
    made_in_c = c_steps(unit.dll, unit.component)
    unit.free()
    return {"seen": seen, "serialized": serialized, "c_steps": made_in_c,
            "messages": capfd.readouterr().out}


@pytest.mark.parametrize("parameter_set", ["report", "osp_quarter_truck"])
def test_steps_made_in_c_are_the_python_steps_bit_for_bit(fmu_paths, monkeypatch, capfd, parameter_set):
    """Fixed body and two masses (a_A from the suspension force), new step sizes, h = 0,
    a restored FMU state and the serialized state at the end."""
    parameters = {**qc.PARAMETER_SETS[parameter_set], "y_R0": 0.01, "v_A0": -0.2}
    if parameters["fixed_body"]:
        parameters.pop("v_A0")
    runs = both_ways(monkeypatch, drive, fmu_paths, parameters, capfd)
    c_run, python_run = runs[False], runs[True]
    assert python_run["c_steps"] == 0 and c_run["c_steps"] >= 150  # all but those after Python calls
    assert c_run["seen"] == python_run["seen"]
    assert c_run["serialized"] == python_run["serialized"]
    assert c_run["messages"] == python_run["messages"] == ""
    assert all(status == 0 for status, _ in (s for s in c_run["seen"] if s != "restored"))
    moved = {values[1] for _, values in (s for s in c_run["seen"] if s != "restored")}
    assert len(moved) > 100  # y_R changes from step to step


def run_to_non_finite(fmu_paths, capfd) -> dict:
    """Steps with a road height that makes the state overflow: the unit names what is not finite."""
    unit = Unit(fmu_paths, "quarter_car")
    unit.initialize()
    statuses = [unit.dll.fmi2DoStep(unit.component, k * 1e-3, 1e-3, 1) for k in range(3)]
    unit.set_real("y_S", 1e306)
    statuses += [unit.dll.fmi2DoStep(unit.component, 3e-3, 1e-3, 1)]
    seen = {"statuses": statuses, "c_steps": c_steps(unit.dll, unit.component),
            "messages": capfd.readouterr().out}
    unit.free()
    return seen


def test_a_non_finite_state_is_an_error_naming_it_in_both_paths(fmu_paths, monkeypatch, capfd):
    runs = both_ways(monkeypatch, run_to_non_finite, fmu_paths, capfd)
    assert runs[False]["statuses"] == runs[True]["statuses"] == [0, 0, 0, 3]  # fmi2Error
    assert runs[False]["c_steps"] == 3  # the last step was left to Python
    assert "F_tyre = inf not finite at t = 0.004 s" in runs[False]["messages"]
    assert runs[False]["messages"] == runs[True]["messages"]


def refused_steps(fmu_paths, capfd) -> dict:
    """:meth:`Unit.refused_steps` of the quarter car: statuses and messages."""
    unit = Unit(fmu_paths, "quarter_car")
    statuses = unit.refused_steps()
    seen = {"statuses": statuses, "y_R": unit.real("y_R").hex(), "messages": capfd.readouterr().out}
    unit.free()
    return seen


def test_refused_steps_stay_refused_with_the_same_messages(fmu_paths, monkeypatch, capfd):
    runs = both_ways(monkeypatch, refused_steps, fmu_paths, capfd)
    assert runs[False] == runs[True]
    assert runs[False]["statuses"] == [3, 0, 3, 3, 0, 3]  # a refused step leaves the unit usable
    messages = runs[False]["messages"]
    assert "fmi2DoStep is not allowed in state instantiated" in messages
    assert "differs from the time" in messages and "terminated" in messages


@pytest.mark.parametrize("parameter_set", sorted(qc.PARAMETER_SETS))
def test_the_output_forms_are_the_output_properties_bit_for_bit(parameter_set):
    """Form.at (the operations the front end makes) against the model's own properties."""
    model = qc.QuarterCarModel()
    for name, value in qc.PARAMETER_SETS[parameter_set].items():
        setattr(model, name, value)
    assert model.initialize() == []
    rng = random.Random(3)
    for _ in range(200):
        model.x = [rng.choice([0.0, -0.0, rng.uniform(-1, 1), rng.uniform(-1e3, 1e3)]) for _ in model.x]
        model.y_S = rng.uniform(-1, 1)
        plan = model.linear_step()
        for name, form in plan.outputs.items():
            assert form.at(model.x).hex() == getattr(model, name).hex(), name
        reference = plan.references["F_tyre"].at(model.x)
        assert model.affine_outputs()["F_tyre"].reference.hex() == reference.hex()


def steps_on_a_grid(fmu_paths) -> dict:
    """Steps from t = n h (not the sum of the steps, which differs in the last bits):
    the unit accepts them within its time tolerance."""
    unit = Unit(fmu_paths, "quarter_car")
    unit.initialize()
    h, seen, off_the_sum = 1e-3, [], 0
    reached = 0.0
    for n in range(300):
        off_the_sum += n * h != reached
        assert unit.dll.fmi2DoStep(unit.component, n * h, h, 1) == 0
        reached = n * h + h
        seen.append(unit.real("v_R").hex())
    last = ctypes.c_double()
    unit.dll.fmi2GetRealStatus(unit.component, 2, ctypes.byref(last))  # fmi2LastSuccessfulTime
    seen.append(last.value.hex())
    made_in_c = c_steps(unit.dll, unit.component)
    unit.free()
    return {"seen": seen, "c_steps": made_in_c, "off_the_sum": off_the_sum}


def test_steps_from_grid_points_within_the_time_tolerance_are_made_in_c(fmu_paths, monkeypatch):
    runs = both_ways(monkeypatch, steps_on_a_grid, fmu_paths)
    assert runs[False]["off_the_sum"] > 10  # the case is there
    assert runs[False]["c_steps"] == 300 and runs[True]["c_steps"] == 0
    assert runs[False]["seen"] == runs[True]["seen"]


def reset_to_other_parameters(fmu_paths) -> dict:
    """C steps with the fixed body, fmi2Reset, then two masses: the forms and matrices are
    those of the new parameters."""
    unit = Unit(fmu_paths, "quarter_car")
    seen = []
    for parameters in (qc.PARAMETER_SETS["report"], qc.PARAMETER_SETS["passenger_car"]):
        unit.fmu.setupExperiment(startTime=0.0)
        for name, value in parameters.items():
            if isinstance(value, bool):
                unit.fmu.setBoolean([unit.vr[name]], [value])
            else:
                unit.fmu.setReal([unit.vr[name]], [value])
        unit.fmu.enterInitializationMode()
        unit.fmu.exitInitializationMode()
        unit.set_real("y_S", 0.05)
        for n in range(50):
            assert unit.dll.fmi2DoStep(unit.component, n * 1e-3, 1e-3, 1) == 0
            seen.append([v.hex() for v in unit.fmu.getReal([unit.vr[name] for name in OUTPUTS])])
        assert unit.dll.fmi2Reset(unit.component) == 0
    made_in_c = c_steps(unit.dll, unit.component)
    unit.free()
    return {"seen": seen, "c_steps": made_in_c}


def test_after_reset_the_new_parameters_are_stepped_in_c(fmu_paths, monkeypatch):
    runs = both_ways(monkeypatch, reset_to_other_parameters, fmu_paths)
    assert runs[False]["c_steps"] == 100 and runs[True]["c_steps"] == 0
    assert runs[False]["seen"] == runs[True]["seen"]
    assert runs[False]["seen"][-1][0] != "0x0.0p+0"  # the body moves with two masses


def test_python_catches_up_once_after_steps_made_in_c(fmu_paths):
    """A get Python answers after C steps: one entry to bring Python's state up to date, one
    for the get; the value is the state the C steps reached."""
    unit = Unit(fmu_paths, "quarter_car")
    unit.initialize()
    for n in range(20):
        assert unit.dll.fmi2DoStep(unit.component, n * 1e-3, 1e-3, 1) == 0
    y_R = unit.real("y_R")  # served from the buffer
    before = unit.entries()
    state = unit.fmu.getFMUstate()
    assert unit.entries() == before + 2
    assert unit.set_real("y_R0", 0.5) == 3  # refused after initialization (fmi2Error)
    assert unit.entries() == before + 3  # Python is up to date: no second catch-up
    unit.fmu.setFMUstate(state)
    assert unit.real("y_R") == y_R
    unit.free()

"""The units enforce the FMI 2.0 Co-Simulation state machine (FMI 2.0.4, section 4.2.4).

Every call is made raw through fmpy's FMU2Slave, as any host would: a call that
the standard does not allow in the unit's state returns fmi2Error with a message
naming the call and the state, and changes nothing; the instance stays usable.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Error, fmi2OK

from fmus import UNITS

ERROR = fmi2Error


def _status(call, *args) -> int:
    try:
        call(*args)
    except FMICallException as error:
        return error.status
    return fmi2OK


def _car(open_unit):
    unit = open_unit("quarter_car")
    assert unit.initialize() == fmi2OK
    return unit


@pytest.mark.parametrize("name", UNITS)
def test_do_step_before_initialization_is_refused(open_unit, name):
    unit = open_unit(name)
    unit.fmu.setupExperiment(startTime=0.0)
    assert unit.step(0.0, 0.01) == ERROR
    assert any("fmi2DoStep" in m and "instantiated" in m for m in unit.messages_with("error"))
    unit.fmu.enterInitializationMode()
    assert unit.step(0.0, 0.01) == ERROR
    assert any("initializationMode" in m for m in unit.messages_with("error"))
    unit.fmu.exitInitializationMode()
    assert unit.step(0.0, 0.01) == fmi2OK  # the instance stays usable


def test_do_step_after_terminate_is_refused_and_a_reset_starts_again(open_unit):
    unit = _car(open_unit)
    assert unit.step(0.0, 0.01) == fmi2OK
    unit.fmu.terminate()
    assert unit.step(0.01, 0.01) == ERROR
    assert any("fmi2DoStep" in m and "terminated" in m for m in unit.messages_with("error"))
    assert _status(unit.fmu.terminate) == ERROR  # once
    unit.fmu.reset()
    assert unit.initialize() == fmi2OK
    assert unit.step(0.0, 0.01) == fmi2OK


def test_a_negative_step_is_refused_and_changes_nothing(open_unit):
    unit = _car(open_unit)
    assert unit.step(0.0, 0.5) == fmi2OK
    before = unit.outputs()
    assert unit.step(0.5, -0.25) == ERROR
    assert any("communicationStepSize = -0.25" in m for m in unit.messages_with("error"))
    assert unit.outputs() == before
    assert unit.step(0.5, float("nan")) == ERROR
    assert unit.step(0.5, 0.25) == fmi2OK


def test_time_going_backwards_or_jumping_ahead_is_refused(open_unit, grid):
    unit = _car(open_unit)
    reference = _car(open_unit)
    for t in grid(0.3, 0.1)[:-1]:
        assert unit.step(t, 0.1) == fmi2OK and reference.step(t, 0.1) == fmi2OK
    assert unit.step(0.1, 0.1) == ERROR   # back in time
    assert unit.step(0.5, 0.1) == ERROR   # a gap
    messages = unit.messages_with("error")
    assert any("currentCommunicationPoint = 0.1" in m and "0.3" in m for m in messages)
    assert unit.outputs() == reference.outputs()
    assert unit.step(0.30000000000000004, 0.1) == fmi2OK  # rounding of a grid is no gap


def test_fmu_state_carries_the_time_so_a_master_can_step_again_from_it(open_unit):
    unit = _car(open_unit)
    assert unit.step(0.0, 0.1) == fmi2OK
    state = unit.fmu.getFMUstate()
    assert unit.step(0.1, 0.1) == fmi2OK
    after_two = unit.outputs()
    unit.fmu.setFMUstate(state)
    assert unit.step(0.2, 0.1) == ERROR     # the restored instance is at t = 0.1
    assert unit.step(0.1, 0.1) == fmi2OK
    assert unit.outputs() == after_two
    unit.fmu.freeFMUstate(state)


def test_parameters_set_after_initialization_are_refused_inputs_are_not(open_unit):
    unit = _car(open_unit)
    reference = _car(open_unit)
    vr = unit.variables["m_R"].valueReference
    assert _status(unit.fmu.setReal, [vr], [1.0]) == ERROR
    assert any("fmi2SetReal" in m and "m_R" in m and "stepComplete" in m
               for m in unit.messages_with("error"))
    assert unit.get("m_R")["m_R"] == 60.0
    for instance in (unit, reference):
        instance.set(y_S=0.05)                  # an input: allowed
        assert instance.step(0.0, 0.5) == fmi2OK
    assert unit.outputs() == reference.outputs()  # the refused mass changed nothing
    seed = open_unit("road_profile")
    assert seed.initialize() == fmi2OK
    vr = seed.variables["seed"].valueReference
    assert _status(seed.fmu.setInteger, [vr], [7]) == ERROR


def test_calls_out_of_order_during_set_up_are_refused(open_unit):
    unit = open_unit("quarter_car")
    unit.fmu.setupExperiment(startTime=0.0)
    assert _status(unit.fmu.exitInitializationMode) == ERROR
    unit.fmu.enterInitializationMode()
    assert _status(unit.fmu.enterInitializationMode) == ERROR
    assert _status(unit.fmu.setupExperiment, None, 0.0) == ERROR
    assert any("fmi2SetupExperiment" in m and "initializationMode" in m
               for m in unit.messages_with("error"))
    unit.fmu.exitInitializationMode()
    assert unit.step(0.0, 0.01) == fmi2OK


@pytest.mark.parametrize("name", UNITS)
def test_freeing_an_instance_twice_does_not_crash_the_host(fmu_paths, name):
    script = textwrap.dedent(f"""
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave
        path = {str(fmu_paths[name])!r}
        md = read_model_description(path)
        folder = extract(path)
        for i in range(3):
            unit = FMU2Slave(guid=md.guid, unzipDirectory=folder,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=f"i{{i}}")
            unit.instantiate()
            unit.setupExperiment(startTime=0.0)
            unit.enterInitializationMode()
            unit.exitInitializationMode()
            unit.doStep(0.0, 0.01)
            unit.terminate()
            unit.fmi2FreeInstance(unit.component)
            unit.fmi2FreeInstance(unit.component)
        print("still running")
        """)
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert "still running" in run.stdout

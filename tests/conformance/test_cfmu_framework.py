"""The C test-FMU framework itself: a valid FMI 2.0 CS FMU with the standard's behaviour.

Checked on the first-order lag model, whose exact solution is known: fmpy
validates the FMU, ``fmpy.simulate_fmu`` follows ``u + (x0 - u) exp(-t/T)``,
FMU state save/restore and serialization continue bit for bit, and calls out of
the FMI 2.0 state machine return fmi2Error.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu


def test_the_fmu_validates(c_fmu):
    assert validate_fmu(str(c_fmu("first_order_lag"))) == []


def test_fmpy_simulation_follows_the_exact_solution(c_fmu):
    result = simulate_fmu(str(c_fmu("first_order_lag")), stop_time=5.0, step_size=0.1,
                          start_values={"T": 0.5, "x0": 2.0, "u": -1.0})
    exact = -1.0 + (2.0 + 1.0) * np.exp(-result["time"] / 0.5)
    assert np.max(np.abs(result["y"] - exact)) < 1e-14


def _slave(path, tmp_path):
    from fmpy import extract

    description = read_model_description(str(path))
    slave = FMU2Slave(guid=description.guid, unzipDirectory=extract(str(path), str(tmp_path / "x")),
                      modelIdentifier="first_order_lag", instanceName="lag")
    slave.instantiate()
    return slave


def test_state_restore_and_serialization_continue_bit_for_bit(c_fmu, tmp_path):
    slave = _slave(c_fmu("first_order_lag"), tmp_path)
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.setReal([3], [1.5])
    slave.exitInitializationMode()
    for k in range(3):
        slave.doStep(k * 0.1, 0.1)
    state = slave.getFMUstate()
    serialized = slave.serializeFMUstate(state)
    slave.doStep(0.3, 0.1)
    after = slave.getReal([1])[0]
    slave.setFMUstate(state)
    slave.doStep(0.3, 0.1)
    assert slave.getReal([1])[0] == after
    restored = slave.deSerializeFMUstate(serialized)
    slave.setFMUstate(restored)
    slave.doStep(0.3, 0.1)
    assert slave.getReal([1])[0] == after
    assert after == pytest.approx(1.0 + 0.5 * math.exp(-0.4), abs=1e-15)
    slave.freeFMUstate(state)
    slave.freeFMUstate(restored)
    slave.terminate()
    slave.freeInstance()


def test_calls_out_of_the_state_machine_are_refused(c_fmu, tmp_path):
    slave = _slave(c_fmu("first_order_lag"), tmp_path)
    with pytest.raises(FMICallException):
        slave.doStep(0.0, 0.1)  # before initialization
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    with pytest.raises(FMICallException):
        slave.doStep(0.0, -0.1)  # negative step
    slave.doStep(0.0, 0.1)
    with pytest.raises(FMICallException):
        slave.doStep(0.0, 0.1)  # time going backwards
    with pytest.raises(FMICallException):
        slave.getReal([99])  # no such value reference
    slave.terminate()
    slave.freeInstance()

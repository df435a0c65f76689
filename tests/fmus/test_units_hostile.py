"""Hostile input: every call returns, and a step or call the unit cannot make is fmi2Error
with a message naming it, not a hang, a crash or fmi2Fatal.

A call that could hang or crash runs in a subprocess with a timeout.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

TIMEOUT = 120  # s; a call that does not return fails the test instead of hanging it

#: A script run in a subprocess: instantiates ``unit`` (first argument: the FMU), logs every
#: message as ``LOG <status> <text>``; the test's code follows it, with ``s``, ``dll``, ``c``
#: and ``vr`` (value references by name) defined.
PRELUDE = """
import ctypes, sys
from fmpy import extract, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2FMUstate)
path = sys.argv[1]
d = read_model_description(path)
vr = {v.name: v.valueReference for v in d.modelVariables}
def log(env, name, status, category, message):
    print("LOG", status, message.decode(), flush=True)
libc = ctypes.CDLL(None)
libc.calloc.restype = ctypes.c_void_p
libc.calloc.argtypes = [ctypes.c_size_t, ctypes.c_size_t]
libc.free.argtypes = [ctypes.c_void_p]
callbacks = fmi2CallbackFunctions()
callbacks.logger = fmi2CallbackLoggerTYPE(log)
callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(libc.calloc)
callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(libc.free)
s = FMU2Slave(guid=d.guid, unzipDirectory=extract(path), modelIdentifier=d.coSimulation.modelIdentifier)
s.instantiate(callbacks=callbacks, loggingOn=True)
dll, c = s.dll, s.component
def real(name):
    value = ctypes.c_double()
    dll.fmi2GetReal(c, (ctypes.c_uint * 1)(vr[name]), 1, ctypes.byref(value))
    return value.value
def set_real(name, value):
    return dll.fmi2SetReal(c, (ctypes.c_uint * 1)(vr[name]), 1, (ctypes.c_double * 1)(value))
"""


def run_unit(fmu, code: str, pure: bool = False) -> tuple[list[str], list[tuple[int, str]]]:
    """Run PRELUDE + ``code`` on ``fmu`` in a subprocess (``pure``: without the front end's C
    paths): its printed lines (without the log) and the logged messages as (status, text);
    fails if it hangs or crashes."""
    env = {**os.environ, "FMU_COURSE_PURE_PYTHONFMU": "1" if pure else "0"}
    completed = subprocess.run([sys.executable, "-c", PRELUDE + code, str(fmu)],
                               capture_output=True, text=True, timeout=TIMEOUT, env=env)
    assert completed.returncode == 0, (completed.returncode, completed.stdout[-2000:],
                                       completed.stderr[-2000:])
    lines = completed.stdout.splitlines()
    logged = [(int(line.split(" ", 2)[1]), line.split(" ", 2)[2]) for line in lines
              if line.startswith("LOG ")]
    return [line for line in lines if not line.startswith("LOG ")], logged


# -- a unit that never returns -------------------------------------------------------------
def test_expm_of_a_matrix_that_is_not_finite_raises_instead_of_looping():
    code = """
from fmus.runtime.linalg import expm
try:
    expm([[float("inf"), 0.0], [0.0, 1.0]])
except FloatingPointError as error:
    print(error)
print(len(expm([[1.7e308, 0.0], [0.0, 0.0]])))  # the largest finite norm ends too
"""
    completed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                               timeout=TIMEOUT, cwd=ROOT)
    assert completed.stdout.splitlines() == [
        "the matrix exponential of a matrix of norm inf is not finite", "2"]


@pytest.mark.parametrize("h, parameters", [
    (1.7e308, {}),
    (1e304, {"m_R": 1.0, "c_R": 1e7, "c_A": 1e7}),
    (1e304, {"m_R": 1.0, "c_R": 1e7, "c_A": 1e7, "fixed_body": False}),
    (1e290, {"m_R": 1.0, "c_R": 1.0, "c_A": 1.0, "d": 0.0}),  # a step the C path would make
])
@pytest.mark.parametrize("pure", [False, True])
def test_a_quarter_car_step_too_long_to_discretize_is_fmi2error_naming_it(fmu_paths, h, parameters,
                                                                         pure):
    code = f"""
dll.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
dll.fmi2EnterInitializationMode(c)
for name, value in {parameters!r}.items():
    if name == "fixed_body":
        dll.fmi2SetBoolean(c, (ctypes.c_uint * 1)(vr[name]), 1, (ctypes.c_int * 1)(value))
    else:
        set_real(name, value)
print("init", dll.fmi2ExitInitializationMode(c))
print("long", dll.fmi2DoStep(c, 0.0, {h!r}, 1))
print("short", dll.fmi2DoStep(c, 0.0, 0.001, 1), real("y_R"))
"""
    printed, logged = run_unit(fmu_paths["quarter_car"], code, pure)
    assert printed[:2] == ["init 0", "long 3"]  # fmi2Error
    assert printed[2].startswith("short 0 ")  # the instance is left at t = 0, usable
    errors = [text for status, text in logged if status == 3]
    assert errors == [f"step from t = 0.0 failed: StepTooLong: the step of h = {h!r} s is too long: "
                      "its discretization exp(A h) is not finite; take shorter communication steps"]


def test_a_step_whose_end_is_not_a_finite_time_is_refused(open_unit):
    unit = open_unit("fishing_input")
    assert unit.initialize(start_time=1e308) == 0
    assert unit.step(1e308, 1.7e308) == 3
    assert unit.messages_with("error") == [
        "fmi2DoStep: the step from 1e+308 over 1.7e+308 ends at inf, not a finite time"]


# -- a non-finite input ---------------------------------------------------------------------
@pytest.mark.parametrize("unit_name, name", [("predator_prey", "u"), ("quarter_car", "y_S"),
                                             ("quarter_car", "dy_S")])
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_a_non_finite_input_is_fmi2error_naming_it(open_unit, unit_name, name, value):
    unit = open_unit(unit_name)
    assert unit.initialize() == 0
    assert unit.step(0.0, 0.01) == 0
    unit.set(**{name: value})
    assert unit.step(0.01, 0.01) == 3  # fmi2Error
    assert unit.messages_with("error") == [
        f"fmi2DoStep: input {name} = {value!r} is not a finite number: the step from t = 0.01 "
        "is refused"]
    unit.set(**{name: 0.0})
    assert unit.step(0.01, 0.01) == 0  # the instance is still at t = 0.01, and steps


# -- the units after misuse ------------------------------------------------------------------
UNITS = ("quarter_car", "predator_prey", "road_profile", "fishing_input")


@pytest.mark.parametrize("unit_name", UNITS)
def test_every_call_after_fmi2freeinstance_is_fmi2error_and_logs_nothing(fmu_paths, unit_name):
    code = """
dll.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
dll.fmi2EnterInitializationMode(c)
dll.fmi2ExitInitializationMode(c)
print("step", dll.fmi2DoStep(c, 0.0, 0.01, 1))
dll.fmi2FreeInstance(c)
print("freed")
vrs, n = (ctypes.c_uint * 1)(0), 1
real, integer, state = ctypes.c_double(), ctypes.c_int(), fmi2FMUstate()
calls = {
    "fmi2SetupExperiment": lambda: dll.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
    "fmi2EnterInitializationMode": lambda: dll.fmi2EnterInitializationMode(c),
    "fmi2ExitInitializationMode": lambda: dll.fmi2ExitInitializationMode(c),
    "fmi2DoStep": lambda: dll.fmi2DoStep(c, 0.01, 0.01, 1),
    "fmi2GetReal": lambda: dll.fmi2GetReal(c, vrs, n, ctypes.byref(real)),
    "fmi2SetReal": lambda: dll.fmi2SetReal(c, vrs, n, (ctypes.c_double * 1)(1.0)),
    "fmi2GetInteger": lambda: dll.fmi2GetInteger(c, vrs, n, ctypes.byref(integer)),
    "fmi2GetBoolean": lambda: dll.fmi2GetBoolean(c, vrs, n, ctypes.byref(integer)),
    "fmi2GetFMUstate": lambda: dll.fmi2GetFMUstate(c, ctypes.byref(state)),
    "fmi2SetDebugLogging": lambda: dll.fmi2SetDebugLogging(c, 1, 0, None),
    "fmi2GetBooleanStatus": lambda: dll.fmi2GetBooleanStatus(c, 2, ctypes.byref(integer)),
    "fmi2GetRealStatus": lambda: dll.fmi2GetRealStatus(c, 2, ctypes.byref(real)),
    "fmi2Terminate": lambda: dll.fmi2Terminate(c),
    "fmi2Reset": lambda: dll.fmi2Reset(c),
}
for name, call in calls.items():
    print(name, call(), flush=True)
dll.fmi2FreeInstance(c)
print("freed again")
"""
    printed, logged = run_unit(fmu_paths[unit_name], code)
    assert printed[:2] == ["step 0", "freed"] and printed[-1] == "freed again"
    assert all(line.endswith(" 3") for line in printed[2:-1]), printed  # fmi2Error
    assert len(printed) == 17
    assert logged == []  # nothing to the callback of a freed instance


STATE_MISUSE = {
    "null": ("print('misuse', dll.fmi2SetFMUstate(c, None))",
             "fmi2SetFMUstate: the FMUstate is NULL: pass one from fmi2GetFMUstate or "
             "fmi2DeSerializeFMUstate"),
    "garbage": ("print('misuse', dll.fmi2DeSerializeFMUstate(c, bytes([0, 255, 97, 98, 123]), 5, "
                "ctypes.byref(fmi2FMUstate())))",
                "fmi2DeSerializeFMUstate: the 5 bytes are not an FMU state serialized by this unit "
                "(UnicodeDecodeError: 'utf-8' codec can't decode byte 0xff in position 1: invalid "
                "start byte)"),
    "json": ("print('misuse', dll.fmi2DeSerializeFMUstate(c, b'[1, 2]', 6, "
             "ctypes.byref(fmi2FMUstate())))",
             "fmi2DeSerializeFMUstate: the 6 bytes are not an FMU state serialized by this unit "
             "(ValueError: not a JSON object with the unit's model, refusal and lifecycle)"),
    "empty": ("print('misuse', dll.fmi2DeSerializeFMUstate(c, b'', 0, ctypes.byref(fmi2FMUstate())))",
              "fmi2DeSerializeFMUstate: the buffer is empty (JSONDecodeError: Expecting value: "
              "line 1 column 1 (char 0))"),
}


@pytest.mark.parametrize("unit_name", UNITS)
@pytest.mark.parametrize("misuse", sorted(STATE_MISUSE))
def test_a_bad_fmu_state_is_fmi2error_naming_the_call_and_the_instance_stays_usable(
        fmu_paths, unit_name, misuse):
    call, message = STATE_MISUSE[misuse]
    code = f"""
dll.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
dll.fmi2EnterInitializationMode(c)
dll.fmi2ExitInitializationMode(c)
{call}
state = fmi2FMUstate()
print("get", dll.fmi2GetFMUstate(c, ctypes.byref(state)))
print("step", dll.fmi2DoStep(c, 0.0, 0.01, 1))
print("set", dll.fmi2SetFMUstate(c, state))
print("step again", dll.fmi2DoStep(c, 0.0, 0.01, 1))
print("get again", dll.fmi2GetFMUstate(c, ctypes.byref(state)))
print("free state", dll.fmi2FreeFMUstate(c, ctypes.byref(state)))
dll.fmi2Terminate(c)
dll.fmi2FreeInstance(c)
"""
    printed, logged = run_unit(fmu_paths[unit_name], code)
    assert printed == ["misuse 3", "get 0", "step 0", "set 0", "step again 0", "get again 0",
                       "free state 0"]
    assert [text for status, text in logged if status >= 3] == [message]

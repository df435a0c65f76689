"""The FMI 3.0 units under misuse: the state machine, bad parameters, functions they do not need,
wrong types and foreign states are refused with fmi3Error and a message, never a crash; FMU
states restore a run exactly."""

from __future__ import annotations

import ctypes

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import fmi3Error

from fmus import UNITS, unit_module
from tests.fmus.test_units_fmi3_events import Step
from tests.helpers.units3 import Unit3

#: Functions of the FMI 3.0 API the Co-Simulation units do not need.
NOT_NEEDED = (
    *(f"fmi3{direction}{t}" for direction in ("Get", "Set")
      for t in ("Float32", "Int8", "UInt8", "Int16", "UInt16", "UInt32", "Int64", "UInt64", "Binary", "Clock")),
    "fmi3GetIntervalDecimal", "fmi3GetIntervalFraction", "fmi3GetShiftDecimal", "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal", "fmi3SetIntervalFraction", "fmi3SetShiftDecimal", "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates", "fmi3ActivateModelPartition", "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies", "fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative",
    "fmi3GetOutputDerivatives", "fmi3EnterConfigurationMode", "fmi3ExitConfigurationMode",
    "fmi3EnterContinuousTimeMode", "fmi3CompletedIntegratorStep", "fmi3SetTime", "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives", "fmi3GetEventIndicators", "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates", "fmi3GetNumberOfEventIndicators", "fmi3GetNumberOfContinuousStates",
)


def _refused(unit: Unit3, call, *args) -> str:
    """Make ``call``, expect fmi3Error; the one error message it logged."""
    before = len(unit.errors())
    with pytest.raises(FMICallException) as raised:
        call(*args)
    assert raised.value.status == fmi3Error
    new = unit.errors()[before:]
    assert len(new) == 1, new
    return new[0]


def test_the_state_machine_refuses_calls_out_of_order_naming_call_and_mode(unit3):
    unit = unit3("quarter_car")
    step = Step(unit)
    fmu = unit.fmu
    assert step(0.0, 0.1) == fmi3Error
    assert unit.errors()[-1].startswith("fmi3DoStep is not allowed in Instantiated: call it in Step Mode")
    assert _refused(unit, fmu.getFloat64, unit.vr("y_A")).startswith("fmi3GetFloat64 is not allowed in Instantiated")
    assert "not allowed in Instantiated" in _refused(unit, fmu.exitInitializationMode)
    assert "not allowed in Instantiated" in _refused(unit, fmu.enterStepMode)
    fmu.enterInitializationMode()
    assert "fmi3EnterInitializationMode is not allowed in Initialization Mode" in _refused(
        unit, fmu.enterInitializationMode)
    assert "fmi3Terminate is not allowed in Initialization Mode" in _refused(unit, fmu.terminate)
    fmu.exitInitializationMode()
    message = _refused(unit, fmu.enterEventMode)
    assert message == ("fmi3EnterEventMode: unit3 was instantiated with eventModeUsed = false "
                       "(quarter_car has no events: hasEventMode is false)")
    assert "fmi3UpdateDiscreteStates is not allowed in Step Mode" in _refused(unit, fmu.updateDiscreteStates)
    assert _refused(unit, lambda: unit.set(m_A=300.0)) == (
        "fmi3SetFloat64: cannot set parameter m_A in Step Mode: parameters are fixed after "
        "fmi3ExitInitializationMode: set them before it, or call fmi3Reset first")
    assert _refused(unit, lambda: unit.set(y_A=1.0)) == (
        "fmi3SetFloat64: y_A is an output: only parameters and inputs can be set")
    assert step(0.0, 0.1) == 0
    assert step(0.5, 0.1) == fmi3Error  # from a time the instance has not reached
    assert unit.errors()[-1].startswith("fmi3DoStep: currentCommunicationPoint = 0.5 differs from the time 0.1")
    fmu.terminate()
    assert "fmi3DoStep is not allowed in Terminated" in (step(0.1, 0.1), unit.errors()[-1])[1]
    assert "fmi3Terminate is not allowed in Terminated" in _refused(unit, fmu.terminate)
    assert _refused(unit, lambda: unit.set(y_S=0.1)).startswith("fmi3SetFloat64: cannot set y_S in Terminated")
    assert unit.get("y_A") == unit.get("y_A")  # outputs stay readable
    fmu.reset()  # and the instance starts again
    unit.initialize(m_A=300.0)
    assert step(0.0, 0.1) == 0 and unit.get("m_A") == 300.0


def test_event_mode_calls_follow_the_state_machine(unit3):
    unit = unit3("road_profile", event_mode=True)
    unit.initialize()
    assert "fmi3DoStep is not allowed in Event Mode" in (Step(unit)(0.0, 0.1), unit.errors()[-1])[1]
    assert "fmi3EnterEventMode is not allowed in Event Mode" in _refused(unit, unit.fmu.enterEventMode)
    unit.fmu.updateDiscreteStates()
    unit.fmu.enterStepMode()
    assert Step(unit)(0.0, 0.1) == 0


def _bad_parameter(name: str):
    """A parameter of ``name`` with a lower bound, and a value below it."""
    for v in unit_module(name).SPEC.by_causality("parameter"):
        if v.type == "Real" and v.minimum is not None:
            return v, v.minimum - 1.0
    raise AssertionError(f"{name} has no bounded parameter")


@pytest.mark.parametrize("name", UNITS)
def test_a_non_physical_parameter_is_refused_naming_it_and_its_range(unit3, name):
    unit = unit3(name)
    variable, value = _bad_parameter(name)
    unit.fmu.enterInitializationMode()
    unit.set(**{variable.name: value})
    message = _refused(unit, unit.fmu.exitInitializationMode)
    assert message == variable.check(value)
    assert f"parameter {variable.name} = " in message and "it must be" in message
    assert "fmi3DoStep is not allowed in Initialization Mode" in (Step(unit)(0.0, 0.1), unit.errors()[-1])[1]
    unit.fmu.reset()  # the instance stays usable
    unit.initialize()
    assert Step(unit)(0.0, unit_module(name).SPEC.step_size) == 0


@pytest.mark.parametrize("function", NOT_NEEDED)
def test_functions_the_unit_does_not_need_return_error_with_a_message(unit3, function):
    unit = unit3("predator_prey")
    unit.initialize()
    address = ctypes.cast(getattr(unit.fmu.dll, function), ctypes.c_void_p).value
    call = ctypes.CFUNCTYPE(ctypes.c_int, *[ctypes.c_void_p] * 10)(address)
    zeros = [None] * 9  # every pointer NULL, every count 0: the function must not read them
    assert call(unit.fmu.component, *zeros) == fmi3Error
    assert len(unit.errors()) == 1 and unit.errors()[0].startswith(f"{function}: ")
    assert unit.get("x1") == unit_module("predator_prey").SPEC.variable("x1_0").start  # untouched, alive


def test_other_interface_types_are_refused_at_instantiation(unit3):
    unit = unit3("quarter_car")
    messages = []
    callback = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)(
        lambda env, status, category, message: messages.append(message.decode()))
    me = unit.fmu.dll.fmi3InstantiateModelExchange
    me.restype = ctypes.c_void_p
    assert me(b"me", b"", b"", False, False, None, callback) is None
    assert messages == ["fmi3InstantiateModelExchange: quarter_car is a Co-Simulation FMU only: "
                        "use fmi3InstantiateCoSimulation"]


def test_wrong_types_unknown_references_and_array_sizes_are_refused(unit3):
    unit = unit3("predator_prey")
    unit.initialize()
    fmu = unit.fmu
    assert _refused(unit, fmu.getFloat64, unit.vr("prey_extinct")) == (
        "fmi3GetFloat64: prey_extinct (value reference 18) is a Boolean variable: use fmi3GetBoolean "
        "or fmi3SetBoolean")
    count = len(unit.variables)
    assert _refused(unit, fmu.getFloat64, [count]) == (
        f"fmi3GetFloat64: value reference {count} is not a variable of predator_prey "
        f"(its value references are 0 to {count - 1})")
    assert "2 values for 1 value references" in _refused(unit, fmu.getFloat64, unit.vr("x1"), 2)
    assert fmu.getBoolean(unit.vr("prey_extinct", "predator_extinct")) == [False, False]


def test_fmu_state_get_set_and_serialized_restores_the_run_bit_for_bit(unit3):
    unit = unit3("predator_prey", event_mode=True)
    unit.initialize(v1=0.05, v2=0.05)
    unit.fmu.updateDiscreteStates()
    unit.fmu.enterStepMode()
    unit.set(u=1.0)
    step = Step(unit)
    for k in range(5):
        assert step(k * 0.5, 0.5) == 0
    state = unit.fmu.getFMUState()
    serialized = unit.fmu.serializeFMUState(state)
    names = ("x1", "x2", "dx1", "time")
    ahead = []
    for k in range(5, 10):
        assert step(k * 0.5, 0.5) == 0
        ahead.append([unit.get(n) for n in names])
    unit.fmu.enterEventMode()  # a state taken in Step Mode brings the instance back to Step Mode
    for restore in (lambda: unit.fmu.setFMUState(state),
                    lambda: unit.fmu.setFMUState(unit.fmu.deserializeFMUState(serialized))):
        restore()
        again = []
        for k in range(5, 10):
            assert step(k * 0.5, 0.5) == 0
            again.append([unit.get(n) for n in names])
        assert again == ahead
    unit.fmu.freeFMUState(state)


def test_a_foreign_serialized_state_is_refused(unit3):
    unit = unit3("quarter_car")
    unit.initialize()
    message = _refused(unit, unit.fmu.deserializeFMUState, b"not a state of this unit")
    assert message == ("fmi3DeserializeFMUState: the 24 bytes are not an FMU state serialized by the "
                       "FMI 3 build of quarter_car")

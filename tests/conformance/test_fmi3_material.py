"""The FMI 3.0 test FMUs of ``tests/helpers/fmi3_fmus.py`` against their analytic behaviour.

Each FMU is run through ``fmpy.fmi3.FMU3Slave`` alone (no master of ours), so
these tests say what the FMUs do, not what orchestrate does with them.
"""

from __future__ import annotations

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from tests.helpers.fmi3_fmus import NAMES, free, run, slave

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


# -- bouncing_ball ---------------------------------------------------------------------------
#: (start of flight [s], its initial upward speed [m/s], starting height [m]) for g = 10, e = 0.5, h0 = 5.
FLIGHTS = ((0.0, 0.0, 5.0), (1.0, 5.0, 0.0), (2.0, 2.5, 0.0), (2.5, 1.25, 0.0))
IMPACTS = (1.0, 2.0, 2.5, 2.75)


def _ball(t: float) -> tuple[float, float]:
    """Exact height and velocity of the ball (after the bounce at an impact time)."""
    if t >= IMPACTS[-1] - 1e-12:
        return 0.0, 0.0
    start, speed, height = [f for f in FLIGHTS if f[0] <= t + 1e-12][-1]
    s = t - start
    return height + speed * s - 5.0 * s * s, speed - 10.0 * s


@pytest.mark.parametrize("step", [0.1, 0.3])
@pytest.mark.parametrize("early_return", [False, True])
@pytest.mark.parametrize("event_mode", [False, True])
def test_bouncing_ball_follows_the_exact_trajectory(fmi3_fmu, event_mode, early_return, step):
    result = run(fmi3_fmu("bouncing_ball"), 3.0, step, ["h", "v"], event_mode=event_mode,
                 early_return=early_return)
    rows = list(zip(result.time, result.values["h"], result.values["v"]))
    expected = [_ball(t) for t, _, _ in rows]
    # rows before an Event Mode bounce carry the impact velocity; compare the rows after it
    after = [k for k in range(len(rows)) if k + 1 == len(rows) or rows[k + 1][0] != rows[k][0]]
    assert max(abs(rows[k][1] - expected[k][0]) for k in after) < 1e-12
    assert max(abs(rows[k][2] - expected[k][1]) for k in after) < 1e-12
    if early_return:
        inside = [t for t in IMPACTS if abs(t / step - round(t / step)) > 1e-9]
        assert np.allclose(result.early_returns, inside, rtol=0, atol=1e-12)
    else:
        assert result.early_returns == []
    if event_mode:
        before = [(t, v) for k, (t, h, v) in enumerate(rows) if k + 1 < len(rows) and rows[k + 1][0] == t]
        reached = [t for t in IMPACTS if early_return or abs(t / step - round(t / step)) < 1e-9]
        assert np.allclose([t for t, _ in before], reached, rtol=0, atol=1e-12)
        speeds = {1.0: -10.0, 2.0: -5.0, 2.5: -2.5, 2.75: -1.25}
        assert all(abs(v - speeds[round(t, 6)]) < 1e-12 for t, v in before)


def test_bouncing_ball_restores_a_saved_state(fmi3_fmu):
    fmu = slave(fmi3_fmu("bouncing_ball"), early_return=True)
    try:
        fmu.enterInitializationMode(startTime=0.0)
        fmu.exitInitializationMode()
        fmu.doStep(0.0, 0.5)
        state = fmu.getFMUState()
        first = [fmu.doStep(0.5, 1.0), fmu.getFloat64([1, 2])]
        fmu.setFMUState(state)
        again = [fmu.doStep(0.5, 1.0), fmu.getFloat64([1, 2])]
        assert first == again and first[0][2:] == (True, 1.0) and first[1] == [0.0, 5.0]
        fmu.freeFMUState(state)
    finally:
        free(fmu)


# -- stop_at -----------------------------------------------------------------------------------
@pytest.mark.parametrize("step, early_return, last_rows", [
    (0.25, False, [(0.5, 1.0), (0.75, 1.5)]),       # a step ends at t_stop
    (0.1, False, [(0.7, 1.4), (0.75, 1.5)]),        # the step 0.7 -> 0.8 stops at 0.75
    (0.2, True, [(0.6, 1.2), (0.75, 1.5)]),         # ... and says earlyReturn when allowed
])
def test_stop_at_terminates_at_t_stop(fmi3_fmu, step, early_return, last_rows):
    result = run(fmi3_fmu("stop_at"), 2.0, step, ["x"], early_return=early_return)
    assert result.status == "terminated"
    rows = list(zip(result.time, result.values["x"]))
    assert all(abs(x - 2.0 * t) < 1e-15 for t, x in rows)
    assert rows[-1] == (0.75, 1.5)
    assert abs(rows[-2][0] - last_rows[0][0]) < 1e-12 and abs(rows[-2][1] - last_rows[0][1]) < 1e-12
    assert result.early_returns == ([0.75] if early_return and abs(0.75 / step - round(0.75 / step)) > 1e-9 else [])


def test_stop_at_refuses_a_step_after_the_end(fmi3_fmu):
    messages = []
    fmu = slave(fmi3_fmu("stop_at"), logger=lambda status, text: messages.append(text))
    try:
        fmu.setFloat64([3], [0.3])
        fmu.enterInitializationMode(startTime=0.0)
        fmu.exitInitializationMode()
        assert fmu.doStep(0.0, 0.2) == (False, False, False, 0.2)
        assert fmu.doStep(0.2, 0.2) == (False, True, False, 0.3)
        assert fmu.getFloat64([1]) == [2.0 * 0.3]
        with pytest.raises(FMICallException):
            fmu.doStep(0.3, 0.1)
        assert messages == ["fmi3DoStep: the model has ended the simulation"]
    finally:
        free(fmu)


# -- all_types -----------------------------------------------------------------------------------
#: (type, input value reference, a value at the type's edge) for every numeric FMI 3 type.
EDGES = [
    ("Float32", 1, float(np.float32(-3.4028234663852886e38))),
    ("Float64", 3, -1.7976931348623157e308),
    ("Int8", 5, -128), ("UInt8", 7, 255), ("Int16", 9, -32768), ("UInt16", 11, 65535),
    ("Int32", 13, -2**31), ("UInt32", 15, 2**32 - 1), ("Int64", 17, -2**63), ("UInt64", 19, 2**64 - 1),
    ("Boolean", 21, True),
    ("Int64", 27, 3),      # the Enumeration, set and got as an Int64
]


def _started(path, configure=None):
    fmu = slave(path)
    if configure is not None:
        fmu.enterConfigurationMode()
        configure(fmu)
        fmu.exitConfigurationMode()
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    return fmu


def test_all_types_feed_every_type_through_bit_for_bit(fmi3_fmu):
    fmu = _started(fmi3_fmu("all_types"))
    try:
        for kind, vr, value in EDGES:     # start values first
            assert getattr(fmu, f"get{kind}")([vr + 1]) == getattr(fmu, f"get{kind}")([vr])
        assert fmu.getString([24]) == ["Set me!"] and fmu.getBinary([26]) == [b"foo"]
        assert fmu.getInt64([28]) == [1]
        for kind, vr, value in EDGES:
            getattr(fmu, f"set{kind}")([vr], [value])
        fmu.setString([23], ["Grüße, 3 \u2264 \u03c0"])
        fmu.setBinary([25], [bytes([0, 255, 10, 0, 7])])
        for kind, vr, value in EDGES:      # direct feedthrough: no doStep needed
            assert getattr(fmu, f"get{kind}")([vr + 1]) == [value], kind
        assert fmu.getString([24]) == ["Grüße, 3 \u2264 \u03c0"]
        assert fmu.getBinary([26]) == [bytes([0, 255, 10, 0, 7])]
        fmu.doStep(0.0, 0.5)
        assert fmu.getUInt64([20]) == [2**64 - 1] and fmu.getInt64([18]) == [-2**63]
        fmu.setFloat64([3], [5e-324])
        fmu.setFloat32([1], [float(np.float32(1.0) + np.float32(2.0**-23))])
        assert fmu.getFloat64([4]) == [5e-324] and fmu.getFloat32([2]) == [1.0 + 2.0**-23]
    finally:
        free(fmu)


def test_all_types_arrays_fixed_and_sized_by_the_structural_parameter(fmi3_fmu):
    fmu = _started(fmi3_fmu("all_types"))
    try:
        assert fmu.getFloat64([31], nValues=3) == [1.0, 2.0, 3.0]
        assert fmu.getUInt64([29]) == [4]
        fmu.setFloat64([30, 32], [0.5, -1.0, 2.0, 1.0, 2.0, 4.0, 8.0])
        assert fmu.getFloat64([31, 33, 34], nValues=8) == [0.5, -1.0, 2.0, 1.0, 2.0, 4.0, 8.0, 15.0]
    finally:
        free(fmu)
    fmu = _started(fmi3_fmu("all_types"), configure=lambda f: f.setUInt64([29], [6]))
    try:
        fmu.setFloat64([32], [1.0, 2.0, 3.0, 4.0, 5.0, 6.5])
        assert fmu.getFloat64([33], nValues=6) == [1.0, 2.0, 3.0, 4.0, 5.0, 6.5]
        assert fmu.getFloat64([34]) == [21.5]
    finally:
        free(fmu)


def test_all_types_refuse_a_wrong_size_or_a_structural_change_out_of_configuration(fmi3_fmu):
    messages = []
    fmu = slave(fmi3_fmu("all_types"), logger=lambda status, text: messages.append(text))
    try:
        with pytest.raises(FMICallException):
            fmu.setUInt64([29], [2])
        fmu.enterConfigurationMode()
        fmu.setUInt64([29], [9])
        with pytest.raises(FMICallException):
            fmu.exitConfigurationMode()
        fmu.setUInt64([29], [2])
        fmu.exitConfigurationMode()
        with pytest.raises(FMICallException):
            fmu.setFloat64([32], [1.0, 2.0, 3.0])
        with pytest.raises(FMICallException):
            fmu.getInt32([1])
        assert messages == [
            "fmi3SetUInt64: value reference 29 is a structural parameter: set it in Configuration Mode",
            "fmi3ExitConfigurationMode: the array with value reference 32 holds at most 8 elements, not 9",
            "fmi3SetFloat64: nValues is 3, the variables have 2 elements",
            "fmi3GetInt32: value reference 1 is a Float32, not a Int32",
        ]
    finally:
        free(fmu)


# -- partial_api -----------------------------------------------------------------------------------
def test_partial_api_answers_part_of_the_api_with_errors(fmi3_fmu):
    messages = []
    fmu = slave(fmi3_fmu("partial_api"), logger=lambda status, text: messages.append((status, text)))
    try:
        fmu.enterInitializationMode(startTime=0.0)
        fmu.setFloat64([1], [0.1])
        fmu.exitInitializationMode()
        assert fmu.getFloat64([2]) == [0.2] and fmu.getFloat32([3]) == [float(np.float32(0.1))]
        assert fmu.doStep(0.0, 0.5) == (False, False, False, 0.5)
        for call in (lambda: fmu.getInt32([4]), lambda: fmu.setInt32([4], [1]), fmu.getFMUState):
            with pytest.raises(FMICallException):
                call()
        assert messages == [(3, "fmi3GetInt32: not implemented by this FMU"),
                            (3, "fmi3SetInt32: not implemented by this FMU"),
                            (3, "fmi3GetFMUState: not supported (canGetAndSetFMUState=false)")]
    finally:
        free(fmu)


def test_partial_api_without_get_float32_lacks_the_symbol(fmi3_fmu, tmp_path):
    import ctypes
    import zipfile

    from fmpy.fmi3 import FMU3Slave

    path = fmi3_fmu("partial_api_no_get_float32")
    with zipfile.ZipFile(path) as archive:
        archive.extractall(tmp_path)
    library = ctypes.CDLL(str(tmp_path / "binaries" / "x86_64-linux" / "partial_api_no_get_float32.so"))
    assert hasattr(library, "fmi3GetFloat64") and hasattr(library, "fmi3SetFloat32")
    assert not hasattr(library, "fmi3GetFloat32")
    with pytest.raises(AttributeError, match="fmi3GetFloat32"):      # fmpy loads every function
        FMU3Slave(guid="{9a6c2e14-7f3b-4d85-b1e0-4c8d2a6f9b07}", unzipDirectory=str(tmp_path),
                  modelIdentifier="partial_api_no_get_float32", instanceName="partial")


# -- oscillator_mass3 / oscillator_mass2 -------------------------------------------------------------
NAMES_OF_MASS = ["F_in", "x_in", "v_in", "x", "v", "F_out", "m", "c", "d", "c_k", "d_k", "x0", "v0"]


class _Mass:
    """One oscillator mass through fmpy's FMU2Slave or FMU3Slave, by variable name."""

    def __init__(self, path, parameters, tmp_path, label):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave

        description = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in description.modelVariables}
        self.fmi3 = description.fmiVersion.startswith("3")
        kind = FMU3Slave if self.fmi3 else FMU2Slave
        self.fmu = kind(guid=description.guid, unzipDirectory=extract(str(path), str(tmp_path / label)),
                        modelIdentifier=description.coSimulation.modelIdentifier, instanceName=label)
        self.fmu.instantiate()
        if not self.fmi3:
            self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode(**({"startTime": 0.0} if self.fmi3 else {}))
        self.set(parameters)
        self.fmu.exitInitializationMode()

    def get(self, names):
        refs = [self.vr[n] for n in names]
        return self.fmu.getFloat64(refs) if self.fmi3 else self.fmu.getReal(refs)

    def set(self, values):
        refs, numbers = [self.vr[n] for n in values], list(values.values())
        (self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal)(refs, numbers)

    def step(self, t, h):
        self.fmu.doStep(t, h)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def _jacobi(path, tmp_path, h, steps, label):
    """Fixed-step Jacobi coupling of two masses: [x1, v1, x2, v2] at t = 0, h, ..., steps h."""
    from tests.conformance.two_mass_oscillator import MASS_1, MASS_2

    one, two = (_Mass(path, p, tmp_path, f"{label}_{k}") for k, p in ((1, MASS_1), (2, MASS_2)))
    rows = []
    try:
        for k in range(steps + 1):
            x1, v1 = one.get(["x", "v"])
            two.set({"x_in": x1, "v_in": v1})
            (force,) = two.get(["F_out"])
            one.set({"F_in": force})
            rows.append([x1, v1, *two.get(["x", "v"])])
            if k < steps:
                one.step(k * h, h)
                two.step(k * h, h)
    finally:
        one.close()
        two.close()
    return np.array(rows)


def test_oscillator_is_the_same_in_fmi3_and_fmi2_bit_for_bit(fmi3_fmu, c_fmu, tmp_path):
    from tests.conformance.two_mass_oscillator import analytic

    h, steps = 0.01, 500
    fmi3 = _jacobi(fmi3_fmu("oscillator_mass3"), tmp_path, h, steps, "fmi3")
    fmi2 = _jacobi(fmi3_fmu("oscillator_mass2"), tmp_path, h, steps, "fmi2")
    suite = _jacobi(c_fmu("oscillator_mass"), tmp_path, h, steps, "suite")   # the FMI 2 suite's own model
    assert np.array_equal(fmi3, fmi2) and np.array_equal(fmi2, suite)
    exact = analytic(np.arange(steps + 1) * h)
    error = np.max(np.abs(fmi3 - exact))
    # Jacobi's coupling error is first order in h: measured 0.0453 at h = 0.01, 0.0223 at h = 0.005
    half = _jacobi(fmi3_fmu("oscillator_mass3"), tmp_path, h / 2, 2 * steps, "half")
    error_half = np.max(np.abs(half - analytic(np.arange(2 * steps + 1) * h / 2)))
    assert 0.04 < error < 0.05 and 1.9 < error / error_half < 2.1

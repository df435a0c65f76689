"""The road profile's fmi2DoStep made in C by the Linux front end (fmus/frontend, runtime/signal_exchange.py).

For the step, sine and bump profiles the front end computes the new time, the road
height, its rate and the next breakpoint itself; a counter (``fmu_course_c_steps``)
shows which steps were made there.  Everything a host sees must be what the Python
step gives (FMU_COURSE_PURE_PYTHONFMU=1): values and the served time bit for bit,
statuses, messages, FMU states.
"""

from __future__ import annotations

import ctypes
import math
import sys

import pytest

from tests.helpers.front_end import Unit, both_ways, c_steps

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"),
                                reason="the front end is the Linux binary")

SERVED = ("y_S", "dy_S", "t_next", "time")

#: Profiles whose breakpoints (0.05 s, 0.15 s) fall inside the steps of :func:`drive`.
PROFILES = {
    "step": {"kind": "step", "amplitude": 0.1, "offset": 0.02, "t_start": 0.05, "t_end": 0.15},
    "negative step": {"kind": "step", "amplitude": -0.03, "offset": -0.0, "t_start": 0.05, "t_end": 0.15},
    "sine": {"kind": "sine", "amplitude": 0.05, "offset": 0.01, "t_start": 0.05, "frequency": 7.3},
    "half-sine bump": {"kind": "bump", "bump_shape": "half_sine", "amplitude": 0.08, "t_start": 0.05,
                       "bump_length": 2.0, "speed": 20.0},
    "haversine bump": {"kind": "bump", "bump_shape": "haversine", "amplitude": 0.08, "t_start": 0.05,
                       "bump_length": 1.7, "speed": 13.0},
}

#: Step sizes [s]: a grid, new sizes, h = 0, long steps.
SIZES = [1e-3] * 40 + [2.5e-4] * 20 + [1e-3 / 3] * 30 + [0.0] + [0.01] * 10 + [1e-3] * 80


def served(unit: Unit) -> list[str]:
    """The road profile's outputs and its time, as hex."""
    return [v.hex() for v in unit.fmu.getReal([unit.vr[name] for name in SERVED])]


def drive(fmu_paths, parameters: dict[str, object]) -> dict:
    """Steps of :data:`SIZES`, an FMU state saved at step 50 and restored at step 150 (the
    same steps follow), the last successful time and the serialized state at the end."""
    unit = Unit(fmu_paths, "road_profile")
    unit.initialize(parameters)
    seen, t, saved = [served(unit)], 0.0, None
    for k, h in enumerate(SIZES):
        if k == 50:
            saved, t_saved = unit.fmu.getFMUstate(), t
        if k == 150:
            unit.fmu.setFMUstate(saved)
            t = t_saved
            seen.append("restored")
        status = unit.dll.fmi2DoStep(unit.component, t, h, 1)
        t += h
        seen.append((status, served(unit)))
    unit.fmu.freeFMUstate(saved)
    last = ctypes.c_double()
    unit.dll.fmi2GetRealStatus(unit.component, 2, ctypes.byref(last))  # fmi2LastSuccessfulTime
    state = unit.fmu.getFMUstate()
    serialized = bytes(unit.fmu.serializeFMUstate(state))
    unit.fmu.freeFMUstate(state)
    made_in_c = c_steps(unit.dll, unit.component)
    unit.free()
    return {"seen": seen, "last": last.value.hex(), "serialized": serialized, "c_steps": made_in_c}


@pytest.mark.parametrize("profile", sorted(PROFILES))
def test_profiles_made_in_c_are_the_python_steps_bit_for_bit(fmu_paths, monkeypatch, profile):
    runs = both_ways(monkeypatch, drive, fmu_paths, PROFILES[profile])
    c_run, python_run = runs[False], runs[True]
    assert python_run["c_steps"] == 0
    assert c_run["c_steps"] == len(SIZES)  # restoring the state publishes it again: all in C
    assert c_run["seen"] == python_run["seen"]
    assert c_run["last"] == python_run["last"]
    assert c_run["serialized"] == python_run["serialized"]
    steps = [values for entry in c_run["seen"][1:] if entry != "restored" for values in [entry[1]]]
    heights = {float.fromhex(values[0]) for values in steps}
    breakpoints = {float.fromhex(values[2]) for values in steps}
    assert len(heights) > (30 if profile.endswith(("sine", "bump")) else 1)  # the profile moves
    assert len(breakpoints) >= 2  # and its next breakpoint with it


def summed_tenths(fmu_paths, parameters: dict[str, object]) -> dict:
    """Steps of 0.1 s from t = 0 summed by the host: ten of them reach 0.9999999999999999."""
    unit = Unit(fmu_paths, "road_profile")
    unit.initialize(parameters)
    seen, t = [], 0.0
    for _ in range(30):
        assert unit.dll.fmi2DoStep(unit.component, t, 0.1, 1) == 0
        t += 0.1
        seen.append(served(unit))
    made_in_c = c_steps(unit.dll, unit.component)
    unit.free()
    return {"seen": seen, "c_steps": made_in_c}


@pytest.mark.parametrize("kind", ["step", "sine"])
def test_breakpoints_within_the_time_tolerance_are_reached_as_in_python(fmu_paths, monkeypatch, kind):
    """A step on [1, 2) s and a sine from 1 s: at t = 0.9999999999999999 the profile has begun
    and its next breakpoint is the following one (signals.py TIME_TOLERANCE)."""
    parameters = {"kind": kind, "amplitude": 0.1, "t_start": 1.0, "t_end": 2.0, "frequency": 0.3}
    runs = both_ways(monkeypatch, summed_tenths, fmu_paths, parameters)
    assert runs[False]["seen"] == runs[True]["seen"]
    assert runs[False]["c_steps"] == 30 and runs[True]["c_steps"] == 0
    height, rate, following, time = (float.fromhex(value) for value in runs[False]["seen"][9])
    assert time < 1.0 and following == (2.0 if kind == "step" else sys.float_info.max)
    if kind == "step":
        assert (height, rate) == (0.1, 0.0)
    else:  # the sine has begun: its rate is amplitude * omega, its height about 0
        assert rate == pytest.approx(0.1 * 2.0 * math.pi * 0.3, rel=1e-12) and abs(height) < 1e-15


def kinds_after_resets(fmu_paths) -> dict:
    """The road profile's kinds one after the other on one instance, reset in between:
    the ISO 8608 road and the table are stepped in Python, the others in C."""
    unit = Unit(fmu_paths, "road_profile")
    seen, counts = [], []
    for parameters in (PROFILES["step"], {"kind": "iso8608", "components": 20, "speed": 15.0},
                       PROFILES["sine"]):
        unit.initialize(parameters)
        before = c_steps(unit.dll, unit.component)
        for n in range(200):
            seen.append((unit.dll.fmi2DoStep(unit.component, n * 1e-3, 1e-3, 1), served(unit)))
        counts.append(c_steps(unit.dll, unit.component) - before)
        assert unit.dll.fmi2Reset(unit.component) == 0
    unit.free()
    return {"seen": seen, "counts": counts}


def test_after_reset_the_new_kind_decides_where_the_step_is_made(fmu_paths, monkeypatch):
    runs = both_ways(monkeypatch, kinds_after_resets, fmu_paths)
    assert runs[False]["counts"] == [200, 0, 200] and runs[True]["counts"] == [0, 0, 0]
    assert runs[False]["seen"] == runs[True]["seen"]


def refused_steps(fmu_paths, capfd) -> dict:
    """:meth:`Unit.refused_steps` of the road profile: statuses and messages."""
    unit = Unit(fmu_paths, "road_profile")
    statuses = unit.refused_steps(PROFILES["step"])
    seen = {"statuses": statuses, "served": served(unit), "messages": capfd.readouterr().out}
    unit.free()
    return seen


def test_refused_steps_stay_refused_with_the_same_messages(fmu_paths, monkeypatch, capfd):
    runs = both_ways(monkeypatch, refused_steps, fmu_paths, capfd)
    assert runs[False] == runs[True]
    assert runs[False]["statuses"] == [3, 0, 3, 3, 0, 3]  # a refused step leaves the unit usable
    messages = runs[False]["messages"]
    assert "fmi2DoStep is not allowed in state instantiated" in messages
    assert "differs from the time" in messages and "terminated" in messages


def overflowing_sine(fmu_paths, capfd) -> dict:
    """A sine whose angular frequency overflows: at its start the angle is inf * 0 = nan (a
    nan height), then inf, which Python's math.sin refuses."""
    unit = Unit(fmu_paths, "road_profile")
    unit.initialize({"kind": "sine", "frequency": 1e308, "t_start": 2e-3})
    statuses = [unit.dll.fmi2DoStep(unit.component, n * 1e-3, 1e-3, 1) for n in range(3)]
    seen = {"statuses": statuses, "c_steps": c_steps(unit.dll, unit.component),
            "messages": capfd.readouterr().out}
    unit.free()
    return seen


def test_an_angle_python_refuses_is_left_to_the_python_step(fmu_paths, monkeypatch, capfd):
    runs = both_ways(monkeypatch, overflowing_sine, fmu_paths, capfd)
    assert runs[False]["statuses"] == runs[True]["statuses"] == [0, 0, 3]  # fmi2Error
    assert runs[False]["c_steps"] == 1  # the step before the sine starts
    assert "math domain error" in runs[False]["messages"]
    assert runs[False]["messages"] == runs[True]["messages"]


def test_python_catches_up_once_after_steps_made_in_c(fmu_paths):
    """A call Python answers after C steps: one entry to bring Python's time up to date, one
    for the call; Python's time is then the one the C steps reached."""
    unit = Unit(fmu_paths, "road_profile")
    unit.initialize(PROFILES["sine"])
    t = 0.0
    for _ in range(120):
        assert unit.dll.fmi2DoStep(unit.component, t, 1e-3, 1) == 0
        t += 1e-3
    before = unit.entries()
    reached = served(unit)  # from the buffer
    assert unit.entries() == before
    state = unit.fmu.getFMUstate()
    assert unit.entries() == before + 2
    unit.fmu.getString([unit.vr["kind"]])
    assert unit.entries() == before + 3  # Python is up to date: no second catch-up
    assert reached[3] == t.hex()
    assert unit.dll.fmi2DoStep(unit.component, t, 1e-3, 1) == 0
    unit.fmu.setFMUstate(state)  # back to t: Python's time is that of the C steps
    assert served(unit) == reached
    unit.fmu.freeFMUstate(state)
    unit.free()

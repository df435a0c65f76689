"""road_profile.fmu and fishing_input.fmu: exact values at breakpoints and published t_next.

Expected values are written from SPEC.md (the report's step 0.1 m on [1 s, 4 s),
the fishing window u = 1 on [100, 150) months) and from the formulas of each
profile, not taken from the code under test.
"""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest
from fmpy.fmi2 import fmi2Error

NONE = sys.float_info.max  # t_next when no breakpoint follows (documented in the FMU)


def visit(unit, times, names, start=0.0, **parameters):
    """Initialize at ``start`` and step exactly onto each time in ``times``; outputs there."""
    unit.initialize(start_time=start, **parameters)
    t = start
    values = []
    for target in times:
        if target > t:
            assert unit.step(t, target - t) == 0, unit.messages
            t = target
        values.append(unit.get(*names))
    return values


def test_report_step_road_is_exact_at_its_breakpoints(open_unit):
    road = open_unit("road_profile")
    times = [0.0, 0.5, 1.0 - 1e-9, 1.0, 2.5, 4.0 - 1e-9, 4.0, 6.0]
    got = visit(road, times, ("y_S", "dy_S", "t_next"))
    assert [g["y_S"] for g in got] == [0.0, 0.0, 0.0, 0.1, 0.1, 0.1, 0.0, 0.0]
    assert [g["t_next"] for g in got] == [1.0, 1.0, 1.0, 4.0, 4.0, 4.0, NONE, NONE]
    assert all(g["dy_S"] == 0.0 for g in got)


def test_step_is_reached_by_an_accumulated_host_time(open_unit):
    """A host that accumulates t += 0.1 reaches 0.9999999999999999, which counts as 1 s."""
    road = open_unit("road_profile")
    road.initialize()
    t = 0.0
    for _ in range(10):
        assert road.step(t, 0.1) == 0
        t += 0.1
    assert t != 1.0
    assert road.get("y_S")["y_S"] == 0.1
    assert road.real("t_next") == 4.0


@pytest.mark.parametrize("h", [0.001, 0.05])
def test_step_road_on_a_regular_grid(open_unit, grid, h):
    road = open_unit("road_profile")
    road.initialize()
    times = grid(6.0, h)
    for k, t in enumerate(times):
        expected = 0.1 if 1.0 <= t < 4.0 else 0.0
        assert road.real("y_S") == expected, t
        if k + 1 < len(times):
            road.step(t, times[k + 1] - t)


def test_sine_road_follows_its_formula(open_unit):
    amplitude, frequency, t_start = 0.03, 2.5, 0.4
    road = open_unit("road_profile")
    times = [0.0, 0.3, 0.4, 0.5, 0.77, 1.234, 3.0]
    got = visit(road, times, ("y_S", "dy_S", "t_next"), kind="sine", amplitude=amplitude,
                frequency=frequency, t_start=t_start)
    omega = 2 * math.pi * frequency
    for t, g in zip(times, got):
        if t < t_start:
            assert (g["y_S"], g["dy_S"], g["t_next"]) == (0.0, 0.0, t_start)
        else:
            assert g["y_S"] == pytest.approx(amplitude * math.sin(omega * (t - t_start)), abs=1e-15)
            assert g["dy_S"] == pytest.approx(amplitude * omega * math.cos(omega * (t - t_start)),
                                              abs=1e-14)
            assert g["t_next"] == NONE


@pytest.mark.parametrize("shape", ["half_sine", "haversine"])
def test_bump_shape_and_end(open_unit, shape):
    """A bump of length 2 m at 20 m/s lasts 0.1 s: it starts at t_start and ends exactly."""
    amplitude, t_start, length, speed = 0.05, 1.0, 2.0, 20.0
    duration = length / speed
    road = open_unit("road_profile")
    times = [0.5, t_start, t_start + duration / 4, t_start + duration / 2, t_start + duration, 2.0]
    got = visit(road, times, ("y_S", "dy_S", "t_next"), kind="bump", bump_shape=shape,
                amplitude=amplitude, t_start=t_start, bump_length=length, speed=speed)
    quarter = amplitude * (math.sin(math.pi / 4) if shape == "half_sine" else 0.5)
    expected_y = [0.0, 0.0, quarter, amplitude, 0.0, 0.0]
    for e, g in zip(expected_y, got):
        assert g["y_S"] == pytest.approx(e, abs=1e-15)
    assert [g["t_next"] for g in got] == [t_start, t_start + duration, t_start + duration,
                                          t_start + duration, NONE, NONE]
    # Slope at the top of the bump is zero; at the start it is pi A / T (half sine) or 0.
    assert got[3]["dy_S"] == pytest.approx(0.0, abs=1e-12)
    start_slope = math.pi * amplitude / duration if shape == "half_sine" else 0.0
    assert got[1]["dy_S"] == pytest.approx(start_slope, abs=1e-12)


def test_road_table_rows_are_exact_and_interpolated(open_unit, tmp_path):
    table = tmp_path / "road.csv"
    table.write_text("# time [s], height [m]\ntime,height\n0,0\n0.5,0\n0.75,0.02\n2,-0.01\n")
    road = open_unit("road_profile")
    times = [0.0, 0.5, 0.6, 0.75, 1.375, 2.0, 3.0]
    got = visit(road, times, ("y_S", "dy_S", "t_next"), kind="table", table_file=str(table))
    assert [g["y_S"] for g in got][:2] == [0.0, 0.0]
    assert got[2]["y_S"] == pytest.approx(0.02 * 0.1 / 0.25, abs=1e-16)
    assert got[3]["y_S"] == 0.02
    assert got[4]["y_S"] == pytest.approx(0.005, abs=1e-16)  # midway between 0.02 and -0.01
    assert got[5]["y_S"] == -0.01 and got[6]["y_S"] == -0.01  # held after the last row
    assert got[2]["dy_S"] == pytest.approx(0.08, rel=1e-12)
    assert got[4]["dy_S"] == pytest.approx(-0.03 / 1.25, rel=1e-12)
    assert [g["t_next"] for g in got] == [0.5, 0.75, 0.75, 2.0, 2.0, NONE, NONE]


def test_iso8608_road_is_reproducible_and_has_the_class_variance(open_unit, grid):
    """Same seed -> same road; another seed -> another road; variance = integral of Gd.

    Class C: Gd(n0) = 256e-6 m3 at n0 = 0.1 cycle/m, Gd(n) = Gd(n0) (n/n0)^-2.  The
    road is sampled every 2.5 m over 10 km (speed 100 m/s, h = 25 ms).
    """
    parameters = dict(kind="iso8608", iso_class="C", speed=100.0, components=60,
                      n_min=0.02, n_max=2.0)
    times = grid(100.0, 0.025)

    def sample(seed):
        unit = open_unit("road_profile", instance_name=f"iso_{seed}")
        unit.initialize(seed=seed, **parameters)
        y = []
        for k, t in enumerate(times):
            y.append(unit.real("y_S"))
            if k + 1 < len(times):
                unit.step(t, times[k + 1] - t)
        return np.array(y)

    a, b, c = sample(7), sample(7), sample(8)
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)
    # integral of Gd(n0) (n/n0)^-2 over [n_min, n_max]
    expected_variance = 256e-6 * 0.1**2 * (1 / 0.02 - 1 / 2.0)
    assert np.var(a) == pytest.approx(expected_variance, rel=0.1)
    assert np.var(c) == pytest.approx(expected_variance, rel=0.1)


# -- fishing_input ---------------------------------------------------------------------

def test_report_fishing_window_is_exact(open_unit):
    fishing = open_unit("fishing_input")
    times = [0.0, 50.0, 100.0 - 1e-7, 100.0, 125.0, 150.0 - 1e-7, 150.0, 600.0]
    got = visit(fishing, times, ("u", "t_next"))
    assert [g["u"] for g in got] == [0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0]
    assert [g["t_next"] for g in got] == [100.0, 100.0, 100.0, 150.0, 150.0, 150.0, NONE, NONE]


@pytest.mark.parametrize("h", [0.1, 0.7])
def test_fishing_window_on_a_regular_grid(open_unit, grid, h):
    """u = 1 exactly on [100, 150) at every grid point (0.7 does not land on 100 or 150)."""
    fishing = open_unit("fishing_input")
    fishing.initialize()
    times = grid(210.0, h)
    for k, t in enumerate(times):
        expected = 1.0 if 100.0 - 1e-9 <= t < 150.0 - 1e-9 else 0.0
        assert fishing.real("u") == expected, t
        if k + 1 < len(times):
            fishing.step(t, times[k + 1] - t)


def test_periodic_fishing_and_its_breakpoints(open_unit):
    """Period 12, duty 0.25 from month 10: on [10, 13), [22, 25), ..."""
    fishing = open_unit("fishing_input")
    times = [0.0, 10.0, 11.0, 13.0, 20.0, 22.0, 25.0, 34.0]
    got = visit(fishing, times, ("u", "t_next"), kind="periodic", value=0.5, t_start=10.0,
                period=12.0, duty=0.25)
    assert [g["u"] for g in got] == [0.0, 0.5, 0.5, 0.0, 0.0, 0.5, 0.0, 0.5]
    assert [g["t_next"] for g in got] == [10.0, 13.0, 13.0, 22.0, 22.0, 25.0, 34.0, 37.0]


def test_constant_fishing_has_no_breakpoint(open_unit):
    fishing = open_unit("fishing_input")
    got = visit(fishing, [0.0, 300.0], ("u", "t_next"), kind="constant", value=0.3)
    assert got == [{"u": 0.3, "t_next": NONE}, {"u": 0.3, "t_next": NONE}]


def test_fishing_table_is_held_between_rows(open_unit, tmp_path):
    table = tmp_path / "effort.csv"
    table.write_text("month,effort\n0,0\n24,1\n36,0.25\n48,0\n")
    fishing = open_unit("fishing_input")
    times = [0.0, 23.9, 24.0, 30.0, 36.0, 47.0, 48.0, 100.0]
    got = visit(fishing, times, ("u", "t_next"), kind="table", table_file=str(table))
    assert [g["u"] for g in got] == [0.0, 0.0, 1.0, 1.0, 0.25, 0.25, 0.0, 0.0]
    assert [g["t_next"] for g in got] == [24.0, 24.0, 36.0, 36.0, 48.0, 48.0, NONE, NONE]


def test_generators_start_at_the_experiment_start_time(open_unit):
    """setupExperiment(startTime=120): the window is already open and t_next is 150."""
    fishing = open_unit("fishing_input")
    got = visit(fishing, [120.0], ("u", "t_next"), start=120.0)
    assert got == [{"u": 1.0, "t_next": 150.0}]


@pytest.mark.parametrize("unit_name, rows, words", [
    ("fishing_input", "month,effort\n0,0\n24,-2\n36,0\n", ["-2", "data row 2", "value", ">= 0"]),
    ("road_profile", "t,y\n0,0\n1,0.1\n2,5000\n", ["5000", "data row 3", "amplitude", "<= 1000 m"]),
])
def test_table_values_keep_the_range_of_the_parameter_they_stand_for(open_unit, tmp_path,
                                                                     unit_name, rows, words):
    """A table value outside the range its parameter declares is refused like the parameter."""
    table = tmp_path / "table.csv"
    table.write_text(rows)
    unit = open_unit(unit_name)
    assert unit.initialize(kind="table", table_file=str(table)) == fmi2Error
    errors = unit.messages_with("error")
    assert any(all(w in m for w in words) for m in errors), errors
    assert unit.step(0.0, 0.1) == fmi2Error
    if unit_name == "fishing_input":   # the parameter itself is refused alike
        again = open_unit(unit_name)
        assert again.initialize(kind="constant", value=-2.0) == fmi2Error

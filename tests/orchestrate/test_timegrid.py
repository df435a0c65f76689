"""The master's time grid and its one tolerance (orchestrate.timegrid).

The grid is ``t0 + n h`` however long the run; a time within ``1e-9 h`` of
another is the same instant, whatever t is; a limit a grid point reaches within
the tolerance is landed on exactly.
"""

from __future__ import annotations

import numpy as np
import pytest

from orchestrate.timegrid import (TOLERANCE, after, before, first_after, next_grid_time,
                                  same_time, tolerance)


def walk(start: float, stop: float, step: float) -> list[float]:
    """Every communication point of a fixed-step run from start to stop."""
    tol, t, points = tolerance(step), start, []
    while before(t, stop, tol):
        t = next_grid_time(t, stop, start, step)
        points.append(t)
    return points


def test_a_million_steps_stay_on_the_grid_and_end_exactly_on_the_stop_time():
    h = 1e-3
    points = walk(0.0, 1000.0, h)
    assert len(points) == 1_000_000
    assert points[-1] == 1000.0
    n = np.arange(1, 1_000_000)
    assert np.array_equal(points[:-1], 0.0 + n * h)  # computed, never summed: no drift
    summed = np.cumsum(np.full(1_000_000, h))
    assert abs(summed[-1] - 1000.0) > tolerance(h)  # what t += h would have done


def test_a_large_start_time_keeps_the_grid_and_the_tolerance_of_the_step():
    t0, h = 1000.0, 1e-3  # |t| = 1e6 h: within the tolerance's range
    points = walk(t0, 1001.0, h)
    assert len(points) == 1000 and points[-1] == 1001.0
    assert points[:-1] == [t0 + n * h for n in range(1, 1000)]
    # a grid point and the same instant written as a number are the same time ...
    assert same_time(t0 + 300 * h, 1000.3, tolerance(h))
    # ... but the tolerance does not grow with t: a microsecond is a microsecond at 1e6 s
    assert not same_time(1e6 + 1e-6, 1e6, tolerance(h))


def test_a_limit_the_grid_reaches_within_the_tolerance_is_landed_on_exactly():
    h = 0.1
    tol = tolerance(h)
    grid = 0.0 + 3 * h  # 0.30000000000000004
    assert next_grid_time(0.2, 0.3, 0.0, h) == 0.3  # not a step of 1e-17 after it
    assert next_grid_time(0.2, grid + 0.5 * tol, 0.0, h) == grid + 0.5 * tol
    assert next_grid_time(0.2, grid - 0.5 * tol, 0.0, h) == grid - 0.5 * tol
    assert next_grid_time(0.2, grid + 2 * tol, 0.0, h) == grid  # a limit after the point
    assert next_grid_time(0.2, 0.25, 0.0, h) == 0.25  # a limit inside the step


def test_the_next_grid_point_after_a_time_off_the_grid_or_within_rounding_of_it():
    h = 1e-3
    assert next_grid_time(0.0355, 1.0, 0.0, h) == 0.0 + 36 * h  # after a breakpoint: back on the grid
    on = 0.0 + 500 * h
    assert next_grid_time(on - 0.5 * tolerance(h), 1.0, 0.0, h) == 0.0 + 501 * h  # no tiny step
    assert next_grid_time(on - 2 * tolerance(h), 1.0, 0.0, h) == on
    assert next_grid_time(0.0, 1.0, 0.0, h) == h and next_grid_time(2.0, 3.0, 2.0, h) == 2.0 + h


@pytest.mark.parametrize("b", [0.0, 1.0, 0.3, 1e6 * 1e-3, 123.456])
def test_a_time_is_before_the_same_as_or_after_another_exactly_one_of_them(b):
    h = 1e-3
    tol = tolerance(h)
    assert tol == TOLERANCE * h == pytest.approx(1e-12, rel=1e-15)
    for delta, expected in ((-2, "before"), (-0.5, "same"), (0, "same"), (0.5, "same"), (2, "after")):
        a = b + delta * tol
        found = [name for name, rule in (("before", before), ("same", same_time), ("after", after))
                 if rule(a, b, tol)]
        assert found == [expected], (a, b)


def test_the_first_time_after_t_passes_over_the_times_within_the_tolerance():
    times = np.array([0.0, 0.5, 0.5, 1.0])
    tol = tolerance(0.1)
    assert first_after(times, 0.5 - 0.5 * tol, tol) == 3
    assert first_after(times, 0.5 - 2 * tol, tol) == 1
    assert first_after(times, 1.0, tol) == 4 and first_after(times, -1.0, tol) == 0

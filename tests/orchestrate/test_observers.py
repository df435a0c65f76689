"""Observers as an interface, and algorithms that declare what the execution must do for them.

A user observer is told of the initialization, of every communication point and
of the end; a user algorithm's ``variable_step`` and ``lands_on_breakpoints``
make the execution place communication points on the recorder's sample times
and on an input table's rows, whatever the algorithm is called, and its
``next_landing_time`` places them on times of its own.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fmus import fmu_path
from orchestrate import Execution, System, simulate
from orchestrate.algorithms import Jacobi, make_algorithm
from orchestrate.experiment import Experiment
from orchestrate.observers import Observer


class Watcher(Observer):
    """Keeps every time it is told of, and predator_prey.x1 as read at each point."""

    def __init__(self) -> None:
        self.initialized: list[float] = []
        self.points: list[float] = []
        self.x1: list[float] = []
        self.finished: list[float] = []

    def simulation_initialized(self, ports, start, stop, step_size) -> None:
        self.port = next(p for p in ports if p.name == "predator_prey")
        self.initialized.append(start)
        self._read(start)

    def step_complete(self, t: float) -> None:
        self.points.append(t)
        self._read(t)

    def simulation_finished(self, t: float) -> None:
        self.finished.append(t)

    def _read(self, t: float) -> None:
        self.x1.append(self.port.slave.get(["x1"])["x1"])


def lake() -> System:
    return System().add("predator_prey", fmu_path("predator_prey"), parameter_set="report_text")


def test_a_user_observer_sees_every_communication_point_and_the_end(fmu_paths):
    watcher = Watcher()
    result = simulate(lake(), stop_time=1.0, step_size=0.01, observers=[watcher], progress=False,
                      variables=["predator_prey.x1"])
    grid = [0.01 * n for n in range(1, 101)]  # orchestrate's grid is t0 + n h
    assert watcher.initialized == [0.0]
    assert watcher.points == pytest.approx(grid, abs=1e-12) and watcher.points[-1] == 1.0
    assert watcher.finished == [1.0]
    # what the observer read is what the recorder recorded at the same points
    assert np.array_equal(result.time, [0.0, *watcher.points])
    assert np.array_equal(result["predator_prey.x1"], watcher.x1)


def test_an_execution_takes_observers_and_tells_them_after_the_built_in_ones(fmu_paths):
    order = []

    class Recording(Observer):
        def step_complete(self, t: float) -> None:
            # the built-in recorder has already sampled this point
            order.append((t, execution.recorder.data()[0][-1]))

    execution = Execution(lake().check(), Experiment(stop_time=0.05, step_size=0.01), progress=False,
                          observers=[Recording()])
    execution.run()
    assert [t for t, _ in order] == [recorded for _, recorded in order]
    assert len(order) == 5


class FreeJacobi(Jacobi):
    """A user's algorithm: Jacobi's fixed step, declaring that it varies its step."""

    name = "free_jacobi"
    variable_step = True


class LandingJacobi(Jacobi):
    """A user's algorithm: Jacobi's fixed step, declaring that it lands on breakpoints."""

    name = "landing_jacobi"
    lands_on_breakpoints = True


def _points(algorithm, **options) -> list[float]:
    watcher = Watcher()
    simulate(lake(), stop_time=0.1, step_size=0.02, algorithm=algorithm, observers=[watcher], progress=False, **options)
    return watcher.points


def test_a_variable_step_algorithm_is_limited_by_the_sample_times(fmu_paths):
    grid = [0.02, 0.04, 0.06, 0.08, 0.1]
    samples = [0.03, 0.06, 0.09]
    assert _points(Jacobi, output_interval=0.03) == pytest.approx(grid, abs=1e-12)
    # the grid stays t0 + n h; a sample time inside a step becomes a communication point
    landed = _points(FreeJacobi, output_interval=0.03)
    assert landed == pytest.approx(sorted(set(grid) | set(samples)), abs=1e-12)


def test_an_algorithm_landing_on_breakpoints_lands_on_the_input_rows(fmu_paths):
    table = {"time": [0.0, 0.035, 0.035, 0.07], "predator_prey.u": [0.0, 0.0, 0.5, 0.5]}
    grid = [0.02, 0.04, 0.06, 0.08, 0.1]
    assert _points(Jacobi, inputs=table) == pytest.approx(grid, abs=1e-12)
    landed = _points(LandingJacobi, inputs=table)
    assert landed == pytest.approx(sorted(grid + [0.035, 0.07]), abs=1e-12)
    # not limited by the sample times: that is variable_step's
    assert _points(LandingJacobi, output_interval=0.03) == pytest.approx(grid, abs=1e-12)


class HalfwayJacobi(Jacobi):
    """A user's algorithm landing on a time of its own, as on an FMU's request for an event."""

    name = "halfway_jacobi"
    lands_on_breakpoints = True

    def next_landing_time(self, t: float) -> float:
        return 0.05 if t < 0.05 else math.inf


def test_an_algorithm_lands_on_the_times_its_landing_hook_names(fmu_paths):
    grid = [0.02, 0.04, 0.06, 0.08, 0.1]
    assert _points(HalfwayJacobi) == pytest.approx(sorted(grid + [0.05]), abs=1e-12)
    assert _points(HalfwayJacobi)[2] == 0.05  # exactly the time asked for


@pytest.mark.parametrize("algorithm, with_table, without_table", [
    ("jacobi", None, None), ("gauss_seidel", None, None),
    ("breakpoints", 0.7, None), ("adaptive", 0.5, 0.5),
])
def test_each_algorithm_says_which_times_limit_its_steps(algorithm, with_table, without_table):
    """The limit of a step from 0 with the stop time 1, a sample due at 0.5 and a row at 0.7
    (None: the stop time alone, nothing for the loop to call)."""
    chosen = make_algorithm(algorithm, 0.1)
    for rows, expected in ((lambda t: 0.7, with_table), (None, without_table)):
        limit = chosen.step_limit(1.0, lambda: 0.5, rows)
        assert (None if limit is None else limit(0.0)) == expected

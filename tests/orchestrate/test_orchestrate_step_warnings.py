"""A step that cannot see the inputs it should is warned of: coarser than the run or a breakpoint."""

from __future__ import annotations

import warnings

import pytest

from orchestrate import simulate
from orchestrate.errors import OrchestrateWarning
from tests.helpers.systems import car_system, step_road


def test_a_step_over_a_published_breakpoint_is_warned_of_once(fmu_paths):
    system = car_system(step_road(1.05, 4.0))
    with pytest.warns(OrchestrateWarning) as caught:
        simulate(system, stop_time=8.0, step_size=0.1, algorithm="jacobi")
    messages = [str(w.message) for w in caught if w.category is OrchestrateWarning]
    assert len(messages) == 1
    assert messages[0].startswith("road_profile publishes a breakpoint at t = 1.05 inside the step "
                                  "from 1 to 1.1 (h = 0.1)")
    assert "Use algorithm 'breakpoints'" in messages[0]


@pytest.mark.parametrize("algorithm, t_on", [("breakpoints", 1.05), ("jacobi", 1.0)])
def test_no_warning_when_the_communication_points_land_on_the_breakpoints(fmu_paths, algorithm, t_on):
    with warnings.catch_warnings():
        warnings.simplefilter("error", OrchestrateWarning)
        simulate(car_system(step_road(t_on, 4.0)), stop_time=8.0, step_size=0.1, algorithm=algorithm)


def test_a_step_larger_than_the_run_is_warned_of(fmu_paths):
    with pytest.warns(OrchestrateWarning, match=r"step size 20 is larger than the run from 0 to 8: "
                                                r"the run takes a single step of 8"):
        result = simulate(car_system(step_road(1.0, 4.0)), stop_time=8.0, step_size=20.0)
    assert list(result.time) == [0.0, 8.0]

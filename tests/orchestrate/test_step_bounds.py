"""A run's steps are bounded: too many communication points are refused, adaptive says when it crawls."""

from __future__ import annotations

import warnings

import pytest

from orchestrate import simulate
from orchestrate.errors import OrchestrateError, OrchestrateWarning
from tests.helpers.systems import car_system, step_road


def test_a_step_that_would_take_more_than_a_billion_points_is_refused(fmu_paths):
    with pytest.raises(OrchestrateError) as refused:
        simulate(car_system(step_road(1.0, 4.0)), stop_time=0.5, step_size=5e-324, output_interval=0.1)
    assert str(refused.value) == (
        "step size 4.94066e-324 would take inf communication points from 0 to 0.5, more than the "
        "1e+09 a run may take: choose a step size of at least 5e-10")


def test_a_step_just_too_small_gives_the_count(fmu_paths):
    with pytest.raises(OrchestrateError, match=r"would take 2e\+09 communication points from 0 to 8.* "
                                               r"at least 8e-09"):
        simulate(car_system(step_road(1.0, 4.0)), stop_time=8.0, step_size=4e-9, output_interval=1.0)


def test_adaptive_warns_once_when_its_step_reaches_min_step(fmu_paths):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = simulate(car_system(step_road(0.001, 4.0)), stop_time=0.01, step_size=1e-3,
                          algorithm="adaptive",
                          algorithm_options={"rtol": 1e-300, "atol": 1e-300, "min_step": 1e-5})
    assert result.status == "completed"
    messages = [str(w.message) for w in caught if issubclass(w.category, OrchestrateWarning)]
    crawling = [m for m in messages if "min_step" in m]
    assert len(crawling) == 1
    assert crawling[0].startswith("adaptive: the step reached min_step (1e-05) at t = ")
    assert "Loosen rtol and atol, or lower min_step" in crawling[0]


def test_adaptive_within_its_tolerance_says_nothing(fmu_paths):
    with warnings.catch_warnings():
        warnings.simplefilter("error", OrchestrateWarning)
        simulate(car_system(step_road(1.0, 4.0)), stop_time=0.5, step_size=1e-3, algorithm="adaptive")

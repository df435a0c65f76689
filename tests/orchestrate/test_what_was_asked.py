"""What a user asks for is run as asked or refused: a step the doubles cannot hold, a time unit
that is not a time, numpy numbers."""

from __future__ import annotations

import numpy as np
import pytest

from orchestrate import simulate
from orchestrate.errors import OrchestrateError
from orchestrate.experiment import Experiment
from orchestrate.values import to_boolean, to_integer, to_real
from tests.helpers.systems import car_system, step_road


def _car():
    return car_system(step_road(1.0, 4.0))


def test_a_step_lost_at_a_large_start_time_is_refused(fmu_paths):
    with pytest.raises(OrchestrateError) as refused:
        simulate(_car(), start_time=1e16, stop_time=1e16 + 10, step_size=1.0)
    assert str(refused.value).startswith(
        "step size 1 is lost at the start time 1e+16: 1e+16 + 1 == 1e+16 in floating point")
    assert "at least 2e+06" in str(refused.value)


def test_a_step_the_doubles_near_the_stop_time_cannot_keep_is_refused(fmu_paths):
    with pytest.raises(OrchestrateError, match=r"^step size 1e-06 cannot be kept near t = 1e\+09: "
                                               r"doubles there are 1.19209e-07 apart"):
        simulate(_car(), start_time=1e9, stop_time=1e9 + 1, step_size=1e-6, output_interval=0.1)


def test_a_time_unit_that_is_not_a_time_is_refused(fmu_paths):
    with pytest.raises(OrchestrateError) as refused:
        simulate(_car(), Experiment(0.0, 1.0, 0.1, time_unit="furlong"))
    assert str(refused.value).startswith("time unit 'furlong' is not a unit of time: use one of "
                                         "s, ms, us")
    assert "month" in str(refused.value) and "year" in str(refused.value)


@pytest.mark.parametrize("unit", ["s", "ms", "min", "h", "d", "day", "month", "year"])
def test_the_time_units_are_accepted(fmu_paths, unit):
    assert simulate(_car(), Experiment(0.0, 0.2, 0.1, time_unit=unit)).info["time_unit"] == unit


def test_numpy_numbers_are_numbers(fmu_paths):
    assert to_real(np.float32(60)) == 60.0 and type(to_real(np.float32(60))) is float
    assert to_integer(np.int64(3)) == 3 and to_integer(np.float64(3.0)) == 3
    assert to_boolean(np.bool_(True)) is True and to_boolean(np.int8(0)) is False
    system = car_system(step_road(1.0, 4.0), {"m_A": np.float32(300.0)})
    result = simulate(system, Experiment(np.float64(0.0), np.float32(1.0), np.float32(0.5),
                                         output_interval=np.float64(0.5)))
    assert result.status == "completed" and list(result.time) == [0.0, 0.5, 1.0]


def test_a_numpy_bool_is_not_a_number():
    with pytest.raises(ValueError, match="needs a number"):
        to_real(np.bool_(True))

"""A transformed connection that overflows stops the run at the first inf, naming it."""

from __future__ import annotations

import numpy as np
import pytest

from fmus import fmu_path
from orchestrate import System, simulate
from orchestrate.errors import FMUError


def test_a_factor_of_1e308_on_the_road_stops_the_run_at_the_step_naming_the_tyre_force(fmu_paths):
    system = System()
    system.add("road_profile", fmu_path("road_profile"),
               parameters={"kind": "step", "amplitude": 0.1, "t_start": 1.0, "t_end": 4.0})
    system.add("quarter_car", fmu_path("quarter_car"), parameter_set="report")
    system.connect("road_profile.y_S", "quarter_car.y_S", factor=1e308)  # y_S = 1e307 m from t = 1 s
    system.connect("road_profile.dy_S", "quarter_car.dy_S")
    with pytest.raises(FMUError, match=r"quarter_car\.F_tyre is inf at t = 1:") as error:
        simulate(system, stop_time=8.0, step_size=1e-3, algorithm="breakpoints")
    kept = error.value.result
    assert kept.status == "failed" and kept.time[-1] < 1.0
    assert np.all(np.isfinite(kept.values))


def _road_turns_nan_at(t_nan: float, monkeypatch) -> None:
    """The road profile's outputs read as NaN from ``t_nan`` on (as a broken FMU's would)."""
    from orchestrate.coupling import Port

    read = Port.read

    def nan_after(port: Port) -> None:
        read(port)
        if port.name == "road_profile" and port.slave.time >= t_nan:
            port.outputs["Real"].array[:] = np.nan
    monkeypatch.setattr(Port, "read", nan_after)


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss_seidel", "breakpoints", "adaptive"])
def test_a_nan_output_on_a_plain_connection_stops_every_algorithm_before_the_next_fmu_steps(
        fmu_paths, monkeypatch, algorithm):
    from orchestrate.errors import NonFiniteValueError
    from tests.helpers.systems import car_system, step_road

    _road_turns_nan_at(0.5, monkeypatch)
    with pytest.raises(NonFiniteValueError, match=r"^road_profile\.y_S is nan at t = ") as error:
        simulate(car_system(step_road(1.0, 4.0)), stop_time=1.0, step_size=0.1, algorithm=algorithm)
    assert error.value.time == pytest.approx(0.5) or algorithm == "adaptive"  # its trial step is longer
    kept = error.value.result
    assert kept.status == "failed" and kept.time[-1] < 0.5
    assert np.all(np.isfinite(kept.values))

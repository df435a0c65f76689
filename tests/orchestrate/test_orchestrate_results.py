"""Recorder and results: output interval independent of the step, chosen variables only,
CSV + JSON sidecar readable by pandas and fmpy, Result.to_pandas / plot / read_csv,
and atomic writes (a failed write leaves neither a target file nor a partial one).
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from fmpy.util import read_csv

from fmus import fmu_path
from orchestrate import Result, System, simulate
from tests.helpers.analytic import REPORT_SYSTEM


def car_system() -> System:
    system = System()
    system.add("road_profile", fmu_path("road_profile"),
               parameters={"kind": "step", "amplitude": 0.1, "t_start": 1.0, "t_end": 4.0})
    system.add("quarter_car", fmu_path("quarter_car"), parameter_set="report")
    system.connect("road_profile.y_S", "quarter_car.y_S")
    system.connect("road_profile.dy_S", "quarter_car.dy_S")
    return system


def fishing_system(value: float = 1.0) -> System:
    system = System()
    system.add("fishing_input", fmu_path("fishing_input"), parameters={"kind": "constant", "value": value})
    system.add("predator_prey", fmu_path("predator_prey"), parameter_set="report_text")
    system.connect("fishing_input.u", "predator_prey.u")
    return system


@pytest.fixture(scope="module")
def every_step(fmu_paths) -> Result:
    return simulate(car_system(), stop_time=8.0, step_size=1e-3, variables=["quarter_car.y_R", "road_profile.y_S"])


def test_output_interval_is_independent_of_the_step(every_step):
    sampled = simulate(car_system(), stop_time=8.0, step_size=1e-3, output_interval=0.1,
                       variables=["quarter_car.y_R", "road_profile.y_S"])
    assert len(sampled.time) == 81
    grid = np.arange(0, 8001, 100)
    np.testing.assert_array_equal(sampled.time, grid * 1e-3)  # communication points n h
    np.testing.assert_allclose(sampled.time, np.arange(81) * 0.1, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(sampled.values, every_step.values[grid])  # same run, subsampled
    assert sampled.info["fmu_steps"] == every_step.info["fmu_steps"] == 16000


def test_output_interval_not_a_multiple_of_the_step(fmu_paths):
    """A sample is taken at the first communication point at or after each k * interval."""
    h, interval, stop = 0.003, 0.01, 0.5
    result = simulate(car_system(), stop_time=stop, step_size=h, output_interval=interval, variables=["quarter_car.y_R"])
    points = np.arange(round(stop / h) + 1) * h
    points[-1] = min(points[-1], stop)
    if points[-1] < stop:
        points = np.append(points, stop)
    expected = []
    for k in range(int(stop / interval + 1e-9) + 1):
        expected.append(points[np.argmax(points >= k * interval - 1e-12)])
    expected = sorted(set(expected) | {points[-1]})
    np.testing.assert_allclose(result.time, expected, rtol=0, atol=1e-15)


def test_adaptive_lands_on_the_output_samples(fmu_paths):
    result = simulate(fishing_system(), stop_time=12.0, step_size=0.01, algorithm="adaptive", output_interval=1.0,
                      variables=["predator_prey.x1"], algorithm_options={"rtol": 1e-6, "atol": 1e-8})
    np.testing.assert_allclose(result.time, np.arange(13.0), rtol=0, atol=1e-12)
    fixed = simulate(fishing_system(), stop_time=12.0, step_size=0.01, output_interval=1.0, variables=["predator_prey.x1"])
    np.testing.assert_allclose(result["predator_prey.x1"], fixed["predator_prey.x1"], rtol=1e-8)


def test_only_the_chosen_variables_are_recorded(fmu_paths, tmp_path):
    chosen = ["quarter_car.F_tyre", "road_profile.y_S", "quarter_car.y_S", "quarter_car.c_R"]
    result = simulate(car_system(), stop_time=2.0, step_size=1e-3, variables=chosen)
    assert sorted(result.columns) == sorted(chosen)
    # an input and a parameter can be recorded too: the value the car received, its stiffness
    np.testing.assert_array_equal(result["quarter_car.y_S"], result["road_profile.y_S"])
    assert np.all(result["quarter_car.c_R"] == 20000.0)
    path = result.to_csv(tmp_path / "chosen.csv")
    header = path.read_text().splitlines()[0].split(",")
    assert header[0] == "time" and sorted(header[1:]) == sorted(chosen)
    with pytest.raises(KeyError, match="no column 'quarter_car.y_R'"):
        result["quarter_car.y_R"]


def test_csv_and_sidecar_round_trip(every_step, tmp_path):
    path = every_step.to_csv(tmp_path / "sub" / "car.csv")  # the folder is created
    assert path == tmp_path / "sub" / "car.csv"
    sidecar = json.loads(path.with_suffix(".json").read_text())
    assert sidecar["units"] == {"time": "s", "quarter_car.y_R": "m", "road_profile.y_S": "m"}
    assert sidecar["columns"] == ["time", *every_step.columns]
    assert sidecar["status"] == "completed" and sidecar["info"]["fmu_steps"] == 16000
    frame = pd.read_csv(path)
    traj = read_csv(str(path))
    np.testing.assert_array_equal(frame["time"], every_step.time)
    for column in every_step.columns:  # %.17g: every double survives the text round trip
        np.testing.assert_array_equal(frame[column], every_step[column])
        np.testing.assert_array_equal(traj[column], every_step[column])
    back = Result.read_csv(path)
    assert back.columns == every_step.columns and back.units == every_step.units
    np.testing.assert_array_equal(back.values, every_step.values)
    np.testing.assert_array_equal(back.time, every_step.time)
    y, _ = REPORT_SYSTEM.pulse(frame["time"].to_numpy(), 0.1, 1.0, 4.0)
    assert np.max(np.abs(frame["quarter_car.y_R"] - y)) < 1e-9


def test_booleans_are_written_as_numbers(fmu_paths, tmp_path):
    result = simulate(fishing_system(), stop_time=1.0, step_size=0.1,
                      variables=["predator_prey.prey_extinct", "predator_prey.x1"])
    path = result.to_csv(tmp_path / "b.csv")
    traj = read_csv(str(path))
    assert set(traj["predator_prey.prey_extinct"]) == {0.0}


def test_to_pandas_and_plot(every_step):
    frame = every_step.to_pandas()
    assert frame.index.name == "time"
    np.testing.assert_array_equal(frame.index.to_numpy(), every_step.time)
    assert list(frame.columns) == every_step.columns
    assert frame.attrs["units"]["quarter_car.y_R"] == "m"
    from matplotlib.figure import Figure
    import matplotlib.pyplot as plt

    figure = every_step.plot()
    try:
        assert isinstance(figure, Figure)
        (ax,) = figure.axes
        assert len(ax.lines) == 2
        assert ax.get_xlabel() == "time [s]"
        assert {t.get_text() for t in ax.get_legend().get_texts()} == {
            "quarter_car.y_R [m]", "road_profile.y_S [m]"}
        np.testing.assert_array_equal(ax.lines[0].get_xdata(), every_step.time)
    finally:
        plt.close(figure)


# -- atomic writes ---------------------------------------------------------------------------

def _failing_savetxt(monkeypatch):
    """numpy.savetxt that writes part of the table, then fails (a full disk)."""
    real = np.savetxt

    def savetxt(fname, table, *args, **kwargs):
        real(fname, table[: len(table) // 2], *args, **kwargs)
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(np, "savetxt", savetxt)


def test_a_failed_write_leaves_no_file(every_step, tmp_path, monkeypatch):
    _failing_savetxt(monkeypatch)
    target = tmp_path / "result.csv"
    with pytest.raises(OSError, match="No space left"):
        every_step.to_csv(target)
    assert list(tmp_path.iterdir()) == []  # neither the target nor a partial file


def test_a_failed_write_keeps_the_previous_complete_file(every_step, tmp_path, monkeypatch):
    target = every_step.to_csv(tmp_path / "result.csv")
    before = target.read_bytes(), target.with_suffix(".json").read_bytes()
    _failing_savetxt(monkeypatch)
    with pytest.raises(OSError):
        every_step.to_csv(target)
    assert (target.read_bytes(), target.with_suffix(".json").read_bytes()) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["result.csv", "result.json"]


def test_a_scenario_whose_write_fails_leaves_no_csv(fmu_paths, tmp_path, monkeypatch):
    from orchestrate.course.scenarios import run_scenario

    _failing_savetxt(monkeypatch)
    with pytest.raises(OSError):
        run_scenario("predator_prey", tmp_path, progress=False, figures=False)
    assert [p.name for p in tmp_path.iterdir()] == []


def test_columns_come_in_the_requested_order_and_sys_path_does_not_grow(fmu_paths):
    import sys

    from orchestrate import System, simulate

    system = System()
    system.add("road_profile", fmu_paths["road_profile"])
    system.add("quarter_car", fmu_paths["quarter_car"], parameter_set="report")
    system.connect("road_profile.y_S", "quarter_car.y_S")
    wanted = ["quarter_car.y_R", "road_profile.y_S", "quarter_car.F_tyre", "road_profile.t_next"]
    simulate(system, stop_time=0.01, step_size=0.001, variables=wanted, progress=False)
    entries = len(sys.path)
    result = simulate(system, stop_time=0.01, step_size=0.001, variables=wanted, progress=False)
    assert result.columns == wanted
    assert len(sys.path) == entries
    everything = simulate(system, stop_time=0.01, step_size=0.001, progress=False)
    assert everything.columns[:3] == ["road_profile.y_S", "road_profile.dy_S", "road_profile.t_next"]

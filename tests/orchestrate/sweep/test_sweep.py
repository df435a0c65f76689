"""Sweeps without Dask: axes, metrics, the Wk filter, instance reuse, failures, resume, CLI errors."""

from __future__ import annotations

import argparse
import json
import math
import pickle
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from orchestrate import Case, Experiment, System
from orchestrate.results import Result
from orchestrate.sweep import Sweep, SweepError, run_sweep
from orchestrate.course.studies import suspension_design  # noqa: F401 (adds the rms_wk reducer)
from orchestrate.course.studies.comfort import WK_TABLE, wk_filter, wk_gain
from orchestrate.sweep import metrics
from orchestrate.sweep.command import register
from orchestrate.sweep.metrics import MetricError, parse_metric, reducer_names, register_weighted_rms
from orchestrate.sweep.params import ParameterError, parse_axis
from orchestrate.sweep.pool import SlavePool


def quarter_car_case(paths, stop_time=0.5) -> Case:
    system = System()
    system.add("road_profile", paths["road_profile"], {"kind": "iso8608", "iso_class": "C",
                                                       "speed": 20.0, "seed": 1})
    system.add("quarter_car", paths["quarter_car"], parameter_set="passenger_car")
    system.connect("road_profile.y_S", "quarter_car.y_S")
    system.connect("road_profile.dy_S", "quarter_car.dy_S")
    return Case(system, Experiment(stop_time=stop_time, step_size=0.001))


METRICS = ["rms:quarter_car.a_A", "peak=peak:quarter_car.F_tyre", "rms_wk:quarter_car.a_A@0.2"]


# -- axes ----------------------------------------------------------------------------------
def test_axis_grammar():
    assert parse_axis("quarter_car.c_A=1:3:3").grid_values() == [1.0, 2.0, 3.0]
    assert np.allclose(parse_axis("quarter_car.c_A=1:100:3:log").grid_values(), [1, 10, 100])
    assert parse_axis("road_profile.iso_class=A,C").values == ("A", "C")
    assert parse_axis("quarter_car.d=500").grid_values() == [500]
    for bad in ("quarter_car.c_A", "c_A=1:2:3", "quarter_car.c_A=1:x:3", "quarter_car.c_A=3:1:3",
                "quarter_car.c_A=1:2:0", "quarter_car.c_A=0:1:3:log", "quarter_car.c_A=1:2:3:4"):
        with pytest.raises(ParameterError):
            parse_axis(bad)


def test_grid_and_random_plans(fmu_paths):
    base = quarter_car_case(fmu_paths)
    grid = Sweep(base, ["quarter_car.c_A=10000:20000:3", "quarter_car.d=500,1500"], METRICS)
    assert [r.parameters for r in grid.runs][:3] == [
        {"quarter_car.c_A": 10000.0, "quarter_car.d": 500.0},
        {"quarter_car.c_A": 10000.0, "quarter_car.d": 1500.0},
        {"quarter_car.c_A": 15000.0, "quarter_car.d": 500.0}]
    assert len(grid.runs) == 6
    sample = Sweep(base, ["quarter_car.c_A=10000:20000", "road_profile.seed=1:5"], METRICS,
                   samples=20, seed=3)
    again = Sweep(base, ["quarter_car.c_A=10000:20000", "road_profile.seed=1:5"], METRICS,
                  samples=20, seed=3)
    assert [r.parameters for r in sample.runs] == [r.parameters for r in again.runs]
    seeds = {r.parameters["road_profile.seed"] for r in sample.runs}
    assert seeds <= {1, 2, 3, 4, 5} and all(isinstance(s, int) for s in seeds)
    assert all(10000 <= r.parameters["quarter_car.c_A"] <= 20000 for r in sample.runs)
    lhs = Sweep(base, ["quarter_car.c_A=10000:20000"], METRICS, samples=10, seed=1, sampling="lhs")
    bins = sorted(int((r.parameters["quarter_car.c_A"] - 10000) / 1000) for r in lhs.runs)
    assert bins == list(range(10))  # one sample per stratum


def test_unknown_or_wrong_parameters_are_refused(fmu_paths):
    base = quarter_car_case(fmu_paths)
    cases = {"quarter_car.nope=1:2:2": "no variable 'nope'",
             "car.c_A=1:2:2": "no instance 'car'",
             "quarter_car.a_A=1:2:2": "not a parameter",
             "road_profile.seed=1:2:3": "needs an integer, got 1.5",
             "road_profile.iso_class=1:2:2": "list its values",
             "road_profile.seed=1,99999999999": "does not fit an FMI Integer",
             "road_profile.seed=2147483647:2147483648:2": "2147483647",
             "quarter_car.y_S=0:0.1:2": "fed by the connection road_profile.y_S -> quarter_car.y_S"}
    for text, message in cases.items():
        with pytest.raises(SweepError, match=message):
            Sweep(base, [text], METRICS).check()
    with pytest.raises(SweepError, match="needs the number of points"):
        Sweep(base, ["quarter_car.c_A=1:2"], METRICS).check()
    with pytest.raises(SweepError, match="has no variable 'zz'"):
        Sweep(base, ["quarter_car.d=1000"], ["rms:quarter_car.zz"]).check()


# -- metrics ---------------------------------------------------------------------------------
def _result(t, x):
    return Result(np.asarray(t, float), ["m.x"], np.asarray(x, float)[:, None])


def test_reducers_on_a_known_signal():
    t = np.linspace(0.0, 2.0, 20001)
    x = np.sin(2 * np.pi * t)
    r = _result(t, x)
    value = lambda text: parse_metric(text).evaluate(r)  # noqa: E731
    assert value("rms:m.x") == pytest.approx(1 / math.sqrt(2), rel=1e-6)
    assert value("mean:m.x") == pytest.approx(0.0, abs=1e-9)
    assert value("final:m.x") == pytest.approx(0.0, abs=1e-9)
    assert value("max:m.x") == pytest.approx(1.0)
    assert value("time_of_max:m.x") == pytest.approx(0.25)
    assert value("first_time:m.x<=-0.5") == pytest.approx(7 / 12, abs=1e-6)
    assert value("first_time:m.x>2") != value("first_time:m.x>2")  # NaN: never
    assert value("integral:m.x@0:0.5") == pytest.approx(1 / math.pi, rel=1e-6)
    assert value("rms:m.x@0.25:0.75") == pytest.approx(1 / math.sqrt(2), rel=1e-6)
    assert parse_metric("t=first_time:predator_prey.x2<=0").column == "t"
    for bad in ("rms", "rms:x", "bogus:a.b", "first_time:a.b", "rms:a.b<=0", "rms:a.b@2:1"):
        with pytest.raises(MetricError):
            parse_metric(bad)


def _derivative(values, sample_interval):
    return np.gradient(values, sample_interval)


def test_a_registered_weighting_is_a_reducer_that_workers_can_unpickle(monkeypatch):
    """A study's weighting gets the sample interval; the metric carries it to workers."""
    monkeypatch.setattr(metrics, "_WEIGHTINGS", dict(metrics._WEIGHTINGS))
    register_weighted_rms("rms_derivative", _derivative)
    assert "rms_derivative" in reducer_names()
    t = np.linspace(0.0, 2.0, 20001)
    r = _result(t, np.sin(2 * np.pi * t))
    metric = pickle.loads(pickle.dumps(parse_metric("rms_derivative:m.x@0.5:1.5")))
    assert metric.evaluate(r) == pytest.approx(2 * np.pi / math.sqrt(2), rel=1e-6)
    uneven = _result(np.r_[0.0, 0.1, 0.3, 0.6], [0.0, 1.0, 2.0, 3.0])
    with pytest.raises(MetricError, match="evenly spaced samples"):
        metric.evaluate(uneven)
    with pytest.raises(MetricError, match="unknown reducer 'rms_none'.*rms_derivative"):
        parse_metric("rms_none:m.x")
    for taken in ("rms", "Not-A-Name"):
        with pytest.raises(MetricError, match="cannot register reducer"):
            register_weighted_rms(taken, _derivative)


def test_wk_weighting_matches_iso_2631_table_and_filters_a_sine():
    f = np.array(list(WK_TABLE))
    assert np.max(np.abs(wk_gain(f) / np.array(list(WK_TABLE.values())) - 1)) < 0.004
    h = 0.001
    t = np.arange(0, 20, h)
    for frequency in (1.0, 6.3, 16.0):
        weighted = wk_filter(np.sin(2 * np.pi * frequency * t), h)
        rms = math.sqrt(np.mean(weighted[t > 10] ** 2))
        assert rms == pytest.approx(WK_TABLE[frequency] / math.sqrt(2), rel=0.01)


# -- runs ----------------------------------------------------------------------------------
def test_instances_are_reused_and_results_unchanged(fmu_paths):
    from orchestrate import Execution
    from orchestrate.experiment import Experiment

    base = quarter_car_case(fmu_paths, stop_time=0.2)
    pool = SlavePool()
    experiment = Experiment(stop_time=0.2, step_size=0.001)
    first = [Execution(base.system.check(), experiment, slave_pool=pool).run() for _ in range(3)]
    assert pool.instantiated == 2 and pool.reused == 4 and len(pool) == 2
    fresh = Execution(base.system.check(), experiment).run()
    for result in first:
        assert np.array_equal(result.values, fresh.values)
    pool.close()


def test_failed_run_is_a_row_and_the_sweep_goes_on(fmu_paths, tmp_path):
    sweep = Sweep(quarter_car_case(fmu_paths, 0.3), ["quarter_car.c_A=0,16000"], METRICS)
    outcome = run_sweep(sweep, tmp_path / "out", scheduler="serial", progress=False)
    table = outcome.table
    assert list(table["status"]) == ["failed", "completed"]
    assert "c_A = 0.0 N/m is below the allowed range" in table["message"][0]
    assert "\n" not in table["message"][0]
    assert math.isnan(table["rms:quarter_car.a_A"][0]) and table["rms:quarter_car.a_A"][1] > 0
    assert outcome.failed == 1
    csv = pd.read_csv(tmp_path / "out" / "results.csv")
    parquet = pd.read_parquet(tmp_path / "out" / "results.parquet")
    assert list(csv.columns) == sweep.columns() == list(parquet.columns)
    assert np.allclose(csv["peak"], parquet["peak"], equal_nan=True)


def test_interrupted_sweep_resumes_without_redoing_runs(fmu_paths, tmp_path):
    sweep = Sweep(quarter_car_case(fmu_paths, 0.2), ["quarter_car.d=600:2400:4"], METRICS)
    out = tmp_path / "out"

    def interrupt(record):
        if record.index == 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(sweep, out, scheduler="serial", progress=False, on_record=interrupt)
    assert sorted(p.name for p in (out / "runs").iterdir()) == ["run_000000.json", "run_000001.json"]
    assert not (out / "results.csv").exists() and not (out / "results.parquet").exists()
    resumed = run_sweep(sweep, out, scheduler="serial", progress=False)
    assert (resumed.executed, resumed.skipped) == (2, 2)
    whole = run_sweep(sweep, None, scheduler="serial", progress=False)
    pd.testing.assert_frame_equal(resumed.table, whole.table)
    again = run_sweep(sweep, out, scheduler="serial", progress=False)
    assert (again.executed, again.skipped) == (0, 4)
    other = Sweep(quarter_car_case(fmu_paths, 0.2), ["quarter_car.d=600:2400:3"], METRICS)
    with pytest.raises(SweepError, match="different sweep"):
        run_sweep(other, out, scheduler="serial", progress=False)
    assert json.loads((out / "sweep.json").read_text())["axes"] == ["quarter_car.d=600.0:2400.0:4"]


@pytest.mark.parametrize("edit, problem", [
    (lambda row: row.update(peak="1871.9"), "has peak = '1871.9', not a number"),
    (lambda row: row.update({"quarter_car.d": 100.0}), "has quarter_car.d = 100.0 where the sweep sets 2400.0"),
    (lambda row: row.pop("rms:quarter_car.a_A"), "has rms:quarter_car.a_A = None, not a number"),
])
def test_a_run_file_that_does_not_fit_the_sweep_is_run_again(fmu_paths, tmp_path, edit, problem):
    sweep = Sweep(quarter_car_case(fmu_paths, 0.2), ["quarter_car.d=600:2400:2"], METRICS)
    out = tmp_path / "out"
    first = run_sweep(sweep, out, scheduler="serial", progress=False)
    stored = out / "runs" / "run_000001.json"
    content = json.loads(stored.read_text())
    edit(content["row"])
    stored.write_text(json.dumps(content))
    resumed = run_sweep(sweep, out, scheduler="serial", progress=False)
    assert (resumed.executed, resumed.skipped) == (1, 1)
    assert f"{stored} {problem}: run 1 is done again" in resumed.message
    pd.testing.assert_frame_equal(resumed.table, first.table)
    pd.testing.assert_frame_equal(pd.read_parquet(out / "results.parquet"), first.table)
    assert json.loads(stored.read_text())["row"] == json.loads(json.dumps(first.table.iloc[1].to_dict()))


# -- command line --------------------------------------------------------------------------
def _cli(argv):
    parser = argparse.ArgumentParser(prog="orchestrate")
    register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["sweep", *argv])
    return args.func(args)


@pytest.mark.parametrize("argv, message", [
    (["--param", "predator_prey.v1=0:0.1"], "needs the number of points"),
    (["--param", "predator_prey.v1=0:0.1:x"], "malformed --param"),
    (["--param", "predator_prey.nope=0:0.1:2"], "unknown parameter predator_prey.nope"),
    (["--metric", "rms:predator_prey"], "malformed metric"),
    (["--param", "predator_prey.v1=0:0.1:2", "--random", "3"], "with --random give a range"),
    (["--param", "predator_prey.v1=0:0.1:2", "--scheduler", "tcp://127.0.0.1:9",
      "--timeout", "0.5"], "cannot reach the Dask scheduler at tcp://127.0.0.1:9"),
    (["--param", "predator_prey.v1=0:0.1:2", "--scheduler", "notaurl"],
     "--scheduler 'notaurl' is not a Dask scheduler address"),
    (["--param", "predator_prey.v1=0:0.1:2", "--step-size", "0"], "step size 0.0 must be a positive"),
    (["--param", "predator_prey.v1=0:0.1:2", "--stop-time", "-1"],
     "stop time -1.0 must be a number greater than the start time 0.0"),
    (["--param", "predator_prey.v1=1:2:100000000"],
     "the grid has 100000000 runs, more than the limit of 1000000"),
    (["--param", "predator_prey.v1=0:0.1:2000", "--param", "predator_prey.v2=0:0.1:2000"],
     "the grid has 4000000 runs"),
    (["--param", "predator_prey.v1=0:0.1", "--random", "1000001"],
     "the random sample has 1000001 runs"),
])
def test_bad_input_gives_one_line_and_status_2(fmu_paths, tmp_path, capsys, argv, message):
    out = tmp_path / "out"
    status = _cli(["fishing_map", *argv, "-o", str(out)])
    err = capsys.readouterr().err
    assert status == 2
    assert err.startswith("orchestrate sweep: error: ") and err.count("\n") == 1, err
    assert message in err and "Traceback" not in err
    assert not out.exists()


def test_cli_serial_sweep_writes_the_table(fmu_paths, tmp_path, capsys):
    out = tmp_path / "out"
    status = _cli(["fishing_map", "--param", "predator_prey.v1=0.1", "--param",
                   "predator_prey.v2=0,0.1", "--stop-time", "120", "--serial", "-o", str(out)])
    assert status == 0, capsys.readouterr().err
    table = pd.read_csv(out / "results.csv")
    assert list(table["status"]) == ["completed", "terminated"]
    assert table["t_predator_extinct"][1] == pytest.approx(67.8784, abs=1e-3)
    assert (out / "figures" / "fishing_map.png").exists()


def test_sweep_of_an_ssp_file_resumes_across_loads(fmu_paths, tmp_path):
    from orchestrate import ssp
    base = quarter_car_case(fmu_paths, stop_time=0.2)
    package = ssp.export_ssp(base.system, tmp_path / "car.ssp", stop_time=0.2, step_size=0.001)
    out = tmp_path / "out"
    first = run_sweep(Sweep(ssp.load_case(package), ["quarter_car.d=800,1600"], METRICS), out,
                      scheduler="serial", progress=False)
    again = run_sweep(Sweep(ssp.load_case(package), ["quarter_car.d=800,1600"], METRICS), out,
                      scheduler="serial", progress=False)
    assert (first.executed, again.executed, again.skipped) == (2, 0, 2)
    direct = run_sweep(Sweep(base, ["quarter_car.d=800,1600"], METRICS), scheduler="serial",
                       progress=False)
    pd.testing.assert_frame_equal(first.table, direct.table)


def test_progress_bar_shows_runs_per_second_and_time_left(capsys):
    from orchestrate.sweep.engine import _progress_bar

    bar = _progress_bar(10, True)
    for _ in range(4):
        bar.update(1)
    bar.refresh()
    text = capsys.readouterr().err
    bar.close()
    assert "4/10" in text and "run/s" in text
    assert re.search(r"\[\d\d:\d\d<\d\d:\d\d", text)  # elapsed<left


def test_shipped_fmu_bytes_are_checked_against_their_sha256(fmu_paths, tmp_path):
    import hashlib

    from orchestrate.sweep.shipping import read_fmus, store_fmus

    shipped, blobs = read_fmus(quarter_car_case(fmu_paths).system)
    paths = store_fmus(shipped, blobs, tmp_path / "kept")
    for name in ("road_profile", "quarter_car"):
        data = Path(fmu_paths[name]).read_bytes()
        assert paths[name].read_bytes() == data
        assert paths[name].parent.name == hashlib.sha256(data).hexdigest()
    sha = shipped["quarter_car"].sha256
    damaged = {**blobs, sha: blobs[sha][:-1] + b"x"}
    with pytest.raises(SweepError, match="FMU quarter_car.fmu arrived damaged"):
        store_fmus(shipped, damaged, tmp_path / "other")
    assert not (tmp_path / "other" / sha).exists()  # nothing half-written


def test_worker_environment_mismatches_are_each_named():
    from orchestrate.sweep.worker_check import environment_problems, worker_environment

    mine = worker_environment()
    assert mine["import_error"] == "" and mine["versions"]["fmu-course"] == "0.1.0"
    assert environment_problems(mine, mine) == []
    theirs = {**mine, "python": "3.9", "versions": {**mine["versions"], "fmu-course": "0.0.9"},
              "import_error": "ModuleNotFoundError: No module named 'orchestrate'"}
    assert environment_problems(mine, theirs) == [
        "cannot import orchestrate (ModuleNotFoundError: No module named 'orchestrate')",
        f"runs Python 3.9, the client {mine['python']}",
        "has fmu-course 0.0.9, the client 0.1.0"]


def test_a_metric_window_outside_the_run_is_refused_up_front_and_an_empty_one_names_the_run(fmu_paths):
    base = quarter_car_case(fmu_paths, stop_time=0.5)
    with pytest.raises(SweepError, match=r"'rms:quarter_car.a_A@5': the window @5 lies outside the "
                                         r"run from 0 to 0\.5: choose FROM and TO within the run"):
        Sweep(base, ["quarter_car.d=1000"], ["rms:quarter_car.a_A@5"]).check()
    with pytest.raises(SweepError, match=r"window @-2:-1 lies outside the run from 0 to 0\.5"):
        Sweep(base, ["quarter_car.d=1000"], ["rms:quarter_car.a_A@-2:-1"]).check()
    # a window between two samples of a run holds none: the run is told so, not given NaN
    samples = Result(np.array([0.0, 1.0, 2.0]), ["m.x"], np.array([[0.0], [1.0], [2.0]]))
    with pytest.raises(MetricError, match=r"window @1.2:1.8 holds no sample of the run from 0 to 2"):
        parse_metric("max:m.x@1.2:1.8").evaluate(samples)
    assert parse_metric("max:m.x@1:1.8").evaluate(samples) == 1.0

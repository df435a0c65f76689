"""Inputs from files (orchestrate.inputs) on our FMUs: API, table forms, errors, command line, sweeps.

The reference of a file-fed input is the same signal made by our fishing_input
generator FMU: a fishing window u = 1 on [2, 5) months written as a table with
repeated time rows must drive predator_prey to the very same trajectory.
"""

from __future__ import annotations

import argparse

import numpy as np
import pandas as pd
import pytest

from fmus import fmu_path
from orchestrate import System, simulate
from orchestrate.cli import main
from orchestrate.errors import ValidationError
from orchestrate.inputs import InputSignal, bind_inputs
from orchestrate.ssp import export_ssp
from orchestrate.sweep import BaseCase, Sweep, run_sweep
from orchestrate.sweep.command import register

STOP, STEP = 8.0, 0.01
WINDOW_CSV = "time,predator_prey.u\n0,0\n2,0\n2,1\n5,1\n5,0\n8,0\n"


def lake() -> System:
    return System().add("predator_prey", fmu_path("predator_prey"), parameter_set="report_text")


def generator_fed() -> System:
    system = System()
    system.add("fishing_input", fmu_path("fishing_input"),
               {"kind": "window", "value": 1.0, "t_start": 2.0, "t_end": 5.0})
    system.add("predator_prey", fmu_path("predator_prey"), parameter_set="report_text")
    system.connect("fishing_input.u", "predator_prey.u")
    return system


@pytest.fixture(scope="module")
def reference(fmu_paths):
    return simulate(generator_fed(), stop_time=STOP, step_size=STEP, progress=False)


@pytest.fixture
def window_csv(tmp_path):
    path = tmp_path / "window.csv"
    path.write_text(WINDOW_CSV)
    return path


def _same_trajectory(result, reference) -> None:
    for name in ("predator_prey.x1", "predator_prey.x2"):
        assert np.array_equal(result[name], reference[name]), name


# -- the API --------------------------------------------------------------------------------
def test_file_input_drives_the_model_like_the_generator(reference, window_csv):
    result = simulate(lake(), stop_time=STOP, step_size=STEP, inputs=window_csv, progress=False,
                      variables=["predator_prey.x1", "predator_prey.x2", "predator_prey.u"])
    _same_trajectory(result, reference)
    on = (result.time >= 2.0) & (result.time < 5.0)
    assert np.array_equal(result["predator_prey.u"], np.where(on, 1.0, 0.0))  # exact, step at the rows


def test_a_plain_variable_column_is_the_only_instances_input(reference, tmp_path):
    path = tmp_path / "plain.csv"
    path.write_text(WINDOW_CSV.replace("predator_prey.u", "u"))
    _same_trajectory(simulate(lake(), stop_time=STOP, step_size=STEP, inputs=path, progress=False), reference)


def test_arrays_and_mappings_are_tables_too(reference):
    times = [0.0, 2.0, 2.0, 5.0, 5.0, 8.0]
    values = [0.0, 0.0, 1.0, 1.0, 0.0, 0.0]
    structured = np.array(list(zip(times, values)), dtype=[("time", float), ("u", float)])
    for table in (structured, {"time": times, "predator_prey.u": values}):
        _same_trajectory(simulate(lake(), stop_time=STOP, step_size=STEP, inputs=table, progress=False), reference)


def test_execution_takes_inputs(reference, window_csv):
    from orchestrate.execution import Execution
    from orchestrate.experiment import Experiment

    result = Execution(lake().check(), Experiment(stop_time=STOP, step_size=STEP), progress=False,
                       inputs=window_csv).run()
    _same_trajectory(result, reference)


# -- interpolation rules (hand-written expectations) ------------------------------------
def _signal(times, values, linear=True, kind="Real") -> InputSignal:
    return InputSignal("c", "i", "v", kind, linear, np.array(times, dtype=float), list(values))


def test_real_is_linear_between_rows_and_exact_at_them():
    s = _signal([0.0, 1.0, 3.0], [1.0, 3.0, -1.0])
    assert [s.value_at(t) for t in (0.0, 1.0, 3.0)] == [1.0, 3.0, -1.0]
    assert s.value_at(0.25) == 1.5 and s.value_at(2.0) == 1.0
    assert s.value_at(-1.0) == 1.0 and s.value_at(7.0) == -1.0  # held outside the table
    assert s.value_at(1.0 - 1e-12, tolerance=1e-9) == 3.0  # a grid time within rounding of a row


def test_a_repeated_time_is_a_step():
    s = _signal([0.0, 1.0, 1.0, 2.0], [0.0, 2.0, 10.0, 12.0])
    assert s.value_at(0.5) == 1.0  # towards the value before the step
    assert s.value_at(1.0) == 10.0  # at the step: the value after it (as fmpy)
    assert s.value_at(1.5) == 11.0


def test_held_signals_keep_the_last_rows_value():
    s = _signal([0.0, 1.0, 2.0], [5, 7, 9], linear=False, kind="Integer")
    assert [s.value_at(t) for t in (0.0, 0.999, 1.0, 1.5, 2.0, 9.0)] == [5, 5, 7, 7, 9, 9]
    assert s.value_at(0.9999999999, tolerance=1e-9) == 7


def test_hold_suffix_holds_a_real_column(fmu_paths):
    (signal,) = bind_inputs({"time": [0.0, 1.0], "predator_prey.u:hold": [0.0, 1.0]}, lake(),
                            lake().load())
    assert not signal.linear and signal.value_at(0.5) == 0.0 and signal.value_at(1.0) == 1.0


# -- bad input: a ValidationError naming the column or row and the fix -------------------
BAD_TABLES = {
    "unknown instance": ("time,pond.u\n0,1\n", "column 'pond.u'", ["no instance 'pond'", "predator_prey"]),
    "unknown variable": ("time,predator_prey.w\n0,1\n", "column 'predator_prey.w'",
                         ["has no variable 'w'", "its inputs are u"]),
    "not an input": ("time,predator_prey.v1\n0,1\n", "column 'predator_prey.v1'",
                     ["is a parameter, not an input", "--set"]),
    "decreasing time": ("time,u\n0,1\n2,1\n1,1\n", "line 4", ["comes after 2", "time order"]),
    "text in a number column": ("time,u\n0,1\n1,lots\n", "line 3 column 'u'", ["needs a number", "'lots'"]),
    "time not a number": ("time,u\nzero,1\n", "line 2", ["time 'zero' is not a number"]),
    "no time column": ("t,u\n0,1\n", "", ["first column is 't'", "'time'"]),
    "ragged row": ("time,u\n0,1,2\n", "line 2", ["3 cells", "2 columns"]),
    "no rows": ("time,u\n", "", ["has no rows"]),
    "two columns for one input": ("time,u,predator_prey.u\n0,1,1\n", "column 'predator_prey.u'",
                                  ["fed by column 'u' already"]),
}


@pytest.mark.parametrize("case", list(BAD_TABLES))
def test_bad_tables_are_refused_naming_the_place(case, fmu_paths, tmp_path):
    text, where, words = BAD_TABLES[case]
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ValidationError) as caught:
        simulate(lake(), stop_time=1.0, step_size=0.1, inputs=path, progress=False)
    (problem,) = caught.value.problems
    assert problem.where == f"{path} {where}".strip(), problem
    assert all(w in problem.message for w in words), problem


def test_an_input_fed_by_a_connection_is_refused(fmu_paths, window_csv):
    with pytest.raises(ValidationError, match="already fed by the connection from fishing_input.u"):
        simulate(generator_fed(), stop_time=1.0, step_size=0.1, inputs=window_csv, progress=False)


def test_a_missing_file_is_one_problem(fmu_paths, tmp_path):
    with pytest.raises(ValidationError, match="cannot read the input file"):
        simulate(lake(), stop_time=1.0, step_size=0.1, inputs=tmp_path / "nothing.csv", progress=False)


# -- command line ------------------------------------------------------------------------
@pytest.fixture
def lake_ssp(fmu_paths, tmp_path):
    return export_ssp(lake(), tmp_path / "lake.ssp", stop_time=STOP, step_size=STEP)


def test_run_ssp_with_an_input_file(lake_ssp, window_csv, reference, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", str(lake_ssp), "-o", str(out), "--input-file", str(window_csv)]) == 0, \
        capsys.readouterr().err
    table = pd.read_csv(out / "lake.csv")
    assert np.array_equal(table["predator_prey.x1"].to_numpy(), reference["predator_prey.x1"])


@pytest.mark.parametrize("target", ["ssp", "predator_prey"])
def test_run_with_a_bad_input_file_is_status_2_and_writes_nothing(target, lake_ssp, tmp_path, capsys):
    path = tmp_path / "bad.csv"
    path.write_text("time,predator_prey.u\n0,1\n1,x\n")
    out = tmp_path / "out"
    status = main(["run", str(lake_ssp) if target == "ssp" else target, "-o", str(out),
                   "--input-file", str(path)])
    err = capsys.readouterr().err
    assert status == 2 and "Traceback" not in err
    # the scenario's u is fed by its fishing_input already; the SSP's u gets text
    assert ("already fed" if target == "predator_prey" else "needs a number, got 'x'") in err
    assert not out.exists()


# -- sweeps ------------------------------------------------------------------------------
def test_every_run_of_a_sweep_takes_the_inputs(fmu_paths, window_csv, tmp_path):
    sweep = Sweep(BaseCase(lake(), stop_time=STOP, step_size=STEP, inputs=window_csv),
                  ["predator_prey.v1=0.1,0.2"], ["final:predator_prey.x1"])
    table = run_sweep(sweep, None, scheduler="serial", progress=False).table
    for v1, final in zip(table["predator_prey.v1"], table["final:predator_prey.x1"]):
        expected = generator_fed()
        expected.set("predator_prey.v1", v1)
        assert final == simulate(expected, stop_time=STOP, step_size=STEP, progress=False)["predator_prey.x1"][-1]


def test_sweep_command_takes_an_input_file(lake_ssp, window_csv, tmp_path, capsys):
    parser = argparse.ArgumentParser(prog="orchestrate")
    register(parser.add_subparsers(dest="command"))
    out = tmp_path / "out"
    args = parser.parse_args(["sweep", str(lake_ssp), "--param", "predator_prey.v1=0.1",
                              "--metric", "final:predator_prey.x1", "--input-file", str(window_csv),
                              "--serial", "-o", str(out)])
    assert args.func(args) == 0, capsys.readouterr().err
    bad = parser.parse_args(["sweep", str(lake_ssp), "--param", "predator_prey.v1=0.1",
                             "--metric", "final:predator_prey.x1", "--input-file",
                             str(tmp_path / "none.csv"), "--serial", "-o", str(tmp_path / "bad")])
    assert bad.func(bad) == 2
    assert "cannot read the input file" in capsys.readouterr().err
    assert not (tmp_path / "bad").exists()


# -- variable-step algorithms land on the rows -------------------------------------------
def test_adaptive_steps_onto_the_rows_and_keeps_the_trajectory(reference, window_csv):
    result = simulate(lake(), stop_time=STOP, step_size=STEP, algorithm="adaptive", inputs=window_csv, progress=False,
                      variables=["predator_prey.x1", "predator_prey.u"])
    assert {2.0, 5.0} <= set(result.time)  # never steps over the window's edges
    assert len(result.time) < 100  # and still takes long steps elsewhere
    on = (result.time >= 2.0) & (result.time < 5.0)
    assert np.array_equal(result["predator_prey.u"], np.where(on, 1.0, 0.0))
    assert result["predator_prey.x1"][-1] == pytest.approx(reference["predator_prey.x1"][-1], rel=1e-9)


def test_breakpoints_adds_communication_points_at_rows_off_the_grid(fmu_paths, tmp_path):
    path = tmp_path / "off_grid.csv"
    path.write_text(WINDOW_CSV.replace("\n2,", "\n2.005,"))
    jacobi = simulate(lake(), stop_time=STOP, step_size=STEP, inputs=path, progress=False)
    breakpoints = simulate(lake(), stop_time=STOP, step_size=STEP, algorithm="breakpoints", inputs=path, progress=False)
    assert 2.005 in set(breakpoints.time) and 2.005 not in set(jacobi.time)
    assert len(breakpoints.time) == len(jacobi.time) + 1

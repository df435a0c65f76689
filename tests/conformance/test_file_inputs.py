"""Inputs from a file on a C FMU with Real, Integer, Boolean and String inputs (``typed_echo``).

``typed_echo`` echoes each input to an output (direct feedthrough) and integrates
the numeric ones over each step with the input held (``r_sum += h r_in``...).  The
echoes show what orchestrate set at each communication point: at the table's rows
the row's value exactly, Real linear between rows, Integer/Boolean/String held.
The integrals are compared with ``fmpy.simulate_fmu(input=...)`` on the same FMU
and the same file read by fmpy's own CSV reader.
"""

from __future__ import annotations

import fmpy
import numpy as np
import pytest
from fmpy.util import read_csv

from orchestrate import System, simulate
from orchestrate.errors import ValidationError

STOP, STEP = 1.0, 0.125
#: rows at 0, 0.5 (twice: a step) and 1; grid points 0.125 apart, between the rows too
NUMERIC = "time,r_in,i_in,b_in\n0,0,1,0\n0.5,2,3,0\n0.5,4,5,1\n1,3,7,0\n"
TEXT = "time,typed_echo.r_in,typed_echo.s_in,mode\n0,1,ab,2\n0.25,1,hello,2\n0.25,1,x,3\n0.75,2,,1\n"


def _run(c_fmu, path, **kwargs):
    system = System().add("typed_echo", c_fmu("typed_echo"))
    return simulate(system, stop_time=STOP, step_size=STEP, inputs=path, progress=False, **kwargs)


@pytest.fixture
def numeric_csv(tmp_path):
    path = tmp_path / "numeric.csv"
    path.write_text(NUMERIC)
    return path


def test_values_are_exact_at_rows_linear_between_and_held(c_fmu, numeric_csv):
    result = _run(c_fmu, numeric_csv)
    t = result.time
    assert np.array_equal(t, np.arange(9) * STEP)
    # Real: linear on [0, 0.5) towards 2, from 4 at 0.5 (after the step) towards 3 at 1
    expected_r = np.where(t < 0.5, 4.0 * t, 4.0 - 2.0 * (t - 0.5))
    assert np.array_equal(result["typed_echo.r_out"], expected_r)
    assert result["typed_echo.r_out"][4] == 4.0 and result["typed_echo.r_out"][8] == 3.0  # the rows
    # Integer and Boolean: the last row at or before t
    assert list(result["typed_echo.i_out"]) == [1, 1, 1, 1, 5, 5, 5, 5, 7]
    assert list(result["typed_echo.b_out"]) == [0, 0, 0, 0, 1, 1, 1, 1, 0]


def test_the_fmu_integrates_what_fmpy_gives_it(c_fmu, numeric_csv):
    names = ["r_sum", "i_sum", "b_sum"]
    ours = _run(c_fmu, numeric_csv, variables=[f"typed_echo.{n}" for n in names])
    theirs = fmpy.simulate_fmu(str(c_fmu("typed_echo")), input=read_csv(str(numeric_csv)),
                               output=names, start_time=0.0, stop_time=STOP, step_size=STEP,
                               output_interval=STEP)
    assert np.array_equal(ours.time, theirs["time"])
    for name in names:
        assert np.array_equal(ours[f"typed_echo.{name}"], theirs[name]), name
    # and the integral is the hand-computed one: h * sum of the values set at 0, h, ..., 1 - h
    assert ours["typed_echo.r_sum"][-1] == STEP * (0 + 0.5 + 1 + 1.5 + 4 + 3.75 + 3.5 + 3.25)
    assert ours["typed_echo.i_sum"][-1] == STEP * (4 * 1 + 4 * 5)


def test_string_and_enumeration_inputs_are_held(c_fmu, tmp_path):
    path = tmp_path / "text.csv"
    path.write_text(TEXT)
    result = _run(c_fmu, path)
    # s_length and s_first show the string set: "ab", then "x" from 0.25 on, "" from 0.75
    assert list(result["typed_echo.s_length"]) == [2, 2, 1, 1, 1, 1, 0, 0, 0]
    assert list(result["typed_echo.s_first"]) == [97, 97, 120, 120, 120, 120, 0, 0, 0]
    assert list(result["typed_echo.mode_out"]) == [2, 2, 3, 3, 3, 3, 1, 1, 1]  # Enumeration "mode"
    # r_in is 1 until 0.25, then linear to 2 at 0.75, then held
    assert list(result["typed_echo.r_out"]) == [1, 1, 1, 1.25, 1.5, 1.75, 2, 2, 2]


@pytest.mark.parametrize("text, where, words", [
    ("time,i_in\n0,1.5\n", "line 2 column 'i_in'", ["needs an integer", "1.5"]),
    ("time,b_in\n0,maybe\n", "line 2 column 'b_in'", ["needs true or false", "'maybe'"]),
    ("time,i_in:hold\n0,1\n", "column 'i_in:hold'", [":hold applies to Real", "Integer"]),
    ("time,r_out\n0,1\n", "column 'r_out'", ["is an output, not an input"]),
])
def test_cells_must_be_values_of_the_inputs_type(c_fmu, tmp_path, text, where, words):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ValidationError) as caught:
        _run(c_fmu, path)
    (problem,) = caught.value.problems
    assert problem.where == f"{path} {where}" and all(w in problem.message for w in words), problem


@pytest.mark.parametrize("model", ["typed_echo", "unit_probe"])
def test_the_models_pass_fmpy_validation(c_fmu, model):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(c_fmu(model))) == []

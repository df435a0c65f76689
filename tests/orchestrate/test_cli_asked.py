"""What was asked is run, or refused: nothing is silently changed.

``1_0`` (a Python number, not a CSV one) in an input file or a swept range, a
parameter given twice with ``--set``, ``START:STOP:1`` and ``--lhs`` without
``--random`` are refused with one line naming the thing.
"""

from __future__ import annotations

import pytest

from orchestrate import cli
from orchestrate.errors import OrchestrateError
from orchestrate.inputs import read_table
from orchestrate.sweep.params import ParameterError, parse_axis


def test_an_underscore_number_in_an_input_file_is_refused(tmp_path):
    path = tmp_path / "in.csv"
    path.write_text("time,lake.u\n0,1_0\n1,2\n")
    with pytest.raises(OrchestrateError, match=r"line 2.*lake.u '1_0' is not a number"):
        read_table(path)


def test_an_underscore_time_in_an_input_file_is_refused(tmp_path):
    path = tmp_path / "in.csv"
    path.write_text("time,lake.u\n0,1\n1_0,2\n")
    with pytest.raises(OrchestrateError, match=r"time '1_0' is not a number"):
        read_table(path)


@pytest.mark.parametrize("spec", ["car.k=1_0:20:3", "car.k=1:20:1_0"])
def test_an_underscore_number_in_a_swept_range_is_refused(spec):
    with pytest.raises(ParameterError, match="1_0"):
        parse_axis(spec)


def test_one_point_between_two_values_is_refused():
    with pytest.raises(ParameterError, match=r"N = 1 is the single point START, so STOP would be ignored"):
        parse_axis("car.k=1:20:1")
    assert parse_axis("car.k=5:5:1").count == 1  # START = STOP: the one point is what is asked


def test_a_parameter_set_twice_is_refused_naming_both(tmp_path, capsys):
    status = cli.main(["run", "quarter_car_step", "-o", str(tmp_path), "--set", "quarter_car.d=1",
                       "--set", "quarter_car.d=2"])
    err = capsys.readouterr().err
    assert status == 2
    assert err.splitlines() == ["orchestrate run: error: --set quarter_car.d=1 and --set "
                                "quarter_car.d=2: the parameter is set twice; give it once"]


def test_lhs_without_random_is_refused(tmp_path, capsys):
    status = cli.main(["sweep", "quarter_car_step", "--param", "quarter_car.d=1000:3000:3",
                       "--metric", "max:quarter_car.y_R", "--lhs", "--serial", "-o", str(tmp_path)])
    err = capsys.readouterr().err
    assert status == 2
    assert err.splitlines() == ["orchestrate sweep: error: --lhs chooses how --random draws its "
                                "sample: give --random N with it (a grid has no sampling)"]
    assert not list(tmp_path.iterdir())

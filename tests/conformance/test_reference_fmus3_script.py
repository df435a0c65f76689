"""scripts/reference_fmus3.py: its comparison (rows by time and event) and its table on a C test FMU.

The table is run on the ``time_events`` FMI 3.0 test FMU with a reference result
put into ``extra/org.fmi-standard.fmi-ls-ref/``: the analytic levels, one of
them wrong by 0.25.
"""

from __future__ import annotations

import importlib.util
import math
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest


SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "reference_fmus3.py"
_spec = importlib.util.spec_from_file_location("reference_fmus3", SCRIPT)
reference_fmus3 = sys.modules["reference_fmus3"] = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(reference_fmus3)


def _frame(text: str) -> pd.DataFrame:
    from io import StringIO

    return reference_fmus3.read_result(StringIO(text))


def test_rows_are_matched_by_time_and_by_event():
    reference = _frame("time,y,n\n0,0,0\n0.5,1,1\n1,1,1\n1,3,2\n1.5,3,2\n")
    times = [0.0, 0.5, 0.5, 1.0, 1.0, 1.5000000000000002]
    # at 0.5 the result has an event the reference does not show: its last row (after) is compared;
    # at 1 both have the event: before with before, after with after
    errors = reference_fmus3.max_errors(reference, times, {"y": [0, 0, 1, 1, 3, 3.5], "n": [0, 0, 1, 1, 2, 2]})
    assert errors == {"y": 0.5, "n": 0.0}
    found = reference_fmus3.compare(reference, times, {"y": [0, 0, 1, 1, 3, 3.5]})
    assert found.worst == {"y": 1.5} and found.not_compared == ["n"] and found.missing == []
    # a single result row at an event time is the value after it; the row before is unmatched
    found = reference_fmus3.compare(reference, [0, 0.5, 1, 1.5], {"y": [0, 1, 3, 3]})
    assert found.errors == {"y": 0.0} and found.unmatched == [1.0]
    swapped = reference_fmus3.compare(reference, [0, 0.5, 1, 1, 1.5], {"y": [0, 1, 3, 1, 3]})
    assert swapped.errors == {"y": 2.0}


def test_missing_rows_make_every_error_infinite():
    reference = _frame("time,y\n0,1\n1,1\n2,1\n")
    assert reference_fmus3.compare(reference, [0, 1], {"y": [1, 1]}).missing == [2.0]
    assert reference_fmus3.max_errors(reference, [0, 1], {"y": [1, 1]}) == {"y": math.inf}


def test_integers_booleans_strings_binaries_and_arrays():
    reference = _frame("time,i,u,b,s,bin,a\n"
                       "0,-9223372036854775808,18446744073709551615,true,Set me!,666f6f,1 2 3\n")
    columns = {"i": [np.int64(-2**63)], "u": [np.uint64(2**64 - 2)], "b": [True], "s": ["Set me!"],
               "bin": [b"foo"], "a": [[1.0, 2.0, 3.5]]}
    assert reference_fmus3.max_errors(reference, [0.0], columns) == {
        "i": 0.0, "u": 1.0, "b": 0.0, "s": 0.0, "bin": 0.0, "a": 0.5}
    columns.update(s=["set me"], bin=[b"fo"], a=[[1.0, 2.0]])
    errors = reference_fmus3.max_errors(reference, [0.0], columns)
    assert errors["s"] == errors["bin"] == errors["a"] == math.inf


def test_a_column_of_the_wrong_length_is_refused():
    with pytest.raises(ValueError, match="column 'y' has 1 values for 2 times"):
        reference_fmus3.compare(_frame("time,y\n0,1\n"), [0, 1], {"y": [1]})


def _fmu_with_reference(fmi3_fmu, tmp_path) -> Path:
    """A folder with time_events.fmu carrying its analytic result as reference, y wrong by 0.25 at 1.2 s."""
    fmus = tmp_path / "fmus"
    fmus.mkdir()
    target = fmus / "time_events.fmu"
    shutil.copy(fmi3_fmu("time_events"), target)
    time = np.round(np.arange(26) * 0.1, 12)
    n = np.searchsorted([0.3, 0.7, 1.5, 2.0], time + 1e-9, side="right")
    y = np.array([0.0, 1.5, -2.0, 4.25, 0.5])[n]
    y[12] += 0.25                                              # t = 1.2 wrong by 0.25
    csv = "time,y,n\n" + "".join(f"{t:.17g},{a:.17g},{b}\n" for t, a, b in zip(time, y, n))
    with zipfile.ZipFile(target, "a") as archive:
        archive.writestr("extra/org.fmi-standard.fmi-ls-ref/time_events_out.csv", csv)
    return fmus


def test_table_of_a_test_fmu_with_a_shipped_reference(fmi3_fmu, tmp_path):
    fmus = _fmu_with_reference(fmi3_fmu, tmp_path)
    done = subprocess.run([sys.executable, str(SCRIPT), str(fmus), str(tmp_path / "no-sources")],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    line = [row for row in done.stdout.splitlines() if row.startswith("| time_events ")][0]
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert cells[1] == "0 to 2.5 s, output every 0.1"
    assert cells[2] == "y 0.25 (others 0)"          # fmpy without Event Mode
    assert cells[3] == "y 0.25 (others 0)"          # fmpy with Event Mode: rows before/after matched
    assert cells[5:9] == ["yes", "yes", "yes", "yes"]
    assert "y worst at t = 1.2" in cells[9]


def test_orchestrate_table_runs_every_mode_the_fmu_offers(fmi3_fmu, tmp_path):
    fmus = _fmu_with_reference(fmi3_fmu, tmp_path)
    done = subprocess.run([sys.executable, str(SCRIPT), str(fmus), "--orchestrate"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    rows = {}
    for line in done.stdout.splitlines()[2:]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        rows[(cells[0], cells[1])] = cells
    assert list(rows) == [("time_events", "plain"), ("time_events", "Event Mode"),
                          ("time_events", "Event Mode and early return")]
    for (_, mode), cells in rows.items():
        assert cells[2] == "y 0.25 (others 0)" and cells[3] == "y at t = 1.2", mode
        assert cells[6] == "completed", mode
        assert cells[7] == "y 0.25 (others 0)", mode     # fmpy in the same mode
        assert cells[8] == "0", mode                     # orchestrate and fmpy agree
        assert cells[9] == "", mode                      # every reference column compared
    # plain: the FMU handles its events inside its steps; Event Mode meets all four;
    # the event times lie on the 0.1 grid, so no step returns early
    assert [rows[k][4] for k in rows] == ["0", "4", "4"]
    assert [rows[k][5] for k in rows] == ["0", "0", "0"]


def test_a_mode_that_fails_is_a_row_not_a_traceback(fmi3_fmu, tmp_path):
    fmus = _fmu_with_reference(fmi3_fmu, tmp_path)
    rows = reference_fmus3.check_model_orchestrate(fmus / "time_events.fmu", None, fmpy=False)
    assert [r.fmpy_errors for r in rows] == [None, None, None]
    original = reference_fmus3.MODES
    try:
        reference_fmus3.MODES = {"broken": ({"event_mode": "no"}, None, {})}
        [row] = reference_fmus3.check_model_orchestrate(fmus / "time_events.fmu", None, fmpy=False)
    finally:
        reference_fmus3.MODES = original
    assert row.status == "failed" and "event_mode must be True or False" in row.notes[0]


def test_missing_folder_is_a_clear_error(tmp_path):
    done = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path / "none")],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and "FMU folder" in done.stderr and "Traceback" not in done.stderr

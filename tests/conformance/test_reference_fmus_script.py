"""scripts/reference_fmus.py (the Reference-FMUs table of docs/conformance.md) on C test FMUs.

The script is given a folder of FMUs and a source folder of ``<Model>/<Model>_out.csv``
references: here the first-order lag with its exact solution ``1 - exp(-t)`` (defaults
u = 1, T = 1, x0 = 0) and the gear selector with a reference whose ``cycle`` is wrong by
2 at one row, so the table must show about 1e-16, and 2.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "reference_fmus.py"


def _rows(output: str) -> dict[str, list[str]]:
    lines = [line for line in output.splitlines() if line.startswith("| ") and "---" not in line]
    return {cells[0]: cells[1:] for cells in
            ([c.strip() for c in line.strip("|").split("|")] for line in lines[1:])}


def test_table_of_errors_against_reference_csvs(c_fmu, tmp_path):
    fmus, sources = tmp_path / "fmus", tmp_path / "src"
    fmus.mkdir()
    for name in ("first_order_lag", "gear_selector"):
        shutil.copy(c_fmu(name), fmus / f"{name}.fmu")
        (sources / name).mkdir(parents=True)
    time = np.round(np.arange(51) * 0.1, 12)
    np.savetxt(sources / "first_order_lag" / "first_order_lag_out.csv",
               np.column_stack([time, 1 - np.exp(-time)]), delimiter=",", header="time,y",
               comments="", fmt="%.17g")
    time = np.round(np.arange(11) * 0.1, 12)
    cycle = np.arange(11) % 3 + 1
    cycle[4] += 2
    np.savetxt(sources / "gear_selector" / "gear_selector_out.csv", np.column_stack([time, cycle]),
               delimiter=",", header="time,cycle", comments="", fmt="%.17g")
    done = subprocess.run([sys.executable, str(SCRIPT), str(fmus), str(sources)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    rows = _rows(done.stdout)
    assert set(rows) == {"first_order_lag", "gear_selector"}
    assert rows["first_order_lag"][0] == "0 to 5 s, step 0.1, output every 0.1"
    lag_error, lag_vs_fmpy = float(rows["first_order_lag"][1]), float(rows["first_order_lag"][2])
    # fmpy passes steps of slightly different rounding (measured 2.2e-16 apart)
    assert lag_error < 1e-14 and lag_vs_fmpy < 1e-14
    assert float(rows["gear_selector"][1]) == 2
    assert "fmpy vs reference 2" in rows["gear_selector"][4]
    assert "orchestrate: differs at t = 0.4 (1 of 11 rows)" in rows["gear_selector"][4]
    assert "differ" not in rows["first_order_lag"][4]


def test_missing_folder_is_a_clear_error(tmp_path):
    done = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path / "none"), str(tmp_path)],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert "FMU folder" in done.stderr and "docs/conformance.md" in done.stderr
    assert "Traceback" not in done.stderr

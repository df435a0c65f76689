"""The FMI 3.0 units in hosts without Python: ecos (ecospy) and a C host compiled here.

Neither host has libpython loaded or any environment set: the units' front end
loads the libpython of the Python that built them.
"""

from __future__ import annotations

import csv
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu

from fmus import UNITS, frontend, unit_module

HOST_SOURCE = Path(__file__).with_name("fmi3_host.c")
#: What every host is given: no libpython, no Python paths.
CLEAN_ENVIRONMENT = {k: v for k, v in os.environ.items() if k not in ("LD_PRELOAD", "PYTHONHOME", "PYTHONPATH")}


def _ecos_rows(ecos: Path, fmu: Path, cwd: Path, stop: float, step: float) -> list[dict[str, str]]:
    cwd.mkdir()
    run = subprocess.run([str(ecos), "simulate", "--path", str(fmu), "--stopTime", str(stop), "--stepSize",
                          str(step), "--noParallel"], cwd=cwd, env=CLEAN_ENVIRONMENT, capture_output=True,
                         text=True, timeout=180)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    with open(cwd / f"{fmu.stem}.csv", newline="") as handle:
        return list(csv.DictReader(handle, skipinitialspace=True))


@pytest.mark.ecos
@pytest.mark.parametrize("name", UNITS)
def test_ecos_runs_each_fmi3_unit_as_its_fmi2_build(ecos, fmu_paths, fmu3_paths, name, tmp_path):
    spec = unit_module(name).SPEC
    stop, step = 200 * spec.step_size, spec.step_size
    fmi2 = _ecos_rows(ecos, fmu_paths[name], tmp_path / "fmi2", stop, step)
    fmi3 = _ecos_rows(ecos, fmu3_paths[name], tmp_path / "fmi3", stop, step)
    assert len(fmi3) == len(fmi2) > 150
    outputs = [f"instance::{v.name}[REAL]" for v in spec.by_causality("output") if v.type == "Real"]
    assert set(outputs) <= set(fmi3[0])
    for column in outputs:
        assert [row[column] for row in fmi3] == [row[column] for row in fmi2], column


@pytest.fixture(scope="module")
def c_host(tmp_path_factory) -> Path:
    """The C host, compiled with the FMI 3.0 headers fmpy ships."""
    if frontend.compiler() is None:
        pytest.fail("no C compiler (cc or gcc): the FMI 3 units and this host need one")
    binary = tmp_path_factory.mktemp("host") / "fmi3_host"
    subprocess.run([frontend.compiler(), "-O2", f"-I{frontend.fmi_headers()}", str(HOST_SOURCE), "-o", str(binary),
                    "-ldl"], check=True, capture_output=True, timeout=120)
    return binary


@pytest.mark.parametrize("name", UNITS)
def test_a_c_host_runs_each_fmi3_unit_as_fmpy_runs_its_fmi2_build(c_host, fmu_paths, fmu3_paths, name, tmp_path):
    spec = unit_module(name).SPEC
    stop, step = 100 * spec.step_size, spec.step_size
    md = read_model_description(str(fmu3_paths[name]))
    outputs = [v for v in md.modelVariables if v.causality == "output" and v.type == "Float64"]
    folder = Path(extract(str(fmu3_paths[name]), str(tmp_path / "unit")))
    run = subprocess.run([str(c_host), str(folder / "binaries" / "x86_64-linux" / f"{name}.so"),
                          str(folder / "resources") + "/", md.guid, str(stop), str(step),
                          *(str(v.valueReference) for v in outputs)],
                         env=CLEAN_ENVIRONMENT, capture_output=True, text=True, timeout=180)
    assert run.returncode == 0, run.stderr[-2000:]
    rows = np.array([[float(x) for x in line.split(",")] for line in run.stdout.splitlines()])
    reference = simulate_fmu(str(fmu_paths[name]), stop_time=stop, step_size=step, output_interval=step,
                             output=[v.name for v in outputs])
    assert rows.shape == (len(reference), 1 + len(outputs))
    assert np.allclose(rows[:, 0], reference["time"], rtol=0, atol=1e-12 * stop)
    for k, v in enumerate(outputs):
        assert np.array_equal(rows[:, 1 + k], reference[v.name]), v.name

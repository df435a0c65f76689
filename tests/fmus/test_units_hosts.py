"""The FMUs in a non-Python host: the ``ecos`` command line of ecospy, and orchestrate.host_env.

``ecos simulate --path X --stopTime T --stepSize H`` takes one FMU or an SSP
(a folder or .ssp archive with SystemStructure.ssd) and writes ``<name>.csv`` into
the working directory with columns ``iterations, time, <instance>::<variable>[REAL]``
(six decimals).  The host loads libpython only through :func:`orchestrate.host_env.host_environment`.
"""

from __future__ import annotations

import csv
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import numpy as np
import pytest

from orchestrate import host_env
from orchestrate.host_env import HostEnvironmentError, host_environment

from tests.helpers.analytic import REPORT_CAR, fixed_body_response

#: ecos writes "%f": six decimals, so values are exact to 5e-7 at best.
CSV_RESOLUTION = 5e-7


def read_ecos_csv(path: Path) -> dict[str, np.ndarray]:
    """Numeric columns of an ecos result file, by header name."""
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle, skipinitialspace=True))
    header, body = rows[0], rows[1:]
    columns = {}
    for i, name in enumerate(header):
        try:
            columns[name] = np.array([float(r[i]) for r in body])
        except ValueError:
            pass  # String variables
    return columns


def run_ecos(ecos: Path, target: Path, cwd: Path, stop: float, step: float,
             env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    if env is None:
        env = {**os.environ, **host_environment()}
    return subprocess.run([str(ecos), "simulate", "--path", str(target), "--stopTime", str(stop),
                           "--stepSize", str(step), "--noParallel"],
                          cwd=cwd, env=env, capture_output=True, text=True, timeout=120)


# -- host_env ------------------------------------------------------------------------------

def test_host_environment_points_at_this_interpreter():
    env = host_environment()
    assert set(env) == {"LD_PRELOAD", "PYTHONHOME", "PYTHONPATH", "PATH"}
    library = Path(env["LD_PRELOAD"].split()[0])
    assert library.is_file() and library.name.startswith("libpython3.")
    assert library.name.startswith(f"libpython{sys.version_info.major}.{sys.version_info.minor}")
    home = Path(env["PYTHONHOME"])
    version = f"python{sys.version_info.major}.{sys.version_info.minor}"
    assert (home / "lib" / version / "os.py").is_file()  # the standard library
    paths = env["PYTHONPATH"].split(os.pathsep)
    import pythonfmu
    assert str(Path(pythonfmu.__file__).parents[1]) in paths
    assert env["PATH"].split(os.pathsep)[0] == str(Path(sys.executable).parent)


def test_host_environment_refuses_a_static_interpreter(monkeypatch):
    real = sysconfig.get_config_var
    monkeypatch.setattr(host_env.sysconfig, "get_config_var",
                        lambda key: 0 if key == "Py_ENABLE_SHARED" else
                        ("libpython3.11.a" if key in ("LDLIBRARY", "INSTSONAME") else real(key)))
    with pytest.raises(HostEnvironmentError, match="no shared libpython.*--enable-shared"):
        host_environment()


def test_host_env_module_prints_shell_exports():
    run = subprocess.run([sys.executable, "-m", "orchestrate.host_env"], capture_output=True, text=True,
                         timeout=60, cwd=Path(__file__).resolve().parents[2])
    assert run.returncode == 0, run.stderr
    assert [line.split("=")[0] for line in run.stdout.splitlines()] == [
        "export LD_PRELOAD", "export PYTHONHOME", "export PYTHONPATH", "export PATH"]


# -- ecos ------------------------------------------------------------------------------------

@pytest.mark.ecos
def test_ecos_runs_quarter_car_alone(ecos, fmu_paths, tmp_path):
    """Defaults (unconnected road 0.1 m: a step at t = 0) match the closed form in ecos."""
    run = run_ecos(ecos, fmu_paths["quarter_car"], tmp_path, stop=2.0, step=0.01)
    assert run.returncode == 0, run.stdout + run.stderr
    data = read_ecos_csv(tmp_path / "quarter_car.csv")
    t = data["time"]
    assert t[-1] > 2.0 - 0.0101  # ecos accumulates time and may stop one step short
    y, v = fixed_body_response(t, [(0.0, 0.1)], REPORT_CAR)
    assert np.max(np.abs(data["instance::y_R[REAL]"] - y)) <= CSV_RESOLUTION + 1e-9
    assert np.max(np.abs(data["instance::v_R[REAL]"] - v)) <= CSV_RESOLUTION + 1e-8


@pytest.mark.ecos
def test_ecos_runs_road_and_car_from_an_ssp(ecos, fmu_paths, tmp_path):
    """A two-FMU SSP (road_profile -> quarter_car): the report's step response in ecos."""
    ssp = tmp_path / "step_road"
    (ssp / "resources").mkdir(parents=True)
    for name in ("road_profile", "quarter_car"):
        shutil.copy2(fmu_paths[name], ssp / "resources" / f"{name}.fmu")
    connectors = {"road_profile": "output", "quarter_car": "input"}
    components = "".join(
        f'<ssd:Component name="{name}" source="resources/{name}.fmu"><ssd:Connectors>'
        + "".join(f'<ssd:Connector name="{var}" kind="{kind}"><ssc:Real/></ssd:Connector>'
                  for var in ("y_S", "dy_S"))
        + "</ssd:Connectors></ssd:Component>"
        for name, kind in connectors.items())
    connections = "".join(
        f'<ssd:Connection startElement="road_profile" startConnector="{var}" '
        f'endElement="quarter_car" endConnector="{var}"/>' for var in ("y_S", "dy_S"))
    (ssp / "SystemStructure.ssd").write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<ssd:SystemStructureDescription '
        'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
        'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
        'name="step_road" version="1.0"><ssd:System name="road_car">'
        f"<ssd:Elements>{components}</ssd:Elements>"
        f"<ssd:Connections>{connections}</ssd:Connections>"
        "</ssd:System></ssd:SystemStructureDescription>\n")
    out = tmp_path / "out"
    out.mkdir()
    run = run_ecos(ecos, ssp, out, stop=6.0, step=0.01)
    assert run.returncode == 0, run.stdout + run.stderr
    data = read_ecos_csv(out / "step_road.csv")
    t = data["time"]
    assert t[-1] > 6.0 - 0.0101
    road = np.where((t >= 1.0 - 1e-9) & (t < 4.0 - 1e-9), 0.1, 0.0)
    assert np.array_equal(data["road_profile::y_S[REAL]"], road)
    y, _ = fixed_body_response(t, [(0.0, 0.0), (1.0, 0.1), (4.0, 0.0)], REPORT_CAR)
    assert np.max(np.abs(data["quarter_car::y_R[REAL]"] - y)) <= CSV_RESOLUTION + 1e-9


def _ecos_without_environment(ecos: Path, fmu: Path, cwd: Path, stop: float = 0.1,
                              extra: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    clean = {k: v for k, v in os.environ.items()
             if k not in ("LD_PRELOAD", "PYTHONHOME", "PYTHONPATH")}
    return subprocess.run([str(ecos), "simulate", "--path", str(fmu), "--stopTime", str(stop),
                           "--stepSize", "0.01", "--noParallel", "--logLevel", "debug"],
                          cwd=cwd, env={**clean, **(extra or {})}, capture_output=True, text=True,
                          timeout=120)


@pytest.mark.ecos
def test_ecos_runs_the_fmu_without_any_environment(ecos, fmu_paths, tmp_path):
    """The FMU's Linux front end loads the building Python's libpython when the host has none."""
    run = _ecos_without_environment(ecos, fmu_paths["quarter_car"], tmp_path, stop=2.0,
                                    extra={"PYTHONFMU_LIBPYTHON": "/nonexistent/libpython.so"})
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    with open(tmp_path / "quarter_car.csv", newline="") as handle:
        rows = list(csv.DictReader(handle, skipinitialspace=True))
    # unconnected y_S starts at 0.1 m: the step response settles at c_R/(c_A+c_R) of it
    assert float(rows[-1]["instance::y_R[REAL]"]) == pytest.approx(0.1 * 20000 / 22000, abs=1e-6)


@pytest.mark.ecos
def test_without_a_libpython_to_load_the_fmu_says_how_to_fix_it(ecos, tmp_path, monkeypatch):
    """fmi2Instantiate returns NULL with an fmi2Fatal message naming the cause and the fix.

    (ecos prints FMU messages at debug level, then goes on with the failed instance and
    writes zeros, which is its own doing.)
    """
    from fmus import frontend
    from fmus.build import build_unit

    monkeypatch.setattr(frontend, "libpython", lambda: ("/nonexistent/libpython3.so", "libpython-none.so"))
    fmu = build_unit("quarter_car", tmp_path / "out", force=True).path
    run = _ecos_without_environment(ecos, fmu, tmp_path)
    output = run.stdout + run.stderr
    assert "fmi2Fatal cannot load the pythonfmu binary" in output
    assert "undefined symbol" in output and "orchestrate host-env" in output
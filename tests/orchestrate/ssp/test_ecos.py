"""Cross-tool agreement: our exported SSPs and a foreign one in Ecos (ecospy in process, ecos command line).

Ecos is a fixed-step master that steps every instance on the inputs of the
step's start and then exchanges values: orchestrate's ``jacobi``.  In process the
two agree to 1e-9 (measured: about 1e-14 on positions, 1e-11 on forces); the
command line writes its CSV with 6 decimals, so there the bound is that
rounding (5e-7).
"""

from __future__ import annotations

import os
import subprocess

import numpy as np
import pytest

from orchestrate import simulate
from orchestrate.ssp import export_ssp, load_ssp
from orchestrate.host_env import host_environment
from orchestrate.ssp.ecos import CSV_RESOLUTION, ecos_executable, run_ecos, run_ecos_cli
from tests.helpers.ssp import pack_fixture, predator_prey_system, quarter_car_system

pytestmark = pytest.mark.ecos

CASES = {
    # name: (system factory, step, stop for the test, variables)
    "quarter_car_step": (quarter_car_system, 1e-3, 1.5,
                         ["road_profile.y_S", "quarter_car.y_R", "quarter_car.v_R", "quarter_car.F_tyre"]),
    "predator_prey": (predator_prey_system, 0.01, 3.0,
                      ["fishing_input.u", "predator_prey.x1", "predator_prey.x2", "predator_prey.dx1"]),
}


@pytest.fixture(scope="module")
def ssps(fmu_paths, tmp_path_factory):
    folder = tmp_path_factory.mktemp("ecos")
    return {name: export_ssp(make(), folder / f"{name}.ssp", 0.0, stop, step, algorithm="jacobi")
            for name, (make, step, stop, _) in CASES.items()}


def _orchestrate(ssp, step, stop, variables):
    system, _ = load_ssp(ssp)
    return simulate(system, stop_time=stop, step_size=step, algorithm="jacobi", variables=variables, progress=False)


@pytest.mark.parametrize("name", list(CASES))
def test_ecospy_in_process_agrees_with_jacobi(ssps, name):
    _, step, stop, variables = CASES[name]
    ours = _orchestrate(ssps[name], step, stop, variables)
    theirs = run_ecos(ssps[name], step, stop, variables)
    assert np.allclose(ours.time, theirs.time, rtol=0, atol=1e-12)
    for variable in variables:
        assert np.max(np.abs(ours[variable] - theirs[variable])) <= 1e-9, variable
    # the run is not trivial: the road steps, the populations move
    assert np.ptp(ours[variables[1]]) > 0.01


@pytest.mark.parametrize("name", list(CASES))
def test_ecos_command_line_agrees_with_jacobi(ssps, name, tmp_path):
    assert ecos_executable() is not None, "the ecos command line of ecospy is missing"
    environment = host_environment()
    _, step, stop, variables = CASES[name]
    ours = _orchestrate(ssps[name], step, stop, variables)
    theirs = run_ecos_cli(ssps[name], step, stop, variables, tmp_path, environment=environment)
    assert len(theirs.time) >= len(ours.time) - 1
    n = len(theirs.time)
    assert np.allclose(ours.time[:n], theirs.time, rtol=0, atol=1e-9)
    for variable in variables:
        assert np.max(np.abs(ours[variable][:n] - theirs[variable])) <= CSV_RESOLUTION * (1 + 1e-6), variable


def test_ecos_command_line_needs_libpython_preloaded(ssps, tmp_path):
    """Without LD_PRELOAD the non-Python host cannot run a pythonfmu FMU (it crashes)."""
    executable = ecos_executable()
    assert executable is not None, "the ecos command line of ecospy is missing"
    environment = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    completed = subprocess.run([str(executable), "simulate", "--path", str(ssps["predator_prey"]),
                                "--stepSize", "0.01", "--stopTime", "0.05", "--noCsv",
                                "--parameterSet", "default"], cwd=tmp_path, env=environment,
                               capture_output=True, text=True, timeout=120)
    assert completed.returncode != 0


def test_ecospy_applies_a_foreign_linear_transformation_like_orchestrate(fmu_paths, tmp_path):
    ssp = pack_fixture("linear_fishing", tmp_path / "linear_fishing.ssp")
    with pytest.warns(Warning):
        system, experiment = load_ssp(ssp)
    variables = ["lake.x1", "lake.x2", "lake.u"]
    ours = simulate(system, experiment.experiment, variables=variables, progress=False)
    theirs = run_ecos(ssp, experiment.step_size, experiment.stop_time, variables,
                      parameter_set="initialValues")
    assert theirs["lake.u"][-1] == 0.75 == ours["lake.u"][-1]
    for variable in variables:
        assert np.max(np.abs(ours[variable] - theirs[variable])) <= 1e-9, variable

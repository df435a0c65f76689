"""The FMU's tolerance: DefaultExperiment's, the experiment's, an SSP's, the command line's.

The tolerance probe (C, ``cfmu/models/tolerance_probe``) outputs the relative
tolerance fmi2SetupExperiment gave it and whether one was defined; its
DefaultExperiment states ``tolerance="1e-07"``.  ``tolerance_probe3`` (``cfmu3``) is
its FMI 3.0 twin, told the tolerance by fmi3EnterInitializationMode.  fmpy's ``simulate_fmu`` passes
that tolerance on, and so must orchestrate, unless the experiment names its own.
"""

from __future__ import annotations

import re
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from orchestrate import Experiment, OrchestrateError, System, simulate
from orchestrate.results import Result
from orchestrate.ssp import export_ssp, load_case
from tests.helpers.cli import orchestrate


def _probe(c_fmu) -> System:
    return System().add("probe", c_fmu("tolerance_probe"))


def test_the_fmu_validates(c_fmu):
    assert validate_fmu(str(c_fmu("tolerance_probe"))) == []


def test_the_default_experiment_tolerance_is_given_as_fmpy_gives_it(c_fmu):
    result = simulate(_probe(c_fmu), stop_time=1.0, step_size=0.5, progress=False)
    theirs = simulate_fmu(str(c_fmu("tolerance_probe")), stop_time=1.0, step_size=0.5,
                          output=["tolerance", "tolerance_defined"])
    assert np.all(result["probe.tolerance_defined"] == 1)
    assert np.array_equal(result["probe.tolerance"], theirs["tolerance"])
    assert result["probe.tolerance"][0] == 1e-7
    assert result.info["tolerances"] == {"probe": 1e-7}


def test_the_experiment_tolerance_wins_and_is_recorded(c_fmu):
    system = _probe(c_fmu).add("lag", c_fmu("first_order_lag"))
    result = simulate(system, Experiment(0.0, 1.0, 0.5, tolerance=1e-4), progress=False)
    assert np.all(result["probe.tolerance"] == 1e-4)
    assert result.info["tolerances"] == {"probe": 1e-4, "lag": 1e-4}


def test_an_fmu_that_states_no_tolerance_is_given_none(c_fmu):
    system = _probe(c_fmu).add("lag", c_fmu("first_order_lag"))
    result = simulate(system, stop_time=1.0, step_size=0.5, progress=False)
    assert result.info["tolerances"] == {"probe": 1e-7, "lag": None}


@pytest.mark.parametrize("bad", [0.0, -1e-6, float("nan"), "1e-6"])
def test_a_tolerance_that_is_not_a_positive_number_is_refused(c_fmu, bad):
    with pytest.raises(OrchestrateError, match=r"^tolerance .* must be a positive number$"):
        simulate(_probe(c_fmu), stop_time=1.0, step_size=0.5, tolerance=bad, progress=False)


def _ssp_with_tolerance(c_fmu, path, tolerance: str):
    """An SSP of the probe whose orchestrate annotation names ``tolerance``."""
    plain = export_ssp(_probe(c_fmu), path.with_name("plain.ssp"), stop_time=1.0, step_size=0.5)
    with zipfile.ZipFile(plain) as source, zipfile.ZipFile(path, "w") as target:
        for item in source.infolist():
            data = source.read(item)
            if item.filename == "SystemStructure.ssd":
                data, count = re.subn(rb"<orc:Experiment ", f'<orc:Experiment tolerance="{tolerance}" '
                                      .encode(), data)
                assert count == 1
            target.writestr(item, data)
    return path


def test_an_ssp_annotation_names_the_tolerance(c_fmu, tmp_path):
    case = load_case(_ssp_with_tolerance(c_fmu, tmp_path / "probe.ssp", "1e-05"))
    assert case.experiment.tolerance == 1e-5
    result = case.run(progress=False)
    assert np.all(result["probe.tolerance"] == 1e-5)


def test_the_command_line_tolerance_wins_over_the_ssp(c_fmu, tmp_path):
    ssp = _ssp_with_tolerance(c_fmu, tmp_path / "probe.ssp", "1e-05")
    done = orchestrate("run", str(ssp), "-o", str(tmp_path / "out"), "--tolerance", "1e-3")
    assert done.returncode == 0, done.stderr
    result = Result.read_csv(tmp_path / "out" / "probe.csv")
    assert np.all(result["probe.tolerance"] == 1e-3)
    assert result.info["tolerances"] == {"probe": 1e-3}


def test_a_bad_command_line_tolerance_is_one_line_and_status_2(c_fmu, tmp_path):
    ssp = _ssp_with_tolerance(c_fmu, tmp_path / "probe.ssp", "1e-05")
    done = orchestrate("run", str(ssp), "-o", str(tmp_path / "out"), "--tolerance", "-1")
    assert done.returncode == 2
    assert done.stderr.strip().splitlines() == ["orchestrate run: error: tolerance -1.0 must be a "
                                                "positive number"]


def test_an_fmi3_fmu_is_given_the_tolerance_in_fmi3_enter_initialization_mode(fmi3_fmu):
    system = System().add("probe3", fmi3_fmu("tolerance_probe3"))
    assert np.all(simulate(system, stop_time=1.0, step_size=0.5, progress=False)["probe3.tolerance"] == 1e-7)
    given = simulate(system, stop_time=1.0, step_size=0.5, tolerance=1e-3, progress=False)
    assert np.all(given["probe3.tolerance"] == 1e-3) and given.info["tolerances"] == {"probe3": 1e-3}

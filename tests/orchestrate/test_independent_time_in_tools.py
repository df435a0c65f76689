"""The units' independent variable ``time`` is neither recorded, connected, set nor swept.

Beside parameters, inputs and outputs the units declare ``time`` (causality
independent).  What a user relies on stays as before: a run records the outputs
only, an SSP package lists the same connectors (an SSP 1.0 connector is an input,
output or parameter), a sweep axis, a set value and the explorer's controls are
parameters or inputs, and each of these says so when asked for ``time``.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description

from orchestrate import Case, simulate
from orchestrate.errors import ValidationError
from orchestrate.experiment import Experiment
from orchestrate.ssp import export_ssp, load_ssp
from orchestrate.sweep import Sweep, SweepError
from tests.helpers.ssp import predator_prey_system

SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"


def _declared(fmu_path, causalities: tuple[str, ...]) -> set[str]:
    """Names of the FMU's variables of those causalities, as fmpy reads them."""
    return {v.name for v in read_model_description(str(fmu_path)).modelVariables
            if v.causality in causalities}


def test_a_run_records_the_outputs_and_not_time(fmu_paths):
    result = simulate(predator_prey_system(), stop_time=1.0, step_size=0.1)
    expected = {f"{instance}.{name}" for instance in ("fishing_input", "predator_prey")
                for name in _declared(fmu_paths[instance], ("output",))}
    assert set(result.columns) == expected
    assert not any(c.endswith(".time") for c in result.columns)


def test_ssp_connectors_are_the_inputs_outputs_and_parameters(fmu_paths, tmp_path):
    system = predator_prey_system()
    path = export_ssp(system, tmp_path / "pp.ssp", stop_time=2.0, step_size=0.1)
    with zipfile.ZipFile(path) as archive:
        root = ET.fromstring(archive.read("SystemStructure.ssd"))
    for component in root.iter(f"{SSD}Component"):
        names = {c.get("name") for c in component.iter(f"{SSD}Connector")}
        fmu = fmu_paths[component.get("name")]
        assert names == _declared(fmu, ("input", "output", "parameter"))
        assert "time" not in names
    loaded, _ = load_ssp(path)
    direct = simulate(system, stop_time=2.0, step_size=0.1)
    again = simulate(loaded, stop_time=2.0, step_size=0.1)
    assert again.columns == direct.columns and np.array_equal(again.values, direct.values)
    assert again.info["time_unit"] == "month"


def test_time_is_not_a_sweep_axis(fmu_paths):
    base = Case(predator_prey_system(), Experiment(stop_time=1.0, step_size=0.1))
    with pytest.raises(SweepError, match=r"predator_prey.time is an independent .*not a parameter: "
                                         r"sweep one of a1, b1"):
        Sweep(base, ["predator_prey.time=0:1:2"], ["max:predator_prey.x1"]).check()


def test_time_cannot_be_set(fmu_paths):
    system = predator_prey_system(time=3.0)
    with pytest.raises(ValidationError, match="independent; only parameters and inputs can be set"):
        system.check()


def test_the_explorer_offers_no_control_of_time(fmu_paths):
    from orchestrate.course.explore import ExploreError, ExplorerModel

    model = ExplorerModel("predator_prey", experiment=Experiment(stop_time=1.0), simulate_now=False)
    assert "time" not in {c.name for c in model.controls()}
    with pytest.raises(ExploreError, match="unknown parameter 'time'"):
        model.control("time")

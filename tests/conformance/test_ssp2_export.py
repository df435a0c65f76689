"""SSP export: 2.0 when the system needs it (FMI 3 components), 1.0 otherwise, and the
provenance each package carries (tool, FMUs' SHA-256, parameter set behind each value)."""

from __future__ import annotations

import hashlib
import zipfile

import numpy as np
import pytest
from defusedxml import ElementTree
from fmpy.ssp.ssd import read_ssd

from orchestrate import System, simulate
from orchestrate.ssp import SSPError, export_ssp, load_ssp, validate_ssp
from orchestrate.ssp.provenance import PROVENANCE_TYPE
from tests.helpers.ssp import predator_prey_system, schema_dir

SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
SSC = "{http://ssp-standard.org/SSP1/SystemStructureCommon}"
ORC = "{https://github.com/fmu-course/orchestrate/SSP}"


def _fmi3_system(fmu) -> System:
    system = System()
    system.add("a", fmu, {"Int8_input": -5, "UInt64_input": 2**64 - 1, "Float32_input": 0.25,
                          "fixed_input[2]": 7.5, "Enumeration_input": 3})
    system.add("b", fmu)
    for name in ("Int8", "UInt64", "Float32", "Enumeration"):
        system.connect(f"a.{name}_output", f"b.{name}_input")
    system.connect("a.fixed_output", "b.fixed_input")
    system.connect("a.fixed_output[2]", "b.Float64_input", factor=2.0)
    return system


def _ssd(path):
    with zipfile.ZipFile(path) as archive:
        return ElementTree.fromstring(archive.read("SystemStructure.ssd"))


@pytest.fixture(scope="module")
def fmi3_package(fmi3_fmu, tmp_path_factory):
    fmu = fmi3_fmu("all_types")
    return fmu, export_ssp(_fmi3_system(fmu), tmp_path_factory.mktemp("ssp2") / "fmi3.ssp", 0.0, 0.3, 0.1)


def test_an_fmi3_system_is_written_as_valid_ssp2(fmi3_package):
    _, path = fmi3_package
    assert validate_ssp(path, version="2.0") == []
    root = _ssd(path)
    assert root.get("version") == "2.0"
    connector = root.find(f".//{SSD}Component[@name='a']//{SSD}Connector[@name='fixed_input']")
    assert connector.find(f"{SSC}Float64") is not None and connector.find(f"{SSC}Dimension").get("size") == "3"
    assert root.find(f".//{SSD}Connector[@name='Int8_input']/{SSC}Int8") is not None
    assert root.find(f".//{SSD}Connector[@name='Enumeration_input']/{SSC}Enumeration").get("name") == "Option"
    assert root.find(f".//{SSD}Connector[@name='n']").get("kind") == "structuralParameter"
    element = root.find(f".//{SSD}Connection[@endConnector='Float64_input']")
    assert (element.get("startConnector"), element.get("startIndices")) == ("fixed_output", "2")


def test_the_ssp2_package_reads_back_and_runs_bit_identical(fmi3_package):
    fmu, path = fmi3_package
    system, info = load_ssp(path)
    assert info.versions == ("2.0",)
    assert system.instances["a"].parameters["UInt64_input"] == 2**64 - 1
    imported = simulate(system, info.experiment, progress=False)
    direct = simulate(_fmi3_system(fmu), stop_time=0.3, step_size=0.1, progress=False)
    for name in ("b.Int8_output", "b.UInt64_output", "b.Float32_output", "b.Enumeration_output",
                 "b.fixed_output[2]", "b.Float64_output"):
        np.testing.assert_array_equal(imported[name], direct[name])
    assert direct["b.Float64_output"][-1] == 15.0


def test_provenance_names_the_tool_the_fmus_and_the_parameter_sets(fmi3_package, fmu_paths, tmp_path):
    fmu, path = fmi3_package
    provenance = _ssd(path).find(f"{SSC}MetaData[@type='{PROVENANCE_TYPE}']/{SSC}Content/{ORC}Provenance")
    assert provenance.get("tool").startswith("orchestrate (fmu-course)")
    resource = provenance.find(f"{ORC}Resource")
    assert resource.get("sha256") == hashlib.sha256(fmu.read_bytes()).hexdigest()
    # an FMI 2 system: SSP 1.0, provenance as an annotation; values from the FMU's named set
    # say so, explicit ones do not
    system = predator_prey_system(a1=0.7)
    fmi2 = export_ssp(system, tmp_path / "fmi2.ssp", 0.0, 12.0, 0.01)
    assert validate_ssp(fmi2, schema_dir()) == []
    root = _ssd(fmi2)
    assert root.get("version") == "1.0"
    provenance = root.find(f"{SSD}Annotations/{SSC}Annotation[@type='{PROVENANCE_TYPE}']/{ORC}Provenance")
    resources = {r.get("source"): r.get("sha256") for r in provenance.findall(f"{ORC}Resource")}
    assert resources == {f"resources/{unit}.fmu": hashlib.sha256(fmu_paths[unit].read_bytes()).hexdigest()
                         for unit in ("fishing_input", "predator_prey")}
    values = {v.get("name"): v.get("parameterSet")
              for v in provenance.find(f"{ORC}Instance[@name='predator_prey']").findall(f"{ORC}Value")}
    assert values["a1"] is None and set(values.values()) == {None, "report_text"}
    assert read_ssd(str(fmi2)).system.name == "fmi2"  # fmpy, an SSP 1.0 reader, reads it


def test_metadata_cannot_go_into_an_ssp1_package(fmu_paths, tmp_path):
    with pytest.raises(SSPError, match="SSP 1.0 has no ssc:MetaData"):
        export_ssp(predator_prey_system(), tmp_path / "x.ssp", 0.0, 1.0, 0.01, version="1.0",
                   metadata=(ElementTree.fromstring(f"<ssc:MetaData xmlns:ssc='{SSC[1:-1]}' kind='general' "
                                                    "type='x'/>"),))

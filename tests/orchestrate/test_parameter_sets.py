"""Named parameter sets shipped in FMUs as SSP 1.0 parameter value files (resources/<set>.ssv)."""

from __future__ import annotations

import dataclasses
import json
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.ssp.ssd import read_ssv

from fmus import UNITS, unit_module
from fmus.build import BuildError, parameter_set_files
from fmus.runtime import predator_prey, quarter_car
from orchestrate import System, simulate
from orchestrate.errors import FMULoadError
from orchestrate.fmu import FMUFile
from orchestrate.ssp import load_ssp
from orchestrate.ssp.schema import validate_ssv
from tests.helpers.ssp import schema_dir

SPECS = {unit: unit_module(unit).SPEC for unit in UNITS}
ALL_SETS = [(unit, name) for unit in UNITS for name in SPECS[unit].parameter_sets]


def _ssv_bytes(fmu: Path, set_name: str) -> bytes:
    with zipfile.ZipFile(fmu) as archive:
        return archive.read(f"resources/{set_name}.ssv")


def _copy_without_sets(source: Path, target: Path, extra: dict[str, str] | None = None) -> Path:
    """``source`` rewritten without its resources/*.ssv, plus ``extra`` members (name -> text)."""
    with zipfile.ZipFile(source) as old, zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as new:
        for item in old.infolist():
            if not (item.filename.startswith("resources/") and item.filename.endswith(".ssv")):
                new.writestr(item, old.read(item.filename))
        for name, text in (extra or {}).items():
            new.writestr(name, text)
    return target


def _ssv(name: str, parameters: str) -> str:
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"'
            f' version="1.0" name="{name}"><ssv:Parameters>{parameters}</ssv:Parameters>'
            '</ssv:ParameterSet>\n')


# -- what the build puts into the FMUs --------------------------------------------------------
@pytest.mark.parametrize("unit", UNITS)
def test_each_unit_lists_the_sets_of_its_source(fmu_paths, unit):
    fmu = FMUFile(fmu_paths[unit])
    assert fmu.parameter_sets == tuple(sorted(SPECS[unit].parameter_sets))
    with zipfile.ZipFile(fmu_paths[unit]) as archive:
        members = {n for n in archive.namelist() if n.endswith(".ssv")}
    assert members == {f"resources/{name}.ssv" for name in SPECS[unit].parameter_sets}


@pytest.mark.parametrize("unit, set_name", ALL_SETS)
def test_set_values_read_back_with_their_fmi_types(fmu_paths, unit, set_name):
    values = FMUFile(fmu_paths[unit]).parameter_set(set_name)
    declared = SPECS[unit].parameter_sets[set_name]
    assert list(values) == list(declared) and values == declared
    python_type = {"Real": float, "Integer": int, "Boolean": bool, "String": str}
    for name, value in values.items():
        assert type(value) is python_type[SPECS[unit].variable(name).type], name


@pytest.mark.parametrize("unit, set_name", ALL_SETS)
def test_set_files_are_valid_ssp_and_fmpy_reads_them(fmu_paths, unit, set_name, tmp_path):
    file = tmp_path / f"{set_name}.ssv"
    file.write_bytes(_ssv_bytes(fmu_paths[unit], set_name))
    assert validate_ssv(file, schema_dir()) == []
    parameter_set = read_ssv(str(file), validate=True)  # lxml against fmpy's copy of the schema
    assert parameter_set.name == set_name
    declared = SPECS[unit].parameter_sets[set_name]
    assert [p.name for p in parameter_set.parameters] == list(declared)
    for parameter in parameter_set.parameters:
        variable = SPECS[unit].variable(parameter.name)
        assert parameter.type == variable.type
        expected = declared[parameter.name]
        if variable.type == "Real":
            assert float(parameter.value) == expected  # written with repr: bit-identical
        elif variable.type == "Boolean":
            assert parameter.value == ("true" if expected else "false")
        else:
            assert parameter.value == str(expected)


def test_the_ssp_importer_reads_a_set_file_of_an_fmu(fmu_paths, tmp_path):
    ssd = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" name="Car" version="1.0">
  <ssd:System name="Car">
    <ssd:Elements>
      <ssd:Component name="car" source="resources/quarter_car.fmu">
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="resources/passenger_car.ssv"/>
        </ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
  </ssd:System>
</ssd:SystemStructureDescription>
"""
    package = tmp_path / "car.ssp"
    with zipfile.ZipFile(package, "w") as archive:
        archive.writestr("SystemStructure.ssd", ssd)
        archive.write(fmu_paths["quarter_car"], "resources/quarter_car.fmu")
        archive.writestr("resources/passenger_car.ssv", _ssv_bytes(fmu_paths["quarter_car"], "passenger_car"))
    system, _ = load_ssp(package, workdir=tmp_path / "unpacked")
    assert system.instances["car"].parameters == quarter_car.PARAMETER_SETS["passenger_car"]


def test_a_set_name_that_cannot_be_a_file_name_fails_the_build(tmp_path):
    spec = dataclasses.replace(quarter_car.SPEC, parameter_sets={"../car": {"m_A": 300.0}})
    with pytest.raises(BuildError, match=r"'\.\./car' cannot be a file name.*rename it"):
        parameter_set_files(spec, tmp_path / "sets")


def test_the_build_refuses_a_set_outside_the_declared_ranges(tmp_path):
    spec = dataclasses.replace(quarter_car.SPEC, parameter_sets={"nan": {"m_A": float("nan")}})
    with pytest.raises(BuildError, match=r"'nan': parameter m_A = nan kg is not finite.*fix its values"):
        parameter_set_files(spec, tmp_path / "sets")


# -- any FMU with resources/*.ssv has named sets ------------------------------------------------
def test_a_set_added_to_any_fmu_is_used_by_name(fmu_paths, tmp_path):
    # an FMU the project did not build: its own file, its own set
    heavy = _ssv("many_prey", '<ssv:Parameter name="x1_0"><ssv:Real value="9.5"/></ssv:Parameter>'
                              '<ssv:Parameter name="x2_0"><ssv:Real value="0.5"/></ssv:Parameter>')
    lake = _copy_without_sets(fmu_paths["predator_prey"], tmp_path / "lake.fmu",
                              {"resources/many_prey.ssv": heavy})
    assert FMUFile(lake).parameter_sets == ("many_prey",)
    result = simulate(System().add("lake", lake, parameter_set="many_prey"), stop_time=1.0, step_size=0.5,
                      progress=False)
    assert result["lake.x1"][0] == 9.5 and result["lake.x2"][0] == 0.5


def test_unknown_set_names_the_sets_the_fmu_has(fmu_paths):
    with pytest.raises(KeyError) as caught:
        FMUFile(fmu_paths["predator_prey"]).parameter_set("tractor")
    message = caught.value.args[0]
    assert "'tractor'" in message and "report_table, report_text" in message


def test_an_fmu_without_sets_says_so_and_names_the_fix(fmu_paths, tmp_path):
    bare = _copy_without_sets(fmu_paths["quarter_car"], tmp_path / "bare.fmu")
    problems = System().add("car", bare, parameter_set="report").validate()
    (problem,) = [p for p in problems if p.where == "car"]
    assert "ships no named parameter sets" in problem.message
    assert "give the values instead" in problem.message and "resources/report.ssv" in problem.message


@pytest.mark.parametrize("text, words", [
    ("<not xml", ["resources/broken.ssv", "not a valid SSP 1.0 parameter value file"]),
    (_ssv("broken", '<ssv:Parameter name="m_X"><ssv:Real value="1.0"/></ssv:Parameter>'),
     ["resources/broken.ssv", "'m_X'", "does not have"]),
    (_ssv("broken", '<ssv:Parameter name="m_A"><ssv:Real value="heavy"/></ssv:Parameter>'),
     ["resources/broken.ssv", "not a valid SSP 1.0"]),
    (_ssv("broken", '<ssv:Parameter name="fixed_body"><ssv:String value="maybe"/></ssv:Parameter>'),
     ["resources/broken.ssv", "fixed_body (Boolean)", "true or false"]),
    # a parameter given twice: which value is meant is not said
    (_ssv("broken", '<ssv:Parameter name="m_A"><ssv:Real value="200"/></ssv:Parameter>'
                    '<ssv:Parameter name="m_A"><ssv:Real value="300"/></ssv:Parameter>'),
     ["resources/broken.ssv", "sets 'm_A' twice"]),
    # an external entity is not expanded (lxml), so no file's content becomes a value
    (_ssv("broken", '<ssv:Parameter name="m_A"><ssv:String value="&e;"/></ssv:Parameter>').replace(
        "?>\n", '?>\n<!DOCTYPE x [<!ENTITY e SYSTEM "file:///etc/hostname">]>\n', 1),
     ["resources/broken.ssv", "not a valid SSP 1.0", "Entity 'e' not defined"]),
])
def test_a_broken_set_file_is_reported_not_raised(fmu_paths, tmp_path, text, words):
    car = _copy_without_sets(fmu_paths["quarter_car"], tmp_path / "car.fmu",
                             {"resources/broken.ssv": text})
    with pytest.raises(FMULoadError) as caught:
        FMUFile(car).parameter_set("broken")
    assert all(w in str(caught.value) for w in words), str(caught.value)
    problems = System().add("car", car, parameter_set="broken").validate()
    assert any(all(w in p.message for w in words) for p in problems if p.where == "car")


# -- the master without the fmus package ----------------------------------------------------
def test_orchestrate_runs_a_named_set_without_the_fmus_package(fmu_paths, tmp_path):
    shutil.copy(fmu_paths["predator_prey"], tmp_path / "lake.fmu")
    script = (
        "import json, sys\n"
        "sys.modules['fmus'] = None  # import fmus now raises ImportError\n"
        "import orchestrate\n"
        "from orchestrate import System, simulate\n"
        "result = simulate(System().add('lake', 'lake.fmu', parameter_set='report_table'),"
        " stop_time=2.0, step_size=0.25, progress=False)\n"
        "print(json.dumps(list(map(float, result['lake.x1']))))\n"
        "print(sorted(m for m in sys.modules if m == 'fmus' or m.startswith('fmus.')))\n"
    )
    run = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, capture_output=True,
                         text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    x1_line, modules_line = run.stdout.strip().splitlines()[-2:]
    assert modules_line == "['fmus']"  # only the blocking entry: nothing of fmus was imported
    explicit = System().add("lake", tmp_path / "lake.fmu",
                            dict(predator_prey.PARAMETER_SETS["report_table"]))
    reference = simulate(explicit, stop_time=2.0, step_size=0.25, progress=False)["lake.x1"]
    np.testing.assert_array_equal(np.array(json.loads(x1_line)), reference)
    assert reference[0] == predator_prey.PARAMETER_SETS["report_table"]["x1_0"]


def test_orchestrate_core_does_not_import_fmus():
    """The generic master (top level, sweep engine, SSP) names no module of the course's units."""
    import ast

    root = Path(__file__).resolve().parents[2] / "orchestrate"
    core = [*root.glob("*.py"), *(root / "sweep").glob("*.py"), *(root / "ssp").glob("*.py")]
    importing = []
    for path in core:
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     [node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level else [])
            if any(n == "fmus" or n.startswith("fmus.") for n in names):
                importing.append(path.relative_to(root).as_posix())
    assert len(core) > 40 and importing == []

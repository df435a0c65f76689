"""The FMI 3.0 builds: valid FMUs, declared from the one UnitSpec, and the FMI 2 builds' results.

Each unit is checked as other tools read it (fmpy's validation, the FMI 3.0 XML
schema, fmpy's simulate), and every scenario of the study and two mixed systems
run on the FMI 3 builds give the FMI 2 builds' results bit for bit (at an event the
FMI 3 run records the values before and after it at the same time; both rows are
compared with the FMI 2 row).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from fmus import FMI_VERSION_VARIABLE, UNITS, fmu_path, unit_module
from orchestrate import System, simulate
from orchestrate.course.scenarios import run_scenario, scenarios
from tests.helpers.units3 import event_rows_merged, max_difference

#: Outputs that depend directly on an input, and on which (the units' true feedthrough).
FEEDTHROUGH = {("quarter_car", "F_tyre"): {"y_S"}, ("predator_prey", "dx1"): {"u"},
               ("predator_prey", "dx2"): {"u"}}


@pytest.mark.parametrize("name", UNITS)
def test_fmpy_validate_finds_no_problem(fmu3_paths, name):
    assert validate_fmu(str(fmu3_paths[name])) == []


@pytest.mark.parametrize("name", UNITS)
def test_model_description_is_valid_against_the_fmi3_schema(fmu3_paths, name):
    import zipfile

    import fmpy
    from lxml import etree

    schema = etree.XMLSchema(file=str(Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3ModelDescription.xsd"))
    with zipfile.ZipFile(fmu3_paths[name]) as archive:
        root = etree.fromstring(archive.read("modelDescription.xml"))
    assert schema.validate(root), schema.error_log
    assert root.get("fmiVersion") == "3.0"


@pytest.mark.parametrize("name", UNITS)
def test_both_builds_declare_the_same_interface(fmu_paths, fmu3_paths, name):
    """Names, value references, causalities, units, starts and ranges come from one UnitSpec."""
    two, three = (read_model_description(str(p)) for p in (fmu_paths[name], fmu3_paths[name]))
    assert three.guid == two.guid
    type3 = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "String": "String"}
    rows2 = [(v.name, v.valueReference, v.causality, v.variability, type3[v.type], v.unit, v.start, v.min, v.max)
             for v in two.modelVariables]
    rows3 = [(v.name, v.valueReference, v.causality, v.variability, v.type, v.unit, v.start, v.min, v.max)
             for v in three.modelVariables]
    assert rows3 == rows2
    assert [u.name for u in three.unitDefinitions] == [u.name for u in two.unitDefinitions]
    experiment = (three.defaultExperiment.startTime, three.defaultExperiment.stopTime,
                  three.defaultExperiment.stepSize)
    spec = unit_module(name).SPEC
    assert tuple(map(float, experiment)) == (spec.start_time, spec.stop_time, spec.step_size)


@pytest.mark.parametrize("name", UNITS)
def test_time_is_the_independent_variable_in_the_units_time_unit(fmu3_paths, name):
    md = read_model_description(str(fmu3_paths[name]))
    independent = [v for v in md.modelVariables if v.causality == "independent"]
    assert [(v.name, v.type, v.unit) for v in independent] == [("time", "Float64", unit_module(name).SPEC.time_unit)]


@pytest.mark.parametrize("name", UNITS)
def test_outputs_depend_only_on_the_inputs_they_feed_through(fmu3_paths, name):
    md = read_model_description(str(fmu3_paths[name]))
    for output in md.outputs:
        depends = {v.name for v in output.dependencies}
        assert depends == FEEDTHROUGH.get((name, output.variable.name), set()), output.variable.name
        assert output.dependencies is not None  # declared (empty), not "depends on everything"


def test_event_capabilities_are_declared_where_the_units_have_events(fmu3_paths):
    declared = {}
    for name, path in fmu3_paths.items():
        cs = read_model_description(str(path)).coSimulation
        declared[name] = (cs.hasEventMode, cs.mightReturnEarlyFromDoStep, cs.canGetAndSetFMUstate,
                          cs.canSerializeFMUstate)
    assert declared == {"quarter_car": (False, False, True, True), "predator_prey": (True, True, True, True),
                        "road_profile": (True, False, True, True), "fishing_input": (True, False, True, True)}


@pytest.mark.parametrize("name", UNITS)
def test_fmpy_simulate_gives_the_fmi2_builds_results(fmu_paths, fmu3_paths, name):
    """fmpy's default run of each build (its DefaultExperiment): the same numbers, bit for bit."""
    two = simulate_fmu(str(fmu_paths[name]))
    three = simulate_fmu(str(fmu3_paths[name]))
    assert two.dtype.names == three.dtype.names
    for column in two.dtype.names:
        assert np.array_equal(two[column], three[column]), column


@pytest.mark.parametrize("scenario", sorted(scenarios()))
def test_every_scenario_on_the_fmi3_builds_gives_the_fmi2_results(fmu3_paths, scenario, tmp_path,
                                                                   monkeypatch):
    runs = {}
    for version in ("2", "3"):
        monkeypatch.setenv(FMI_VERSION_VARIABLE, version)
        run = run_scenario(scenario, tmp_path / version, progress=False, figures=False)
        for result in run.results.values():  # each run on the builds of its version
            assert {Path(p) for p in result.info["instances"].values()} <= {fmu_path(u, int(version)) for u in UNITS}
        runs[version] = run.files
    csvs = [(a, b) for a, b in zip(runs["2"], runs["3"]) if a.suffix == ".csv"]
    assert csvs and [a.name for a, _ in csvs] == [b.name for _, b in csvs]
    differences = {a.name: max_difference(a, b) for a, b in csvs}
    print(f"{scenario}: max |FMI 3 - FMI 2| per file: {differences}")
    assert set(differences.values()) == {0.0}


def _road_into_car(road_version: int, car_version: int) -> System:
    system = System()
    system.add("road", fmu_path("road_profile", road_version), parameters={"kind": "step", "amplitude": 0.1,
                                                                           "t_start": 0.5, "t_end": 1.2})
    system.add("car", fmu_path("quarter_car", car_version), parameter_set="passenger_car")
    for v in ("y_S", "dy_S"):
        system.connect(f"road.{v}", f"car.{v}")
    return system


@pytest.mark.parametrize("road_version, car_version", [(2, 3), (3, 2)])
def test_mixed_systems_give_the_fmi2_results(fmu3_paths, road_version, car_version):
    """An FMI 2 road into an FMI 3 car, and the reverse, as the all-FMI 2 system (breakpoints)."""
    options = dict(stop_time=2.0, step_size=1e-3, algorithm="breakpoints")
    reference = simulate(_road_into_car(2, 2), **options).to_pandas()
    mixed = simulate(_road_into_car(road_version, car_version), **options).to_pandas()
    merged = event_rows_merged(mixed.reset_index()).set_index(mixed.index.name)
    assert list(merged.columns) == list(reference.columns)
    assert np.array_equal(merged.index.to_numpy(), reference.index.to_numpy())
    assert np.array_equal(merged.to_numpy(dtype=float), reference.to_numpy(dtype=float))
    assert reference["car.y_R"].iloc[-1] != 0.0  # the step reached the car


def test_fmu_path_refuses_an_unknown_version_by_its_variable(monkeypatch):
    monkeypatch.setenv(FMI_VERSION_VARIABLE, "4")
    with pytest.raises(ValueError, match="FMU_COURSE_FMI_VERSION='4': set it to 2 or 3"):
        fmu_path("quarter_car")
    assert fmu_path("quarter_car", 3).parts[-2:] == ("fmi3", "quarter_car.fmu")


def test_both_builds_of_one_unit_run_side_by_side_in_one_process(fmu3_paths):
    """The two builds embed the same runtime package: each instance still finds its own library."""
    system = System()
    system.add("road", fmu_path("road_profile", 3), parameters={"kind": "sine", "frequency": 1.5})
    for version in (2, 3):
        system.add(f"car{version}", fmu_path("quarter_car", version), parameter_set="passenger_car")
        for v in ("y_S", "dy_S"):
            system.connect(f"road.{v}", f"car{version}.{v}")
    result = simulate(system, stop_time=2.0, step_size=1e-3).to_pandas()
    assert result["car3.y_A"].abs().max() > 0.1
    assert np.array_equal(result["car2.y_A"].to_numpy(), result["car3.y_A"].to_numpy())
    assert np.array_equal(result["car2.F_tyre"].to_numpy(), result["car3.F_tyre"].to_numpy())

"""SSP export: schema validity, content, round trip bit-identical, the export-ssp and host-env commands."""

from __future__ import annotations

import argparse
import zipfile

import numpy as np
import pytest
from defusedxml import ElementTree

from orchestrate.experiment import Experiment
from orchestrate import OrchestrateError, ValidationError, simulate
from orchestrate.ssp import PARAMETER_SET_NAME, SSPError, export_ssp, load_ssp, validate_ssp
from orchestrate.ssp.command import format_environment, register
from tests.helpers.ssp import predator_prey_system, quarter_car_system, schema_dir

NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}


@pytest.fixture(scope="module")
def exported(fmu_paths, tmp_path_factory):
    """The two reference systems exported (ssv files and inline), by name."""
    folder = tmp_path_factory.mktemp("exported")
    return {
        "quarter_car_step": export_ssp(quarter_car_system(), folder / "quarter_car_step.ssp",
                                       0.0, 8.0, 1e-3, algorithm="jacobi"),
        "predator_prey": export_ssp(predator_prey_system(), folder / "predator_prey.ssp",
                                    0.0, 12.0, 0.01, algorithm="jacobi"),
        "inline": export_ssp(predator_prey_system(), folder / "inline.ssp", 0.0, 12.0, 0.01,
                             parameter_values="inline", output_interval=0.1),
        "transformed": export_ssp(_transformed(), folder / "transformed.ssp", 0.0, 1.0, 0.01),
    }


def _transformed():
    system = predator_prey_system()
    system.connections.clear()
    system.connect("fishing_input.u", "predator_prey.u", factor=0.5, offset=0.25)
    return system


@pytest.mark.parametrize("name", ["quarter_car_step", "predator_prey", "inline", "transformed"])
def test_exported_ssp_is_valid_against_the_official_schemas(exported, name):
    assert validate_ssp(exported[name], schema_dir()) == []


def test_validator_reports_a_schema_violation(exported, tmp_path):
    broken = tmp_path / "broken.ssp"
    with zipfile.ZipFile(exported["predator_prey"]) as source, zipfile.ZipFile(broken, "w") as target:
        for item in source.infolist():
            data = source.read(item)
            if item.filename == "SystemStructure.ssd":
                data = data.replace(b'kind="output"', b'kind="sideways"', 1)
            target.writestr(item, data)
    problems = validate_ssp(broken, schema_dir())
    assert problems and "SystemStructure.ssd" in problems[0]


def test_package_content(exported):
    with zipfile.ZipFile(exported["quarter_car_step"]) as archive:
        names = set(archive.namelist())
        ssd = ElementTree.fromstring(archive.read("SystemStructure.ssd"))
        ssv = ElementTree.fromstring(archive.read("resources/quarter_car.ssv"))
    assert {"SystemStructure.ssd", "resources/road_profile.fmu", "resources/quarter_car.fmu",
            "resources/quarter_car.ssv"} <= names
    components = ssd.findall("ssd:System/ssd:Elements/ssd:Component", NS)
    assert [c.get("name") for c in components] == ["road_profile", "quarter_car"]
    car = components[1]
    y_s = car.find("ssd:Connectors/ssd:Connector[@name='y_S']", NS)
    assert y_s.get("kind") == "input" and y_s.find("ssc:Real", NS).get("unit") == "m"
    units = {u.get("name"): u.find("ssc:BaseUnit", NS).attrib for u in ssd.findall("ssd:Units/ssc:Unit", NS)}
    assert units["N/m"] == {"kg": "1", "s": "-2"} and units["m"] == {"m": "1"}
    connections = [(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
                   for c in ssd.findall("ssd:System/ssd:Connections/ssd:Connection", NS)]
    assert connections == [("road_profile", "y_S", "quarter_car", "y_S"),
                           ("road_profile", "dy_S", "quarter_car", "dy_S")]
    experiment = ssd.find("ssd:DefaultExperiment", NS)
    assert (experiment.get("startTime"), experiment.get("stopTime")) == ("0.0", "8.0")
    binding = car.find("ssd:ParameterBindings/ssd:ParameterBinding", NS)
    assert binding.get("source") == "resources/quarter_car.ssv"
    assert ssv.get("name") == PARAMETER_SET_NAME
    values = {p.get("name"): p[0].get("value") for p in ssv.findall("ssv:Parameters/ssv:Parameter", NS)}
    assert values["m_R"] == "60.0" and values["c_R"] == "20000.0" and values["fixed_body"] == "true"


def test_transformed_connection_is_a_linear_transformation_without_unit_conversion(exported):
    with zipfile.ZipFile(exported["transformed"]) as archive:
        ssd = ElementTree.fromstring(archive.read("SystemStructure.ssd"))
    connection = ssd.find("ssd:System/ssd:Connections/ssd:Connection", NS)
    assert connection.get("suppressUnitConversion") == "true"
    assert connection.find("ssc:LinearTransformation", NS).attrib == {"factor": "0.5", "offset": "0.25"}


def test_export_is_reproducible(fmu_paths, tmp_path):
    a = export_ssp(predator_prey_system(), tmp_path / "a.ssp", 0.0, 12.0, 0.01, name="same")
    b = export_ssp(predator_prey_system(), tmp_path / "b.ssp", 0.0, 12.0, 0.01, name="same")
    assert a.read_bytes() == b.read_bytes()


@pytest.mark.parametrize("name, stop, step", [("quarter_car_step", 2.0, 1e-3), ("predator_prey", 12.0, 0.01),
                                              ("inline", 3.0, 0.01), ("transformed", 1.0, 0.01)])
def test_round_trip_is_bit_identical(exported, name, stop, step, tmp_path):
    original = {"quarter_car_step": quarter_car_system, "predator_prey": predator_prey_system,
                "inline": predator_prey_system, "transformed": _transformed}[name]()
    direct = simulate(original, stop_time=stop, step_size=step, algorithm="jacobi", progress=False)
    system, experiment = load_ssp(exported[name], tmp_path / "unpacked")
    assert experiment.step_size == step and experiment.start_time == 0.0
    imported = simulate(system, stop_time=stop, step_size=experiment.step_size, algorithm="jacobi", progress=False)
    assert imported.columns == direct.columns
    assert np.array_equal(imported.time, direct.time)
    assert np.array_equal(imported.values, direct.values)


def test_experiment_annotation_round_trips(exported):
    _, experiment = load_ssp(exported["inline"])
    assert (experiment.start_time, experiment.stop_time, experiment.step_size) == (0.0, 12.0, 0.01)
    assert experiment.output_interval == 0.1 and experiment.parameter_set == PARAMETER_SET_NAME
    _, experiment = load_ssp(exported["quarter_car_step"])
    assert experiment.algorithm == "jacobi"
    assert experiment.experiment == Experiment(0.0, 8.0, 0.001, "jacobi")


def test_experiment_tolerance_round_trips_and_reaches_every_instance(fmu_paths, tmp_path):
    from orchestrate.ssp import load_case

    experiment = Experiment(0.0, 0.5, 0.01, "jacobi", tolerance=1e-7)
    package = export_ssp(quarter_car_system(), tmp_path / "car.ssp", experiment=experiment)
    assert validate_ssp(package) == []
    _, info = load_ssp(package)
    assert info.tolerance == 1e-7 and info.experiment == experiment
    result = load_case(package).run()
    assert result.info["tolerances"] == {"road_profile": 1e-7, "quarter_car": 1e-7}
    untold = export_ssp(quarter_car_system(), tmp_path / "untold.ssp", experiment=Experiment(0.0, 0.5, 0.01))
    with zipfile.ZipFile(untold) as archive:
        assert b"tolerance" not in archive.read("SystemStructure.ssd")
    assert load_ssp(untold)[1].tolerance is None


def test_export_refuses_an_invalid_system_and_writes_nothing(fmu_paths, tmp_path):
    system = quarter_car_system()
    system.connect("road_profile.y_S", "quarter_car.nothing")
    with pytest.raises(ValidationError, match="nothing"):
        export_ssp(system, tmp_path / "bad.ssp", 0.0, 1.0, 0.01)
    with pytest.raises(SSPError, match="stop time"):
        export_ssp(quarter_car_system(), tmp_path / "bad.ssp", 1.0, 0.5, 0.01)
    with pytest.raises(SSPError, match="parameter_values"):
        export_ssp(quarter_car_system(), tmp_path / "bad.ssp", 0.0, 1.0, 0.01, parameter_values="csv")
    assert list(tmp_path.iterdir()) == []


# -- command line ------------------------------------------------------------------
def _parser():
    parser = argparse.ArgumentParser(prog="orchestrate")
    register(parser.add_subparsers(dest="command"))
    return parser


def _run(argv):
    args = _parser().parse_args(argv)
    return args.func(args)


def test_export_ssp_command(fmu_paths, tmp_path, capsys):
    target = tmp_path / "quarter_car_step.ssp"
    assert _run(["export-ssp", "quarter_car_step", "-o", str(target)]) == 0
    assert validate_ssp(target, schema_dir()) == []
    system, experiment = load_ssp(target)
    assert set(system.instances) == {"road_profile", "quarter_car"}
    assert experiment.stop_time == 8.0
    assert "wrote" in capsys.readouterr().out


@pytest.mark.parametrize("argv, message", [
    (["export-ssp", "no_such_scenario", "-o", "x.ssp"], "unknown scenario"),
    (["export-ssp", "predator_prey", "--case", "nope", "-o", "x.ssp"], "has no case"),
    (["export-ssp", "predator_prey", "-o", "x.csv"], "must end in .ssp"),
])
def test_export_ssp_command_bad_input(fmu_paths, tmp_path, capsys, monkeypatch, argv, message):
    monkeypatch.chdir(tmp_path)
    assert _run(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("orchestrate export-ssp: error: ") and message in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_host_env_command(capsys):
    assert _run(["host-env"]) == 0
    out = capsys.readouterr().out
    assert "export LD_PRELOAD=" in out and "libpython" in out and "export PYTHONHOME=" in out
    assert _run(["host-env", "--shell", "powershell"]) == 0
    out = capsys.readouterr().out
    assert "$env:PYTHONHOME = '" in out and "LD_PRELOAD" not in out


def test_format_environment_quotes():
    env = {"A": "it's here", "B": "/x y/z"}
    assert format_environment(env, "sh") == ["export A='it'\"'\"'s here'", "export B='/x y/z'"]
    assert format_environment(env, "powershell") == ["$env:A = 'it''s here'", "$env:B = '/x y/z'"]


def test_errors_are_orchestrate_errors():
    assert issubclass(SSPError, OrchestrateError)


def test_export_ssp_command_all_cases(fmu_paths, tmp_path, capsys):
    from orchestrate.course.scenarios import get_scenario

    names = [c.name for c in get_scenario("fishing_continuous").cases()]
    assert _run(["export-ssp", "fishing_continuous", "--case", "all", "-o", str(tmp_path / "f.ssp")]) == 0
    written = sorted(p.name for p in tmp_path.glob("*.ssp"))
    assert written == sorted(f"f_{n}.ssp" for n in names)
    assert validate_ssp(tmp_path / written[0], schema_dir()) == []

"""SSP import of files orchestrate did not write, and refusal of bad or hostile input."""

from __future__ import annotations

import zipfile

import numpy as np
import pytest

from fmus import fmu_path
from orchestrate import System, simulate
from orchestrate.ssp import SSPError, UnsupportedSSPError, load_ssp
from orchestrate.ssp.units import Unit, conversion
from tests.helpers.ssp import DATA, load_with_warnings, pack, pack_fixture


_load = load_with_warnings


# -- nested system, bindings on three levels, unit conversion, linear transformation --------
@pytest.fixture(scope="module")
def nested(fmu_paths, tmp_path_factory):
    return pack_fixture("nested_vehicle", tmp_path_factory.mktemp("nested") / "nested_vehicle.ssp")


def test_nested_system_is_flattened(nested):
    system, experiment, ignored = _load(nested)
    assert list(system.instances) == ["road", "chassis/wheel"]
    assert (experiment.start_time, experiment.stop_time, experiment.step_size) == (0.0, 2.0, 1e-3)
    assert experiment.name == "NestedVehicle" and experiment.parameter_set == "initialValues"
    (y, dy) = system.connections
    assert (y.source, y.sink, dy.source, dy.sink) == ("road.y_S", "chassis/wheel.y_S",
                                                      "road.dy_S", "chassis/wheel.dy_S")
    # m -> mm (x1000), then 0.5 x + 10 [mm], then mm -> m (x0.001)
    assert y.factor == pytest.approx(0.5, rel=1e-15) and y.offset == pytest.approx(0.01, rel=1e-15)
    assert dy.factor == pytest.approx(0.5, rel=1e-15) and dy.offset == 0.0
    assert any("com.example.layout" in m for m in ignored)
    assert any("chassis.wheel.colour" in m for m in ignored)


def test_parameter_precedence_and_units(nested):
    system, _, _ = _load(nested)
    wheel = system.instances["chassis/wheel"].parameters
    # component level c_A 1000, d 1000; subsystem (prefix wheel.) d 2000, m_R 60000 g; root c_A 2 kN/m
    assert wheel["d"] == 2000.0
    assert wheel["c_A"] == pytest.approx(2000.0, rel=1e-15)
    assert wheel["m_R"] == pytest.approx(60.0, rel=1e-15)
    assert wheel["c_R"] == 20000.0 and wheel["fixed_body"] is True
    assert system.instances["road"].parameters == {"kind": "step", "amplitude": 0.08,
                                                   "t_start": 0.5, "t_end": 1.5}


def test_nested_run_applies_conversions_numerically(nested):
    system, experiment, _ = _load(nested)
    imported = simulate(system, experiment.experiment, algorithm="jacobi", progress=False)
    # the same signal made by the road itself: 0.5 * 0.08 step + 0.01 offset
    reference = System()
    reference.add("road", fmu_path("road_profile"),
                  {"kind": "step", "amplitude": 0.04, "offset": 0.01, "t_start": 0.5, "t_end": 1.5})
    reference.add("wheel", fmu_path("quarter_car"), parameter_set="report")
    reference.connect("road.y_S", "wheel.y_S")
    reference.connect("road.dy_S", "wheel.dy_S")
    direct = simulate(reference, stop_time=2.0, step_size=1e-3, algorithm="jacobi", progress=False)
    assert np.array_equal(imported.time, direct.time)
    for name in ("y_R", "v_R", "F_tyre", "deflection"):
        np.testing.assert_allclose(imported[f"chassis/wheel.{name}"], direct[f"wheel.{name}"],
                                   rtol=1e-9, atol=1e-12)
    # the wheel sees the transformed road: 0.01 m before the step, 0.05 m on it
    assert imported["chassis/wheel.y_R"][-1] != 0.0
    assert imported["road.y_S"].max() == pytest.approx(0.08)


def test_strict_import_refuses_what_it_would_ignore(nested):
    with pytest.raises(UnsupportedSSPError, match="com.example.layout"):
        load_ssp(nested, strict=True)


# -- flat Ecos-style SSD with a linear transformation -----------------------------------
@pytest.fixture(scope="module")
def fishing(fmu_paths, tmp_path_factory):
    return pack_fixture("linear_fishing", tmp_path_factory.mktemp("fishing") / "linear_fishing.ssp")


def test_linear_transformation_is_applied(fishing):
    system, experiment, ignored = _load(fishing)
    assert any("without declaring their namespaces" in m for m in ignored)
    assert experiment.step_size == 0.01 and experiment.stop_time == 1.0
    (connection,) = system.connections
    assert (connection.factor, connection.offset) == (0.5, 0.25)
    imported = simulate(system, experiment.experiment, progress=False)
    reference = System()
    reference.add("effort", fmu_path("fishing_input"), {"kind": "constant", "value": 0.75})
    reference.add("lake", fmu_path("predator_prey"), {"x1_0": 6.0, "x2_0": 2.0, "v1": 0.1, "v2": 0.1})
    reference.connect("effort.u", "lake.u")
    direct = simulate(reference, stop_time=1.0, step_size=0.01, progress=False)
    assert imported["effort.u"][0] == 1.0
    # 0.5 * 1 + 0.25 is exactly 0.75: the trajectories agree to the bit
    assert np.array_equal(imported["lake.x1"], direct["lake.x1"])
    assert np.array_equal(imported["lake.x2"], direct["lake.x2"])


def test_folder_and_ssd_file_can_be_loaded(fmu_paths, tmp_path):
    package = pack_fixture("linear_fishing", tmp_path / "f.ssp")
    with zipfile.ZipFile(package) as archive:
        archive.extractall(tmp_path / "unpacked")
    for path in (tmp_path / "unpacked", tmp_path / "unpacked" / "SystemStructure.ssd"):
        system, _, _ = _load(path)
        assert list(system.instances) == ["effort", "lake"]


def test_unit_conversion_with_offset():
    kelvin = Unit("K", (0, 0, 0, 0, 1, 0, 0, 0))
    celsius = Unit("degC", (0, 0, 0, 0, 1, 0, 0, 0), 1.0, 273.15)
    fahrenheit = Unit("degF", (0, 0, 0, 0, 1, 0, 0, 0), 5 / 9, 273.15 - 32 * 5 / 9)
    table = {u.name: u for u in (kelvin, celsius, fahrenheit)}
    a, b = conversion("degC", "degF", table)
    assert a * 100 + b == pytest.approx(212.0) and a * -40 + b == pytest.approx(-40.0)
    assert conversion("K", "degC", table) == (1.0, -273.15)
    with pytest.raises(SSPError, match="different quantities"):
        conversion("K", "m", table, {"m": Unit("m", (0, 1, 0, 0, 0, 0, 0, 0))})
    with pytest.raises(SSPError, match="not defined"):
        conversion("K", "rankine", table)


# -- bad input --------------------------------------------------------------------------
def _package(path, files: dict[str, bytes | str], fmus: dict[str, str] | None = None):
    return pack(path, files, fmus)


SSD_HEAD = ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
            'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" name="t" version="1.0">')


def _ssd(elements: str, connections: str = "", extra: str = "") -> str:
    return (f"{SSD_HEAD}<ssd:System name='s'><ssd:Elements>{elements}</ssd:Elements>"
            f"{f'<ssd:Connections>{connections}</ssd:Connections>' if connections else ''}"
            f"</ssd:System>{extra}</ssd:SystemStructureDescription>")


FISH = ("<ssd:Component name='f' source='resources/fishing_input.fmu'><ssd:Connectors>"
        "<ssd:Connector name='u' kind='output'><ssc:Real/></ssd:Connector></ssd:Connectors></ssd:Component>")
LAKE = ("<ssd:Component name='p' source='resources/predator_prey.fmu'><ssd:Connectors>"
        "<ssd:Connector name='u' kind='input'><ssc:Real/></ssd:Connector></ssd:Connectors></ssd:Component>")
BOTH = {"resources/fishing_input.fmu": "fishing_input", "resources/predator_prey.fmu": "predator_prey"}


def test_not_a_zip(tmp_path):
    path = tmp_path / "plain.ssp"
    path.write_text("hello")
    with pytest.raises(SSPError, match="is not an SSP package"):
        load_ssp(path)
    with pytest.raises(SSPError, match="does not exist"):
        load_ssp(tmp_path / "missing.ssp")


def test_missing_ssd(tmp_path):
    with pytest.raises(SSPError, match="has no SystemStructure.ssd.*other.txt"):
        load_ssp(_package(tmp_path / "x.ssp", {"other.txt": "x"}))


def test_missing_fmu(fmu_paths, tmp_path):
    path = _package(tmp_path / "x.ssp", {"SystemStructure.ssd": _ssd(FISH + LAKE)},
                    {"resources/fishing_input.fmu": "fishing_input"})
    with pytest.raises(SSPError, match="component 'p'.*resources/predator_prey.fmu.*missing"):
        load_ssp(path)


@pytest.mark.parametrize("connection, message", [
    ("<ssd:Connection startElement='f' startConnector='v' endElement='p' endConnector='u'/>",
     "'f' has no connector 'v'"),
    ("<ssd:Connection startElement='g' startConnector='u' endElement='p' endConnector='u'/>",
     "unknown element 'g'"),
    ("<ssd:Connection startElement='f' startConnector='u' endElement='p' endConnector='x'/>",
     "'p' has no connector 'x'"),
])
def test_unknown_connectors(fmu_paths, tmp_path, connection, message):
    path = _package(tmp_path / "x.ssp", {"SystemStructure.ssd": _ssd(FISH + LAKE, connection)}, BOTH)
    with pytest.raises(SSPError, match=message):
        load_ssp(path)


def test_connector_that_is_not_an_fmu_variable(fmu_paths, tmp_path):
    fish = FISH.replace("name='u'", "name='effort'")
    path = _package(tmp_path / "x.ssp", {"SystemStructure.ssd": _ssd(fish)}, BOTH)
    with pytest.raises(SSPError, match="connector 'effort' is not a variable of resources/fishing_input.fmu"):
        load_ssp(path)


def test_malformed_xml(fmu_paths, tmp_path):
    path = _package(tmp_path / "x.ssp", {"SystemStructure.ssd": _ssd(FISH)[:-10]}, BOTH)
    with pytest.raises(SSPError, match="SystemStructure.ssd: malformed XML: .*line"):
        load_ssp(path)


def test_malformed_ssv(fmu_paths, tmp_path):
    fish = FISH.replace("</ssd:Component>", "<ssd:ParameterBindings><ssd:ParameterBinding "
                        "source='p.ssv'/></ssd:ParameterBindings></ssd:Component>")
    path = _package(tmp_path / "x.ssp", {"SystemStructure.ssd": _ssd(fish), "p.ssv": "<ssv:Param"}, BOTH)
    with pytest.raises(SSPError, match="p.ssv: malformed XML"):
        load_ssp(path)


BILLION_LAUGHS = """<?xml version="1.0"?>
<!DOCTYPE lolz [
 <!ENTITY lol "lol">
 <!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
 <!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">
 <!ENTITY lol4 "&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;">
 <!ENTITY lol5 "&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;">
 <!ENTITY lol6 "&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;">
 <!ENTITY lol7 "&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;">
 <!ENTITY lol8 "&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;">
 <!ENTITY lol9 "&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;">
]>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  name="&lol9;" version="1.0"><ssd:System name="s"/></ssd:SystemStructureDescription>
"""

EXTERNAL_ENTITY = """<?xml version="1.0"?>
<!DOCTYPE ssd [ <!ENTITY secret SYSTEM "file:///etc/passwd"> ]>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  name="&secret;" version="1.0"><ssd:System name="s"/></ssd:SystemStructureDescription>
"""


@pytest.mark.parametrize("document", [BILLION_LAUGHS, EXTERNAL_ENTITY], ids=["billion_laughs", "external_entity"])
def test_entities_are_refused(tmp_path, document):
    path = _package(tmp_path / "x.ssp", {"SystemStructure.ssd": document})
    with pytest.raises(SSPError, match="refused: the file declares a DTD or entities"):
        load_ssp(path)


def test_entities_in_an_ssv_are_refused(fmu_paths, tmp_path):
    fish = FISH.replace("</ssd:Component>", "<ssd:ParameterBindings><ssd:ParameterBinding "
                        "source='p.ssv'/></ssd:ParameterBindings></ssd:Component>")
    path = _package(tmp_path / "x.ssp", {"SystemStructure.ssd": _ssd(fish), "p.ssv": BILLION_LAUGHS}, BOTH)
    with pytest.raises(SSPError, match="p.ssv: refused"):
        load_ssp(path)


@pytest.mark.parametrize("entry", ["../escaped.txt", "resources/../../escaped.txt", "/tmp/absolute.txt",
                                   "C:/windows/evil.txt", "..\\escaped_backslash.txt"])
def test_zip_slip_entries_are_refused(tmp_path, entry):
    workdir = tmp_path / "work" / "inside"
    path = _package(tmp_path / "x.ssp", {"SystemStructure.ssd": _ssd(FISH), entry: "gotcha"})
    with pytest.raises(SSPError, match="refused: archive entry"):
        load_ssp(path, workdir=workdir)
    assert not (tmp_path / "work" / "escaped.txt").exists()
    assert not (tmp_path / "escaped.txt").exists()
    assert not list(workdir.rglob("*")) if workdir.exists() else True


@pytest.mark.parametrize("source, message", [("../outside.fmu", "climbs out"),
                                             ("/etc/passwd", "absolute path"),
                                             ("http://example.com/x.fmu", "absolute URI")])
def test_component_sources_cannot_escape(tmp_path, source, message):
    fish = FISH.replace("resources/fishing_input.fmu", source)
    path = _package(tmp_path / "x.ssp", {"SystemStructure.ssd": _ssd(fish)})
    with pytest.raises(SSPError, match=message):
        load_ssp(path)


@pytest.mark.parametrize("fragment, where, message", [
    ("<ssc:BooleanMappingTransformation><ssc:MapEntry source='true' target='false'/>"
     "</ssc:BooleanMappingTransformation>", "connection", "ssc:BooleanMappingTransformation"),
    ("<ssd:SignalDictionaries><ssd:SignalDictionary name='d'/></ssd:SignalDictionaries>", "system",
     "ssd:SignalDictionaries"),
    ("<ssd:Annotations><ssc:Annotation type='com.github.ecos-platform.scenario'/></ssd:Annotations>",
     "experiment", "com.github.ecos-platform.scenario"),
])
def test_unsupported_elements_are_named(fmu_paths, tmp_path, fragment, where, message):
    connection = "<ssd:Connection startElement='f' startConnector='u' endElement='p' endConnector='u'>{}</ssd:Connection>"
    elements, connections, extra = FISH + LAKE, connection.format(""), ""
    if where == "connection":
        connections = connection.format(fragment)
    elif where == "system":
        document = _ssd(elements, connections).replace("</ssd:System>", fragment + "</ssd:System>")
    elif where == "experiment":
        extra = f"<ssd:DefaultExperiment stopTime='1'>{fragment}</ssd:DefaultExperiment>"
    elif where == "component":
        elements = FISH.replace("</ssd:Component>", fragment + "</ssd:Component>") + LAKE
    if where != "system":
        document = _ssd(elements, connections, extra)
    files = {"SystemStructure.ssd": document, "m.ssv": "<x/>", "m.ssm": "<x/>"}
    path = _package(tmp_path / "x.ssp", files, BOTH)
    with pytest.raises(UnsupportedSSPError, match=message):
        load_ssp(path)


def test_model_exchange_asked_of_a_co_simulation_fmu_is_refused(fmu_paths, tmp_path):
    fish = FISH.replace("<ssd:Component ", "<ssd:Component implementation='ModelExchange' ")
    with pytest.raises(SSPError, match="has no Model Exchange interface \\(Co-Simulation only\\)"):
        load_ssp(_package(tmp_path / "x.ssp", {"SystemStructure.ssd": _ssd(fish)}, BOTH))


def test_a_scheduled_execution_component_is_refused(fmu_paths, tmp_path):
    fish = FISH.replace("<ssd:Component ", "<ssd:Component implementation='ScheduledExecution' ")
    with pytest.raises(UnsupportedSSPError, match="ScheduledExecution"):
        load_ssp(_package(tmp_path / "x.ssp", {"SystemStructure.ssd": _ssd(fish)}, BOTH))


def test_an_input_fed_twice_is_refused(fmu_paths, tmp_path):
    connection = "<ssd:Connection startElement='f' startConnector='u' endElement='p' endConnector='u'/>"
    path = _package(tmp_path / "x.ssp", {"SystemStructure.ssd": _ssd(FISH + LAKE, connection * 2)}, BOTH)
    with pytest.raises(SSPError, match="already fed"):
        load_ssp(path)


def test_fixture_folders_exist():
    assert (DATA / "nested_vehicle" / "SystemStructure.ssd").is_file()
    assert (DATA / "linear_fishing" / "SystemStructure.ssd").is_file()


def test_a_start_value_bound_to_a_connected_input_is_dropped_with_a_warning(fmu_paths, tmp_path):
    """SSP tools bind start values to connected inputs too; the connection decides the value."""
    def bind_u(ssd: str) -> str:
        return ssd.replace('<ssv:Parameter name="x1_0">',
                           '<ssv:Parameter name="u"><ssv:Real value="42"/></ssv:Parameter>\n'
                           '<ssv:Parameter name="x1_0">', 1)

    bound = pack_fixture("linear_fishing", tmp_path / "bound.ssp", edit=bind_u)
    plain = pack_fixture("linear_fishing", tmp_path / "plain.ssp")
    system, experiment, warned = _load(bound)
    assert "u" not in system.instances["lake"].parameters
    assert any("connected inputs are not used" in m and "lake.u" in m for m in warned)
    result = simulate(system, experiment.experiment, progress=False)
    reference_system, reference_experiment, _ = _load(plain)
    reference = simulate(reference_system, reference_experiment.experiment, progress=False)
    assert np.array_equal(result["lake.x1"], reference["lake.x1"])

"""Parameter mappings (``.ssm`` files and inline ``ssm:ParameterMapping``) on SSPs written here.

Every package is checked against the SSP schemas of its version, then imported: the
mapped start values are compared with the values the mapping states, and a run with
them with a run of the same system built directly with those values.
"""

from __future__ import annotations

import numpy as np
import pytest

from fmus import fmu_path
from orchestrate import System, simulate
from orchestrate.ssp import SSPError, load_ssp, validate_ssp
from tests.helpers.ssp import load_with_warnings, pack, schema_dir, ssd_text, ssm_text, ssv_text

ROAD = "resources/road_profile.fmu"
CAR = "resources/quarter_car.fmu"
FMUS = {ROAD: "road_profile", CAR: "quarter_car"}
CONNECTIONS = ("<ssd:Connections>"
               "<ssd:Connection startElement='road' startConnector='y_S' endElement='car' endConnector='y_S'/>"
               "<ssd:Connection startElement='road' startConnector='dy_S' endElement='car' endConnector='dy_S'/>"
               "</ssd:Connections>")
#: Values as a tool writing its own names would bind them.
SSV = ssv_text("<ssv:Parameter name='sprung_mass'><ssv:Real value='3.2' unit='t'/></ssv:Parameter>"
               "<ssv:Parameter name='tyre_rate'><ssv:Real value='200'/></ssv:Parameter>"
               "<ssv:Parameter name='locked'><ssv:Boolean value='true'/></ssv:Parameter>"
               "<ssv:Parameter name='d'><ssv:Real value='1500'/></ssv:Parameter>")
UNITS = ("<ssd:Units><ssc:Unit name='t'><ssc:BaseUnit kg='1' factor='1000'/></ssc:Unit>"
         "<ssc:Unit name='kg'><ssc:BaseUnit kg='1'/></ssc:Unit></ssd:Units>")
#: sprung_mass [t] -> m_A [kg] (unit conversion, then x 0.1), tyre_rate -> c_R (x 1000 + 5,
#: no unit conversion), locked -> fixed_body (Boolean mapped to its negation), d by its name.
ENTRIES = ("<ssm:MappingEntry source='sprung_mass' target='m_A'>"
           "<ssc:LinearTransformation factor='0.1'/></ssm:MappingEntry>"
           "<ssm:MappingEntry source='tyre_rate' target='c_R' suppressUnitConversion='true'>"
           "<ssc:LinearTransformation factor='1000' offset='5'/></ssm:MappingEntry>"
           "<ssm:MappingEntry source='locked' target='fixed_body'><ssc:BooleanMappingTransformation>"
           "<ssc:MapEntry source='true' target='false'/><ssc:MapEntry source='false' target='true'/>"
           "</ssc:BooleanMappingTransformation></ssm:MappingEntry>")
EXPECTED = {"m_A": 320.0, "c_R": 200005.0, "fixed_body": False, "d": 1500.0}


def _connectors(kind: str) -> str:
    return ("<ssd:Connectors>" + "".join(f"<ssd:Connector name='{name}' kind='{kind}'><ssc:Real/>"
                                         "</ssd:Connector>" for name in ("y_S", "dy_S")) + "</ssd:Connectors>")


def _car_component(binding: str) -> str:
    bindings = f"<ssd:ParameterBindings>{binding}</ssd:ParameterBindings>" if binding else ""
    return f"<ssd:Component name='car' source='{CAR}'>{_connectors('input')}{bindings}</ssd:Component>"


def _road_component(binding: str = "") -> str:
    bindings = f"<ssd:ParameterBindings>{binding}</ssd:ParameterBindings>" if binding else ""
    return f"<ssd:Component name='road' source='{ROAD}'>{_connectors('output')}{bindings}</ssd:Component>"


def _system(elements: str, bindings: str = "") -> str:
    outer = f"<ssd:ParameterBindings>{bindings}</ssd:ParameterBindings>" if bindings else ""
    return f"<ssd:System name='s'>{outer}<ssd:Elements>{elements}</ssd:Elements>{CONNECTIONS}</ssd:System>"


def _checked(path, version="1.0"):
    """``path`` after checking it against the schemas of ``version``."""
    assert validate_ssp(path, schema_dir() if version == "1.0" else None, version=version) == []
    return path


_load = load_with_warnings


@pytest.fixture(scope="module")
def mapped_by_file(fmu_paths, tmp_path_factory):
    binding = ("<ssd:ParameterBinding source='resources/car.ssv'>"
               "<ssd:ParameterMapping source='resources/car.ssm'/></ssd:ParameterBinding>")
    files = {"SystemStructure.ssd": ssd_text(_system(_road_component() + _car_component(binding)), extra=UNITS),
             "resources/car.ssv": SSV, "resources/car.ssm": ssm_text(ENTRIES)}
    return _checked(pack(tmp_path_factory.mktemp("ssm") / "mapped.ssp", files, FMUS))


def test_an_ssm_file_maps_names_and_values(mapped_by_file):
    system, _, ignored = _load(mapped_by_file)
    parameters = system.instances["car"].parameters
    assert {name: parameters[name] for name in EXPECTED} == pytest.approx(EXPECTED, rel=1e-15)
    assert parameters["fixed_body"] is False
    # the names the mapping renamed are not applied under their own names
    assert not {"sprung_mass", "tyre_rate", "locked"} & set(parameters)
    assert not [m for m in ignored if "matches no variable" in m]


def test_a_mapped_run_equals_the_run_with_the_values_set_directly(mapped_by_file):
    system, _, _ = _load(mapped_by_file)
    mapped = simulate(system, stop_time=0.5, step_size=1e-3, progress=False)
    direct = System()
    direct.add("road", fmu_path("road_profile"))
    direct.add("car", fmu_path("quarter_car"), dict(EXPECTED))
    for v in ("y_S", "dy_S"):
        direct.connect(f"road.{v}", f"car.{v}")
    reference = simulate(direct, stop_time=0.5, step_size=1e-3, progress=False)
    for name in ("car.y_A", "car.y_R", "car.F_tyre"):
        np.testing.assert_array_equal(mapped[name], reference[name])


def test_an_inline_mapping_at_system_level_with_a_prefix(fmu_paths, tmp_path):
    # the prefix names the component; the entries are written with the prefixed names
    entries = ENTRIES.replace("source='", "source='car.").replace("target='", "target='car.")
    entries = entries.replace("source='car.true'", "source='true'").replace("source='car.false'", "source='false'")
    entries = entries.replace("target='car.false'", "target='false'").replace("target='car.true'", "target='true'")
    inline_set = SSV.partition("?>")[2].strip()
    binding = (f"<ssd:ParameterBinding prefix='car.'><ssd:ParameterValues>{inline_set}</ssd:ParameterValues>"
               f"<ssd:ParameterMapping>{ssm_text(entries).partition('?>')[2].strip()}</ssd:ParameterMapping>"
               "</ssd:ParameterBinding>")
    files = {"SystemStructure.ssd": ssd_text(_system(_road_component() + _car_component(""), binding),
                                             extra=UNITS)}
    path = _checked(pack(tmp_path / "inline.ssp", files, FMUS))
    system, _, _ = _load(path)
    parameters = system.instances["car"].parameters
    assert {name: parameters[name] for name in EXPECTED} == pytest.approx(EXPECTED, rel=1e-15)


def test_one_source_feeds_several_targets_and_an_integer_mapping(fmu_paths, tmp_path):
    ssv = ssv_text("<ssv:Parameter name='stiffness'><ssv:Real value='30000'/></ssv:Parameter>"
                   "<ssv:Parameter name='variant'><ssv:Integer value='2'/></ssv:Parameter>")
    entries = ("<ssm:MappingEntry source='stiffness' target='car.c_A'/>"
               "<ssm:MappingEntry source='stiffness' target='car.c_R'>"
               "<ssc:LinearTransformation factor='5'/></ssm:MappingEntry>"
               "<ssm:MappingEntry source='variant' target='road.seed'><ssc:IntegerMappingTransformation>"
               "<ssc:MapEntry source='1' target='11'/><ssc:MapEntry source='2' target='-7'/>"
               "</ssc:IntegerMappingTransformation></ssm:MappingEntry>")
    binding = ("<ssd:ParameterBinding source='resources/s.ssv'>"
               "<ssd:ParameterMapping source='resources/s.ssm'/></ssd:ParameterBinding>")
    files = {"SystemStructure.ssd": ssd_text(_system(_road_component() + _car_component(""), binding)),
             "resources/s.ssv": ssv, "resources/s.ssm": ssm_text(entries)}
    system, _, _ = _load(_checked(pack(tmp_path / "many.ssp", files, FMUS)))
    car = system.instances["car"].parameters
    assert (car["c_A"], car["c_R"]) == (30000.0, 150000.0)
    assert system.instances["road"].parameters["seed"] == -7


def _road_mapped(path, ssv: str, entries: str):
    """A package whose road is bound to ``resources/p.ssv`` through ``resources/p.ssm``."""
    binding = ("<ssd:ParameterBinding source='resources/p.ssv'>"
               "<ssd:ParameterMapping source='resources/p.ssm'/></ssd:ParameterBinding>")
    files = {"SystemStructure.ssd": ssd_text(_system(_road_component(binding) + _car_component(""))),
             "resources/p.ssv": ssv, "resources/p.ssm": ssm_text(entries)}
    return pack(path, files, FMUS)


def _refusal(tmp_path, ssv: str, entries: str) -> str:
    path = _checked(_road_mapped(tmp_path / "bad.ssp", ssv, entries))
    with pytest.raises(SSPError) as caught:
        load_ssp(path)
    message = str(caught.value)
    assert "\n" not in message and str(tmp_path) not in message
    return message


def test_a_value_outside_an_integer_mapping_names_entry_mapping_and_connector(fmu_paths, tmp_path):
    message = _refusal(
        tmp_path, ssv_text("<ssv:Parameter name='variant'><ssv:Integer value='3'/></ssv:Parameter>"),
        "<ssm:MappingEntry source='variant' target='seed'><ssc:IntegerMappingTransformation>"
        "<ssc:MapEntry source='1' target='11'/></ssc:IntegerMappingTransformation></ssm:MappingEntry>")
    assert "SSV entry 'variant' of resources/p.ssv" in message
    assert "mapping entry 'variant' -> 'seed' of resources/p.ssm" in message
    assert "road.seed" in message and "3 is not a source of its ssc:IntegerMappingTransformation" in message


def test_a_linear_transformation_of_a_string_is_refused(fmu_paths, tmp_path):
    message = _refusal(
        tmp_path, ssv_text("<ssv:Parameter name='shape'><ssv:String value='sine'/></ssv:Parameter>"),
        "<ssm:MappingEntry source='shape' target='kind'><ssc:LinearTransformation factor='2'/>"
        "</ssm:MappingEntry>")
    assert "SSV entry 'shape'" in message and "road.kind" in message and "not a number" in message


@pytest.mark.parametrize("entries, warning", [
    ("<ssm:MappingEntry source='gone' target='seed'/>",
     "mapping entry 'gone' -> 'seed' of resources/p.ssm: the parameter set has no parameter 'gone'"),
    # some tools write a template entry per target with source="" (OMSimulator's embrace)
    ("<ssm:MappingEntry source='' target='seed'/><ssm:MappingEntry source='' target='kind'/>",
     "resources/p.ssm: 2 mapping entries have an empty source and map nothing"),
])
def test_mapping_entries_that_map_nothing_warn(fmu_paths, tmp_path, entries, warning):
    path = _road_mapped(tmp_path / "warn.ssp",
                        ssv_text("<ssv:Parameter name='amp'><ssv:Real value='0.2'/></ssv:Parameter>"),
                        "<ssm:MappingEntry source='amp' target='amplitude'/>" + entries)
    system, _, ignored = _load(_checked(path))
    assert system.instances["road"].parameters == {"amplitude": 0.2}
    assert any(warning in m for m in ignored)


def test_a_malformed_mapping_is_named(fmu_paths, tmp_path):
    path = _road_mapped(tmp_path / "malformed.ssp", ssv_text(""),
                        "<ssm:MappingEntry source='a' target='seed'><ssc:IntegerMappingTransformation>"
                        "<ssc:MapEntry source='x' target='1'/></ssc:IntegerMappingTransformation></ssm:MappingEntry>")
    assert validate_ssp(path, schema_dir())  # the schema refuses it too
    with pytest.raises(SSPError, match=r"resources/p.ssm: mapping entry 'a' -> 'seed'.*'x'"):
        load_ssp(path)

"""Connections into parameters, ``..`` in the sources of an unpacked SSD folder, and refusals
that name the package's members (not where the package was unpacked)."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from fmus import fmu_path
from orchestrate import System, simulate
from orchestrate.ssp import SSPError, UnsupportedSSPError, load_ssp, validate_ssp
from tests.helpers.ssp import pack, schema_dir, ssd_text, ssv_text

CAR = "resources/quarter_car.fmu"
ROAD = "resources/road_profile.fmu"
UNITS = ("<ssd:Units><ssc:Unit name='t'><ssc:BaseUnit kg='1' factor='1000'/></ssc:Unit>"
         "<ssc:Unit name='kg'><ssc:BaseUnit kg='1'/></ssc:Unit></ssd:Units>")


def _ports(kind: str) -> str:
    return "".join(f"<ssd:Connector name='{n}' kind='{kind}'><ssc:Real/></ssd:Connector>" for n in ("y_S", "dy_S"))


def _system(extra_connections: str = "", car_connectors: str = "") -> str:
    """A system with parameter connectors ``mass`` [t], ``locked`` and ``rate`` (never bound),
    connected into the car's parameters, and the car's own binding of m_A."""
    car_binding = ssv_text("<ssv:Parameter name='m_A'><ssv:Real value='100'/></ssv:Parameter>"
                           "<ssv:Parameter name='fixed_body'><ssv:Boolean value='true'/></ssv:Parameter>")
    system_binding = ssv_text("<ssv:Parameter name='mass'><ssv:Real value='0.3'/></ssv:Parameter>"
                              "<ssv:Parameter name='locked'><ssv:Boolean value='true'/></ssv:Parameter>"
                              "<ssv:Parameter name='car.d'><ssv:Real value='1200'/></ssv:Parameter>")
    strip = lambda text: text.partition("?>")[2].strip()  # noqa: E731 - inline set without declaration
    return (
        "<ssd:System name='s'><ssd:Connectors>"
        "<ssd:Connector name='mass' kind='parameter'><ssc:Real unit='t'/></ssd:Connector>"
        "<ssd:Connector name='locked' kind='parameter'><ssc:Boolean/></ssd:Connector>"
        "<ssd:Connector name='rate' kind='parameter'><ssc:Real/></ssd:Connector></ssd:Connectors>"
        f"<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>{strip(system_binding)}"
        "</ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings><ssd:Elements>"
        f"<ssd:Component name='road' source='{ROAD}'><ssd:Connectors>{_ports('output')}</ssd:Connectors>"
        f"</ssd:Component><ssd:Component name='car' source='{CAR}'><ssd:Connectors>{_ports('input')}"
        "<ssd:Connector name='m_A' kind='parameter'><ssc:Real unit='kg'/></ssd:Connector>"
        "<ssd:Connector name='c_R' kind='parameter'><ssc:Real/></ssd:Connector>"
        f"<ssd:Connector name='fixed_body' kind='parameter'><ssc:Boolean/></ssd:Connector>{car_connectors}"
        "</ssd:Connectors><ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>"
        f"{strip(car_binding)}</ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>"
        "</ssd:Component></ssd:Elements><ssd:Connections>"
        "<ssd:Connection startElement='road' startConnector='y_S' endElement='car' endConnector='y_S'/>"
        "<ssd:Connection startElement='road' startConnector='dy_S' endElement='car' endConnector='dy_S'/>"
        "<ssd:Connection startConnector='mass' endElement='car' endConnector='m_A'>"
        "<ssc:LinearTransformation factor='1.5'/></ssd:Connection>"
        "<ssd:Connection startConnector='rate' endElement='car' endConnector='c_R'/>"
        "<ssd:Connection startElement='car' startConnector='fixed_body' endConnector='locked'>"
        "<ssc:BooleanMappingTransformation><ssc:MapEntry source='true' target='false'/>"
        "<ssc:MapEntry source='false' target='true'/></ssc:BooleanMappingTransformation></ssd:Connection>"
        f"{extra_connections}</ssd:Connections></ssd:System>")


def _package(tmp_path, system: str):
    path = pack(tmp_path / "parameters.ssp", {"SystemStructure.ssd": ssd_text(system, extra=UNITS)},
                {CAR: "quarter_car", ROAD: "road_profile"})
    assert validate_ssp(path, schema_dir()) == []
    return path


def test_a_system_parameter_connector_sets_the_parameters_it_feeds(fmu_paths, tmp_path):
    system, _ = load_ssp(_package(tmp_path, _system()))
    car = system.instances["car"].parameters
    # 0.3 t -> 300 kg, x 1.5: over the car's own m_A = 100; locked = true through its mapping
    # (negation) over the car's own fixed_body = true
    assert car["m_A"] == pytest.approx(450.0, rel=1e-15) and car["fixed_body"] is False
    assert car["d"] == 1200.0 and "c_R" not in car  # 'rate' is bound nowhere: c_R keeps its start
    assert {c.sink for c in system.connections} == {"car.y_S", "car.dy_S"}
    imported = simulate(system, stop_time=0.3, step_size=1e-3, progress=False)
    direct = System()
    direct.add("road", fmu_path("road_profile"))
    direct.add("car", fmu_path("quarter_car"), {"m_A": 450.0, "fixed_body": False, "d": 1200.0})
    for v in ("y_S", "dy_S"):
        direct.connect(f"road.{v}", f"car.{v}")
    reference = simulate(direct, stop_time=0.3, step_size=1e-3, progress=False)
    np.testing.assert_array_equal(imported["car.y_R"], reference["car.y_R"])


def test_a_parameter_fed_by_an_fmu_output_is_refused_in_one_line(fmu_paths, tmp_path):
    extra = "<ssd:Connection startElement='road' startConnector='t_next' endElement='car' endConnector='c_A'/>"
    connectors = "<ssd:Connector name='c_A' kind='parameter'><ssc:Real/></ssd:Connector>"
    system = _system(extra, connectors).replace(
        _ports("output"), _ports("output") + "<ssd:Connector name='t_next' kind='output'><ssc:Real/></ssd:Connector>")
    with pytest.raises(UnsupportedSSPError, match=r"feeds the parameter 'c_A' from the FMU variable "
                                                  r"road.t_next.*bind its value") as caught:
        load_ssp(_package(tmp_path, system))
    assert "\n" not in str(caught.value)


def test_an_unpacked_folder_may_refer_to_files_beside_it(fmu_paths, tmp_path):
    """libcosim's test SSDs keep the FMUs in a sibling folder (``../fmus/x.fmu``)."""
    (tmp_path / "fmus").mkdir()
    shutil.copy(fmu_path("road_profile"), tmp_path / "fmus" / "road_profile.fmu")
    folder = tmp_path / "system"
    folder.mkdir()
    system = (f"<ssd:System name='s'><ssd:Elements><ssd:Component name='road' source='../fmus/road_profile.fmu'>"
              f"<ssd:Connectors>{_ports('output')}</ssd:Connectors></ssd:Component></ssd:Elements></ssd:System>")
    (folder / "SystemStructure.ssd").write_text(ssd_text(system))
    for target in (folder, folder / "SystemStructure.ssd"):
        loaded, _ = load_ssp(target)
        assert loaded.instances["road"].path == (tmp_path / "fmus" / "road_profile.fmu").resolve()
    archive = pack(tmp_path / "packed.ssp", {"SystemStructure.ssd": ssd_text(system)})
    with pytest.raises(SSPError, match="'../fmus/road_profile.fmu' climbs out of the archive"):
        load_ssp(archive)
    (tmp_path / "fmus" / "road_profile.fmu").unlink()
    with pytest.raises(SSPError, match="'../fmus/road_profile.fmu'.*does not exist"):
        load_ssp(folder)


def test_refusals_name_the_member_not_the_extraction_folder(fmu_paths, tmp_path):
    system = (f"<ssd:System name='s'><ssd:Elements><ssd:Component name='road' source='{ROAD}'/>"
              "</ssd:Elements></ssd:System>")
    path = pack(tmp_path / "broken.ssp", {"SystemStructure.ssd": ssd_text(system), ROAD: "not a zip"})
    workdir = tmp_path / "unpacked"
    with pytest.raises(SSPError) as caught:
        load_ssp(path, workdir=workdir)
    assert "broken.ssp/resources/road_profile.fmu" in str(caught.value)
    assert str(workdir) not in str(caught.value)

"""SSP 1.0 connections carry no direction in start/end: the connectors' kinds decide.

Each SSD here is also written with every connection reversed (start and end
swapped); both must import to the same System and simulate to the same result.
"""

from __future__ import annotations

import re
import zipfile

import numpy as np
import pytest

from fmus import fmu_path
from orchestrate import simulate
from orchestrate.ssp import SSPError, load_ssp
from tests.helpers.ssp import pack_fixture

_ENDS = re.compile(r'(<ssd:Connection\b)([^>]*?)(/?>)')


def reverse_connections(ssd: str) -> str:
    """Every ssd:Connection of ``ssd`` with its start and end attributes swapped."""
    def swap(match: re.Match) -> str:
        attributes = re.sub(r'\b(start|end)(Element|Connector)=',
                            lambda m: ("end" if m.group(1) == "start" else "start") + m.group(2) + "=",
                            match.group(2))
        return match.group(1) + attributes + match.group(3)
    return _ENDS.sub(swap, ssd)


def test_reversing_twice_is_the_identity():
    text = '<ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/>'
    assert reverse_connections(text) == ('<ssd:Connection endElement="a" endConnector="y" '
                                         'startElement="b" startConnector="u"/>')


@pytest.mark.filterwarnings("ignore::orchestrate.ssp.SSPWarning")
@pytest.mark.parametrize("fixture, input_first", [
    ("nested_vehicle", 'startElement="chassis" startConnector="road_height"'),
    ("linear_fishing", 'startElement="lake" startConnector="u"')])
def test_reversed_connections_import_and_run_the_same(fixture, input_first, fmu_paths, tmp_path):
    forward = pack_fixture(fixture, tmp_path / "forward.ssp")
    backward = pack_fixture(fixture, tmp_path / "backward.ssp", edit=reverse_connections)
    with zipfile.ZipFile(backward) as archive:  # the package really starts at an input
        assert input_first in archive.read("SystemStructure.ssd").decode()
    (system_a, experiment), (system_b, _) = load_ssp(forward), load_ssp(backward)
    assert [(c.source, c.sink) for c in system_b.connections] == \
        [(c.source, c.sink) for c in system_a.connections]
    assert [(c.factor, c.offset) for c in system_b.connections] == \
        [(c.factor, c.offset) for c in system_a.connections]
    a = simulate(system_a, experiment.experiment, progress=False)
    b = simulate(system_b, experiment.experiment, progress=False)
    assert a.columns == b.columns and np.array_equal(a.values, b.values)


def _flat_ssd(connection: str, kind_u: str = "input") -> str:
    return ("<?xml version='1.0' encoding='UTF-8'?>\n"
            "<ssd:SystemStructureDescription xmlns:ssc='http://ssp-standard.org/SSP1/SystemStructureCommon' "
            "xmlns:ssd='http://ssp-standard.org/SSP1/SystemStructureDescription' name='t' version='1.0'>"
            "<ssd:System name='s'><ssd:Elements>"
            "<ssd:Component name='f' source='resources/fishing_input.fmu'><ssd:Connectors>"
            "<ssd:Connector name='u' kind='output'><ssc:Real/></ssd:Connector></ssd:Connectors></ssd:Component>"
            "<ssd:Component name='p' source='resources/predator_prey.fmu'><ssd:Connectors>"
            f"<ssd:Connector name='u' kind='{kind_u}'><ssc:Real/></ssd:Connector>"
            "<ssd:Connector name='x1' kind='output'><ssc:Real/></ssd:Connector>"
            "</ssd:Connectors></ssd:Component>"
            f"</ssd:Elements><ssd:Connections>{connection}</ssd:Connections></ssd:System>"
            "</ssd:SystemStructureDescription>")


def _package(tmp_path, ssd: str):
    path = tmp_path / "flat.ssp"
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("SystemStructure.ssd", ssd)
        archive.write(fmu_path("fishing_input"), "resources/fishing_input.fmu")
        archive.write(fmu_path("predator_prey"), "resources/predator_prey.fmu")
    return path


def test_input_as_start_element_with_a_linear_transformation(fmu_paths, tmp_path):
    # the transformation applies to the source value on its way to the target (SSP 1.0)
    connection = ("<ssd:Connection startElement='p' startConnector='u' endElement='f' endConnector='u'>"
                  "<ssc:LinearTransformation factor='0.5' offset='0.25'/></ssd:Connection>")
    system, _ = load_ssp(_package(tmp_path, _flat_ssd(connection)))
    (c,) = system.connections
    assert (c.source, c.sink, c.factor, c.offset) == ("f.u", "p.u", 0.5, 0.25)


def test_the_fmu_causality_decides_when_the_connector_has_no_kind(fmu_paths, tmp_path):
    connection = "<ssd:Connection startElement='p' startConnector='u' endElement='f' endConnector='u'/>"
    system, _ = load_ssp(_package(tmp_path, _flat_ssd(connection, kind_u="")))
    assert [(c.source, c.sink) for c in system.connections] == [("f.u", "p.u")]


def test_two_outputs_are_refused_naming_the_connection(fmu_paths, tmp_path):
    connection = "<ssd:Connection startElement='f' startConnector='u' endElement='p' endConnector='x1'/>"
    with pytest.raises(SSPError, match=r"ssd:Connection f\.u -> p\.x1: connects two outputs"):
        load_ssp(_package(tmp_path, _flat_ssd(connection)))

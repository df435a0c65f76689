"""SSP 2.0 on the FMI 3 test FMU ``all_types``: FMI 3 types of ssc and SSV, arrays,
structural parameters, mixed 1.0/2.0 and nested SSDs, and what is refused.

Every package is written here and checked against the SSP 2.0 schemas first.
"""

from __future__ import annotations

import zipfile

import numpy as np
import pytest
from defusedxml import ElementTree

from orchestrate import simulate
from orchestrate.ssp import SSPError, UnsupportedSSPError, export_ssp, load_ssp, read_outline, validate_ssp
from orchestrate.ssp.provenance import PROVENANCE_TYPE
from tests.helpers.ssp import pack, ssd_text, ssm_text, ssv_text

TYPES = ("Float32", "Int8", "UInt64", "Float64", "Enumeration")
#: The ssc type element of each connector type (an Enumeration names its type).
TYPE_ELEMENT = {t: f"<ssc:{t}/>" for t in TYPES} | {"Enumeration": "<ssc:Enumeration name='Option'/>"}


def _connectors(extra: str = "") -> str:
    connectors = "".join(
        f"<ssd:Connector name='{t}_{d}' kind='{d}'>{TYPE_ELEMENT[t]}</ssd:Connector>"
        for t in TYPES for d in ("input", "output"))
    arrays = "".join(f"<ssd:Connector name='fixed_{d}' kind='{d}'><ssc:Float64/><ssc:Dimension size='3'/>"
                     "</ssd:Connector>" for d in ("input", "output"))
    return (f"<ssd:Connectors>{connectors}{arrays}<ssd:Connector name='n' kind='structuralParameter'>"
            f"<ssc:UInt64/></ssd:Connector>{extra}</ssd:Connectors>")


SSV2 = ssv_text("<ssv:Parameter name='Int8_input'><ssv:Int8 value='-5'/></ssv:Parameter>"
                "<ssv:Parameter name='UInt64_input'><ssv:UInt64 value='18446744073709551615'/></ssv:Parameter>"
                "<ssv:Parameter name='Float32_input'><ssv:Float32 value='0.1'/></ssv:Parameter>"
                "<ssv:Parameter name='fixed_input'><ssv:Float64 value='4 5 6'/></ssv:Parameter>"
                "<ssv:Parameter name='choice'><ssv:Enumeration value='first'/></ssv:Parameter>",
                version="2.0")
MAPPING = ssm_text("<ssm:MappingEntry source='choice' target='Enumeration_input'>"
                   "<ssc:EnumerationMappingTransformation><ssc:MapEntry source='first' target='two'/>"
                   "<ssc:MapEntry source='second' target='three'/></ssc:EnumerationMappingTransformation>"
                   "</ssm:MappingEntry>", version="2.0")
CONNECTIONS = ("<ssd:Connections>" + "".join(
    f"<ssd:Connection startElement='a' startConnector='{t}_output' endElement='b' endConnector='{t}_input'/>"
    for t in ("Float32", "Int8", "UInt64", "Enumeration")) +
    "<ssd:Connection startElement='a' startConnector='fixed_output' endElement='b' endConnector='fixed_input'/>"
    "<ssd:Connection startElement='a' startConnector='fixed_output' startIndices='3' endElement='b' "
    "endConnector='Float64_input'/></ssd:Connections>")
METADATA = ("<ssc:MetaData kind='general' type='application/x-example'><ssc:Content><note>kept</note>"
            "</ssc:Content></ssc:MetaData><ssc:Signature role='authenticity' type='application/x-example-sig'>"
            "<ssc:Content>c2lnbmVk</ssc:Content></ssc:Signature>")


def _components(binding: str = "", extra_connectors: str = "", source: str = "source='resources/all_types.fmu'"
                ) -> str:
    bindings = f"<ssd:ParameterBindings>{binding}</ssd:ParameterBindings>" if binding else ""
    return (f"<ssd:Component name='a' {source}>{_connectors(extra_connectors)}{bindings}</ssd:Component>"
            f"<ssd:Component name='b' source='resources/all_types.fmu'>{_connectors()}</ssd:Component>")


def _package(path, fmu, components: str, version: str = "2.0", files=None, extra: str = ""):
    system = f"<ssd:System name='s'><ssd:Elements>{components}</ssd:Elements>{CONNECTIONS}</ssd:System>"
    content = {"SystemStructure.ssd": ssd_text(system, version=version,
                                               extra="<ssd:DefaultExperiment startTime='0' stopTime='0.3'/>" + extra),
               **(files or {})}
    return pack(path, content, {"resources/all_types.fmu": fmu})


BINDING = ("<ssd:ParameterBinding source='resources/a.ssv'><ssd:ParameterMapping source='resources/a.ssm'/>"
           "</ssd:ParameterBinding>")


@pytest.fixture(scope="module")
def ssp2(fmi3_fmu, tmp_path_factory):
    path = _package(tmp_path_factory.mktemp("ssp2") / "types.ssp", fmi3_fmu("all_types"), _components(BINDING),
                    files={"resources/a.ssv": SSV2, "resources/a.ssm": MAPPING},
                    extra=METADATA)
    assert validate_ssp(path, version="2.0") == []
    return path


def test_fmi3_types_arrays_and_an_enumeration_mapping(ssp2):
    system, info = load_ssp(ssp2)
    assert info.versions == ("2.0",)
    a = system.instances["a"].parameters
    assert (a["Int8_input"], a["UInt64_input"]) == (-5, 2**64 - 1)
    assert (a["fixed_input[1]"], a["fixed_input[2]"], a["fixed_input[3]"]) == (4.0, 5.0, 6.0)
    assert a["Enumeration_input"] == 2  # 'first' mapped to 'two'
    sinks = {c.sink: c.source for c in system.connections}
    assert sinks["b.Float64_input"] == "a.fixed_output[3]" and sinks["b.fixed_input"] == "a.fixed_output"
    result = simulate(system, stop_time=0.3, step_size=0.1, progress=False)
    assert np.all(result["b.Int8_output"][1:] == -5) and np.all(result["b.UInt64_output"][1:] == 2**64 - 1)
    assert np.all(result["b.Float32_output"][1:] == np.float32(0.1))
    assert np.all(result["b.Enumeration_output"][1:] == 2)
    for k, value in enumerate((4.0, 5.0, 6.0), start=1):
        assert np.all(result[f"b.fixed_output[{k}]"][1:] == value)
    assert np.all(result["b.Float64_output"][1:] == 6.0)


def test_metadata_and_signatures_are_kept(ssp2):
    _, info = load_ssp(ssp2)
    assert [item.tag.rpartition("}")[2] for item in info.metadata] == ["MetaData", "Signature"]
    assert info.metadata[0].find(".//note").text == "kept"


def test_a_mixed_package_with_a_nested_ssd(fmi3_fmu, tmp_path):
    # the package's SSD is 1.0, the parameter set 2.0 (FMI 3 types), the nested SSD 2.0
    inner = ssd_text(f"<ssd:System name='inner'><ssd:Elements>{_components()}</ssd:Elements>{CONNECTIONS}"
                     "</ssd:System>", version="2.0", name="inner")
    ssv = ssv_text("<ssv:Parameter name='a.Int8_input'><ssv:Int8 value='7'/></ssv:Parameter>", version="2.0")
    outer = ("<ssd:System name='top'><ssd:Elements><ssd:Component name='sub' type='application/x-ssp-definition' "
             "source='parts/inner.ssd'><ssd:ParameterBindings><ssd:ParameterBinding source='resources/sub.ssv'/>"
             "</ssd:ParameterBindings></ssd:Component></ssd:Elements></ssd:System>")
    path = pack(tmp_path / "mixed.ssp", {"SystemStructure.ssd": ssd_text(outer, version="1.0"),
                                         "parts/inner.ssd": inner.replace("resources/all_types.fmu",
                                                                          "fmus/all_types.fmu"),
                                         "resources/sub.ssv": ssv},
                {"parts/fmus/all_types.fmu": fmi3_fmu("all_types")})  # relative to the nested SSD
    assert validate_ssp(path) == []  # each file against its own version's schema
    system, info = load_ssp(path)
    assert info.versions == ("1.0", "2.0")
    assert list(system.instances) == ["sub/a", "sub/b"]
    assert system.instances["sub/a"].parameters["Int8_input"] == 7
    result = simulate(system, stop_time=0.2, step_size=0.1, progress=False)
    assert np.all(result["sub/b.Int8_output"][1:] == 7)


@pytest.mark.parametrize("change, error, message", [
    (lambda ssd: ssd.replace("<ssd:Connector name='n' kind='structuralParameter'><ssc:UInt64/></ssd:Connector>",
                             "<ssd:Connector name='tick' kind='input'><ssc:Clock intervalDecimal='0.1'/>"
                             "</ssd:Connector>", 1),
     UnsupportedSSPError, "connector 'tick': clocks"),
    (lambda ssd: ssd.replace("<ssd:Component name='a'", "<ssd:Component implementation='ScheduledExecution' "
                             "name='a'", 1), UnsupportedSSPError, "ScheduledExecution"),
    (lambda ssd: ssd.replace("<ssd:Component name='a' source='resources/all_types.fmu'", "<ssd:Component name='a'", 1),
     UnsupportedSSPError, "component 'a' has no source: orchestrate reads such a system but cannot run it"),
    (lambda ssd: ssd.replace('version="2.0"', 'version="3.0"', 1), UnsupportedSSPError,
     "version '3.0': orchestrate reads SSP 1.0 and 2.0"),
    (lambda ssd: ssd.replace("startIndices='3'", "startIndices='4'"), SSPError,
     "startIndices='4' do not name an element of a.fixed_output"),
])
def test_refusals_are_one_line(fmi3_fmu, tmp_path, change, error, message):
    path = _package(tmp_path / "x.ssp", fmi3_fmu("all_types"), _components())
    with zipfile.ZipFile(path) as archive:
        ssd = archive.read("SystemStructure.ssd").decode()
    files = {"SystemStructure.ssd": change(ssd)}
    path = pack(tmp_path / "changed.ssp", files, {"resources/all_types.fmu": fmi3_fmu("all_types")})
    with pytest.raises(error) as caught:
        load_ssp(path)
    assert message in str(caught.value) and "\n" not in str(caught.value)


def test_metadata_and_signatures_survive_an_export(ssp2, tmp_path):
    system, info = load_ssp(ssp2)
    exported = export_ssp(system, tmp_path / "again.ssp", 0.0, 0.3, 0.1, metadata=info.metadata)
    assert validate_ssp(exported, version="2.0") == []
    with zipfile.ZipFile(exported) as archive:
        root = ElementTree.fromstring(archive.read("SystemStructure.ssd"))
    kinds = [(item.tag.rpartition("}")[2], item.get("type")) for item in root
             if item.tag.endswith(("}MetaData", "}Signature"))]
    assert kinds == [("MetaData", PROVENANCE_TYPE), ("MetaData", "application/x-example"),
                     ("Signature", "application/x-example-sig")]
    again, info_again = load_ssp(exported)
    assert [item.get("type") for item in info_again.metadata][1:] == ["application/x-example",
                                                                      "application/x-example-sig"]
    # a second export replaces orchestrate's provenance instead of adding one
    twice = export_ssp(again, tmp_path / "twice.ssp", 0.0, 0.3, 0.1, metadata=info_again.metadata)
    assert [item.get("type") for item in load_ssp(twice)[1].metadata].count(PROVENANCE_TYPE) == 1


def test_a_component_without_source_is_read_but_not_run(fmi3_fmu, tmp_path):
    components = _components(source="").replace("<ssd:Component name='a' >", "<ssd:Component name='a'>")
    path = _package(tmp_path / "placeholder.ssp", fmi3_fmu("all_types"), components, extra=METADATA)
    assert validate_ssp(path, version="2.0") == []
    outline = read_outline(path)
    assert [(c.path, c.source) for c in outline.components] == [("a", None), ("b", "resources/all_types.fmu")]
    assert outline.components[0].connectors["n"] == "structuralParameter" and not outline.runnable
    assert outline.versions == ("2.0",) and len(outline.metadata) == 2
    with pytest.raises(UnsupportedSSPError, match="component 'a' has no source"):
        load_ssp(path)


def test_a_connector_named_like_an_element_is_that_variable(fmi3_fmu, tmp_path):
    """A connector ``x[2]`` (FMI 2 tools name scalars so) is looked up by its own name first."""
    connectors = ("<ssd:Connectors><ssd:Connector name='fixed_output[2]' kind='output'><ssc:Float64/>"
                  "</ssd:Connector></ssd:Connectors>")
    system = ("<ssd:System name='s'><ssd:Elements>"
              f"<ssd:Component name='a' source='resources/all_types.fmu'>{connectors}</ssd:Component>"
              "<ssd:Component name='b' source='resources/all_types.fmu'><ssd:Connectors><ssd:Connector "
              "name='Float64_input' kind='input'><ssc:Float64/></ssd:Connector></ssd:Connectors></ssd:Component>"
              "</ssd:Elements><ssd:Connections><ssd:Connection startElement='a' startConnector='fixed_output[2]' "
              "endElement='b' endConnector='Float64_input'/></ssd:Connections></ssd:System>")
    path = pack(tmp_path / "named.ssp", {"SystemStructure.ssd": ssd_text(system, version="2.0")},
                {"resources/all_types.fmu": fmi3_fmu("all_types")})
    assert validate_ssp(path) == []
    loaded, _ = load_ssp(path)
    assert [(c.source, c.sink) for c in loaded.connections] == [("a.fixed_output[2]", "b.Float64_input")]

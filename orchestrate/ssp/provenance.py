"""What an exported package says about where it came from: the tool that wrote it, each
FMU's SHA-256 and the parameter set behind each start value.

SSP 2.0 packages carry it as an ``ssc:MetaData`` of the SSD (type
:data:`PROVENANCE_TYPE`); SSP 1.0 has no MetaData, and its packages carry the same
content as an ``ssc:Annotation`` of that type.  Either holds one ``orc:Provenance``::

    <orc:Provenance tool="orchestrate (fmu-course) 0.1.0">
      <orc:Resource source="resources/quarter_car.fmu" sha256="..."/>
      <orc:Instance name="car" values="resources/car.ssv">
        <orc:Value name="m_A" parameterSet="passenger_car"/>   <!-- from the FMU's set -->
        <orc:Value name="d"/>                                  <!-- set explicitly -->
      </orc:Instance>
    </orc:Provenance>
"""

from __future__ import annotations

import hashlib
from importlib import metadata
from pathlib import Path
from xml.etree.ElementTree import Element, SubElement

from .xmlutil import q

#: ssc:MetaData / ssc:Annotation type of orchestrate's provenance.
PROVENANCE_TYPE = "org.fmu-course.orchestrate.provenance"


def tool_name() -> str:
    """``orchestrate (fmu-course) <version>`` (without the version when not installed)."""
    try:
        return f"orchestrate (fmu-course) {metadata.version('fmu-course')}"
    except metadata.PackageNotFoundError:
        return "orchestrate (fmu-course)"


def sha256(path: Path) -> str:
    """The SHA-256 of a file, in hexadecimal."""
    digest = hashlib.sha256()
    with open(path, "rb") as file:
        for block in iter(lambda: file.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


class Provenance:
    """Collects the provenance of one package while its SSD is written."""

    def __init__(self) -> None:
        self.element = Element(q("orc", "Provenance"), tool=tool_name())

    def resource(self, source: str, path: Path) -> None:
        """Record an FMU of the package and its SHA-256."""
        SubElement(self.element, q("orc", "Resource"), source=source, sha256=sha256(path))

    def instance(self, name: str, values_source: str | None, parameter_set: str | None,
                 from_set: set[str], values: list[str]) -> None:
        """Record an instance's start values: the names ``from_set`` came from ``parameter_set``."""
        instance = SubElement(self.element, q("orc", "Instance"), name=name)
        if values_source:
            instance.set("values", values_source)
        for value in values:
            entry = SubElement(instance, q("orc", "Value"), name=value)
            if value in from_set and parameter_set:
                entry.set("parameterSet", parameter_set)

    def metadata(self) -> Element:
        """The provenance as the ``ssc:MetaData`` of an SSP 2.0 file."""
        element = Element(q("ssc", "MetaData"), kind="general", type=PROVENANCE_TYPE)
        SubElement(element, q("ssc", "Content")).append(self.element)
        return element

    def annotation(self) -> Element:
        """The provenance as an ``ssc:Annotation`` (SSP 1.0, which has no MetaData)."""
        element = Element(q("ssc", "Annotation"), type=PROVENANCE_TYPE)
        element.append(self.element)
        return element

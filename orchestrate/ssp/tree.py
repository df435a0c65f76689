"""The tree an SSD is read into: components and systems (:class:`Node`) with their connectors,
and what a connector's kind means for the direction of a connection."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from xml.etree.ElementTree import Element

from ..fmu import FMUFile
from .bindings import BoundValue

#: Deepest nesting of ssd:System elements read (the top-level system is depth 0).
MAX_SYSTEM_DEPTH = 100
#: The ssc connector types of SSP 1.0 and 2.0 (ssc:GTypeChoice; Clock is refused).
CONNECTOR_TYPES = ("Real", "Float64", "Float32", "Integer", "Int8", "UInt8", "Int16", "UInt16",
                   "Int32", "UInt32", "Int64", "UInt64", "Boolean", "String", "Enumeration", "Binary",
                   "Clock")
#: Data-flow role of a connector kind seen from outside its element (ssd:Connection) ...
OUTSIDE_ROLE = {"output": "source", "calculatedParameter": "source", "constant": "source",
                "local": "source", "input": "sink", "parameter": "sink", "structuralParameter": "sink"}
#: ... and of a system's own connector seen from inside the system.
INSIDE_ROLE = {"input": "source", "parameter": "source", "structuralParameter": "source",
               "output": "sink", "calculatedParameter": "sink"}
#: Connector kinds (and FMU causalities) set before initialization, never during the run.
PARAMETER_KINDS = ("parameter", "structuralParameter", "calculatedParameter")
#: ssd:Component types read: an FMU, or another SSD of the package (a subsystem).
FMU_TYPE, SSD_TYPE = "application/x-fmu-sharedlibrary", "application/x-ssp-definition"


@dataclass
class Connector:
    name: str
    kind: str
    type: str | None
    unit: str | None


#: A connection end in the flattened tree: (path of its node, connector name).
End = tuple[tuple[str, ...], str]


@dataclass
class Node:
    """A component or a system of the SSD, with its hierarchical path."""

    name: str
    path: tuple[str, ...]
    connectors: dict[str, Connector]
    bindings: list[list[BoundValue]] = field(default_factory=list)
    # component only
    fmu: FMUFile | None = None
    #: A component without ``source`` (SSP 2.0 allows it: a placeholder); it cannot run.
    placeholder: bool = False
    # system only
    elements: dict[str, "Node"] = field(default_factory=dict)
    connections: list[Element] = field(default_factory=list)

    @property
    def is_system(self) -> bool:
        return self.fmu is None and not self.placeholder

    @property
    def label(self) -> str:
        return ".".join(self.path) or self.name

    def connector(self, end: str) -> Connector:
        """The connector of a connection end: the connector of that name (an FMI 2 scalar may
        be named ``x[1]``), else the array connector of an element end ``x[2,1]``."""
        return self.connectors.get(end) or self.connectors[array_name(end)]

    def walk(self) -> Iterator["Node"]:
        """This node, then every node inside it, depth first in document order."""
        yield self
        for element in self.elements.values():
            yield from element.walk()

    def unit_of(self, connector: str) -> str | None:
        """The connector's declared unit; for a component, else its FMU variable's unit."""
        declared = self.connector(connector).unit
        if declared or self.fmu is None:
            return declared
        return self.fmu.variables[connector].unit


def array_name(connector: str) -> str:
    """The connector an array element end ``x[2,1]`` belongs to (``x``); a scalar's own name."""
    return connector.partition("[")[0]

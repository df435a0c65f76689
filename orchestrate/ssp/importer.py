"""Import an SSP 1.0 or 2.0 package as a :class:`~orchestrate.structure.System`.

What is read
    Files of SSP 1.0 and 2.0, mixed in one package (:mod:`orchestrate.ssp.versions`);
    ``ssd:Component`` (FMI 2.0 and 3.0 Co-Simulation FMUs inside the package, or
    another ``.ssd`` of it: ``application/x-ssp-definition``, read as a subsystem), nested
    ``ssd:System`` elements (flattened: the instance ``wheel`` of the subsystem
    ``axle`` becomes ``axle/wheel``), ``ssd:Connection`` chains through system
    connectors (written in either direction: as SSP 1.0 says, start and end carry
    no direction, the connectors' kinds or their FMU variables' causalities
    decide), ``ssd:ParameterBinding`` (external ``.ssv`` files and inline
    ``ssv:ParameterSet``, with ``prefix`` and parameter mappings, ``.ssm`` or inline, see
    :mod:`orchestrate.ssp.mapping`; later bindings win over earlier ones and system
    bindings over those of their elements), connections from a system's parameter
    connector into parameters (the value bound to the connector sets them before
    initialization, over their own bindings), ``ssd:Units`` and ``ssv:Units``,
    ``ssd:DefaultExperiment``; SSP 2.0's FMI 3 types, connector kinds
    (``structuralParameter``, ``constant``, ``local``), arrays (``ssc:Dimension``,
    ``startIndices``/``endIndices`` of component connectors, counted from 1 as FMI 3
    element names are, and array values) and ``ssc:MetaData``/``ssc:Signature`` (kept
    in the experiment info, see :mod:`orchestrate.ssp.metadata`).

How conversions are applied
    Along each connection chain the value is converted from the unit of each
    connector to the next one's (``ssc:Unit`` factor/offset; the FMU's unit
    definitions where the SSD has none), unless ``suppressUnitConversion``, and
    then ``ssc:LinearTransformation`` (``factor * value + offset``) is applied.
    The composition is one affine map, stored on the resulting
    :class:`~orchestrate.structure.Connection` as ``factor``/``offset`` and
    applied by the master at every exchange.  A parameter value with a ``unit``
    is converted to the unit of the variable it sets.

What is refused (UnsupportedSSPError naming the element)
    signal dictionaries, mapping transformations (Boolean/Integer/Enumeration) on
    connections between FMUs, components that are not FMUs or SSDs of the package
    (nested SSPs, Scheduled Execution), clocks, binary values,
    parameters fed by an FMU's output, components without ``source`` (read by
    :func:`read_outline`, refused for running), and
    annotations whose meaning orchestrate cannot honour (an Ecos scenario).
    Other annotations are ignored with an :class:`SSPWarning` (``strict=True``
    turns that into an error).
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from xml.etree.ElementTree import Element

from ..case import Case
from ..errors import FMULoadError, OrchestrateError
from ..experiment import Experiment
from ..fmi_types import FLOATS, ssp_type, storage
from ..fmu import FMUFile
from ..references import SEPARATOR, element_name_problem, split_reference
from ..structure import System
from ..values import to_fmi
from ..variables import element_names
from .package import Package, find_ssd, member_names
from .report import ImportReport
from .bindings import BindingReader, BoundValue
from .errors import SSPError, SSPWarning, UnsupportedSSPError
from .experiment import DefaultExperimentInfo
from .exporter import ANNOTATION_TYPE, IMPLEMENTATION, OSP_ANNOTATION_TYPE
from .metadata import read_metadata
from .transformations import LinearTransformation, read_transformation
from .units import Unit, conversion, fmu_units, read_ssc_units
from .versions import check_version
from .xmlutil import boolean, child, children, parse_xml, pretty, q, real

#: Deepest nesting of ssd:System elements read (the top-level system is depth 0).
MAX_SYSTEM_DEPTH = 100
#: The SSD components' ``implementation`` attribute: the interface each asks for (None: the FMU's own).
IMPLEMENTATIONS = {"any": None, **{name: interface for interface, name in IMPLEMENTATION.items()}}
#: The ssc connector types of SSP 1.0 and 2.0 (ssc:GTypeChoice; Clock is refused).
_TYPES = ("Real", "Float64", "Float32", "Integer", "Int8", "UInt8", "Int16", "UInt16", "Int32",
          "UInt32", "Int64", "UInt64", "Boolean", "String", "Enumeration", "Binary", "Clock")
#: Data-flow role of a connector kind seen from outside its element (ssd:Connection) ...
_OUTSIDE_ROLE = {"output": "source", "calculatedParameter": "source", "constant": "source",
                 "local": "source", "input": "sink", "parameter": "sink", "structuralParameter": "sink"}
#: ... and of a system's own connector seen from inside the system.
_INSIDE_ROLE = {"input": "source", "parameter": "source", "structuralParameter": "source",
                "output": "sink", "calculatedParameter": "sink"}
#: Connector kinds (and FMU causalities) set before initialization, never during the run.
_PARAMETER_KINDS = ("parameter", "structuralParameter", "calculatedParameter")
#: ssd:Component types read: an FMU, or another SSD of the package (a subsystem).
_FMU_TYPE, _SSD_TYPE = "application/x-fmu-sharedlibrary", "application/x-ssp-definition"


@dataclass
class _Connector:
    name: str
    kind: str
    type: str | None
    unit: str | None


#: A connection end in the flattened tree: (path of its node, connector name).
_End = tuple[tuple[str, ...], str]


@dataclass
class _Node:
    """A component or a system of the SSD, with its hierarchical path."""

    name: str
    path: tuple[str, ...]
    connectors: dict[str, _Connector]
    bindings: list[list[BoundValue]] = field(default_factory=list)
    # component only
    fmu: FMUFile | None = None
    #: A component without ``source`` (SSP 2.0 allows it: a placeholder); it cannot run.
    placeholder: bool = False
    # system only
    elements: dict[str, "_Node"] = field(default_factory=dict)
    connections: list[Element] = field(default_factory=list)

    @property
    def is_system(self) -> bool:
        return self.fmu is None and not self.placeholder

    @property
    def label(self) -> str:
        return ".".join(self.path) or self.name

    def connector(self, end: str) -> _Connector:
        """The connector of a connection end: the connector of that name (an FMI 2 scalar may
        be named ``x[1]``), else the array connector of an element end ``x[2,1]``."""
        return self.connectors.get(end) or self.connectors[_array_name(end)]

    def walk(self) -> Iterator["_Node"]:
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


class _DocumentReader:
    """Reads an SSD into a tree of :class:`_Node` and its default experiment.

    Parameters
    ----------
    package : Package
        The SSD and its package.
    report : ImportReport
        Where warnings and refusals go.
    """

    def __init__(self, package: Package, report: ImportReport) -> None:
        self.package, self.report = package, report
        #: Units of the SSD's ssd:Units, by name.
        self.ssd_units: dict[str, Unit] = {}
        #: Folder the references of the SSD being read are relative to (a nested SSD's own).
        self.base = package.ssd.parent
        self.parameter_sets = BindingReader(lambda source, where: package.resolve(source, where, self.base),
                                            package.label, report.where, report.ignore)
        #: The ssc:MetaData and ssc:Signature elements of the SSD (kept for a round trip).
        self.metadata: tuple[Element, ...] = ()
        #: Versions of the SSD files read ("1.0", "2.0").
        self.versions: list[str] = []

    @property
    def units(self) -> dict[str, Unit]:
        """Units of the SSD and of its parameter sets, by name (the SSD's win)."""
        return {**self.parameter_sets.units, **self.ssd_units}

    def read(self) -> tuple[_Node, DefaultExperimentInfo]:
        """The top-level system and the default experiment of the SSD."""
        where = self.report.where
        document = self._document(self.package.ssd, where)
        self.metadata = read_metadata(document)
        system = self.read_system(self._system_element(document, where), ())
        self.report.check_annotations(document, "ssd:SystemStructureDescription")
        return system, self.read_experiment(document)

    def _document(self, file: Path, where: str) -> Element:
        """The root of an SSD file, checked (its version recorded) and its units added."""
        document = parse_xml(file.read_bytes(), where)
        if document.tag != q("ssd", "SystemStructureDescription"):
            raise SSPError(f"{where}: the root element is {pretty(document.tag)}, not "
                           "ssd:SystemStructureDescription")
        self.versions.append(check_version(document, where))
        # ssd:Enumerations are not read: their names are only needed for ssc:Enumeration connectors
        self.ssd_units = {**read_ssc_units(child(document, "ssd", "Units"), where), **self.ssd_units}
        return document

    @staticmethod
    def _system_element(document: Element, where: str) -> Element:
        system_element = child(document, "ssd", "System")
        if system_element is None:
            raise SSPError(f"{where}: has no ssd:System")
        return system_element

    def read_experiment(self, document: Element) -> DefaultExperimentInfo:
        """``ssd:DefaultExperiment`` with the step, algorithm and interval of its annotations."""
        element = child(document, "ssd", "DefaultExperiment")
        name = document.get("name", "")
        names = list(dict.fromkeys(self.parameter_sets.parameter_set_names))
        parameter_set = names[0] if len(names) == 1 else None
        if element is None:
            return DefaultExperimentInfo(name=name, parameter_set=parameter_set)
        where = f"{self.report.where}: ssd:DefaultExperiment"
        start = real(element, "startTime", where)
        stop = real(element, "stopTime", where)
        step, algorithm, interval, rtol = self._experiment_annotations(element, where)
        try:
            Experiment(start, stop, step, output_interval=interval, tolerance=rtol).validate()
        except OrchestrateError as error:
            raise SSPError(f"{where}: {error}") from None
        return DefaultExperimentInfo(name, start, stop, step, algorithm, interval, parameter_set,
                                     tolerance=rtol)

    def _experiment_annotations(self, element: Element, where: str
                                ) -> tuple[float | None, str | None, float | None, float | None]:
        """(step size, algorithm, output interval, tolerance) of orchestrate's and OSP's annotations."""
        step = algorithm = interval = rtol = None
        annotations = child(element, "ssd", "Annotations")
        for annotation in children(annotations, "ssc", "Annotation") if annotations is not None else []:
            kind = annotation.get("type", "")
            if kind == ANNOTATION_TYPE:
                settings = child(annotation, "orc", "Experiment")
                if settings is not None:
                    step = real(settings, "stepSize", where, step)
                    algorithm = settings.get("algorithm") or algorithm
                    interval = real(settings, "outputInterval", where)
                    rtol = real(settings, "tolerance", where)
            elif kind == OSP_ANNOTATION_TYPE:
                fixed = annotation.find(f"{q('osp', 'Algorithm')}/{q('osp', 'FixedStepAlgorithm')}")
                if fixed is not None and step is None:
                    step = real(fixed, "baseStepSize", where)
                elif fixed is None:
                    self.report.ignore("ssd:DefaultExperiment: OSP annotation without "
                                       "osp:FixedStepAlgorithm was ignored")
            else:
                self.report.unknown_annotation(annotation, "ssd:DefaultExperiment")
        return step, algorithm, interval, rtol

    def read_connectors(self, element: Element, owner: str) -> dict[str, _Connector]:
        """The ``ssd:Connector`` elements of a component or system, by name."""
        result: dict[str, _Connector] = {}
        connectors = child(element, "ssd", "Connectors")
        for connector in children(connectors, "ssd", "Connector") if connectors is not None else []:
            name = connector.get("name")
            if not name:
                raise SSPError(f"{self.report.where}: {owner}: an ssd:Connector has no name")
            type_name = unit = None
            for candidate in _TYPES:
                type_element = child(connector, "ssc", candidate)
                if type_element is not None:
                    type_name, unit = candidate, type_element.get("unit")  # Binary: FMI 3
            if type_name == "Clock" or child(connector, "ssd", "Clock") is not None:
                raise UnsupportedSSPError(f"{self.report.where}: {owner} connector {name!r}: clocks "
                                          "(ssc:Clock, ssd:Clock) are not supported by orchestrate: it "
                                          "runs systems without clocked partitions")
            self.report.check_annotations(connector, f"{owner} connector {name!r}")
            result[name] = _Connector(name, connector.get("kind", ""), type_name, unit)
        return result

    def read_system(self, element: Element, path: tuple[str, ...]) -> _Node:
        """An ``ssd:System`` and, recursively, its elements."""
        name = element.get("name", "")
        label = ".".join(path) or name
        owner = f"system {label!r}"
        if len(path) > MAX_SYSTEM_DEPTH:
            raise UnsupportedSSPError(
                f"{self.report.where}: systems are nested more than {MAX_SYSTEM_DEPTH} deep "
                f"(at {'/'.join(path[:3])}/.../{path[-1]}); orchestrate reads at most "
                f"{MAX_SYSTEM_DEPTH} levels: move the inner systems' elements up")
        node = _Node(name, path, self.read_connectors(element, owner))
        found = child(element, "ssd", "SignalDictionaries")
        if found is not None:
            self.report.unsupported(found, owner, "signal dictionaries")
        self.report.check_annotations(element, owner)
        elements = child(element, "ssd", "Elements")
        for item in list(elements) if elements is not None else []:
            item_name = self._element_name(item, owner, node)
            if item.tag == q("ssd", "System"):
                node.elements[item_name] = self.read_system(item, path + (item_name,))
            elif item.get("type", _FMU_TYPE) == _SSD_TYPE:
                node.elements[item_name] = self.read_nested_ssd(item, path + (item_name,))
            else:
                node.elements[item_name] = self.read_component(item, path + (item_name,))
        connections = child(element, "ssd", "Connections")
        node.connections = children(connections, "ssd", "Connection") if connections is not None else []
        node.bindings = self.parameter_sets.read_bindings(element, owner)
        return node

    def _element_name(self, item: Element, owner: str, system: _Node) -> str:
        """The name of an element of ``system``, checked: a unique component or system name."""
        where = self.report.where
        item_name = item.get("name", "")
        if item.tag == q("ssd", "SignalDictionaryReference"):
            self.report.unsupported(item, owner, "signal dictionaries")
        if item.tag not in (q("ssd", "Component"), q("ssd", "System")):
            raise SSPError(f"{where}: {owner}: unexpected element {pretty(item.tag)} in ssd:Elements")
        if not item_name:
            raise SSPError(f"{where}: {owner}: an {pretty(item.tag)} has no name")
        problem = element_name_problem(item_name)  # the one rule of instance names
        if problem is not None:
            raise SSPError(f"{where}: {owner}: element name {item_name!r}: {problem}")
        if item_name in system.elements:
            raise SSPError(f"{where}: {owner}: two elements are named {item_name!r}")
        return item_name

    def read_component(self, element: Element, path: tuple[str, ...]) -> _Node:
        """An ``ssd:Component``: its FMU, opened, and its connectors checked against it."""
        where = self.report.where
        name = element.get("name", "")
        owner = f"component {'.'.join(path)!r}"
        kind = element.get("type", _FMU_TYPE)
        if kind != _FMU_TYPE:
            self.report.unsupported(element, owner, f"type {kind!r}: only FMUs ({_FMU_TYPE}) and SSDs "
                                    f"of the package ({_SSD_TYPE}) can be components")
        implementation = element.get("implementation", "any")
        if implementation not in IMPLEMENTATIONS:
            self.report.unsupported(element, owner, f"implementation={implementation!r}: orchestrate "
                                    "runs Co-Simulation and Model Exchange FMUs")
        source = element.get("source")
        if not source:  # SSP 2.0: a component still to be supplied
            node = _Node(name, path, self.read_connectors(element, owner), placeholder=True)
            node.bindings = self.parameter_sets.read_bindings(element, owner)
            return node
        fmu_path = self.package.resolve(source, f"{where}: {owner}", self.base)
        try:
            fmu = FMUFile.open(fmu_path, IMPLEMENTATIONS.get(implementation))
        except FMULoadError as error:
            raise SSPError(f"{where}: {owner}: {error}") from None
        node = _Node(name, path, self.read_connectors(element, owner), fmu=fmu)
        for connector in node.connectors.values():
            variable = fmu.variables.get(connector.name)
            if variable is None:
                raise SSPError(f"{where}: {owner}: connector {connector.name!r} is not a variable "
                               f"of {self.package.label(fmu_path)}; its variables are {', '.join(fmu.variables)}")
            if connector.type and not _same_type(connector.type, variable.type, fmu.fmi_version):
                raise SSPError(f"{where}: {owner}: connector {connector.name!r} is declared "
                               f"{connector.type} but the FMU variable is {variable.type}")
        self.report.check_annotations(element, owner)
        node.bindings = self.parameter_sets.read_bindings(element, owner)
        return node

    def read_nested_ssd(self, element: Element, path: tuple[str, ...]) -> _Node:
        """A component that is another SSD of the package: its system, as a subsystem here.

        The nested SSD may be of either SSP version; its references are relative to its
        own folder; the component's connectors and bindings apply to its system.
        """
        owner = f"component {'.'.join(path)!r}"
        file = self.package.resolve(element.get("source") or "", f"{self.report.where}: {owner}", self.base)
        label = self.package.label(file)
        if len(path) > MAX_SYSTEM_DEPTH:
            raise UnsupportedSSPError(f"{self.report.where}: {owner}: SSDs are nested more than "
                                      f"{MAX_SYSTEM_DEPTH} deep (at {label})")
        document = self._document(file, label)
        outer_base, self.base = self.base, file.parent
        try:
            node = self.read_system(self._system_element(document, label), path)
        finally:
            self.base = outer_base
        node.name = element.get("name", "")
        node.connectors.update(self.read_connectors(element, owner))
        node.bindings = node.bindings + self.parameter_sets.read_bindings(element, owner)
        self.report.check_annotations(element, owner)
        return node


def _same_type(connector_type: str, variable_type: str, fmi_version: int) -> bool:
    """True if an ssc connector type names an FMU variable's type: itself, its SSP 1.0 name
    (an FMI 3 Int16 is an Integer), or the same storage (an FMI 2 Real is a Float64)."""
    if connector_type in (variable_type, ssp_type(variable_type)):
        return True
    return storage(connector_type, fmi_version) == storage(variable_type, fmi_version)


def _array_name(connector: str) -> str:
    """The connector an array element end ``x[2,1]`` belongs to (``x``); a scalar's own name."""
    return connector.partition("[")[0]


class _ConnectionGraph:
    """The connections of every system level as edges between connection ends.

    An end is ``(node path, connector)``; chains through system connectors are
    followed by :meth:`trace`.
    """

    def __init__(self) -> None:
        #: End -> the (start end, ssd:Connection, where) of each connection into it.
        self.incoming: dict[_End, list[tuple[_End, Element, str]]] = {}
        #: End -> the node it belongs to.
        self.nodes: dict[_End, _Node] = {}

    def add(self, start: tuple[_Node, str], end: tuple[_Node, str], connection: Element,
            where: str) -> None:
        """One connection, from its source end ``start`` to its sink end ``end``."""
        start_key, end_key = (start[0].path, start[1]), (end[0].path, end[1])
        self.nodes[start_key], self.nodes[end_key] = start[0], end[0]
        self.incoming.setdefault(end_key, []).append((start_key, connection, where))

    def trace(self, key: _End) -> list[tuple[_End, Element, str, _End]] | None:
        """The chain (start, element, where, end) of connections from a component output to ``key``.

        None if the chain starts at a system connector nothing feeds.

        Raises
        ------
        SSPError
            A connector is fed twice, or the chain runs in a loop.
        """
        chain = []
        seen = {key}
        while True:
            edges = self.incoming.get(key, [])
            if not edges:
                return None  # reached a system connector nothing feeds
            if len(edges) > 1:
                raise SSPError(f"{edges[1][2]}: the connector is already fed by another connection "
                               f"({edges[0][2].rpartition(': ')[2]}); an input takes one connection")
            start_key, connection, where = edges[0]
            chain.append((start_key, connection, where, key))
            if not self.nodes[start_key].is_system:
                chain.reverse()
                return chain
            if start_key in seen:
                raise SSPError(f"{where}: the connections through system connectors form a loop")
            seen.add(start_key)
            key = start_key


class _SystemBuilder:
    """Builds the flat :class:`System` of a tree read from an SSD.

    Instances are the components, named by their path (``axle/wheel``); their
    start values are the bindings of every level; each input fed through a chain
    of connections gets one connection with the chain's affine map.

    Parameters
    ----------
    report : ImportReport
        Where warnings and refusals go.
    units : dict of str to Unit
        Units of the SSD and its parameter sets.
    """

    def __init__(self, report: ImportReport, units: dict[str, Unit]) -> None:
        self.report, self.units = report, units
        #: Instance name -> start values bound to it.
        self.start_values: dict[str, dict[str, object]] = {}

    def build(self, root: _Node) -> System:
        """The System of the top-level system ``root``.

        Raises
        ------
        UnsupportedSSPError
            A component has no ``source``: it can be read, not run.
        """
        nodes = list(root.walk())
        for node in nodes:
            if node.placeholder:
                raise UnsupportedSSPError(
                    f"{self.report.where}: component {node.label!r} has no source: orchestrate reads "
                    "such a system but cannot run it; give the component an FMU (source=\"...fmu\")")
        graph = _ConnectionGraph()
        for system in nodes:
            for connection in system.connections:
                self._add_connection(graph, system, connection)
        self._collect_parameters(root)
        components = [node for node in nodes if not node.is_system]
        system = System()
        for component in components:
            name = SEPARATOR.join(component.path)
            system.add(name, component.fmu.path, self.start_values.get(name, {}),
                       interface=component.fmu.interface)
        for component in components:
            for connector in component.connectors.values():
                for key in [key for key in graph.incoming
                            if key[0] == component.path and component.connector(key[1]) is connector]:
                    self._connect_input(system, graph, component, connector, key)
        _drop_start_values_of_connected_inputs(system)
        return system

    # -- parameters -------------------------------------------------------------------
    def _collect_parameters(self, node: _Node) -> None:
        """Bottom-up: elements first, then this node's bindings (which take precedence).

        Values bound to a system's own parameter connectors come last: a connection from
        such a connector into a parameter sets it over the parameter's own binding.
        """
        if node.is_system:
            for element in node.elements.values():
                self._collect_parameters(element)
        else:
            self.start_values.setdefault(SEPARATOR.join(node.path), {})
        bound = [value for values in node.bindings for value in values]
        last = {id(v) for v in bound if node.is_system and v.name in node.connectors}
        for value in [v for v in bound if id(v) not in last] + [v for v in bound if id(v) in last]:
            if not self._apply(node, value.name, value):
                self.report.ignore(f"parameter {value.name!r} bound to {node.label!r} ({value.describe()}) "
                                   "matches no variable and was ignored")

    def _apply(self, node: _Node, name: str, value: BoundValue) -> bool:
        """Apply a hierarchical parameter ``name`` at ``node``; False if nothing matches."""
        if not node.is_system:
            return self._apply_to_component(node, name, value)
        head, dot, rest = name.partition(".")
        if dot and head in node.elements:
            return self._apply(node.elements[head], rest, value)
        if name in node.connectors:  # a system connector: parameterize what it feeds inside
            if _INSIDE_ROLE.get(node.connectors[name].kind) == "sink":
                return False
            applied = False
            for connection in node.connections:
                inner = _inner_end(node, connection, name)
                if inner is not None:
                    applied |= self._apply(inner[0], inner[1], self._through(node, connection, name, value))
            return applied
        return False

    def _through(self, system: _Node, connection: Element, connector: str, value: BoundValue) -> BoundValue:
        """``value`` of ``system``'s connector as the connection delivers it to its inner end."""
        where = (f"ssd:Connection {connection.get('startElement', '')}.{connection.get('startConnector', '')} "
                 f"-> {connection.get('endElement', '')}.{connection.get('endConnector', '')} of system "
                 f"{system.label!r}")
        if value.unit is None and system.connectors[connector].unit:
            value = replace(value, unit=system.connectors[connector].unit)
        if boolean(connection.get("suppressUnitConversion")):
            value = replace(value, unit=None)
        return value.then(read_transformation(connection, f"{self.report.where}: {where}"), f"through the {where}")

    def _apply_to_component(self, node: _Node, name: str, value: BoundValue) -> bool:
        """Store a value of the component's variable ``name`` (each element of an array); False if none."""
        variable = node.fmu.variables.get(name)
        if variable is None:
            return False
        items = value.value if isinstance(value.value, tuple) else (value.value,)
        names = element_names(name, variable.shape) if variable.shape else [name]
        if len(items) != len(names):
            shape = f"the array of shape {variable.shape}" if variable.shape else "the scalar"
            raise SSPError(f"{self.report.where}: {value.describe()}: {len(items)} values for {shape} "
                           f"{node.label}.{name}: give {len(names)}")
        for element, item in zip(names, items):
            self._apply_scalar(node, element, replace(value, value=item))
        return True

    def _apply_scalar(self, node: _Node, name: str, bound: BoundValue) -> None:
        """Store the value of one scalar (or array element) ``name``: unit converted, transformed, typed."""
        variable = node.fmu.variables[name]
        where = f"{self.report.where}: {bound.describe()}"
        value = bound.value
        try:
            if bound.type_name == "Enumeration":
                value = _enumeration_value(node.fmu, name, bound.transform(value) if bound.transform else value)
            else:
                if bound.unit and storage(variable.type) in FLOATS and variable.unit and bound.unit != variable.unit:
                    factor, offset = conversion(bound.unit, variable.unit, self.units,
                                                fmu_units(node.fmu.description), where=f"{where} -> {name!r}")
                    value = factor * value + offset
                if bound.transform is not None:
                    value = bound.transform(value)
            value = to_fmi(variable.type, value)
        except ValueError as error:
            raise SSPError(f"{where}: cannot set {node.label}.{name} ({variable.type}): {error}") from None
        self.start_values[SEPARATOR.join(node.path)][name] = value

    # -- connections ------------------------------------------------------------------
    def _add_connection(self, graph: _ConnectionGraph, system: _Node, connection: Element) -> None:
        """Check one ssd:Connection of ``system`` and add it to ``graph``, source end first."""
        start, where = self._endpoint(system, connection, "start")
        end, _ = self._endpoint(system, connection, "end")
        if _flows_backwards(system, start, end, where):
            start, end = end, start
        self.report.check_annotations(connection, where.partition(": ")[2])
        graph.add(start, end, connection, where)

    def _endpoint(self, system: _Node, connection: Element, end: str) -> tuple[tuple[_Node, str], str]:
        """((node, connector), where) of one end (``"start"``, ``"end"``) of a connection in ``system``.

        An end with ``startIndices``/``endIndices`` is the element of a component's array
        connector that the indices name (``x[2,1]``).
        """
        element_name = connection.get(f"{end}Element") or ""
        connector_name = connection.get(f"{end}Connector") or ""
        where = (f"{self.report.where}: system {system.label!r}: ssd:Connection "
                 f"{connection.get('startElement', '')}.{connection.get('startConnector', '')} -> "
                 f"{connection.get('endElement', '')}.{connection.get('endConnector', '')}")
        if not element_name:
            target = system
        elif element_name in system.elements:
            target = system.elements[element_name]
        else:
            raise SSPError(f"{where}: connects unknown element {element_name!r}; the elements are "
                           f"{', '.join(system.elements) or 'none'}")
        if connector_name not in target.connectors:
            raise SSPError(f"{where}: {target.label!r} has no connector {connector_name!r}; its "
                           f"connectors are {', '.join(target.connectors) or 'none'}")
        indices = (connection.get(f"{end}Indices") or "").split()
        if indices:
            connector_name = _element_of(target, connector_name, indices, f"{where}: {end}Indices")
        return (target, connector_name), where

    def _connect_input(self, system: System, graph: _ConnectionGraph, component: _Node,
                       connector: _Connector, key: _End) -> None:
        """Connect the component's connector (or one of its elements: ``key``) to the output at the
        start of its chain, if any; a parameter fed by a system connector was set from its value."""
        kind = connector.kind if connector.kind in _OUTSIDE_ROLE else component.fmu.variables[key[1]].causality
        chain = graph.trace(key)
        if chain is None:
            return  # fed only by a system connector: its bound value (if any) was applied
        source_key = chain[0][0]
        source_node = graph.nodes[source_key]
        source = f"{'.'.join(source_node.path)}.{source_key[1]}"
        if kind in _PARAMETER_KINDS:
            raise UnsupportedSSPError(
                f"{graph.incoming[key][0][2]}: feeds the {kind} {key[1]!r} from the FMU variable {source}: "
                "orchestrate sets parameters from bound values before initialization, not from another "
                "FMU; bind its value (ssd:ParameterBinding) or feed it from a system parameter connector")
        variable = source_node.fmu.variables[source_key[1]]
        if variable.causality != "output":
            raise SSPError(f"{chain[0][2]}: its source {source} is an "
                           f"{variable.causality} of the FMU, not an output")
        factor, offset = self._chain_transform(chain, graph.nodes)
        system.connect(f"{SEPARATOR.join(source_node.path)}.{source_key[1]}",
                       f"{SEPARATOR.join(component.path)}.{key[1]}", factor, offset,
                       convert_units=False)  # the chain's conversion is in factor/offset

    def _chain_transform(self, chain: list[tuple[_End, Element, str, _End]],
                         nodes: dict[_End, _Node]) -> tuple[float, float]:
        """The affine map of a connection chain: unit conversions and LinearTransformations composed.

        Raises
        ------
        UnsupportedSSPError
            A mapping transformation (Boolean, Integer, Enumeration) on the way: orchestrate
            applies those to parameter values only.
        """
        factor, offset = 1.0, 0.0
        first = chain[0][0]
        current_unit = nodes[first].unit_of(first[1])
        for start_key, connection, where, end_key in chain:
            end_node = nodes[end_key]
            target_unit = end_node.unit_of(end_key[1]) or current_unit
            a, b = 1.0, 0.0
            if current_unit and target_unit and current_unit != target_unit and \
                    not boolean(connection.get("suppressUnitConversion")):
                tables = [self.units] + [fmu_units(n.fmu.description) for n in
                                         (nodes[start_key], end_node) if not n.is_system]
                a, b = conversion(current_unit, target_unit, *tables, where=where)
            transformation = read_transformation(connection, where)
            if transformation is not None and not isinstance(transformation, LinearTransformation):
                raise UnsupportedSSPError(
                    f"{where}: {transformation.kind} (a mapping transformation) on a connection between "
                    "FMUs is not supported by orchestrate: it applies mapping transformations to "
                    "parameter values (ssm:MappingEntry, connections into parameters)")
            if transformation is not None:
                a, b = transformation.factor * a, transformation.factor * b + transformation.offset
            factor, offset = a * factor, a * offset + b
            current_unit = target_unit
        return factor, offset


def _inner_end(system: _Node, connection: Element, connector: str) -> tuple[_Node, str] | None:
    """(element, connector) at the other end of a connection from ``system``'s own ``connector``
    to one of its elements (written in either direction), or None."""
    ends = [(connection.get("startElement") or "", connection.get("startConnector") or ""),
            (connection.get("endElement") or "", connection.get("endConnector") or "")]
    for (outer, outer_connector), (inner, inner_connector) in (ends, ends[::-1]):
        if not outer and outer_connector == connector and inner in system.elements:
            return system.elements[inner], inner_connector
    return None


def _element_of(node: _Node, connector: str, indices: list[str], where: str) -> str:
    """The name (``x[2,1]``) of the element of array connector ``connector`` that ``indices`` name.

    Raises
    ------
    UnsupportedSSPError
        Indices on a system connector (orchestrate connects elements of components only).
    SSPError
        The connector is no array, or the indices do not fit its shape.
    """
    if node.fmu is None:
        raise UnsupportedSSPError(f"{where}: indices on the system connector {connector!r} are not "
                                  "supported by orchestrate: give them at the component's end")
    shape = node.fmu.variables[connector].shape
    try:
        numbers = [int(index) for index in indices]
    except ValueError:
        numbers = []
    if not shape or len(numbers) != len(shape) or not all(1 <= n <= s for n, s in zip(numbers, shape)):
        raise SSPError(f"{where}={' '.join(indices)!r} do not name an element of {node.label}.{connector} "
                       f"(shape {shape or 'scalar'}; indices count from 1, one per dimension)")
    return f"{connector}[{','.join(map(str, numbers))}]"


def _enumeration_value(fmu: FMUFile, name: str, value: object) -> int:
    """The value of the item ``value`` (a name) of the enumeration of variable ``name``.

    Raises
    ------
    ValueError
        ``value`` names no item of the enumeration (the message lists them).
    """
    variable = next((v for v in fmu.description.modelVariables if v.name == name), None) or \
        next(v for v in fmu.description.modelVariables if v.name == _array_name(name))
    items = getattr(variable.declaredType, "items", None) or []
    for item in items:
        if item.name == value:
            return int(item.value)
    raise ValueError(f"{value!r} is not an item of its enumeration (its items are "
                     f"{', '.join(item.name for item in items)})")


def _role(system: _Node, node: _Node, connector: str) -> str | None:
    """``"source"`` or ``"sink"`` of a connection end inside ``system``; None if undecided.

    A component connector is a source if it is an output (its ``kind``, else its FMU
    variable's causality), a sink if it is an input or a parameter.  A connector of
    ``system`` itself is seen from inside (its inputs are sources), one of a
    subsystem from outside (its outputs are sources).
    """
    kind = node.connector(connector).kind
    if not node.is_system and kind not in _OUTSIDE_ROLE:
        kind = node.fmu.variables[connector].causality
    if node is system:
        return _INSIDE_ROLE.get(kind)
    return _OUTSIDE_ROLE.get(kind)


def _flows_backwards(system: _Node, start: tuple[_Node, str], end: tuple[_Node, str], where: str) -> bool:
    """True if a connection is written from its sink to its source (SSP 1.0 allows both).

    SSP 1.0 gives startElement/endElement no direction: the connectors' kinds decide.

    Raises
    ------
    SSPError
        Both ends are outputs, or both are inputs.
    """
    first, second = _role(system, *start), _role(system, *end)
    if first is not None and first == second:
        kinds = "outputs" if first == "source" else "inputs"
        raise SSPError(f"{where}: connects two {kinds} ({start[1]!r} and {end[1]!r}): a connection "
                       "joins an output to an input")
    return first == "sink" or second == "source"


def _drop_start_values_of_connected_inputs(system: System) -> None:
    """Remove bound start values of inputs that a connection feeds (the connection decides).

    SSP tools often bind a start value to every connector, connected or not; in
    FMI an input's start value is used only while nothing feeds it, so such a
    value is dropped, with one warning listing them.
    """
    dropped = []
    for connection in system.connections:
        instance, variable = split_reference(connection.sink)
        if system.instances[instance].parameters.pop(variable, None) is not None:
            dropped.append(connection.sink)
    if dropped:
        shown = ", ".join(dropped[:5]) + (f" and {len(dropped) - 5} more" if len(dropped) > 5 else "")
        warnings.warn(f"start values bound to connected inputs are not used (the connection feeds "
                      f"them): {shown}", SSPWarning, stacklevel=4)


def load_ssp(path: str | Path, workdir: str | Path | None = None,
             strict: bool = False) -> tuple[System, DefaultExperimentInfo]:
    """Read an SSP 1.0 or 2.0 package into a System and its default experiment.

    Parameters
    ----------
    path : str or Path
        An ``.ssp`` archive, an unpacked package folder, or its ``.ssd`` file (the SSD of
        a folder may refer to files beside the folder with ``..``; an archive's may not).
    workdir : str or Path, optional
        Folder to unpack the archive into (default: a temporary folder removed
        at exit; the System's FMU paths point into it).
    strict : bool
        Refuse anything that would be ignored (unknown annotations, parameters
        that match no variable) instead of warning.

    Returns
    -------
    (System, DefaultExperimentInfo)
        Run it with ``simulate(system, info.experiment)``, or use :func:`load_case`.

    Raises
    ------
    SSPError
        Not a zip, no SystemStructure.ssd, malformed or unsafe XML, unsafe archive
        entries, missing FMUs, unknown elements or connectors.
    UnsupportedSSPError
        A feature orchestrate cannot honour, named in the message.

    Examples
    --------
    >>> system, info = load_ssp("quarter_car_step.ssp")       # doctest: +SKIP
    >>> result = simulate(system, info.experiment)             # doctest: +SKIP
    """
    package, report, reader = open_reader(Path(path), workdir, strict)
    with member_names(package):
        tree, experiment = reader.read()
        system = _SystemBuilder(report, reader.units).build(tree)
    if not system.instances:
        raise SSPError(f"{report.where}: the system has no components")
    return system, replace(experiment, ignored=tuple(report.ignored), versions=tuple(reader.versions),
                           metadata=reader.metadata)


def open_reader(path: Path, workdir: str | Path | None, strict: bool) -> tuple[Package, ImportReport, _DocumentReader]:
    """The package at ``path`` (an archive unpacked first), its report and its SSD's reader."""
    root, ssd = find_ssd(path, workdir)
    archive = not (path.is_dir() or path.suffix.lower() == ".ssd")
    package = Package(root.resolve(), ssd.resolve(), confined=archive,
                       shown_as=path.name if archive else str(root))
    report = ImportReport(ssd.resolve().name, strict, str(path))
    return package, report, _DocumentReader(package, report)


def load_case(path: str | Path, workdir: str | Path | None = None, strict: bool = False) -> Case:
    """Read an SSP 1.0 or 2.0 package into a :class:`~orchestrate.case.Case` named after the file.

    Parameters are those of :func:`load_ssp`; the case's experiment is the one
    the SSP states (unstated values come from the FMUs when it runs).

    Examples
    --------
    >>> result = load_case("quarter_car_step.ssp").run()    # doctest: +SKIP
    """
    system, info = load_ssp(path, workdir, strict)
    return Case(system, info.experiment, name=Path(path).stem)

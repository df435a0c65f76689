"""Import an SSP 1.0 package as a :class:`~orchestrate.structure.System`.

What is read
    ``ssd:Component`` (FMI 2.0 Co-Simulation FMUs inside the package), nested
    ``ssd:System`` elements (flattened: the instance ``wheel`` of the subsystem
    ``axle`` becomes ``axle/wheel``), ``ssd:Connection`` chains through system
    connectors (written in either direction: as SSP 1.0 says, start and end carry
    no direction, the connectors' kinds or their FMU variables' causalities
    decide), ``ssd:ParameterBinding`` (external ``.ssv`` files and inline
    ``ssv:ParameterSet``, with ``prefix``; later bindings win over earlier ones
    and system bindings over those of their elements), ``ssd:Units`` and
    ``ssv:Units``, ``ssd:DefaultExperiment``.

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
    signal dictionaries, parameter mappings, mapping transformations
    (Boolean/Integer/Enumeration), components that are not FMUs (nested SSPs
    or SSDs, Model Exchange), binary values, connections into parameters, and
    annotations whose meaning orchestrate cannot honour (an Ecos scenario).
    Other annotations are ignored with an :class:`SSPWarning` (``strict=True``
    turns that into an error).
"""

from __future__ import annotations

import atexit
import shutil
import tempfile
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from xml.etree.ElementTree import Element

from ..case import Case
from ..errors import FMULoadError, OrchestrateError
from ..experiment import Experiment
from ..fmi_types import ssp_type
from ..fmu import FMUFile
from ..references import SEPARATOR, element_name_problem, split_reference
from ..structure import System
from ..values import to_fmi
from .archive import SSD_NAME, extract_package, resolve_reference
from .errors import SSPError, SSPWarning, UnsupportedSSPError
from .experiment import DefaultExperimentInfo
from .exporter import ANNOTATION_TYPE, OSP_ANNOTATION_TYPE
from .units import Unit, conversion, fmu_units, read_ssc_units
from .xmlutil import boolean, child, children, parse_xml, pretty, q, real

#: Deepest nesting of ssd:System elements read (the top-level system is depth 0).
MAX_SYSTEM_DEPTH = 100
#: Annotation types that change what a simulation does and that orchestrate cannot honour.
UNHONOURED_ANNOTATIONS = {"com.github.ecos-platform.scenario": "an Ecos scenario (timed actions)"}
_TYPES = ("Real", "Integer", "Boolean", "String", "Enumeration", "Binary")
#: Data-flow role of a connector kind seen from outside its element (SSP 1.0, ssd:Connection) ...
_OUTSIDE_ROLE = {"output": "source", "calculatedParameter": "source", "input": "sink", "parameter": "sink"}
#: ... and of a system's own connector seen from inside the system.
_INSIDE_ROLE = {"input": "source", "parameter": "source", "output": "sink", "calculatedParameter": "sink"}
_TRANSFORMATIONS = ("BooleanMappingTransformation", "IntegerMappingTransformation",
                    "EnumerationMappingTransformation")


@dataclass
class _Connector:
    name: str
    kind: str
    type: str | None
    unit: str | None


#: A bound value read from an ssv:ParameterSet: (name, value, unit or None, SSV type name).
_BoundValue = tuple[str, object, "str | None", str]
#: A connection end in the flattened tree: (path of its node, connector name).
_End = tuple[tuple[str, ...], str]


@dataclass
class _Node:
    """A component or a system of the SSD, with its hierarchical path."""

    name: str
    path: tuple[str, ...]
    connectors: dict[str, _Connector]
    bindings: list[tuple[str, list[_BoundValue]]] = field(default_factory=list)
    # component only
    fmu: FMUFile | None = None
    # system only
    elements: dict[str, "_Node"] = field(default_factory=dict)
    connections: list[Element] = field(default_factory=list)

    @property
    def is_system(self) -> bool:
        return self.fmu is None

    @property
    def label(self) -> str:
        return ".".join(self.path) or self.name

    def walk(self) -> Iterator["_Node"]:
        """This node, then every node inside it, depth first in document order."""
        yield self
        for element in self.elements.values():
            yield from element.walk()

    def unit_of(self, connector: str) -> str | None:
        """The connector's declared unit; for a component, else its FMU variable's unit."""
        declared = self.connectors[connector].unit
        if declared or self.is_system:
            return declared
        return self.fmu.variables[connector].unit


class _ImportReport:
    """What an import says about its SSP: what it ignored (warnings) and what it refuses.

    Parameters
    ----------
    where : str
        Name of the SSD, the start of every message.
    strict : bool
        Refuse what would be ignored.
    origin : str
        The file the warnings are attributed to (the package the user named).
    """

    def __init__(self, where: str, strict: bool, origin: str) -> None:
        self.where, self.strict, self.origin = where, strict, origin
        #: The messages of everything ignored, in order.
        self.ignored: list[str] = []

    def ignore(self, message: str) -> None:
        """Warn that something was ignored (UnsupportedSSPError instead if strict)."""
        if self.strict:
            raise UnsupportedSSPError(f"{self.where}: {message} (strict import)")
        self.ignored.append(message)
        # attributed to the SSP file, not to this module (no source line is shown)
        warnings.warn_explicit(f"{self.where}: {message}", SSPWarning, self.origin, 0)

    def check_annotations(self, element: Element, owner: str) -> None:
        """Refuse the unhonoured annotations of ``element`` and ignore the others."""
        annotations = child(element, "ssd", "Annotations")
        if annotations is None:
            return
        for annotation in children(annotations, "ssc", "Annotation"):
            self.unknown_annotation(annotation, owner)

    def unknown_annotation(self, annotation: Element, owner: str) -> None:
        """An annotation nothing reads: refused if it changes the simulation, else ignored."""
        kind = annotation.get("type", "")
        if kind in UNHONOURED_ANNOTATIONS:
            raise UnsupportedSSPError(
                f"{self.where}: {owner}: ssc:Annotation type={kind!r} ({UNHONOURED_ANNOTATIONS[kind]}) "
                "cannot be honoured by orchestrate; remove it or run the SSP in its own tool")
        self.ignore(f"{owner}: ssc:Annotation type={kind!r} is not understood and was ignored")

    def unsupported(self, element: Element, owner: str, what: str) -> None:
        """Refuse ``element``: UnsupportedSSPError naming it, its owner and why."""
        raise UnsupportedSSPError(f"{self.where}: {owner}: {pretty(element.tag)} ({what}) is not "
                                  "supported by orchestrate")


@dataclass(frozen=True)
class _Package:
    """Where an SSD lies: the root folder of its (unpacked) package and the SSD file."""

    root: Path
    ssd: Path

    def resolve(self, source: str, where: str) -> Path:
        """The file a reference of the SSD names, checked to lie inside the package."""
        return resolve_reference(self.root, self.ssd.parent, source, where)


class _DocumentReader:
    """Reads an SSD into a tree of :class:`_Node` and its default experiment.

    Parameters
    ----------
    package : _Package
        The SSD and its package.
    report : _ImportReport
        Where warnings and refusals go.
    """

    def __init__(self, package: _Package, report: _ImportReport) -> None:
        self.package, self.report = package, report
        #: Units of the SSD's ssd:Units, by name.
        self.ssd_units: dict[str, Unit] = {}
        self.parameter_sets = _ParameterSetReader(package, report)

    @property
    def units(self) -> dict[str, Unit]:
        """Units of the SSD and of its parameter sets, by name (the SSD's win)."""
        return {**self.parameter_sets.units, **self.ssd_units}

    def read(self) -> tuple[_Node, DefaultExperimentInfo]:
        """The top-level system and the default experiment of the SSD."""
        where = self.report.where
        document = parse_xml(self.package.ssd.read_bytes(), where)
        if document.tag != q("ssd", "SystemStructureDescription"):
            raise SSPError(f"{where}: the root element is {pretty(document.tag)}, not "
                           "ssd:SystemStructureDescription (SSP 1.0)")
        version = document.get("version")
        if version != "1.0":
            raise UnsupportedSSPError(f"{where}: SSP version {version!r}: orchestrate reads SSP 1.0")
        self.ssd_units = read_ssc_units(child(document, "ssd", "Units"), where)
        # ssd:Enumerations are not read: their names are only needed for ssc:Enumeration connectors
        system_element = child(document, "ssd", "System")
        if system_element is None:
            raise SSPError(f"{where}: has no ssd:System")
        system = self.read_system(system_element, ())
        self.report.check_annotations(document, "ssd:SystemStructureDescription")
        return system, self.read_experiment(document)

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
        kind = element.get("type", "application/x-fmu-sharedlibrary")
        if kind != "application/x-fmu-sharedlibrary":
            self.report.unsupported(element, owner, f"type {kind!r}: only FMUs "
                                    "(application/x-fmu-sharedlibrary) can be components")
        if element.get("implementation", "any") == "ModelExchange":
            self.report.unsupported(element, owner, "implementation='ModelExchange': orchestrate "
                                    "runs Co-Simulation FMUs")
        source = element.get("source")
        if not source:
            raise SSPError(f"{where}: {owner} has no source")
        fmu_path = self.package.resolve(source, f"{where}: {owner}")
        try:
            fmu = FMUFile.open(fmu_path)
        except FMULoadError as error:
            raise SSPError(f"{where}: {owner}: {error}") from None
        node = _Node(name, path, self.read_connectors(element, owner), fmu=fmu)
        for connector in node.connectors.values():
            variable = fmu.variables.get(connector.name)
            if variable is None:
                raise SSPError(f"{where}: {owner}: connector {connector.name!r} is not a variable "
                               f"of {fmu_path.name}; its variables are {', '.join(fmu.variables)}")
            declared = ssp_type(variable.type)  # an Enumeration's value is an Integer
            if connector.type and connector.type not in (variable.type, declared):
                raise SSPError(f"{where}: {owner}: connector {connector.name!r} is declared "
                               f"{connector.type} but the FMU variable is {variable.type}")
        self.report.check_annotations(element, owner)
        node.bindings = self.parameter_sets.read_bindings(element, owner)
        return node


class _ParameterSetReader:
    """Reads the ``ssd:ParameterBindings`` of an element: ssv:ParameterSets, in files or inline.

    Parameters
    ----------
    package : _Package
        The SSD (references are relative to its folder) and its package.
    report : _ImportReport
        Where refusals go.
    """

    def __init__(self, package: _Package, report: _ImportReport) -> None:
        self.package, self.report = package, report
        #: Units of the parameter sets, by name (the first definition read wins).
        self.units: dict[str, Unit] = {}
        #: Names of the ssv:ParameterSets read, in order.
        self.parameter_set_names: list[str] = []

    def read_bindings(self, element: Element, owner: str) -> list[tuple[str, list[_BoundValue]]]:
        """(prefix, values) of each binding of ``element``, in document order."""
        bindings = child(element, "ssd", "ParameterBindings")
        result = []
        for binding in children(bindings, "ssd", "ParameterBinding") if bindings is not None else []:
            where = f"{self.report.where}: {owner} ssd:ParameterBinding"
            kind = binding.get("type", "application/x-ssp-parameter-set")
            if kind != "application/x-ssp-parameter-set":
                self.report.unsupported(binding, owner, f"type {kind!r}: only ssv parameter sets are read")
            mapping = child(binding, "ssd", "ParameterMapping")
            if mapping is not None:
                self.report.unsupported(mapping, owner, "parameter mappings")
            if binding.get("sourceBase", "SSD") != "SSD":
                self.report.unsupported(binding, owner, "sourceBase='component'")
            self.report.check_annotations(binding, f"{owner} ssd:ParameterBinding")
            source = binding.get("source")
            inline = child(binding, "ssd", "ParameterValues")
            if source:
                file = self.package.resolve(source, where)
                parameter_set = parse_xml(file.read_bytes(), str(file.relative_to(self.package.root)))
                file_label = str(file.relative_to(self.package.root))
            elif inline is not None:
                parameter_set = child(inline, "ssv", "ParameterSet")
                file_label = f"{self.report.where} (inline in {owner})"
                if parameter_set is None:
                    raise SSPError(f"{where}: ssd:ParameterValues holds no ssv:ParameterSet")
            else:
                raise SSPError(f"{where}: has neither a source nor inline ssd:ParameterValues")
            result.append((binding.get("prefix", ""), self.read_parameter_set(parameter_set, file_label)))
        return result

    def read_parameter_set(self, element: Element, where: str) -> list[tuple[str, object, str | None, str]]:
        """The values of an ssv:ParameterSet: (name, value, unit, type) each."""
        if element.tag != q("ssv", "ParameterSet"):
            raise SSPError(f"{where}: the root element is {pretty(element.tag)}, not ssv:ParameterSet")
        self.parameter_set_names.append(element.get("name", ""))
        units = read_ssc_units(child(element, "ssv", "Units"), where)
        self.units = {**units, **self.units}
        values = []
        parameters = child(element, "ssv", "Parameters")
        for parameter in children(parameters, "ssv", "Parameter") if parameters is not None else []:
            name = parameter.get("name", "")
            for type_name in _TYPES:
                typed = child(parameter, "ssv", type_name)
                if typed is not None:
                    break
            else:
                raise SSPError(f"{where}: ssv:Parameter {name!r} has no value element (ssv:Real, ...)")
            if type_name == "Binary":
                self.report.unsupported(typed, f"parameter {name!r}", "binary values")
            text = typed.get("value")
            if text is None:
                raise SSPError(f"{where}: ssv:Parameter {name!r}: {pretty(typed.tag)} has no value")
            try:  # an Enumeration is written as the name of its item
                value = text if type_name == "Enumeration" else to_fmi(type_name, text)
            except ValueError as error:
                raise SSPError(f"{where}: ssv:Parameter {name!r}: {text!r} is not a valid "
                               f"{type_name}: {error}") from None
            values.append((name, value, typed.get("unit"), type_name))
        return values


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
    report : _ImportReport
        Where warnings and refusals go.
    units : dict of str to Unit
        Units of the SSD and its parameter sets.
    """

    def __init__(self, report: _ImportReport, units: dict[str, Unit]) -> None:
        self.report, self.units = report, units
        #: Instance name -> start values bound to it.
        self.start_values: dict[str, dict[str, object]] = {}

    def build(self, root: _Node) -> System:
        """The System of the top-level system ``root``."""
        nodes = list(root.walk())
        graph = _ConnectionGraph()
        for system in nodes:
            for connection in system.connections:
                self._add_connection(graph, system, connection)
        self._collect_parameters(root)
        components = [node for node in nodes if not node.is_system]
        system = System()
        for component in components:
            name = SEPARATOR.join(component.path)
            system.add(name, component.fmu.path, self.start_values.get(name, {}))
        for component in components:
            for connector in component.connectors.values():
                self._connect_input(system, graph, component, connector)
        _drop_start_values_of_connected_inputs(system)
        return system

    # -- parameters -------------------------------------------------------------------
    def _collect_parameters(self, node: _Node) -> None:
        """Bottom-up: elements first, then this node's bindings (which take precedence)."""
        if node.is_system:
            for element in node.elements.values():
                self._collect_parameters(element)
        else:
            self.start_values.setdefault(SEPARATOR.join(node.path), {})
        for prefix, values in node.bindings:
            for name, value, unit, type_name in values:
                if not self._apply(node, prefix + name, value, unit, type_name):
                    self.report.ignore(f"parameter {prefix + name!r} bound to {node.label!r} matches "
                                       "no variable and was ignored")

    def _apply(self, node: _Node, name: str, value: object, unit: str | None, type_name: str) -> bool:
        """Apply a hierarchical parameter ``name`` at ``node``; False if nothing matches."""
        if not node.is_system:
            return self._apply_to_component(node, name, value, unit, type_name)
        head, dot, rest = name.partition(".")
        if dot and head in node.elements:
            return self._apply(node.elements[head], rest, value, unit, type_name)
        if name in node.connectors:  # a system connector: parameterize what it feeds inside
            applied = False
            for connection in node.connections:
                if not connection.get("startElement") and connection.get("startConnector") == name:
                    target = node.elements.get(connection.get("endElement", ""))
                    if target is not None:
                        applied |= self._apply(target, connection.get("endConnector", ""), value,
                                               unit, type_name)
            return applied
        return False

    def _apply_to_component(self, node: _Node, name: str, value: object, unit: str | None,
                            type_name: str) -> bool:
        """Store a value of the component's variable ``name``, in its unit; False if none."""
        variable = node.fmu.variables.get(name)
        if variable is None:
            return False
        where = self.report.where
        if type_name == "Enumeration":
            value = _enumeration_value(node.fmu, name, value, where)
        if unit and ssp_type(variable.type) == "Real" and variable.unit and unit != variable.unit:
            factor, offset = conversion(unit, variable.unit, self.units, fmu_units(node.fmu.description),
                                        where=f"{where}: parameter {name!r}")
            value = factor * value + offset
        self.start_values[SEPARATOR.join(node.path)][name] = value
        return True

    # -- connections ------------------------------------------------------------------
    def _add_connection(self, graph: _ConnectionGraph, system: _Node, connection: Element) -> None:
        """Check one ssd:Connection of ``system`` and add it to ``graph``, source end first."""
        for tag in _TRANSFORMATIONS:
            found = child(connection, "ssc", tag)
            if found is not None:
                self.report.unsupported(found, f"system {system.label!r}", "mapping transformations")
        start, where = self._endpoint(system, connection, "start")
        end, _ = self._endpoint(system, connection, "end")
        if _flows_backwards(system, start, end, where):
            start, end = end, start
        self.report.check_annotations(connection, where.partition(": ")[2])
        graph.add(start, end, connection, where)

    def _endpoint(self, system: _Node, connection: Element, end: str) -> tuple[tuple[_Node, str], str]:
        """((node, connector), where) of one end (``"start"``, ``"end"``) of a connection in ``system``."""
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
        return (target, connector_name), where

    def _connect_input(self, system: System, graph: _ConnectionGraph, component: _Node,
                       connector: _Connector) -> None:
        """Connect the component's connector to the output at the start of its chain, if any."""
        key = (component.path, connector.name)
        if key not in graph.incoming:
            return
        if connector.kind in ("parameter", "calculatedParameter"):
            raise UnsupportedSSPError(
                f"{graph.incoming[key][0][2]}: feeds the {connector.kind} {connector.name!r}; "
                "connections into parameters are not supported (bind its value with a "
                "ParameterBinding)")
        chain = graph.trace(key)
        if chain is None:
            return  # fed only by an unconnected system connector: keeps its start value
        source_key = chain[0][0]
        source_node = graph.nodes[source_key]
        variable = source_node.fmu.variables[source_key[1]]
        if variable.causality != "output":
            raise SSPError(f"{chain[0][2]}: its source {'.'.join(source_node.path)}.{source_key[1]} is an "
                           f"{variable.causality} of the FMU, not an output")
        factor, offset = self._chain_transform(chain, graph.nodes)
        system.connect(f"{SEPARATOR.join(source_node.path)}.{source_key[1]}",
                       f"{SEPARATOR.join(component.path)}.{connector.name}", factor, offset,
                       convert_units=False)  # the chain's conversion is in factor/offset

    def _chain_transform(self, chain: list[tuple[_End, Element, str, _End]],
                         nodes: dict[_End, _Node]) -> tuple[float, float]:
        """The affine map of a connection chain: unit conversions and LinearTransformations composed."""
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
            linear = child(connection, "ssc", "LinearTransformation")
            if linear is not None:
                lf = real(linear, "factor", where, 1.0)
                lo = real(linear, "offset", where, 0.0)
                a, b = lf * a, lf * b + lo
            factor, offset = a * factor, a * offset + b
            current_unit = target_unit
        return factor, offset


def _enumeration_value(fmu: FMUFile, name: str, value: object, where: str) -> int:
    variable = next(v for v in fmu.description.modelVariables if v.name == name)
    items = getattr(variable.declaredType, "items", None) or []
    for item in items:
        if item.name == value:
            return int(item.value)
    raise SSPError(f"{where}: parameter {name!r}: {value!r} is not an item of its enumeration")


def _role(system: _Node, node: _Node, connector: str) -> str | None:
    """``"source"`` or ``"sink"`` of a connection end inside ``system``; None if undecided.

    A component connector is a source if it is an output (its ``kind``, else its FMU
    variable's causality), a sink if it is an input or a parameter.  A connector of
    ``system`` itself is seen from inside (its inputs are sources), one of a
    subsystem from outside (its outputs are sources).
    """
    kind = node.connectors[connector].kind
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
    """Read an SSP 1.0 package into a System and its default experiment.

    Parameters
    ----------
    path : str or Path
        An ``.ssp`` archive, an unpacked package folder, or its ``.ssd`` file.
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
    root, ssd = _find_ssd(Path(path), workdir)
    report = _ImportReport(ssd.resolve().name, strict, str(path))
    reader = _DocumentReader(_Package(root.resolve(), ssd.resolve()), report)
    tree, experiment = reader.read()
    system = _SystemBuilder(report, reader.units).build(tree)
    if not system.instances:
        raise SSPError(f"{ssd.name}: the system has no components")
    return system, replace(experiment, ignored=tuple(report.ignored))


def _find_ssd(path: Path, workdir: str | Path | None) -> tuple[Path, Path]:
    """(package root folder, its SSD) of an archive (unpacked first), a folder or an SSD.

    Raises
    ------
    SSPError
        The package has no SystemStructure.ssd at its root (the message lists what it holds).
    """
    if path.is_dir():
        root, ssd = path, path / SSD_NAME
    elif path.suffix.lower() == ".ssd":
        root, ssd = path.parent, path
    else:
        if workdir is None:
            workdir = tempfile.mkdtemp(prefix=f"orchestrate_ssp_{path.stem}_")
            atexit.register(shutil.rmtree, workdir, True)
        root = extract_package(path, Path(workdir))
        ssd = root / SSD_NAME
    if not ssd.is_file():
        listing = sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file())[:10]
        raise SSPError(f"{path}: has no {SSD_NAME} at its root (it holds: "
                       f"{', '.join(listing) or 'nothing'})")
    return root, ssd


def load_case(path: str | Path, workdir: str | Path | None = None, strict: bool = False) -> Case:
    """Read an SSP 1.0 package into a :class:`~orchestrate.case.Case` named after the file.

    Parameters are those of :func:`load_ssp`; the case's experiment is the one
    the SSP states (unstated values come from the FMUs when it runs).

    Examples
    --------
    >>> result = load_case("quarter_car_step.ssp").run()    # doctest: +SKIP
    """
    system, info = load_ssp(path, workdir, strict)
    return Case(system, info.experiment, name=Path(path).stem)

"""Reading an SSD (and the SSDs it nests) into a tree of :class:`~orchestrate.ssp.tree.Node`:
components with their FMUs opened and checked, systems, connectors, bindings, and the
default experiment."""

from __future__ import annotations

from pathlib import Path
from xml.etree.ElementTree import Element

from ..errors import FMULoadError, OrchestrateError
from ..experiment import Experiment
from ..fmi_types import ssp_type, storage
from ..fmu import FMUFile
from ..references import element_name_problem
from .bindings import BindingReader
from .errors import SSPError, UnsupportedSSPError
from .experiment import DefaultExperimentInfo
from .exporter import ANNOTATION_TYPE, IMPLEMENTATION, OSP_ANNOTATION_TYPE
from .metadata import read_metadata
from .package import Package
from .report import ImportReport
from .tree import CONNECTOR_TYPES, FMU_TYPE, MAX_SYSTEM_DEPTH, SSD_TYPE, Connector, Node
from .units import Unit, read_ssc_units
from .versions import check_version
from .xmlutil import child, children, parse_xml, pretty, q, real

#: The SSD components' ``implementation`` attribute: the interface each asks for (None: the FMU's own).
IMPLEMENTATIONS = {"any": None, **{name: interface for interface, name in IMPLEMENTATION.items()}}


class DocumentReader:
    """Reads an SSD into a tree of :class:`Node` and its default experiment.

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

    def read(self) -> tuple[Node, DefaultExperimentInfo]:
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

    def read_connectors(self, element: Element, owner: str) -> dict[str, Connector]:
        """The ``ssd:Connector`` elements of a component or system, by name."""
        result: dict[str, Connector] = {}
        connectors = child(element, "ssd", "Connectors")
        for connector in children(connectors, "ssd", "Connector") if connectors is not None else []:
            name = connector.get("name")
            if not name:
                raise SSPError(f"{self.report.where}: {owner}: an ssd:Connector has no name")
            type_name = unit = None
            for candidate in CONNECTOR_TYPES:
                type_element = child(connector, "ssc", candidate)
                if type_element is not None:
                    type_name, unit = candidate, type_element.get("unit")  # Binary: FMI 3
            if type_name == "Clock" or child(connector, "ssd", "Clock") is not None:
                raise UnsupportedSSPError(f"{self.report.where}: {owner} connector {name!r}: clocks "
                                          "(ssc:Clock, ssd:Clock) are not supported by orchestrate: it "
                                          "runs systems without clocked partitions")
            self.report.check_annotations(connector, f"{owner} connector {name!r}")
            result[name] = Connector(name, connector.get("kind", ""), type_name, unit)
        return result

    def read_system(self, element: Element, path: tuple[str, ...]) -> Node:
        """An ``ssd:System`` and, recursively, its elements."""
        name = element.get("name", "")
        label = ".".join(path) or name
        owner = f"system {label!r}"
        if len(path) > MAX_SYSTEM_DEPTH:
            raise UnsupportedSSPError(
                f"{self.report.where}: systems are nested more than {MAX_SYSTEM_DEPTH} deep "
                f"(at {'/'.join(path[:3])}/.../{path[-1]}); orchestrate reads at most "
                f"{MAX_SYSTEM_DEPTH} levels: move the inner systems' elements up")
        node = Node(name, path, self.read_connectors(element, owner))
        found = child(element, "ssd", "SignalDictionaries")
        if found is not None:
            self.report.unsupported(found, owner, "signal dictionaries")
        self.report.check_annotations(element, owner)
        elements = child(element, "ssd", "Elements")
        for item in list(elements) if elements is not None else []:
            item_name = self._element_name(item, owner, node)
            if item.tag == q("ssd", "System"):
                node.elements[item_name] = self.read_system(item, path + (item_name,))
            elif item.get("type", FMU_TYPE) == SSD_TYPE:
                node.elements[item_name] = self.read_nested_ssd(item, path + (item_name,))
            else:
                node.elements[item_name] = self.read_component(item, path + (item_name,))
        connections = child(element, "ssd", "Connections")
        node.connections = children(connections, "ssd", "Connection") if connections is not None else []
        node.bindings = self.parameter_sets.read_bindings(element, owner)
        return node

    def _element_name(self, item: Element, owner: str, system: Node) -> str:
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

    def read_component(self, element: Element, path: tuple[str, ...]) -> Node:
        """An ``ssd:Component``: its FMU, opened, and its connectors checked against it."""
        where = self.report.where
        name = element.get("name", "")
        owner = f"component {'.'.join(path)!r}"
        kind = element.get("type", FMU_TYPE)
        if kind != FMU_TYPE:
            self.report.unsupported(element, owner, f"type {kind!r}: only FMUs ({FMU_TYPE}) and SSDs "
                                    f"of the package ({SSD_TYPE}) can be components")
        implementation = element.get("implementation", "any")
        if implementation not in IMPLEMENTATIONS:
            self.report.unsupported(element, owner, f"implementation={implementation!r}: orchestrate "
                                    "runs Co-Simulation and Model Exchange FMUs")
        source = element.get("source")
        if not source:  # SSP 2.0: a component still to be supplied
            node = Node(name, path, self.read_connectors(element, owner), placeholder=True)
            node.bindings = self.parameter_sets.read_bindings(element, owner)
            return node
        fmu_path = self.package.resolve(source, f"{where}: {owner}", self.base)
        try:
            fmu = FMUFile.open(fmu_path, IMPLEMENTATIONS.get(implementation))
        except FMULoadError as error:
            raise SSPError(f"{where}: {owner}: {error}") from None
        node = Node(name, path, self.read_connectors(element, owner), fmu=fmu)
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

    def read_nested_ssd(self, element: Element, path: tuple[str, ...]) -> Node:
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

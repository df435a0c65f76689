"""Building the flat :class:`~orchestrate.structure.System` of a tree read from an SSD:
instances named by their path, start values from the bindings of every level, and one
connection with the chain's affine map for each input fed through system connectors."""

from __future__ import annotations

import warnings
from dataclasses import replace
from xml.etree.ElementTree import Element

from ..fmi_types import FLOATS, storage
from ..fmu import FMUFile
from ..references import SEPARATOR, split_reference
from ..structure import System
from ..values import to_fmi
from ..variables import element_names
from .bindings import BoundValue
from .errors import SSPError, SSPWarning, UnsupportedSSPError
from .report import ImportReport
from .transformations import LinearTransformation, read_transformation
from .tree import (
    INSIDE_ROLE,
    OUTSIDE_ROLE,
    PARAMETER_KINDS,
    Connector,
    End,
    Node,
    array_name,
)
from .units import Unit, conversion, fmu_units
from .xmlutil import boolean


class _ConnectionGraph:
    """The connections of every system level as edges between connection ends.

    An end is ``(node path, connector)``; chains through system connectors are
    followed by :meth:`trace`.
    """

    def __init__(self) -> None:
        #: End -> the (start end, ssd:Connection, where) of each connection into it.
        self.incoming: dict[End, list[tuple[End, Element, str]]] = {}
        #: End -> the node it belongs to.
        self.nodes: dict[End, Node] = {}

    def add(self, start: tuple[Node, str], end: tuple[Node, str], connection: Element,
            where: str) -> None:
        """One connection, from its source end ``start`` to its sink end ``end``."""
        start_key, end_key = (start[0].path, start[1]), (end[0].path, end[1])
        self.nodes[start_key], self.nodes[end_key] = start[0], end[0]
        self.incoming.setdefault(end_key, []).append((start_key, connection, where))

    def trace(self, key: End) -> list[tuple[End, Element, str, End]] | None:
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


class SystemBuilder:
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

    def build(self, root: Node) -> System:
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
    def _collect_parameters(self, node: Node) -> None:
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

    def _apply(self, node: Node, name: str, value: BoundValue) -> bool:
        """Apply a hierarchical parameter ``name`` at ``node``; False if nothing matches."""
        if not node.is_system:
            return self._apply_to_component(node, name, value)
        head, dot, rest = name.partition(".")
        if dot and head in node.elements:
            return self._apply(node.elements[head], rest, value)
        if name in node.connectors:  # a system connector: parameterize what it feeds inside
            if INSIDE_ROLE.get(node.connectors[name].kind) == "sink":
                return False
            applied = False
            for connection in node.connections:
                inner = _inner_end(node, connection, name)
                if inner is not None:
                    applied |= self._apply(inner[0], inner[1], self._through(node, connection, name, value))
            return applied
        return False

    def _through(self, system: Node, connection: Element, connector: str, value: BoundValue) -> BoundValue:
        """``value`` of ``system``'s connector as the connection delivers it to its inner end."""
        where = (f"ssd:Connection {connection.get('startElement', '')}.{connection.get('startConnector', '')} "
                 f"-> {connection.get('endElement', '')}.{connection.get('endConnector', '')} of system "
                 f"{system.label!r}")
        if value.unit is None and system.connectors[connector].unit:
            value = replace(value, unit=system.connectors[connector].unit)
        if boolean(connection.get("suppressUnitConversion")):
            value = replace(value, unit=None)
        return value.then(read_transformation(connection, f"{self.report.where}: {where}"), f"through the {where}")

    def _apply_to_component(self, node: Node, name: str, value: BoundValue) -> bool:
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

    def _apply_scalar(self, node: Node, name: str, bound: BoundValue) -> None:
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
    def _add_connection(self, graph: _ConnectionGraph, system: Node, connection: Element) -> None:
        """Check one ssd:Connection of ``system`` and add it to ``graph``, source end first."""
        start, where = self._endpoint(system, connection, "start")
        end, _ = self._endpoint(system, connection, "end")
        if _flows_backwards(system, start, end, where):
            start, end = end, start
        self.report.check_annotations(connection, where.partition(": ")[2])
        graph.add(start, end, connection, where)

    def _endpoint(self, system: Node, connection: Element, end: str) -> tuple[tuple[Node, str], str]:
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

    def _connect_input(self, system: System, graph: _ConnectionGraph, component: Node,
                       connector: Connector, key: End) -> None:
        """Connect the component's connector (or one of its elements: ``key``) to the output at the
        start of its chain, if any; a parameter fed by a system connector was set from its value."""
        kind = connector.kind if connector.kind in OUTSIDE_ROLE else component.fmu.variables[key[1]].causality
        chain = graph.trace(key)
        if chain is None:
            return  # fed only by a system connector: its bound value (if any) was applied
        source_key = chain[0][0]
        source_node = graph.nodes[source_key]
        source = f"{'.'.join(source_node.path)}.{source_key[1]}"
        if kind in PARAMETER_KINDS:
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

    def _chain_transform(self, chain: list[tuple[End, Element, str, End]],
                         nodes: dict[End, Node]) -> tuple[float, float]:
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


def _inner_end(system: Node, connection: Element, connector: str) -> tuple[Node, str] | None:
    """(element, connector) at the other end of a connection from ``system``'s own ``connector``
    to one of its elements (written in either direction), or None."""
    ends = [(connection.get("startElement") or "", connection.get("startConnector") or ""),
            (connection.get("endElement") or "", connection.get("endConnector") or "")]
    for (outer, outer_connector), (inner, inner_connector) in (ends, ends[::-1]):
        if not outer and outer_connector == connector and inner in system.elements:
            return system.elements[inner], inner_connector
    return None


def _element_of(node: Node, connector: str, indices: list[str], where: str) -> str:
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
        next(v for v in fmu.description.modelVariables if v.name == array_name(name))
    items = getattr(variable.declaredType, "items", None) or []
    for item in items:
        if item.name == value:
            return int(item.value)
    raise ValueError(f"{value!r} is not an item of its enumeration (its items are "
                     f"{', '.join(item.name for item in items)})")


def _role(system: Node, node: Node, connector: str) -> str | None:
    """``"source"`` or ``"sink"`` of a connection end inside ``system``; None if undecided.

    A component connector is a source if it is an output (its ``kind``, else its FMU
    variable's causality), a sink if it is an input or a parameter.  A connector of
    ``system`` itself is seen from inside (its inputs are sources), one of a
    subsystem from outside (its outputs are sources).
    """
    kind = node.connector(connector).kind
    if not node.is_system and kind not in OUTSIDE_ROLE:
        kind = node.fmu.variables[connector].causality
    if node is system:
        return INSIDE_ROLE.get(kind)
    return OUTSIDE_ROLE.get(kind)


def _flows_backwards(system: Node, start: tuple[Node, str], end: tuple[Node, str], where: str) -> bool:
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

"""The prepared data flow of a system: one :class:`Port` per instance, in a derived order.

A port holds an instance's prepared input and output channels and the list of
values it takes from other ports.  Channels are keyed by the type of their
variables, except that an FMI 3 ``Float64`` channel is keyed ``Real`` like an FMI 2
``Real``: both are C doubles, checked for NaN, exchanged and recorded alike.  A
connection between two types converts by the rule table of
:mod:`orchestrate.fmi_types`; a conversion that can fail is checked at every exchange.  The instance order puts sources before
sinks (a topological sort of the connection graph, cycles broken by
declaration order); Gauss-Seidel steps in this order.  The parallel masters
exchange values through :class:`orchestrate.exchange.Exchange`.
"""

from __future__ import annotations

import ctypes

import numpy as np
from fmpy.fmi2 import fmi2Real

from .fmi_types import ValueRangeError, rule
from .fmu import WARNING, Channel, Slave
from .variables import element_names

#: Name of the output by which an FMU publishes its next breakpoint.
BREAKPOINT_VARIABLE = "t_next"


class Port:
    """Prepared I/O of one slave.

    Parameters
    ----------
    slave : Slave
        The instance.
    outputs : dict
        Output names to read, by type; recorded names come first in each list.
    inputs : dict
        Input names that are fed by connections, by type.
    real_outputs : ctypes array, optional
        Memory for the Real outputs (``len(outputs["Real"])`` values; default: new).
    """

    def __init__(self, slave: Slave, outputs: dict[str, list[str]], inputs: dict[str, list[str]],
                 real_outputs: ctypes.Array | None = None) -> None:
        self.slave = slave
        self.name = slave.name
        self.outputs = {t: slave.channel(names, t, "get", real_outputs if t == "Real" else None)
                        for t, names in outputs.items() if names}
        self.inputs = {t: slave.channel(names, t, "set") for t, names in inputs.items() if names}
        #: The connections into this port: (source instance, source variable, input).
        self.sources: list[tuple[str, str, str]] = []
        self.feeds: list[tuple] = []
        #: Transformed feeds (sink, i, source, j, factor, offset): sink = factor * source + offset.
        self.scaled_feeds: list[tuple] = []
        #: Checked feeds (sink, i, source, j, fits, connection, rule): copied if ``fits(value)``,
        #: else refused as ``rule`` says (:meth:`orchestrate.fmi_types.Rule.misfit`).
        self.checked_feeds: list[tuple] = []
        #: Inputs fed from a table, which :meth:`pull` also sets (see
        #: :meth:`orchestrate.inputs.FileInputs.attach`).
        self.file_inputs: tuple[str, ...] = ()
        self.breakpoint_index: int | None = None
        real = self.outputs.get("Real")
        if real is not None and BREAKPOINT_VARIABLE in real.names:
            self.breakpoint_index = real.names.index(BREAKPOINT_VARIABLE)
        # The raw calls, prepared once: (function, arguments, channel).
        self._reads = tuple(c.call for c in self.outputs.values() if c.size)
        self._writes = tuple(c.call for c in self.inputs.values() if c.size)

    def locate(self, name: str, direction: str) -> tuple[Channel, int]:
        """The channel and index of variable ``name`` among the outputs or inputs."""
        channels = self.outputs if direction == "get" else self.inputs
        for channel in channels.values():
            if name in channel.names:
                return channel, channel.names.index(name)
        raise KeyError(f"{self.name}.{name} is not prepared for {direction}")

    def pull(self) -> None:
        """Copy the fed values from their sources and set them in the FMU."""
        for sink, i, source, j in self.feeds:
            sink[i] = source[j]
        for sink, i, source, j, factor, offset in self.scaled_feeds:
            sink[i] = factor * source[j] + offset
        for function, arguments, channel in self._writes:
            status = function(*arguments)
            if status > WARNING:
                channel.failed(status)

    def pull_checked(self) -> None:
        """:meth:`pull`, after copying the checked feeds (the port's ``pull`` when it has any).

        Raises
        ------
        ValueRangeError
            A value does not fit its sink's type (naming the connection, the value and the time).
        """
        for sink, i, source, j, fits, connection, conversion in self.checked_feeds:
            value = source[j]
            if not fits(value):
                raise ValueRangeError(f"{connection}: {conversion.misfit(value, self.slave.time)}")
            sink[i] = value
        Port.pull(self)

    def read(self) -> None:
        """Get all prepared outputs from the FMU."""
        for function, arguments, channel in self._reads:
            status = function(*arguments)
            if status > WARNING:
                channel.failed(status)

    def next_breakpoint(self) -> float | None:
        """The breakpoint this instance last published, or None if it publishes none."""
        if self.breakpoint_index is None:
            return None
        return self.outputs["Real"].values[self.breakpoint_index]


def instance_order(names: list[str], edges: list[tuple[str, str]]) -> list[str]:
    """Topological order of instances (sources first); cycles broken by declaration order.

    Parameters
    ----------
    names : list of str
        Instance names in declaration order.
    edges : list of (str, str)
        (source instance, sink instance) of each connection.
    """
    predecessors = {n: set() for n in names}
    for a, b in edges:
        if a != b:
            predecessors[b].add(a)
    order: list[str] = []
    placed: set[str] = set()
    while len(order) < len(names):
        ready = [n for n in names if n not in placed and predecessors[n] <= placed]
        if not ready:  # a cycle: take the first remaining instance in declaration order
            ready = [next(n for n in names if n not in placed)]
        for n in ready[:1]:
            order.append(n)
            placed.add(n)
    return order


class Ports(list):
    """The ports of a system in instance order; ``real_outputs`` is every Real output of all of them.

    ``real_outputs`` is one numpy array over the memory the ports' Real output
    channels read into (port after port), and ``real_output_names`` its
    (instance, variable) entries, so a check of every output is one numpy call.
    """

    real_outputs: np.ndarray
    real_output_names: list[tuple[Port, str]]


def _elementwise(slaves: dict[str, Slave], connection: tuple) -> list[tuple]:
    """A connection of two arrays as the connections of their elements (others as they are)."""
    src, src_var, dst, dst_var, factor, offset = connection
    source = slaves[src].fmu.variables[src_var]
    if not source.shape:
        return [connection]
    return [(src, a, dst, b, factor, offset) for a, b in zip(element_names(src_var, source.shape),
                                                             element_names(dst_var, source.shape))]


def port_key(info) -> str:
    """The key of the channel of a variable (``VariableInfo``) in a port: its type, ``Real`` for a Float64."""
    return "Real" if info.type == "Float64" else info.type


def build_ports(slaves: dict[str, Slave], connections: list[tuple[str, str, str, str]],
                recorded: dict[str, list[str]]) -> Ports:
    """Ports of all slaves, in instance order, with their feeds wired.

    Parameters
    ----------
    slaves : dict
        Slaves by instance name, in declaration order.
    connections : list of tuple
        (source instance, source variable, sink instance, sink variable), optionally
        followed by (factor, offset) of a transformed connection.
    recorded : dict
        Output or input variables to record, by instance.
    """
    connections = [tuple(c) if len(c) == 6 else (*c, 1.0, 0.0) for c in connections]
    connections = [element for c in connections for element in _elementwise(slaves, c)]
    outputs: dict[str, dict[str, list[str]]] = {n: {} for n in slaves}
    inputs: dict[str, dict[str, list[str]]] = {n: {} for n in slaves}

    def add(table: dict[str, list[str]], type_name: str, name: str) -> None:
        names = table.setdefault(type_name, [])
        if name not in names:
            names.append(name)

    for instance, names in recorded.items():
        fmu = slaves[instance].fmu
        for name in names:
            add(outputs[instance], port_key(fmu.variables[name]), name)
    for src, src_var, dst, dst_var, _, _ in connections:
        add(outputs[src], port_key(slaves[src].fmu.variables[src_var]), src_var)
        add(inputs[dst], port_key(slaves[dst].fmu.variables[dst_var]), dst_var)
    for instance, slave in slaves.items():
        if BREAKPOINT_VARIABLE in slave.fmu.variables and \
                slave.fmu.variables[BREAKPOINT_VARIABLE].causality == "output":
            add(outputs[instance], "Real", BREAKPOINT_VARIABLE)
    sizes = [len(outputs[n].get("Real", [])) for n in slaves]
    block = (fmi2Real * sum(sizes))()
    ports, offset = {}, 0
    for (n, slave), size in zip(slaves.items(), sizes):
        memory = (fmi2Real * size).from_buffer(block, offset * ctypes.sizeof(fmi2Real))
        ports[n] = Port(slave, outputs[n], inputs[n], memory)
        offset += size
    for src, src_var, dst, dst_var, factor, offset in connections:
        source, j = ports[src].locate(src_var, "get")
        sink, i = ports[dst].locate(dst_var, "set")
        ports[dst].sources.append((src, src_var, dst_var))
        a, b = slaves[src].fmu.variables[src_var], slaves[dst].fmu.variables[dst_var]
        conversion = rule((a.type, a.fmi_version), (b.type, b.fmi_version), b.enumeration)
        if conversion is not None and not conversion.copies:
            ports[dst].checked_feeds.append((sink.values, i, source.values, j, conversion.check,
                                             f"{src}.{src_var} -> {dst}.{dst_var}", conversion))
        elif factor == 1.0 and offset == 0.0:
            ports[dst].feeds.append((sink.values, i, source.values, j))
        else:  # only transformed connections pay for the arithmetic
            ports[dst].scaled_feeds.append((sink.values, i, source.values, j, factor, offset))
    for port in ports.values():
        if port.checked_feeds:  # only they pay for the checks
            port.pull = port.pull_checked
    order = instance_order(list(slaves), [(c[0], c[2]) for c in connections])
    result = Ports(ports[n] for n in order)
    result.real_outputs = np.ctypeslib.as_array(block) if len(block) else np.zeros(0)
    result.real_output_names = [(ports[n], name) for n in slaves for name in outputs[n].get("Real", [])]
    return result

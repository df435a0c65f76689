"""Declarative system structure: FMU instances, parameters and connections.

A :class:`System` says *what* is coupled; the master algorithms say *how* it is
stepped.  :meth:`System.validate` returns every problem at once, each naming the
instance, the variable and the fix.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from .coupling import instance_order
from .errors import FMULoadError, Problem, ValidationError
from .feedthrough import algebraic_loops, describe
from .fmi_types import FLOATS, describe_refusal, rule, storage
from .fmu import FMUFile
from .interfaces import MODEL_EXCHANGE, unknown_interface
from .references import (UnknownReferenceError, find_instance, find_variable, instance_name_problem,
                         split_reference, unknown_instance)
from .units import UnitError, UnitWarning, conversion
from .values import article, not_settable, settable_names, to_fmi


@dataclass
class InstanceSpec:
    """One FMU instance in a system.

    Parameters
    ----------
    name : str
        Instance name, unique in the system.
    path : Path
        The ``.fmu`` file.
    parameters : dict
        Start values to set before initialization (parameters, inputs), by variable name.
    parameter_set : str, optional
        A named parameter set of the unit (see :func:`orchestrate.parameter_sets.lookup`),
        applied before ``parameters``.
    interface : str, optional
        ``"co_simulation"`` or ``"model_exchange"`` (see :mod:`orchestrate.interfaces`);
        None: Co-Simulation where the FMU has it, else Model Exchange.
    compile : bool
        Compile the FMU's sources when it has no binary for this platform (see
        :mod:`orchestrate.compiling`).
    """

    name: str
    path: Path
    parameters: dict[str, object] = field(default_factory=dict)
    parameter_set: str | None = None
    interface: str | None = None
    compile: bool = False

    def open(self) -> FMUFile:
        """The instance's FMU, with a binary compiled from its sources if :attr:`compile` asks
        for one and it has none for this platform.

        Raises
        ------
        FMULoadError
            The file cannot be used as an FMU, or its sources do not compile.
        """
        fmu = FMUFile.open(self.path, self.interface)
        if self.compile and fmu.binary_problem() and fmu.has_sources:
            from .compiling import compiled_fmu

            fmu = FMUFile.open(compiled_fmu(fmu.path), self.interface)
        return fmu


@dataclass(frozen=True)
class Connection:
    """A connection from an output to an input: ``source -> sink``, both ``"instance.variable"``.

    ``factor`` and ``offset`` make the sink receive ``factor * source + offset``
    (a unit conversion or an SSP LinearTransformation, Real connections only);
    the defaults copy the value unchanged.  A transformed connection states its
    own conversion, so the units of its two ends are not required to agree.

    A plain connection between two different units of one quantity (``mm`` to
    ``m``, ``degC`` to ``K``) is converted with the FMUs' UnitDefinitions (see
    :meth:`System.resolved_connections`) unless ``convert_units`` is False (an
    SSP import has applied its own conversion already).
    """

    source: str
    sink: str
    factor: float = 1.0
    offset: float = 0.0
    convert_units: bool = True

    @property
    def transformed(self) -> bool:
        """True if the sink receives anything but a plain copy of the source."""
        return self.factor != 1.0 or self.offset != 0.0

    def split(self) -> tuple[str, str, str, str]:
        """(source instance, source variable, sink instance, sink variable)."""
        a, b = split_reference(self.source), split_reference(self.sink)
        return a[0], a[1], b[0], b[1]

    def __str__(self) -> str:
        if self.transformed:
            return f"{self.source} -> {self.sink} (x {self.factor:g} + {self.offset:g})"
        return f"{self.source} -> {self.sink}"


class System:
    """A coupled system of FMU instances.

    Examples
    --------
    >>> system = System()
    >>> system.add("road_profile", "fmus/road_profile.fmu")          # doctest: +SKIP
    >>> system.add("quarter_car", "fmus/quarter_car.fmu", parameter_set="report")  # doctest: +SKIP
    >>> system.connect("road_profile.y_S", "quarter_car.y_S")        # doctest: +SKIP
    """

    def __init__(self) -> None:
        self.instances: dict[str, InstanceSpec] = {}
        self.connections: list[Connection] = []

    def add(self, name: str, path: str | Path, parameters: dict[str, object] | None = None,
            parameter_set: str | None = None, interface: str | None = None,
            compile: bool = False) -> "System":
        """Add an FMU instance (returns the system, so calls can be chained).

        ``interface="model_exchange"`` runs an FMU that has both interfaces through Model
        Exchange, integrated by orchestrate (:mod:`orchestrate.model_exchange`); by default an
        instance runs through Co-Simulation where its FMU has it, else through Model Exchange.
        With ``compile=True`` an FMU that ships source code but no binary for this
        platform is compiled (once per FMU content, :mod:`orchestrate.compiling`).

        Raises
        ------
        ValidationError
            The name is taken, or not a usable instance name
            (:func:`~orchestrate.references.instance_name_problem`: empty, with
            ``.``, an empty part between ``/``, or a control character), or
            ``interface`` names no interface.
        """
        problem = instance_name_problem(name)
        if problem is not None:
            raise ValidationError([Problem(repr(name), problem)])
        if name in self.instances:
            raise ValidationError([Problem(name, "an instance of this name exists already: "
                                                 "choose a unique instance name")])
        problem = unknown_interface(interface)
        if problem is not None:
            raise ValidationError([Problem(name, problem)])
        self.instances[name] = InstanceSpec(name, Path(path), dict(parameters or {}), parameter_set, interface,
                                            bool(compile))
        return self

    def connect(self, source: str, sink: str, factor: float = 1.0, offset: float = 0.0,
                convert_units: bool = True) -> "System":
        """Connect output ``source`` (``"instance.variable"``) to input ``sink``.

        The sink receives ``factor * source + offset`` (default: the source's value,
        converted to the sink's unit when the two units differ and ``convert_units``).
        """
        self.connections.append(Connection(source, sink, factor, offset, convert_units))
        return self

    def resolved_connections(self, fmus: dict[str, FMUFile]) -> list[Connection]:
        """The connections with unit conversions made explicit as factor and offset.

        Parameters
        ----------
        fmus : dict
            The opened FMUs by instance (from :meth:`check`).

        Raises
        ------
        ValidationError
            Two units cannot be converted (use :meth:`validate` to see every problem).
        """
        resolved, problems = [], []
        for connection in self.connections:
            try:
                resolved.append(_with_unit_conversion(connection, fmus, warn=False))
            except UnitError as error:
                problems.append(Problem(str(connection), str(error).partition(": ")[2]))
        if problems:
            raise ValidationError(problems)
        return resolved

    def set(self, reference: str, value: object) -> "System":
        """Set a start value, ``reference`` being ``"instance.variable"``."""
        instance, variable = split_reference(reference)
        try:
            find_instance(instance, self.instances)
        except UnknownReferenceError as error:
            raise ValidationError([Problem(reference, str(error))]) from None
        self.instances[instance].parameters[variable] = value
        return self

    # -- validation ------------------------------------------------------------
    def load(self) -> dict[str, FMUFile]:
        """Open every FMU; raise ValidationError listing every file that cannot be used."""
        fmus, problems = {}, []
        for spec in self.instances.values():
            problem = instance_name_problem(spec.name)
            if problem is not None:  # an instance put in the table without System.add
                problems.append(Problem(repr(spec.name), problem))
                continue
            try:
                fmus[spec.name] = spec.open()
            except FMULoadError as error:
                problems.append(Problem(spec.name, str(error)))
        if problems:
            raise ValidationError(problems)
        return fmus

    def validate(self, binaries: bool = True) -> list[Problem]:
        """Every problem of the structure (empty if it can be simulated).

        Parameters
        ----------
        binaries : bool
            Also require each FMU's binary for this platform to load (False to
            check only the structure, e.g. to package FMUs built for other platforms).
        """
        return self._examine(binaries)[0]

    def _examine(self, binaries: bool) -> tuple[list[Problem], dict[str, FMUFile],
                                                 dict[str, dict[str, object]]]:
        """Problems, the FMUs that opened and each instance's start values, in one pass."""
        from .parameter_sets import resolve_parameters

        problems: list[Problem] = []
        fmus: dict[str, FMUFile] = {}
        start_values: dict[str, dict[str, object]] = {}
        if not self.instances:
            problems.append(Problem("system", "has no instances: add FMUs with System.add"))
        for spec in self.instances.values():
            problem = instance_name_problem(spec.name)
            if problem is not None:  # an instance put in the table without System.add
                problems.append(Problem(repr(spec.name), problem))
                continue
            try:
                fmus[spec.name] = spec.open()
            except FMULoadError as error:
                problems.append(Problem(spec.name, str(error)))
                continue
            fmu = fmus[spec.name]
            problems.extend(Problem(spec.name, f"{fmu.path.name}: {text}") for text in cannot_run(fmu))
            unusable = fmu.binary_problem() if binaries else None
            if binaries and not unusable and fmu.interface == MODEL_EXCHANGE:
                from .model_exchange import missing_functions

                unusable = missing_functions(fmu)
            if unusable:
                problems.append(Problem(spec.name, unusable))
            try:
                values = resolve_parameters(fmu, spec.parameter_set, spec.parameters)
            except (KeyError, FMULoadError) as error:
                problems.append(Problem(spec.name, str(error.args[0])))
                values = dict(spec.parameters)
            for name, value in values.items():
                problems.extend(_check_start_value(fmu, spec.name, name, value))
            start_values[spec.name] = dict(values)
        fed: dict[str, Connection] = {}
        for connection in self.connections:
            problems.extend(_check_connection(connection, fmus, self.instances, fed))
        problems.extend(_check_fed_start_values(self.instances, fed))
        return problems, fmus, start_values

    def algebraic_loops(self) -> list[str]:
        """The algebraic loops of the system, named before it runs (they are allowed).

        A loop is a cycle of direct-feedthrough dependencies across connections
        (each FMU's ModelStructure; an output listing none may depend on every
        input).  Each is given as the closed path that a run also reports in
        ``result.info["algebraic_loops"]``, e.g. ``g2.y -> g1.u -> g1.y -> g2.u -> g2.y``
        (how a run treats them: :mod:`orchestrate.exchange`).

        Returns
        -------
        list of str
            Empty when there is none.

        Raises
        ------
        ValidationError
            The system has problems (every one is listed); binaries are not required.
        """
        fmus = self.check(binaries=False).fmus
        connections = [c.split() for c in self.connections]
        order = instance_order(list(self.instances), [(c[0], c[2]) for c in connections])
        # listed by sink in instance order, as the exchange of a run lists them
        connections.sort(key=lambda c: order.index(c[2]))
        variables = {name: fmu.variables for name, fmu in fmus.items()}
        return [describe(loop) for loop in algebraic_loops(variables, connections)]

    def check(self, binaries: bool = True) -> "CheckedSystem":
        """Validate (see :meth:`validate`) and return the system ready to run.

        The FMUs are opened once; the checked system carries them, each
        instance's start values (its parameter set, then its own values) and
        the connections with their unit conversions, for every run that reuses it.

        Raises
        ------
        ValidationError
            The system has problems (every one is listed).
        """
        problems, fmus, start_values = self._examine(binaries)
        if problems:
            raise ValidationError(problems)
        return CheckedSystem(self, fmus, start_values, self.resolved_connections(fmus))


@dataclass(frozen=True)
class CheckedSystem:
    """A system that passed :meth:`System.check`, with what checking it found out.

    Its start values and connections are those of the moment of the check:
    check again after changing the :class:`System`.

    Attributes
    ----------
    system : System
        The system checked.
    fmus : dict of str to FMUFile
        The opened FMU of each instance.
    start_values : dict of str to dict
        Each instance's start values by variable name: its parameter set's,
        then its own (checked against the variable's type and range).
    connections : list of Connection
        The connections, unit conversions made explicit as factor and offset.
    """

    system: System
    fmus: dict[str, FMUFile]
    start_values: dict[str, dict[str, object]]
    connections: list[Connection]

    def with_values(self, values: Mapping[str, object]) -> "CheckedSystem":
        """This system with some start values set, checking only those values.

        It is what :meth:`System.check` gives for a copy of the system with each
        value set by :meth:`System.set`, and raises the same errors, but the FMUs,
        the other start values and the connections are this check's: nothing
        else is opened, resolved or checked again (e.g. for every run of a sweep).

        Parameters
        ----------
        values : mapping of str to object
            ``"instance.variable"`` -> start value.

        Returns
        -------
        CheckedSystem
            Its system is a copy with the values set; this one is not changed.

        Raises
        ------
        ValidationError
            An unknown instance, a variable that is not a settable parameter or
            input, a value of the wrong type, or an input a connection feeds.
        """
        system = System()
        system.instances = {name: dataclasses.replace(spec, parameters=dict(spec.parameters))
                            for name, spec in self.system.instances.items()}
        system.connections = list(self.system.connections)
        changed: dict[str, dict[str, object]] = {}
        for reference, value in values.items():
            system.set(reference, value)
            instance, variable = split_reference(reference)
            changed.setdefault(instance, {})[variable] = value
        start_values = dict(self.start_values)
        problems: list[Problem] = []
        for name in system.instances:  # in the order System.check lists the problems
            if name not in changed:
                continue
            start_values[name] = {**self.start_values[name], **changed[name]}
            for variable, value in start_values[name].items():
                if variable in changed[name]:
                    problems.extend(_check_start_value(self.fmus[name], name, variable, value))
        fed: dict[str, Connection] = {}
        for connection in system.connections:
            fed.setdefault(connection.sink, connection)
        problems.extend(_check_fed_start_values(system.instances, fed))
        if problems:
            raise ValidationError(problems)
        return CheckedSystem(system, self.fmus, start_values, self.connections)


def cannot_run(fmu: FMUFile) -> list[str]:
    """What keeps orchestrate from running ``fmu``, one line each (empty if nothing does).

    For an FMI 3 FMU: what ``fmpy validate`` finds in its modelDescription, and
    the features orchestrate does not run yet (clocks; an FMU with Scheduled Execution
    only is refused when the file is opened).
    """
    lines = [f"modelDescription.xml: {problem}" for problem in fmu.description_problems()]
    clocked = [v.name for v in fmu.description.modelVariables
               if v.type == "Clock" or getattr(v, "clocks", None)]
    if clocked:
        lines.append(f"has clocks or clocked variables ({', '.join(clocked[:5])}"
                     f"{', ...' if len(clocked) > 5 else ''}), which orchestrate does not run yet: "
                     "export the FMU without clocks")
    return lines


def _check_start_value(fmu: FMUFile, instance: str, name: str, value: object) -> list[Problem]:
    where = f"{instance}.{name}"
    try:
        info = find_variable(fmu, name, "parameter", settable_names(fmu.variables.values()))
    except UnknownReferenceError as error:
        return [Problem(where, str(error))]
    refusal = not_settable(info)
    if refusal:
        return [Problem(where, refusal)]
    try:
        to_fmi(info.type, value)
    except ValueError as error:
        return [Problem(where, str(error))]
    return []


def _with_unit_conversion(connection: Connection, fmus: dict[str, FMUFile], warn: bool = True) -> Connection:
    """``connection`` with the conversion between its two ends' units as factor and offset.

    A connection that states its own factor/offset, or whose ends have the same
    unit, is returned unchanged; one end without a unit passes (with a UnitWarning if ``warn``).

    Raises
    ------
    UnitError
        A unit is not defined by its FMU, or the two measure different quantities.
    """
    if connection.transformed or not connection.convert_units:
        return connection
    src_i, src_v, dst_i, dst_v = connection.split()
    a, b = fmus[src_i].variables[src_v], fmus[dst_i].variables[dst_v]
    if a.unit == b.unit:
        return connection
    if not (a.unit and b.unit):
        if not warn:
            return connection
        with_unit, without = (connection.source, connection.sink) if a.unit else \
            (connection.sink, connection.source)
        warnings.warn(f"{connection}: {with_unit} is in {a.unit or b.unit} but {without} declares no "
                      "unit: the value is passed on unconverted", UnitWarning, stacklevel=3)
        return connection
    where = f"{connection}: unit mismatch: {connection.source} is in {a.unit}, {connection.sink} in {b.unit}"
    try:
        factor, offset = conversion(a.unit, b.unit, fmus[src_i].units, fmus[dst_i].units, where=where,
                                    define=f"neither {fmus[src_i].path.name} nor {fmus[dst_i].path.name} "
                                           "defines it in its UnitDefinitions")
    except UnitError as error:
        raise UnitError(f"{error}: connect variables of the same unit or of one quantity, or give "
                        "the connection its own factor and offset") from None
    return dataclasses.replace(connection, factor=factor, offset=offset, convert_units=False)


def _check_fed_start_values(instances: dict[str, InstanceSpec],
                            fed: dict[str, "Connection"]) -> list[Problem]:
    """A start value given for an input that a connection feeds would be overwritten: refuse it."""
    problems = []
    for spec in instances.values():
        for name in spec.parameters:
            connection = fed.get(f"{spec.name}.{name}")
            if connection is not None:
                problems.append(Problem(f"{spec.name}.{name}", f"is fed by the connection "
                                        f"{connection}, so a value set for it is never used: "
                                        "remove the value or the connection"))
    return problems


def _check_connection(connection: Connection, fmus: dict[str, FMUFile],
                      instances: dict[str, InstanceSpec], fed: dict[str, Connection]) -> list[Problem]:
    src_i, src_v, dst_i, dst_v = connection.split()
    where = str(connection)
    problems = []
    ends = []
    for role, inst, var, ref in (("source", src_i, src_v, connection.source),
                                 ("sink", dst_i, dst_v, connection.sink)):
        if not var:
            problems.append(Problem(where, f"{role} {ref!r} must be written 'instance.variable'"))
            continue
        if inst not in instances:
            problems.append(Problem(where, f"{role} {ref!r}: {unknown_instance(inst, instances)}"))
            continue
        if inst not in fmus:
            continue  # its FMU could not be opened: reported already
        try:
            info = find_variable(fmus[inst], var, "output" if role == "source" else "input",
                                 instance=inst)
        except UnknownReferenceError as error:
            problems.append(Problem(where, str(error)))
            continue
        ends.append((role, info, ref))
    for role, info, ref in ends:
        if role == "source" and info.causality != "output":
            problems.append(Problem(where, f"source {ref} is {article(info.causality)}, not an output: "
                                           "connect an output to an input"))
        if role == "sink" and info.causality != "input":
            problems.append(Problem(where, f"sink {ref} is {article(info.causality)}, not an input: "
                                           "connect an output to an input"))
    if len(ends) == 2 and ends[0][1].shape != ends[1][1].shape:
        (_, a, _), (_, b, _) = ends
        problems.append(Problem(where, f"shape mismatch: {connection.source} has shape "
                                       f"{a.shape or 'scalar'}, {connection.sink} {b.shape or 'scalar'}: "
                                       "connect arrays of one shape, or single elements ('x[2,1]')"))
    elif len(ends) == 2:
        (_, a, _), (_, b, _) = ends
        if rule((a.type, a.fmi_version), (b.type, b.fmi_version), b.enumeration) is None:
            problems.append(Problem(where, f"type mismatch: {connection.source} is {a.type}, "
                                           f"{connection.sink} is {b.type}: connect variables "
                                           f"of the same type, or of types that convert: "
                                           f"{describe_refusal((a.type, a.fmi_version), (b.type, b.fmi_version))}"))
        elif connection.transformed:
            if storage(a.type) not in FLOATS or storage(b.type) not in FLOATS:
                problems.append(Problem(where, f"factor and offset apply to Real (Float32, Float64) "
                                               f"connections only; {connection.source} is {a.type}"))
            elif not (math.isfinite(connection.factor) and math.isfinite(connection.offset)):
                problems.append(Problem(where, "factor and offset must be finite numbers"))
        elif connection.convert_units:
            try:
                _with_unit_conversion(connection, fmus)
            except UnitError as error:
                problems.append(Problem(where, str(error).partition(": ")[2]))
    if connection.sink in fed and not any(p.where == where for p in problems):
        problems.append(Problem(where, f"input {connection.sink} is already fed by "
                                       f"{fed[connection.sink].source}: an input takes one connection"))
    fed.setdefault(connection.sink, connection)
    return problems

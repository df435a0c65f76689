"""Export a :class:`~orchestrate.structure.System` as an SSP 1.0 or 2.0 package.

A package is SSP 2.0 when the system needs it (an FMI 3 component, whose types and arrays
SSP 1.0 cannot state, or metadata to carry over), SSP 1.0 otherwise, so that the tools
that read only SSP 1.0 (fmpy, Ecos, libcosim) read it.  SSP 2.0 connectors carry the FMI 3
types (``ssc:Float32``, ``ssc:Int8``, ...) and arrays (``ssc:Dimension``; a connection of
one element names it with ``startIndices``/``endIndices``, counted from 1).  Both carry
the provenance of :mod:`orchestrate.ssp.provenance` (tool, FMUs' SHA-256, the parameter
set behind each value).

The package holds::

    SystemStructure.ssd        components, connectors (typed, with units),
                               connections, units, default experiment
    resources/<fmu>.fmu        every FMU the system uses (once per file)
    resources/<instance>.ssv   the start values of each instance (ssv:ParameterSet)

Values are written fully resolved (a named parameter set, which the FMU ships as
``resources/<set>.ssv``, is expanded into its values), because an SSP binding
cannot point into an FMU.  Reals
are written with ``repr`` so that they read back bit-identical.  The archive is
written atomically and its bytes depend only on the inputs.
"""

from __future__ import annotations

import re
import zipfile
from dataclasses import dataclass
from pathlib import Path
from xml.etree.ElementTree import Element, SubElement, register_namespace

from ssp_values import parameter_set_element, xml_bytes

from ..errors import OrchestrateError
from ..experiment import Experiment
from ..files import atomic_path
from ..fmi_types import ssp_type
from ..fmu import FMUFile
from ..interfaces import CO_SIMULATION, MODEL_EXCHANGE
from ..parameter_sets import resolve_parameters
from ..structure import Connection, InstanceSpec, System
from ..values import to_fmi
from .archive import SSD_NAME
from .errors import SSPError
from .metadata import insert_metadata
from .provenance import PROVENANCE_TYPE, Provenance
from .units import BASE_UNITS, fmu_units
from .versions import VERSIONS
from .xmlutil import NAMESPACES, q

#: Name of the ssv:ParameterSet of every exported binding (``ecos simulate --parameterSet``).
PARAMETER_SET_NAME = "default"
#: ssc:Annotation type of orchestrate's experiment annotation.
ANNOTATION_TYPE = "org.fmu-course.orchestrate"
OSP_ANNOTATION_TYPE = "com.opensimulationplatform"
#: The ``implementation`` of an SSD component that runs through each interface.
IMPLEMENTATION = {CO_SIMULATION: "CoSimulation", MODEL_EXCHANGE: "ModelExchange"}
_ZIP_DATE = (2020, 1, 1, 0, 0, 0)

for _prefix, _uri in NAMESPACES.items():
    register_namespace(_prefix, _uri)


def _number(value: float) -> str:
    return repr(float(value))


def _parameter_set(fmu: FMUFile, values: dict[str, object], version: str) -> Element:
    """The ``ssv:ParameterSet`` of one instance's start values, each checked against its type
    and written as its type in SSP ``version`` (in 1.0 an FMI 3 Float32 is a Real, an Int64
    an Integer; in 2.0 they keep their types; an Enumeration is its item's value)."""
    variables = [fmu.variables[name] for name in values]
    return parameter_set_element(PARAMETER_SET_NAME, (
        (variable.name, _type_name(variable.type, version), to_fmi(variable.type, value), variable.unit)
        for variable, value in zip(variables, values.values())), version=version)


def _type_name(fmi_type: str, version: str) -> str:
    """The ssc/ssv type element of FMI type ``fmi_type`` in SSP ``version``."""
    if version == "1.0" or fmi_type in ("Real", "Integer"):
        return ssp_type(fmi_type)
    return fmi_type


def _resource_names(system: System) -> dict[Path, str]:
    """Archive name of each FMU file: its file name, made unique."""
    names: dict[Path, str] = {}
    taken: set[str] = set()
    for spec in system.instances.values():
        path = Path(spec.path).resolve()
        if path in names:
            continue
        stem, name, k = path.stem, path.name, 1
        while name in taken:
            k += 1
            name = f"{stem}_{k}{path.suffix}"
        taken.add(name)
        names[path] = f"resources/{name}"
    return names


def _safe_name(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]", "_", name)


def export_ssp(system: System, path: str | Path, start_time: float = 0.0,
               stop_time: float | None = None, step_size: float | None = None,
               parameter_values: str = "ssv", algorithm: str | None = None,
               output_interval: float | None = None, name: str | None = None,
               experiment: Experiment | None = None, version: str | None = None,
               metadata: tuple = ()) -> Path:
    """Write ``system`` and its experiment as an SSP 1.0 or 2.0 package; return its path.

    Parameters
    ----------
    system : System
        Instances, parameters and connections (validated first).
    path : str or Path
        The ``.ssp`` file to write (atomically: complete or absent).
    start_time, stop_time : float
        Experiment written to ``ssd:DefaultExperiment`` (stop defaults to the
        FMUs' DefaultExperiment).
    step_size : float, optional
        Communication step, written as annotations (orchestrate's and OSP's
        ``FixedStepAlgorithm baseStepSize``, which SSP 1.0 has no attribute for).
    parameter_values : {"ssv", "inline"}
        ``"ssv"``: one ``resources/<instance>.ssv`` file per instance, referenced
        by its ParameterBinding; ``"inline"``: the ssv:ParameterSet inside the
        binding's ParameterValues.
    algorithm, output_interval : optional
        Recorded in orchestrate's annotation (other tools ignore them).
    name : str, optional
        Name of the SSD and its system (default: the file's stem).
    experiment : Experiment, optional
        The experiment in one value, instead of the five keywords above; its ``tolerance``
        is written in orchestrate's annotation too.
    version : {"1.0", "2.0"}, optional
        The SSP version (default: 2.0 if an FMU is FMI 3 or ``metadata`` is given, else
        1.0; an FMI 3 system written as 1.0 loses its FMI 3 types and array connectors).
    metadata : tuple of Element
        ``ssc:MetaData`` and ``ssc:Signature`` elements to write into the SSD (those an
        import kept: ``info.metadata`` of :func:`~orchestrate.ssp.load_ssp`); SSP 2.0 only.

    Raises
    ------
    ValidationError
        The system has problems.
    SSPError
        Bad experiment values, an unknown ``parameter_values`` mode or version, or
        metadata for an SSP 1.0 package.
    """
    if parameter_values not in ("ssv", "inline"):
        raise SSPError(f"parameter_values must be 'ssv' or 'inline', not {parameter_values!r}")
    if version is not None and version not in VERSIONS:
        raise SSPError(f"version must be one of {', '.join(VERSIONS)}, not {version!r}")
    if version == "1.0" and metadata:
        raise SSPError("SSP 1.0 has no ssc:MetaData or ssc:Signature: export with version='2.0' "
                       "to keep the metadata")
    tolerance = None
    if experiment is not None:
        tolerance = experiment.tolerance
        start_time = 0.0 if experiment.start_time is None else experiment.start_time
        stop_time, step_size = experiment.stop_time, experiment.step_size
        algorithm, output_interval = str(experiment.algorithm), experiment.output_interval
    fmus = system.check(binaries=False).fmus  # a package may carry FMUs for other platforms
    path = Path(path)
    if stop_time is None:
        stop_time = _latest_default_stop(fmus)
    settings = _PackageExperiment(start_time, stop_time, step_size, algorithm, output_interval, tolerance)
    settings.validate()
    if version is None:
        version = "2.0" if metadata or any(f.fmi_version >= 3 for f in fmus.values()) else "1.0"
    writer = _SystemStructureWriter(system, fmus, parameter_values, version)
    files = writer.files(name or path.stem, settings, tuple(metadata))
    _write_archive(path, files)
    return path


def _latest_default_stop(fmus: dict[str, FMUFile]) -> float | None:
    """The latest DefaultExperiment stopTime of the FMUs [time unit]; None if none states one."""
    stops = [f.default_stop for f in fmus.values() if f.default_stop is not None]
    return max(stops) if stops else None


@dataclass(frozen=True)
class _PackageExperiment:
    """What a package's ``ssd:DefaultExperiment`` and its annotations state.

    Attributes
    ----------
    start_time : float
        ``startTime`` [time unit].
    stop_time : float or None
        ``stopTime`` [time unit]; None: not written.
    step_size : float or None
        Communication step [time unit], written as orchestrate's and OSP's annotations.
    algorithm : str or None
        Master algorithm, written in orchestrate's annotation.
    output_interval : float or None
        Recording interval [time unit], written in orchestrate's annotation.
    tolerance : float or None
        Relative tolerance [1] of the FMUs' solvers, written in orchestrate's annotation.
    """

    start_time: float
    stop_time: float | None
    step_size: float | None
    algorithm: str | None
    output_interval: float | None
    tolerance: float | None = None

    def validate(self) -> None:
        """Raise SSPError if a time is not a number or the span or a step is not positive."""
        try:
            Experiment(self.start_time, self.stop_time, self.step_size,
                       output_interval=self.output_interval, tolerance=self.tolerance).validate()
        except OrchestrateError as error:
            raise SSPError(str(error)) from None

    def write(self, root: Element) -> None:
        """Append ``ssd:DefaultExperiment`` (with its annotations) to the SSD ``root``."""
        experiment = SubElement(root, q("ssd", "DefaultExperiment"), startTime=_number(self.start_time))
        if self.stop_time is not None:
            experiment.set("stopTime", _number(self.stop_time))
        if self.step_size is None and not self.algorithm and self.output_interval is None and \
                self.tolerance is None:
            return
        annotations = SubElement(experiment, q("ssd", "Annotations"))
        if self.step_size is not None:
            osp = SubElement(annotations, q("ssc", "Annotation"), type=OSP_ANNOTATION_TYPE)
            SubElement(SubElement(osp, q("osp", "Algorithm")), q("osp", "FixedStepAlgorithm"),
                       baseStepSize=_number(self.step_size))
        ours = SubElement(annotations, q("ssc", "Annotation"), type=ANNOTATION_TYPE)
        settings = SubElement(ours, q("orc", "Experiment"))
        if self.step_size is not None:
            settings.set("stepSize", _number(self.step_size))
        if self.algorithm:
            settings.set("algorithm", str(self.algorithm))
        if self.output_interval is not None:
            settings.set("outputInterval", _number(self.output_interval))
        if self.tolerance is not None:
            settings.set("tolerance", _number(self.tolerance))


class _SystemStructureWriter:
    """The SSD of one system and the package files it refers to, written section by section.

    Parameters
    ----------
    system : System
        The system to write (already checked).
    fmus : dict of str to FMUFile
        Instance name -> its opened FMU (from :meth:`System.check`).
    parameter_values : {"ssv", "inline"}
        Where the start values go (see :func:`export_ssp`).
    version : {"1.0", "2.0"}
        The SSP version written.
    """

    def __init__(self, system: System, fmus: dict[str, FMUFile], parameter_values: str,
                 version: str = "1.0") -> None:
        self.system, self.fmus, self.parameter_values = system, fmus, parameter_values
        self.version = version
        self.provenance = Provenance()
        self.resources = _resource_names(system)
        #: Archive name -> content: bytes, or the Path of a file to copy (an FMU).
        self.package: dict[str, bytes | Path] = {}
        #: Unit name -> its definition in the FMU that first uses it (None: it has none).
        self.units_used: dict[str, object] = {}

    def files(self, name: str, experiment: _PackageExperiment,
              metadata: tuple[Element, ...] = ()) -> dict[str, bytes | Path]:
        """Every file of the package, the SSD first: archive name -> bytes or a file to copy."""
        root = Element(q("ssd", "SystemStructureDescription"), version=self.version, name=name,
                       generationTool="orchestrate (fmu-course)")
        ssd_system = SubElement(root, q("ssd", "System"), name=name)
        elements = SubElement(ssd_system, q("ssd", "Elements"))
        for spec in self.system.instances.values():
            self._component(elements, spec)
        if self.system.connections:
            _write_connections(SubElement(ssd_system, q("ssd", "Connections")), self.system.connections,
                               self.fmus if self.version == "2.0" else None)
        if self.units_used:
            _write_units(SubElement(root, q("ssd", "Units")), self.units_used)
        experiment.write(root)
        if self.version == "2.0":
            kept = [item for item in metadata if item.get("type") != PROVENANCE_TYPE]  # replaced
            insert_metadata(root, (self.provenance.metadata(), *kept))
        else:
            SubElement(root, q("ssd", "Annotations")).append(self.provenance.annotation())
        return {SSD_NAME: xml_bytes(root), **self.package}

    def _component(self, elements: Element, spec: InstanceSpec) -> None:
        """``ssd:Component`` of one instance: its FMU, connectors and parameter bindings."""
        fmu = self.fmus[spec.name]
        source = self.resources[Path(spec.path).resolve()]
        if source not in self.package:
            self.provenance.resource(source, Path(spec.path))
        self.package[source] = Path(spec.path)
        component = SubElement(elements, q("ssd", "Component"), name=spec.name, source=source,
                               type="application/x-fmu-sharedlibrary",
                               implementation=IMPLEMENTATION[fmu.interface])
        definitions = fmu_units(fmu.description)
        self._connectors(SubElement(component, q("ssd", "Connectors")), fmu, definitions)
        values = resolve_parameters(fmu, spec.parameter_set, spec.parameters)
        from_set = set(resolve_parameters(fmu, spec.parameter_set, {})) - set(spec.parameters)
        values_source = f"resources/{_safe_name(spec.name)}.ssv" if values and self.parameter_values == "ssv" else None
        self.provenance.instance(spec.name, values_source, spec.parameter_set, from_set, list(values))
        if values:
            self._bindings(SubElement(component, q("ssd", "ParameterBindings")), spec, fmu, values)
            for value_name in values:
                variable = fmu.variables[value_name]
                if variable.unit and ssp_type(variable.type) == "Real":
                    self.units_used.setdefault(variable.unit, definitions.get(variable.unit))

    def _connectors(self, connectors: Element, fmu: FMUFile, definitions: dict[str, object]) -> None:
        """One typed ``ssd:Connector`` per input, output and parameter of ``fmu``.

        SSP 1.0 has no arrays: an FMI 3 array's elements are its connectors there; SSP 2.0
        writes the array as one connector with its ``ssc:Dimension``s (and structural
        parameters as connectors of that kind).
        """
        kinds = ("input", "output", "parameter") + (("structuralParameter",) if self.version == "2.0" else ())
        for variable in fmu.variables.values():
            if variable.causality not in kinds or (variable.array if self.version == "2.0" else variable.shape):
                continue
            connector = SubElement(connectors, q("ssd", "Connector"), name=variable.name,
                                   kind=variable.causality)
            if variable.description:
                connector.set("description", variable.description)
            type_name = _type_name(variable.type, self.version)
            type_element = SubElement(connector, q("ssc", type_name))
            if type_name == "Enumeration":
                type_element.set("name", _enumeration_type(fmu, variable.name))
            if ssp_type(variable.type) == "Real" and variable.unit:
                type_element.set("unit", variable.unit)
                self.units_used.setdefault(variable.unit, definitions.get(variable.unit))
            for size in variable.shape:
                SubElement(connector, q("ssc", "Dimension"), size=str(size))

    def _bindings(self, bindings: Element, spec: InstanceSpec, fmu: FMUFile,
                  values: dict[str, object]) -> None:
        """The instance's start values: a ``.ssv`` file it refers to, or inline."""
        parameter_set = _parameter_set(fmu, values, self.version)
        if self.parameter_values == "ssv":
            ssv_name = f"resources/{_safe_name(spec.name)}.ssv"
            self.package[ssv_name] = xml_bytes(parameter_set)
            SubElement(bindings, q("ssd", "ParameterBinding"), source=ssv_name)
        else:
            binding = SubElement(bindings, q("ssd", "ParameterBinding"))
            SubElement(binding, q("ssd", "ParameterValues")).append(parameter_set)


def _enumeration_type(fmu: FMUFile, name: str) -> str:
    """The name of the enumeration type of variable ``name`` (its declaredType)."""
    variable = next(v for v in fmu.description.modelVariables if v.name == name)
    return getattr(variable.declaredType, "name", "") or name


def _write_connections(connections: Element, system_connections: list[Connection],
                       fmus: dict[str, FMUFile] | None = None) -> None:
    """One ``ssd:Connection`` each, with its LinearTransformation if it scales or shifts.

    With ``fmus`` (SSP 2.0), an end that is an array element (``x[2]``) is written as its
    array connector and the element's indices (``startIndices``/``endIndices``).
    """
    for connection in system_connections:
        src, src_var, dst, dst_var = connection.split()
        ends = {}
        for end, instance, variable in (("start", src, src_var), ("end", dst, dst_var)):
            info = fmus[instance].variables[variable] if fmus else None
            if info is not None and info.array:
                ends[f"{end}Connector"] = info.array
                ends[f"{end}Indices"] = variable[len(info.array) + 1:-1].replace(",", " ")
            else:
                ends[f"{end}Connector"] = variable
        element = SubElement(connections, q("ssd", "Connection"), startElement=src,
                             startConnector=ends["startConnector"], endElement=dst,
                             endConnector=ends["endConnector"])
        for key in ("startIndices", "endIndices"):
            if key in ends:
                element.set(key, ends[key])
        if connection.transformed or not connection.convert_units:
            # the factor states the whole conversion: no unit conversion on top of it
            element.set("suppressUnitConversion", "true")
        if connection.transformed:
            SubElement(element, q("ssc", "LinearTransformation"),
                       factor=_number(connection.factor), offset=_number(connection.offset))


def _write_units(units: Element, units_used: dict[str, object]) -> None:
    """One ``ssc:Unit`` per unit used, by name, with its SI base-unit exponents.

    Raises
    ------
    SSPError
        A unit is used but no FMU defines it.
    """
    for unit_name in sorted(units_used):
        unit = units_used[unit_name]
        element = SubElement(units, q("ssc", "Unit"), name=unit_name)
        base = SubElement(element, q("ssc", "BaseUnit"))
        if unit is None:
            raise SSPError(f"unit {unit_name!r} is used but its FMU has no UnitDefinition for it")
        for base_name, exponent in zip(BASE_UNITS, unit.exponents):
            if exponent:
                base.set(base_name, str(exponent))
        if unit.factor != 1.0:
            base.set("factor", _number(unit.factor))
        if unit.offset != 0.0:
            base.set("offset", _number(unit.offset))


def _write_archive(path: Path, files: dict[str, bytes | Path]) -> None:
    """Zip ``files`` into ``path`` atomically, with fixed dates so that the bytes repeat.

    Raises
    ------
    OrchestrateError
        The file cannot be written (nothing is left behind).
    """
    try:
        with atomic_path(path) as tmp:
            with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as package:
                for entry, content in files.items():
                    info = zipfile.ZipInfo(entry, date_time=_ZIP_DATE)
                    info.compress_type = zipfile.ZIP_DEFLATED
                    info.external_attr = 0o644 << 16
                    data = content.read_bytes() if isinstance(content, Path) else content
                    package.writestr(info, data)
    except OSError as error:
        raise OrchestrateError(f"cannot write the SSP {path}: {error}") from None

"""Export a :class:`~orchestrate.structure.System` as an SSP 1.0 package.

The package holds::

    SystemStructure.ssd        components, connectors (typed, with units),
                               connections, units, default experiment
    resources/<fmu>.fmu        every FMU the system uses (once per file)
    resources/<instance>.ssv   the start values of each instance (ssv:ParameterSet)

Values are written fully resolved (a named parameter set of orchestrate's units
is expanded into its values), because other tools do not know the sets.  Reals
are written with ``repr`` so that they read back bit-identical.  The archive is
written atomically and its bytes depend only on the inputs.
"""

from __future__ import annotations

import re
import zipfile
from pathlib import Path
from xml.etree.ElementTree import Element, SubElement, register_namespace, tostring

from ..errors import OrchestrateError
from ..experiment import Experiment
from ..files import atomic_path
from ..fmu import FMUFile
from ..parameter_sets import resolve_parameters
from ..structure import System
from ..values import to_text
from .archive import SSD_NAME
from .errors import SSPError
from .units import BASE_UNITS, fmu_units
from .xmlutil import NAMESPACES, q

#: Name of the ssv:ParameterSet of every exported binding (``ecos simulate --parameterSet``).
PARAMETER_SET_NAME = "default"
#: ssc:Annotation type of orchestrate's experiment annotation.
ANNOTATION_TYPE = "org.fmu-course.orchestrate"
OSP_ANNOTATION_TYPE = "com.opensimulationplatform"
_ZIP_DATE = (2020, 1, 1, 0, 0, 0)

for _prefix, _uri in NAMESPACES.items():
    register_namespace(_prefix, _uri)


def _number(value: float) -> str:
    return repr(float(value))


def _ssv_value(parameter: Element, type_name: str, value: object, unit: str | None) -> None:
    ssv_type = "Integer" if type_name == "Enumeration" else type_name  # an item's value
    element = SubElement(parameter, q("ssv", ssv_type), value=to_text(type_name, value))
    if unit:
        element.set("unit", unit)


def _parameter_set(fmu: FMUFile, values: dict[str, object]) -> Element:
    root = Element(q("ssv", "ParameterSet"), version="1.0", name=PARAMETER_SET_NAME)
    parameters = SubElement(root, q("ssv", "Parameters"))
    for name, value in values.items():
        info = fmu.variables[name]
        parameter = SubElement(parameters, q("ssv", "Parameter"), name=name)
        _ssv_value(parameter, info.type, value, info.unit if info.type == "Real" else None)
    return root


def _xml(element: Element) -> bytes:
    _indent(element)
    return b'<?xml version="1.0" encoding="UTF-8"?>\n' + tostring(element, encoding="utf-8") + b"\n"


def _indent(element: Element, level: int = 0) -> None:
    pad = "\n" + "  " * (level + 1)
    if len(element):
        element.text = pad
        for item in element:
            _indent(item, level + 1)
            item.tail = pad
        element[-1].tail = "\n" + "  " * level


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
               experiment: Experiment | None = None) -> Path:
    """Write ``system`` and its experiment as an SSP 1.0 package; return its path.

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
        The experiment in one value, instead of the five keywords above.

    Raises
    ------
    ValidationError
        The system has problems.
    SSPError
        Bad experiment values or an unknown ``parameter_values`` mode.
    """
    if parameter_values not in ("ssv", "inline"):
        raise SSPError(f"parameter_values must be 'ssv' or 'inline', not {parameter_values!r}")
    if experiment is not None:
        start_time = 0.0 if experiment.start_time is None else experiment.start_time
        stop_time, step_size = experiment.stop_time, experiment.step_size
        algorithm, output_interval = str(experiment.algorithm), experiment.output_interval
    fmus = system.check(binaries=False)  # a package may carry FMUs for other platforms
    path = Path(path)
    name = name or path.stem
    if stop_time is None:
        stops = [f.default_stop for f in fmus.values() if f.default_stop is not None]
        stop_time = max(stops) if stops else None
    try:
        Experiment(start_time, stop_time, step_size, output_interval=output_interval).validate()
    except OrchestrateError as error:
        raise SSPError(str(error)) from None

    resources = _resource_names(system)
    files: dict[str, bytes | Path] = {}
    root = Element(q("ssd", "SystemStructureDescription"), version="1.0", name=name,
                   generationTool="orchestrate (fmu-course)")
    ssd_system = SubElement(root, q("ssd", "System"), name=name)
    elements = SubElement(ssd_system, q("ssd", "Elements"))
    units_used: dict[str, object] = {}
    for spec in system.instances.values():
        fmu = fmus[spec.name]
        source = resources[Path(spec.path).resolve()]
        files[source] = Path(spec.path)
        component = SubElement(elements, q("ssd", "Component"), name=spec.name, source=source,
                               type="application/x-fmu-sharedlibrary",
                               implementation="CoSimulation")
        connectors = SubElement(component, q("ssd", "Connectors"))
        definitions = fmu_units(fmu.description)
        for variable in fmu.variables.values():
            if variable.causality not in ("input", "output", "parameter"):
                continue
            connector = SubElement(connectors, q("ssd", "Connector"), name=variable.name,
                                   kind=variable.causality)
            if variable.description:
                connector.set("description", variable.description)
            type_name = "Integer" if variable.type == "Enumeration" else variable.type
            type_element = SubElement(connector, q("ssc", type_name))
            if variable.type == "Real" and variable.unit:
                type_element.set("unit", variable.unit)
                units_used.setdefault(variable.unit, definitions.get(variable.unit))
        values = resolve_parameters(fmu, spec.parameter_set, spec.parameters)
        if values:
            bindings = SubElement(component, q("ssd", "ParameterBindings"))
            parameter_set = _parameter_set(fmu, values)
            if parameter_values == "ssv":
                ssv_name = f"resources/{_safe_name(spec.name)}.ssv"
                files[ssv_name] = _xml(parameter_set)
                SubElement(bindings, q("ssd", "ParameterBinding"), source=ssv_name)
            else:
                binding = SubElement(bindings, q("ssd", "ParameterBinding"))
                SubElement(binding, q("ssd", "ParameterValues")).append(parameter_set)
            for value_name in values:
                unit = fmu.variables[value_name].unit
                if unit and fmu.variables[value_name].type == "Real":
                    units_used.setdefault(unit, definitions.get(unit))
    if system.connections:
        connections = SubElement(ssd_system, q("ssd", "Connections"))
        for connection in system.connections:
            src, src_var, dst, dst_var = connection.split()
            element = SubElement(connections, q("ssd", "Connection"), startElement=src,
                                 startConnector=src_var, endElement=dst, endConnector=dst_var)
            if connection.transformed or not connection.convert_units:
                # the factor states the whole conversion: no unit conversion on top of it
                element.set("suppressUnitConversion", "true")
            if connection.transformed:
                SubElement(element, q("ssc", "LinearTransformation"),
                           factor=_number(connection.factor), offset=_number(connection.offset))
    if units_used:
        units = SubElement(root, q("ssd", "Units"))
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
    experiment = SubElement(root, q("ssd", "DefaultExperiment"), startTime=_number(start_time))
    if stop_time is not None:
        experiment.set("stopTime", _number(stop_time))
    if step_size is not None or algorithm or output_interval is not None:
        annotations = SubElement(experiment, q("ssd", "Annotations"))
        if step_size is not None:
            osp = SubElement(annotations, q("ssc", "Annotation"), type=OSP_ANNOTATION_TYPE)
            SubElement(SubElement(osp, q("osp", "Algorithm")), q("osp", "FixedStepAlgorithm"),
                       baseStepSize=_number(step_size))
        ours = SubElement(annotations, q("ssc", "Annotation"), type=ANNOTATION_TYPE)
        settings = SubElement(ours, q("orc", "Experiment"))
        if step_size is not None:
            settings.set("stepSize", _number(step_size))
        if algorithm:
            settings.set("algorithm", str(algorithm))
        if output_interval is not None:
            settings.set("outputInterval", _number(output_interval))
    files = {SSD_NAME: _xml(root), **files}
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
    return path

"""The FMI 3.0 Co-Simulation build of a unit, made from its FMI 2.0 build.

An FMI 3 unit holds what its FMI 2 unit holds (the runtime under ``resources/``,
the pythonfmu binary and the documentation) with an FMI 3 model description
written from the same :class:`~fmus.runtime.spec.UnitSpec` and, as its Linux
binary ``binaries/x86_64-linux/<id>.so``, the unit's front end with the FMI 3
interface compiled in (``fmus/frontend/fmi3_frontend.c``): one runtime, one
declaration, one set of corrections of pythonfmu for both FMI versions.

The FMI 3 build needs the front end, so it is made only where the front end is
built (Linux with a C compiler); it runs on Linux x86-64.
"""

from __future__ import annotations

import shutil
import tempfile
import zipfile
from pathlib import Path
from xml.etree import ElementTree
from xml.etree.ElementTree import Element, SubElement

from . import FMI3_FOLDER, frontend
from .runtime.fmi_slave import (VERSION, add_default_experiment, add_log_categories, add_unit_definitions,
                                build_guid, format_value)
from .runtime.spec import BOOLEAN, INTEGER, REAL, STRING, UnitSpec, Variable

#: The platform folder of the FMI 3 binary (FMI 3.0, section 2.5.1.1).
PLATFORM_DIR = "binaries/x86_64-linux"
#: FMI 3 element of each variable type of a unit.
TYPE_ELEMENTS = {REAL: "Float64", INTEGER: "Int32", BOOLEAN: "Boolean", STRING: "String"}
#: One letter per type and causality in the front end's tables (``unit3.h``).
_TYPE_CODES = {REAL: "R", INTEGER: "I", BOOLEAN: "B", STRING: "S"}
_CAUSALITY_CODES = {"parameter": "p", "input": "i", "output": "o", "independent": "t"}


def target(out_dir: Path, name: str) -> Path:
    """Where the FMI 3 build of unit ``name`` goes, beside the FMI 2 builds in ``out_dir``."""
    return Path(out_dir) / FMI3_FOLDER / f"{name}.fmu"


def model_description(spec: UnitSpec, build_id: str, log_categories: dict[str, str]) -> Element:
    """The FMI 3.0 ``modelDescription.xml`` of a unit, as an XML element tree.

    Parameters
    ----------
    spec : UnitSpec
        The unit's declaration: variables, units, DefaultExperiment, events.
    build_id : str
        The runtime package the FMU embeds (its instantiation token is the FMI 2 GUID).
    log_categories : dict
        Log category name -> description.
    """
    root = Element("fmiModelDescription", {
        "fmiVersion": "3.0",
        "modelName": spec.name,
        "instantiationToken": build_guid(build_id),
        "description": spec.description,
        "generationTool": f"fmu-course build_fmus.py {VERSION} (pythonfmu, FMI 3 front end)",
        "version": VERSION,
        "license": "MIT",
        "variableNamingConvention": "flat",
    })
    SubElement(root, "CoSimulation", {
        "modelIdentifier": spec.name,
        "needsExecutionTool": "true",
        "canBeInstantiatedOnlyOncePerProcess": "false",
        "canGetAndSetFMUState": "true",
        "canSerializeFMUState": "true",
        "providesDirectionalDerivatives": "false",
        "providesAdjointDerivatives": "false",
        "canHandleVariableCommunicationStepSize": "true",
        "maxOutputDerivativeOrder": "0",
        "providesIntermediateUpdate": "false",
        "mightReturnEarlyFromDoStep": "true" if spec.returns_early else "false",
        "canReturnEarlyAfterIntermediateUpdate": "false",
        "hasEventMode": "true" if spec.has_events else "false",
        "providesEvaluateDiscreteStates": "false",
    })
    add_unit_definitions(root, spec)
    add_log_categories(root, log_categories)
    add_default_experiment(root, spec)
    variables = SubElement(root, "ModelVariables")
    for vr, v in enumerate(spec.variables):
        variables.append(_variable(v, vr))
    structure = SubElement(root, "ModelStructure")
    index = {v.name: vr for vr, v in enumerate(spec.variables)}
    outputs = [v for v in spec.variables if v.causality == "output"]
    for v in outputs:
        deps = [str(index[name]) for name in v.depends_on]
        SubElement(structure, "Output", {"valueReference": str(index[v.name]), "dependencies": " ".join(deps),
                                         "dependenciesKind": " ".join("dependent" for _ in deps)})
    for v in outputs:
        SubElement(structure, "InitialUnknown", {"valueReference": str(index[v.name])})
    return root


def _variable(v: Variable, vr: int) -> Element:
    attributes = {"name": v.name, "valueReference": str(vr), "description": v.description,
                  "causality": v.causality, "variability": v.fmi_variability}
    if v.causality == "parameter":
        attributes["initial"] = "exact"
    elif v.causality == "output":
        attributes["initial"] = "calculated"
    if v.unit:
        attributes["unit"] = v.unit
    if v.type in (REAL, INTEGER):
        if v.minimum is not None and not v.exclusive_minimum:
            attributes["min"] = format_value(v.minimum, v.type)
        if v.maximum is not None:
            attributes["max"] = format_value(v.maximum, v.type)
    node = Element(TYPE_ELEMENTS[v.type], attributes)
    if v.settable:
        if v.type == STRING:
            SubElement(node, "Start", {"value": format_value(v.start, v.type)})
        else:
            node.set("start", format_value(v.start, v.type))
    return node


def unit_header(spec: UnitSpec) -> str:
    """The C header ``unit3.h`` of the FMI 3 interface: the unit's variables and events."""
    def c_string(text: str) -> str:
        return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'

    index = {v.name: vr for vr, v in enumerate(spec.variables)}
    time = next(vr for vr, v in enumerate(spec.variables) if v.causality == "independent")
    names = ", ".join(c_string(v.name) for v in spec.variables)
    return "\n".join([
        "/* Generated by fmus/fmi3.py from the unit's UnitSpec: do not edit. */",
        f"#define UNIT_NAME {c_string(spec.name)}",
        f"#define VARIABLE_COUNT {len(spec.variables)}",
        f"#define TIME_VR {time}",
        f"#define EVENT_TIME_VR {index[spec.event_time] if spec.event_time else -1}",
        f"#define HAS_EVENT_MODE {int(spec.has_events)}",
        f"#define RETURNS_EARLY {int(spec.returns_early)}",
        f"static const char *const VARIABLE_NAME[] = {{{names}}};",
        f"static const char VARIABLE_TYPE[] = {c_string(''.join(_TYPE_CODES[v.type] for v in spec.variables))};",
        "static const char VARIABLE_CAUSALITY[] = "
        f"{c_string(''.join(_CAUSALITY_CODES[v.causality] for v in spec.variables))};",
        "",
    ])


def log_categories(fmu2: Path) -> dict[str, str]:
    """The log categories an FMI 2 build declares (pythonfmu's), by name."""
    with zipfile.ZipFile(fmu2) as archive:
        root = ElementTree.fromstring(archive.read("modelDescription.xml"))
    return {c.get("name"): c.get("description", "") for c in root.iter("Category")}


def build_fmi3(fmu2: Path, target: Path, spec: UnitSpec, build_id: str) -> Path:
    """Write the FMI 3 build of the unit whose FMI 2 build is ``fmu2`` into ``target``.

    Raises
    ------
    frontend.FrontEndError
        If the front end cannot be compiled.
    """
    description = model_description(spec, build_id, log_categories(fmu2))
    ElementTree.indent(description)
    core = f"{frontend.PLATFORM_DIR}/{spec.name}_pythonfmu.so"
    with tempfile.TemporaryDirectory(prefix="fmi3_") as temp:
        library = frontend.compile_front_end(spec.name, Path(temp) / "front_end.so", unit3=unit_header(spec))
        partial = Path(temp) / "unit.fmu"
        with zipfile.ZipFile(fmu2) as source, zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as out:
            if core not in source.namelist():
                raise frontend.FrontEndError(f"{fmu2.name} has no {core}: build it with the front end")
            out.writestr("modelDescription.xml", ElementTree.tostring(description, encoding="UTF-8",
                                                                      xml_declaration=True))
            out.write(library, f"{PLATFORM_DIR}/{spec.name}.so")
            out.writestr(f"{PLATFORM_DIR}/{spec.name}_pythonfmu.so", source.read(core))
            for item in source.infolist():
                if not item.filename.startswith("binaries/") and item.filename != "modelDescription.xml":
                    out.writestr(item, source.read(item.filename))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.move(partial, target)
    return target

"""FMI 2.0 Co-Simulation plumbing shared by all units (pythonfmu).

:class:`UnitSlave` wraps a :class:`~.model.UnitModel`: it registers the model's
declared variables, writes a complete model description (units, descriptions,
DefaultExperiment, InitialUnknowns, honest output dependencies), saves and
restores the full model state, and turns every failure into a logged message
and an FMI status instead of a Python exception.

pythonfmu 0.7 maps any Python exception to fmi2Fatal and cannot return fmi2Error
itself.  So parameters that fail their checks are reported with log messages of
status fmi2Error in fmi2ExitInitializationMode, and the instance then refuses to
step, repeating the reason.  The FMU's Linux front end (``fmus/frontend``) turns a call
that logged an error into fmi2Error; pythonfmu's own binary (Windows) returns
fmi2OK and then fmi2Discard with ``fmi2Terminated`` set.  The instance stays
usable: it can be reset, re-parameterized or freed.
"""

from __future__ import annotations

import json
import math
import uuid
from functools import partial
from xml.etree.ElementTree import Element, SubElement

from pythonfmu import Fmi2Slave
from pythonfmu.enums import Fmi2Causality, Fmi2Status, Fmi2Variability
from pythonfmu.variables import Boolean, Integer, Real, String

from . import exchange, pythonfmu_refs
from .frontend_layout import LayoutMismatch
from .lifecycle import STEP_COMPLETE, Lifecycle
from .model import UnitModel
from .spec import BOOLEAN, INTEGER, REAL, STRING, UNIT_DEFINITIONS, UnitSpec, Variable

_VARIABLE_CLASSES = {REAL: Real, INTEGER: Integer, BOOLEAN: Boolean, STRING: String}

#: Identifies the build: the name of the top-level package this module was loaded
#: from, which build_fmus.py makes unique per unit and source version.
BUILD_ID = __name__.split(".")[0]

VERSION = "0.1.0"

#: The key of a deserialized FMU state that was refused (the front end looks it up by this name).
REFUSED_STATE = "fmu_course_refused_state"


def build_guid(build_id: str) -> str:
    """GUID of the FMU built from the runtime package ``build_id``."""
    return "{%s}" % uuid.uuid5(uuid.NAMESPACE_URL, f"fmu-course/{build_id}")


def format_value(value: object, type_name: str) -> str:
    """``value`` of a variable of ``type_name`` as a model description writes it."""
    if type_name == REAL:
        return repr(float(value))
    if type_name == BOOLEAN:
        return "true" if value else "false"
    return str(value)


def model_description(spec: UnitSpec, build_id: str, log_categories: dict[str, str]) -> Element:
    """The complete modelDescription.xml of a unit, as an XML element tree."""
    root = Element("fmiModelDescription", {
        "fmiVersion": "2.0",
        "modelName": spec.name,
        "guid": build_guid(build_id),
        "description": spec.description,
        "generationTool": f"fmu-course build_fmus.py {VERSION} (pythonfmu)",
        "version": VERSION,
        "license": "MIT",
        "variableNamingConvention": "flat",
        "numberOfEventIndicators": "0",
    })
    SubElement(root, "CoSimulation", {
        "modelIdentifier": spec.name,
        "needsExecutionTool": "true",
        "canHandleVariableCommunicationStepSize": "true",
        "canInterpolateInputs": "false",
        "maxOutputDerivativeOrder": "0",
        "canRunAsynchronuously": "false",
        "canBeInstantiatedOnlyOncePerProcess": "false",
        "canNotUseMemoryManagementFunctions": "true",
        "canGetAndSetFMUstate": "true",
        "canSerializeFMUstate": "true",
        "providesDirectionalDerivative": "false",
    })
    add_unit_definitions(root, spec)
    add_log_categories(root, log_categories)
    add_default_experiment(root, spec)
    variables = SubElement(root, "ModelVariables")
    for vr, v in enumerate(spec.variables):
        variables.append(_scalar_variable(v, vr))
    index = {v.name: i + 1 for i, v in enumerate(spec.variables)}
    structure = SubElement(root, "ModelStructure")
    outputs = [v for v in spec.variables if v.causality == "output"]
    if outputs:
        node = SubElement(structure, "Outputs")
        for v in outputs:
            deps = [str(index[name]) for name in v.depends_on]
            SubElement(node, "Unknown", {
                "index": str(index[v.name]),
                "dependencies": " ".join(deps),
                "dependenciesKind": " ".join("dependent" for _ in deps),
            })
        node = SubElement(structure, "InitialUnknowns")
        for v in outputs:
            SubElement(node, "Unknown", {"index": str(index[v.name])})
    return root


def add_unit_definitions(root: Element, spec: UnitSpec) -> None:
    """Append the ``UnitDefinitions`` of every unit ``spec`` uses (the same in FMI 2.0 and 3.0)."""
    units = SubElement(root, "UnitDefinitions")
    for name in sorted({v.unit for v in spec.variables if v.unit}):
        factor, exponents = UNIT_DEFINITIONS[name]
        unit = SubElement(units, "Unit", {"name": name})
        base = {k: str(e) for k, e in exponents.items()}
        if factor != 1.0:
            base["factor"] = repr(factor)
        SubElement(unit, "BaseUnit", base)


def add_log_categories(root: Element, log_categories: dict[str, str]) -> None:
    """Append ``LogCategories``: name -> description."""
    categories = SubElement(root, "LogCategories")
    for name, text in log_categories.items():
        SubElement(categories, "Category", {"name": name, "description": text})


def add_default_experiment(root: Element, spec: UnitSpec) -> None:
    """Append the ``DefaultExperiment`` of ``spec`` [its time unit]."""
    SubElement(root, "DefaultExperiment", {
        "startTime": repr(spec.start_time), "stopTime": repr(spec.stop_time),
        "stepSize": repr(spec.step_size),
    })


def _scalar_variable(v: Variable, vr: int) -> Element:
    attributes = {"name": v.name, "valueReference": str(vr), "description": v.description,
                  "causality": v.causality, "variability": v.fmi_variability}
    if v.causality == "parameter":
        attributes["initial"] = "exact"
    elif v.causality == "output":
        attributes["initial"] = "calculated"
    node = Element("ScalarVariable", attributes)
    typed = {}
    if v.unit:
        typed["unit"] = v.unit
    if v.type in (REAL, INTEGER):
        if v.minimum is not None and not v.exclusive_minimum:
            typed["min"] = format_value(v.minimum, v.type)
        if v.maximum is not None:
            typed["max"] = format_value(v.maximum, v.type)
    if v.settable:
        typed["start"] = format_value(v.start, v.type)
    SubElement(node, v.type, typed)
    return node


class UnitSlave(Fmi2Slave):
    """An FMI 2.0 Co-Simulation slave around a :class:`UnitModel` (set ``MODEL``)."""

    MODEL: type[UnitModel]

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        pythonfmu_refs.release_resources_path(self.resources)
        spec = self.MODEL.SPEC
        self.modelName = spec.name
        self.description = spec.description
        self.model = self.MODEL()
        self.refusal = ""
        self._getters: dict[str, dict[int, object]] = {t: {} for t in _VARIABLE_CLASSES}
        self._setters: dict[str, dict[int, object]] = {t: {} for t in _VARIABLE_CLASSES}
        for vr, v in enumerate(spec.variables):
            getter = partial(getattr, self.model, v.name)
            setter = partial(setattr, self.model, v.name) if v.settable else None
            variable = _VARIABLE_CLASSES[v.type](
                v.name,
                # pythonfmu 0.7 has no Fmi2Causality.independent; only its own
                # model description (replaced by to_xml here) reads the causality
                causality=getattr(Fmi2Causality, v.causality, None),
                variability=getattr(Fmi2Variability, v.fmi_variability),
                description=v.description,
                getter=getter,
                setter=setter,
            )
            self.register_variable(variable, nested=False)
            self._getters[v.type][vr] = getter
            if setter is not None:
                self._setters[v.type][vr] = setter
        self.lifecycle = Lifecycle()
        #: Values shared with the Linux front end (None: every get and set comes here).
        try:
            self._shared = exchange.attach(self.resources, spec.name, spec.variables, self.model)
        except LayoutMismatch as mismatch:  # a front end built from other structs: not used
            self._shared = None
            self.log(str(mismatch), Fmi2Status.warning)
        if self._shared is not None:
            self._shared.offer_step(self._direct_step, self.lifecycle, self._accepts_step)
        self._names = {vr: v.name for vr, v in enumerate(spec.variables)}
        # What can be set, by state (see lifecycle.py): swapping the tables costs
        # the stepping loop nothing; a refused set falls to _unknown_set.
        inputs = {vr for vr, v in enumerate(spec.variables) if v.causality == "input"}
        self._real_inputs = tuple(spec.variables[vr].name for vr in sorted(inputs)
                                  if spec.variables[vr].type == REAL)
        self._setters_by_phase = {
            "parameters": self._setters,
            "inputs": {t: {vr: f for vr, f in table.items() if vr in inputs}
                       for t, table in self._setters.items()},
            "none": {t: {} for t in self._setters},
        }

    def _refuse(self, message: str | None) -> bool:
        """Log a refused call (fmi2Error); True if it was refused."""
        if message:
            self.log(message, Fmi2Status.error)
            return True
        return False

    def _follow_lifecycle(self) -> None:
        """Make the setter tables match the lifecycle state."""
        if self.lifecycle.setting_parameters():
            phase = "parameters"
        else:
            phase = "inputs" if self.lifecycle.setting_inputs() else "none"
        self._setters = self._setters_by_phase[phase]

    def to_xml(self, model_options: dict[str, str] | None = None) -> Element:
        """The model description; written in full here, not by pythonfmu's default."""
        return model_description(self.MODEL.SPEC, BUILD_ID, self.log_categories)

    # -- life cycle -----------------------------------------------------------
    def setup_experiment(self, start_time: float, stop_time: float | None = None,
                         tolerance: float | None = None) -> None:
        if self._refuse(self.lifecycle.setup_experiment(start_time)):
            return
        self.model.start_time = self.model.time = float(start_time)

    def enter_initialization_mode(self) -> None:
        if self._refuse(self.lifecycle.enter_initialization_mode()):
            return
        self.refusal = ""

    def exit_initialization_mode(self) -> None:
        if self._refuse(self.lifecycle.exit_initialization_mode()):
            return
        self._follow_lifecycle()
        try:
            problems = self.model.initialize()
        except Exception as error:  # an FMU must not raise: report and refuse to step
            problems = [f"initialization failed: {type(error).__name__}: {error}"]
        if problems:
            self.refusal = "; ".join(problems)
            for problem in problems:
                self.log(problem, Fmi2Status.error)
        elif self._shared is not None:
            self.model.return_early = self._shared.return_early
            self._shared.publish()
            self._shared.open()

    def do_step(self, current_time: float, step_size: float) -> bool:
        if self._refuse(self.lifecycle.do_step(current_time, step_size)):
            return False
        shared = self._shared
        if shared is None:
            return self._step(current_time, step_size)
        shared.take_inputs(self._setters)
        ok = self._step(current_time, step_size)
        shared.publish(everything=False)  # a step changes no input or parameter
        if not ok:
            shared.stop_inputs()
        return ok

    def _direct_step(self, current_time: float, step_size: float) -> int:
        """fmi2DoStep as the front end calls it (bypassing pythonfmu): the FMI status
        pythonfmu would return, after handing the log messages to the front end."""
        try:
            ok = self.do_step(current_time, step_size)
        finally:  # also what was logged before an exception (the front end reports it)
            if self.log_queue:
                self._shared.forward_logs(self.log_queue)
        return 0 if ok else 2  # fmi2OK, fmi2Discard

    def _accepts_step(self) -> bool:
        """True if do_step from the unit's time would be accepted and stepped."""
        return self.lifecycle.state == STEP_COMPLETE and not self.refusal

    def _step(self, current_time: float, step_size: float) -> bool:
        if self.refusal:
            self.log(f"cannot step, initialization was refused: "
                     f"{self.refusal}", Fmi2Status.error)
            return False
        model = self.model
        for name in self._real_inputs:
            if not math.isfinite(getattr(model, name)):
                self.log(f"fmi2DoStep: input {name} = {getattr(model, name)!r} is not a finite "
                         f"number: the step from t = {current_time!r} is refused",
                         Fmi2Status.error)
                return False
        try:
            ok = self.model.step(current_time, step_size)
        except Exception as error:
            self.log(f"step from t = {current_time!r} failed: "
                     f"{type(error).__name__}: {error}", Fmi2Status.error)
            return False
        if not ok:
            self.log(self.model.message, Fmi2Status.discard)
        else:
            stopped = self.model.stopped_at
            self.model.time = current_time + step_size if stopped is None else stopped
            self.lifecycle.stepped(self.model.time)
            if self.model.return_early:
                self._shared.report_event(self.model.located)
        return ok

    def terminate(self) -> None:
        if not self._refuse(self.lifecycle.terminate()):
            self._follow_lifecycle()

    # -- variable access (typed tables instead of pythonfmu's isinstance loop) --
    def _unknown(self, what: str, vrs: list[int], table: dict[int, object]) -> None:
        bad = [vr for vr in vrs if vr not in table]
        self.log(f"cannot {what} value reference(s) {bad}: not variables "
                 f"of that type or not settable", Fmi2Status.error)

    def _unknown_set(self, type_name: str, vrs: list[int], setters: dict[int, object]) -> None:
        """A set that reached a value reference missing from ``setters``: refused in
        the current state (a variable settable before), or not settable at all."""
        settable = self._setters_by_phase["parameters"][type_name]
        refused = [vr for vr in vrs if vr not in setters and vr in settable]
        if refused:
            self.log(self.lifecycle.refused_set(f"fmi2Set{type_name}",
                                                [self._names[vr] for vr in refused]),
                     Fmi2Status.error)
        else:
            self._unknown(f"set {type_name}", vrs, setters)

    def _get(self, type_name: str, convert, vrs: list[int]) -> list:
        getters = self._getters[type_name]
        try:
            return [convert(getters[vr]()) for vr in vrs]
        except KeyError:
            self._unknown(f"get {type_name}", vrs, getters)
            return [convert(0)] * len(vrs)

    def _set(self, type_name: str, convert, vrs: list[int], values: list) -> None:
        setters = self._setters[type_name]
        try:
            for vr, value in zip(vrs, values):
                setters[vr](convert(value))
        except KeyError:
            self._unknown_set(type_name, vrs, setters)
        self._republish()

    def _republish(self) -> None:
        """After a set that came here: outputs that depend on inputs may have changed."""
        if self._shared is not None and self._shared.serving:
            self._shared.publish()

    def get_real(self, vrs: list[int]) -> list[float]:
        getters = self._getters[REAL]
        try:
            return [float(getters[vr]()) for vr in vrs]
        except KeyError:
            return self._get(REAL, float, vrs)

    def set_real(self, vrs: list[int], values: list[float]) -> None:
        setters = self._setters[REAL]
        try:
            for vr, value in zip(vrs, values):
                setters[vr](value)
        except KeyError:
            self._unknown_set(REAL, vrs, setters)
        self._republish()

    def get_integer(self, vrs: list[int]) -> list[int]:
        return self._get(INTEGER, int, vrs)

    def set_integer(self, vrs: list[int], values: list[int]) -> None:
        self._set(INTEGER, int, vrs, values)

    def get_boolean(self, vrs: list[int]) -> list[bool]:
        return self._get(BOOLEAN, bool, vrs)

    def set_boolean(self, vrs: list[int], values: list[bool]) -> None:
        self._set(BOOLEAN, bool, vrs, values)

    def get_string(self, vrs: list[int]) -> list[str]:
        return self._get(STRING, str, vrs)

    def set_string(self, vrs: list[int], values: list[str]) -> None:
        self._set(STRING, str, vrs, values)

    # -- FMU state --------------------------------------------------------------
    def _get_fmu_state(self) -> dict[str, object]:
        return {"model": self.model.snapshot(), "refusal": self.refusal,
                "lifecycle": self.lifecycle.snapshot()}

    def _set_fmu_state(self, state: dict[str, object]) -> None:
        if not isinstance(state, dict) or REFUSED_STATE in state:  # the binary did not refuse it
            self.log(state.get(REFUSED_STATE) if isinstance(state, dict) else
                     "fmi2SetFMUstate: not an FMU state of this unit", Fmi2Status.error)
            return
        before = self._get_fmu_state()
        try:
            self._restore(state)
        except Exception as error:  # a state that is not this unit's: keep the instance as it was
            self._restore(before)
            self.log(f"fmi2SetFMUstate: not an FMU state of this unit "
                     f"({type(error).__name__}: {error})", Fmi2Status.error)

    def _restore(self, state: dict[str, object]) -> None:
        self.model.restore(state["model"])
        self.refusal = state["refusal"]
        self.lifecycle.restore(state["lifecycle"])
        self._follow_lifecycle()
        self._republish()

    @staticmethod
    def _fmu_state_from_bytes(state: bytes) -> dict[str, object]:
        """The state serialized in ``state``, or ``{REFUSED_STATE: message}`` (never raises:
        pythonfmu would make an exception fmi2Fatal and lose the instance)."""
        try:
            value = json.loads(state.decode("utf-8"))
            if not (isinstance(value, dict) and {"model", "refusal", "lifecycle"} <= set(value)):
                raise ValueError("not a JSON object with the unit's model, refusal and lifecycle")
        except Exception as error:
            what = "the buffer is empty" if not state else f"the {len(state)} bytes are not"
            return {REFUSED_STATE: f"fmi2DeSerializeFMUstate: {what}"
                                   f"{'' if not state else ' an FMU state serialized by this unit'} "
                                   f"({type(error).__name__}: {error})"}
        return value

"""Access to FMUs (FMI 1.0, 2.0 and 3.0; Co-Simulation and Model Exchange): files, instances
and fast variable transfer.

Two layers, as in fmpy itself: :class:`FMUFile` reads and checks an FMU once
(model description, extraction, the interface its instances run through);
:class:`Slave` is one instance of it (of an FMI 3 FMU :class:`orchestrate.fmi3.Slave3`,
of an FMI 1 one :class:`orchestrate.fmi1.Slave1`, through Model Exchange
:mod:`orchestrate.model_exchange`; made by :func:`orchestrate.instances.new_instance`), with
Pythonic set/get by name for set-up and prepared :class:`Channel` objects
(value-reference and value arrays built once) for the stepping loop, which call
the FMI functions of the shared library directly.
"""

from __future__ import annotations

import atexit
import ctypes
import itertools
import sys
import weakref
import shutil
import tempfile
import zipfile
from pathlib import Path

import numpy as np
from fmpy import extract, platform, platform_tuple, read_model_description, sharedLibraryExtension
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2Boolean,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2FMUstate,
    fmi2Integer,
    fmi2LastSuccessfulTime,
    fmi2Real,
    fmi2String,
    fmi2Terminated,
    fmi2ValueReference,
)
from fmpy.fmi1 import printLogMessage
from fmpy.fmi2 import defaultCallbacks

from . import parameter_sets, pythonfmu_exit
from .errors import FMUError, FMULoadError, LogMessage, MissingFunctionError
from .interfaces import CO_SIMULATION, choose_interface
from .references import find_variable
from .strings import StringValues, copying_get
from .units import Unit, fmu_units
from .unpacking import oversized
from .values import BadValueError, to_fmi
from .variables import VariableInfo, array_shape, enumeration_items, with_elements

STATUS_NAMES = ("ok", "warning", "discard", "error", "fatal", "pending")
OK, WARNING, DISCARD, ERROR, FATAL = range(5)
_C_TYPES = {"Real": fmi2Real, "Integer": fmi2Integer, "Boolean": fmi2Boolean, "String": fmi2String}


def call_type(type_name: str) -> str:
    """The FMI 2 type whose get/set calls serve variables of ``type_name`` (an Enumeration is an Integer)."""
    return "Integer" if type_name == "Enumeration" else type_name


class FMUFile:
    """An FMU file, read and checked once; extracted to a folder removed at exit.

    Parameters
    ----------
    path : str or Path
        The ``.fmu`` file.
    interface : str, optional
        ``"co_simulation"`` or ``"model_exchange"`` (see :mod:`orchestrate.interfaces`);
        None: Co-Simulation where the FMU has it, else Model Exchange.

    Raises
    ------
    FMULoadError
        If the file is missing, is not an FMU, is not FMI 1.0, 2.0 or 3.0, or lacks
        the interface asked for (or has neither).
    """

    _cache: dict[tuple, "FMUFile"] = {}

    def __init__(self, path: str | Path, interface: str | None = None) -> None:
        self.path = Path(path).resolve()
        if not self.path.is_file():
            raise FMULoadError(f"FMU file {path} does not exist: check the path, or build "
                               f"the project's FMUs with `python build_fmus.py`")
        try:
            description = read_model_description(str(self.path), validate=False)
        except (zipfile.BadZipFile, KeyError, OSError) as error:
            raise FMULoadError(f"{path} is not an FMU (a zip with modelDescription.xml): {error}") from None
        except Exception as error:
            raise FMULoadError(f"{path}: cannot read its modelDescription.xml: {error}") from None
        with zipfile.ZipFile(self.path) as archive:
            problem = oversized(self.path, archive.infolist())
            #: Names of the named parameter sets the FMU ships (``resources/<set>.ssv``), sorted.
            self.parameter_sets: tuple[str, ...] = parameter_sets.set_names(archive.namelist())
        if problem:
            raise FMULoadError(f"{path}: refused: {problem}: a genuine FMU is not this large unpacked; "
                               "rebuild it without that file")
        if description.fmiVersion not in ("1.0", "2.0", "3.0"):
            raise FMULoadError(f"{path} is an FMI {description.fmiVersion} FMU: orchestrate "
                               f"runs FMI 1.0, 2.0 and 3.0 FMUs only")
        #: The interface its instances run through (:mod:`orchestrate.interfaces`).
        self.interface = choose_interface(description, interface, path)
        if description.fmiVersion == "1.0" and self.interface != CO_SIMULATION:
            raise FMULoadError(f"{path} is an FMI 1.0 Model Exchange FMU: orchestrate runs FMI 1.0 "
                               "Co-Simulation FMUs; export it as FMI 2.0 or 3.0, or as FMI 1.0 "
                               "Co-Simulation")
        self.description = description
        #: The FMI version: 1, 2 or 3.
        self.fmi_version = int(description.fmiVersion[0])
        self.model_name = description.modelName
        implementation = description.coSimulation if self.interface == CO_SIMULATION else \
            description.modelExchange
        self.model_identifier = implementation.modelIdentifier
        self.can_get_set_state = bool(implementation.canGetAndSetFMUstate)
        #: FMI 3 Co-Simulation capability flags (all False for FMI 2 and for Model Exchange).
        self.has_event_mode = bool(getattr(implementation, "hasEventMode", False)) and self.fmi_version >= 3
        self.might_return_early = bool(getattr(implementation, "mightReturnEarlyFromDoStep", False)) and \
            self.fmi_version >= 3
        self.variables: dict[str, VariableInfo] = {}
        outputs = {u.variable.name: u for u in description.outputs}
        starts = {v.valueReference: v.start for v in description.modelVariables}
        for v in description.modelVariables:
            dependencies = None
            if v.name in outputs and outputs[v.name].dependencies is not None:
                dependencies = tuple(d.name for d in outputs[v.name].dependencies)
            self.variables[v.name] = VariableInfo(
                v.name, v.valueReference, v.type, v.causality, v.variability,
                v.unit or (v.declaredType.unit if v.declaredType is not None else None),
                v.start, v.description or "", dependencies, self.fmi_version,
                array_shape(v, starts), enumeration=enumeration_items(v),
            )
        if self.fmi_version >= 3:
            self.variables = with_elements(self.variables)
        experiment = description.defaultExperiment
        self.default_start = float(experiment.startTime) if experiment and experiment.startTime else 0.0
        self.default_stop = float(experiment.stopTime) if experiment and experiment.stopTime else None
        self.default_step = float(experiment.stepSize) if experiment and experiment.stepSize else None
        #: The DefaultExperiment's relative tolerance [1], or None if it states none.
        self.default_tolerance = (float(experiment.tolerance) if experiment and experiment.tolerance
                                  else None)
        self._unzip_dir: str | None = None
        self._binary_problem: str | None | bool = False  # False: not checked yet
        self._description_problems: list[str] | None = None
        self._units: dict[str, Unit] | None = None
        self._set_values: dict[str, dict[str, object]] = {}

    @classmethod
    def open(cls, path: str | Path, interface: str | None = None) -> "FMUFile":
        """Return the cached FMUFile of ``path`` through ``interface`` (re-read if the file changed)."""
        resolved = Path(path).resolve()
        try:
            stat = resolved.stat()
            key = (str(resolved), stat.st_mtime_ns, stat.st_size, interface)
        except OSError:
            key = None
        if key is not None and key in cls._cache:
            return cls._cache[key]
        fmu = cls(path, interface)
        cls._cache[key] = fmu
        return fmu

    @property
    def unzip_dir(self) -> str:
        """Folder the FMU is extracted to (extracted on first use)."""
        if self._unzip_dir is None:
            target = tempfile.mkdtemp(prefix=f"orchestrate_{self.model_identifier}_")
            atexit.register(shutil.rmtree, target, True)
            self._unzip_dir = str(extract(str(self.path), target))
        return self._unzip_dir

    @property
    def units(self) -> dict[str, Unit]:
        """The FMU's UnitDefinitions, by unit name."""
        if self._units is None:
            self._units = fmu_units(self.description)
        return self._units

    def parameter_set(self, name: str) -> dict[str, object]:
        """The values of the named parameter set ``name`` (a new dict), typed as their variables.

        Raises
        ------
        KeyError
            If the FMU has no such set (the message names the sets it has).
        FMULoadError
            If the set's file is broken (see :func:`orchestrate.parameter_sets.read_set`).
        """
        if name not in self.parameter_sets:
            raise parameter_sets.unknown_set(self, name)
        if name not in self._set_values:
            self._set_values[name] = parameter_sets.read_set(self, name)
        return dict(self._set_values[name])

    @property
    def has_sources(self) -> bool:
        """Whether the FMU ships source code (``sources/``) to compile a binary from."""
        with zipfile.ZipFile(self.path) as archive:
            return any(n.startswith("sources/") and not n.endswith("/") for n in archive.namelist())

    def binary_problem(self) -> str | None:
        """Why this FMU cannot run here, or None if its binary for this platform loads.

        The FMU needs ``binaries/<platform>/<modelIdentifier><ext>`` for this
        platform (``linux64``, ``darwin64``, ``win64``), and the library must
        load: a missing dependency (``libgfortran.so.3``) is reported with the
        loader's own message.  Checked once per file.
        """
        if self._binary_problem is False:
            self._binary_problem = self._check_binary()
        return self._binary_problem

    def description_problems(self) -> list[str]:
        """What ``fmpy validate`` finds wrong in an FMI 3 modelDescription (schema, variable names,
        ModelStructure, start values, causality/variability/initial, units); checked once.

        An FMI 2 FMU is read as it always was: the list is empty.
        """
        if self._description_problems is None:
            self._description_problems = []
            if self.fmi_version >= 3:
                from fmpy.validation import validate_fmu

                self._description_problems = list(validate_fmu(str(self.path)))
        return self._description_problems

    @property
    def library_platform(self) -> str:
        """The folder of ``binaries/`` that holds this platform's library (``linux64``, ``x86_64-linux``)."""
        return platform if self.fmi_version < 3 else platform_tuple

    def _check_binary(self) -> str | None:
        library = f"binaries/{self.library_platform}/{self.model_identifier}{sharedLibraryExtension}"
        with zipfile.ZipFile(self.path) as archive:
            names = archive.namelist()
        if library not in names:
            platforms = sorted({n.split("/")[1] for n in names
                                if n.startswith("binaries/") and n.count("/") >= 2 and n.split("/")[2]})
            here = self.library_platform
            if self.has_sources:
                has = f"it has binaries for {', '.join(platforms)} only" if platforms else \
                    "it holds source code only"
                fix = ("compile its sources: System.add(..., compile=True) or orchestrate run "
                       f"--compile; or export the FMU for {here}")
            else:
                has = (f"it has binaries for {', '.join(platforms)} only and no sources" if platforms
                       else "it holds neither binaries nor sources")
                fix = f"export the FMU for {here}, or with its source code"
            return f"{self.path.name} has no binary for this platform ({library} is missing; {has}): {fix}"
        try:
            ctypes.CDLL(str(Path(self.unzip_dir) / library))
        except OSError as error:
            return (f"{self.path.name}: its binary {library} cannot be loaded: {error}; install the "
                    "library it names, or export the FMU with its dependencies linked in")
        return None

    def variable(self, name: str) -> VariableInfo:
        """The variable called ``name``.

        Raises
        ------
        UnknownReferenceError
            A KeyError listing the variables of the FMU.
        """
        return find_variable(self, name, "variable", self.variables)

    def names(self, causality: str) -> list[str]:
        """Names of the variables of one causality, in model-description order."""
        return [v.name for v in self.variables.values() if v.causality == causality]


# -- the logger callback ------------------------------------------------------------
# fmpy's native proxy formats the printf-style arguments of an FMU's log call and
# then calls one Python logger that it keeps for the whole process.  So one
# logger, alive for the whole process, serves every instance: it finds the
# Slave from the componentEnvironment each instance was given.
_INSTANCES: "weakref.WeakValueDictionary[int, Slave]" = weakref.WeakValueDictionary()
_KEYS = itertools.count(1)


def _dispatch(env, instance, status, category, message) -> None:
    slave = _INSTANCES.get(env or 0)
    if slave is not None:
        slave.log(instance, status, category, message)
    else:  # an FMU instantiated by fmpy itself in this process: print as fmpy does
        printLogMessage(env, instance, status, category, message)


_LOGGER = fmi2CallbackLoggerTYPE(_dispatch)

def _install_proxy(callbacks: fmi2CallbackFunctions) -> None:
    """Route ``callbacks`` through fmpy's formatting proxy (which then calls _dispatch)."""
    try:
        from fmpy.logging import addLoggerProxy
    except Exception:  # no proxy for this platform: messages arrive unformatted
        return
    addLoggerProxy(ctypes.byref(callbacks))


def _drop_repeated_path_entries() -> None:
    """Remove repeated entries of ``sys.path`` (keeping the first of each).

    pythonfmu inserts its FMU's resources folder in ``sys.path`` at every
    fmi2Instantiate, so a long study would make ``sys.path`` grow by one entry a run.
    """
    if len(sys.path) != len(set(sys.path)):
        sys.path[:] = list(dict.fromkeys(sys.path))


def fmi2_transfer(dll, type_name: str, direction: str, n: int) -> tuple[str, object, object]:
    """The FMI 2 get or set call of ``n`` variables of ``type_name`` in library ``dll``
    (see :meth:`Slave.transfer`); AttributeError naming the call if ``dll`` lacks it."""
    fmi_type = call_type(type_name)
    call = f"{'fmi2Get' if direction == 'get' else 'fmi2Set'}{fmi_type}"
    try:
        function = getattr(dll, call)
    except AttributeError:
        raise AttributeError(call) from None
    if fmi_type == "String" and direction == "get":
        function = copying_get(function, n)
    return call, function, (_C_TYPES[fmi_type] * n)


class Channel:
    """Prepared transfer of a fixed list of variables of one type to or from a slave.

    ``values`` is a ctypes array (given, or a new one); ``array`` a numpy view on the same memory
    (for String, a :class:`~orchestrate.strings.StringValues` over it: see :mod:`orchestrate.strings`).
    """

    def __init__(self, slave: "Slave", names: list[str], type_name: str, direction: str,
                 values: ctypes.Array | None = None) -> None:
        self.slave = slave
        self.names = list(names)
        self.type = type_name
        n = len(self.names)
        self.vrs = (fmi2ValueReference * n)(*[slave.fmu.variables[k].value_reference for k in self.names])
        self.size = n
        # a slave's own transfer (FMI 3), or the FMI 2 calls of its library (also of a test double)
        transfer = getattr(slave, "transfer", None)
        self._call, self._function, new_values = (
            transfer(type_name, direction, n, self.names) if transfer else
            fmi2_transfer(slave.dll, type_name, direction, n))
        self.values = new_values() if values is None else values
        if type_name in ("String", "Binary"):
            self.array = StringValues(self.values)
        else:
            self.array = np.ctypeslib.as_array(self.values) if n else np.zeros(0)
        #: The arguments of the raw call, ``function(*arguments)``: (component, vrs, n, values).
        self.arguments = (slave.component, self.vrs, n, self.values)
        #: The prepared raw call: (function, arguments, channel); a slave may put its C
        #: function with its own arguments here (FMI 3: :meth:`orchestrate.fmi3.Slave3.channel`).
        self.call = (self._function, self.arguments, self)

    def failed(self, status: int) -> None:
        """Raise the FMUError of this channel's call having returned ``status``."""
        self.slave.fail(self._call, status)


class Clock:
    """The time a master has reached [the models' time unit]; a failing call names it.

    A :class:`Slave` has its own clock from fmi2SetupExperiment on; a master
    algorithm gives all its slaves one shared clock and moves it once per step.
    """

    __slots__ = ("time",)

    def __init__(self, time: float = 0.0) -> None:
        self.time = time


class Slave:
    """One instance of an FMI 2.0 FMU (:func:`orchestrate.instances.new_instance` makes one of any FMU).

    Parameters
    ----------
    fmu : FMUFile
        The FMU.
    name : str
        Instance name (used in messages and results).
    """

    #: Prefix of its FMI functions.
    PREFIX = "fmi2"
    #: Name of its step function, in messages.
    DO_STEP = "fmi2DoStep"

    #: The FMI version of the FMUs it instantiates.
    FMI_VERSION = 2
    #: The interface it runs an FMU through (:mod:`orchestrate.interfaces`).
    INTERFACE = CO_SIMULATION
    #: fmpy's class that loads its library and instantiates it.
    LIBRARY = FMU2Slave

    def _begin(self, fmu: FMUFile, name: str) -> None:
        """What an instance of any FMI version holds before its library is loaded."""
        if fmu.fmi_version != self.FMI_VERSION:
            raise FMULoadError(f"{fmu.path.name} is an FMI {fmu.fmi_version} FMU, which "
                               f"{type(self).__name__} cannot instantiate: make its instances with "
                               "orchestrate.instances.new_instance(fmu, name)")
        self.fmu = fmu
        self.name = name
        self.messages: list[LogMessage] = []
        self.clock = Clock()
        self.fatal = False
        self.component = None

    def __init__(self, fmu: FMUFile, name: str) -> None:
        self._begin(fmu, name)
        self._fmu2 = self._load(self.LIBRARY)
        self.dll = self._fmu2.dll
        pythonfmu_exit.guard(self.dll)
        callbacks = fmi2CallbackFunctions()
        callbacks.logger = _LOGGER
        callbacks.allocateMemory = defaultCallbacks.allocateMemory
        callbacks.freeMemory = defaultCallbacks.freeMemory
        self._key = next(_KEYS)
        callbacks.componentEnvironment = self._key
        _INSTANCES[self._key] = self
        _install_proxy(callbacks)
        self._callbacks = callbacks
        try:
            self._fmu2.instantiate(callbacks=callbacks, loggingOn=True)
        except Exception:
            raise FMUError(name, "fmi2Instantiate", 0.0, "failed", self.messages) from None
        finally:
            _drop_repeated_path_entries()
        self.component = self._fmu2.component
        self._prepare_step()

    def _prepare_step(self) -> None:
        """The step function, made once."""
        #: The raw fmi2DoStep(component, t, h, noSetFMUStatePriorToCurrentPoint).
        self.do_step_function = self.dll.fmi2DoStep
        self._terminated = fmi2Boolean()

    def _load(self, library_class: type):
        """The fmpy object of class ``library_class`` (FMU2Slave, ...) that loads this instance's library.

        Raises
        ------
        FMULoadError
            The library cannot be loaded (the message says why, see :meth:`FMUFile.binary_problem`).
        """
        fmu = self.fmu
        try:
            return library_class(guid=fmu.description.guid, unzipDirectory=fmu.unzip_dir,
                                 modelIdentifier=fmu.model_identifier, instanceName=self.name)
        except Exception as error:  # fmpy raises a bare Exception for a library it cannot load
            raise FMULoadError(f"{self.name}: {fmu.binary_problem() or error}") from None

    @property
    def time(self) -> float:
        """The time its failing calls name: its clock's [the models' time unit]."""
        return self.clock.time

    def log(self, instance: bytes, status: int, category: bytes, message: bytes) -> None:
        """Keep a message the FMU sent to its logger."""
        self.messages.append(LogMessage(
            (instance or b"").decode("utf-8", "replace") or self.name,
            STATUS_NAMES[status] if 0 <= status < len(STATUS_NAMES) else str(status),
            (category or b"").decode("utf-8", "replace"),
            (message or b"").decode("utf-8", "replace"),
        ))

    def fail(self, call: str, status: int) -> None:
        """Raise FMUError for ``call`` that returned ``status``, with the FMU's messages."""
        if status == FATAL:
            self.fatal = True
        name = STATUS_NAMES[status] if 0 <= status < len(STATUS_NAMES) else str(status)
        raise FMUError(self.name, call, self.time, name, self.messages[-20:])

    def errors_logged(self) -> list[LogMessage]:
        """Messages of status error or fatal logged so far."""
        return [m for m in self.messages if m.status in ("error", "fatal")]

    def _check(self, call: str, status: int) -> int:
        if status > WARNING:
            self.fail(call, status)
        return status

    def _function(self, call: str):
        """The FMI function ``call`` of this instance's library.

        Raises
        ------
        MissingFunctionError
            The binary does not export it (an FMU implementing part of the API).
        """
        try:
            return getattr(self.dll, call)
        except AttributeError:
            raise MissingFunctionError(self.name, call, self.time) from None

    def _call(self, call: str, *arguments: object, check: bool = True) -> int:
        """Call the FMI function ``call`` of this instance with ``arguments``; return its status.

        The one way a Slave reaches its library, for FMI 2 and FMI 3 alike: a status
        worse than warning raises :class:`FMUError` naming the instance, the call,
        the time and the FMU's messages (unless ``check`` is False, for calls whose
        failure is an answer); a function the binary lacks raises
        :class:`~orchestrate.errors.MissingFunctionError`, an FMUError naming it.
        """
        status = self._function(call)(self.component, *arguments)
        return self._check(call, status) if check else status

    # -- life cycle -----------------------------------------------------------
    def setup_experiment(self, start: float, stop: float | None = None,
                         tolerance: float | None = None) -> None:
        """fmi2SetupExperiment; the slave's own clock starts at ``start``."""
        self.clock = Clock(start)
        self._call("fmi2SetupExperiment", tolerance is not None, tolerance or 0.0, start,
                   stop is not None, stop if stop is not None else 0.0)

    def enter_initialization_mode(self) -> None:
        """fmi2EnterInitializationMode."""
        self._call("fmi2EnterInitializationMode")

    def exit_initialization_mode(self) -> None:
        """fmi2ExitInitializationMode; an error-status log message also counts as failure.

        An FMU that logs an error while leaving initialization (a refused
        parameter) is treated as having returned fmi2Error, whatever status it
        returned: some exporters cannot return fmi2Error from this call.
        """
        self._initialization_call(f"{self.PREFIX}ExitInitializationMode")

    def _initialization_call(self, call: str, *arguments: object) -> None:
        """:meth:`_call` of a call that ends initialization, failed also by an error-status log message."""
        before = len(self.errors_logged())
        status = self._call(call, *arguments, check=False)
        if status <= WARNING and len(self.errors_logged()) > before:
            status = ERROR
        self._check(call, status)

    def terminate(self) -> None:
        """fmi2Terminate (errors ignored: used while cleaning up)."""
        if not self.fatal:
            self._call(f"{self.PREFIX}Terminate", check=False)

    def reset(self) -> None:
        """fmi2Reset: back to the state right after instantiation."""
        self._call(f"{self.PREFIX}Reset")
        self.messages.clear()

    def free(self) -> None:
        """fmi2FreeInstance and unload the library.

        An instance that returned fmi2Fatal is not freed: some exporters release
        their objects on a fatal error, and freeing again would crash the host.
        """
        if self.component is not None and not self.fatal:
            self._call(f"{self.PREFIX}FreeInstance", check=False)
        self.component = None
        _INSTANCES.pop(self._key, None)

    # -- values by name (set-up, not the stepping loop) --------------------------
    def set(self, values: dict[str, object]) -> None:
        """Set variables by name; each value is converted to its variable's type (:func:`~orchestrate.values.to_fmi`).

        Raises
        ------
        UnknownReferenceError
            A name that is not a variable of the FMU.
        BadValueError
            A value its variable's type cannot hold (the message names the variable and what it needs).
        FMUError
            If the FMU refuses a value (status error or fatal).
        """
        for name, value in values.items():
            info = self.fmu.variable(name)
            try:
                typed = to_fmi(info.type, value)
            except BadValueError as error:
                raise BadValueError(f"{self.name}.{name}: {error}") from None
            self._transfer_one(info, "set", typed.encode("utf-8") if isinstance(typed, str) else typed)

    def get(self, names: list[str]) -> dict[str, object]:
        """Get variables by name, as Python values.

        Raises
        ------
        FMUError
            If the FMU fails to return a value (status error or fatal).
        """
        result = {}
        for name in names:
            info = self.fmu.variable(name)
            value = self._transfer_one(info, "get")
            result[name] = (bool(value) if info.type == "Boolean" else
                            (value or b"").decode("utf-8") if info.type == "String" else value)
        return result

    def _transfer_one(self, info: VariableInfo, direction: str, value: object = None) -> object:
        """Get (and return) or set ``value`` of the one variable ``info`` with the calls of :meth:`transfer`."""
        call, function, new_values = self.transfer(info.type, direction, 1, [info.name])
        values = new_values()
        if direction == "set":
            values[0] = value
        self._check(call, function(self.component, (fmi2ValueReference * 1)(info.value_reference), 1, values))
        return values[0]

    def transfer(self, type_name: str, direction: str, n: int,
                 names: list[str] | None = None) -> tuple[str, object, object]:
        """How a :class:`Channel` of ``n`` variables of ``type_name`` (called ``names``) gets or sets them.

        Returns
        -------
        (str, callable, callable)
            The FMI call's name, the function called as ``f(component, vrs, n, values)``,
            and a factory of the channel's values (a ctypes array of ``n`` elements).
        """
        try:
            return fmi2_transfer(self.dll, type_name, direction, n)
        except AttributeError as error:
            raise MissingFunctionError(self.name, str(error.args[0]), self.time) from None

    def channel(self, names: list[str], type_name: str, direction: str,
                values: ctypes.Array | None = None) -> Channel:
        """A prepared :class:`Channel` to ``get`` or ``set`` ``names`` (all of ``type_name``).

        ``values``, a ctypes array of ``len(names)`` elements of the type, holds the values
        (default: a new one).
        """
        return Channel(self, names, type_name, direction, values)

    # -- stepping ---------------------------------------------------------------
    def terminated(self) -> bool:
        """fmi2GetBooleanStatus(fmi2Terminated): the FMU asks to end the simulation."""
        status = self._call("fmi2GetBooleanStatus", fmi2Terminated, ctypes.byref(self._terminated),
                            check=False)
        return status == OK and bool(self._terminated.value)

    def last_successful_time(self) -> float | None:
        """fmi2GetRealStatus(fmi2LastSuccessfulTime), or None if the FMU cannot tell it."""
        value = fmi2Real()
        status = self._call("fmi2GetRealStatus", fmi2LastSuccessfulTime, ctypes.byref(value), check=False)
        return float(value.value) if status == OK else None

    # -- FMU state ----------------------------------------------------------------
    #: The state handle's type and the suffix of the state functions (FMI 3 writes ``FMUState``).
    STATE_TYPE, STATE = fmi2FMUstate, "FMUstate"

    def get_state(self) -> fmi2FMUstate:
        """fmi2GetFMUstate into a new state handle (free it with :meth:`free_state`)."""
        state = self.STATE_TYPE()
        self._call(f"{self.PREFIX}Get{self.STATE}", ctypes.byref(state))
        return state

    def set_state(self, state: fmi2FMUstate) -> None:
        """fmi2SetFMUstate."""
        self._call(f"{self.PREFIX}Set{self.STATE}", state)

    def free_state(self, state: fmi2FMUstate) -> None:
        """fmi2FreeFMUstate."""
        self._call(f"{self.PREFIX}Free{self.STATE}", ctypes.byref(state))

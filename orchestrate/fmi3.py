"""FMI 3.0 Co-Simulation instances, behind the one choke point of :class:`orchestrate.fmu.Slave`.

:class:`Slave3` is what :func:`orchestrate.instances.new_instance` makes of an FMI 3 FMU: the same
interface as an FMI 2 instance (set-up by name, prepared channels, a raw step
function, state), on the library that fmpy's :class:`fmpy.fmi3.FMU3Slave`
loads.  Every call goes through :meth:`Slave._call
<orchestrate.fmu.Slave._call>`, so a status worse than warning is an
:class:`~orchestrate.errors.FMUError` for both versions, and a function the
binary does not export (an FMU implementing part of the API) is a
:class:`~orchestrate.errors.MissingFunctionError` naming it, never an abort.

Capabilities are negotiated from the modelDescription: an instance asks for
Event Mode (``eventModeUsed``) only if its FMU declares ``hasEventMode`` and the
master asks for it, and allows early return (``earlyReturnAllowed``) only if the
FMU declares ``mightReturnEarlyFromDoStep`` and the master asks for it.  Without
Event Mode an FMU handles its own events inside ``fmi3DoStep`` (FMI 3.0,
section 4.2), so each communication point is one ``fmi3DoStep``, as for FMI 2;
with it, the master meets every Event-Mode instance at each event
(:mod:`orchestrate.events`).

``fmi3DoStep`` reports through out-arguments what FMI 2 reports through status
queries; :meth:`Slave3.do_step_function` maps them onto the FMI 2 protocol the
master algorithms speak: ``terminateSimulation`` is ``fmi2Discard`` with
``fmi2Terminated`` (the run ends at ``lastSuccessfulTime``, as an FMI 2 FMU that
ends the run does), and an early return the instance did not allow is an error.
"""

from __future__ import annotations

import ctypes
import math

from fmpy.fmi3 import (FMU3Slave, fmi3Binary, fmi3Boolean, fmi3FMUState, fmi3Float64,
                       fmi3IntermediateUpdateCallback, fmi3LogMessageCallback, fmi3ValueReference)

from .errors import FMUError
from .fmi_types import FMI3_C_TYPES
from .interfaces import MODEL_EXCHANGE
from .fmu import _INSTANCES, _KEYS, DISCARD, ERROR, WARNING, Channel, Clock, FMUFile, Slave
from .strings import copying_get
from .values import BadValueError, to_fmi
from .variables import VariableInfo, element_names

#: FMI 3 type of the get/set calls of each variable type (``Real`` is how ports name a Float64).
_CALL_TYPES = {"Real": "Float64", "Enumeration": "Int64"}


def call_type(type_name: str) -> str:
    """The FMI 3 type whose get/set calls serve variables of ``type_name`` (an Enumeration is an Int64)."""
    return _CALL_TYPES.get(type_name, type_name)


class _Absent:
    """Stands for a function the library lacks while fmpy prepares its functions."""


class _LenientDLL:
    """A library whose missing functions are listed instead of raising (see :class:`_Library`)."""

    def __init__(self, dll: ctypes.CDLL) -> None:
        self._dll = dll
        self.missing: list[str] = []

    def __getattr__(self, name: str):
        try:
            return getattr(self._dll, name)
        except AttributeError:
            self.missing.append(name)
            return _Absent()


class _Library(FMU3Slave):
    """fmpy's FMU3Slave whose binary may lack FMI functions: ``missing`` lists them.

    fmpy prepares every FMI 3 function when it loads the library and fails on
    the first one missing; here a missing function is left out, and calling it
    is an error naming it (:meth:`orchestrate.fmu.Slave._function`).
    """

    def _loadFunctions(self) -> None:
        real = self.dll
        self.dll = _LenientDLL(real)
        try:
            super()._loadFunctions()
        finally:
            self.missing = self.dll.missing
            self.dll = real
        for name in self.missing:
            self._functions.pop(name, None)


def _log(environment, status, category, message) -> None:
    """The one FMI 3 logger of the process: finds the instance from its instanceEnvironment."""
    slave = _INSTANCES.get(environment or 0)
    if slave is not None:
        slave.log(b"", status, category, message)


_LOGGER = fmi3LogMessageCallback(_log)
_NO_INTERMEDIATE_UPDATE = fmi3IntermediateUpdateCallback()


def _plain(slave: "Slave3", call: str, *argtypes):
    """The C function ``call`` of ``slave``'s library declared with ``argtypes``, for the stepping loop.

    The raw calls of channels and steps pass prepared pointers as ``c_void_p``
    addresses: ctypes converts them with fewer checks than fmpy's typed pointers.
    """
    function = slave.dll._FuncPtr((call, slave.dll))
    function.argtypes, function.restype = argtypes, ctypes.c_int
    return function


def _address(obj) -> ctypes.c_void_p:
    """The address of ctypes object ``obj`` (kept alive by its owner), as an argument of :func:`_plain`."""
    return ctypes.c_void_p(ctypes.addressof(obj))


class _NValues:
    """``f(component, vrs, n, values)`` over the FMI 3 get or set ``raw``, with ``nValues = n``.

    A prepared channel of scalars calls ``raw`` itself with ``nValues`` among its
    arguments (:meth:`Slave3.channel`); set-up by name goes through this.
    """

    __slots__ = ("raw",)

    def __init__(self, raw) -> None:
        self.raw = raw

    def __call__(self, component, vrs, n, values) -> int:
        return self.raw(component, vrs, n, values, n)


class BinaryValues(list):
    """The values of a Binary channel: one ``bytes`` a variable, owned by orchestrate."""

    def __init__(self, n: int) -> None:
        super().__init__([b""] * n)


def _binary_transfer(raw, direction: str, n: int):
    """``f(component, vrs, n, values)`` over fmi3GetBinary / fmi3SetBinary for :class:`BinaryValues`."""
    sizes = (ctypes.c_size_t * n)()
    pointers = (fmi3Binary * n)()
    if direction == "get":
        def get(component, vrs, k, values) -> int:
            status = raw(component, vrs, k, sizes, pointers, k)
            if status <= WARNING:  # copied at once: the FMU owns its bytes only until the next call
                values[:] = [ctypes.string_at(pointers[i], sizes[i]) for i in range(k)]
            return status
        return get

    def put(component, vrs, k, values) -> int:
        for i, data in enumerate(values):  # ``values`` keeps each bytes object alive
            sizes[i] = len(data)
            pointers[i] = ctypes.cast(ctypes.c_char_p(data), fmi3Binary)
        return raw(component, vrs, k, sizes, pointers, k)
    return put


def _element_transfer(slave: "Slave3", raw, get, direction: str, infos: list[VariableInfo], c_type):
    """``f(component, vrs, n, values)`` for a channel whose variables include array elements.

    The FMU gets and sets whole arrays: the call transfers every array named (and
    every scalar) into a buffer of all their values, and each channel value is the
    element at its place.  A set writes the arrays' other elements back unchanged
    (read from the FMU at the first set).
    """
    references, offsets, total = [], {}, 0
    for info in infos:
        if info.value_reference not in offsets:
            owner = slave.fmu.variables[info.array] if info.array else info
            offsets[info.value_reference] = total
            references.append(info.value_reference)
            total += math.prod(owner.shape) if owner.shape else 1
    places = [offsets[info.value_reference] + (info.element or 0) for info in infos]
    vrs = (fmi3ValueReference * len(references))(*references)
    buffer = (c_type * total)()
    if direction == "get":
        def gather(component, _vrs, _n, values) -> int:
            status = raw(component, vrs, len(references), buffer, total)
            if status <= WARNING:
                for k, place in enumerate(places):
                    values[k] = buffer[place]
            return status
        return gather

    read = []

    def scatter(component, _vrs, _n, values) -> int:
        if not read:  # the elements no channel value covers keep the FMU's values
            status = get(component, vrs, len(references), buffer, total)
            if status > WARNING:
                return status
            read.append(True)
        for k, place in enumerate(places):
            buffer[place] = values[k]
        return raw(component, vrs, len(references), buffer, total)
    return scatter


class Slave3(Slave):
    """One instance of an FMI 3.0 Co-Simulation FMU (see the module docstring).

    Parameters
    ----------
    fmu : FMUFile
        An FMI 3 FMU.
    name : str
        Instance name (used in messages and results).
    event_mode : bool
        Ask for Event Mode; granted only if the FMU declares ``hasEventMode``.
    early_return : bool
        Allow early return from ``fmi3DoStep``; granted only if the FMU declares
        ``mightReturnEarlyFromDoStep``.
    """

    FMI_VERSION = 3
    PREFIX = "fmi3"
    DO_STEP = "fmi3DoStep"
    STATE_TYPE, STATE = fmi3FMUState, "FMUState"

    def __init__(self, fmu: FMUFile, name: str, event_mode: bool = False,
                 early_return: bool = False) -> None:
        self._begin(fmu, name)
        #: Event Mode granted (``eventModeUsed``) and early return allowed (``earlyReturnAllowed``).
        self.event_mode = bool(event_mode and fmu.has_event_mode)
        self.early_return = bool(early_return and fmu.might_return_early)
        self._experiment = (0.0, None, None)
        #: The ``nextEventTime`` the FMU published last (Event Mode only), or None.
        self.next_event_time: float | None = None
        self._fmu3 = self._load(_Library)
        self.dll = self._fmu3.dll
        self._key = next(_KEYS)
        _INSTANCES[self._key] = self
        # the same instantiation for either interface, with the Co-Simulation flags only for that one
        call = "fmi3InstantiateModelExchange" if fmu.interface == MODEL_EXCHANGE else "fmi3InstantiateCoSimulation"
        resources = (fmu.unzip_dir.rstrip("/\\") + "/resources/").encode("utf-8")
        head = (name.encode("utf-8"), fmu.description.guid.encode("utf-8"), resources,
                fmi3Boolean(False), fmi3Boolean(True))
        tail = (ctypes.c_void_p(self._key), _LOGGER)
        self.component = self._function(call)(*head, *tail) if fmu.interface == MODEL_EXCHANGE else \
            self._function(call)(*head, fmi3Boolean(self.event_mode), fmi3Boolean(self.early_return),
                                 (fmi3ValueReference * 0)(), 0, *tail, _NO_INTERMEDIATE_UPDATE)
        if not self.component:
            self.component = None
            raise FMUError(name, call, 0.0, "failed", self.messages)
        self._prepare_step()

    def _prepare_step(self) -> None:
        """The raw step function and its out-arguments, made once.

        The out-arguments ``terminateSimulation``, ``earlyReturn`` and
        ``eventHandlingNeeded`` are the first three bytes of one block, so that one
        read of :attr:`step_flags` tells whether a step needs :meth:`step_status`.
        """
        self._function("fmi3DoStep")  # a MissingFunctionError if the binary lacks it
        pointer = ctypes.c_void_p
        raw = _plain(self, "fmi3DoStep", pointer, fmi3Float64, fmi3Float64, fmi3Boolean,
                     pointer, pointer, pointer, pointer)
        self._flags = (ctypes.c_uint8 * 4)()
        self._terminate, self._early, self._event = (fmi3Boolean.from_buffer(self._flags, k) for k in range(3))
        self._last = fmi3Float64()
        # the master may set an earlier state (adaptive, rollback) only where the FMU can
        no_set_prior = fmi3Boolean(not self.fmu.can_get_set_state)
        arguments = (no_set_prior, *map(_address, (self._event, self._terminate, self._early, self._last)))
        #: The raw step, ``function(component, t, h, *arguments)``: (fmi3DoStep, arguments, flags);
        #: its status, or a nonzero ``flags.value`` (terminateSimulation, or an earlyReturn
        #: not allowed), needs :meth:`step_status`.
        self.raw_step = (raw, arguments, self._terminate if self.early_return else
                         ctypes.c_uint16.from_buffer(self._flags))

        def do_step(component, t: float, h: float, _flag=None) -> int:
            return self.step_status(raw(component, t, h, *arguments))

        #: fmi3DoStep(component, t, h, ignored) -> status, called as fmi2DoStep is.
        self.do_step_function = do_step

    def step_status(self, status: int) -> int:
        """The FMI 2 status of an fmi3DoStep that returned ``status`` with its out-arguments.

        ``terminateSimulation`` is fmi2Discard (with fmi2Terminated, see :meth:`terminated`);
        an early return the instance did not allow is an error.
        """
        if status <= WARNING:
            if self._terminate.value:
                return DISCARD  # read as fmi2Discard + fmi2Terminated: see terminated()
            if self._early.value and not self.early_return:
                self.log(b"", ERROR, b"orchestrate", b"fmi3DoStep returned early although "
                         b"earlyReturnAllowed was false")
                return ERROR
        return status

    # -- life cycle -----------------------------------------------------------
    def setup_experiment(self, start: float, stop: float | None = None,
                         tolerance: float | None = None) -> None:
        """Keep the experiment for fmi3EnterInitializationMode; the clock starts at ``start``."""
        self.clock = Clock(start)
        self._experiment = (start, stop, tolerance)

    def enter_initialization_mode(self) -> None:
        """fmi3EnterInitializationMode with the experiment of :meth:`setup_experiment`."""
        start, stop, tolerance = self._experiment
        self._call("fmi3EnterInitializationMode", fmi3Boolean(tolerance is not None), tolerance or 0.0,
                   start, fmi3Boolean(stop is not None), stop if stop is not None else 0.0)

    def exit_initialization_mode(self) -> None:
        """fmi3ExitInitializationMode; with Event Mode, the first event iteration and Step Mode."""
        super().exit_initialization_mode()
        if self.event_mode:
            self.next_event_time = self.update_discrete_states_to_settle()
            self.enter_step_mode()

    def enter_event_mode(self) -> None:
        """fmi3EnterEventMode."""
        self._call("fmi3EnterEventMode")

    def enter_step_mode(self) -> None:
        """fmi3EnterStepMode."""
        self._call("fmi3EnterStepMode")

    @property
    def returned_early(self) -> bool:
        """The last fmi3DoStep's ``earlyReturn``."""
        return bool(self._early.value)

    @property
    def event_needed(self) -> bool:
        """The last fmi3DoStep's ``eventHandlingNeeded``."""
        return bool(self._event.value)

    def update_discrete_states(self) -> tuple[bool, bool, float | None]:
        """fmi3UpdateDiscreteStates: (needs another pass, terminate, next event time or None)."""
        flags = [fmi3Boolean() for _ in range(5)]
        next_time = fmi3Float64()
        self._call("fmi3UpdateDiscreteStates", *(ctypes.byref(f) for f in flags), ctypes.byref(next_time))
        again, terminate, _, _, defined = (f.value for f in flags)
        return bool(again), bool(terminate), float(next_time.value) if defined else None

    def update_discrete_states_to_settle(self, passes: int = 100) -> float | None:
        """Call fmi3UpdateDiscreteStates until the FMU needs no other pass; its next event time.

        Raises
        ------
        FMUError
            The FMU still needs a pass after ``passes`` of them.
        """
        for _ in range(passes):
            again, _, next_time = self.update_discrete_states()
            if not again:
                return next_time
        self.messages.append(self._note(f"needs another fmi3UpdateDiscreteStates after {passes} passes"))
        raise FMUError(self.name, "fmi3UpdateDiscreteStates", self.time, "never settles", self.messages[-20:])

    def _note(self, text: str):
        from .errors import LogMessage

        return LogMessage(self.name, "error", "orchestrate", text)

    def free(self) -> None:
        """fmi3FreeInstance (not after fmi3Fatal: see :meth:`orchestrate.fmu.Slave.free`)."""
        if self.component is not None and not self.fatal:
            self._function("fmi3FreeInstance")(self.component)
        self.component = None
        _INSTANCES.pop(self._key, None)

    # -- values by name (set-up) ------------------------------------------------
    def _vr(self, name: str) -> tuple[VariableInfo, str, fmi3ValueReference]:
        info = self.fmu.variable(name)
        if info.shape:
            raise BadValueError(f"{self.name}.{name} is an array {info.shape}: set and get its "
                                f"elements ({', '.join(element_names(name, info.shape)[:2])}, ...)")
        return info, call_type(info.type), fmi3ValueReference(info.value_reference)

    def set(self, values: dict[str, object]) -> None:
        """Set variables by name, each value converted to its variable's type (see :meth:`Slave.set`)."""
        for name, value in values.items():
            info, fmi_type, vr = self._vr(name)
            try:
                typed = to_fmi(info.type, value)
            except BadValueError as error:
                raise BadValueError(f"{self.name}.{name}: {error}") from None
            call, function, new_values = self.transfer(fmi_type, "set", 1, [name])
            holder = new_values()
            holder[0] = typed.encode("utf-8") if fmi_type == "String" else typed
            self._check(call, function(self.component, ctypes.byref(vr), 1, holder))

    def get(self, names: list[str]) -> dict[str, object]:
        """Get variables by name, as Python values (bytes for a Binary)."""
        result = {}
        for name in names:
            _, fmi_type, vr = self._vr(name)
            call, function, new_values = self.transfer(fmi_type, "get", 1, [name])
            holder = new_values()
            self._check(call, function(self.component, ctypes.byref(vr), 1, holder))
            value = holder[0]
            if fmi_type == "String":
                value = (value or b"").decode("utf-8")
            result[name] = value
        return result

    def transfer(self, type_name: str, direction: str, n: int,
                 names: list[str] | None = None) -> tuple[str, object, object]:
        """How a channel of ``n`` scalar variables of ``type_name`` gets or sets them
        (see :meth:`orchestrate.fmu.Slave.transfer`): fmi3Get/Set with ``nValues = n``.

        Elements of arrays among ``names`` (the channel's variables) are gathered from,
        or scattered into, their whole arrays (:func:`_element_transfer`).
        """
        fmi_type = call_type(type_name)
        call = f"fmi3{'Get' if direction == 'get' else 'Set'}{fmi_type}"
        raw = self._function(call)
        infos = [self.fmu.variables[name] for name in names or ()]
        if any(info.array for info in infos):
            if fmi_type in ("String", "Binary"):
                raise BadValueError(f"{self.name}: elements of {fmi_type} arrays cannot be "
                                    "transferred: orchestrate transfers numeric array elements only")
            get = raw if direction == "get" else self._function(f"fmi3Get{fmi_type}")
            return call, _element_transfer(self, raw, get, direction, infos, FMI3_C_TYPES[fmi_type]), \
                (FMI3_C_TYPES[fmi_type] * n)
        if fmi_type == "Binary":
            return call, _binary_transfer(raw, direction, n), lambda: BinaryValues(n)

        function = _NValues(raw)
        if fmi_type == "String" and direction == "get":
            function = copying_get(function, n)
        return call, function, (FMI3_C_TYPES[fmi_type] * n)

    def channel(self, names: list[str], type_name: str, direction: str,
                values: ctypes.Array | None = None) -> Channel:
        """A prepared :class:`~orchestrate.fmu.Channel` (see :meth:`orchestrate.fmu.Slave.channel`);
        one of scalars calls its C function itself: (vrs, nValueReferences, values, nValues)."""
        channel = Channel(self, names, type_name, direction, values)
        if isinstance(channel._function, _NValues):
            pointer, size = ctypes.c_void_p, ctypes.c_size_t
            raw = _plain(self, channel._call, pointer, pointer, size, pointer, size)
            channel.call = (raw, (self.component, _address(channel.vrs), channel.size,
                                  _address(channel.values), channel.size), channel)
        return channel

    # -- stepping ---------------------------------------------------------------
    def terminated(self) -> bool:
        """The last fmi3DoStep's ``terminateSimulation``."""
        return bool(self._terminate.value)

    def last_successful_time(self) -> float | None:
        """The last fmi3DoStep's ``lastSuccessfulTime``."""
        return float(self._last.value)

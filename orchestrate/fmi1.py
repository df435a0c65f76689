"""Instances of FMI 1.0 Co-Simulation FMUs, behind the interface of an FMI 2 :class:`~orchestrate.fmu.Slave`.

FMI 1.0 differs from 2.0 in what the master sees only in a few places, which
:class:`Slave1` translates:

- every function of the library carries the model identifier as a prefix
  (``lag_fmiDoStep``), and the functions are named ``fmiXxx``;
- there is no initialization mode: parameters and start values are set after
  ``fmiInstantiateSlave``, then ``fmiInitializeSlave`` initializes (called by
  :meth:`Slave1.enter_initialization_mode`; :meth:`Slave1.exit_initialization_mode`
  does nothing); there is no tolerance;
- an ``fmiBoolean`` is a ``char`` (an FMI 2 one an ``int``);
- there is no FMU state, and no ``fmiTerminated`` status: an FMU cannot end the
  run the way an FMI 2 FMU does (fmiDiscard is a failure of its step).

fmpy's ``FMU1Slave`` loads the library; orchestrate then calls its functions
itself, as for FMI 2.
"""

from __future__ import annotations

import ctypes
from ctypes import POINTER, c_char, c_char_p, c_double, c_int, c_size_t, c_ubyte, c_uint, c_void_p

from fmpy.fmi1 import FMU1Slave, defaultCallbacks, fmi1CallbackFunctions, fmi1CallbackLoggerTYPE, fmi1True

from .errors import FMUError, MissingFunctionError
from .fmu import _INSTANCES, _LOGGER, Clock, FMUFile, Slave, _install_proxy, call_type
from .strings import copying_get

#: The C type of each FMI 1.0 type's values (an fmiBoolean is a char, read as a number).
C_TYPES = {"Real": c_double, "Integer": c_int, "Boolean": c_ubyte, "String": c_char_p}
#: fmiGetRealStatus's kind fmiLastSuccessfulTime.
LAST_SUCCESSFUL_TIME = 2
#: The argument types of the FMI 1.0 calls :meth:`Slave1._call` makes (all return an fmiStatus).
ARGUMENT_TYPES = {
    "fmiInitializeSlave": (c_void_p, c_double, c_char, c_double),
    "fmiTerminateSlave": (c_void_p,), "fmiResetSlave": (c_void_p,),
    "fmiGetRealStatus": (c_void_p, c_int, POINTER(c_double)),
}


class Slave1(Slave):
    """One instance of an FMI 1.0 Co-Simulation FMU (:func:`orchestrate.instances.new_instance` makes one).

    Parameters
    ----------
    fmu : FMUFile
        The FMU (FMI 1.0, Co-Simulation).
    name : str
        Instance name (in messages and results).

    Raises
    ------
    FMULoadError
        The library cannot be loaded.
    FMUError
        fmiInstantiateSlave failed (the FMU's messages).
    """

    FMI_VERSION = 1
    PREFIX = "fmi"
    DO_STEP = "fmiDoStep"

    def __init__(self, fmu: FMUFile, name: str) -> None:
        self._begin(fmu, name)
        self._fmu1 = self._load(FMU1Slave)
        self.dll = self._fmu1.dll
        self._experiment: tuple[float, float | None] = (0.0, None)
        callbacks = fmi1CallbackFunctions()
        # the one process-wide logger, as FMI 2 instances have it: it finds this instance by the
        # component the FMU passes (NULL while it is being instantiated)
        callbacks.logger = ctypes.cast(_LOGGER, fmi1CallbackLoggerTYPE)
        callbacks.allocateMemory = defaultCallbacks.allocateMemory
        callbacks.freeMemory = defaultCallbacks.freeMemory
        _install_proxy(callbacks)
        self._callbacks = callbacks
        self._key = 0
        _INSTANCES[0] = self
        try:
            self._fmu1.instantiate(functions=callbacks, loggingOn=True)
        except Exception:
            self._fmu1.component = None
        finally:
            _INSTANCES.pop(0, None)
        if not self._fmu1.component:
            raise FMUError(name, "fmiInstantiateSlave", 0.0, "failed", self.messages)
        self.component = self._fmu1.component
        self._key = self.component
        _INSTANCES[self._key] = self
        step = self._raw("fmiDoStep", c_void_p, c_double, c_double, c_char)
        #: The raw step, ``function(component, t, h, newStep)``: (fmiDoStep, (fmiTrue,), no flags).
        self.raw_step = (step, (fmi1True,), None)
        self.do_step_function = step

    def _raw(self, call: str, *argtypes):
        """A new ctypes function of FMI 1.0 function ``call`` of the library, with ``argtypes``.

        Raises
        ------
        MissingFunctionError
            The binary does not export it.
        """
        try:
            function = self.dll[f"{self.fmu.model_identifier}_{call}"]
        except AttributeError:
            raise MissingFunctionError(self.name, call, self.time) from None
        function.argtypes, function.restype = list(argtypes), c_int
        return function

    def _function(self, call: str):
        """The FMI 1.0 function ``call`` of :data:`ARGUMENT_TYPES` (``fmiInitializeSlave``)."""
        return self._raw(call, *ARGUMENT_TYPES[call])

    # -- life cycle -----------------------------------------------------------
    def setup_experiment(self, start: float, stop: float | None = None,
                         tolerance: float | None = None) -> None:
        """Keep the experiment for fmiInitializeSlave (FMI 1.0 takes no tolerance); the clock starts
        at ``start``."""
        self.clock = Clock(start)
        self._experiment = (start, stop)

    def enter_initialization_mode(self) -> None:
        """fmiInitializeSlave with the experiment of :meth:`setup_experiment`, the start values being
        set; an error-status log message also counts as failure."""
        start, stop = self._experiment
        self._initialization_call("fmiInitializeSlave", start, fmi1True if stop is not None else b"\x00",
                                  0.0 if stop is None else stop)

    def exit_initialization_mode(self) -> None:
        """Nothing: FMI 1.0 has no initialization mode (see :meth:`enter_initialization_mode`)."""

    def terminate(self) -> None:
        """fmiTerminateSlave (errors ignored: used while cleaning up)."""
        if not self.fatal:
            self._call("fmiTerminateSlave", check=False)

    def reset(self) -> None:
        """fmiResetSlave: back to the state right after instantiation."""
        self._call("fmiResetSlave")
        self.messages.clear()

    def free(self) -> None:
        """fmiFreeSlaveInstance (not after fmiFatal, see :meth:`orchestrate.fmu.Slave.free`)."""
        if self.component is not None and not self.fatal:
            free = self._raw("fmiFreeSlaveInstance", c_void_p)
            free.restype = None
            free(self.component)
        self.component = None
        _INSTANCES.pop(self._key, None)

    # -- values -------------------------------------------------------------------
    def transfer(self, type_name: str, direction: str, n: int,
                 names: list[str] | None = None) -> tuple[str, object, object]:
        """How a :class:`~orchestrate.fmu.Channel` of ``n`` variables of ``type_name`` gets or sets them
        (see :meth:`orchestrate.fmu.Slave.transfer`): fmiGetReal, fmiSetBoolean, ..."""
        fmi_type = call_type(type_name)
        c_type = C_TYPES[fmi_type]
        call = f"{'fmiGet' if direction == 'get' else 'fmiSet'}{fmi_type}"
        function = self._raw(call, c_void_p, POINTER(c_uint), c_size_t, POINTER(c_type))
        if fmi_type == "String" and direction == "get":
            function = copying_get(function, n)
        return call, function, (c_type * n)

    # -- stepping -------------------------------------------------------------------
    def terminated(self) -> bool:
        """False: FMI 1.0 has no fmiTerminated status, an FMU cannot end the run."""
        return False

    def last_successful_time(self) -> float | None:
        """fmiGetRealStatus(fmiLastSuccessfulTime), or None if the FMU cannot tell it."""
        value = c_double()
        status = self._call("fmiGetRealStatus", LAST_SUCCESSFUL_TIME, ctypes.byref(value), check=False)
        return float(value.value) if status == 0 else None

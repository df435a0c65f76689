"""Model Exchange FMUs as instances of a co-simulation: orchestrate integrates them.

An instance of an FMU run through Model Exchange (``System.add(..., interface=
"model_exchange")``, or an FMU that has no Co-Simulation interface; see
:mod:`orchestrate.interfaces`) is a :class:`ModelExchangeSlave` (FMI 2.0) or a
:class:`ModelExchangeSlave3` (FMI 3.0), made by :func:`orchestrate.instances.new_instance`.
It presents the master the interface of a Co-Simulation instance (set-up by name, prepared
channels, ``do_step_function(component, t, h, flag) -> status``, FMU state,
``terminated`` and ``last_successful_time``), so the executor, the algorithms and the
recorder treat it as any other instance.  Its step integrates the FMU's continuous states
from ``t`` to ``t + h`` with the inputs the master set (held over the step) on fmpy's CVode
(:mod:`orchestrate.integrator`), and handles the FMU's events within it as
``fmpy.simulate_fmu`` does:

- **state events**: a sign change of an event indicator, located by CVode's root finding;
- **time events**: the integration stops exactly at the ``nextEventTime`` the FMU gave;
- **step events**: ``completedIntegratorStep`` asking for Event Mode, called after each
  integration (each time CVode returns), where the FMU needs it;
- at each event, Event Mode and ``newDiscreteStates`` / ``fmi3UpdateDiscreteStates``
  repeated until the FMU needs no other pass, then Continuous-Time Mode and a restart of
  the integrator from the states after the event.

A discrete input (an Integer, Boolean, String or discrete Real) set between steps is set
in Event Mode and the step begins with an event iteration; a change of a continuous input
restarts the integrator at the communication point (the input jumps there).  An FMU that
asks to terminate ends the run at that time, as a Co-Simulation FMU's ``fmi2Discard`` with
``fmi2Terminated`` does.

The integrator's tolerance is the experiment's (``setup_experiment``'s ``tolerance``), else
the FMU's DefaultExperiment tolerance, else :data:`orchestrate.integrator.DEFAULT_TOLERANCE`.

Such an instance is recognised by ``slave.INTERFACE == "model_exchange"``
(:data:`orchestrate.interfaces.MODEL_EXCHANGE`): its ``do_step_function`` is Python, not
an FMI function, so an executor that calls the FMU's C step function itself must leave it
to the Python executor.
"""

from __future__ import annotations

import ctypes
import math
from pathlib import Path

from fmpy import sharedLibraryExtension
from fmpy.fmi2 import FMU2Model, fmi2Boolean, fmi2EventInfo
from fmpy.fmi3 import fmi3Boolean

from .errors import FMUError, LogMessage
from .fmi3 import Slave3
from .fmu import DISCARD, OK, Channel, FMUFile, Slave
from .integrator import DEFAULT_TOLERANCE, Integrator
from .interfaces import MODEL_EXCHANGE

#: Passes of event iteration after which an FMU that still needs one fails.
MAX_PASSES = 100
#: Two times closer than this, relative to max(1, |t|), are one time (a time event at a
#: communication point is handled there).
TIME_MATCH = 1e-12

_INITIAL, _EVENT, _CONTINUOUS = "initial", "event", "continuous time"


def _same_time(a: float, b: float) -> bool:
    return abs(a - b) <= TIME_MATCH * max(1.0, abs(a), abs(b))


#: The Model Exchange functions an instance calls besides those of set-up, values and state.
REQUIRED_FUNCTIONS = {
    version: (instantiate, *(f"fmi{version}{name}" for name in (
        "EnterEventMode", update, "EnterContinuousTimeMode", "CompletedIntegratorStep", "SetTime",
        "SetContinuousStates", derivatives, "GetEventIndicators", "GetContinuousStates",
        "GetNominalsOfContinuousStates")))
    for version, instantiate, update, derivatives in (
        (2, "fmi2Instantiate", "NewDiscreteStates", "GetDerivatives"),
        (3, "fmi3InstantiateModelExchange", "UpdateDiscreteStates", "GetContinuousStateDerivatives"))}


def missing_functions(fmu: FMUFile) -> str | None:
    """Why the binary of ``fmu``, opened for Model Exchange, cannot run through it (one line), or None.

    Checks that the library (which must load: :meth:`~orchestrate.fmu.FMUFile.binary_problem`)
    exports every function of :data:`REQUIRED_FUNCTIONS`.
    """
    library = ctypes.CDLL(str(Path(fmu.unzip_dir) / "binaries" / fmu.library_platform /
                              f"{fmu.model_identifier}{sharedLibraryExtension}"))
    lacking = [name for name in REQUIRED_FUNCTIONS[fmu.fmi_version] if not hasattr(library, name)]
    if not lacking:
        return None
    return (f"{fmu.path.name} declares Model Exchange but its binary lacks {', '.join(lacking[:3])}"
            f"{', ...' if len(lacking) > 3 else ''}: export the FMU with its Model Exchange functions")


def default_tolerance(fmu: FMUFile) -> float:
    """The tolerance of an instance whose experiment sets none: the DefaultExperiment's, else
    :data:`~orchestrate.integrator.DEFAULT_TOLERANCE`."""
    experiment = fmu.description.defaultExperiment
    tolerance = experiment.tolerance if experiment is not None else None
    return float(tolerance) if tolerance else DEFAULT_TOLERANCE


class ModelExchangeStepping:
    """The step of a Model Exchange instance (see the module docstring), for either FMI version.

    Mixed into a Co-Simulation instance class of one FMI version, whose set-up by name,
    channels, state and life cycle it keeps; it needs from that version
    :meth:`update_discrete_states`, :meth:`enter_event_mode`, :attr:`BOOLEAN`,
    :attr:`DERIVATIVES` and :attr:`UPDATE_DISCRETE_STATES`.
    """

    INTERFACE = MODEL_EXCHANGE
    #: Its step, in messages.
    DO_STEP = "the Model Exchange step (CVode)"
    #: The C type of the FMI Boolean.
    BOOLEAN: type = fmi2Boolean
    #: The FMI functions of the state derivatives and of event iteration.
    DERIVATIVES, UPDATE_DISCRETE_STATES = "fmi2GetDerivatives", "fmi2NewDiscreteStates"

    def _prepare_step(self) -> None:
        """The step function and what it needs, made once."""
        description = self.fmu.description
        #: Numbers of continuous states and of event indicators.
        self.n_states = int(description.numberOfContinuousStates or 0)
        self.n_indicators = int(description.numberOfEventIndicators or 0)
        self._needs_completed_step = bool(description.modelExchange.needsCompletedIntegratorStep)
        #: The integrator's relative tolerance.
        self.tolerance = default_tolerance(self.fmu)
        self._no_set_prior = self.BOOLEAN(not self.fmu.can_get_set_state)
        self._enter, self._terminate = self.BOOLEAN(), self.BOOLEAN()
        self._discrete = {name for name, info in self.fmu.variables.items() if info.variability != "continuous"}
        self._span = (0.0, None)
        self._integrator: Integrator | None = None
        self._begin_run()
        #: ``f(component, t, h, flag) -> status``, called as fmi2DoStep is.
        self.do_step_function = self._do_step

    def _begin_run(self) -> None:
        """The bookkeeping of an instance that has not left initialization."""
        self._mode = _INITIAL
        self._pending = False   # values set in Event Mode since its last event iteration
        self._restart = True    # the integrator must start again at the next step
        self._ended_at: float | None = None
        #: The FMU's next time event, or None.
        self.next_event_time: float | None = None

    # -- FMI calls on arrays of states -------------------------------------------------------
    def _array_call(self, call: str):
        function = self._function(call)

        def run(pointer, n: int) -> None:
            self._check(call, function(self.component, pointer, ctypes.c_size_t(n)))
        return run

    def _new_integrator(self, start: float) -> Integrator:
        prefix = self.PREFIX
        set_time = self._function(f"{prefix}SetTime")

        def at(t: float) -> None:
            self._check(f"{prefix}SetTime", set_time(self.component, ctypes.c_double(t)))

        begin, stop = self._span
        return Integrator(self.name, self.n_states, self.n_indicators,
                          self._array_call(f"{prefix}GetContinuousStates"),
                          self._array_call(f"{prefix}SetContinuousStates"),
                          self._array_call(self.DERIVATIVES),
                          self._array_call(f"{prefix}GetEventIndicators"),
                          self._array_call(f"{prefix}GetNominalsOfContinuousStates"),
                          at, start, self.tolerance,
                          (stop - begin) / 50 if stop is not None and stop > begin else math.inf)

    # -- life cycle ---------------------------------------------------------------------------
    def setup_experiment(self, start: float, stop: float | None = None,
                         tolerance: float | None = None) -> None:
        """The experiment (see :meth:`orchestrate.fmu.Slave.setup_experiment`); ``tolerance``
        (None: :func:`default_tolerance`) is also the integrator's."""
        super().setup_experiment(start, stop, tolerance)
        self._span = (start, stop)
        self.tolerance = float(tolerance) if tolerance is not None else default_tolerance(self.fmu)

    def exit_initialization_mode(self) -> None:
        """Leave initialization mode into Event Mode and iterate the initial event."""
        super().exit_initialization_mode()
        self._mode = _EVENT
        if self._settle():
            self._ended_at = self._span[0]

    def reset(self) -> None:
        """Back to the state right after instantiation (see :meth:`orchestrate.fmu.Slave.reset`)."""
        super().reset()
        self._integrator = None
        self._begin_run()

    def free(self) -> None:
        """Free the instance and its integrator."""
        self._integrator = None
        super().free()

    # -- values: a discrete input is set in Event Mode -------------------------------------------
    def _before_set(self, names) -> None:
        if self._mode == _CONTINUOUS and any(name in self._discrete for name in names):
            self.enter_event_mode()
            self._mode = _EVENT

    def _after_set(self) -> None:
        self._restart = True
        if self._mode == _EVENT:
            self._pending = True

    def set(self, values: dict[str, object]) -> None:
        """Set variables by name (see :meth:`orchestrate.fmu.Slave.set`), a discrete one in Event Mode."""
        self._before_set(values)
        super().set(values)
        self._after_set()

    def transfer(self, type_name: str, direction: str, n: int,
                 names: list[str] | None = None) -> tuple[str, object, object]:
        """The transfer of a channel (see :meth:`orchestrate.fmu.Slave.transfer`); a set is made
        in Event Mode if it sets a discrete variable, and restarts the integrator."""
        call, function, new_values = super().transfer(type_name, direction, n, names)
        if direction != "set":
            return call, function, new_values
        names = list(names or ())

        def setting(component, vrs, k, values) -> int:
            self._before_set(names)
            status = function(component, vrs, k, values)
            self._after_set()
            return status
        return call, setting, new_values

    def channel(self, names: list[str], type_name: str, direction: str,
                values: ctypes.Array | None = None) -> Channel:
        """A prepared :class:`~orchestrate.fmu.Channel` whose calls go through :meth:`transfer`."""
        return Channel(self, names, type_name, direction, values)

    # -- FMU state ------------------------------------------------------------------------------
    def get_state(self):
        """The FMU's state, with the mode and next time event it was saved in."""
        state = super().get_state()
        state.model_exchange = (self._mode, self._pending, self._ended_at, self.next_event_time)
        return state

    def set_state(self, state) -> None:
        """Restore a state of :meth:`get_state`; the integrator starts again from it."""
        super().set_state(state)
        self._mode, self._pending, self._ended_at, self.next_event_time = state.model_exchange
        self._restart = True

    # -- events ---------------------------------------------------------------------------------
    def _settle(self) -> bool:
        """Event iteration until the FMU needs no other pass; True if it asks to terminate.

        Raises
        ------
        FMUError
            The FMU still needs a pass after :data:`MAX_PASSES` of them.
        """
        for _ in range(MAX_PASSES):
            again, terminate, next_time = self.update_discrete_states()
            self.next_event_time = next_time
            if terminate or not again:
                self._pending = False
                return terminate
        self.messages.append(LogMessage(self.name, "error", "orchestrate",
                                        f"needs another event iteration after {MAX_PASSES} passes"))
        raise FMUError(self.name, self.UPDATE_DISCRETE_STATES, self.time, "never settles", self.messages[-20:])

    def _continuous_from(self, t: float) -> None:
        """Continuous-Time Mode at ``t``, with the integrator at ``t``."""
        if self._mode == _EVENT:
            self._call(f"{self.PREFIX}EnterContinuousTimeMode")
            self._mode = _CONTINUOUS
            self._restart = True
        if self._integrator is None:
            self._integrator = self._new_integrator(t)
        elif self._restart or not _same_time(self._integrator.time, t):
            self._integrator.restart(t)
        self._restart = False

    def _event(self, t: float) -> bool:
        """Handle an event at ``t``; True if the FMU asks to terminate."""
        self.enter_event_mode()
        self._mode = _EVENT
        if self._settle():
            return True
        self._continuous_from(t)
        return False

    def _completed_step(self) -> tuple[bool, bool]:
        """completedIntegratorStep: (enter Event Mode, terminate)."""
        self._call(f"{self.PREFIX}CompletedIntegratorStep", self._no_set_prior,
                   ctypes.byref(self._enter), ctypes.byref(self._terminate))
        return bool(self._enter.value), bool(self._terminate.value)

    def _end(self, t: float) -> int:
        self._ended_at = t
        return DISCARD

    def _do_step(self, component, t: float, h: float, _flag=None) -> int:
        """Integrate from ``t`` to ``t + h``, handling the events on the way (module docstring).

        Returns
        -------
        int
            OK, or DISCARD when the FMU asked to terminate (:meth:`last_successful_time`
            then tells when).

        Raises
        ------
        FMUError
            An FMU call failed, or CVode did (:class:`~orchestrate.integrator.IntegrationError`).
        """
        if self._ended_at is not None:
            return DISCARD
        end = t + h
        if self._pending and self._settle():
            return self._end(t)
        self._continuous_from(t)
        integrator, time, stalled = self._integrator, t, 0
        while not _same_time(time, end):
            due = self.next_event_time
            timed = due is not None and (due < end or _same_time(due, end))
            target = end if not timed or _same_time(due, end) else max(due, time)
            if _same_time(target, time):  # a time event now: handled without integrating
                stalled += 1
                if stalled > MAX_PASSES:
                    raise FMUError(self.name, self.UPDATE_DISCRETE_STATES, time, "never moves its "
                                   f"time event past t = {time:g}", self.messages[-20:])
                reached, state_event = time, False
            else:
                stalled = 0
                reached, state_event = integrator.advance(target)
            self._set_time(reached)
            step_event = False
            if self._needs_completed_step:
                step_event, terminate = self._completed_step()
                if terminate:
                    return self._end(reached)
            if state_event or (timed and reached == target) or step_event:
                if self._event(reached):
                    return self._end(reached)
            time = reached
        return OK

    def _set_time(self, t: float) -> None:
        self._call(f"{self.PREFIX}SetTime", ctypes.c_double(t))

    # -- stepping status ------------------------------------------------------------------------
    def terminated(self) -> bool:
        """The FMU asked to terminate (in an event or a completed integrator step)."""
        return self._ended_at is not None

    def last_successful_time(self) -> float | None:
        """Where the FMU asked to terminate, or None."""
        return self._ended_at


class ModelExchangeSlave(ModelExchangeStepping, Slave):
    """One instance of an FMI 2.0 FMU run through Model Exchange (see the module docstring).

    Parameters
    ----------
    fmu : FMUFile
        An FMI 2 FMU opened for Model Exchange (``fmu.interface == "model_exchange"``).
    name : str
        Instance name (in messages and results).
    """

    LIBRARY = FMU2Model

    def update_discrete_states(self) -> tuple[bool, bool, float | None]:
        """fmi2NewDiscreteStates: (needs another pass, terminate, next event time or None)."""
        info = fmi2EventInfo()
        self._call("fmi2NewDiscreteStates", ctypes.byref(info))
        return (bool(info.newDiscreteStatesNeeded), bool(info.terminateSimulation),
                float(info.nextEventTime) if info.nextEventTimeDefined else None)

    def enter_event_mode(self) -> None:
        """fmi2EnterEventMode."""
        self._call("fmi2EnterEventMode")


class ModelExchangeSlave3(ModelExchangeStepping, Slave3):
    """One instance of an FMI 3.0 FMU run through Model Exchange (see the module docstring).

    Parameters
    ----------
    fmu : FMUFile
        An FMI 3 FMU opened for Model Exchange (``fmu.interface == "model_exchange"``).
    name : str
        Instance name (in messages and results).
    """

    BOOLEAN = fmi3Boolean
    DERIVATIVES = "fmi3GetContinuousStateDerivatives"
    UPDATE_DISCRETE_STATES = "fmi3UpdateDiscreteStates"


#: The Model Exchange instance class of each FMI version.
MODEL_EXCHANGE_CLASSES: dict[int, type[Slave]] = {2: ModelExchangeSlave, 3: ModelExchangeSlave3}

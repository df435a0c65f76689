"""The communication step as a plan, executed for many communication points in compiled code.

The Python executor (:class:`~orchestrate.execution.Execution` driving a
:class:`~orchestrate.algorithms.MasterAlgorithm`) is the reference semantics.  A
:class:`CompiledRun` writes the same step as data, once per run: per instance the raw
``fmi2DoStep``; then the exchange of :class:`~orchestrate.exchange.Exchange` in its
order (get these value references into these slots, copy or transform a slot
``factor * value + offset`` into an input slot, set these slots); the finite check of
every value handed on; and the recorder's sampling rule and columns.  The library of
:mod:`orchestrate.compiled` runs it over the FMUs' own function pointers (those of
the slaves' loaded libraries: it loads no FMU itself), for up to
:data:`POINTS_PER_CALL` communication points a call, on the grid of
:func:`~orchestrate.timegrid.next_grid_time` and landing on published breakpoints as
``breakpoints`` does, with the same double operations in the same order: both
executors give the same results bit for bit.

Python takes control back where it must:

* a status worse than warning, or a NaN or infinite value: the Python executor's own
  handling of that call then raises what it raises (:class:`~orchestrate.errors.FMUError`
  with the FMU's log, :class:`~orchestrate.algorithms.Terminated`,
  :class:`~orchestrate.errors.NonFiniteValueError`);
* a step of ``jacobi`` that passes over a published breakpoint: the Python executor
  takes that step (and warns of it, once);
* an FMI 3 event at the point reached (``eventHandlingNeeded``, or the point is an
  instance's ``nextEventTime``): the execution records the point and handles the event
  (:mod:`orchestrate.events`); the landing on ``nextEventTime`` is made in compiled code;
* a full chunk of the recording; and after every call, Ctrl-C and the progress bar.

An observer of the caller's that is told only of the start and the end of the run (it
has no ``step_complete`` or ``event_handled`` of its own) leaves the steps to the
compiled executor; one that watches every step makes the whole run Python's.

What the plan does not cover runs in Python from the start (``executor="compiled"``
says why): the ``gauss_seidel`` and ``adaptive`` algorithms, early return, file inputs,
observers of the caller's that watch every step, instances that are not FMI 2 or FMI 3
instances of orchestrate's own (test doubles), array elements, and connections that are
not copies of a number to a number of the same C type or a transformed Real (String,
Binary, type conversions).

With ``threads=N`` (of :func:`~orchestrate.execution.simulate` and
:class:`~orchestrate.execution.Execution`, default 1) the compiled executor makes the steps
of one communication point on up to N threads (the caller's and N - 1 more); the exchange
stays on the caller's.  ctypes releases the interpreter lock for the call, so the steps of C
FMUs run in parallel; pythonfmu units take the lock in every step, and so step one after
another (a sweep gives them process parallelism).  The results are the same bit for bit;
only a failing step differs: the other instances of its point may have stepped too.  The
Python executor steps one instance after another.

``executor`` (of :func:`~orchestrate.execution.simulate` and
:class:`~orchestrate.execution.Execution`, default: the environment variable
``ORCHESTRATE_EXECUTOR``, else ``auto``) chooses: ``auto`` the compiled executor where
the plan covers the run, ``python`` always the Python executor, ``compiled`` the compiled
one or an :class:`~orchestrate.errors.OrchestrateError` saying why it cannot.
"""

from __future__ import annotations

import ctypes
import os
import weakref

import numpy as np

from . import compiled
from .algorithms import Breakpoints, Jacobi, MasterAlgorithm
from .compiled import ColumnCopy, Grid, Operation, Outcome, RecorderState
from .coupling import Port
from .exchange import Exchange
from .errors import OrchestrateError
from .fmi3 import Slave3
from .fmu import Slave
from .observers import Observer, ProgressBar, Recorder

#: The executors :func:`executor_choice` accepts.
EXECUTORS = ("auto", "python", "compiled")
#: The environment variable of the default executor.
ENVIRONMENT = "ORCHESTRATE_EXECUTOR"
#: Communication points per call into the library at most; between calls Python checks
#: for Ctrl-C and moves the progress bar.
POINTS_PER_CALL = 1024

#: The ctypes types of the values a feed copies as they are (the numbers of FMI 2 and 3).
_NUMBERS = (ctypes.c_double, ctypes.c_float, ctypes.c_int8, ctypes.c_uint8, ctypes.c_int16,
            ctypes.c_uint16, ctypes.c_int32, ctypes.c_uint32, ctypes.c_int64, ctypes.c_uint64,
            ctypes.c_bool)


#: The Python executor's methods the plan is written from: one replaced (a test double, a
#: subclass's own) is the Python executor's to run.
_REFERENCE = {"the step": (MasterAlgorithm, "step", MasterAlgorithm.jacobi_step),
              "the advance": (MasterAlgorithm, "advance", MasterAlgorithm.advance),
              "the landing rule": (MasterAlgorithm, "next_landing_time", MasterAlgorithm.next_landing_time),
              "the exchange": (Exchange, "__call__", Exchange.__call__),
              "a port's read": (Port, "read", Port.read),
              "a port's pull": (Port, "pull", Port.pull),
              "the recorder": (Recorder, "step_complete", Recorder.step_complete),
              "a recorded sample": (Recorder, "record", Recorder.record)}


def _replaced(algorithm: MasterAlgorithm, recorder: Recorder) -> str | None:
    """Which of :data:`_REFERENCE` this run does not use as the plan is written from, if any
    (a port's own methods are those of :meth:`Exchange.sequence`, checked with the plan)."""
    objects = {MasterAlgorithm: algorithm, Exchange: algorithm.exchange, Recorder: recorder, Port: Port}
    for what, (owner, name, function) in _REFERENCE.items():
        method = getattr(objects[owner], name)
        if getattr(method, "__func__", method) is not function:
            return what
    return None


def watches_steps(observer: Observer) -> bool:
    """True if ``observer`` is told of every communication point or event (it has its own
    ``step_complete`` or ``event_handled``); one told only of the start and the end is not."""
    return any(getattr(type(observer), name) is not getattr(Observer, name)
               for name in ("step_complete", "event_handled"))


class Unsupported(Exception):
    """What the plan does not cover (the message says what), found while building it."""


def executor_choice(executor: str | None) -> str:
    """The executor asked for: ``executor``, else ``$ORCHESTRATE_EXECUTOR``, else ``auto``.

    Raises
    ------
    OrchestrateError
        Not one of :data:`EXECUTORS` (the message names where it came from).
    """
    choice = os.environ.get(ENVIRONMENT, "auto") if executor is None else executor
    if choice not in EXECUTORS:
        where = f"${ENVIRONMENT}" if executor is None else "executor"
        raise OrchestrateError(f"{where} is {choice!r}: choose {', '.join(EXECUTORS)}")
    return choice


def thread_count(threads: object) -> int:
    """``threads`` checked: a whole number >= 1.

    Raises
    ------
    OrchestrateError
        Anything else (the message names the value).
    """
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 1:
        raise OrchestrateError(f"threads must be a whole number of at least 1, not {threads!r}")
    return int(threads)


def compiled_run(execution, executor: str) -> CompiledRun | None:
    """The compiled run of an initialized ``execution``, or None where Python takes every step.

    Parameters
    ----------
    execution : Execution
        Initialized (its ports and the algorithm's exchange are built).
    executor : str
        One of :data:`EXECUTORS` (see the module docstring).

    Raises
    ------
    OrchestrateError
        ``executor`` is ``compiled`` and the plan does not cover the run (saying why).
    """
    if executor == "python":
        return None
    library = compiled.library()
    try:
        if library is None:
            raise Unsupported("its library is not built (see orchestrate.compiled)")
        return CompiledRun(execution, library)
    except Unsupported as reason:
        if executor == "compiled":
            raise OrchestrateError(f"the compiled executor cannot run this system: {reason}; "
                                   "run it with executor='auto' or 'python'") from None
        return None


def _address(value) -> int:
    """The address of a ctypes object, or the pointer a ctypes pointer or an int holds."""
    if isinstance(value, ctypes.c_void_p):
        return value.value or 0
    if isinstance(value, int):
        return value
    return ctypes.addressof(value)


def _function(function, what: str) -> int:
    """The address of the C function ``function`` (a ctypes function of a loaded library)."""
    if not isinstance(function, ctypes._CFuncPtr):
        raise Unsupported(f"{what} is not a C function of a loaded library")
    return ctypes.cast(function, ctypes.c_void_p).value


def _step(do_step, component, arguments: tuple, flags, port: Port) -> Operation:
    """The operation of a raw step (:func:`orchestrate.algorithms._stepper`'s tuple)."""
    if type(port.slave) is Slave and flags is None:  # fmi2DoStep(component, t, h, fmi2True)
        return Operation(kind=compiled.STEP, function=_function(do_step, "fmi2DoStep"),
                         component=_address(component))
    if not isinstance(port.slave, Slave3):
        raise Unsupported(f"{port.name} is not an FMI 2 or FMI 3 instance of orchestrate's")
    # fmi3DoStep(component, t, h, noSetFMUStatePriorToCurrentPoint, eventHandlingNeeded,
    # terminateSimulation, earlyReturn, lastSuccessfulTime)
    no_set_prior, *pointers = arguments
    return Operation(kind=compiled.STEP3, function=_function(do_step, "fmi3DoStep"),
                     component=_address(component), n=int(no_set_prior.value),
                     arguments=(ctypes.c_void_p * 4)(*map(_address, pointers)),
                     flags=ctypes.addressof(flags), flag_size=ctypes.sizeof(flags))


def _transfer(function, arguments: tuple, what: str) -> Operation:
    """The operation of a channel's raw get or set, ``function(*arguments)``."""
    if len(arguments) == 4:  # FMI 2: (component, vrs, n, values)
        component, vrs, n, values = arguments
        kind = compiled.TRANSFER
    else:  # FMI 3: (component, vrs, nValueReferences, values, nValues), nValues = n
        component, vrs, n, values, n_values = arguments
        kind = compiled.TRANSFER3
        if n_values != n:
            raise Unsupported(f"{what} is of array elements")
    return Operation(kind=kind, function=_function(function, what), component=_address(component),
                     vrs=_address(vrs), n=n, target=_address(values))


def _element(values: ctypes.Array, i: int) -> tuple[int, type]:
    """The address and the ctypes type of element ``i`` of the ctypes array ``values``."""
    return ctypes.addressof(values) + i * ctypes.sizeof(values._type_), values._type_


class CompiledRun:
    """The plan of one initialized :class:`~orchestrate.execution.Execution`, and its runs.

    Parameters
    ----------
    execution : Execution
        Initialized: its ports, exchange and recorder are prepared.
    library : ctypes.CDLL
        The compiled executor (:func:`orchestrate.compiled.library`).

    Raises
    ------
    Unsupported
        The plan does not cover the run (the message says what it lacks).
    """

    def __init__(self, execution, library: ctypes.CDLL) -> None:
        algorithm = self.algorithm = execution.algorithm
        if type(algorithm) not in (Jacobi, Breakpoints):
            raise Unsupported(f"algorithm {algorithm.name!r} runs in Python")
        if algorithm._returning:
            raise Unsupported("early return (a rollback of every instance) runs in Python")
        replaced = _replaced(algorithm, execution.recorder)
        if replaced:
            raise Unsupported(f"{replaced} is not the Python executor's own")
        if execution.inputs is not None:
            raise Unsupported("file inputs are set in Python")
        self.progress = [o for o in execution.observers if isinstance(o, ProgressBar)]
        if any(o is not execution.recorder and o is not execution.finite_check
               and o not in self.progress and watches_steps(o) for o in execution.observers):
            raise Unsupported("an observer of the caller's watches every step")
        if execution.finite_check.every_step:
            raise Unsupported(f"algorithm {algorithm.name!r} does not check its values")
        self.library = library
        self.recorder = execution.recorder
        #: What each operation is in Python: (kind, port, channel), for the hand-backs.
        self.actions: list[tuple[int, Port, object]] = []
        operations: list[Operation] = []
        for stepper in algorithm._steppers:
            operations.append(_step(*stepper))
            self.actions.append((compiled.STEP, stepper[-1], None))
        self.steps = len(operations)
        for call, port in algorithm.exchange.sequence():
            if call == "pull_checked":
                raise Unsupported(f"{port.name} takes a value through a checked type conversion")
            if call not in ("read", "pull"):
                raise Unsupported(f"{port.name}'s {call} is not the Python executor's own")
            if call == "pull":
                operations += self._feeds(port)
            for function, arguments, channel in port._reads if call == "read" else port._writes:
                operations.append(_transfer(function, arguments, f"{port.name}'s {channel.type} transfer"))
                self.actions.append((compiled.TRANSFER, port, channel))
        for array in algorithm.exchange.checked_arrays():
            operations.append(Operation(kind=compiled.CHECK, target=array.ctypes.data, n=array.size))
            self.actions.append((compiled.CHECK, None, None))
        self.operations = (Operation * len(operations))(*operations)
        self.grid = self._grid(execution)
        self.grid.n_steps = self.steps
        threads = min(execution.threads, self.steps)
        if threads > 1:  # the steps of a point on a pool of threads
            self.grid.pool = library.orchestrate_pool_new(threads, self.steps)
            if not self.grid.pool:
                raise OrchestrateError(f"cannot start {threads - 1} more threads for the steps: "
                                       "run with threads=1")
            weakref.finalize(self, library.orchestrate_pool_free, self.grid.pool)
        self.recorder_state, self._copies = self._recorder_state(execution.recorder)
        self.outcome = Outcome()
        #: True when the Python executor takes the next step (:meth:`run` returned for it).
        self.python_step = False
        #: True when :meth:`run` returned at an event: the execution records the point and
        #: handles the event (the point reached is Python's to complete).
        self.python_point = False
        #: True when the step from the time :meth:`run` returned failed (see :meth:`raise_failure`).
        self.failed = False

    def _feeds(self, port: Port) -> list[Operation]:
        """The copies and transformations into ``port``'s input slots, in :meth:`Port.pull`'s order."""
        operations = []
        for sink, i, source, j in port.feeds:
            (target, kind), (origin, origin_kind) = _element(sink, i), _element(source, j)
            if kind is not origin_kind or kind not in _NUMBERS:
                raise Unsupported(f"{port.name} takes a {kind.__name__} from a {origin_kind.__name__}")
            operations.append(Operation(kind=compiled.COPY, target=target, source=origin,
                                        n=ctypes.sizeof(kind)))
            self.actions.append((compiled.COPY, port, None))
        for sink, i, source, j, factor, offset in port.scaled_feeds:
            (target, kind), (origin, origin_kind) = _element(sink, i), _element(source, j)
            if kind is not ctypes.c_double or origin_kind is not ctypes.c_double:
                raise Unsupported(f"{port.name} takes a transformed value that is not Real")
            operations.append(Operation(kind=compiled.SCALE, target=target, source=origin,
                                        factor=factor, offset=offset))
            self.actions.append((compiled.SCALE, port, None))
        return operations

    def _grid(self, execution) -> Grid:
        algorithm = self.algorithm
        ports = algorithm._breakpoint_ports
        self._breakpoints = (ctypes.c_void_p * max(1, len(ports)))(
            *[_element(p.outputs["Real"].values, p.breakpoint_index)[0] for p in ports])
        # the Event-Mode instances: their nextEventTime (NaN for none), refreshed at every call,
        # and their eventHandlingNeeded, the first out-argument of their fmi3DoStep
        self._event_slaves = algorithm.events.slaves if algorithm._landing else []
        self._next_event_times = np.full(max(1, len(self._event_slaves)), np.nan)
        self._event_needed = (ctypes.c_void_p * max(1, len(self._event_slaves)))(
            *[slave.raw_step[1][1] for slave in self._event_slaves])
        return Grid(start=algorithm.start_time, step=algorithm.step_size, tolerance=algorithm.tolerance,
                    stop=execution.stop_time, end=execution.end_time, lands=int(algorithm._lands),
                    breakpoints=self._breakpoints, n_breakpoints=len(ports),
                    next_event_times=self._next_event_times.ctypes.data,
                    event_needed=self._event_needed, n_events=len(self._event_slaves))

    @staticmethod
    def _recorder_state(recorder) -> tuple[RecorderState, ctypes.Array]:
        copies = []
        for array, first, count in recorder._copies:
            if array.dtype.name not in compiled.VALUE_KINDS or not array.flags.c_contiguous:
                raise Unsupported(f"a recorded output is of type {array.dtype}")
            copies.append(ColumnCopy(source=array.ctypes.data, first=first, count=count,
                                     kind=compiled.VALUE_KINDS.index(array.dtype.name)))
        table = (ColumnCopy * max(1, len(copies)))(*copies)
        state = RecorderState(interval=recorder.interval or 0.0, start=recorder._start,
                              tolerance=recorder._tolerance, copies=table, n_copies=len(copies))
        return state, table

    def run(self, t: float) -> float:
        """Take communication points from ``t`` until the end of the run or a hand-back.

        Returns
        -------
        float
            The time reached [the models' time unit]; :attr:`python_step` says whether the
            Python executor takes the next step, :attr:`failed` whether the step from there
            failed (:meth:`raise_failure` raises what the Python executor raises for it).
        """
        algorithm, recorder, state, outcome = self.algorithm, self.recorder, self.recorder_state, self.outcome
        self.grid.watch = int(algorithm._watch_breakpoints)
        for k, slave in enumerate(self._event_slaves):
            e = slave.next_event_time
            self._next_event_times[k] = np.nan if e is None else e
        outcome.t = t
        while True:
            state.k, state.next, state.last = recorder._k, recorder._next, recorder._last_recorded
            buffer = recorder._buffer
            state.buffer, state.capacity, state.width = buffer.ctypes.data, len(buffer), buffer.shape[1]
            state.count = recorder._count
            reason = self.library.orchestrate_run(self.operations, len(self.operations), self.grid,
                                                  state, POINTS_PER_CALL, outcome)
            recorder._k, recorder._next, recorder._count = state.k, state.next, state.count
            recorder._last_recorded = state.last
            algorithm.fmu_steps += outcome.points * self.steps
            if reason != compiled.BUFFER_FULL:
                break
            recorder.make_room()
        self.failed = reason in (compiled.FAILED, compiled.NOT_FINITE)
        if outcome.points:
            algorithm.clock.time = outcome.t_step + outcome.h
        self.python_step = reason == compiled.PYTHON_STEP
        self.python_point = reason == compiled.EVENT
        for bar in self.progress:
            bar.step_complete(outcome.t)
        return outcome.t

    def raise_failure(self) -> None:
        """If the last :meth:`run` stopped on a failed call, raise what the Python executor
        raises for it (its own handling of that call: the FMU's log, the time, the partial run).

        Raises
        ------
        FMUError, Terminated, NonFiniteValueError
            As the Python executor raises them.
        """
        if not self.failed:
            return
        outcome = self.outcome
        kind, port, channel = self.actions[outcome.op]
        t, h, algorithm = outcome.t_step, outcome.h, self.algorithm
        if kind == compiled.STEP:
            algorithm._stepped(port, outcome.status, t, h)
        else:  # every instance stepped: the exchange failed
            algorithm.fmu_steps += self.steps
            algorithm.clock.time = t + h
            if kind == compiled.TRANSFER:
                channel.failed(outcome.status)
            algorithm.exchange.check(t + h)
        raise OrchestrateError(f"the compiled executor stopped at t = {t:g} on a value or status "
                               "the Python executor accepts: run with executor='python'")

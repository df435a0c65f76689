"""Master algorithms behind one interface, chosen by name.

Every algorithm advances all ports from a time ``t`` towards a limit and returns
the time reached; fixed-step algorithms keep their grid as ``t0 + n h`` (never
``t += h``, so the grid does not drift; :mod:`orchestrate.timegrid`).  What an
algorithm must do, and what the execution does for it, is the contract written
in :class:`MasterAlgorithm`; each algorithm below states only what differs.

=================  ==========================================================
name               what it does
=================  ==========================================================
``jacobi``         fixed step; all instances step in parallel on the inputs of
                   the step's start (zero-order hold), then exchange values
``gauss_seidel``   fixed step; instances step one after another in the
                   connection order: each sets its inputs from its sources'
                   newest outputs, steps, and reads its outputs
``breakpoints``    Jacobi on the fixed grid, plus communication points placed
                   exactly on the breakpoints the FMUs publish
                   (:data:`~orchestrate.coupling.BREAKPOINT_VARIABLE`)
``adaptive``       Jacobi with step-doubling error control: each step is taken
                   once whole and once in two halves (FMU state saved and
                   restored), and rejected and retried smaller when the two
                   differ by more than ``rtol``/``atol``; lands on breakpoints
=================  ==========================================================

``jacobi``, ``gauss_seidel`` and ``breakpoints`` also land on the next event
times of FMI 3 instances in Event Mode and meet them there
(:mod:`orchestrate.events`); with the option ``early_return=True`` an FMI 3
FMU that may return early does so, and the whole system is rolled back and
stepped to the time it returned at (:meth:`MasterAlgorithm.step_to`: every
instance must save and restore its state).  With the option ``event_mode=False``
they run the FMI 3 instances **plain**, without Event Mode (default True): each
FMU then handles its events inside fmi3DoStep, as under ``adaptive``, and the
result has one row per communication point and no events (``info["events"]``
is 0).  ``adaptive`` takes neither option (``event_mode=False`` is what it
does anyway).  An unknown option, or one that is not True or False, raises
:class:`~orchestrate.errors.OrchestrateError`.

``jacobi``, ``breakpoints`` and ``adaptive`` share one exchange after every step
(:class:`orchestrate.exchange.Exchange`): every output is read, then every input
set, and an output that depends directly on an input is read again once that
input is set, before it feeds another instance or is recorded.  In an
**algebraic loop** (a cycle of such dependencies across connections) one
instance of the loop takes outputs computed from the inputs of the previous
communication point: a one-step delay, so the loop's error is first order in
h (initialization solves the loop by fixed-point iteration instead).
``gauss_seidel`` breaks a loop the same way, at the instance that steps first.

An FMU that ends the run (fmi2Discard with fmi2Terminated) raises
:class:`Terminated` at its last successful time, with the values exchanged
there (:meth:`~orchestrate.exchange.Exchange.at_end`: every output read, then
every other instance's inputs set in feedthrough order; the instances that
stepped before it in this step are at the step's end, the others at its start:
the step is not completed).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable

import numpy as np
from fmpy.fmi2 import fmi2True

from .coupling import BREAKPOINT_VARIABLE, Port
from .errors import FMUError, OrchestrateError, OrchestrateWarning
from .events import EventHandler
from .exchange import Exchange, finite_checks
from .fmu import DISCARD, WARNING, Clock
from .timegrid import before, next_grid_time, tolerance


class Terminated(Exception):
    """An FMU ended the simulation the FMI way (fmi2Discard with fmi2Terminated).

    ``time`` is the FMU's last successful time (fmi2GetRealStatus(fmi2LastSuccessfulTime)),
    or the start of the step when the FMU cannot tell it.
    """

    def __init__(self, instance: str, time: float, messages: list) -> None:
        self.instance, self.time, self.messages = instance, time, messages
        text = "; ".join(m.message for m in messages[-3:]) or "no message"
        super().__init__(f"{instance} ended the simulation at t = {time:g}: {text}")


class MasterAlgorithm:
    """Base of the master algorithms, and their contract with the execution.

    :class:`~orchestrate.execution.Execution` drives an algorithm as below (and
    a test may do the same by hand); a subclass keeps to it.  Times are in the
    models' time unit; "before", "after" and "the same" are those of
    :mod:`orchestrate.timegrid` (within ``1e-9 h``).

    1. **Declarations.**  A subclass states what differs from fixed-step Jacobi
       in class attributes, which the base class and the execution read:
       :attr:`name` (how :func:`make_algorithm` finds it); :attr:`step`, the
       coupling step (:meth:`jacobi_step`, the default, or
       :meth:`gauss_seidel_step`); :attr:`needs_state`, True if it saves and
       restores FMU state (the execution then refuses, before instantiating,
       every FMU without canGetAndSetFMUstate); :attr:`variable_step`, True if
       it chooses its own step sizes; :attr:`lands_on_breakpoints`, True if its
       communication points fall on the breakpoints the FMUs publish.
    2. **Construction** ``cls(step_size, **options)``: the communication step h > 0
       (the first step when it varies) and the options the subclass names; any
       other option is refused with :class:`~orchestrate.errors.OrchestrateError`.
    3. **setup(ports, start_time)** is called once, when every instance is in
       initialization mode and before any value is exchanged: it keeps the
       ports (in instance order), builds :attr:`exchange` (which the execution
       uses to initialize) and starts the grid ``t0 + n h`` at ``start_time``.
       A subclass that prepares more calls ``super().setup`` first.
    4. **step_limit(stop, next_sample_time, next_row_time)** is asked once, before
       the first step, for the limit of each step: the execution passes
       ``limit(t)`` as ``t_limit`` to every :meth:`advance` (the stop time when
       ``limit`` is None).  The limit is the stop time; for a ``variable_step``
       algorithm also the recorder's next sample time (samples fall on
       communication points, not between them); for one that
       ``lands_on_breakpoints`` also the next row of an input table.  A
       fixed-step algorithm stays on its grid, and the recorder takes the first
       point at or after each sample time.
    5. **advance(t, t_limit) -> t_new** may assume that every instance has
       reached ``t`` (the start time, or what the previous call returned) with
       the values exchanged there, and that ``t`` is before ``t_limit``.  It
       must step every instance from ``t`` to one ``t_new`` with
       ``t < t_new <= t_limit`` (``t_limit`` itself, exactly, when it ends
       there), leave every output read and every input set at ``t_new``
       (:mod:`orchestrate.exchange`), count each fmi2DoStep in :attr:`fmu_steps`
       and each rejected step in :attr:`rejected`, and return ``t_new``.  The
       base class does this on the grid: ``t_new`` is the next grid point
       (:func:`~orchestrate.timegrid.next_grid_time`: ``t_limit`` if that is not
       before it); an algorithm that ``lands_on_breakpoints`` ends the step
       at :meth:`next_landing_time` instead if that is before it, any other is
       warned once of a step that passes over a published breakpoint; then one
       :attr:`step` from ``t`` over ``t_new - t``.  A subclass changes
       :meth:`next_landing_time` to land on other times (an FMU asking for an
       event at a time belongs there), or overrides :meth:`advance` when it
       chooses the step itself (``adaptive``), keeping items 5 and 6.
    6. **Ending the run.**  An FMU that ends the simulation (fmi2Discard with
       fmi2Terminated) makes :meth:`advance` raise :class:`Terminated` at the
       FMU's last successful time, with the values exchanged there: the execution
       keeps that point as the run's last and returns a result with status
       ``terminated``.  Any other failure of an FMU raises
       :class:`~orchestrate.errors.FMUError`, which ends the run as failed.

    Parameters
    ----------
    step_size : float
        Communication step h [the models' time unit] (the initial step for ``adaptive``).
    """

    name = "base"
    #: Saves and restores FMU state (fmi2GetFMUstate/fmi2SetFMUstate): every FMU must be able to.
    needs_state = False
    #: Chooses its own step sizes: the execution limits each step to the recorder's next
    #: sample time, so samples fall on communication points.
    variable_step = False
    #: Places communication points on breakpoints: the base class lands on the published ones
    #: (:meth:`next_landing_time`), the execution on the rows of an input table.
    lands_on_breakpoints = False
    #: Meets the FMI 3 instances that have Event Mode at their events (:mod:`orchestrate.events`).
    handles_events = True

    def __init__(self, step_size: float, early_return: bool = False, event_mode: bool | None = None,
                 **options: float) -> None:
        if not (isinstance(step_size, (int, float)) and math.isfinite(step_size) and step_size > 0):
            raise OrchestrateError(f"step size {step_size!r} must be a positive number")
        if options:
            raise OrchestrateError(f"algorithm {self.name!r} takes no options "
                                   f"{', '.join(options)}; see orchestrate.algorithms")
        for option, value in (("early_return", early_return), ("event_mode", event_mode)):
            if value is not None and not isinstance(value, (bool, np.bool_)):
                raise OrchestrateError(f"algorithm {self.name!r}: {option} must be True or False, "
                                       f"not {value!r}")
        for option, value in (("early_return", early_return), ("event_mode", event_mode)):
            if value and not self.handles_events:
                raise OrchestrateError(f"algorithm {self.name!r} takes no option {option}: its FMUs "
                                       "handle their events inside their steps; choose jacobi, "
                                       "gauss_seidel or breakpoints")
        #: Requests Event Mode for the FMI 3 instances that have it (option ``event_mode``,
        #: default True where the algorithm handles events); False runs them "plain", each
        #: handling its events inside fmi3DoStep.
        self.handles_events = bool(self.handles_events and event_mode is not False)
        self.step_size = float(step_size)
        #: Allows early return (FMI 3 ``earlyReturnAllowed``) where an FMU may return early:
        #: the system is rolled back and stepped to the time it returned at (see :meth:`step_to`).
        self.early_return = bool(early_return)
        self.needs_state = self.needs_state or self.early_return
        #: Times closer than this are the same instant (:mod:`orchestrate.timegrid`).
        self.tolerance = tolerance(self.step_size)
        self.fmu_steps = 0
        self.rejected = 0
        #: Steps that an FMU ended early, to which the system was rolled back and stepped again.
        self.early_returns = 0

    def setup(self, ports: list[Port], start_time: float) -> None:
        """Attach the ports (in instance order) and the start of the grid; prepare the exchange."""
        self.ports = ports
        self.start_time = start_time
        #: The time of the values being exchanged, which a failing get or set names:
        #: shared by every slave, moved once per step.
        self.clock = Clock(start_time)
        #: The exchange, which checks the Real values it hands on finite.
        self.exchange = Exchange(ports, self.clock)
        #: The steps check every Real value exchanged finite before an instance steps on it
        #: (the two coupling steps of this class do; a subclass's own ``step`` may not).
        self.checks_finite = type(self).step in (MasterAlgorithm.jacobi_step,
                                                 MasterAlgorithm.gauss_seidel_step)
        for port in ports:
            port.slave.clock = self.clock
        self._breakpoint_ports = [p for p in ports if p.breakpoint_index is not None]
        # The declaration read once, as an instance attribute: advance reads it at every step.
        self._lands = bool(self.lands_on_breakpoints)
        #: Warn (once) when a step passes over a published breakpoint it does not land on (an
        #: instance in Event Mode announces its breakpoints as events, which every step lands on).
        self._unlanded_ports = [p for p in self._breakpoint_ports if not getattr(p.slave, "event_mode", False)]
        self._watch_breakpoints = bool(self._unlanded_ports) and not self._lands
        # The raw step of each port, prepared once for the stepping loop (see _stepper).
        self._steppers = [_stepper(p) for p in ports]
        #: What each port hands on to the next instance within a sequential step, checked
        #: finite (see :func:`~orchestrate.exchange.finite_checks`): (inputs, outputs) checks.
        self._sequential_checks = [finite_checks(p, self.clock) for p in ports]
        #: Inputs fed from a table: a sequential step ends with the exchange's pass, so the
        #: point it reaches holds the table's values (:mod:`orchestrate.inputs`).
        self._sets_files = any(p.file_inputs for p in ports)
        #: The events of the Event-Mode instances (false when there are none).
        self.events = EventHandler(ports, self.exchange)
        self._landing = self.events.active
        #: The exchanged values, saved with the FMU states by a step that may be taken again.
        self._arrays = [c.array for p in ports for c in (*p.outputs.values(), *p.inputs.values())]
        self._returning = [p.slave for p in ports if getattr(p.slave, "early_return", False)]

    def step_limit(self, stop: float, next_sample_time: Callable[[], float],
                   next_row_time: Callable[[float], float] | None = None
                   ) -> Callable[[float], float] | None:
        """The limit of each step, as the execution passes it to :meth:`advance` (contract, item 4).

        Parameters
        ----------
        stop : float
            Stop time of the run [the models' time unit].
        next_sample_time : callable
            ``next_sample_time()``: the recorder's next sample time (inf when it
            records every point) [the models' time unit].
        next_row_time : callable, optional
            ``next_row_time(t)``: the first row of the input table after ``t``
            (None without a table) [the models' time unit].

        Returns
        -------
        callable or None
            ``limit(t)``: the ``t_limit`` of the step from ``t`` [the models' time unit];
            None when it is the stop time at every step (the stepping loop then calls nothing).
        """
        samples = next_sample_time if self.variable_step else None
        rows = next_row_time if self.lands_on_breakpoints else None
        if samples is None and rows is None:
            return None

        def limit(t: float) -> float:
            t_limit = stop if samples is None else min(stop, samples())
            return t_limit if rows is None else min(t_limit, rows(t))
        return limit

    def advance(self, t: float, t_limit: float) -> float:
        """Advance every instance from t, never beyond t_limit; return the time reached.

        On the grid ``t0 + n h``, landing on :meth:`next_landing_time` (contract, item 5).

        Parameters
        ----------
        t : float
            The time every instance has reached [the models' time unit].
        t_limit : float
            The time not to step beyond, after ``t`` [the models' time unit].

        Returns
        -------
        float
            The communication point reached, ``t < t_new <= t_limit``.

        Raises
        ------
        Terminated
            An FMU ended the simulation (contract, item 6).
        """
        t_new = next_grid_time(t, t_limit, self.start_time, self.step_size)
        if self._lands:
            landing = self.next_landing_time(t)
            if before(landing, t_new, self.tolerance):
                t_new = landing
        elif self._watch_breakpoints:
            self.warn_of_skipped_breakpoint(t, t_new)
        if self._landing:  # the next event time of an Event-Mode instance (orchestrate.events)
            t_new = self.events.land(t, t_new)
        if self._returning:  # an FMU may return early: the step may end before t_new
            return self.step_to(self.step, t, t_new)
        self.step(t, t_new - t)
        return t_new

    def next_landing_time(self, t: float) -> float:
        """The next time after ``t`` a communication point must fall on (inf if none).

        Asked by an algorithm that :attr:`lands_on_breakpoints`, at every step
        (contract, item 5).  The base class: the earliest breakpoint an FMU
        published.  Other times an FMU asks the master to stop at are added here.

        Parameters
        ----------
        t : float
            The time reached [the models' time unit].
        """
        return self.next_breakpoint(t)

    def next_breakpoint(self, t: float) -> float:
        """The earliest breakpoint published by any instance after t (inf if none)."""
        best = math.inf
        for port in self._breakpoint_ports:
            b = port.next_breakpoint()
            if t < b < best:
                best = b
        return best

    def warn_of_skipped_breakpoint(self, t: float, t_new: float) -> None:
        """Warn once if a breakpoint published at t lies strictly inside the step (t, t_new)."""
        for port in self._unlanded_ports:
            b = port.next_breakpoint()
            if t < b and before(b, t_new, self.tolerance):
                self._watch_breakpoints = False
                warnings.warn(
                    f"{port.name} publishes a breakpoint at t = {b:g} inside the step from {t:g} "
                    f"to {t_new:g} (h = {self.step_size:g}): its change is seen up to one step "
                    "late. Use algorithm 'breakpoints' (or 'adaptive'), or a step that lands on "
                    "the breakpoints", OrchestrateWarning, stacklevel=3)
                return

    def _stepped(self, port: Port, status: int, t: float, h: float) -> None:
        """Handle a non-OK fmi2DoStep(t, h) of ``port`` (or an fmi3DoStep whose status or
        out-arguments need it, read as an FMI 2 status): warnings pass, discard may end the run.

        An FMU that ends the run (fmi2Discard with fmi2Terminated) has the values
        exchanged at its last successful time (its outputs, and every other instance's
        as they are, read; the others' inputs set), which :class:`Terminated` carries.
        """
        step_status = getattr(port.slave, "step_status", None)
        if step_status is not None:  # FMI 3: its status and out-arguments as an FMI 2 status
            status = step_status(status)
        if status <= WARNING:
            return
        self.clock.time = t  # the step that failed started at t
        if status == DISCARD:
            if port.slave.terminated():
                end = port.slave.last_successful_time()
                if end is not None and t < end <= t + h:  # else the FMU cannot tell
                    self.clock.time = end
                    self.exchange.at_end(port.name)
                else:
                    end = t
                raise Terminated(port.name, end, port.slave.messages[-5:])
            raise FMUError(port.name, port.slave.DO_STEP, t, "discard", port.slave.messages[-20:])
        port.slave.fail(port.slave.DO_STEP, status)

    def step_to(self, step, t: float, t_new: float) -> float:
        """``step(t, t_new - t)``; the time reached, earlier than ``t_new`` if an FMU returned early.

        With early return allowed, every FMU state is saved at ``t``; when an
        instance returns early at its ``lastSuccessfulTime`` t_e, every instance
        is set back to ``t`` (state and exchanged values) and the step is taken
        again to the earliest such t_e, which becomes the communication point.
        """
        states = [p.slave.get_state() for p in self.ports]
        saved = [a.copy() for a in self._arrays]
        try:
            step(t, t_new - t)
            ends = [s.last_successful_time() for s in self._returning if s.returned_early]
            ends = [e for e in ends if t < e < t_new]
            if not ends:
                return t_new
            t_end = min(ends)
            self._restore(states, saved, t)
            self.early_returns += 1
            step(t, t_end - t)
            return t_end
        finally:
            for p, state in zip(self.ports, states):
                p.slave.free_state(state)

    def _restore(self, states: list, saved_values: list, t: float) -> None:
        """Set every FMU back to its state saved at ``t``, and the exchanged values with it."""
        for p, s in zip(self.ports, states):
            p.slave.set_state(s)
        self.clock.time = t
        for a, v in zip(self._arrays, saved_values):
            a[:] = v

    # -- the two coupling schemes --------------------------------------------
    def jacobi_step(self, t: float, h: float) -> None:
        """All instances step on the inputs of time t, then exchange (:mod:`orchestrate.exchange`)."""
        for do_step, component, arguments, flags, port in self._steppers:
            status = do_step(component, t, h, *arguments)
            if status or flags and flags.value:
                self._stepped(port, status, t, h)
        self.clock.time = t + h  # so that a failing get or set names the time it was made
        self.fmu_steps += len(self._steppers)
        self.exchange()

    def gauss_seidel_step(self, t: float, h: float) -> None:
        """Instances step one after another: each sets its inputs from its sources' newest
        outputs, steps, and reads its outputs; with inputs from a table, every input is then
        set at t + h in the exchange's pass (:meth:`~orchestrate.exchange.Exchange.set_inputs`)."""
        for k, ((do_step, component, arguments, flags, port), (inputs, outputs)) in enumerate(
                zip(self._steppers, self._sequential_checks)):
            port.pull()
            if inputs is not None:  # a transformed input, before the FMU steps on it
                inputs()
            status = do_step(component, t, h, *arguments)
            if status or flags and flags.value:
                self._stepped(port, status, t, h)
            if not k:  # from the first instance's step on, the values exchanged are of t + h
                self.clock.time = t + h
            port.read()
            if outputs is not None:  # before the next instance takes them
                outputs()
        self.fmu_steps += len(self._steppers)
        if self._sets_files:
            self.exchange.set_inputs()

    #: The coupling step of :meth:`advance`, ``step(t, h)``: Jacobi unless a subclass names another.
    step = jacobi_step


def _stepper(port: Port) -> tuple:
    """The raw step of ``port``'s instance: (function, component, arguments, flags, port).

    The stepping loop calls ``function(component, t, h, *arguments)`` and handles
    the step (:meth:`MasterAlgorithm._stepped`) if its status is not OK or ``flags``
    (None for FMI 2) has a nonzero value: fmi2DoStep with ``fmi2True``, or fmi3DoStep
    with its prepared out-arguments (:attr:`orchestrate.fmi3.Slave3.raw_step`).
    """
    raw = getattr(port.slave, "raw_step", None)
    if raw is None:
        return port.slave.do_step_function, port.slave.component, (fmi2True,), None, port
    function, arguments, flags = raw
    return function, port.slave.component, arguments, flags, port


class Jacobi(MasterAlgorithm):
    """Fixed-step Jacobi (parallel) coupling: the base class's grid and step."""

    name = "jacobi"


class GaussSeidel(MasterAlgorithm):
    """Fixed-step Gauss-Seidel (sequential) coupling in connection order."""

    name = "gauss_seidel"
    step = MasterAlgorithm.gauss_seidel_step


class Breakpoints(Jacobi):
    """Fixed-step Jacobi whose communication points also land on published breakpoints."""

    name = "breakpoints"
    lands_on_breakpoints = True


class Adaptive(MasterAlgorithm):
    """Jacobi with step-doubling error control; requires FMU get/set state.

    Parameters
    ----------
    step_size : float
        First step to try.
    rtol, atol : float
        Relative and absolute tolerance on every recorded or connected Real output.
    min_step, max_step : float
        Bounds of the step (defaults: step_size / 1e4 and 1e3 * step_size).
    """

    name = "adaptive"
    needs_state = True
    handles_events = False
    variable_step = True
    lands_on_breakpoints = True

    def __init__(self, step_size: float, rtol: float = 1e-4, atol: float = 1e-6,
                 min_step: float | None = None, max_step: float | None = None, **options) -> None:
        super().__init__(step_size, **options)
        self.rtol, self.atol = float(rtol), float(atol)
        self.min_step = float(min_step) if min_step is not None else self.step_size * 1e-4
        self.max_step = float(max_step) if max_step is not None else self.step_size * 1e3
        if not 0 < self.min_step <= self.step_size <= self.max_step:
            raise OrchestrateError(f"adaptive: need 0 < min_step ({self.min_step:g}) <= step_size "
                                   f"({self.step_size:g}) <= max_step ({self.max_step:g})")
        if not (self.rtol >= 0 and self.atol >= 0 and self.rtol + self.atol > 0):
            raise OrchestrateError("adaptive: rtol and atol must be >= 0, not both 0")
        self.h = self.step_size
        self.accepted = 0
        self._warned_min_step = False  # a step at min_step that misses the tolerance is told once

    def setup(self, ports: list[Port], start_time: float) -> None:
        super().setup(ports, start_time)
        self._compared = [(p.outputs["Real"].array, [i for i, n in enumerate(p.outputs["Real"].names)
                                                     if n != BREAKPOINT_VARIABLE])
                          for p in ports if "Real" in p.outputs]

    def _values(self) -> list[float]:
        return [float(a[i]) for a, idx in self._compared for i in idx]

    def advance(self, t: float, t_limit: float) -> float:
        b = self.next_landing_time(t)
        while True:
            h = min(self.h, t_limit - t, b - t)
            saved_values = [a.copy() for a in self._arrays]
            states = [p.slave.get_state() for p in self.ports]
            try:
                self.step(t, h)
                whole = self._values()
                self._restore(states, saved_values, t)
                self.step(t, h / 2)
                self.step(t + h / 2, h / 2)
                halves = self._values()
                error = max((abs(x - y) / (self.atol + self.rtol * max(abs(x), abs(y)))
                             for x, y in zip(whole, halves)), default=0.0)
                if error <= 1.0 or h <= self.min_step * (1 + 1e-12):
                    if error > 1.0 and not self._warned_min_step:
                        self._warned_min_step = True
                        warnings.warn(
                            f"adaptive: the step reached min_step ({self.min_step:g}) at t = {t:g} "
                            f"with an error {error:.3g} times the tolerance (rtol {self.rtol:g}, "
                            f"atol {self.atol:g}): steps of min_step are accepted without meeting "
                            "it. Loosen rtol and atol, or lower min_step", OrchestrateWarning,
                            stacklevel=3)
                    self.accepted += 1
                    factor = 2.0 if error == 0 else min(2.0, max(0.2, 0.9 / math.sqrt(error)))
                    if h == self.h or factor < 1:
                        self.h = min(self.max_step, max(self.min_step, h * factor))
                    return t + h
                self.rejected += 1
                self._restore(states, saved_values, t)
                self.h = max(self.min_step, h * max(0.2, 0.9 / math.sqrt(error)))
            finally:
                for p, s in zip(self.ports, states):
                    p.slave.free_state(s)



ALGORITHMS: dict[str, type[MasterAlgorithm]] = {
    cls.name: cls for cls in (Jacobi, GaussSeidel, Breakpoints, Adaptive)
}


def make_algorithm(algorithm: str | type[MasterAlgorithm] | MasterAlgorithm, step_size: float,
                   **options: float) -> MasterAlgorithm:
    """An algorithm instance from a name, a class or an instance."""
    if isinstance(algorithm, MasterAlgorithm):
        return algorithm
    if isinstance(algorithm, type) and issubclass(algorithm, MasterAlgorithm):
        return algorithm(step_size, **options)
    try:
        cls = ALGORITHMS[algorithm]
    except (KeyError, TypeError):
        raise OrchestrateError(f"unknown algorithm {algorithm!r}: choose from "
                               f"{', '.join(ALGORITHMS)}") from None
    return cls(step_size, **options)

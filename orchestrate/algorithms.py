"""Master algorithms behind one interface, chosen by name.

Every algorithm advances all ports from a time ``t`` towards a limit and returns
the time reached; fixed-step algorithms keep their grid as ``t0 + n h`` (never
``t += h``, so the grid does not drift).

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
:class:`Terminated` at its last successful time, with every output read there
(the instances that stepped before it in this step are at the step's end, the
others at its start: the step is not completed).
"""

from __future__ import annotations

import math
import warnings

from fmpy.fmi2 import fmi2True

from .coupling import BREAKPOINT_VARIABLE, Port
from .errors import FMUError, OrchestrateError, OrchestrateWarning
from .exchange import Exchange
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
    """Base class: owns the step counts and the grid; subclasses implement :meth:`advance`.

    Parameters
    ----------
    step_size : float
        Communication step h (the initial step for ``adaptive``).
    """

    name = "base"
    #: Saves and restores FMU state (fmi2GetFMUstate/fmi2SetFMUstate): every FMU must be able to.
    needs_state = False
    #: Chooses its own step sizes: the execution limits each step to the recorder's next
    #: sample time, so samples fall on communication points.
    variable_step = False
    #: Places communication points on breakpoints: the execution also limits each step to the
    #: next row of an input table.
    lands_on_breakpoints = False

    def __init__(self, step_size: float, **options: float) -> None:
        if not (isinstance(step_size, (int, float)) and math.isfinite(step_size) and step_size > 0):
            raise OrchestrateError(f"step size {step_size!r} must be a positive number")
        if options:
            raise OrchestrateError(f"algorithm {self.name!r} takes no options "
                                   f"{', '.join(options)}; see orchestrate.algorithms")
        self.step_size = float(step_size)
        #: Times closer than this are the same instant (:mod:`orchestrate.timegrid`).
        self.tolerance = tolerance(self.step_size)
        self.fmu_steps = 0
        self.rejected = 0

    def setup(self, ports: list[Port], start_time: float) -> None:
        """Attach the ports (in instance order) and the start of the grid; prepare the exchange."""
        self.ports = ports
        self.exchange = Exchange(ports)
        self.start_time = start_time
        #: The time of the values being exchanged, which a failing get or set names:
        #: shared by every slave, moved once per step.
        self.clock = Clock(start_time)
        for port in ports:
            port.slave.clock = self.clock
        self._breakpoint_ports = [p for p in ports if p.breakpoint_index is not None]
        #: Warn (once) when a fixed step passes over a published breakpoint.
        self._watch_breakpoints = bool(self._breakpoint_ports)
        # The raw fmi2DoStep of each port, prepared once for the stepping loop.
        self._steppers = [(p.slave.do_step_function, p.slave.component, p) for p in ports]

    def advance(self, t: float, t_limit: float) -> float:
        """Advance every instance from t, never beyond t_limit; return the time reached."""
        raise NotImplementedError

    def _next_grid_time(self, t: float, t_limit: float) -> float:
        """The next grid point after t (t_limit if that is not before it)."""
        return next_grid_time(t, t_limit, self.start_time, self.step_size)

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
        for port in self._breakpoint_ports:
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
        """Handle a non-OK fmi2DoStep(t, h) of ``port``: warnings pass, discard may end the run.

        An FMU that ends the run (fmi2Discard with fmi2Terminated) has its
        outputs, and every other instance's as they are, read at its last
        successful time, which :class:`Terminated` carries.
        """
        if status == WARNING:
            return
        self.clock.time = t  # the step that failed started at t
        if status == DISCARD:
            if port.slave.terminated():
                end = port.slave.last_successful_time()
                if end is not None and t < end <= t + h:  # else the FMU cannot tell
                    self.clock.time = end
                    for each in self.ports:
                        each.read()
                else:
                    end = t
                raise Terminated(port.name, end, port.slave.messages[-5:])
            raise FMUError(port.name, "fmi2DoStep", t, "discard", port.slave.messages[-20:])
        port.slave.fail("fmi2DoStep", status)

    # -- the two coupling schemes --------------------------------------------
    def jacobi_step(self, t: float, h: float) -> None:
        """All instances step on the inputs of time t, then exchange (:mod:`orchestrate.exchange`)."""
        for do_step, component, port in self._steppers:
            status = do_step(component, t, h, fmi2True)
            if status:
                self._stepped(port, status, t, h)
        self.clock.time = t + h  # so that a failing get or set names the time it was made
        self.fmu_steps += len(self._steppers)
        self.exchange()

    def gauss_seidel_step(self, t: float, h: float) -> None:
        """Instances step one after another: each sets its inputs from its sources' newest
        outputs, steps, and reads its outputs."""
        for k, (do_step, component, port) in enumerate(self._steppers):
            port.pull()
            status = do_step(component, t, h, fmi2True)
            if status:
                self._stepped(port, status, t, h)
            if not k:  # from the first instance's step on, the values exchanged are of t + h
                self.clock.time = t + h
            port.read()
        self.fmu_steps += len(self._steppers)


class Jacobi(MasterAlgorithm):
    """Fixed-step Jacobi (parallel) coupling."""

    name = "jacobi"

    def advance(self, t: float, t_limit: float) -> float:
        t_new = self._next_grid_time(t, t_limit)
        if self._watch_breakpoints:
            self.warn_of_skipped_breakpoint(t, t_new)
        self.jacobi_step(t, t_new - t)
        return t_new


class GaussSeidel(MasterAlgorithm):
    """Fixed-step Gauss-Seidel (sequential) coupling in connection order."""

    name = "gauss_seidel"

    def advance(self, t: float, t_limit: float) -> float:
        t_new = self._next_grid_time(t, t_limit)
        if self._watch_breakpoints:
            self.warn_of_skipped_breakpoint(t, t_new)
        self.gauss_seidel_step(t, t_new - t)
        return t_new


class Breakpoints(MasterAlgorithm):
    """Fixed-step Jacobi whose communication points also land on published breakpoints."""

    name = "breakpoints"
    lands_on_breakpoints = True

    def advance(self, t: float, t_limit: float) -> float:
        t_new = self._next_grid_time(t, t_limit)
        b = self.next_breakpoint(t)
        if before(b, t_new, self.tolerance):
            t_new = b
        self.jacobi_step(t, t_new - t)
        return t_new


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
    variable_step = True
    lands_on_breakpoints = True

    def __init__(self, step_size: float, rtol: float = 1e-4, atol: float = 1e-6,
                 min_step: float | None = None, max_step: float | None = None) -> None:
        super().__init__(step_size)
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

    def setup(self, ports: list[Port], start_time: float) -> None:
        super().setup(ports, start_time)
        self._arrays = [c.array for p in ports for c in (*p.outputs.values(), *p.inputs.values())]
        self._compared = [(p.outputs["Real"].array, [i for i, n in enumerate(p.outputs["Real"].names)
                                                     if n != BREAKPOINT_VARIABLE])
                          for p in ports if "Real" in p.outputs]

    def _values(self) -> list[float]:
        return [float(a[i]) for a, idx in self._compared for i in idx]

    def advance(self, t: float, t_limit: float) -> float:
        b = self.next_breakpoint(t)
        while True:
            h = min(self.h, t_limit - t, b - t)
            saved_values = [a.copy() for a in self._arrays]
            states = [p.slave.get_state() for p in self.ports]
            try:
                self.jacobi_step(t, h)
                whole = self._values()
                self._restore(states, saved_values, t)
                self.jacobi_step(t, h / 2)
                self.jacobi_step(t + h / 2, h / 2)
                halves = self._values()
                error = max((abs(x - y) / (self.atol + self.rtol * max(abs(x), abs(y)))
                             for x, y in zip(whole, halves)), default=0.0)
                if error <= 1.0 or h <= self.min_step * (1 + 1e-12):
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

    def _restore(self, states: list, saved_values: list, t: float) -> None:
        """Set every FMU back to its state saved at ``t``, and the exchanged values with it."""
        for p, s in zip(self.ports, states):
            p.slave.set_state(s)
        self.clock.time = t
        for a, v in zip(self._arrays, saved_values):
            a[:] = v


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

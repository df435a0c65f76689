"""The generator step the FMU's Linux front end makes in C, as Python publishes it.

A generator that describes its profile as a :class:`~.signal_step.SignalStep`
(the road profile's step, sine and bump) is stepped by the front end
(``fmus/frontend/fast_steps.c``, "the generator step in C") while the unit
would accept the step: Python publishes the shape, its parameters, the
breakpoints and the unit's time; the front end calls :meth:`FrontEndSignal.pull`
before any call that enters Python, so that Python's time is the front end's.
It writes them into the struct ``Signal`` of :mod:`.frontend_layout`.

Standard library only: this runs inside the FMUs.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from . import frontend_layout as layout
from .frontend_layout import SIGNAL_BREAKPOINTS
from .lifecycle import TIME_TOLERANCE
from .linear_exchange import Clock, hand_over
from .signal_step import SHAPES, SignalStep

def covers(plan: SignalStep, outputs: Sequence[str]) -> bool:
    """True if the front end has room for ``plan`` and it computes every one of ``outputs``."""
    return (plan.shape in SHAPES and len(plan.breakpoints) <= SIGNAL_BREAKPOINTS
            and set(outputs) <= {plan.value, plan.slope, plan.next})


class FrontEndSignal:
    """The generator step of one instance, published for the front end.

    The parameters are those of :class:`~.linear_exchange.FrontEndStep`, with
    ``signal`` (the front end's struct ``Signal``) for ``linear``, a generator whose
    :meth:`~.model.UnitModel.signal_step` may be None (it then steps in Python
    until its parameters give a plan) for ``model``, and ``outputs``: the names
    of the unit's outputs, all of which the plan must compute.
    """

    def __init__(self, signal: layout.Signal, model, index: dict[str, int], outputs: Sequence[str],
                 clock: Clock, may_step: Callable[[], bool], time_reference: int = -1) -> None:
        self._signal, self._model, self._index, self._outputs = signal, model, index, tuple(outputs)
        self._clock, self._may_step = clock, may_step
        self._plan: SignalStep | None = None  # as last published
        signal.clock = time_reference
        signal.tolerance = TIME_TOLERANCE
        signal.pull = hand_over(self.pull)

    def publish(self, everything: bool) -> None:
        """Hand the unit's time and whether it may step to the front end; with
        ``everything`` (parameters may have changed) also the shape and its parameters."""
        signal = self._signal
        signal.ahead = signal.stepping = 0
        if everything:
            plan = self._model.signal_step()
            self._plan = plan if plan is not None and covers(plan, self._outputs) else None
            signal.shape = 0 if self._plan is None else SHAPES.index(plan.shape) + 1
            if self._plan is not None:
                self._write(plan)
        signal.time = self._clock.time
        signal.stepping = int(self._plan is not None and self._may_step())

    def _write(self, plan: SignalStep) -> None:
        """Write the parameters and outputs of ``plan`` into the front end's struct."""
        signal, index = self._signal, self._index
        signal.value, signal.slope, signal.next = index[plan.value], index[plan.slope], index[plan.next]
        signal.offset, signal.amplitude, signal.omega = plan.offset, plan.amplitude, plan.omega
        signal.start, signal.end = plan.start, plan.end
        signal.snap, signal.none = plan.tolerance, plan.no_breakpoint
        signal.breakpoints = len(plan.breakpoints)
        signal.breakpoint[:len(plan.breakpoints)] = plan.breakpoints

    def pull(self) -> None:
        """Make the time the front end reached Python's (after its steps)."""
        time = self._signal.time
        self._plan.reach(time)
        self._clock.stepped(time)

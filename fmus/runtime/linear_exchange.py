"""The linear step the FMU's Linux front end makes in C, as Python publishes it.

A model that describes its step as a :class:`~.linear_step.LinearStep` (the
quarter car) is stepped by the front end (``fmus/frontend/fast_steps.c``,
"the linear step in C") while the unit would accept the step: Python publishes
the state, the unit's time, the output forms and, once per step size, the
matrices; the front end calls :meth:`FrontEndStep.discretize` for a step size
it has not seen and :meth:`FrontEndStep.pull` before any call that enters
Python, so that Python's state is the front end's.  It writes them into the
struct ``Linear`` of :mod:`.frontend_layout`.

Standard library only: this runs inside the FMUs.
"""

from __future__ import annotations

import ctypes
from collections.abc import Callable
from typing import Protocol

from . import frontend_layout as layout
from .frontend_layout import INTO_REAL, INTO_REFERENCE, LINEAR_FORMS, LINEAR_SLOTS, LINEAR_STATES
from .lifecycle import TIME_TOLERANCE
from .linear_step import Form, LinearStep

class Clock(Protocol):
    """The unit's time as the FMI state machine keeps it (:class:`~.lifecycle.Lifecycle`)."""

    time: float

    def stepped(self, t_end: float) -> None: ...


def hand_over(callback: Callable) -> int:
    """The address of ``callback`` for the front end, with one reference it releases."""
    ctypes.pythonapi.Py_IncRef(ctypes.py_object(callback))
    return id(callback)


def _write_form(target: layout.Form, vr: int, into: int, form: Form) -> None:
    """Write ``form`` of the output with value reference ``vr`` into the front end's ``target``."""
    target.target, target.into, target.terms = vr, into, len(form.terms)
    target.negate = int(form.negate)
    target.divided = int(form.divisor is not None)
    target.divisor = 0.0 if form.divisor is None else form.divisor
    for k, term in enumerate(form.terms):
        target.minuend[k] = term.minuend
        target.subtrahend[k] = -1 if term.subtrahend is None else term.subtrahend
        target.scaled[k] = int(term.gain is not None)
        target.gain[k] = 0.0 if term.gain is None else term.gain


def fits(plan: LinearStep) -> bool:
    """True if the front end has room for ``plan`` (states, forms, terms)."""
    forms = [*plan.outputs.values(), *plan.references.values()]
    return (len(plan.state) <= LINEAR_STATES and len(forms) <= LINEAR_FORMS
            and all(1 <= len(form.terms) <= 2 for form in forms))


class FrontEndStep:
    """The linear step of one instance, published for the front end.

    Parameters
    ----------
    linear : frontend_layout.Linear
        The front end's struct (owned by the front end).
    model : UnitModel
        A model whose :meth:`~.model.UnitModel.linear_step` is not None.
    index : dict of str to int
        Value reference of each variable name.
    clock : Clock
        The unit's time (the front end advances it by the steps it makes).
    may_step : callable
        ``may_step()``: True while the unit would accept fmi2DoStep from ``clock.time``.
    time_reference : int
        Value reference of the unit's independent variable (its time), which the front
        end serves and updates with each step it makes; -1 if the unit has none.
    """

    def __init__(self, linear: layout.Linear, model, index: dict[str, int], clock: Clock,
                 may_step: Callable[[], bool], time_reference: int = -1) -> None:
        self._linear, self._model, self._index = linear, model, index
        linear.clock = time_reference
        linear.tolerance = TIME_TOLERANCE
        self._clock, self._may_step = clock, may_step
        self._slots: list[object] = [None] * LINEAR_SLOTS  # the matrices in the front end's slots
        self._next_slot = 0
        self._plan: LinearStep | None = None  # as last published
        linear.discretize, linear.pull = hand_over(self.discretize), hand_over(self.pull)

    def publish(self, everything: bool) -> None:
        """Hand the state, the unit's time and whether it may step to the front end; with
        ``everything`` (parameters may have changed) also the forms, and forget the matrices."""
        linear, plan = self._linear, self._model.linear_step()
        linear.ahead = 0
        linear.stepping = 0
        self._plan = plan
        n = len(plan.state)
        linear.x[:n] = plan.state
        linear.time = self._clock.time
        if everything:
            linear.n = n
            self._forget_matrices()
            linear.input, linear.rate = self._index[plan.input], self._index[plan.rate]
            forms = [(INTO_REAL, name, form) for name, form in plan.outputs.items()]
            forms += [(INTO_REFERENCE, name, form) for name, form in plan.references.items()]
            for k, (into, name, form) in enumerate(forms):
                _write_form(linear.form[k], self._index[name], into, form)
            linear.forms = len(forms)
        linear.stepping = int(self._may_step())

    def _forget_matrices(self) -> None:
        """Empty the front end's slots (parameters may have changed)."""
        self._slots = [None] * LINEAR_SLOTS
        self._next_slot = 0
        self._linear.sized[:] = [0] * LINEAR_SLOTS

    def discretize(self, h: float) -> int:
        """Publish the matrices of a step of h [s]: the front end's slot they are in."""
        matrices = self._plan.discretization(h)
        linear = self._linear
        slot = next((k for k, held in enumerate(self._slots) if held is matrices), None)
        if slot is not None:  # shared with step sizes published before: widen the range
            linear.shortest[slot] = min(linear.shortest[slot], h)
            linear.longest[slot] = max(linear.longest[slot], h)
            return slot
        slot, self._next_slot = self._next_slot, (self._next_slot + 1) % LINEAR_SLOTS
        phi, gamma0, gamma1 = matrices
        n = len(gamma0)
        linear.phi[slot][:n * n] = [value for row in phi for value in row]
        linear.gamma0[slot][:n] = gamma0
        linear.gamma1[slot][:n] = gamma1
        linear.shortest[slot] = linear.longest[slot] = h
        linear.sized[slot] = 1
        self._slots[slot] = matrices
        return slot

    def pull(self) -> None:
        """Make the state and the time the front end reached Python's (after its steps)."""
        linear = self._linear
        self._plan.set_state(list(linear.x[:linear.n]))
        self._clock.stepped(linear.time)
        self._model.time = linear.time

"""Base class of the stepping models: FMI variables as attributes, checks, state.

A model subclass sets :attr:`UnitModel.SPEC` (its interface) and
:attr:`UnitModel.STATE` (the names of the attributes that hold its internal
state besides parameters and inputs), and implements :meth:`reset_state`,
:meth:`step` and, where a check goes beyond the declared ranges, :meth:`check`.
Snapshots for FMI get/set state are derived from these declarations, so no
piece of internal state can be forgotten by hand.
"""

from __future__ import annotations

import copy
from typing import NamedTuple

from .linear_step import LinearStep
from .signal_step import SignalStep
from .spec import UnitSpec


class Affine(NamedTuple):
    """An output that depends on one input ``u`` as ``base + gain * (u - reference)``.

    The FMU's front end computes such outputs in C from the published numbers with
    the same three floating-point operations as :meth:`at`, so both give the same
    bits.  Units are those of the output (base), output per input unit (gain) and
    the input's (reference).
    """

    input: str
    base: float
    gain: float
    reference: float

    def at(self, u: float) -> float:
        """The output for input value ``u``."""
        return self.base + self.gain * (u - self.reference)


class UnitModel:
    """A unit's behaviour, independent of FMI; the slave class wraps it."""

    SPEC: UnitSpec
    STATE: tuple[str, ...] = ()
    #: Start time of the experiment, set by the host before initialization.
    start_time = 0.0
    #: The time the unit has reached [the spec's time unit]: its independent variable.
    time = 0.0
    #: Set by the host (FMI 3 early return): :meth:`step` may stop at an event it locates.
    return_early = False
    #: Where the last :meth:`step` stopped at such an event [time unit], None if it reached t + h.
    stopped_at: float | None = None
    #: True if the last :meth:`step` located an event (where it stopped, or at its start).
    located = False

    def __init__(self) -> None:
        for v in self.SPEC.variables:
            if v.settable:
                setattr(self, v.name, v.start)
        self.message = ""
        self.reset_state()

    def affine_outputs(self) -> dict[str, Affine]:
        """The outputs with direct feedthrough, by name, as affine functions of their
        input at the current state (override; an output left out is read through Python)."""
        return {}

    def linear_step(self) -> LinearStep | None:
        """The step as a linear map the front end can make in C (override; None: stepped
        in Python).  Only for models whose step fails on non-finite values alone."""
        return None

    def signal_step(self) -> SignalStep | None:
        """The step of a generator as a profile the front end can make in C (override;
        None: stepped in Python)."""
        return None

    def affine_output(self, name: str) -> float:
        """The value of the affine output ``name`` at the current input."""
        form = self.affine_outputs()[name]
        return form.at(getattr(self, form.input))

    def parameters(self) -> dict[str, object]:
        """Current parameter values by name."""
        return {v.name: getattr(self, v.name) for v in self.SPEC.by_causality("parameter")}

    def check(self) -> list[str]:
        """Model-specific checks beyond the declared parameter ranges (override)."""
        return []

    def initialize(self) -> list[str]:
        """Check the parameters and set the initial state; return every problem found."""
        problems = self.SPEC.check_parameters(self.parameters())
        if not problems:
            problems = self.check()
        if not problems:
            self.reset_state()
        return problems

    def reset_state(self) -> None:
        """Set the internal state from the parameters (override)."""
        raise NotImplementedError

    def step(self, t: float, h: float) -> bool:
        """Advance from t to t + h; return False and set ``message`` to end the run.

        With :attr:`return_early` a model that locates events may stop at the first
        one inside the step and set :attr:`stopped_at` to its time.
        """
        raise NotImplementedError

    def snapshot(self) -> dict[str, object]:
        """Everything that determines future behaviour, as plain JSON-able values."""
        names = [v.name for v in self.SPEC.variables if v.settable]
        names += ["start_time", "time", *self.STATE]
        return {name: copy.deepcopy(getattr(self, name)) for name in names}

    def restore(self, state: dict[str, object]) -> None:
        """Restore a :meth:`snapshot` (also one that went through JSON)."""
        for name, value in state.items():
            setattr(self, name, copy.deepcopy(value))
        self.after_restore()

    def after_restore(self) -> None:
        """Rebuild derived data after :meth:`restore` (override when there is any)."""

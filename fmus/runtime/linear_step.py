"""A linear model's step as the FMU's Linux front end computes it in C.

A model whose step is ``x(t + h) = Phi x + Gamma0 u + Gamma1 du`` (the quarter
car, integrated exactly) describes it as a :class:`LinearStep`: its state, the
two inputs, the discretization for a step size h and how each output follows
from the state.  The front end (``fmus/frontend``) then advances the state and the
outputs itself, with the floating-point operations of the Python step in the
same order, so both give the same bits (``runtime/exchange.py`` publishes it).

The outputs are :class:`Form` s: ``[-](term [+ term]) [/ divisor]``, each term
``[gain *](x[i] [- x[j]])``, where the index ``len(x)`` stands for the constant
0.0.  :meth:`Form.at` evaluates a form in Python exactly as C does.

Standard library only: this runs inside the FMUs.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import NamedTuple

Matrices = tuple[list[list[float]], list[float], list[float]]


class Term(NamedTuple):
    """``gain * (x[minuend] - x[subtrahend])``; without a gain or a subtrahend, that part is left out."""

    minuend: int
    subtrahend: int | None = None
    gain: float | None = None

    def at(self, operands: Sequence[float]) -> float:
        """The term's value for ``operands`` (the state followed by 0.0)."""
        value = operands[self.minuend]
        if self.subtrahend is not None:
            value = value - operands[self.subtrahend]
        if self.gain is not None:
            value = self.gain * value
        return value


class Form(NamedTuple):
    """An output as ``[-](terms[0] [+ terms[1]]) [/ divisor]`` of the state (one or two terms)."""

    terms: tuple[Term, ...]
    negate: bool = False
    divisor: float | None = None

    def at(self, x: Sequence[float]) -> float:
        """The output for state ``x``, with the operations (and roundings) of the front end."""
        operands = [*x, 0.0]
        total = self.terms[0].at(operands)
        for term in self.terms[1:]:
            total = total + term.at(operands)
        if self.negate:
            total = -total
        if self.divisor is not None:
            total = total / self.divisor
        return total


class LinearStep(NamedTuple):
    """What the front end needs to step a linear model in C.

    Attributes
    ----------
    state : list of float
        The current state x (units of the model's states).
    input, rate : str
        Names of the input u and of its rate du (per second) the step holds over h.
    discretization : callable
        ``discretization(h) -> (Phi, Gamma0, Gamma1)`` for a step of h [s], the very
        matrices the Python step uses (the same object for step sizes that share them;
        step sizes between two that share them must share them too).
    set_state : callable
        ``set_state(x)`` makes x the model's state (after steps made in C).
    outputs : dict of str to Form
        Outputs computed from the state after each step.
    references : dict of str to Form
        The ``reference`` of affine outputs (:class:`~.model.Affine`) as forms of the state.
    """

    state: list[float]
    input: str
    rate: str
    discretization: Callable[[float], Matrices]
    set_state: Callable[[list[float]], None]
    outputs: dict[str, Form]
    references: dict[str, Form]

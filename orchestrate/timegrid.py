"""The master's time: the communication grid ``t0 + n h`` and when two times are the same.

Times are floats in the models' time unit (s for the quarter car, months for
predator-prey), as FMI 2 passes them (``fmi2DoStep(currentCommunicationPoint,
communicationStepSize)``).  Two times the master compares were often reached
by different sums (a grid point ``t0 + n h``, a breakpoint an FMU published, a
row of an input table, a sample time ``t0 + k interval``, the stop time): the
same instant then differs in its last bits.  Every comparison of the master
(:mod:`~orchestrate.algorithms`, :mod:`~orchestrate.execution`,
:mod:`~orchestrate.inputs`, :mod:`~orchestrate.observers`) therefore goes
through this module, with one tolerance, :data:`TOLERANCE` of the step.

Each rule moves the *reference* time ``b`` by the tolerance ``tol``
(``tolerance(h)``, computed once per run): :func:`before` is ``a < b - tol``,
:func:`after` is ``a > b + tol``, and :func:`same_time` is neither.  A time
``a`` is thus exactly one of before, the same as, or after ``b``.

Why floats and not integer ticks (libcosim's ``time_point`` counts
nanoseconds): the times the master must land on are not on any tick grid.
Breakpoints are doubles computed by the FMUs, table rows and the stop time are
doubles written by the user, and FMI 2 passes doubles; rounding them to ticks
would move communication points (and every recorded value after them) by up to
half a tick, where a tolerance only decides which of two nearly equal doubles
is meant and passes the double itself on.

The FMUs of this project (``fmus/runtime``) have their own rules, unchanged:
the units accept ``currentCommunicationPoint`` within ``1e-9 max(|t|, |t_unit|,
|h|, 1)`` of their own time (``lifecycle.TIME_TOLERANCE``: relative to the time
as well, since a unit does not know the master's grid), and the signal
generators count a breakpoint reached within ``1e-12 max(1, |t|)``
(``signals.TIME_TOLERANCE``: relative to the time, tighter, so a breakpoint
is never taken early by more than a master's rounding).
"""

from __future__ import annotations

import numpy as np

from .errors import OrchestrateError

#: Two times closer than ``TOLERANCE * h`` are the same instant (h: the communication step).
#:
#: The differences to forgive are those of one instant computed two ways (the
#: grid's ``t0 + n h``, a table row or the stop time as written, a breakpoint an
#: FMU computed, a sample time ``t0 + k interval``): a few units in the last place
#: of t, 2.2e-16 |t| each.  The differences that are meant are fractions of a
#: step: a row or breakpoint between two grid points, which ``breakpoints`` lands
#: on and the fixed-step algorithms warn of.  Relative to the step, 1e-9 h is a
#: billionth of any step a user means (a row 1 ns inside a 1 s step is a row of
#: its own), and it covers the rounding while |t| < 4.5e6 h: a run of a million
#: steps from 0 with a margin of 4.5.  It does not grow with t, so a long run
#: never merges distinct points; beyond |t| ~ 4.5e6 h (a large t0 with a small
#: step) an instant computed two ways can count as two, and the run may take an
#: extra step a few units in the last place long.
TOLERANCE = 1e-9


#: The most communication points a run may take (a step that would need more is refused up front).
MAX_POINTS = 1e9
#: The coarsest spacing of doubles a run's times may have, relative to the step: beyond, a
#: grid point ``t0 + n h`` would be off by more than a millionth of a step.
GRID_RESOLUTION = 1e-6


def check_grid(start: float, stop: float, step: float) -> None:
    """Refuse a grid from ``start`` to ``stop`` with step ``step`` that the master cannot run.

    Parameters
    ----------
    start, stop : float
        Span of the run, ``start < stop`` [the models' time unit].
    step : float
        Communication step h > 0 [the models' time unit].

    Raises
    ------
    OrchestrateError
        The run would take more than :data:`MAX_POINTS` communication points
        (the message gives the count and the smallest step that fits); or the
        doubles cannot hold the step: ``start + step == start``, or the doubles
        near the start or stop time are more than :data:`GRID_RESOLUTION` of a
        step apart, so that the steps taken would not be the step asked for
        (the message says which, and the smallest step that fits).
    """
    span = stop - start
    points = span / step
    if not points <= MAX_POINTS:  # also inf
        raise OrchestrateError(
            f"step size {step:g} would take {points:.3g} communication points from {start:g} to "
            f"{stop:g}, more than the {MAX_POINTS:.0e} a run may take: choose a step size of at "
            f"least {_round_up(span / MAX_POINTS):g}")
    far = max(abs(start), abs(stop))
    spacing = float(np.spacing(far))
    fits = _round_up(spacing / GRID_RESOLUTION)
    if start + step == start:
        raise OrchestrateError(
            f"step size {step:g} is lost at the start time {start:g}: {start:g} + {step:g} == "
            f"{start:g} in floating point (doubles there are {float(np.spacing(start)):g} apart): "
            f"choose a step size of at least {fits:g}, or start nearer 0")
    if spacing > GRID_RESOLUTION * step:
        raise OrchestrateError(
            f"step size {step:g} cannot be kept near t = {far:g}: doubles there are {spacing:g} "
            f"apart, more than {GRID_RESOLUTION:g} of the step, so the steps taken would not be "
            f"{step:g}: choose a step size of at least {fits:g}, or start nearer 0")


def _round_up(value: float) -> float:
    """``value`` rounded up to two significant digits (a step to suggest)."""
    mantissa, exponent = f"{value:.1e}".split("e")
    rounded = float(f"{mantissa}e{exponent}")
    return rounded if rounded >= value else float(f"{float(mantissa) + 0.1:.1f}e{exponent}")


def tolerance(step: float) -> float:
    """The absolute tolerance of time comparisons for communication step ``step``.

    Parameters
    ----------
    step : float
        Communication step h (or the smallest spacing of the times compared)
        [the models' time unit].

    Returns
    -------
    float
        ``TOLERANCE * step`` [the models' time unit].
    """
    return TOLERANCE * step


def before(a: float, b: float, tol: float) -> bool:
    """True if ``a`` is before ``b`` by more than the tolerance: ``a < b - tol``.

    Parameters
    ----------
    a, b : float
        Times [the models' time unit]; ``b`` is the reference.
    tol : float
        Absolute tolerance, from :func:`tolerance` [the models' time unit].
    """
    return a < b - tol


def after(a: float, b: float, tol: float) -> bool:
    """True if ``a`` is after ``b`` by more than the tolerance: ``a > b + tol``.

    Parameters as :func:`before`.
    """
    return a > b + tol


def same_time(a: float, b: float, tol: float) -> bool:
    """True if ``a`` and ``b`` are the same instant: neither :func:`before` nor :func:`after`.

    Parameters as :func:`before`.
    """
    return b - tol <= a <= b + tol


def first_after(times: np.ndarray, t: float, tol: float) -> int:
    """Index of the first of the sorted ``times`` that is :func:`after` ``t`` (len if none).

    The times before it are before ``t`` or the same as ``t``.

    Parameters
    ----------
    times : numpy.ndarray
        Times in ascending order [the models' time unit].
    t : float
        The reference time [the models' time unit].
    tol : float
        Absolute tolerance, from :func:`tolerance` [the models' time unit].
    """
    return int(np.searchsorted(times, t + tol, side="right"))


def next_grid_time(t: float, limit: float, start: float, step: float) -> float:
    """The first grid point ``start + n step`` after ``t``, or ``limit`` if that is not before it.

    The grid is computed as ``start + n * step``, never by adding steps, so it
    does not drift; ``t`` need not be on it (after a breakpoint or a sample time
    the next point is again on the grid).

    Parameters
    ----------
    t : float
        The time reached, ``t >= start`` [the models' time unit].
    limit : float
        The time not to step beyond (stop time, sample time, table row); a grid
        point at or after it, within the tolerance, gives ``limit`` itself.
    start, step : float
        The grid's origin t0 and spacing h > 0 [the models' time unit].

    Returns
    -------
    float
        The end of the step from ``t`` [the models' time unit].
    """
    tol = TOLERANCE * step
    reach = t + tol  # a grid point up to here is not after t
    n = int((t - start) / step) + 1  # the next point's index, give or take rounding
    while n > 1 and start + (n - 1) * step > reach:
        n -= 1
    t_next = start + n * step
    while t_next <= reach:
        n += 1
        t_next = start + n * step
    return limit if t_next >= limit - tol else t_next

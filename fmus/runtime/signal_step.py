"""A generator's step as the FMU's Linux front end computes it in C.

A generator (:class:`~.signals.Generator`) whose profile is one of the
:data:`SHAPES` describes it as a :class:`SignalStep`: the shape and its
parameters, the breakpoints it publishes and the names of its outputs.  The
front end (``fmus/frontend``) then makes fmi2DoStep itself: the new time ``t + h``,
the value, the slope and the next breakpoint with the operations of the Python
step in the same order (``runtime/road_profile.py``), so both give the same bits
(``runtime/signal_exchange.py`` publishes it).  ``reached`` and
``next_breakpoint`` are those of ``runtime/signals.py``.

Standard library only: this runs inside the FMUs.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

#: The profiles the front end computes, each with the Python operations it repeats::
#:
#:   step       inside = reached(t, start) and not reached(t, end)
#:              value, slope = (amplitude if inside else 0.0), 0.0
#:   sine       0, 0 before reached(t, start), else  phase = omega * (t - start),
#:              value, slope = amplitude * sin(phase), amplitude * omega * cos(phase)
#:   half_sine  0, 0 outside [start, end), else  tau = t - start,
#:              value, slope = amplitude * sin(omega * tau), amplitude * omega * cos(omega * tau)
#:   haversine  0, 0 outside [start, end), else  tau = t - start,
#:              value = 0.5 * amplitude * (1.0 - cos(omega * tau)),
#:              slope = 0.5 * amplitude * omega * sin(omega * tau)
#:
#: and the output ``value`` is ``offset + value``.
SHAPES = ("step", "sine", "half_sine", "haversine")


class SignalStep(NamedTuple):
    """What the front end needs to step a generator in C.

    Attributes
    ----------
    shape : str
        One of :data:`SHAPES`.
    offset, amplitude : float
        Added to the profile, and its height [units of the value].
    start, end : float
        Where the profile begins and ends [s] (``end`` unused by ``sine``).
    omega : float
        Angular frequency [rad/s] of the sine shapes (0.0 for ``step``).
    breakpoints : list of float
        The increasing breakpoints [s] whose next one is published.
    tolerance, no_breakpoint : float
        The relative tolerance of "t has reached a breakpoint" and the value
        published when no breakpoint follows (``TIME_TOLERANCE``, ``NO_BREAKPOINT``
        of ``runtime/signals.py``).
    value, slope, next : str
        Names of the outputs: the value, its rate [per s] and the next breakpoint.
    reach : callable
        ``reach(t)`` makes t [s] the generator's time, its outputs those at t (after
        steps made in C).
    """

    shape: str
    offset: float
    amplitude: float
    start: float
    end: float
    omega: float
    breakpoints: list[float]
    tolerance: float
    no_breakpoint: float
    value: str
    slope: str
    next: str
    reach: Callable[[float], None]

"""Orbits of the predator-prey model integrated with scipy (the monolithic reference).

The FMU integrates the same right-hand side (:func:`fmus.runtime.predator_prey.derivatives`)
with its own Dormand-Prince code; here ``scipy.integrate.solve_ivp`` (DOP853, tight
tolerances) gives independent orbits, the true period of a nonlinear orbit (a
Poincare section located with an event) and the outcome of fishing experiments.

Units: time in months, populations in thousands.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from fmus.runtime import predator_prey as pp

from .errors import AnalysisError

RTOL = 1e-11
ATOL = 1e-12
#: The report's continuous-fishing experiments: fishing rates (v1, v2) [thousand/month].
REPORT_FISHING_RATES = ((0.01, 0.01), (0.1, 0.1), (0.1, 0.0), (0.0, 0.1))
#: The report's fishing window: u = 1 on [100, 150) months, runs of 600 months.
REPORT_WINDOW = (100.0, 150.0)
REPORT_DURATION = 600.0


def _field(p: dict, u: float):
    return lambda _t, x: pp.derivatives([x[0], x[1]], u, p)


def orbit(p: dict, x0: Sequence[float], t_end: float, u: float = 0.0, samples: int = 2000
          ) -> tuple[np.ndarray, np.ndarray]:
    """Orbit from ``x0`` [thousand] over ``[0, t_end]`` [month] for constant effort ``u``.

    Stops early if a population reaches zero or exceeds ``max_population`` (as the FMU
    does).  Returns ``(t, x)`` with ``x`` of shape
    (2, samples).
    """
    t_eval = np.linspace(0.0, t_end, samples)
    events = [_extinction_event(0), _extinction_event(1), _blow_up_event(p)]
    sol = solve_ivp(_field(p, u), (0.0, t_end), list(x0), method="DOP853", rtol=RTOL,
                    atol=ATOL, t_eval=t_eval, events=events)
    return sol.t, sol.y


def _extinction_event(index: int):
    def event(_t, x):
        return x[index]
    event.terminal = True
    event.direction = -1
    return event


def _blow_up_event(p: dict):
    limit = float(p.get("max_population", 1e6))

    def event(_t, x):
        return limit - max(x[0], x[1])
    event.terminal = True
    event.direction = -1
    return event


def orbit_period(p: dict, x0: Sequence[float], revolutions: int = 2) -> float:
    """True period [month] of the closed unforced orbit through ``x0``.

    The orbit is cut by the section ``x2 = x2*`` crossed upwards (which happens where
    ``x1 > x1*``); the period is the mean time between successive crossings, located by
    solve_ivp's event root finding.

    Raises
    ------
    AnalysisError
        If the model has no closed orbits (no coexistence point, or a carrying capacity).
    """
    x1s, x2s = _closed_orbits(p)

    def section(_t, x):
        return x[1] - x2s
    section.direction = 1

    omega = math.sqrt((p["a1"] - p["c1"]) * p["c2"])
    t_end = (revolutions + 2) * 2.0 * math.pi / omega
    times = np.array([])
    for _ in range(8):  # large orbits are slower than small ones: extend until enough
        sol = solve_ivp(_field(p, 0.0), (0.0, t_end), list(x0), method="DOP853", rtol=RTOL,
                        atol=ATOL, events=section)
        times = sol.t_events[0]
        if times.size >= revolutions + 1:
            break
        t_end *= 2.0
    if times.size < revolutions + 1:
        raise AnalysisError(f"the orbit from {tuple(x0)} does not close within {t_end:g} months")
    return float(np.mean(np.diff(times[:revolutions + 1])))


def _closed_orbits(p: dict) -> tuple[float, float]:
    """The coexistence point [thousand]; AnalysisError if the orbits are not closed."""
    if p.get("K", 0.0) > 0.0 or not (p["b1"] > 0.0 and p["b2"] > 0.0 and p["a1"] > p["c1"]):
        raise AnalysisError("closed orbits need a coexistence point and no carrying capacity")
    return pp.coexistence_equilibrium(p)


def _level_crossings(v, centre: float, level: float) -> tuple[float, float]:
    """Both roots of ``v(x) = level`` around the minimum ``v(centre)`` of a convex ``v``."""
    low, high = centre / 2.0, centre * 2.0
    while v(low) < level:
        low /= 2.0
    while v(high) < level:
        high *= 2.0

    def f(x: float) -> float:
        return v(x) - level

    return (brentq(f, low, centre, xtol=1e-14, rtol=1e-15),
            brentq(f, centre, high, xtol=1e-14, rtol=1e-15))


def orbit_ranges(p: dict, x0: Sequence[float]) -> tuple[tuple[float, float], tuple[float, float]]:
    """Smallest and largest prey and predator numbers [thousand] on the unforced orbit through ``x0``.

    Without fishing the orbit is the level set ``V(x1, x2) = V(x0)`` of the first integral.
    ``x1`` is extreme where ``x1' = 0``, that is on the line ``x2 = x2*``, and ``x2`` on the
    line ``x1 = x1*``: each range is the pair of roots of V along one line (scipy brentq).

    Returns
    -------
    ((x1_min, x1_max), (x2_min, x2_max))

    Raises
    ------
    AnalysisError
        If the orbits are not closed (see :func:`orbit_period`) or ``x0`` is not positive.
    """
    x1s, x2s = _closed_orbits(p)
    if min(x0) <= 0.0:
        raise AnalysisError(f"orbit ranges need positive populations, not {tuple(x0)}")
    level = pp.first_integral(x0[0], x0[1], p)
    if level <= pp.first_integral(x1s, x2s, p):
        return (x1s, x1s), (x2s, x2s)
    prey = _level_crossings(lambda x: pp.first_integral(x, x2s, p), x1s, level)
    predators = _level_crossings(lambda x: pp.first_integral(x1s, x, p), x2s, level)
    return prey, predators


def small_orbit_periods(p: dict, offsets: Sequence[float]) -> list[tuple[float, float]]:
    """Periods [month] of orbits started at ``x1* (1 + offset), x2*`` for each offset.

    As the offset goes to 0 the period tends to the linearization's ``2 pi / sqrt((a1 - c1) c2)``.
    """
    x1s, x2s = pp.coexistence_equilibrium(p)
    return [(float(e), orbit_period(p, (x1s * (1.0 + e), x2s))) for e in offsets]


@dataclass(frozen=True)
class FishingRun:
    """Outcome of a fishing experiment integrated with solve_ivp.

    Attributes
    ----------
    v1, v2 : float
        Fishing rates [thousand/month].
    t, x : ndarray
        Samples [month], populations (2, n) [thousand] up to the end or the first extinction.
    extinct : str or None
        ``"prey"`` or ``"predator"``, whichever reached zero first; None if neither did.
    t_extinct : float or None
        When [month].
    """

    v1: float
    v2: float
    t: np.ndarray
    x: np.ndarray
    extinct: str | None
    t_extinct: float | None


def fishing_run(p: dict, rates: tuple[float, float], window: tuple[float, float] | None,
                t_end: float = REPORT_DURATION, x0: Sequence[float] | None = None,
                samples_per_month: int = 10) -> FishingRun:
    """Fishing effort 1 always (``window`` None) or only on ``window`` [month].

    Starts from ``x0`` or, by default, the unforced coexistence point (as the report
    does) and stops at the first extinction.
    """
    q = {**p, "v1": rates[0], "v2": rates[1]}
    start = list(x0) if x0 is not None else list(pp.coexistence_equilibrium(p))
    pieces = [(0.0, t_end, 1.0)] if window is None else [
        (0.0, window[0], 0.0), (window[0], window[1], 1.0), (window[1], t_end, 0.0)]
    ts, xs = [np.array([0.0])], [np.array(start, dtype=float)[:, None]]
    for t0, t1, u in pieces:
        grid = np.linspace(t0, t1, max(2, int((t1 - t0) * samples_per_month) + 1))
        sol = solve_ivp(_field(q, u), (t0, t1), start, method="DOP853", rtol=RTOL, atol=ATOL,
                        t_eval=grid, events=[_extinction_event(0), _extinction_event(1),
                                             _blow_up_event(q)])
        ts.append(sol.t[1:])
        xs.append(sol.y[:, 1:])
        for index, name in enumerate(("prey", "predator")):
            if sol.t_events[index].size:
                return FishingRun(rates[0], rates[1], np.concatenate(ts), np.hstack(xs), name,
                                  float(sol.t_events[index][0]))
        start = list(sol.y[:, -1])
    return FishingRun(rates[0], rates[1], np.concatenate(ts), np.hstack(xs), None, None)


def report_fishing_runs(p: dict) -> dict[tuple[tuple[float, float], str], FishingRun]:
    """The report's fishing experiments for parameters ``p``: every rate pair of
    :data:`REPORT_FISHING_RATES`, continuous and in the window, keyed by
    ``((v1, v2), "continuous" | "window")``.  Computed once per parameter set."""
    return dict(_report_fishing_runs(tuple(sorted(p.items()))))


@lru_cache(maxsize=8)
def _report_fishing_runs(key: tuple) -> tuple:
    p = dict(key)
    return tuple(((rates, schedule), fishing_run(p, rates, window))
                 for rates in REPORT_FISHING_RATES
                 for schedule, window in (("continuous", None), ("window", REPORT_WINDOW)))

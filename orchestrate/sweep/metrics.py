"""Reducers: one number per run from its recorded trajectory.

A metric is written ::

    [NAME=]REDUCER:INSTANCE.VARIABLE[OP VALUE][@FROM[:TO]]

=============  ==============================================================
reducer        value
=============  ==============================================================
``final``      last recorded value (at the end of the run, also a run an FMU ended)
``initial``    first recorded value
``min``        smallest value;  ``max``: largest value
``peak``       largest absolute value
``mean``       time average (trapezoidal rule over the window)
``rms``        root mean square, sqrt of the time average of the square
``std``        standard deviation about the time average
``integral``   time integral (trapezoidal rule)
``time_of_min`` / ``time_of_max``   time of the smallest / largest value
``first_time`` first time the condition ``OP VALUE`` holds (OP one of ``<= < >= >``),
               linearly interpolated between the two samples around the crossing;
               NaN if it never holds
=============  ==============================================================

Studies add *weighted RMS* reducers with :func:`register_weighted_rms`: the RMS
of the signal passed through a filter (a frequency weighting, such as the
ISO 2631-1 Wk of :mod:`orchestrate.course.studies.comfort`, registered as ``rms_wk`` by
:mod:`orchestrate.course.studies.sweeps`).  The filter runs from the start of the run,
the window only limits the average; it needs evenly spaced samples (a fixed-step
algorithm).

``@FROM`` keeps the samples at times ``t >= FROM``; ``@FROM:TO`` those with
``FROM <= t <= TO`` (e.g. skip a start-up transient: ``rms:car.a@5``).
The column is called NAME, or the metric text itself when no NAME is given.

Examples: ``rms:car.a``, ``first_time:model.x<=0``, ``t_dead=first_time:model.x<0.001``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..references import split_reference
from ..results import Result

_REDUCERS = ("final", "initial", "min", "max", "peak", "mean", "rms", "std", "integral",
             "time_of_min", "time_of_max", "first_time")
#: Weighted RMS reducers added by :func:`register_weighted_rms`: name -> weighting.
_WEIGHTINGS: dict[str, Callable] = {}
_OPERATORS = {"<=": np.less_equal, "<": np.less, ">=": np.greater_equal, ">": np.greater}
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_PATTERN = re.compile(
    rf"^(?:(?P<name>[A-Za-z_][A-Za-z0-9_]*)=)?(?P<reducer>[a-z_]+):"
    rf"(?P<variable>[A-Za-z_][\w]*\.[A-Za-z_][\w.\[\]]*?)"
    rf"(?:(?P<op><=|>=|<|>)(?P<value>{_NUMBER}))?"
    rf"(?:@(?P<start>{_NUMBER})(?::(?P<stop>{_NUMBER}))?)?$")

SYNTAX = "[NAME=]REDUCER:INSTANCE.VARIABLE[OP VALUE][@FROM[:TO]]"


class MetricError(ValueError):
    """A metric that cannot be parsed or evaluated; the message says why."""


#: A frequency weighting: ``weighting(values, sample_interval)`` -> weighted values (same
#: length), the sample interval in the time unit of the run.
Weighting = Callable[[np.ndarray, float], np.ndarray]


def register_weighted_rms(name: str, weighting: Weighting) -> None:
    """Add the reducer ``name``: the RMS of the signal weighted by ``weighting``.

    Parameters
    ----------
    name : str
        Reducer name, as written in metrics (``name:instance.variable@FROM``).
    weighting : callable
        ``weighting(values, sample_interval)`` -> weighted values, a module-level
        function (a metric holds it, and is sent to Dask workers by reference).

    Raises
    ------
    MetricError
        ``name`` is a built-in reducer or not a lower-case identifier.
    """
    if name in _REDUCERS or not re.fullmatch(r"[a-z_]+", name):
        raise MetricError(f"cannot register reducer {name!r}: choose a lower-case name that "
                          f"is not one of {', '.join(_REDUCERS)}")
    _WEIGHTINGS[name] = weighting


def reducer_names() -> tuple[str, ...]:
    """The built-in reducers, then the registered weighted RMS reducers."""
    return (*_REDUCERS, *_WEIGHTINGS)


@dataclass(frozen=True)
class Metric:
    """One reducer applied to one recorded variable.

    Parameters
    ----------
    reducer : str
        One of the reducers of this module.
    variable : str
        ``instance.variable`` to reduce.
    operator, threshold : str, float, optional
        Condition of ``first_time`` (``"<="``, ``0.0``).
    start, stop : float, optional
        Time window (inclusive); None: from the start / to the end of the run.
    name : str, optional
        Column name; defaults to the metric's text.
    weighting : callable, optional
        The filter of a weighted RMS reducer, filled in from the registered ones.
    """

    reducer: str
    variable: str
    operator: str | None = None
    threshold: float | None = None
    start: float | None = None
    stop: float | None = None
    name: str | None = None
    weighting: Callable | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.reducer in _WEIGHTINGS and self.weighting is None:
            object.__setattr__(self, "weighting", _WEIGHTINGS[self.reducer])
        if self.reducer not in _REDUCERS and self.weighting is None:
            raise MetricError(f"unknown reducer {self.reducer!r} in metric {self.text!r}; "
                              f"reducers: {', '.join(reducer_names())}")
        if (self.reducer == "first_time") != (self.operator is not None):
            raise MetricError(
                f"metric {self.text!r}: " + ("first_time needs a condition, e.g. "
                                              f"first_time:{self.variable}<=0"
                                              if self.reducer == "first_time" else
                                              f"only first_time takes a condition ({self.operator})"))
        if self.operator is not None and self.operator not in _OPERATORS:
            raise MetricError(f"metric {self.text!r}: operator {self.operator!r} is not one of "
                              f"{', '.join(_OPERATORS)}")
        if self.start is not None and self.stop is not None and not self.stop > self.start:
            raise MetricError(f"metric {self.text!r}: the window @{self.start:g}:{self.stop:g} "
                              "is empty: TO must be greater than FROM")

    @property
    def text(self) -> str:
        """The metric in its written form (without NAME=)."""
        text = f"{self.reducer}:{self.variable}"
        if self.operator is not None:
            text += f"{self.operator}{self.threshold:g}"
        if self.start is not None:
            text += f"@{self.start:g}" + (f":{self.stop:g}" if self.stop is not None else "")
        return text

    @property
    def column(self) -> str:
        """Column name in the results table."""
        return self.name or self.text

    @property
    def instance(self) -> str:
        return split_reference(self.variable)[0]

    def evaluate(self, result: Result) -> float:
        """The metric's value for one run.

        Raises
        ------
        MetricError
            The window holds no sample of the run (the message names the window and
            the run's span), or a weighted metric's samples are not evenly spaced.
        """
        t = np.asarray(result.time, dtype=float)
        x = np.asarray(result[self.variable], dtype=float)
        if self.weighting is not None:
            if len(t) < 3:
                return math.nan
            steps = np.diff(t)
            h = float(np.median(steps))
            if np.max(np.abs(steps - h)) > 1e-6 * h:
                raise MetricError(f"metric {self.text!r} needs evenly spaced samples; choose a "
                                  "fixed-step algorithm (or an output interval)")
            x = self.weighting(x, h)
        keep = np.ones(len(t), dtype=bool)
        tolerance = 1e-9 * max(1.0, abs(t[-1])) if len(t) else 0.0
        if self.start is not None:
            keep &= t >= self.start - tolerance
        if self.stop is not None:
            keep &= t <= self.stop + tolerance
        if len(t) and not keep.any():
            raise MetricError(f"metric {self.text!r}: the window {self.window_text()} holds no "
                              f"sample of the run from {t[0]:g} to {t[-1]:g}: choose FROM and TO "
                              "within the run")
        t, x = t[keep], x[keep]
        if len(t) == 0:
            return math.nan
        return float(_reduce(self, t, x))

    def window_text(self) -> str:
        """The window as written: ``@FROM``, ``@FROM:TO``, or ``the whole run``."""
        if self.start is None:
            return "the whole run"
        return f"@{self.start:g}" + (f":{self.stop:g}" if self.stop is not None else "")

    def outside(self, start_time: float, stop_time: float) -> bool:
        """Whether the window misses the run from ``start_time`` to ``stop_time`` altogether."""
        tolerance = 1e-9 * max(1.0, abs(stop_time))
        return ((self.start is not None and self.start > stop_time + tolerance)
                or (self.stop is not None and self.stop < start_time - tolerance))


def _time_average(t: np.ndarray, y: np.ndarray) -> float:
    if len(t) == 1 or t[-1] == t[0]:
        return float(np.mean(y))
    return float(np.trapezoid(y, t) / (t[-1] - t[0]))


def _reduce(metric: Metric, t: np.ndarray, x: np.ndarray) -> float:
    r = metric.reducer
    if r == "final":
        return x[-1]
    if r == "initial":
        return x[0]
    if r == "min":
        return np.min(x)
    if r == "max":
        return np.max(x)
    if r == "peak":
        return np.max(np.abs(x))
    if r == "mean":
        return _time_average(t, x)
    if r == "rms" or metric.weighting is not None:
        return math.sqrt(_time_average(t, x * x))
    if r == "std":
        mean = _time_average(t, x)
        return math.sqrt(max(_time_average(t, (x - mean) ** 2), 0.0))
    if r == "integral":
        return float(np.trapezoid(x, t)) if len(t) > 1 else 0.0
    if r == "time_of_min":
        return t[int(np.argmin(x))]
    if r == "time_of_max":
        return t[int(np.argmax(x))]
    # first_time
    holds = _OPERATORS[metric.operator](x, metric.threshold)
    if not holds.any():
        return math.nan
    i = int(np.argmax(holds))
    if i == 0 or x[i] == x[i - 1]:
        return t[i]
    fraction = (metric.threshold - x[i - 1]) / (x[i] - x[i - 1])
    return t[i - 1] + min(max(fraction, 0.0), 1.0) * (t[i] - t[i - 1])


def parse_metric(text: str) -> Metric:
    """Parse ``[NAME=]REDUCER:INSTANCE.VARIABLE[OP VALUE][@FROM[:TO]]``.

    Raises
    ------
    MetricError
        With the expected syntax and, for an unknown reducer, the known ones.
    """
    match = _PATTERN.match(text.replace(" ", ""))
    if match is None:
        reducer = text.partition(":")[0].partition("=")[2] or text.partition(":")[0]
        hint = (f"; reducers: {', '.join(reducer_names())}" if reducer not in reducer_names() else "")
        raise MetricError(f"malformed metric {text!r}: write {SYNTAX}, e.g. "
                          f"rms:INSTANCE.VARIABLE or first_time:INSTANCE.VARIABLE<=0{hint}")
    g = match.groupdict()
    return Metric(
        reducer=g["reducer"], variable=g["variable"], operator=g["op"],
        threshold=float(g["value"]) if g["value"] is not None else None,
        start=float(g["start"]) if g["start"] is not None else None,
        stop=float(g["stop"]) if g["stop"] is not None else None, name=g["name"])


def as_metric(metric: Metric | str) -> Metric:
    """A Metric from a Metric or its text."""
    return metric if isinstance(metric, Metric) else parse_metric(metric)

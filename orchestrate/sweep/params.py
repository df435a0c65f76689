"""Swept parameters: axes written ``instance.name=SPEC``, grids and random samples.

========================  =====================================================
SPEC                      values
========================  =====================================================
``START:STOP:N``          N evenly spaced values from START to STOP (both included)
``START:STOP:N:log``      N values evenly spaced on a log scale (START, STOP > 0)
``START:STOP``            the interval, for random sampling (``--random N``)
``A,B,C``                 these values (numbers, true/false, or text for String
                          parameters such as ``road.iso_class=A,C,E``)
``VALUE``                 one value
========================  =====================================================

A grid is the Cartesian product of the axes (the first axis varies slowest).  A
random sample draws each parameter independently: uniformly in [START, STOP]
(log-uniformly with ``:log``; whole numbers for Integer parameters, inclusive),
or uniformly among listed values; ``lhs`` uses a Latin hypercube instead of
independent draws.  The draws come from ``numpy.random.default_rng(seed)``
(``scipy.stats.qmc.LatinHypercube(seed=...)``), so a seed always gives the same runs.
"""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass

import numpy as np

from ..errors import FMULoadError
from ..fmu import FMUFile
from ..references import UnknownReferenceError, find_instance, find_variable, split_reference
from ..structure import System
from ..values import article, not_settable, parse_scalar, settable_names, to_fmi

#: Most runs one sweep may have: a bigger grid or sample is refused before anything is built.
MAX_RUNS = 1_000_000

SYNTAX = "instance.name=START:STOP:N (or START:STOP:N:log, START:STOP with --random, A,B,C, VALUE)"
_REFERENCE = re.compile(r"^[A-Za-z_]\w*\.[A-Za-z_][\w.\[\]]*$")


class ParameterError(ValueError):
    """A swept parameter that is malformed or does not exist; the message says why."""


@dataclass(frozen=True)
class Axis:
    """One swept parameter.

    Parameters
    ----------
    reference : str
        ``instance.name`` of a parameter (or input) of the base system.
    start, stop : float, optional
        Range (inclusive); with ``count`` a grid, without one a range to sample.
    count : int, optional
        Number of grid points.
    log : bool
        Log spacing (grid) or log-uniform sampling (random).
    values : tuple, optional
        Explicit values instead of a range.
    """

    reference: str
    start: float | None = None
    stop: float | None = None
    count: int | None = None
    log: bool = False
    values: tuple | None = None

    @property
    def instance(self) -> str:
        return split_reference(self.reference)[0]

    @property
    def variable(self) -> str:
        return split_reference(self.reference)[1]

    def grid_values(self) -> list:
        """Grid values; ParameterError if the axis is a bare range."""
        if self.values is not None:
            return list(self.values)
        if self.count is None:
            raise ParameterError(f"parameter {self.reference}: a grid needs the number of points, "
                                 f"write {self.reference}={self.start:g}:{self.stop:g}:N "
                                 "(or sample the range with --random N)")
        if self.log:
            return [float(v) for v in np.geomspace(self.start, self.stop, self.count)]
        return [float(v) for v in np.linspace(self.start, self.stop, self.count)]

    def describe(self) -> str:
        if self.values is not None:
            return f"{self.reference}={','.join(_text(v) for v in self.values)}"
        text = f"{self.reference}={self.start!r}:{self.stop!r}"
        if self.count is not None:
            text += f":{self.count}"
        return text + (":log" if self.log else "")


def _text(value) -> str:
    return ("true" if value else "false") if isinstance(value, bool) else str(value)


def _number(text: str, where: str) -> float:
    if "_" in text:  # float() and int() read 1_0 as 10
        raise ParameterError(f"malformed --param {where!r}: {text!r} is not a number (no '_' "
                             "between digits)")
    try:
        value = float(text)
    except ValueError:
        raise ParameterError(f"malformed --param {where!r}: {text!r} is not a number; "
                             f"write {SYNTAX}") from None
    if not math.isfinite(value):
        raise ParameterError(f"malformed --param {where!r}: {text!r} is not a finite number")
    return value


def parse_axis(text: str) -> Axis:
    """Parse ``instance.name=SPEC`` (see the module documentation)."""
    reference, eq, spec = text.partition("=")
    reference, spec = reference.strip(), spec.strip()
    if not eq or not spec:
        raise ParameterError(f"malformed --param {text!r}: write {SYNTAX}")
    if not _REFERENCE.match(reference):
        raise ParameterError(f"malformed --param {text!r}: {reference!r} must be "
                             "instance.name, e.g. car.k")
    if ":" in spec:
        parts = spec.split(":")
        log = parts[-1].lower() == "log"
        if log:
            parts = parts[:-1]
        if len(parts) not in (2, 3):
            raise ParameterError(f"malformed --param {text!r}: write {SYNTAX}")
        start, stop = _number(parts[0], text), _number(parts[1], text)
        count = None
        if len(parts) == 3:
            try:
                if "_" in parts[2]:
                    raise ValueError(parts[2])
                count = int(parts[2])
            except ValueError:
                raise ParameterError(f"malformed --param {text!r}: N = {parts[2]!r} must be a "
                                     "whole number of points") from None
            if count < 1:
                raise ParameterError(f"malformed --param {text!r}: N = {count} must be at least 1")
        if log and not (start > 0 and stop > 0):
            raise ParameterError(f"malformed --param {text!r}: log spacing needs START and "
                                 "STOP greater than 0")
        if count == 1 and stop != start:
            raise ParameterError(f"malformed --param {text!r}: N = 1 is the single point START, "
                                 f"so STOP would be ignored; write {reference}={parts[0]} for one "
                                 "value, or N of 2 or more for a grid")
        if count != 1 and not stop > start:
            raise ParameterError(f"malformed --param {text!r}: STOP must be greater than START")
        return Axis(reference, start, stop, count, log)
    values = tuple(parse_scalar(v.strip()) for v in spec.split(","))
    if any(v == "" for v in values):
        raise ParameterError(f"malformed --param {text!r}: empty value in the list")
    return Axis(reference, values=values)


def as_axis(axis: Axis | str) -> Axis:
    return axis if isinstance(axis, Axis) else parse_axis(axis)


# -- checking against the FMUs ---------------------------------------------------
def _coerce(info, value, where: str):
    if info.type == "String" and isinstance(value, (int, float)) and not isinstance(value, bool):
        value = _text(value)  # a listed value that reads as a number is the text of a String
    try:
        return to_fmi(info.type, value)
    except ValueError as error:
        raise ParameterError(f"parameter {where}: {error}") from None


def check_axes(axes: list[Axis], system: System) -> dict[str, object]:
    """Check every axis against the FMUs of ``system``; return VariableInfo by reference.

    Raises
    ------
    ParameterError
        For an unknown instance or variable, a variable that is not a settable
        parameter or input, an input that a connection feeds, a parameter swept
        twice, or a value of the wrong type.
    """
    infos: dict[str, object] = {}
    for axis in axes:
        if axis.reference in infos:
            raise ParameterError(f"parameter {axis.reference} is swept twice: give it once")
        try:
            find_instance(axis.instance, system.instances)
            fmu = FMUFile.open(system.instances[axis.instance].path)
            settable = settable_names(fmu.variables.values())
            info = find_variable(fmu, axis.variable, "parameter", settable)
        except UnknownReferenceError as error:
            raise ParameterError(f"unknown parameter {axis.reference}: {error}") from None
        except FMULoadError as error:
            raise ParameterError(f"parameter {axis.reference}: {error}") from None
        if not_settable(info):
            raise ParameterError(f"{axis.reference} is {article(info.causality)} ({info.variability}), "
                                 f"not a parameter: sweep one of {', '.join(settable)}")
        feeding = next((c for c in system.connections if c.sink == axis.reference), None)
        if feeding is not None:
            raise ParameterError(f"{axis.reference} is fed by the connection {feeding}, so a swept "
                                 "value would never be used: sweep a parameter of its source instead")
        if axis.values is not None:
            for value in axis.values:
                _coerce(info, value, axis.reference)
        elif info.type not in ("Real", "Integer", "Enumeration"):
            raise ParameterError(f"parameter {axis.reference} is a {info.type}: list its values "
                                 f"(A,B,C) instead of a range")
        elif info.type != "Real" and axis.count is not None:
            for value in axis.grid_values():
                _coerce(info, round(value, 9), axis.reference)
        infos[axis.reference] = info
    return infos


# -- plans -------------------------------------------------------------------------
def grid_size(axes: list[Axis]) -> int:
    """Number of runs of the grid of ``axes``, computed without building it."""
    size = 1
    for axis in axes:
        size *= len(axis.values) if axis.values is not None else (axis.count or 1)
    return size


def check_size(size: int, what: str, limit: int = MAX_RUNS) -> None:
    """Refuse a plan of more than ``limit`` runs (ParameterError naming the size and the fix)."""
    if size > limit:
        raise ParameterError(f"the {what} has {size} runs, more than the limit of {limit}: use "
                             "fewer points per --param (START:STOP:N), or split the sweep into "
                             "several over parts of the range")


def grid(axes: list[Axis], infos: dict[str, object]) -> list[dict[str, object]]:
    """The Cartesian product of the axes' values (first axis slowest), typed."""
    columns = []
    for axis in axes:
        info = infos[axis.reference]
        values = axis.grid_values()
        if info.type != "Real":
            values = [round(v, 9) if isinstance(v, float) else v for v in values]
        columns.append([_coerce(info, v, axis.reference) for v in values])
    names = [a.reference for a in axes]
    return [dict(zip(names, combo)) for combo in itertools.product(*columns)]


def random_sample(axes: list[Axis], infos: dict[str, object], count: int, seed: int,
                  method: str = "uniform") -> list[dict[str, object]]:
    """``count`` random points: independent draws (``uniform``) or a Latin hypercube (``lhs``)."""
    if count < 1:
        raise ParameterError(f"--random {count}: the number of runs must be at least 1")
    if method == "lhs":
        from scipy.stats import qmc

        unit = qmc.LatinHypercube(d=len(axes), seed=seed).random(count) if axes else np.zeros((count, 0))
    elif method == "uniform":
        unit = np.random.default_rng(seed).random((count, len(axes)))
    else:
        raise ParameterError(f"unknown sampling method {method!r}: choose uniform or lhs")
    runs = [{} for _ in range(count)]
    for j, axis in enumerate(axes):
        info = infos[axis.reference]
        u = unit[:, j]
        if axis.values is not None:
            picks = np.minimum((u * len(axis.values)).astype(int), len(axis.values) - 1)
            values = [axis.values[k] for k in picks]
        elif info.type in ("Integer", "Enumeration"):
            low, high = math.ceil(axis.start - 1e-9), math.floor(axis.stop + 1e-9)
            values = [int(low + min(int(x * (high - low + 1)), high - low)) for x in u]
        elif axis.log:
            values = [float(v) for v in np.exp(np.log(axis.start) + u * np.log(axis.stop / axis.start))]
        else:
            values = [float(v) for v in axis.start + u * (axis.stop - axis.start)]
        for run, value in zip(runs, values):
            run[axis.reference] = _coerce(info, value, axis.reference)
    return runs

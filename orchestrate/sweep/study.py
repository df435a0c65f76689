"""A named parameter study: a base case with default axes and metrics, and its report.

A study packages a sweep someone runs again and again: ``orchestrate sweep NAME``
takes its axes and metrics unless the command line gives others, and writes the
study's figures and summary after the table.  The studies themselves (systems,
variables, reports) live outside the engine, e.g. :mod:`orchestrate.course.studies.sweeps`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from ..case import Case
from .engine import Sweep


@dataclass
class Study:
    """A named parameter study.

    Parameters
    ----------
    name : str
        Name on the command line (``orchestrate sweep NAME``).
    description : str
        One line saying what it studies.
    base : Case
        The case every run starts from.
    axes : list of str
        Default swept parameters (see :mod:`.params`).
    metrics : list of str
        Default reducers (see :mod:`.metrics`).
    report : callable, optional
        ``report(table, out_dir)`` writes the study's figures and summary and returns
        the paths written.
    examples : tuple of str
        Command-line arguments after ``orchestrate sweep`` that show the study, for the
        command's help.
    """

    name: str
    description: str
    base: Case
    axes: list
    metrics: list
    report: Callable | None = field(repr=False, default=None)
    examples: tuple[str, ...] = ()

    def sweep(self, axes: list | None = None, metrics: list | None = None, **options) -> Sweep:
        """The study's sweep (default axes and metrics unless given; ``points=`` for explicit runs)."""
        if options.get("points") is not None:
            axes = []
        else:
            axes = list(axes or self.axes)
        return Sweep(self.base, axes=axes, metrics=list(metrics or self.metrics), **options)

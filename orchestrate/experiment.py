"""The experiment of a run: its time span, step, master algorithm, recording and time unit.

One :class:`Experiment` value is what a scenario case, a sweep's base case, an
SSP's DefaultExperiment and :func:`orchestrate.simulate` share.  Unset values
(None) come from the FMUs with :meth:`Experiment.with_defaults`, which also
checks the whole experiment once.

>>> from orchestrate.experiment import Experiment
>>> Experiment(stop_time=10.0, step_size=1e-3).algorithm
'jacobi'
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from typing import TYPE_CHECKING

from .errors import OrchestrateError
from .fmu import FMUFile
from .units import BASE_UNITS, Unit
from .values import is_number

if TYPE_CHECKING:
    from .algorithms import MasterAlgorithm

#: Time unit of FMUs that declare no independent variable with a unit.
DEFAULT_TIME_UNIT = "s"

#: The time units an experiment accepts, with their length in seconds (a month is a twelfth
#: of a Julian year); any other unit is accepted only where the FMUs define it as a time
#: (UnitDefinitions with the exponents of ``s``).
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "ns": 1e-9, "min": 60.0, "h": 3600.0,
              "d": 86400.0, "day": 86400.0, "week": 604800.0, "month": 2629800.0,
              "year": 31557600.0, "yr": 31557600.0, "a": 31557600.0}
_SECOND = Unit("s", tuple(int(b == "s") for b in BASE_UNITS))


def _defined_times(fmus: Mapping[str, FMUFile]) -> set[str]:
    """The units the FMUs define as times (UnitDefinitions that :mod:`orchestrate.units` converts to s)."""
    return {name for fmu in fmus.values() for name, unit in fmu.units.items()
            if unit.exponents == _SECOND.exponents}


def check_time_unit(unit: object, fmus: Mapping[str, FMUFile] | None = None) -> None:
    """Refuse a time unit that is not a time.

    Parameters
    ----------
    unit : object
        The experiment's ``time_unit`` (None: from the FMUs, not checked here).
    fmus : mapping of str to FMUFile, optional
        The FMUs, whose UnitDefinitions may define more time units.

    Raises
    ------
    OrchestrateError
        ``unit`` is not text, or neither in :data:`TIME_UNITS` nor a time the FMUs define
        (the message lists what is accepted).
    """
    if unit is None or (isinstance(unit, str) and unit in TIME_UNITS):
        return
    defined = _defined_times(fmus or {}) - set(TIME_UNITS)
    if isinstance(unit, str) and unit in defined:
        return
    more = f", or a time unit the FMUs define ({', '.join(sorted(defined))})" if defined else (
        ", or a time unit the FMUs define in their UnitDefinitions")
    raise OrchestrateError(f"time unit {unit!r} is not a unit of time: use one of "
                           f"{', '.join(TIME_UNITS)}{more}")


def _from_fmus(fmus: Mapping[str, FMUFile], attribute: str, pick, what: str) -> float:
    """``pick`` (min or max) of a DefaultExperiment attribute over the FMUs that state it."""
    values = [getattr(f, attribute) for f in fmus.values() if getattr(f, attribute) is not None]
    if not values:
        raise OrchestrateError(f"no {what} given and no FMU has a DefaultExperiment {what}: "
                               f"pass {what.replace(' ', '_')}")
    return pick(values)


def declared_time_unit(fmu: FMUFile) -> str | None:
    """Unit of the FMU's independent variable (FMI 2.0 ``causality="independent"``), or None.

    Parameters
    ----------
    fmu : FMUFile
        An opened FMU.

    Returns
    -------
    str or None
        The unit (e.g. ``"s"``, ``"month"``); None if the FMU declares no
        independent variable or gives it no unit.
    """
    return next((v.unit for v in fmu.variables.values()
                 if v.causality == "independent" and v.unit), None)


def time_unit_of(fmus: Mapping[str, FMUFile]) -> str:
    """The time unit the FMUs declare, :data:`DEFAULT_TIME_UNIT` if none declares one.

    Parameters
    ----------
    fmus : mapping of str to FMUFile
        Instance name -> FMU.

    Returns
    -------
    str
        The one unit of every FMU that declares its independent variable's unit.

    Raises
    ------
    OrchestrateError
        Two FMUs declare different time units (the message names them and says
        to pass ``time_unit``).
    """
    declared = {name: unit for name, fmu in fmus.items()
                if (unit := declared_time_unit(fmu)) is not None}
    units = set(declared.values())
    if len(units) > 1:
        listed = ", ".join(f"{name} in {unit}" for name, unit in declared.items())
        raise OrchestrateError(f"the FMUs count time in different units ({listed}): pass "
                               "time_unit to say which unit the experiment's times are in")
    return units.pop() if units else DEFAULT_TIME_UNIT


@dataclass(frozen=True)
class Experiment:
    """When and how a system is simulated.

    Attributes
    ----------
    start_time, stop_time : float or None
        Span of the run [time unit]; None: from the FMUs' DefaultExperiment
        (start: the first FMU's, 0 if none; stop: the latest).
    step_size : float or None
        Communication step [time unit]; None: the smallest DefaultExperiment stepSize.
    algorithm : str, class or MasterAlgorithm
        Master algorithm (see :mod:`orchestrate.algorithms`).
    algorithm_options : mapping
        Options of the algorithm (``rtol``, ``atol``, ``min_step``, ``max_step`` for adaptive;
        ``early_return``, ``event_mode`` for jacobi, gauss_seidel and breakpoints).
    output_interval : float or None
        Recording interval [time unit]; None records every communication point.
    time_unit : str or None
        Unit of every time above; None: the unit the FMUs declare for their
        independent variable (``s`` if none does).
    tolerance : float or None
        Relative tolerance [1] given to every FMU (fmi2SetupExperiment,
        fmi3EnterInitializationMode) for its own solver; None: each FMU's
        DefaultExperiment tolerance, and none at all to an FMU that states none
        (see :meth:`tolerance_for`).
    """

    start_time: float | None = None
    stop_time: float | None = None
    step_size: float | None = None
    algorithm: "str | type | MasterAlgorithm" = "jacobi"
    algorithm_options: Mapping[str, object] = field(default_factory=dict)
    output_interval: float | None = None
    time_unit: str | None = None
    tolerance: float | None = None

    def __post_init__(self) -> None:
        # a copy: the caller's dict changing later does not change this experiment
        object.__setattr__(self, "algorithm_options", dict(self.algorithm_options or {}))
        if self.algorithm is None:
            object.__setattr__(self, "algorithm", "jacobi")

    def with_defaults(self, fmus: Mapping[str, FMUFile]) -> "Experiment":
        """This experiment with every unset value taken from the FMUs, checked.

        Parameters
        ----------
        fmus : mapping of str to FMUFile
            Instance name -> FMU (e.g. from :meth:`orchestrate.System.check`).

        Returns
        -------
        Experiment
            Start, stop and step as floats and a time unit, never None.

        Raises
        ------
        OrchestrateError
            A value is missing everywhere, the stop time is not after the start
            time, or the FMUs disagree on the time unit.
        """
        start = self.start_time
        if start is None:
            start = next((f.default_start for f in fmus.values()), 0.0)
        stop = self.stop_time
        if stop is None:
            stop = _from_fmus(fmus, "default_stop", max, "stop time")
        step = self.step_size
        if step is None:
            step = _from_fmus(fmus, "default_step", min, "step size")
        unit = self.time_unit if self.time_unit is not None else time_unit_of(fmus)
        resolved = replace(self, start_time=start, stop_time=stop, step_size=step, time_unit=unit)
        resolved.validate(fmus)  # before converting: a text is refused, not read as a number
        return replace(resolved, start_time=float(start), stop_time=float(stop),
                       step_size=float(step))

    def tolerance_for(self, fmu: FMUFile) -> float | None:
        """The relative tolerance [1] an instance of ``fmu`` is given: this experiment's, else the
        FMU's DefaultExperiment tolerance, else None (the FMU is told no tolerance is defined)."""
        return self.tolerance if self.tolerance is not None else fmu.default_tolerance

    def validate(self, fmus: Mapping[str, FMUFile] | None = None) -> None:
        """Check the values that are set (unset ones are checked once filled in).

        Parameters
        ----------
        fmus : mapping of str to FMUFile, optional
            The FMUs, whose UnitDefinitions may define more time units (see :func:`check_time_unit`).

        Raises
        ------
        OrchestrateError
            The stop time is not a number greater than the start time, the
            start time is not a finite number, the step size, output
            interval or tolerance is not a positive number, or the time unit is not a time.
        """
        check_time_unit(self.time_unit, fmus)
        start = 0.0 if self.start_time is None else self.start_time
        if self.stop_time is not None and not (
                _is_finite(start) and _is_finite(self.stop_time) and self.stop_time > start):
            raise OrchestrateError(f"stop time {self.stop_time!r} must be a number greater than "
                                   f"the start time {self.start_time!r}")
        if not _is_finite(start):
            raise OrchestrateError(f"start time {self.start_time!r} must be a finite number")
        for label, value in (("step size", self.step_size), ("output interval", self.output_interval),
                             ("tolerance", self.tolerance)):
            if value is not None and not (_is_finite(value) and value > 0):
                raise OrchestrateError(f"{label} {value!r} must be a positive number")


def _is_finite(value: object) -> bool:
    """Whether ``value`` is a finite real number, Python's or numpy's (not a bool, not a text)."""
    return is_number(value) and math.isfinite(value)

@dataclass(frozen=True)
class ExperimentOverrides:
    """Settings a user gives (on the command line) that win over a case's or an SSP's own.

    Attributes
    ----------
    stop_time, step_size, output_interval : float or None
        [time unit]; None keeps the experiment's own.
    algorithm : str or None
        Master algorithm; None keeps the experiment's own.
    tolerance : float or None
        Relative tolerance [1] of the FMUs' solvers; None keeps the experiment's own.
    """

    stop_time: float | None = None
    step_size: float | None = None
    algorithm: str | None = None
    output_interval: float | None = None
    tolerance: float | None = None

    def apply(self, experiment: Experiment) -> Experiment:
        """``experiment`` with every setting given here (not None) replaced."""
        given = {f.name: getattr(self, f.name) for f in fields(self) if getattr(self, f.name) is not None}
        return replace(experiment, **given)


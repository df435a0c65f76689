"""Declarative description of a unit's interface: variables, units, parameter checks.

Every unit module declares its variables once, as a tuple of :class:`Variable`.
The FMI model description, the slave's getters and setters, parameter validation,
the documentation tables and orchestrate's parameter sets are all derived from
that single declaration.

Only the Python standard library is used: this module runs inside the FMUs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

#: SI exponents and scale factor of every unit the units use:
#: name -> (factor, {base unit: exponent}).  ``month`` is 1/12 of a Julian year.
UNIT_DEFINITIONS: dict[str, tuple[float, dict[str, int]]] = {
    "1": (1.0, {}),
    "m": (1.0, {"m": 1}),
    "m/s": (1.0, {"m": 1, "s": -1}),
    "m/s2": (1.0, {"m": 1, "s": -2}),
    "s": (1.0, {"s": 1}),
    "Hz": (1.0, {"s": -1}),
    "kg": (1.0, {"kg": 1}),
    "N": (1.0, {"kg": 1, "m": 1, "s": -2}),
    "N/m": (1.0, {"kg": 1, "s": -2}),
    "N.s/m": (1.0, {"kg": 1, "s": -1}),
    "1/m": (1.0, {"m": -1}),
    "m3": (1.0, {"m": 3}),
    "month": (2629800.0, {"s": 1}),
    "1/month": (1.0 / 2629800.0, {"s": -1}),
    "thousand": (1000.0, {}),
    "thousand/month": (1000.0 / 2629800.0, {"s": -1}),
    "1/(thousand.month)": (1.0 / (1000.0 * 2629800.0), {"s": -1}),
}

REAL, INTEGER, BOOLEAN, STRING = "Real", "Integer", "Boolean", "String"


@dataclass(frozen=True)
class Variable:
    """One FMI scalar variable of a unit.

    Parameters
    ----------
    name : str
        FMI name, also the attribute name on the model object.
    causality : str
        ``"parameter"``, ``"input"``, ``"output"`` or ``"independent"`` (the unit's
        time: FMI 2.0 allows one such variable, Real, continuous, without start).
    type : str
        ``"Real"``, ``"Integer"``, ``"Boolean"`` or ``"String"``.
    start : float, int, bool or str, optional
        Start value of parameters and inputs (outputs and the independent variable
        have none: they are calculated).
    unit : str, optional
        Unit name, a key of :data:`UNIT_DEFINITIONS` (Real variables only).
    description : str
        Human-readable description.
    minimum, maximum : float, optional
        Allowed range of a parameter; checked at initialization.
    exclusive_minimum : bool
        If true the minimum itself is not allowed (``value > minimum``).
    choices : tuple of str, optional
        Allowed values of a String parameter.
    depends_on : tuple of str
        Inputs an output depends on directly (direct feedthrough).  Empty for
        outputs that depend only on the state.
    variability : str, optional
        FMI variability; defaults to ``fixed`` for parameters, ``continuous`` for
        Real inputs/outputs and ``discrete`` otherwise.
    """

    name: str
    causality: str
    type: str = REAL
    start: float | int | bool | str | None = None
    unit: str | None = None
    description: str = ""
    minimum: float | None = None
    maximum: float | None = None
    exclusive_minimum: bool = False
    choices: tuple[str, ...] | None = None
    depends_on: tuple[str, ...] = field(default_factory=tuple)
    variability: str | None = None

    @property
    def settable(self) -> bool:
        """True for parameters and inputs: the variables a host sets, which have a start value."""
        return self.causality in ("parameter", "input")

    @property
    def fmi_variability(self) -> str:
        """FMI variability attribute of this variable."""
        if self.variability is not None:
            return self.variability
        if self.causality == "parameter":
            return "fixed"
        return "continuous" if self.type == REAL else "discrete"

    def allowed_range(self) -> str:
        """Describe the allowed values of a parameter in words, e.g. ``'> 0 kg'``."""
        if self.choices is not None:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        unit = f" {self.unit}" if self.unit and self.unit != "1" else ""
        parts = []
        if self.minimum is not None:
            parts.append(("> " if self.exclusive_minimum else ">= ") + f"{self.minimum:g}{unit}")
        if self.maximum is not None:
            parts.append(f"<= {self.maximum:g}{unit}")
        text = " and ".join(parts) if parts else "any value"
        return f"a finite number {text}" if self.type == REAL and parts else (
            "a finite number" if self.type == REAL else text)

    def violation(self, value: object) -> str | None:
        """What is wrong with ``value`` for this variable (``'is below the allowed range'``), or None."""
        if self.type == REAL:
            if not isinstance(value, (int, float)) or isinstance(value, bool):
                return "is not a number"
            if math.isnan(value) or math.isinf(value):
                return "is not finite"
        if self.type in (REAL, INTEGER):
            if self.minimum is not None and (
                value < self.minimum or (self.exclusive_minimum and value == self.minimum)
            ):
                return "is below the allowed range"
            if self.maximum is not None and value > self.maximum:
                return "is above the allowed range"
        elif self.type == STRING and self.choices is not None and value not in self.choices:
            return "is not a known choice"
        return None

    def check(self, value: object) -> str | None:
        """Return a message if ``value`` is not allowed for this parameter, else None."""
        problem = self.violation(value)
        if problem is None:
            return None
        unit = f" {self.unit}" if self.unit and self.unit != "1" else ""
        return f"parameter {self.name} = {value!r}{unit} {problem}: it must be {self.allowed_range()}"


def independent_time(unit: str) -> Variable:
    """The unit's time as its FMI 2.0 independent variable, counted in ``unit``.

    Parameters
    ----------
    unit : str
        A key of :data:`UNIT_DEFINITIONS` (``s``, ``month``): the unit of the
        DefaultExperiment, of ``fmi2DoStep``'s times and of a get of ``time``.

    Returns
    -------
    Variable
        ``time``, causality ``independent``, continuous, Real, without start.
    """
    return Variable("time", "independent", unit=unit,
                    description=f"Simulation time [{unit}]: the time the unit has reached")


@dataclass(frozen=True)
class UnitSpec:
    """Everything a host needs to know about a unit, besides its behaviour.

    Parameters
    ----------
    name : str
        Model identifier and FMU file name (``quarter_car`` -> ``quarter_car.fmu``).
    description : str
        One-line description.
    variables : tuple of Variable
        The unit's interface, in value-reference order.
    parameter_sets : dict
        Named parameter sets: set name -> {parameter name: value}.  The first is the
        default and equals the variables' start values.
    start_time, stop_time, step_size : float
        DefaultExperiment of the FMU [:attr:`time_unit`].
    event_time : str, optional
        The output that holds the unit's next time event (a generator's breakpoint
        [:attr:`time_unit`]): FMI 3 announces it as ``nextEventTime`` in Event Mode.
    returns_early : bool
        The step locates events inside it and may stop at the first (FMI 3
        ``mightReturnEarlyFromDoStep``; :attr:`.model.UnitModel.return_early`).
    """

    name: str
    description: str
    variables: tuple[Variable, ...]
    parameter_sets: dict[str, dict[str, object]]
    start_time: float
    stop_time: float
    step_size: float
    event_time: str | None = None
    returns_early: bool = False

    @property
    def has_events(self) -> bool:
        """True if the unit has events for an FMI 3 Event Mode (time events or located ones)."""
        return self.event_time is not None or self.returns_early

    @property
    def time_unit(self) -> str:
        """Unit of the independent variable (:func:`independent_time`), ``s`` if none is declared."""
        return next((v.unit for v in self.variables if v.causality == "independent" and v.unit), "s")

    def variable(self, name: str) -> Variable:
        """Return the variable called ``name``; raise KeyError naming the known ones."""
        for v in self.variables:
            if v.name == name:
                return v
        known = ", ".join(v.name for v in self.variables)
        raise KeyError(f"{self.name} has no variable {name!r}; known: {known}")

    def by_causality(self, causality: str) -> tuple[Variable, ...]:
        """Variables of one causality, in declaration order."""
        return tuple(v for v in self.variables if v.causality == causality)

    def parameter_set(self, set_name: str) -> dict[str, object]:
        """Return a copy of a named parameter set; raise KeyError naming the known sets."""
        try:
            return dict(self.parameter_sets[set_name])
        except KeyError:
            known = ", ".join(self.parameter_sets)
            raise KeyError(
                f"{self.name} has no parameter set {set_name!r}; known sets: {known}"
            ) from None

    def check_parameters(self, values: dict[str, object]) -> list[str]:
        """Check every parameter value against its declared range; return all problems."""
        problems = []
        for v in self.by_causality("parameter"):
            if v.name in values:
                message = v.check(values[v.name])
                if message:
                    problems.append(message)
        return problems


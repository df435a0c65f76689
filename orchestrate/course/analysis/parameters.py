"""Parameter values of a unit for the analysis: named set, overrides, range checks.

The values come from the unit's own declaration (:class:`fmus.runtime.spec.UnitSpec`),
so the analysis uses exactly the start values, named sets and ranges the FMU uses.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from fmus.runtime.spec import UnitSpec

from ...values import to_fmi
from .errors import AnalysisError


def parse_assignment(text: str) -> tuple[str, str]:
    """Split a ``NAME=VALUE`` command-line assignment into its two parts.

    Raises
    ------
    AnalysisError
        If there is no ``=`` or the name is empty.
    """
    name, sep, value = text.partition("=")
    if not sep or not name.strip():
        raise AnalysisError(f"--param expects NAME=VALUE, got {text!r}")
    return name.strip(), value.strip()


def _convert(spec: UnitSpec, name: str, value: object) -> object:
    """Convert a (possibly textual) value to the declared type of parameter ``name``."""
    try:
        variable = spec.variable(name)
    except KeyError:
        variable = None
    if variable is None or variable.causality != "parameter":
        known = ", ".join(v.name for v in spec.by_causality("parameter"))
        raise AnalysisError(f"{spec.name} has no parameter {name!r}; known parameters: {known}")
    if not isinstance(value, str):
        return value
    try:
        return to_fmi(variable.type, value)
    except ValueError as error:
        raise AnalysisError(f"parameter {name}: {error}") from None


def resolve_parameters(spec: UnitSpec, set_name: str | None = None,
                       overrides: Mapping[str, object] | Iterable[tuple[str, object]] = ()
                       ) -> dict[str, object]:
    """All parameter values of a unit: start values, then a named set, then overrides.

    Parameters
    ----------
    spec : UnitSpec
        The unit's declaration (``fmus.runtime.quarter_car.SPEC``, ...).
    set_name : str, optional
        Named parameter set; the unit's default set if None.
    overrides : mapping or iterable of (name, value)
        Values that replace the set's; strings are converted to the declared type.

    Returns
    -------
    dict
        Parameter name -> value, for every parameter of the unit.

    Raises
    ------
    AnalysisError
        Unknown set or parameter, unconvertible value, or a value out of its range.
    """
    values = {v.name: v.start for v in spec.by_causality("parameter")}
    name = set_name if set_name is not None else next(iter(spec.parameter_sets))
    try:
        values.update(spec.parameter_set(name))
    except KeyError as error:
        raise AnalysisError(error.args[0]) from None
    items = overrides.items() if isinstance(overrides, Mapping) else overrides
    for key, value in items:
        values[key] = _convert(spec, key, value)
    problems = spec.check_parameters(values)
    if problems:
        raise AnalysisError("; ".join(problems))
    return values


def default_set(spec: UnitSpec) -> str:
    """Name of the unit's default parameter set (the first one declared)."""
    return next(iter(spec.parameter_sets))

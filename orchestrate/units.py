"""Units of FMI and SSP: definitions and the affine conversions between them.

A unit is SI base-unit exponents plus ``factor`` and ``offset``: a value ``v``
in the unit is ``factor * v + offset`` in SI.  Converting from unit ``a`` to
unit ``b`` is therefore ``v_b = (a.factor * v_a + a.offset - b.offset) / b.factor``,
allowed only when the exponents agree.  The SSP importer and the connection
checks of :class:`~orchestrate.structure.System` both convert with
:func:`conversion`.
"""

from __future__ import annotations

from dataclasses import dataclass

from .errors import OrchestrateError

#: Base units in the order of :attr:`Unit.exponents` (as in SSP and FMI 2.0).
BASE_UNITS = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")


class UnitError(OrchestrateError):
    """Two units cannot be converted: one is not defined, or they measure different quantities."""


class UnitWarning(UserWarning):
    """A connection joins a variable with a unit to one without: its value is copied unconverted."""


@dataclass(frozen=True)
class Unit:
    """A unit definition (``ssc:Unit`` or FMI ``Unit``).

    Parameters
    ----------
    name : str
        Unit name (``mm``, ``degC``).
    exponents : tuple of int
        Exponents of :data:`BASE_UNITS`.
    factor, offset : float
        A value ``v`` in this unit is ``factor * v + offset`` in SI.
    """

    name: str
    exponents: tuple[int, ...] = (0,) * len(BASE_UNITS)
    factor: float = 1.0
    offset: float = 0.0

    def dimension(self) -> str:
        """The exponents written as ``kg.m.s-2`` (``1`` if dimensionless)."""
        parts = [f"{b}{e if e != 1 else ''}" for b, e in zip(BASE_UNITS, self.exponents) if e]
        return ".".join(parts) or "1"


def fmu_units(model_description) -> dict[str, Unit]:
    """The unit definitions of an FMU (fmpy ModelDescription), by name."""
    result: dict[str, Unit] = {}
    for unit in getattr(model_description, "unitDefinitions", None) or []:
        base = unit.baseUnit
        if base is None:
            continue
        exponents = tuple(int(getattr(base, b, 0) or 0) for b in BASE_UNITS)
        result[unit.name] = Unit(unit.name, exponents, float(base.factor or 1.0),
                                 float(base.offset or 0.0))
    return result


def conversion(source: str, target: str, *tables: dict[str, Unit], where: str = "",
               define: str = "add its Unit to the FMU's UnitDefinitions") -> tuple[float, float]:
    """(factor, offset) that convert a value in unit ``source`` to unit ``target``.

    Parameters
    ----------
    source, target : str
        Unit names.
    *tables : dict
        Unit definitions by name, looked up in order.
    where : str
        What converts (starts the error message).
    define : str
        How to define a missing unit (ends the error message).

    Raises
    ------
    UnitError
        A unit is not defined, or the two measure different quantities.
    """
    if source == target:
        return 1.0, 0.0
    found = {}
    for name in (source, target):
        for table in tables:
            if name in table:
                found[name] = table[name]
                break
        else:
            raise UnitError(f"{where}: cannot convert from unit {source!r} to {target!r}: unit "
                            f"{name!r} is not defined ({define})")
    a, b = found[source], found[target]
    if a.exponents != b.exponents:
        raise UnitError(f"{where}: cannot convert from unit {source!r} ({a.dimension()}) to "
                        f"{target!r} ({b.dimension()}): they measure different quantities")
    return a.factor / b.factor, (a.offset - b.offset) / b.factor

"""SSP / FMI unit definitions and the affine conversions between them.

A unit is SI base-unit exponents plus ``factor`` and ``offset``: a value ``v``
in the unit is ``factor * v + offset`` in SI.  Converting from unit ``a`` to
unit ``b`` is therefore ``v_b = (a.factor * v_a + a.offset - b.offset) / b.factor``,
allowed only when the exponents agree.
"""

from __future__ import annotations

from dataclasses import dataclass
from xml.etree.ElementTree import Element

from .errors import SSPError
from .xmlutil import child, children, real

#: Base units in the order of :attr:`Unit.exponents` (as in SSP and FMI 2.0).
BASE_UNITS = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")


@dataclass(frozen=True)
class Unit:
    """A unit definition (``ssc:Unit`` or FMI ``Unit``)."""

    name: str
    exponents: tuple[int, ...] = (0,) * len(BASE_UNITS)
    factor: float = 1.0
    offset: float = 0.0

    def dimension(self) -> str:
        """The exponents written as ``kg.m.s-2`` (``1`` if dimensionless)."""
        parts = [f"{b}{e if e != 1 else ''}" for b, e in zip(BASE_UNITS, self.exponents) if e]
        return ".".join(parts) or "1"


def read_ssc_units(units: Element | None, where: str) -> dict[str, Unit]:
    """The ``ssc:Unit`` definitions inside an ``ssd:Units`` / ``ssv:Units`` element."""
    result: dict[str, Unit] = {}
    if units is None:
        return result
    for unit in children(units, "ssc", "Unit"):
        name = unit.get("name", "")
        base = child(unit, "ssc", "BaseUnit")
        if base is None:
            raise SSPError(f"{where}: ssc:Unit {name!r} has no ssc:BaseUnit")
        try:
            exponents = tuple(int(base.get(b, "0")) for b in BASE_UNITS)
        except ValueError:
            raise SSPError(f"{where}: ssc:Unit {name!r}: base-unit exponents must be integers") from None
        result[name] = Unit(name, exponents, real(base, "factor", where, 1.0),
                            real(base, "offset", where, 0.0))
    return result


def fmu_units(model_description) -> dict[str, Unit]:
    """The unit definitions of an FMU (fmpy ModelDescription)."""
    result: dict[str, Unit] = {}
    for unit in getattr(model_description, "unitDefinitions", None) or []:
        base = unit.baseUnit
        if base is None:
            continue
        exponents = tuple(int(getattr(base, b, 0) or 0) for b in BASE_UNITS)
        result[unit.name] = Unit(unit.name, exponents, float(base.factor or 1.0),
                                 float(base.offset or 0.0))
    return result


def conversion(source: str, target: str, *tables: dict[str, Unit], where: str = "") -> tuple[float, float]:
    """(factor, offset) that convert a value in unit ``source`` to unit ``target``.

    The definitions are looked up in ``tables`` in order.

    Raises
    ------
    SSPError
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
            raise SSPError(f"{where}: cannot convert from unit {source!r} to {target!r}: unit "
                           f"{name!r} is not defined (add an ssc:Unit to ssd:Units)")
    a, b = found[source], found[target]
    if a.exponents != b.exponents:
        raise SSPError(f"{where}: cannot convert from unit {source!r} ({a.dimension()}) to "
                       f"{target!r} ({b.dimension()}): they measure different quantities")
    return a.factor / b.factor, (a.offset - b.offset) / b.factor

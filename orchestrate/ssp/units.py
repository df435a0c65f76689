"""SSP unit definitions (``ssc:Unit``) and conversions that report as SSPError.

The units themselves and their conversion are those of :mod:`orchestrate.units`.
"""

from __future__ import annotations

from xml.etree.ElementTree import Element

from .. import units
from ..units import BASE_UNITS, Unit, UnitError, fmu_units
from .errors import SSPError
from .xmlutil import child, children, real

__all__ = ["BASE_UNITS", "Unit", "conversion", "fmu_units", "read_ssc_units"]


def read_ssc_units(element: Element | None, where: str) -> dict[str, Unit]:
    """The ``ssc:Unit`` definitions inside an ``ssd:Units`` / ``ssv:Units`` element."""
    result: dict[str, Unit] = {}
    if element is None:
        return result
    for unit in children(element, "ssc", "Unit"):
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


def conversion(source: str, target: str, *tables: dict[str, Unit], where: str = "") -> tuple[float, float]:
    """:func:`orchestrate.units.conversion`, raising SSPError (define units in ``ssd:Units``)."""
    try:
        return units.conversion(source, target, *tables, where=where,
                                define="add an ssc:Unit to ssd:Units")
    except UnitError as error:
        raise SSPError(str(error)) from None

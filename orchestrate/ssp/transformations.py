"""The ``ssc`` transformations of a value: ``LinearTransformation`` and the Boolean,
Integer and Enumeration mapping transformations (SSP 1.0 and 2.0).

A transformation is a callable ``transform(value) -> value`` that raises
:class:`ValueError` with the reason when a value does not map (a number where a Boolean
is expected, an integer with no ``ssc:MapEntry``); the caller names the value.
"""

from __future__ import annotations

from dataclasses import dataclass
from xml.etree.ElementTree import Element

from .errors import SSPError
from .xmlutil import boolean, child, children, pretty, real

@dataclass(frozen=True)
class LinearTransformation:
    """``factor * value + offset`` of a number [in the target's unit]."""

    factor: float = 1.0
    offset: float = 0.0
    kind: str = "ssc:LinearTransformation"

    def __call__(self, value: object) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"{value!r} is not a number, which {self.kind} needs")
        return self.factor * value + self.offset


@dataclass(frozen=True)
class MappingTransformation:
    """A table ``source -> target`` of Booleans, integers or enumeration item names."""

    table: dict
    kind: str

    def __call__(self, value: object) -> object:
        key = value
        if self.kind == "ssc:IntegerMappingTransformation":
            if isinstance(value, bool) or not isinstance(value, int):
                raise ValueError(f"{value!r} is not an integer, which {self.kind} maps")
        elif self.kind == "ssc:BooleanMappingTransformation" and not isinstance(value, bool):
            raise ValueError(f"{value!r} is not a Boolean, which {self.kind} maps")
        if key not in self.table:
            sources = ", ".join(_text(source) for source in self.table)
            raise ValueError(f"{_text(value)} is not a source of its {self.kind} (its ssc:MapEntry "
                             f"sources are {sources}): add a MapEntry for it")
        return self.table[key]


def _text(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, str) else str(value)


def read_transformation(owner: Element, where: str):
    """The transformation ``owner`` (an ssd:Connection or ssm:MappingEntry) holds, or None.

    Raises
    ------
    SSPError
        A malformed transformation: a factor that is not a number, a MapEntry without
        source or target, or one source mapped twice.
    """
    linear = child(owner, "ssc", "LinearTransformation")
    if linear is not None:
        return LinearTransformation(real(linear, "factor", where, 1.0), real(linear, "offset", where, 0.0))
    for name, parse in (("BooleanMappingTransformation", _boolean),
                        ("IntegerMappingTransformation", _integer),
                        ("EnumerationMappingTransformation", str)):
        element = child(owner, "ssc", name)
        if element is not None:
            return MappingTransformation(_table(element, parse, where), f"ssc:{name}")
    return None


def _boolean(text: str) -> bool:
    if text.strip() not in ("true", "false", "1", "0"):
        raise ValueError(f"{text!r} is not an xs:boolean")
    return boolean(text)


def _integer(text: str) -> int:
    return int(text.strip())


def _table(element: Element, parse, where: str) -> dict:
    table: dict = {}
    for entry in children(element, "ssc", "MapEntry"):
        source, target = entry.get("source"), entry.get("target")
        if source is None or target is None:
            raise SSPError(f"{where}: {pretty(element.tag)}: an ssc:MapEntry needs source and target")
        try:
            key, value = parse(source), parse(target)
        except ValueError as error:
            raise SSPError(f"{where}: {pretty(element.tag)}: ssc:MapEntry {source!r} -> {target!r}: "
                           f"{error}") from None
        if key in table:
            raise SSPError(f"{where}: {pretty(element.tag)}: source {source!r} is mapped twice")
        table[key] = value
    if not table:
        raise SSPError(f"{where}: {pretty(element.tag)} has no ssc:MapEntry")
    return table

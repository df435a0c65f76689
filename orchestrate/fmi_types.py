"""The variable types of FMI 2.0 and 3.0, and the one rule table of connections between them.

Every variable has a *storage*: the C type its values have in the FMU's
get/set calls.  An FMI 2 ``Real`` and an FMI 3 ``Float64`` are both a C
``double``; an FMI 2 ``Integer`` and ``Enumeration`` an ``int32``; an FMI 3
``Enumeration`` an ``int64``.

A connection ``source -> sink`` is allowed by this table (the sink's value is
the source's value, converted; nothing else is ever converted):

===============================  =============================================
source -> sink                   rule
===============================  =============================================
same storage                     copied
float -> float                   Float32 -> Float64 / Real: copied (exact);
                                 Float64 / Real -> Float32: rounded to nearest,
                                 a finite value beyond +-3.4e38 is an error
integer -> integer               Int8 .. UInt64, FMI 2 Integer (= Int32):
                                 copied when every source value fits the sink
                                 (widening: Int8 -> Int16, UInt16 -> Int32, ...);
                                 otherwise checked at every exchange, a value
                                 outside the sink's range is an error
Enumeration -> Enumeration       as integer -> integer (FMI 2 Int32, FMI 3 Int64)
integer -> Enumeration           checked at every exchange: a value that is not
                                 one of the enumeration's items is an error
Boolean -> Boolean               copied (FMI 2 int, FMI 3 bool)
String -> String                 copied (the text)
Binary -> Binary                 copied (the bytes)
anything else                    refused by ``System.validate``
===============================  =============================================

An error at run time names the connection, the value and the time
(:class:`ValueRangeError`); a value is never wrapped around.
"""

from __future__ import annotations

import ctypes
import math
from dataclasses import dataclass

from .errors import OrchestrateError

#: Largest finite Float32 [-].
FLOAT32_MAX = 3.4028234663852886e38

#: (storage kind, low, high) of each storage: the range of the integers, or None.
_RANGES = {
    "Int8": (-2**7, 2**7 - 1), "UInt8": (0, 2**8 - 1),
    "Int16": (-2**15, 2**15 - 1), "UInt16": (0, 2**16 - 1),
    "Int32": (-2**31, 2**31 - 1), "UInt32": (0, 2**32 - 1),
    "Int64": (-2**63, 2**63 - 1), "UInt64": (0, 2**64 - 1),
}
FLOATS = ("Float32", "Float64")
INTEGERS = tuple(_RANGES)
#: Every FMI 3 variable type orchestrate transfers (Clock is not among them).
FMI3_TYPES = (*FLOATS, *INTEGERS, "Boolean", "String", "Binary", "Enumeration")
#: The ctypes type of each FMI 3 storage.
FMI3_C_TYPES = {
    "Float32": ctypes.c_float, "Float64": ctypes.c_double,
    "Int8": ctypes.c_int8, "UInt8": ctypes.c_uint8, "Int16": ctypes.c_int16,
    "UInt16": ctypes.c_uint16, "Int32": ctypes.c_int32, "UInt32": ctypes.c_uint32,
    "Int64": ctypes.c_int64, "UInt64": ctypes.c_uint64,
    "Boolean": ctypes.c_bool, "String": ctypes.c_char_p,
}
#: Types whose values are not numbers: never recorded, never checked for NaN.
NOT_NUMBERS = ("String", "Binary", "Clock")


class ValueRangeError(OrchestrateError):
    """A value that a connection carries does not fit its sink's type (never wrapped around)."""


def integer_range(type_name: str) -> tuple[int, int]:
    """(lowest, highest) value of the FMI 3 integer type ``type_name``."""
    return _RANGES[type_name]


def storage(type_name: str, fmi_version: int = 2) -> str:
    """The C type that holds values of FMI type ``type_name``, named as an FMI 3 type.

    Parameters
    ----------
    type_name : str
        The variable's type (``Real``, ``Integer``, ``Enumeration``, ``Float32``, ``UInt64``, ...).
    fmi_version : int
        2 or 3: the FMI version of the variable's FMU (an Enumeration is 32 bits in FMI 2, 64 in 3).
    """
    if type_name == "Real":
        return "Float64"
    if type_name == "Integer" or (type_name == "Enumeration" and fmi_version < 3):
        return "Int32"
    if type_name == "Enumeration":
        return "Int64"
    return type_name


def _kind(type_name: str, store: str) -> str:
    if store in FLOATS:
        return "float"
    if type_name == "Enumeration":
        return "enumeration"
    if store in INTEGERS:
        return "integer"
    return store


@dataclass(frozen=True)
class Rule:
    """How one connection converts: ``check`` is None for a plain copy, else ``check(value) -> bool``
    says whether the sink can hold ``value``; ``target`` names the sink's storage in messages.

    ``items`` is the sink's enumeration (declared type name, item values) when the check is
    that the value is one of its items."""

    target: str
    check: object = None
    items: tuple[str, tuple[int, ...]] | None = None

    @property
    def copies(self) -> bool:
        """True if every source value is copied unchecked."""
        return self.check is None

    def misfit(self, value: object, time: float) -> str:
        """Why the sink cannot take ``value`` at ``time`` [the models' time unit], and the fix."""
        if self.items is not None:
            name, values = self.items
            return (f"the value {value!r} is not an item of the sink's enumeration {name} "
                    f"({', '.join(map(str, values))}) at t = {time:g}: feed it one of the items' values")
        return (f"the value {value!r} does not fit the sink's type {self.target} at t = {time:g}: "
                "it is never wrapped around; connect a sink of a wider type")


def _fits_float32(value: float) -> bool:
    """True unless ``value`` is finite and beyond the largest Float32 (infinities and NaN are Float32 too)."""
    return not (math.isfinite(value) and abs(value) > FLOAT32_MAX)


def _range_check(low: int, high: int):
    def fits(value: int) -> bool:
        return low <= value <= high
    return fits


def rule(source: tuple[str, int], sink: tuple[str, int],
         items: tuple[str, tuple[int, ...]] | None = None) -> Rule | None:
    """The rule of a connection from a variable of ``source`` to one of ``sink`` (see the table).

    Parameters
    ----------
    source, sink : (str, int)
        (FMI type, FMI version) of each end.
    items : (str, tuple of int), optional
        The sink's enumeration, when it is an Enumeration: its declared type's name and the
        values of its items (see :attr:`orchestrate.variables.VariableInfo.enumeration`).

    Returns
    -------
    Rule or None
        None when the table refuses the connection.
    """
    a, b = storage(*source), storage(*sink)
    kind_a, kind_b = _kind(source[0], a), _kind(sink[0], b)
    if (kind_a, kind_b) == ("integer", "enumeration"):
        if items is None:  # a type without items: its storage's range
            low, high = _RANGES[b]
            return Rule(b, _range_check(low, high))
        return Rule(b, frozenset(items[1]).__contains__, items)
    if kind_a != kind_b:
        return None
    if a == b:
        return Rule(b)
    if kind_a == "float":
        return Rule(b) if b == "Float64" else Rule(b, _fits_float32)
    if kind_a in ("integer", "enumeration"):
        (low_a, high_a), (low_b, high_b) = _RANGES[a], _RANGES[b]
        if low_b <= low_a and high_a <= high_b:
            return Rule(b)
        return Rule(b, _range_check(low_b, high_b))
    return None


def ssp_type(type_name: str) -> str:
    """The SSP 1.0 type (``ssc:``/``ssv:`` element) of FMI type ``type_name``: every float is a
    Real, every integer and an Enumeration (its item's value) an Integer."""
    store = storage(type_name)
    if store in FLOATS:
        return "Real"
    if store in INTEGERS:
        return "Integer"
    return type_name


def describe_refusal(source: tuple[str, int], sink: tuple[str, int]) -> str:
    """Why :func:`rule` refuses a connection from ``source`` to ``sink`` (the end of a sentence)."""
    return (f"orchestrate connects floats to floats, integers to integers or enumerations, "
            f"enumerations to enumerations and Boolean, String, Binary to their own type only "
            f"(see orchestrate.fmi_types), not FMI {source[1]} {source[0]} to FMI {sink[1]} {sink[0]}")

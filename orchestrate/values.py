"""FMI values: a user's value as a variable's type, its text, and what may be set.

Values reach orchestrate as Python objects (``System.set``, a sweep's grid) or as
text (a command line, an SSV file, a CSV column).  :func:`to_fmi` turns either
into the Python value of one FMI 2.0 type, with the rules every entry point
shares:

===============  ==============================================================
type             accepted
===============  ==============================================================
``Real``         an int or float (Python's or numpy's), or its text; finite (no NaN, no infinity)
``Integer``      a whole int or float (``3``, ``3.0``, ``"3"``) that fits a C
                 ``int`` (:data:`INTEGER_MIN` .. :data:`INTEGER_MAX`)
``Enumeration``  as Integer (an item's value)
``Boolean``      ``True``/``False``, ``0``/``1``, or the text ``true``,
                 ``false``, ``1``, ``0`` (any case)
``String``       text only
===============  ==============================================================

FMI 3.0 types: ``Float64`` as Real, ``Float32`` as Real within +-3.4e38;
``Int8`` .. ``UInt64`` as Integer within their own range; ``Binary`` bytes,
or their hexadecimal text (``"666f6f"``, as a modelDescription writes a start value).

A bool is never taken for a number.  Refusals raise :class:`BadValueError` (a
ValueError) whose message completes a sentence about the variable (``quarter_car.m_R: needs a
number, got 'heavy'``).
"""

from __future__ import annotations

import math
import numbers
import re
from collections.abc import Iterable
from typing import Protocol

import numpy as np

from ssp_values import value_text

from . import fmi_types
from .errors import OrchestrateError

#: The FMI 2.0 scalar variable types.
REAL, INTEGER, BOOLEAN, STRING, ENUMERATION = "Real", "Integer", "Boolean", "String", "Enumeration"
#: Range of an FMI 2.0 Integer (a C ``int``, 32 bits on every platform FMI supports).
INTEGER_MIN, INTEGER_MAX = -2**31, 2**31 - 1
#: Texts of a Boolean (compared in lower case).
TRUE_TEXTS, FALSE_TEXTS = ("true", "1"), ("false", "0")
#: Causalities a master sets, by when: start values before initialization, values while the run steps.
SETTABLE_CAUSALITIES = {"start": ("parameter", "input"), "run": ("input",)}

_WHOLE_NUMBER = re.compile(r"[-+]?\d+")


class BadValueError(OrchestrateError, ValueError):
    """A value that its variable's FMI type cannot hold; the message says what the variable needs."""


class Variable(Protocol):
    """What settability needs of a variable (an FMU's VariableInfo, a unit's declaration)."""

    name: str
    causality: str
    variability: str


def integer_in_range(value: int) -> int:
    """``value`` if an FMI Integer can hold it.

    Raises
    ------
    BadValueError
        Naming the range of an FMI Integer.
    """
    if not INTEGER_MIN <= value <= INTEGER_MAX:
        raise BadValueError(f"{value} does not fit an FMI Integer: it must be between "
                         f"{INTEGER_MIN} and {INTEGER_MAX}")
    return value


def is_number(value: object) -> bool:
    """Whether ``value`` is a real number, Python's or numpy's (``np.float32(60)``), not a bool."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def _number(value: object, needs: str) -> int | float:
    """``value`` (or its text) as an int or float; ValueError saying what is ``needs``.

    A numpy number is a number (an integer type gives an int, a float type a float).
    """
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            raise BadValueError(f"needs {needs}, got {value!r}") from None
    if not is_number(value):
        raise BadValueError(f"needs {needs}, got {value!r}")
    if isinstance(value, numbers.Integral):
        return int(value)
    return float(value)


def to_real(value: object) -> float:
    """``value`` as an FMI Real [the variable's unit]; ValueError unless a finite number."""
    number = _number(value, "a number")
    if not math.isfinite(number):
        raise BadValueError(f"needs a finite number, got {value!r}")
    return float(number)


def to_integer(value: object, check_range: bool = True) -> int:
    """``value`` as an FMI Integer (or Enumeration value); ValueError unless whole and in range
    (the range of an FMI 2 Integer, unless ``check_range`` is False)."""
    if isinstance(value, str) and _WHOLE_NUMBER.fullmatch(value.strip()):
        number = int(value.strip())  # exact, also beyond 2**53 (an Int64, a UInt64)
    else:
        number = _number(value, "an integer")
    if isinstance(number, float):
        if not number.is_integer():  # NaN and infinities are not whole either
            raise BadValueError(f"needs an integer, got {value!r}")
        number = int(number)
    return integer_in_range(number) if check_range else number


def to_boolean(value: object) -> bool:
    """``value`` as an FMI Boolean; ValueError unless a bool, 0, 1 or their text."""
    if isinstance(value, str):
        if value.strip().lower() in TRUE_TEXTS + FALSE_TEXTS:
            return value.strip().lower() in TRUE_TEXTS
    elif isinstance(value, (bool, np.bool_)) or (is_number(value) and value in (0, 1)):
        return bool(value)
    raise BadValueError(f"needs true or false, got {value!r}")


def to_string(value: object) -> str:
    """``value`` as an FMI String; ValueError unless it is text."""
    if not isinstance(value, str):
        raise BadValueError(f"needs a string, got {value!r}")
    return value


def to_binary(value: object) -> bytes:
    """``value`` as an FMI 3 Binary: bytes, or their text in hexadecimal (as a modelDescription writes them)."""
    if isinstance(value, (bytes, bytearray)):
        return bytes(value)
    if isinstance(value, str):
        try:
            return bytes.fromhex(value)
        except ValueError:
            pass
    raise BadValueError(f"needs bytes or their hexadecimal text, got {value!r}")


def _sized_integer(type_name: str):
    low, high = fmi_types.integer_range(type_name)

    def convert(value: object) -> int:
        number = to_integer(value, check_range=False)
        if not low <= number <= high:
            raise BadValueError(f"{number} does not fit an FMI {type_name}: it must be between "
                                f"{low} and {high}")
        return number
    return convert


def _to_float32(value: object) -> float:
    number = to_real(value)
    if abs(number) > fmi_types.FLOAT32_MAX:
        raise BadValueError(f"{value!r} does not fit an FMI Float32: its magnitude must be at most "
                            f"{fmi_types.FLOAT32_MAX:.8g}")
    return number


_CONVERTERS = {REAL: to_real, INTEGER: to_integer, ENUMERATION: to_integer,
               BOOLEAN: to_boolean, STRING: to_string,
               # FMI 3.0
               "Float64": to_real, "Float32": _to_float32, "Binary": to_binary,
               **{name: _sized_integer(name) for name in fmi_types.INTEGERS}}


def to_fmi(type_name: str, value: object) -> float | int | bool | str:
    """``value`` (a Python value or its text) as the Python value of FMI type ``type_name``.

    Parameters
    ----------
    type_name : str
        ``Real``, ``Integer``, ``Enumeration``, ``Boolean`` or ``String``.
    value : object
        The user's value: bool, int, float or str (text from a command line or a file).

    Returns
    -------
    float, int, bool or str
        The value as the type holds it (float for Real, int for Integer and Enumeration).

    Raises
    ------
    BadValueError
        The value does not fit the type; the message says what the variable needs.
    """
    try:
        convert = _CONVERTERS[type_name]
    except KeyError:
        raise BadValueError(f"has the type {type_name!r}, which orchestrate cannot set: "
                         f"it sets {', '.join(_CONVERTERS)}") from None
    return convert(value)


def to_text(type_name: str, value: object) -> str:
    """``value`` checked against FMI type ``type_name`` and written as text that reads back.

    Reals are written with ``repr`` (they read back bit-identical), Booleans as
    ``true``/``false`` (as SSV and XML Schema write them): the text of
    :func:`ssp_values.value_text`.

    Raises
    ------
    BadValueError
        As :func:`to_fmi`.
    """
    return value_text(fmi_types.ssp_type(type_name), to_fmi(type_name, value))


def parse_scalar(text: str) -> bool | int | float | str:
    """A value typed on a command line, before its variable is known.

    ``true``/``false`` (any case) give a bool, a whole number an int, other
    numbers a float; anything else stays text (the value of a String parameter).
    """
    stripped = text.strip()
    if stripped.lower() in ("true", "false"):
        return stripped.lower() == "true"
    if _WHOLE_NUMBER.fullmatch(stripped):
        return int(stripped)
    try:
        return float(stripped)
    except ValueError:
        return text


# -- what may be set ------------------------------------------------------------------
def not_settable(variable: Variable, when: str = "start") -> str | None:
    """Why ``variable`` cannot be set ``when``, or None if it can.

    Parameters
    ----------
    variable : Variable
        An FMU's variable (or a unit's declaration).
    when : str
        ``start``: a start value, set before initialization.  FMI 2.0 lets a
        master set the parameters and the inputs of an FMU then; a constant
        never changes and an output or local variable is the FMU's own.
        ``run``: a value set at a communication point while the run steps
        (from an input file): orchestrate sets inputs only then.

    Raises
    ------
    ValueError
        ``when`` is neither ``start`` nor ``run``.
    """
    try:
        causalities = SETTABLE_CAUSALITIES[when]
    except KeyError:
        raise ValueError(f"when = {when!r}: choose {' or '.join(SETTABLE_CAUSALITIES)}") from None
    if when == "run" and variable.causality not in causalities:
        return f"is {article(variable.causality)}, not an input"
    if variable.causality not in causalities:
        return f"is {article(variable.causality)}; only parameters and inputs can be set"
    if variable.variability == "constant":
        return "is a constant and cannot be set"
    return None


def settable_names(variables: Iterable[Variable]) -> list[str]:
    """Names of the variables a start value can be given to, in the order given."""
    return [v.name for v in variables if not_settable(v) is None]


def article(word: str) -> str:
    """``word`` with its indefinite article: ``an input``, ``a parameter``."""
    return f"an {word}" if word[:1] in "aeiou" else f"a {word}"

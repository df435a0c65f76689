"""Text and JSON forms of numbers, complex values, matrices, polynomials, tables."""

from __future__ import annotations

import math
from collections.abc import Sequence
from decimal import ROUND_HALF_UP, Decimal

import control
import numpy as np

#: Significant digits of numbers in the Markdown report.
DIGITS = 4


#: Significant digits a computed value is trusted to before it is shown: the last
#: bits of a coefficient differ between numpy/scipy builds, and must not move a
#: shown digit when the value lies on a rounding tie (4162.5 is 4163 on every build).
TRUSTED_DIGITS = 12


def number(value: float, digits: int = DIGITS) -> str:
    """A real number with ``digits`` significant digits (``-0`` shown as ``0``).

    The value is first rounded to :data:`TRUSTED_DIGITS`, then half away from
    zero to ``digits``, so the text does not depend on rounding noise.
    """
    value = float(value)
    if value != 0.0 and math.isfinite(value):
        trusted = Decimal(f"{value:.{TRUSTED_DIGITS}g}")
        quantum = Decimal(1).scaleb(trusted.adjusted() - digits + 1)
        value = float(trusted.quantize(quantum, rounding=ROUND_HALF_UP))
    text = f"{value:.{digits}g}"
    return "0" if text in ("-0", "0") else text


def complex_number(value: complex, digits: int = DIGITS) -> str:
    """``a + bi`` with ``digits`` significant digits; a real value without ``i``."""
    value = _denoise(complex(value))
    if value.imag == 0.0:
        return number(value.real, digits)
    sign = "-" if value.imag < 0 else "+"
    return f"{number(value.real, digits)} {sign} {number(abs(value.imag), digits)}i"


def conjugate_pair(value: complex, digits: int = DIGITS) -> str:
    """``a ± bi`` for a complex pole pair, the value alone if it is real."""
    value = _denoise(complex(value))
    if value.imag == 0.0:
        return number(value.real, digits)
    return f"{number(value.real, digits)} ± {number(abs(value.imag), digits)}i"


#: Parts of a complex number, or matrix entries, smaller than this fraction of the
#: largest magnitude are shown as 0 (they are rounding noise of finite differences).
NOISE = 1e-9


def _denoise(value: complex) -> complex:
    scale = abs(value)
    re = 0.0 if abs(value.real) < NOISE * scale else value.real
    im = 0.0 if abs(value.imag) < NOISE * scale else value.imag
    return complex(re, im)


def rational(num: Sequence[float], den: Sequence[float], digits: int = DIGITS) -> str:
    """``num/(den)`` on one line from coefficient lists (descending powers of s)."""
    top = polynomial(num, digits=digits)
    nonzero = [v for v in num if v != 0.0]
    top = top if len(nonzero) <= 1 else f"({top})"
    return f"{top}/({polynomial(den, digits=digits)})"


def polynomial(coefficients: Sequence[float], variable: str = "s", digits: int = DIGITS) -> str:
    """``c0 s^n + c1 s^(n-1) + ...`` without zero terms, e.g. ``s^2 + 33.33 s + 366.7``."""
    c = [float(v) for v in coefficients]
    n = len(c) - 1
    terms = []
    for i, coefficient in enumerate(c):
        if coefficient == 0.0:
            continue
        power = n - i
        magnitude = abs(coefficient)
        text = "" if (magnitude == 1.0 and power > 0) else number(magnitude, digits)
        if power > 0:
            text = (text + " " if text else "") + (variable if power == 1 else f"{variable}^{power}")
        sign = "-" if coefficient < 0 else "+"
        terms.append((sign, text))
    if not terms:
        return "0"
    first_sign, first = terms[0]
    out = ("-" if first_sign == "-" else "") + first
    for sign, text in terms[1:]:
        out += f" {sign} {text}"
    return out


def transfer_function(tf: control.TransferFunction | None, digits: int = DIGITS) -> str:
    """``num/(den)`` on one line, e.g. ``333.3/(s^2 + 33.33 s + 366.7)``; ``0`` for None."""
    if tf is None:
        return "0"
    return rational(tf.num[0][0], tf.den[0][0], digits)


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """A GitHub-flavoured Markdown table (cells are converted with ``str``)."""
    def cell(v: object) -> str:
        return str(v).replace("|", "\\|").replace("\n", " ")
    lines = ["| " + " | ".join(cell(h) for h in header) + " |",
             "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)


def matrix(m: np.ndarray, name: str, digits: int = DIGITS,
           row_labels: Sequence[str] | None = None) -> str:
    """A matrix as an indented text block (Markdown code block) with its name.

    ``row_labels`` (e.g. output names) are written after each row as a comment.
    """
    m = np.atleast_2d(np.asarray(m))
    scale = float(np.max(np.abs(m))) if m.size else 0.0
    m = np.where(np.abs(m) < NOISE * scale, 0.0, m)
    cells = [[complex_number(v, digits) if np.iscomplexobj(m) else number(v, digits) for v in row]
             for row in m]
    width = max((len(c) for row in cells for c in row), default=1)
    rows = ["[" + "  ".join(c.rjust(width) for c in row) + "]" for row in cells]
    if row_labels is not None:
        rows = [f"{r}   # {label}" for r, label in zip(rows, row_labels)]
    pad = " " * (len(name) + 3)
    body = [f"{name} = {rows[0]}"] + [pad + r for r in rows[1:]]
    return "```\n" + "\n".join(body) + "\n```"


def jsonable(value: object) -> object:
    """Convert numpy arrays/scalars, complex numbers and transfer functions for ``json``.

    Complex numbers become ``{"re": ..., "im": ...}``; transfer functions
    ``{"num": [...], "den": [...], "text": "..."}`` (coefficients in descending powers of s).
    """
    if isinstance(value, control.TransferFunction):
        return {"num": jsonable(value.num[0][0]), "den": jsonable(value.den[0][0]),
                "text": transfer_function(value, digits=10)}
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, (complex, np.complexfloating)):
        return {"re": float(value.real), "im": float(value.imag)}
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer, int)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        return float(value)
    return value

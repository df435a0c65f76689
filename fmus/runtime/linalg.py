"""Small dense linear algebra on lists of lists (standard library only).

The FMUs must run in a host whose Python has no numpy, so the few operations the
exact discretization of a linear system needs are written here: products and the
matrix exponential (scaling and squaring with a Taylor series, accurate to a few
units of machine precision for the small, well-scaled matrices used here).
"""

from __future__ import annotations

import math
import operator

Matrix = list[list[float]]

#: More halvings than any finite norm needs to fall below 1/2 (2**1024 > the largest float).
MAX_SQUARINGS = 1100


def identity(n: int) -> Matrix:
    """Return the n x n identity matrix."""
    return [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]


def matmul(a: Matrix, b: Matrix) -> Matrix:
    """Return the matrix product a @ b."""
    bt = list(zip(*b))
    return [[sum(x * y for x, y in zip(row, col)) for col in bt] for row in a]


def matvec(a: Matrix, x: list[float]) -> list[float]:
    """Return the matrix-vector product a @ x."""
    return [sum(map(operator.mul, row, x)) for row in a]  # sums in order, as a generator would


def scale(a: Matrix, factor: float) -> Matrix:
    """Return factor * a."""
    return [[factor * v for v in row] for row in a]


def add(a: Matrix, b: Matrix) -> Matrix:
    """Return a + b."""
    return [[x + y for x, y in zip(ra, rb)] for ra, rb in zip(a, b)]


def norm_inf(a: Matrix) -> float:
    """Return the infinity norm (largest absolute row sum) of a."""
    return max(sum(abs(v) for v in row) for row in a)


def expm(a: Matrix) -> Matrix:
    """Return the matrix exponential exp(a).

    Scaling and squaring: ``a`` is divided by 2**s until its norm is below 1/2,
    the exponential of the scaled matrix is summed as a Taylor series until the
    terms no longer change the sum, and the result is squared s times.  A matrix that
    is not finite (an ``a`` that overflowed) raises FloatingPointError.
    """
    n = len(a)
    norm = norm_inf(a)
    if not math.isfinite(norm):
        raise FloatingPointError(f"the matrix exponential of a matrix of norm {norm} is not finite")
    squarings = 0
    for _ in range(MAX_SQUARINGS):  # a finite norm (below 2**1024) needs 1025 halvings at most
        if not norm > 0.5:
            break
        norm /= 2.0
        squarings += 1
    scaled = scale(a, 0.5**squarings)
    result = identity(n)
    term = identity(n)
    for k in range(1, 40):
        term = scale(matmul(term, scaled), 1.0 / k)
        result = add(result, term)
        if norm_inf(term) <= 1e-18 * norm_inf(result):
            break
    for _ in range(squarings):
        result = matmul(result, result)
    return result

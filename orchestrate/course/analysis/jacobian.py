"""Central finite-difference Jacobian: the numerical linearization of any model function."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

#: Relative step of the central differences: the cube root of the machine epsilon
#: balances truncation (O(h^2)) and rounding (O(eps/h)) errors.
RELATIVE_STEP = float(np.finfo(float).eps) ** (1.0 / 3.0)


def central_jacobian(function: Callable[[np.ndarray], np.ndarray], point: np.ndarray,
                     relative_step: float = RELATIVE_STEP) -> np.ndarray:
    """Jacobian of ``function`` at ``point`` by central finite differences.

    Parameters
    ----------
    function : callable
        Maps a vector of length n to a vector of length m (any units).
    point : array_like, shape (n,)
        Where to linearize.
    relative_step : float
        Step for component i is ``relative_step * max(1, |point[i]|)``.

    Returns
    -------
    ndarray, shape (m, n)
        ``d function_j / d point_i`` in units of function per unit of point.
    """
    x0 = np.asarray(point, dtype=float)
    columns = []
    for i in range(x0.size):
        h = relative_step * max(1.0, abs(x0[i]))
        step = np.zeros_like(x0)
        step[i] = h
        upper = np.asarray(function(x0 + step), dtype=float)
        lower = np.asarray(function(x0 - step), dtype=float)
        columns.append((upper - lower) / (2.0 * h))
    return np.column_stack(columns) if columns else np.zeros((0, 0))

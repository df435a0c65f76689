"""Classification of an equilibrium of a planar system from its eigenvalues."""

from __future__ import annotations

import numpy as np

#: Relative tolerance below which a real or imaginary part counts as zero.
ZERO_TOLERANCE = 1e-9


def classify(eigenvalues: np.ndarray, tolerance: float = ZERO_TOLERANCE) -> str:
    """Name the type of a planar equilibrium from the two eigenvalues of its Jacobian.

    Parameters
    ----------
    eigenvalues : array_like of complex, shape (2,)
        Eigenvalues of the Jacobian [1/time].
    tolerance : float
        Parts smaller than ``tolerance * max(|lambda|)`` count as zero.

    Returns
    -------
    str
        ``"saddle"``, ``"center"``, ``"stable focus"``, ``"unstable focus"``,
        ``"stable node"``, ``"unstable node"`` or ``"degenerate"`` (a zero eigenvalue).
    """
    lam = np.asarray(eigenvalues, dtype=complex)
    if lam.shape != (2,):
        raise ValueError(f"a planar equilibrium has two eigenvalues, got {lam.size}")
    scale = max(float(np.max(np.abs(lam))), np.finfo(float).tiny)
    re = np.where(np.abs(lam.real) < tolerance * scale, 0.0, lam.real)
    im = np.where(np.abs(lam.imag) < tolerance * scale, 0.0, lam.imag)
    if np.any(np.abs(lam) < tolerance * scale) or scale <= np.finfo(float).tiny:
        return "degenerate"
    if np.any(im != 0.0):
        if re[0] == 0.0:
            return "center"
        return "stable focus" if re[0] < 0.0 else "unstable focus"
    if re[0] * re[1] < 0.0:
        return "saddle"
    return "stable node" if re[0] < 0.0 else "unstable node"

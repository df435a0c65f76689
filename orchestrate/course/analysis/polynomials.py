"""Transfer functions without rounding noise in their coefficients."""

from __future__ import annotations

import control
import numpy as np

#: Coefficients smaller than this fraction of a polynomial's largest are rounding noise.
COEFFICIENT_TOLERANCE = 1e-10


def trim(coefficients: np.ndarray) -> np.ndarray:
    """Zero rounding noise in polynomial coefficients and drop vanishing leading terms."""
    c = np.array(coefficients, dtype=float)
    scale = float(np.max(np.abs(c))) if c.size else 0.0
    c[np.abs(c) <= COEFFICIENT_TOLERANCE * scale] = 0.0
    nonzero = np.flatnonzero(c)
    return c[nonzero[0]:] if nonzero.size else np.zeros(1)


def siso_transfer_function(system: control.StateSpace, output: int, input_name: str,
                           output_name: str) -> control.TransferFunction:
    """``control.ss2tf`` of one output of a single-input system, coefficients trimmed."""
    tf = control.ss2tf(system[output, 0])
    return control.tf(trim(tf.num[0][0]), trim(tf.den[0][0]), inputs=[input_name],
                      outputs=[output_name])

"""The two-mass oscillator benchmark on the ``oscillator_mass`` C FMU: parameters, system, exact solution.

Mass 1 (spring c and damper d to the wall) takes the coupling force F_in; mass 2
(spring and damper to the wall, coupling spring c_k and damper d_k to mass 1)
takes the displacement and velocity of mass 1 and returns the force F_out.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.linalg import expm

from orchestrate import System

#: Parameters of the two instances [kg, N/m, N s/m, m, m/s].
MASS_1 = {"m": 1.0, "c": 1.0, "d": 0.1, "x0": 1.0, "v0": 0.0}
MASS_2 = {"m": 2.0, "c": 2.0, "d": 0.2, "c_k": 4.0, "d_k": 0.2, "x0": 0.0, "v0": 0.5}


def oscillator_system(path: str | Path, mass_1: dict = MASS_1, mass_2: dict = MASS_2) -> System:
    """mass_1 and mass_2, two instances of the FMU at ``path``, coupled by force and displacement."""
    s = System()
    s.add("mass_1", path, parameters=dict(mass_1))
    s.add("mass_2", path, parameters=dict(mass_2))
    s.connect("mass_1.x", "mass_2.x_in")
    s.connect("mass_1.v", "mass_2.v_in")
    s.connect("mass_2.F_out", "mass_1.F_in")
    return s


def system_matrix(mass_1: dict = MASS_1, mass_2: dict = MASS_2) -> np.ndarray:
    """A of the monolithic oscillator, dz/dt = A z with z = [x1, v1, x2, v2] [1/s, 1/s^2]."""
    m1, c1, d1 = mass_1["m"], mass_1["c"], mass_1["d"]
    m2, c2, d2, ck, dk = mass_2["m"], mass_2["c"], mass_2["d"], mass_2["c_k"], mass_2["d_k"]
    return np.array([
        [0, 1, 0, 0],
        [-(c1 + ck) / m1, -(d1 + dk) / m1, ck / m1, dk / m1],
        [0, 0, 0, 1],
        [ck / m2, dk / m2, -(c2 + ck) / m2, -(d2 + dk) / m2],
    ])


def analytic(t: np.ndarray, mass_1: dict = MASS_1, mass_2: dict = MASS_2) -> np.ndarray:
    """[x1, v1, x2, v2] [m, m/s] of the monolithic oscillator at times ``t`` [s], exp(A t) z0.

    A is diagonalized (V exp(L t) V^-1); the last row is checked against scipy's expm.
    """
    a = system_matrix(mass_1, mass_2)
    z0 = np.array([mass_1["x0"], mass_1["v0"], mass_2["x0"], mass_2["v0"]])
    eigenvalues, vectors = np.linalg.eig(a)
    modes = np.linalg.solve(vectors, z0)
    z = (vectors @ (modes[:, None] * np.exp(np.outer(eigenvalues, t)))).real.T
    assert np.allclose(z[-1], expm(a * t[-1]) @ z0, rtol=0, atol=1e-12)
    return z

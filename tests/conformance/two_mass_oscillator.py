"""The two-mass oscillator benchmark on the ``oscillator_mass`` C FMU: parameters and system.

Mass 1 (spring c and damper d to the wall) takes the coupling force F_in; mass 2
(spring and damper to the wall, coupling spring c_k and damper d_k to mass 1)
takes the displacement and velocity of mass 1 and returns the force F_out.
"""

from __future__ import annotations

from pathlib import Path

from orchestrate import System

#: Parameters of the two instances [kg, N/m, N s/m, m, m/s].
MASS_1 = {"m": 1.0, "c": 1.0, "d": 0.1, "x0": 1.0, "v0": 0.0}
MASS_2 = {"m": 2.0, "c": 2.0, "d": 0.2, "c_k": 4.0, "d_k": 0.2, "x0": 0.0, "v0": 0.5}


def oscillator_system(path: str | Path) -> System:
    """mass_1 and mass_2, two instances of the FMU at ``path``, coupled by force and displacement."""
    s = System()
    s.add("mass_1", path, parameters=MASS_1)
    s.add("mass_2", path, parameters=MASS_2)
    s.connect("mass_1.x", "mass_2.x_in")
    s.connect("mass_1.v", "mass_2.v_in")
    s.connect("mass_2.F_out", "mass_1.F_in")
    return s

"""The project's FMI units: sources, built FMUs (``fmus/<name>.fmu``) and their runtime.

``fmus.runtime`` holds the equations and models; ``fmus.build`` turns them into FMUs.
"""

from pathlib import Path

#: Names of the units, in build order.
UNITS = ("quarter_car", "predator_prey", "road_profile", "fishing_input")

#: Folder where build_fmus.py writes the FMUs.
FMU_DIR = Path(__file__).resolve().parent


def fmu_path(name: str) -> Path:
    """Path of the built FMU of unit ``name`` (``fmus/<name>.fmu``)."""
    return FMU_DIR / f"{name}.fmu"

"""The project's FMI units: sources, built FMUs (``fmus/<name>.fmu``) and their runtime.

``fmus.runtime`` holds the equations and models; ``fmus.build`` turns them into FMUs.
"""

import importlib
from pathlib import Path
from types import ModuleType

#: Names of the units, in build order: the one list of them (the build, the tests and
#: the tools derive theirs from it).
UNITS = ("quarter_car", "predator_prey", "road_profile", "fishing_input")

#: Folder where build_fmus.py writes the FMUs.
FMU_DIR = Path(__file__).resolve().parent


def fmu_path(name: str) -> Path:
    """Path of the built FMU of unit ``name`` (``fmus/<name>.fmu``)."""
    return FMU_DIR / f"{name}.fmu"


def unit_module(name: str) -> ModuleType:
    """The runtime module of unit ``name`` (``fmus.runtime.<name>``, which declares its ``SPEC``).

    Raises
    ------
    KeyError
        If ``name`` is not one of :data:`UNITS` (the message names them).
    """
    if name not in UNITS:
        raise KeyError(f"unknown unit {name!r}: choose from {', '.join(UNITS)}")
    return importlib.import_module(f"{__name__}.runtime.{name}")

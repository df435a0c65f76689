"""The project's FMI units: sources, built FMUs (``fmus/<name>.fmu``) and their runtime.

``fmus.runtime`` holds the equations and models; ``fmus.build`` turns them into FMUs.
"""

import importlib
import os
from pathlib import Path
from types import ModuleType

#: Names of the units, in build order: the one list of them (the build, the tests and
#: the tools derive theirs from it).
UNITS = ("quarter_car", "predator_prey", "road_profile", "fishing_input")

#: Folder where build_fmus.py writes the FMUs.
FMU_DIR = Path(__file__).resolve().parent


#: Subfolder of the FMI 3.0 builds (``fmus/fmi3/<name>.fmu``).
FMI3_FOLDER = "fmi3"
#: Environment variable choosing the FMI version of :func:`fmu_path`'s default (``2`` or ``3``).
FMI_VERSION_VARIABLE = "FMU_COURSE_FMI_VERSION"


def fmu_path(name: str, fmi_version: int | None = None) -> Path:
    """Path of the built FMU of unit ``name``: ``fmus/<name>.fmu`` (FMI 2.0) or
    ``fmus/fmi3/<name>.fmu`` (FMI 3.0).

    Parameters
    ----------
    name : str
        Unit name, one of :data:`UNITS`.
    fmi_version : int, optional
        2 or 3; default: the environment variable ``FMU_COURSE_FMI_VERSION``, else 2
        (so every scenario runs on the FMI 3 builds with ``FMU_COURSE_FMI_VERSION=3``).

    Raises
    ------
    ValueError
        If the version is neither 2 nor 3 (the message names the variable if it came from it).
    """
    if fmi_version is None:
        text = os.environ.get(FMI_VERSION_VARIABLE, "").strip() or "2"
        if text not in ("2", "3"):
            raise ValueError(f"{FMI_VERSION_VARIABLE}={text!r}: set it to 2 or 3 (the FMI version "
                             "of the units' builds)")
        fmi_version = int(text)
    if fmi_version == 2:
        return FMU_DIR / f"{name}.fmu"
    if fmi_version == 3:
        return FMU_DIR / FMI3_FOLDER / f"{name}.fmu"
    raise ValueError(f"fmi_version = {fmi_version!r}: the units are built as FMI 2 and FMI 3")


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

"""Compile the FMI 3.0 conformance models (``models/*.c`` + ``*.xml``) into FMUs.

An FMI 3.0 FMU holds ``modelDescription.xml`` and
``binaries/x86_64-linux/<identifier>.so``, compiled with the system's C compiler
from the model and the generic FMI 3.0 Co-Simulation front end
(``framework.c``).  The FMI 3.0 headers are the ones fmpy installs
(``fmpy/c-code/fmi3*.h``, BSD-2-Clause, Modelica Association); nothing is
downloaded.  A recipe with ``fmi=2`` compiles the same model source against the
FMI 2.0 front end of ``../cfmu`` instead (``-DCFMU_FMI=2``), for the same model
in both versions.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import zipfile
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
MODELS = HERE / "models"
FMI2_FRONT_END = HERE.parent / "cfmu"


@dataclass(frozen=True)
class Recipe:
    """How one FMU is made.

    Attributes
    ----------
    source : str
        ``models/<source>.c``.
    description : str
        ``models/<description>.xml``; its modelIdentifier is replaced by the
        FMU's name when the two differ (one XML for several builds).
    fmi : int
        3, or 2 for the FMI 2.0 front end of ``tests/conformance/cfmu``.
    omit : tuple of str
        API functions left out of the library (only ``fmi3GetFloat32`` is
        supported by ``framework.c``).
    """

    source: str
    description: str
    fmi: int = 3
    omit: tuple[str, ...] = ()


#: Every FMU this folder builds, by name (its modelIdentifier and file stem).
RECIPES: dict[str, Recipe] = {
    "time_events": Recipe("time_events", "time_events"),
    "bouncing_ball": Recipe("bouncing_ball", "bouncing_ball"),
    "stop_at": Recipe("stop_at", "stop_at"),
    "tolerance_probe3": Recipe("tolerance_probe3", "tolerance_probe3"),
    "all_types": Recipe("all_types", "all_types"),
    "partial_api": Recipe("partial_api", "partial_api"),
    "partial_api_no_get_float32": Recipe("partial_api", "partial_api", omit=("fmi3GetFloat32",)),
    "oscillator_mass3": Recipe("oscillator_mass", "oscillator_mass3"),
    "oscillator_mass2": Recipe("oscillator_mass", "oscillator_mass2", fmi=2),
}


def fmi3_headers() -> Path:
    """The folder of the installed FMI 3.0 headers (``fmi3Functions.h`` ...), shipped with fmpy.

    Raises
    ------
    FileNotFoundError
        If the installed fmpy has no ``c-code/fmi3Functions.h``.
    """
    import fmpy

    folder = Path(fmpy.__file__).resolve().parent / "c-code"
    if not (folder / "fmi3Functions.h").is_file():
        raise FileNotFoundError(f"{folder / 'fmi3Functions.h'} does not exist: fmpy >= 0.3 ships the FMI 3 headers")
    return folder


def build_fmu(name: str, out_dir: str | Path) -> Path:
    """Build ``<out_dir>/<name>.fmu`` from its recipe in :data:`RECIPES`.

    Parameters
    ----------
    name : str
        A key of :data:`RECIPES`; also the FMU's modelIdentifier.
    out_dir : str or Path
        Folder for the FMU (created if missing).

    Returns
    -------
    Path
        The FMU file.

    Raises
    ------
    KeyError
        If there is no recipe of that name.
    RuntimeError
        If the XML does not name its model or the C compiler fails (its output is in the message).
    """
    if name not in RECIPES:
        raise KeyError(f"no FMU {name!r}; the FMUs are {', '.join(sorted(RECIPES))}")
    recipe = RECIPES[name]
    source, description = MODELS / f"{recipe.source}.c", MODELS / f"{recipe.description}.xml"
    xml = description.read_text()
    identifier = f'modelIdentifier="{recipe.description}"'
    if identifier not in xml:
        raise RuntimeError(f"{description}: the modelIdentifier must be {recipe.description!r}")
    xml = xml.replace(identifier, f'modelIdentifier="{name}"')
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    work = out_dir / f"{name}.build"
    shutil.rmtree(work, ignore_errors=True)
    platform = "x86_64-linux" if recipe.fmi == 3 else "linux64"
    (work / "binaries" / platform).mkdir(parents=True)
    library = work / "binaries" / platform / f"{name}.so"
    compiler = os.environ.get("CC", "cc")
    if recipe.fmi == 3:
        front_end = [str(HERE / "framework.c"), "-I", str(HERE), "-I", str(fmi3_headers())]
    else:
        front_end = [str(FMI2_FRONT_END / "framework.c"), "-I", str(FMI2_FRONT_END), "-DCFMU_FMI=2"]
    command = [compiler, "-shared", "-fPIC", "-O2", "-Wall", "-Werror", "-fvisibility=hidden",
               *front_end, *(f"-DCFMU3_OMIT_{f}" for f in recipe.omit), str(source),
               "-o", str(library), "-lm"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"compiling {name} failed:\n{' '.join(command)}\n{done.stderr}")
    fmu = out_dir / f"{name}.fmu"
    partial = out_dir / f"{name}.fmu.partial"
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("modelDescription.xml", xml)
        archive.write(library, f"binaries/{platform}/{name}.so")
    partial.replace(fmu)
    shutil.rmtree(work, ignore_errors=True)
    return fmu

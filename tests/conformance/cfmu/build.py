"""Compile a conformance-suite model (``models/<name>.c`` + ``models/<name>.xml``) into an FMU.

The FMU holds ``modelDescription.xml`` and ``binaries/linux64/<name>.so``,
compiled with the system's C compiler from the model and the generic FMI 2.0
Co-Simulation front end (``framework.c``).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import zipfile
from collections.abc import Sequence
from pathlib import Path

HERE = Path(__file__).resolve().parent
MODELS = HERE / "models"


def model_names(models: Path = MODELS) -> list[str]:
    """Names of every model in ``models`` (each a ``.c`` with its ``.xml``)."""
    return sorted(p.stem for p in models.glob("*.c") if (models / f"{p.stem}.xml").exists())


def build_c_fmu(name: str, out_dir: str | Path, front_end: Path = HERE,
                include: Sequence[Path] = (), source: str | None = None,
                framework: str = "framework.c", platform: str = "linux64") -> Path:
    """Build ``<out_dir>/<name>.fmu`` from ``models/<name>.c`` and ``models/<name>.xml``.

    Parameters
    ----------
    name : str
        Model name; also the FMU's modelIdentifier (the XML must say so).
    out_dir : str or Path
        Folder for the FMU (created if missing).
    front_end : Path
        The folder of ``framework.c``, ``model.h`` and ``models/`` (default: this one,
        FMI 2.0 Co-Simulation; ``../cfmu_me`` holds the Model Exchange front end).
    include : sequence of Path
        More folders of headers.
    source : str, optional
        The model, ``models/<source>.c`` (default: ``name``; the XML is ``models/<name>.xml``).
    framework : str
        The front end's file in ``front_end``.
    platform : str
        The folder of ``binaries/`` (``x86_64-linux`` for FMI 3.0).

    Returns
    -------
    Path
        The FMU file.

    Raises
    ------
    FileNotFoundError
        If the model's sources do not exist.
    RuntimeError
        If the C compiler fails (its output is in the message).
    """
    models = front_end / "models"
    source, description = models / f"{source or name}.c", models / f"{name}.xml"
    for path in (source, description):
        if not path.exists():
            raise FileNotFoundError(f"{path} does not exist; models are {', '.join(model_names(models))}")
    if f'modelIdentifier="{name}"' not in description.read_text():
        raise RuntimeError(f"{description}: the modelIdentifier must be {name!r}")
    out_dir = Path(out_dir)
    work = out_dir / f"{name}.build"
    shutil.rmtree(work, ignore_errors=True)
    (work / "binaries" / platform).mkdir(parents=True)
    library = work / "binaries" / platform / f"{name}.so"
    compiler = os.environ.get("CC", "cc")
    command = [compiler, "-shared", "-fPIC", "-O2", "-Wall", "-Werror", "-fvisibility=hidden",
               "-I", str(front_end), *(f"-I{folder}" for folder in include),
               str(front_end / framework), str(source), "-o", str(library), "-lm"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"compiling {name} failed:\n{' '.join(command)}\n{done.stderr}")
    fmu = out_dir / f"{name}.fmu"
    partial = out_dir / f"{name}.fmu.partial"
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.write(description, "modelDescription.xml")
        archive.write(library, f"binaries/{platform}/{name}.so")
    partial.replace(fmu)
    shutil.rmtree(work, ignore_errors=True)
    return fmu

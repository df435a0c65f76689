"""Compile a conformance-suite model (``models/<name>.c`` + ``models/<name>.xml``) into an FMU.

The FMU holds ``modelDescription.xml`` and ``binaries/linux64/<name>.so``,
compiled with the system's C compiler from the model and the generic FMI 2.0
Co-Simulation front end (``framework.c``).
"""

from __future__ import annotations

import os
import re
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


def model_files(models: Path, name: str, source: str | None = None) -> tuple[Path, Path]:
    """``models/<source>.c`` (default ``source``: ``name``) and ``models/<name>.xml``;
    FileNotFoundError naming the models there if one is missing."""
    source_file, description = models / f"{source or name}.c", models / f"{name}.xml"
    for path in (source_file, description):
        if not path.exists():
            raise FileNotFoundError(f"{path} does not exist; models are {', '.join(model_names(models))}")
    return source_file, description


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
    source, description = model_files(front_end / "models", name, source)
    if f'modelIdentifier="{name}"' not in description.read_text():
        raise RuntimeError(f"{description}: the modelIdentifier must be {name!r}")
    return compile_fmu(name, [front_end / framework, source], description, [front_end, *include],
                       out_dir, platform=platform)


def compile_fmu(name: str, sources: list[Path], description: Path, includes: list[Path],
                out_dir: str | Path, defines: tuple[str, ...] = (), platform: str = "linux64") -> Path:
    """Compile ``sources`` into ``binaries/<platform>/<name>.so`` and zip it with ``description``
    as ``<out_dir>/<name>.fmu`` (written whole or not at all).

    Parameters
    ----------
    name : str
        The FMU's modelIdentifier and file stem.
    sources : list of Path
        The C files of the library.
    description : Path
        Its modelDescription.xml.
    includes : list of Path
        Folders of the headers (``-I``).
    out_dir : str or Path
        Folder for the FMU (created if missing).
    defines : tuple of str
        Preprocessor definitions (``-D``), as ``NAME=VALUE``.
    platform : str
        The folder of ``binaries/`` (``x86_64-linux`` for FMI 3.0).

    Raises
    ------
    RuntimeError
        If the C compiler fails (its output is in the message).
    """
    out_dir = Path(out_dir)
    work = out_dir / f"{name}.build"
    shutil.rmtree(work, ignore_errors=True)
    (work / "binaries" / platform).mkdir(parents=True)
    library = work / "binaries" / platform / f"{name}.so"
    compiler = os.environ.get("CC", "cc")
    command = [compiler, "-shared", "-fPIC", "-O2", "-Wall", "-Werror", "-fvisibility=hidden",
               *(f"-I{folder}" for folder in includes), *(f"-D{d}" for d in defines),
               *map(str, sources), "-o", str(library), "-lm"]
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


def build_source_fmu(name: str, out_dir: str | Path, stem: str | None = None,
                     broken: bool = False) -> Path:
    """Build ``<out_dir>/<stem>.fmu``: model ``name`` as a source-code FMU, with no binary.

    It holds ``sources/`` (``framework.c``, the headers, ``models/<name>.c``) and a
    modelDescription whose CoSimulation element lists them as ``<SourceFiles>``, as an
    FMI 2.0 exporter writes a source-code FMU.  ``broken`` adds a source file that does
    not compile.
    """
    description = (MODELS / f"{name}.xml").read_text()
    files = ["framework.c", f"models/{name}.c"] + (["models/broken.c"] if broken else [])
    listed = "".join(f'<File name="{f}"/>' for f in files)
    description, count = re.subn(r"(<CoSimulation\b[^>]*?)\s*/>", rf"\1><SourceFiles>{listed}</SourceFiles></CoSimulation>",
                                 description, count=1)
    if count != 1:
        raise RuntimeError(f"{name}.xml: no <CoSimulation .../> element to list the sources in")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    fmu = out_dir / f"{stem or name}.fmu"
    with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("modelDescription.xml", description)
        for header in ("fmi2_api.h", "model.h", "framework.c"):
            archive.write(HERE / header, f"sources/{header}")
        archive.write(MODELS / f"{name}.c", f"sources/models/{name}.c")
        if broken:
            archive.writestr("sources/models/broken.c", "int this is not C;\n")
    return fmu

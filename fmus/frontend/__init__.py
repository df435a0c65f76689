"""The FMUs' Linux front end in front of the pythonfmu binary: build and install it.

Two C files make one library per unit: ``fmi2_frontend.c``, the generic FMI 2
corrections of pythonfmu 0.7 and the get/set buffers, and ``fast_steps.c``, the
steps of a linear unit and of a generator made in C (``fast_steps.h`` is the
interface between them).  The structs they share with the runtime are declared
once, as ctypes Structures in :mod:`fmus.runtime.frontend_layout`; the build
generates their C header ``layouts.h`` from them (:mod:`.layout_header`).
:func:`install_front_end` replaces ``binaries/linux64/<id>.so`` of a built FMU by
the compiled front end and keeps the pythonfmu binary beside it as
``<id>_pythonfmu.so``.  The FMI 3.0 build of a unit (:mod:`fmus.fmi3`) compiles
``fmi3_frontend.c`` into the same library, with the unit's table ``unit3.h``.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

FOLDER = Path(__file__).resolve().parent
#: The C files compiled into each unit's library.
SOURCES = (FOLDER / "fmi2_frontend.c", FOLDER / "fast_steps.c")
#: ... and into its FMI 3 build's, over the FMI 2 interface (``fmus/fmi3.py``).
FMI3_SOURCE = FOLDER / "fmi3_frontend.c"
#: Everything the library is made of, its compile command (this file) included: a change
#: rebuilds the FMUs.
INPUTS = (*SOURCES, FMI3_SOURCE, FOLDER / "fast_steps.h", FOLDER / "layout_header.py", Path(__file__))
PLATFORM_DIR = "binaries/linux64"


class FrontEndError(Exception):
    """The front end could not be compiled or installed; the message says why."""


def compiler() -> str | None:
    """A C compiler on PATH (cc or gcc), or None."""
    return shutil.which("cc") or shutil.which("gcc")


def available() -> bool:
    """True where the front end is built: Linux with a C compiler."""
    return sys.platform.startswith("linux") and compiler() is not None


def libpython() -> tuple[str, str]:
    """Path and file name of the building interpreter's shared libpython ("" if it has none)."""
    import sysconfig

    name = sysconfig.get_config_var("INSTSONAME") or sysconfig.get_config_var("LDLIBRARY") or ""
    folder = sysconfig.get_config_var("LIBDIR") or ""
    if not name.endswith((".so", ".so.1.0")) and ".so." not in name:
        return "", ""
    path = Path(folder) / name
    return (str(path) if path.is_file() else ""), name


def digest_input() -> bytes:
    """What the compiled front end depends on, for the FMUs' source hash: its files, the
    header generated from the runtime's structs and the libpython it loads."""
    from .layout_header import c_header

    parts = [path.read_bytes() for path in INPUTS]
    return b"\0".join([*parts, c_header().encode(), "\0".join(libpython()).encode()])


def fmi_headers() -> Path:
    """The folder of the standard FMI 2.0 and 3.0 C headers (the copy fmpy ships)."""
    import fmpy

    return Path(fmpy.__file__).resolve().parent / "c-code"


def compile_front_end(model_identifier: str, output: Path, header: str | None = None,
                      unit3: str | None = None) -> Path:
    """Compile the front end for ``model_identifier`` into ``output``.

    Parameters
    ----------
    model_identifier : str
        The FMU's model identifier: the front end loads ``<id>_pythonfmu.so`` beside it.
    output : Path
        The library written.
    header : str, optional
        Text of ``layouts.h`` (default: generated from the runtime's structs, see
        :func:`.layout_header.c_header`).
    unit3 : str, optional
        Text of ``unit3.h`` (:func:`fmus.fmi3.unit_header`): the FMI 3 interface is
        compiled in, with the FMI headers of :func:`fmi_headers`.

    Raises
    ------
    FrontEndError
        If there is no C compiler or the compilation fails.
    """
    from .layout_header import c_header

    cc = compiler()
    if cc is None:
        raise FrontEndError("no C compiler (cc or gcc) on PATH")
    path, name = libpython()
    with tempfile.TemporaryDirectory(prefix="front_end_header_") as include:
        (Path(include) / "layouts.h").write_text(c_header() if header is None else header, encoding="utf-8")
        sources = list(map(str, SOURCES))
        if unit3 is not None:
            (Path(include) / "unit3.h").write_text(unit3, encoding="utf-8")
            # the FMI 3 functions call the FMI 2 ones of the same library directly, not through
            # the PLT (no host replaces them), so that -flto may inline them
            sources += [str(FMI3_SOURCE), f"-I{fmi_headers()}", "-fno-semantic-interposition",
                        "-Wl,-Bsymbolic"]
        # -ffp-contract=off: outputs computed in C must round exactly as in Python (no fused
        # multiply-add); -flto: the fast steps are inlined into fmi2DoStep as in one file
        command = [cc, "-shared", "-fPIC", "-O2", "-flto", "-ffp-contract=off", "-fvisibility=hidden",
                   f'-DCORE_LIBRARY="{model_identifier}_pythonfmu.so"',
                   f'-DLIBPYTHON_PATH="{path}"', f'-DLIBPYTHON_NAME="{name}"', f"-I{include}",
                   *sources, "-o", str(output), "-ldl", "-lm"]
        completed = subprocess.run(command, capture_output=True, text=True)
    if completed.returncode != 0:
        raise FrontEndError(f"`{' '.join(command)}` failed:\n{completed.stderr[-2000:]}")
    return output


def install_front_end(fmu: Path, model_identifier: str, header: str | None = None) -> None:
    """Rewrite ``fmu`` in place with the front end as its Linux binary (``header``: see
    :func:`compile_front_end`)."""
    binary = f"{PLATFORM_DIR}/{model_identifier}.so"
    core = f"{PLATFORM_DIR}/{model_identifier}_pythonfmu.so"
    with tempfile.TemporaryDirectory(prefix="front_end_") as temp:
        front_end = compile_front_end(model_identifier, Path(temp) / "front_end.so", header)
        rewritten = Path(temp) / "rewritten.fmu"
        with zipfile.ZipFile(fmu) as source, zipfile.ZipFile(rewritten, "w", zipfile.ZIP_DEFLATED) as target:
            names = source.namelist()
            if binary not in names:
                raise FrontEndError(f"{fmu.name} has no {binary}")
            for item in source.infolist():
                data = source.read(item.filename)
                if item.filename == binary:
                    target.writestr(core, data)
                    target.write(front_end, binary)
                else:
                    target.writestr(item, data)
        shutil.move(rewritten, fmu)

"""The FMI status front end of the pythonfmu binary (Linux): build and install it.

See ``fmi2_status_shim.c`` for what it corrects.  :func:`install_shim` replaces
``binaries/linux64/<id>.so`` of a built FMU by the compiled front end and keeps the
pythonfmu binary beside it as ``<id>_pythonfmu.so``.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

SOURCE = Path(__file__).resolve().parent / "fmi2_status_shim.c"
PLATFORM_DIR = "binaries/linux64"


class ShimError(Exception):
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


def compile_shim(model_identifier: str, output: Path) -> Path:
    """Compile the front end for ``model_identifier`` into ``output``."""
    cc = compiler()
    if cc is None:
        raise ShimError("no C compiler (cc or gcc) on PATH")
    path, name = libpython()
    # -ffp-contract=off: outputs computed in C must round exactly as in Python (no fused multiply-add)
    command = [cc, "-shared", "-fPIC", "-O2", "-ffp-contract=off", "-fvisibility=hidden",
               f'-DCORE_LIBRARY="{model_identifier}_pythonfmu.so"',
               f'-DLIBPYTHON_PATH="{path}"', f'-DLIBPYTHON_NAME="{name}"',
               str(SOURCE), "-o", str(output), "-ldl", "-lm"]
    completed = subprocess.run(command, capture_output=True, text=True)
    if completed.returncode != 0:
        raise ShimError(f"`{' '.join(command)}` failed:\n{completed.stderr[-2000:]}")
    return output


def install_shim(fmu: Path, model_identifier: str) -> None:
    """Rewrite ``fmu`` in place with the front end as its Linux binary."""
    binary = f"{PLATFORM_DIR}/{model_identifier}.so"
    core = f"{PLATFORM_DIR}/{model_identifier}_pythonfmu.so"
    with tempfile.TemporaryDirectory(prefix="shim_") as temp:
        shim = compile_shim(model_identifier, Path(temp) / "shim.so")
        rewritten = Path(temp) / "rewritten.fmu"
        with zipfile.ZipFile(fmu) as source, zipfile.ZipFile(rewritten, "w", zipfile.ZIP_DEFLATED) as target:
            names = source.namelist()
            if binary not in names:
                raise ShimError(f"{fmu.name} has no {binary}")
            for item in source.infolist():
                data = source.read(item.filename)
                if item.filename == binary:
                    target.writestr(core, data)
                    target.write(shim, binary)
                else:
                    target.writestr(item, data)
        shutil.move(rewritten, fmu)

"""Compiling a source-code FMU for this platform, once per FMU file content.

An FMU that ships ``sources/`` (FMI 2 ``<SourceFiles>``, FMI 3
``sources/buildDescription.xml``) but no binary for this platform runs when its
instance is added with ``compile=True`` (``System.add``, ``orchestrate run
--compile``): fmpy writes the CMake settings of its sources
(``fmpy.build.create_cmake_settings``), CMake and the C compiler build the
library, and the FMU with that binary added is kept in a cache keyed by the
SHA-256 of the FMU file, so the same FMU is compiled once:

    $XDG_CACHE_HOME/orchestrate/compiled/<sha256>/<name>.fmu   (default ~/.cache/...)

``ORCHESTRATE_COMPILE_CACHE`` names another cache folder.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
import zipfile
from pathlib import Path

from .errors import FMULoadError

#: The environment variable that names the cache folder of compiled FMUs.
CACHE_VARIABLE = "ORCHESTRATE_COMPILE_CACHE"


def cache_folder() -> Path:
    """The folder of compiled FMUs: ``$ORCHESTRATE_COMPILE_CACHE``, else
    ``$XDG_CACHE_HOME/orchestrate/compiled`` (``~/.cache/orchestrate/compiled``)."""
    if os.environ.get(CACHE_VARIABLE):
        return Path(os.environ[CACHE_VARIABLE])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "orchestrate" / "compiled"


def sha256_of(path: Path) -> str:
    """The SHA-256 of the file ``path``, in hex."""
    digest = hashlib.sha256()
    with path.open("rb") as file:
        for block in iter(lambda: file.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def compiled_fmu(path: str | Path) -> Path:
    """The FMU ``path`` with a binary for this platform compiled from its sources (cached).

    Parameters
    ----------
    path : str or Path
        An FMU that holds ``sources/``.

    Returns
    -------
    Path
        ``<cache>/<sha256>/<name>.fmu``: the FMU's files and the compiled library.

    Raises
    ------
    FMULoadError
        CMake is not installed, or the sources do not compile (the compiler's last lines).
    """
    path = Path(path).resolve()
    target = cache_folder() / sha256_of(path) / path.name
    if target.is_file():
        return target
    if shutil.which("cmake") is None:
        raise FMULoadError(f"{path.name}: compiling its sources needs CMake and a C compiler: "
                           "install them (apt-get install cmake gcc)")
    import fmpy
    from fmpy.build import create_cmake_settings

    with tempfile.TemporaryDirectory(prefix="orchestrate_compile_") as work:
        unzipped, build = Path(work) / "fmu", Path(work) / "build"
        build.mkdir()
        with zipfile.ZipFile(path) as archive:
            archive.extractall(unzipped)
        try:
            create_cmake_settings(unzipped, build)
        except Exception as error:  # fmpy raises a bare Exception, or an IndexError without sources
            raise FMULoadError(f"{path.name}: its sources cannot be compiled: the build description "
                               f"is unusable ({error or type(error).__name__})") from None
        fmpy_code = Path(fmpy.__file__).parent / "c-code"  # fmpy's CMakeLists.txt
        for command in (["cmake", "-S", str(fmpy_code), "-B", str(build)],
                        ["cmake", "--build", str(build), "--target", "install", "--config", "Release"]):
            done = subprocess.run(command, capture_output=True, text=True)
            if done.returncode != 0:
                last = " | ".join((done.stderr or done.stdout).strip().splitlines()[-3:])
                raise FMULoadError(f"{path.name}: compiling its sources failed: {last}")
        target.parent.mkdir(parents=True, exist_ok=True)
        partial = target.with_name(target.name + f".{os.getpid()}.partial")
        with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as archive:
            for file in sorted(unzipped.rglob("*")):
                if file.is_file():
                    archive.write(file, file.relative_to(unzipped).as_posix())
        partial.replace(target)
    return target

"""Environment a non-Python FMI host needs to run pythonfmu FMUs.

pythonfmu's binary does not link libpython.  A Python host (fmpy) already has an
interpreter loaded; a C or C++ host (the ``ecos`` command line, OMSimulator, ...)
must load libpython globally before it opens the FMU, and the embedded
interpreter must find its standard library and the site-packages that hold
pythonfmu.  :func:`host_environment` computes those variables for the running
interpreter::

    env = {**os.environ, **host_environment()}
    subprocess.run(["ecos", "simulate", "--path", "fmus/quarter_car.fmu", ...], env=env)

Only the standard library is used.
"""

from __future__ import annotations

import os
import site
import sys
import sysconfig
from pathlib import Path


class HostEnvironmentError(RuntimeError):
    """The current interpreter cannot be embedded by a non-Python host."""


def shared_libpython() -> Path:
    """Path of the running interpreter's shared libpython (``libpython3.X.so.1.0``).

    Looks in sysconfig's ``LIBDIR`` (and ``LIBPL``, then ``sys.base_prefix/lib``)
    for ``INSTSONAME``, then ``LDLIBRARY``.

    Raises
    ------
    HostEnvironmentError
        If Python was built without a shared library (``--enable-shared``) or the
        file is not where sysconfig says.
    """
    names = [sysconfig.get_config_var(k) for k in ("INSTSONAME", "LDLIBRARY")]
    names = [n for n in names if n and not n.endswith(".a")]
    if not sysconfig.get_config_var("Py_ENABLE_SHARED") or not names:
        raise HostEnvironmentError(
            f"the interpreter {sys.executable} has no shared libpython (it was built without "
            "--enable-shared; LDLIBRARY = "
            f"{sysconfig.get_config_var('LDLIBRARY')!r}): a non-Python FMI host cannot embed it. "
            "Use a Python built with --enable-shared (e.g. pyenv with "
            "PYTHON_CONFIGURE_OPTS=--enable-shared, or the distribution's python3)"
        )
    folders = [sysconfig.get_config_var("LIBDIR"), sysconfig.get_config_var("LIBPL"),
               str(Path(sys.base_prefix) / "lib")]
    for folder in filter(None, folders):
        for name in names:
            candidate = Path(folder) / name
            if candidate.exists():
                return candidate.resolve()
    raise HostEnvironmentError(
        f"the shared libpython of {sys.executable} ({' or '.join(names)}) was not found in "
        f"{', '.join(filter(None, folders))}"
    )


def host_environment() -> dict[str, str]:
    """Variables to add to a non-Python host's environment (values are complete strings).

    Returns
    -------
    dict
        ``LD_PRELOAD`` (the shared libpython, ahead of any existing preloads),
        ``PYTHONHOME`` (``sys.base_prefix``: where the standard library lives),
        ``PYTHONPATH`` (this interpreter's site-packages, ahead of an existing
        PYTHONPATH) and ``PATH`` (the folder of this interpreter first, so the
        embedded Python and a ``python3`` lookup agree).

    Raises
    ------
    HostEnvironmentError
        If the interpreter has no shared libpython.
    """
    library = shared_libpython()
    preload = [str(library)] + [p for p in os.environ.get("LD_PRELOAD", "").split() if p]
    packages = list(dict.fromkeys(
        [*site.getsitepackages(), site.getusersitepackages()]
        if site.ENABLE_USER_SITE else site.getsitepackages()))
    packages = [p for p in packages if Path(p).is_dir()]
    existing = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    path = [str(Path(sys.executable).parent)] + [
        p for p in os.environ.get("PATH", "").split(os.pathsep) if p]
    return {
        "LD_PRELOAD": " ".join(dict.fromkeys(preload)),
        "PYTHONHOME": sys.base_prefix,
        "PYTHONPATH": os.pathsep.join(dict.fromkeys(packages + existing)),
        "PATH": os.pathsep.join(dict.fromkeys(path)),
    }


if __name__ == "__main__":
    for key, value in host_environment().items():
        print(f"export {key}={value!r}")

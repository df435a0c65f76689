"""How the compiled executor is compiled: the flags, and an in-place build of a source tree.

``pip install`` builds it (``setup.py`` takes :data:`FLAGS` from here); in a source tree
used through ``PYTHONPATH``, ``python orchestrate/compiled/build.py`` builds it in place,
next to ``executor.c``.  This file imports nothing of orchestrate, so that ``setup.py``
can read it in the build's own environment.
"""

from __future__ import annotations

import os
import shlex
import subprocess
import sys
import sysconfig
from pathlib import Path

#: The C source, next to this file.
SOURCE = Path(__file__).with_name("executor.c")
#: The library's name: ``_executor`` with the interpreter's extension suffix.
NAME = "_executor"
#: The same bits as the Python executor: no fused multiply-add, IEEE comparisons.
FLAGS = ["-O2", "-ffp-contract=off", "-fno-fast-math", "-pthread"]
#: What it is linked with: the maths library and POSIX threads (the step pool).
LINK = ["-lm", "-pthread"]


def library_path() -> Path:
    """Where the library of this source tree is (built or not)."""
    return SOURCE.with_name(NAME + sysconfig.get_config_var("EXT_SUFFIX"))


def build_in_place() -> Path:
    """Compile :data:`SOURCE` into :func:`library_path` with the interpreter's C compiler.

    Raises
    ------
    subprocess.CalledProcessError
        The compiler failed (its messages are on stderr).
    """
    compiler = shlex.split(sysconfig.get_config_var("CC") or "cc")
    target = library_path()
    built = target.with_name(f".{target.name}.{os.getpid()}")
    subprocess.run([*compiler, *FLAGS, "-shared", "-fPIC", str(SOURCE), "-o", str(built), *LINK],
                   check=True)
    os.replace(built, target)  # a process that has the old one loaded keeps it
    return target


if __name__ == "__main__":
    print(build_in_place(), file=sys.stderr)

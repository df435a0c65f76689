"""Keep a Python process that loaded pythonfmu FMUs from corrupting its heap at exit.

Each pythonfmu 0.7 binary holds its interpreter bookkeeping in a static
``std::shared_ptr``, and also releases it from a library destructor
(``finalizePythonInterpreter``).  At process exit the C++ static destructor runs
first and the library destructor then releases the same, already destroyed,
pointer again: a use after free (valgrind: "Invalid read ... in
finalizePythonInterpreter ... block free'd by __run_exit_handlers") that aborts
the process now and then ("corrupted double-linked list") after all its work is
done, so a finished run or test session can still end with SIGABRT.

The cure from the host side: call ``finalizePythonInterpreter`` of every loaded
pythonfmu binary once, from an ``atexit`` handler, while that pointer is still
alive.  It is then empty, and both later releases do nothing.  (A new FMU
instance would simply make a new one.)  Binaries loaded by fmpy itself, or by any
other code of the process, are found in the process's memory map, so the guard
covers them too.  Linux only: elsewhere it does nothing.

A pythonfmu binary is one that exports ``finalizePythonInterpreter``.  The guard
is installed, once per process, when orchestrate first instantiates such an FMU
(:func:`guard`, called by :class:`orchestrate.fmu.Slave`); an FMU behind the
project's C front end (``fmus/shim``) exports only the FMI functions, and its
front end releases the state itself.
"""

from __future__ import annotations

import atexit
import ctypes
import os
import sys

_SYMBOL = b"finalizePythonInterpreter"
_installed = False


def loaded_libraries() -> list[str]:
    """Paths of the shared libraries mapped into this process (Linux), in map order."""
    paths: list[str] = []
    try:
        with open("/proc/self/maps", encoding="utf-8", errors="replace") as maps:
            for line in maps:
                fields = line.split(maxsplit=5)
                if len(fields) == 6 and ".so" in fields[5]:
                    path = fields[5].strip().removesuffix(" (deleted)")
                    if path not in paths:
                        paths.append(path)
    except OSError:
        return []
    return paths


def release_pythonfmu_states() -> int:
    """Call ``finalizePythonInterpreter`` of every loaded pythonfmu binary; return how many."""
    released = 0
    for path in loaded_libraries():
        try:  # RTLD_NOLOAD: only a library that is already loaded; the file may be gone
            library = ctypes.CDLL(path, mode=os.RTLD_NOLOAD | os.RTLD_LAZY)
        except OSError:
            continue
        function = getattr(library, _SYMBOL.decode(), None)
        if function is not None:
            function.restype = None
            function.argtypes = []
            function()
            released += 1
    return released


def guard(library: ctypes.CDLL) -> None:
    """Install the exit guard (:func:`install`) if ``library`` is a pythonfmu binary.

    Parameters
    ----------
    library : ctypes.CDLL
        The loaded shared library of an FMU about to be instantiated.
    """
    if not _installed and hasattr(library, _SYMBOL.decode()):
        install()


def install() -> None:
    """Register :func:`release_pythonfmu_states` to run at exit (once per process)."""
    global _installed
    if not _installed and sys.platform.startswith("linux"):
        atexit.register(release_pythonfmu_states)
        _installed = True

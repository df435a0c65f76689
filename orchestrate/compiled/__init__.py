"""The compiled executor's library: plain C (``executor.c``) loaded with ctypes.

``pip install`` compiles it with the package (``setup.py``); a source tree used through
``PYTHONPATH`` builds it with ``python orchestrate/compiled/build.py``.  Without it
orchestrate runs every step in Python, and says so once (:func:`library`).  What the
library runs, and when, is :mod:`orchestrate.plan`.
"""

from __future__ import annotations

import ctypes
import warnings
from functools import cache
from pathlib import Path

from ..errors import OrchestrateWarning
from .build import NAME, library_path


class Operation(ctypes.Structure):
    """One FMI call or copy of a plan (``operation`` in executor.c)."""

    _fields_ = [("kind", ctypes.c_int32), ("unused", ctypes.c_int32),
                ("function", ctypes.c_void_p), ("component", ctypes.c_void_p),
                ("vrs", ctypes.c_void_p), ("n", ctypes.c_size_t),
                ("target", ctypes.c_void_p), ("source", ctypes.c_void_p),
                ("factor", ctypes.c_double), ("offset", ctypes.c_double),
                ("arguments", ctypes.c_void_p * 4), ("flags", ctypes.c_void_p),
                ("flag_size", ctypes.c_int64)]


#: The kinds of :class:`Operation` (``OP_*`` in executor.c).
STEP, TRANSFER, COPY, SCALE, CHECK, STEP3, TRANSFER3 = 0, 1, 2, 4, 5, 6, 7


class Grid(ctypes.Structure):
    """The communication grid and where it lands (``grid`` in executor.c); times in the models' unit."""

    _fields_ = [("start", ctypes.c_double), ("step", ctypes.c_double),
                ("tolerance", ctypes.c_double), ("stop", ctypes.c_double), ("end", ctypes.c_double),
                ("lands", ctypes.c_int32), ("watch", ctypes.c_int32),
                ("breakpoints", ctypes.POINTER(ctypes.c_void_p)), ("n_breakpoints", ctypes.c_int64),
                ("next_event_times", ctypes.c_void_p), ("event_needed", ctypes.POINTER(ctypes.c_void_p)),
                ("n_events", ctypes.c_int64), ("n_steps", ctypes.c_int64), ("pool", ctypes.c_void_p)]


class ColumnCopy(ctypes.Structure):
    """``count`` recorded values of numpy type ``kind`` (the index of its name in :data:`VALUE_KINDS`)
    from ``source`` into a row at column ``first`` (``column_copy``)."""

    _fields_ = [("source", ctypes.c_void_p), ("first", ctypes.c_int64), ("count", ctypes.c_int64),
                ("kind", ctypes.c_int32), ("unused", ctypes.c_int32)]


#: The numpy types of recorded values the library converts to double (``VALUE_*`` in executor.c).
VALUE_KINDS = ("float64", "float32", "int8", "uint8", "int16", "uint16", "int32", "uint32",
               "int64", "uint64", "bool")


class RecorderState(ctypes.Structure):
    """The recorder's sampling rule and chunk (``recorder`` in executor.c)."""

    _fields_ = [("interval", ctypes.c_double), ("start", ctypes.c_double),
                ("tolerance", ctypes.c_double), ("k", ctypes.c_int64), ("next", ctypes.c_double),
                ("buffer", ctypes.c_void_p), ("capacity", ctypes.c_int64), ("count", ctypes.c_int64),
                ("width", ctypes.c_int64), ("last", ctypes.c_double),
                ("copies", ctypes.POINTER(ColumnCopy)), ("n_copies", ctypes.c_int64)]


class Outcome(ctypes.Structure):
    """What a call did and why it returned (``outcome`` in executor.c)."""

    _fields_ = [("t", ctypes.c_double), ("points", ctypes.c_int64), ("reason", ctypes.c_int32),
                ("op", ctypes.c_int32), ("status", ctypes.c_int32), ("unused", ctypes.c_int32),
                ("t_step", ctypes.c_double), ("h", ctypes.c_double)]


#: The layout of the structures above, as the library says it (``orchestrate_abi_version``):
#: a library built from another version of executor.c is not used.
ABI_VERSION = 3

#: Why :func:`run` returned (``DONE`` ... in executor.c).
DONE, END, PYTHON_STEP, BUFFER_FULL, FAILED, NOT_FINITE, EVENT = range(7)


def _installed_library() -> Path | None:
    """The library built with the package or in place, if there is one."""
    here = Path(__file__).parent
    built = library_path()
    if built.is_file():
        return built
    return next(iter(sorted(here.glob(NAME + ".*"))), None)


def _load(path: Path) -> tuple[ctypes.CDLL | None, str]:
    """The library at ``path`` with ``orchestrate_run`` typed, or None and why not."""
    try:
        dll = ctypes.CDLL(str(path))
        run, version = dll.orchestrate_run, dll.orchestrate_abi_version()
    except (OSError, AttributeError) as error:
        return None, f"{path.name} cannot be loaded: {error}"
    if version != ABI_VERSION:
        return None, f"{path.name} was built from another version of executor.c"
    run.restype = ctypes.c_int
    run.argtypes = [ctypes.POINTER(Operation), ctypes.c_int64, ctypes.POINTER(Grid),
                    ctypes.POINTER(RecorderState), ctypes.c_int64, ctypes.POINTER(Outcome)]
    dll.orchestrate_pool_new.restype = ctypes.c_void_p
    dll.orchestrate_pool_new.argtypes = [ctypes.c_int, ctypes.c_int64]
    dll.orchestrate_pool_free.restype = None
    dll.orchestrate_pool_free.argtypes = [ctypes.c_void_p]
    return dll, ""


@cache
def library() -> ctypes.CDLL | None:
    """The loaded library, or None (warned once) without a usable one."""
    path = _installed_library()
    dll, problem = (None, "it was not built (no C compiler when the package was installed?)") \
        if path is None else _load(path)
    if dll is None:
        warnings.warn(f"orchestrate's compiled executor is not available: {problem}; every step "
                      "runs in Python (same results, slower). Reinstall with a C compiler "
                      "(pip install -e .), or build it in place: python orchestrate/compiled/build.py",
                      OrchestrateWarning, stacklevel=2)
    return dll

"""References pythonfmu 0.7.0's fmi2Instantiate gets wrong, balanced from Python.

Its C++ constructor (``PySlaveInstance`` and ``findClass``), run on every
fmi2Instantiate, does three things with references that this module undoes:

1. It releases one reference to the entry-point module's globals that it never
   owned.  :func:`prepare_entry_point` takes one in exchange, or the second
   instance of an FMU would free that dict and crash.
2. It looks at every class the entry-point script binds and leaks, per class and
   per base class, a list, a string and a bytes object (about 1 KB in all).  The
   script binds no class: the slave class is found under the empty name ``""``,
   the name ``findClass`` falls back to when it saw no class.
3. It inserts the resources folder at the front of ``sys.path`` with one
   reference too many.  :func:`release_resources_path` drops that reference and
   the entry when the folder is already on ``sys.path``.

Standard library only: this runs inside the FMUs.
"""

from __future__ import annotations

import ctypes
import sys

#: References to ``sys.path[0]`` counted by ``sys.getrefcount`` inside
#: :func:`release_resources_path` when pythonfmu leaked one: the list, the leak,
#: the local name and the call's argument.
_LEAKED_PATH_REFERENCES = 4


def prepare_entry_point(module_globals: dict, slave_class: type) -> None:
    """Run by the entry-point script on every execution (see the module docstring).

    The class goes into the module under ``""`` (for fmi2Instantiate) and its own
    name (for pythonfmu's builder), never into the script's local names.
    """
    module_globals[""] = module_globals[slave_class.__name__] = slave_class
    ctypes.pythonapi.Py_IncRef(ctypes.py_object(module_globals))


def release_resources_path(resources: str | None) -> None:
    """Drop the reference pythonfmu leaked on the ``sys.path`` entry it just inserted.

    Only when ``sys.path[0]`` is ``resources`` and has exactly one reference
    nobody owns (so a pythonfmu without the leak, or a host that keeps the string,
    is left alone); the entry is removed when the folder is also further down.
    """
    if not resources or not sys.path or sys.path[0] != resources:
        return
    entry = sys.path[0]
    if sys.getrefcount(entry) == _LEAKED_PATH_REFERENCES:
        ctypes.pythonapi.Py_DecRef(ctypes.py_object(entry))
    if entry in sys.path[1:]:
        del sys.path[0]

"""String variables in the stepping loop: values owned by orchestrate, copied on every get.

FMI 2.0 leaves the text that ``fmi2GetString`` returns owned by the FMU and
valid only until the next call on that instance.  A String channel therefore
gets into a scratch array and copies every text at once into its own
``values`` (a ctypes ``char*`` array whose texts Python keeps alive), which the
connections copy from and ``fmi2SetString`` sets from.  Only String channels pay
for this; the other types keep their raw calls.
"""

from __future__ import annotations

import ctypes
from collections.abc import Callable

from fmpy.fmi2 import fmi2String

#: fmi2Warning: the statuses up to it deliver values.
_WARNING = 1


class StringValues:
    """A numpy-like face of a String channel's ``values``, for code that saves and restores them.

    Parameters
    ----------
    values : ctypes array of fmi2String
        The channel's values.
    """

    def __init__(self, values: ctypes.Array) -> None:
        self.values = values
        self.size = len(values)

    def copy(self) -> list[bytes | None]:
        """The texts, as a list (encoded in UTF-8, None for a NULL string)."""
        return list(self.values)

    def __setitem__(self, key, texts) -> None:
        self.values[key] = texts

    def __getitem__(self, key):
        return self.values[key]


def copying_get(function: Callable, size: int) -> Callable:
    """``fmi2GetString`` that copies the FMU's texts into the caller's array right away.

    Parameters
    ----------
    function : ctypes function
        The FMU's ``fmi2GetString``.
    size : int
        Number of variables of the channel.

    Returns
    -------
    callable
        ``get(component, vrs, n, values) -> status``, called as the raw FMI function is.
    """
    scratch = (fmi2String * size)()
    nothing = [None] * size

    def get(component, vrs, n, values) -> int:
        status = function(component, vrs, n, scratch)
        if status <= _WARNING:
            values[:] = scratch[:]  # bytes objects: copies, kept alive by ``values``
        scratch[:] = nothing  # no pointer into the FMU's memory outlives the call
        return status

    return get

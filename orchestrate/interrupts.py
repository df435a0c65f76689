"""Ctrl-C between steps, never inside an FMU call.

The project's FMUs run their Python code in the host's interpreter.  A
KeyboardInterrupt raised while an FMU is in ``fmi2DoStep`` lands in the unit's
Python code, which reports it as ``fmi2Fatal``: the run would look like an FMU
failure instead of an interruption.  Inside :func:`defer_interrupts` the first
SIGINT only sets a flag; the master loop calls :meth:`Interrupts.check` between
steps, which raises KeyboardInterrupt from master code, so the FMU calls always
complete and the caller sees an interruption::

    with defer_interrupts() as interrupts:
        while t < stop:
            t = algorithm.advance(t, stop)
            interrupts.check()

A second SIGINT while the first is pending raises KeyboardInterrupt at once
(for a step that never returns); an FMU error that follows it is still an
interruption (see :meth:`Interrupts.check`).  Blocks nest: only the outermost
installs the handler, and it raises the pending interrupt when it ends.  Outside
the main thread (Dask worker threads), or when the process ignores SIGINT or has
its own handler, nothing is changed and :meth:`~Interrupts.check` never raises.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager


class Interrupts:
    """The pending-interrupt flag of one :func:`defer_interrupts` block."""

    def __init__(self) -> None:
        #: Number of SIGINTs received since the block began.
        self.count = 0

    @property
    def requested(self) -> bool:
        """True once a SIGINT arrived."""
        return self.count > 0

    def check(self) -> None:
        """Raise KeyboardInterrupt if a SIGINT arrived (call it where stopping is safe)."""
        if self.count:
            raise KeyboardInterrupt

    def _handle(self, signum, frame) -> None:
        self.count += 1
        if self.count > 1:  # asked twice: do not wait for the current FMU call to return
            raise KeyboardInterrupt


_active: Interrupts | None = None


@contextmanager
def defer_interrupts() -> Iterator[Interrupts]:
    """Hold SIGINT back to the points where the block calls :meth:`Interrupts.check`.

    Yields
    ------
    Interrupts
        Its :meth:`~Interrupts.check` raises KeyboardInterrupt once a SIGINT arrived.

    Raises
    ------
    KeyboardInterrupt
        When the outermost block ends with an interrupt pending.
    """
    global _active
    if _active is not None:  # nested: the outer block owns the handler
        yield _active
        return
    interrupts = Interrupts()
    if (threading.current_thread() is not threading.main_thread()
            or signal.getsignal(signal.SIGINT) is not signal.default_int_handler):
        yield interrupts
        return
    previous = signal.signal(signal.SIGINT, interrupts._handle)
    _active = interrupts
    try:
        yield interrupts
    finally:
        _active = None
        signal.signal(signal.SIGINT, previous)
    interrupts.check()

"""Reuse of FMU instances across runs in one process (fmi2Reset between runs).

A sweep runs the same FMUs hundreds of times in each worker process.
Instantiating a pythonfmu FMU costs tens of milliseconds (library load, Python
class lookup); fmi2Reset costs about 0.1 ms.  :class:`SlavePool` keeps the
instances a run is done with and hands them to the next run after fmi2Reset.
The FMU files themselves are opened and extracted once per process by
:meth:`orchestrate.fmu.FMUFile.open`, which caches them.

:class:`orchestrate.execution.Execution` takes a pool as ``slave_pool``::

    pool = SlavePool()
    for system in systems:
        Execution(system.check(), experiment, slave_pool=pool).run()
"""

from __future__ import annotations

import atexit
import threading

from ..fmu import FMUFile, Slave
from ..instances import new_instance


class SlavePool:
    """Idle FMU instances, by FMU file, interface and instance name.

    An instance that returned fmi2Fatal, or whose fmi2Reset fails, is dropped
    (never freed: see :meth:`orchestrate.fmu.Slave.free`); the next run gets a new one.
    The pool is safe to share between threads.
    """

    def __init__(self) -> None:
        self._idle: dict[tuple, list[Slave]] = {}
        self._lock = threading.Lock()
        #: Counters, for tests and benchmarks.
        self.instantiated = 0
        self.reused = 0
        self.dropped = 0

    def acquire(self, fmu: FMUFile, name: str, **options: bool) -> Slave:
        """An instance of ``fmu`` called ``name``, in the state right after instantiation.

        ``options`` are those of the instantiation (an FMI 3 instance's ``event_mode``
        and ``early_return``): an idle instance is reused only by a run that asks for
        the same ones.
        """
        key = (str(fmu.path), fmu.description.guid, fmu.interface, name, tuple(sorted(options.items())))
        with self._lock:
            idle = self._idle.get(key)
            slave = idle.pop() if idle else None
            if slave is not None:
                self.reused += 1
                return slave
            self.instantiated += 1
        slave = new_instance(fmu, name, **options)
        slave.pool_key = key
        return slave

    def release(self, slave: Slave) -> None:
        """Take back an instance after a run: fmi2Terminate, fmi2Reset, keep it for the next."""
        if slave.fatal or slave.component is None:
            with self._lock:
                self.dropped += 1
            return
        try:
            slave.terminate()
            slave.reset()
        except Exception:  # a broken instance: let it go (a later run instantiates anew)
            with self._lock:
                self.dropped += 1
            return
        with self._lock:
            self._idle.setdefault(slave.pool_key, []).append(slave)

    def close(self) -> None:
        """Free every idle instance."""
        with self._lock:
            idle, self._idle = self._idle, {}
        for slaves in idle.values():
            for slave in slaves:
                slave.free()

    def __len__(self) -> int:
        with self._lock:
            return sum(len(v) for v in self._idle.values())


_PROCESS_POOL: SlavePool | None = None


def process_pool() -> SlavePool:
    """The pool of this process (one per Dask worker process), created on first use."""
    global _PROCESS_POOL
    if _PROCESS_POOL is None:
        _PROCESS_POOL = SlavePool()
        # free the instances before the interpreter shuts down, not during its finalization
        atexit.register(_PROCESS_POOL.close)
    return _PROCESS_POOL


def close_process_pool() -> int:
    """Free this process's idle instances (run on each worker before a local cluster stops)."""
    global _PROCESS_POOL
    pool, _PROCESS_POOL = _PROCESS_POOL, None
    if pool is None:
        return 0
    count = len(pool)
    pool.close()
    return count

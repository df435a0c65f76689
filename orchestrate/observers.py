"""Observers: they read the simulation, never change it.

An :class:`Observer` (libcosim's observer) is told of three moments of an
:class:`~orchestrate.execution.Execution`: the simulation initialized (every
input holds its source's value at the start time), each communication point
reached, and the end.  :class:`Recorder` samples chosen variables at an output interval independent of
the step size; :class:`ProgressBar` shows progress on a terminal;
:class:`FiniteCheck` stops the run at the first NaN or infinite Real value.
:func:`check_recording_fits` refuses, before the run, a recording that the memory
this process may still use (:func:`available_memory`) cannot hold.
"""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path

import numpy as np

from .coupling import Ports
from .errors import OrchestrateError
from .exchange import check_finite
from .timegrid import after, before, tolerance


class Observer:
    """Base of everything that watches an execution; each method does nothing by default.

    Subclass it and pass instances as ``Execution(..., observers=[...])`` or
    ``simulate(..., observers=[...])``: they are told after the built-in ones
    (finite check, recorder, progress bar), so they see the values those have
    checked and recorded, and after the exchange has set every input of the point
    (file inputs too, :mod:`orchestrate.inputs`).
    An observer reads values (``port.outputs``, ``port.inputs``,
    ``port.slave.get``); it never sets them.
    """

    def simulation_initialized(self, ports: Ports, start: float, stop: float, step_size: float) -> None:
        """The FMUs left initialization mode; every value holds at the start time.

        Parameters
        ----------
        ports : Ports
            The instances' ports, in instance order (:mod:`orchestrate.coupling`).
        start, stop : float
            Start and stop time of the run, in the models' time unit (s or month).
        step_size : float
            Communication step of the algorithm (its first step when it varies), same unit.
        """

    def step_complete(self, t: float) -> None:
        """Every instance reached the communication point ``t`` (models' time unit) and values
        were exchanged there."""

    def event_handled(self, t: float) -> None:
        """The instances handled an event at the communication point ``t`` (models' time unit):
        the values now are those after it (:meth:`step_complete` saw those before it)."""

    def simulation_finished(self, t: float) -> None:
        """The run ended at ``t`` (models' time unit): stop time reached, terminated, or failed."""


class Recorder(Observer):
    """Time-series recorder; its memory grows with the samples taken, in chunks.

    Parameters
    ----------
    variables : dict
        Variables to record, by instance (each must be prepared in the instance's port).
    interval : float, optional
        Output interval; None records every communication point.  A sample is
        taken at the first communication point at or after each ``t0 + k interval``.
    """

    def __init__(self, variables: dict[str, list[str]], interval: float | None = None) -> None:
        if interval is not None and not (math.isfinite(interval) and interval > 0):
            raise OrchestrateError(f"output interval {interval!r} must be a positive number")
        self.variables = variables
        self.interval = interval
        self.columns: list[str] = []  # known once the simulation is initialized
        self._chunks: list[np.ndarray] = []
        self._buffer = np.empty((0, 1))
        self._count = 0
        self._last_recorded = math.nan

    #: Rows of one chunk of the recording (a run's first chunk is smaller when it needs less).
    CHUNK_ROWS = 65536

    def simulation_initialized(self, ports: Ports, start: float, stop: float, step_size: float) -> None:
        """Prepare the buffer and the mapping from port channels to columns; take the first sample."""
        by_name = {p.name: p for p in ports}
        self.columns: list[str] = []
        self._copies: list[tuple[np.ndarray, int, int]] = []  # (channel array, first column, count)
        for instance, names in self.variables.items():
            port = by_name[instance]
            for channel in port.outputs.values():
                recorded = [n for n in channel.names if n in names]
                if recorded:
                    # recorded names are the first entries of each channel (see build_ports)
                    assert channel.names[:len(recorded)] == recorded
                    self._copies.append((channel.array, len(self.columns) + 1, len(recorded)))
                    self.columns.extend(f"{instance}.{n}" for n in recorded)
        spacing = self.interval or step_size
        self._chunk_rows = max(1, min(self.rows_expected(start, stop, step_size), self.CHUNK_ROWS))
        self._chunks: list[np.ndarray] = []
        self._buffer = np.empty((self._chunk_rows, len(self.columns) + 1))
        self._count = 0  # rows used in self._buffer
        self._start = start
        self._k = 0
        self._tolerance = tolerance(min(spacing, step_size))
        self._next = start
        self.step_complete(start)  # the first sample, through the sampling rule

    @property
    def nbytes(self) -> int:
        """Memory held by the recording [bytes]."""
        return sum(chunk.nbytes for chunk in self._chunks) + self._buffer.nbytes

    def check_fits(self, start: float, stop: float, step_size: float, columns: int) -> None:
        """Refuse up front a recording that memory cannot hold (see :func:`check_recording_fits`).

        Parameters
        ----------
        start, stop : float
            Recorded span, in the models' time unit.
        step_size : float
            Communication step (the spacing of samples without an output interval).
        columns : int
            Recorded variables (the time column is added here).
        """
        check_recording_fits(self.rows_expected(start, stop, step_size), columns + 1, stop - start)

    def rows_expected(self, start: float, stop: float, step_size: float) -> int:
        """Samples a run from start to stop records with communication step ``step_size``."""
        # + 3: the first sample, the last time reached, rounding of the grid
        return int(math.ceil((stop - start) / (self.interval or step_size))) + 3

    def record(self, t: float) -> None:
        """Take a sample at time t."""
        self.make_room()
        row = self._buffer[self._count]
        row[0] = self._last_recorded = t
        for array, first, count in self._copies:
            row[first:first + count] = array[:count]
        self._count += 1

    def make_room(self) -> None:
        """Make room for the next sample: a full chunk is kept, and a new one begun."""
        if self._count == len(self._buffer):
            self._chunks.append(self._buffer)
            self._buffer = np.empty((self._chunk_rows, self._buffer.shape[1]))
            self._count = 0

    def step_complete(self, t: float) -> None:
        """Called after every communication step; samples when a record time is reached."""
        if self.interval is None:
            self.record(t)
        elif not before(t, self._next, self._tolerance):
            self.record(t)
            while not after(self._next, t, self._tolerance):
                self._k += 1
                self._next = self._start + self._k * self.interval

    def event_handled(self, t: float) -> None:
        """Record the values after an event at ``t``, if the values before it were recorded there."""
        if self._last_recorded == t:
            self.record(t)

    def next_sample_time(self) -> float:
        """Next time at which a sample is due (inf when every point is recorded)."""
        return math.inf if self.interval is None else self._next

    def simulation_finished(self, t: float) -> None:
        """Make sure the last time reached is recorded."""
        last = self._buffer[self._count - 1, 0] if self._count else -math.inf
        if before(last, t, self._tolerance):
            self.record(t)

    def data(self) -> tuple[np.ndarray, np.ndarray]:
        """(time, values) recorded so far."""
        table = np.concatenate([*self._chunks, self._buffer[:self._count]])
        return table[:, 0].copy(), table[:, 1:]


class FiniteCheck(Observer):
    """Stops the run with :class:`~orchestrate.errors.NonFiniteValueError` at the first NaN or inf.

    After every communication step it checks every Real output read from the
    FMUs (what is exchanged and recorded: one numpy call over all of them, see
    :class:`~orchestrate.coupling.Ports`) and every Real input set through a
    transformed connection (whose factor or offset can overflow); an input
    copied unchanged from an output is checked with that output.
    """

    def simulation_initialized(self, ports: Ports, start: float, stop: float, step_size: float) -> None:
        """Prepare the arrays checked after every step, and check the start values."""
        # (array, zeros of its size, [(port, variable)]): transformed inputs first, as the
        # cause of the outputs' values when they are non-finite, then every output
        self._checked = [(p.inputs["Real"].array, [(p, n) for n in p.inputs["Real"].names])
                         for p in ports if p.scaled_feeds]
        self._checked.append((ports.real_outputs, ports.real_output_names))
        self._checked = [(a, np.zeros(a.size), names) for a, names in self._checked if a.size]
        self.check(start)

    #: Check after every step; False when the algorithm's steps check already (the execution
    #: says so), leaving the start values, the values after an event and at the end of a
    #: terminated run to :meth:`check`.
    every_step = True

    def step_complete(self, t: float) -> None:
        """After a step: :meth:`check`, unless the algorithm checked the values already."""
        if self.every_step:
            self.check(t)

    def check(self, t: float) -> None:
        """Raise NonFiniteValueError naming the first NaN or infinite value checked."""
        for array, zeros, names in self._checked:
            check_finite(array, zeros, names, t)

    def event_handled(self, t: float) -> None:
        """Check the values after an event as every step's."""
        self.check(t)


class ProgressBar(Observer):
    """A tqdm progress bar over simulated time; silent when stderr is not a terminal."""

    def __init__(self, enabled: bool | None = None, label: str = "simulating") -> None:
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self.label = label
        self._bar = None

    def simulation_initialized(self, ports: Ports, start: float, stop: float, step_size: float) -> None:
        """Open the bar (on a terminal, or when enabled)."""
        if not self.enabled:
            return
        from tqdm import tqdm

        self._start, self._span = start, stop - start
        self._bar = tqdm(total=1000, desc=self.label, unit="‰", leave=False)
        self._shown = 0
        self._next = start

    def step_complete(self, t: float) -> None:
        """Advance the bar, by whole tenths of a percent."""
        if self._bar is not None and t >= self._next:
            done = int(1000 * (t - self._start) / self._span)
            self._bar.update(done - self._shown)
            self._shown = done
            self._next = self._start + (done + 1) * self._span / 1000

    def simulation_finished(self, t: float) -> None:
        """Close the bar."""
        if self._bar is not None:
            self._bar.close()


# -- what memory a recording may use ------------------------------------------------------
#: Bytes in a GiB.
GIB = 1024.0**3


def _meminfo_available() -> float | None:
    """MemAvailable of /proc/meminfo [bytes] (Linux), else None."""
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return float(line.split()[1]) * 1024.0
    except (OSError, ValueError, IndexError):
        pass
    return None


def _cgroup_available() -> float | None:
    """What the cgroup (v2) memory limit leaves [bytes], or None without a limit."""
    try:
        limit = Path("/sys/fs/cgroup/memory.max").read_text().strip()
        if limit == "max":
            return None
        used = float(Path("/sys/fs/cgroup/memory.current").read_text())
        return max(0.0, float(limit) - used)
    except (OSError, ValueError):
        return None


def available_memory() -> float | None:
    """Memory this process can still allocate without swapping [bytes]; None if unknown.

    The smaller of the system's available memory and what the process's cgroup
    limit leaves.
    """
    candidates = [v for v in (_meminfo_available(), _cgroup_available()) if v is not None]
    if not candidates:
        try:
            candidates = [float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))]
        except (ValueError, OSError, AttributeError):
            return None
    return min(candidates)


def check_recording_fits(rows: int, columns: int, span: float,
                         available: float | None = None) -> None:
    """Refuse a recording of ``rows`` x ``columns`` float64 values that memory cannot hold.

    The recording and the result assembled from it are held at the same time,
    so twice ``rows * columns * 8`` bytes must be available.

    Parameters
    ----------
    rows : int
        Samples the run will record.
    columns : int
        Values per sample (the time included).
    span : float
        Recorded time span (stop - start), in the models' time unit; used to
        suggest an output interval that fits.
    available : float, optional
        Available memory [bytes]; measured with :func:`available_memory` when omitted.

    Raises
    ------
    OrchestrateError
        Naming the sizes and the options that make the recording smaller.
    """
    needed = 2.0 * rows * columns * 8.0
    if available is None:
        available = available_memory()
    if available is None or needed <= available:
        return
    fitting_rows = max(1.0, 0.5 * available / (2.0 * columns * 8.0))  # half of what is free
    interval = float(f"{span / fitting_rows:.1e}") * 2
    raise OrchestrateError(
        f"the run would record {rows:.3g} samples of {columns} values: about "
        f"{needed / GIB:.3g} GiB with the result assembled from them, more than the "
        f"{available / GIB:.3g} GiB of memory available: record fewer samples with a "
        f"coarser output interval (e.g. --output-interval {interval:g}, output_interval="
        f"{interval:g}), fewer variables (variables=), or a shorter --stop")

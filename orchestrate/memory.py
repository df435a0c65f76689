"""How much memory this process may still use, and a check that a recording fits in it."""

from __future__ import annotations

import os
from pathlib import Path

from .errors import OrchestrateError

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

"""Shared pieces of the input generators: breakpoint arithmetic and table files.

A generator is a function of time with known discontinuities (breakpoints).  It
publishes the next breakpoint as ``t_next`` so that a master can place a
communication point exactly there.  Times within :data:`TIME_TOLERANCE` (relative)
of a breakpoint count as the breakpoint itself, so ``0.1 * 10`` reaches a step
at 1.0 however the host accumulated its time.
"""

from __future__ import annotations

import bisect
import csv
import math
import sys

from .model import UnitModel
from .spec import Variable

#: Relative tolerance for "t is at the breakpoint".
TIME_TOLERANCE = 1e-12

#: Published as ``t_next`` when no breakpoint follows.
NO_BREAKPOINT = sys.float_info.max


def snap(t: float) -> float:
    """Tolerance for comparisons at time t."""
    return TIME_TOLERANCE * max(1.0, abs(t))


def reached(t: float, breakpoint: float) -> bool:
    """True if time t is at or after ``breakpoint`` (within the time tolerance)."""
    return t >= breakpoint - snap(breakpoint)


def next_breakpoint(t: float, breakpoints: list[float]) -> float:
    """The first breakpoint strictly after t (beyond the tolerance), or NO_BREAKPOINT."""
    i = bisect.bisect_right(breakpoints, t + snap(t))
    return breakpoints[i] if i < len(breakpoints) else NO_BREAKPOINT


class TableError(ValueError):
    """A table file that cannot be used; the message names the file and the fix."""


def read_table(path: str, what: str, value_variable: Variable | None = None
               ) -> tuple[list[float], list[float]]:
    """Read a two-column CSV table (time, value) with an optional header row.

    Parameters
    ----------
    path : str
        File name.
    what : str
        Name of the parameter that holds the path, for messages.
    value_variable : Variable, optional
        The variable whose declared range every value must keep (the effort of a
        fishing table obeys the range of the parameter ``value``).

    Returns
    -------
    times, values : list of float
        Strictly increasing finite times and finite values.

    Raises
    ------
    TableError
        If the file is missing, unreadable or malformed.
    """
    if not path:
        raise TableError(f"parameter {what} is empty: give the path of a CSV file (time, value)")
    try:
        with open(path, newline="", encoding="utf-8") as handle:
            rows = [row for row in csv.reader(handle) if row and not row[0].startswith("#")]
    except OSError as error:
        raise TableError(f"parameter {what} = {path!r}: cannot read the file ({error.strerror})") from None
    except (UnicodeDecodeError, csv.Error) as error:
        raise TableError(f"parameter {what} = {path!r}: not a CSV text file ({error})") from None
    if rows and not _is_number(rows[0][0]):
        rows = rows[1:]  # header
    times: list[float] = []
    values: list[float] = []
    for line, row in enumerate(rows, start=1):
        if len(row) < 2 or not (_is_number(row[0]) and _is_number(row[1])):
            raise TableError(
                f"parameter {what} = {path!r}: data row {line} is {row!r}; "
                "each row needs two finite numbers: time, value"
            )
        t, v = float(row[0]), float(row[1])
        problem = value_variable.violation(v) if value_variable is not None else None
        if problem:
            raise TableError(
                f"parameter {what} = {path!r}: value {v:g} on data row {line} {problem}: "
                f"like parameter {value_variable.name}, it must be {value_variable.allowed_range()}"
            )
        if times and t <= times[-1]:
            raise TableError(
                f"parameter {what} = {path!r}: time {t} on data row {line} does not increase"
            )
        times.append(t)
        values.append(v)
    if len(times) < 2:
        raise TableError(f"parameter {what} = {path!r}: needs at least two data rows (time, value)")
    return times, values


def _is_number(text: str) -> bool:
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


def interpolate(times: list[float], values: list[float], t: float) -> tuple[float, float]:
    """Linear interpolation in a table, held constant outside it.

    Returns the value and its slope at t; at a row the slope of the segment that
    starts there is used (right derivative).
    """
    if t <= times[0]:
        return values[0], 0.0
    if reached(t, times[-1]):
        return values[-1], 0.0
    i = bisect.bisect_right(times, t + snap(t)) - 1
    slope = (values[i + 1] - values[i]) / (times[i + 1] - times[i])
    return values[i] + slope * (t - times[i]), slope


def hold(times: list[float], values: list[float], t: float) -> float:
    """Zero-order hold in a table: the value of the last row at or before t."""
    i = bisect.bisect_right(times, t + snap(t)) - 1
    return values[max(i, 0)]


class Generator(UnitModel):
    """Base of the input generators: a known function of time and its breakpoints.

    Subclasses implement :meth:`evaluate` (value and slope at a time) and
    :meth:`next_after` (the next breakpoint); outputs are evaluated once per step.
    """

    STATE = ("time",)
    #: Value of the ``kind`` parameter that reads ``table_file``.
    TABLE_KIND = "table"
    #: The parameter whose declared range the table's values keep (None: any finite value).
    TABLE_VALUE: str | None = None

    def check_table(self) -> list[str]:
        """Read the table file when the kind needs one; return the problem if it is unusable."""
        if self.kind == self.TABLE_KIND:
            try:
                self._table = self.read_table()
            except TableError as error:
                return [str(error)]
        return []

    def read_table(self) -> tuple[list[float], list[float]]:
        """The (times, values) of ``table_file``, values checked as :attr:`TABLE_VALUE`."""
        variable = self.SPEC.variable(self.TABLE_VALUE) if self.TABLE_VALUE else None
        return read_table(self.table_file, "table_file", variable)

    def reset_state(self) -> None:
        self.time = self.start_time
        self.after_restore()

    def after_restore(self) -> None:
        if self.kind == self.TABLE_KIND and not hasattr(self, "_table"):
            self._table = self.read_table()
        self._value, self._slope = self.evaluate(self.time)
        self._next = self.next_after(self.time)

    def evaluate(self, t: float) -> tuple[float, float]:
        """Value and slope (per unit of time) at time t (override)."""
        raise NotImplementedError

    def next_after(self, t: float) -> float:
        """The first breakpoint after t, or NO_BREAKPOINT (override)."""
        raise NotImplementedError

    def reach(self, t: float) -> None:
        """Make t the generator's time and its outputs those at t."""
        self.time = t
        self.after_restore()

    def step(self, t: float, h: float) -> bool:
        self.reach(t + h)
        return True

    @property
    def t_next(self) -> float:
        return self._next

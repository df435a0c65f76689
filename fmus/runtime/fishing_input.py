"""Fishing-effort generator: constant, window, periodic, or a table.

Outputs the fishing effort ``u`` [1] and the next breakpoint ``t_next`` [month]
(a time where the effort jumps).  The report's experiment is the window: ``u = 1``
on [100, 150) months.
"""

from __future__ import annotations

import math

from .signals import NO_BREAKPOINT, Generator, hold, next_breakpoint, reached, snap
from .spec import STRING, UnitSpec, Variable, independent_time

KINDS = ("constant", "window", "periodic", "table")

SPEC = UnitSpec(
    name="fishing_input",
    description="Fishing effort over time: constant, window, periodic or table",
    variables=(
        Variable("kind", "parameter", type=STRING, start="window", choices=KINDS,
                 description="Schedule: " + ", ".join(KINDS)),
        Variable("value", "parameter", start=1.0, unit="1", minimum=0.0,
                 description="Fishing effort while fishing"),
        Variable("t_start", "parameter", start=100.0, unit="month",
                 description="Start of the window or of the periodic schedule"),
        Variable("t_end", "parameter", start=150.0, unit="month", description="End of the window"),
        Variable("period", "parameter", start=12.0, unit="month", minimum=0.0, exclusive_minimum=True,
                 description="Period of the periodic schedule"),
        Variable("duty", "parameter", start=0.5, unit="1", minimum=0.0, exclusive_minimum=True,
                 maximum=1.0, description="Fraction of each period spent fishing"),
        Variable("table_file", "parameter", type=STRING, start="",
                 description="CSV file of time [month], effort rows (kind table), held between rows"),
        Variable("u", "output", unit="1", description="Fishing effort"),
        Variable("t_next", "output", unit="month",
                 description="Next breakpoint of the schedule (largest double if none)"),
        independent_time("month"),
    ),
    parameter_sets={
        "report_window": {"kind": "window", "value": 1.0, "t_start": 100.0, "t_end": 150.0},
        "report_continuous": {"kind": "constant", "value": 1.0},
        "none": {"kind": "constant", "value": 0.0},
    },
    start_time=0.0,
    stop_time=600.0,
    step_size=0.1,
    event_time="t_next",
)


class FishingInputModel(Generator):
    """Fishing-effort generator; FMI variables are its attributes."""

    SPEC = SPEC
    TABLE_VALUE = "value"

    def check(self) -> list[str]:
        if self.kind == "window" and not self.t_end > self.t_start:
            return [f"parameter t_end = {self.t_end} month must be greater than "
                    f"t_start = {self.t_start} month"]
        return self.check_table()

    def _period_index(self, t: float) -> tuple[int, float]:
        """Index of the period containing t and the time since its start."""
        k = math.floor((t - self.t_start + snap(t)) / self.period)
        return k, t - self.t_start - k * self.period

    def evaluate(self, t: float) -> tuple[float, float]:
        kind = self.kind
        if kind == "constant":
            return self.value, 0.0
        if kind == "window":
            inside = reached(t, self.t_start) and not reached(t, self.t_end)
            return (self.value if inside else 0.0), 0.0
        if kind == "periodic":
            if not reached(t, self.t_start):
                return 0.0, 0.0
            _, phase = self._period_index(t)
            on = phase < self.duty * self.period - snap(t)
            return (self.value if on else 0.0), 0.0
        return hold(*self._table, t), 0.0

    def next_after(self, t: float) -> float:
        kind = self.kind
        if kind == "window":
            return next_breakpoint(t, [self.t_start, self.t_end])
        if kind == "periodic":
            if self.t_start > t + snap(t):
                return self.t_start
            k, _ = self._period_index(t)
            start = self.t_start + k * self.period
            return next_breakpoint(t, [start + self.duty * self.period, start + self.period])
        if kind == "table":
            return next_breakpoint(t, self._table[0])
        return NO_BREAKPOINT

    @property
    def u(self) -> float:
        return self._value

"""Road-profile generator: step, sine, bump, ISO 8608 random road, or a table.

Outputs the road height ``y_S`` [m], its rate ``dy_S`` [m/s] and the next
breakpoint ``t_next`` [s] (a time where the profile or its slope jumps).

ISO 8608 roads are synthesized as a sum of cosines with random phases
(Agostinacchio et al. 2014)::

    y(x) = sum_i A_i cos(2 pi n_i x + phi_i),   x = speed t

over log-spaced bands of [n_min, n_max], ``A_i^2 / 2`` being the integral of the PSD
over band i (so the variance is exact for any number of components),

with the displacement PSD ``Gd(n) = Gd(n0) (n/n0)^-2``, ``n0 = 0.1`` cycle/m and the
class means ``Gd(n0) = 16e-6 * 4^k`` m3 for classes A, B, C, ... (k = 0, 1, 2, ...).
The phases come from ``random.Random(seed)``, so a seed always gives the same road.
"""

from __future__ import annotations

import math
import random

from .signal_step import SignalStep
from .signals import NO_BREAKPOINT, TIME_TOLERANCE, Generator, interpolate, next_breakpoint, reached
from .spec import INTEGER, STRING, UnitSpec, Variable, independent_time

KINDS = ("step", "sine", "bump", "iso8608", "table")
BUMP_SHAPES = ("half_sine", "haversine")
ISO_CLASSES = "ABCDEFGH"
ISO_N0 = 0.1  # reference spatial frequency [cycle/m]


def iso8608_psd(road_class: str, n: float) -> float:
    """Displacement PSD Gd(n) [m3] of an ISO 8608 class mean at spatial frequency n [cycle/m]."""
    gd0 = 16e-6 * 4.0 ** ISO_CLASSES.index(road_class)
    return gd0 * (n / ISO_N0) ** -2


def iso8608_band_variance(road_class: str, a: float, b: float) -> float:
    """Integral of Gd(n) over the band [a, b] cycle/m [m2] (closed form for n^-2)."""
    return iso8608_psd(road_class, ISO_N0) * ISO_N0**2 * (1.0 / a - 1.0 / b)


def iso8608_components(road_class: str, n_min: float, n_max: float, count: int,
                       seed: int) -> tuple[list[float], list[float], list[float]]:
    """Spatial frequencies [cycle/m], amplitudes [m] and phases [rad] of the cosine sum.

    The range [n_min, n_max] is cut into ``count`` bands of equal width on a log
    scale (the PSD falls as n^-2, so equal widths in n would sample its steep low
    end coarsely); each cosine sits at its band's geometric centre and carries the
    band's exact variance, so the road's variance is the integral of Gd(n) over
    [n_min, n_max] whatever the number of components.
    """
    ratio = (n_max / n_min) ** (1.0 / count)
    edges = [n_min * ratio**i for i in range(count)] + [n_max]
    frequencies = [math.sqrt(a * b) for a, b in zip(edges, edges[1:])]
    amplitudes = [math.sqrt(2.0 * iso8608_band_variance(road_class, a, b))
                  for a, b in zip(edges, edges[1:])]
    rng = random.Random(seed)
    phases = [2.0 * math.pi * rng.random() for _ in range(count)]
    return frequencies, amplitudes, phases


#: Largest road height, amplitude or offset [m]: beyond, a tyre force c_R y_S leaves
#: any physical scale (and reaches overflow for large enough values).
HEIGHT_MAX = 1.0e3

SPEC = UnitSpec(
    name="road_profile",
    description="Road height under a tyre: step, sine, bump, ISO 8608 random road or table",
    variables=(
        Variable("kind", "parameter", type=STRING, start="step", choices=KINDS,
                 description="Profile: " + ", ".join(KINDS)),
        Variable("amplitude", "parameter", start=0.1, unit="m", minimum=-HEIGHT_MAX,
                 maximum=HEIGHT_MAX, description="Height of the step or bump, amplitude of the sine "
                 "(also the range of a table's heights)"),
        Variable("offset", "parameter", start=0.0, unit="m", minimum=-HEIGHT_MAX, maximum=HEIGHT_MAX,
                 description="Constant added to the profile"),
        Variable("t_start", "parameter", start=1.0, unit="s",
                 description="Start of the step, sine or bump"),
        Variable("t_end", "parameter", start=4.0, unit="s", description="End of the step"),
        Variable("frequency", "parameter", start=1.0, unit="Hz", minimum=0.0,
                 exclusive_minimum=True, description="Frequency of the sine"),
        Variable("bump_shape", "parameter", type=STRING, start="half_sine", choices=BUMP_SHAPES,
                 description="Bump shape: half_sine or haversine"),
        Variable("bump_length", "parameter", start=2.0, unit="m", minimum=0.0,
                 exclusive_minimum=True, description="Length of the bump along the road"),
        Variable("speed", "parameter", start=20.0, unit="m/s", minimum=0.0, exclusive_minimum=True,
                 description="Vehicle speed (bump and ISO 8608 roads)"),
        Variable("iso_class", "parameter", type=STRING, start="C", choices=tuple(ISO_CLASSES),
                 description="ISO 8608 road class A (best) to H"),
        Variable("seed", "parameter", type=INTEGER, start=1, minimum=0,
                 description="Seed of the random phases (ISO 8608)"),
        Variable("n_min", "parameter", start=0.011, unit="1/m", minimum=0.0, exclusive_minimum=True,
                 description="Lowest spatial frequency of the ISO 8608 road [cycle/m]"),
        Variable("n_max", "parameter", start=2.83, unit="1/m", minimum=0.0, exclusive_minimum=True,
                 description="Highest spatial frequency of the ISO 8608 road [cycle/m]"),
        Variable("components", "parameter", type=INTEGER, start=200, minimum=1, maximum=100000,
                 description="Number of cosines of the ISO 8608 road"),
        Variable("table_file", "parameter", type=STRING, start="",
                 description="CSV file of time [s], height [m] rows (kind table), linear between rows"),
        Variable("y_S", "output", unit="m", description="Road height"),
        Variable("dy_S", "output", unit="m/s", description="Rate of change of the road height"),
        Variable("t_next", "output", unit="s",
                 description="Next breakpoint of the profile (largest double if none)"),
        independent_time("s"),
    ),
    parameter_sets={"report_step": {"kind": "step", "amplitude": 0.1, "t_start": 1.0, "t_end": 4.0}},
    start_time=0.0,
    stop_time=8.0,
    step_size=0.001,
    event_time="t_next",
)


class RoadProfileModel(Generator):
    """Road-profile generator; FMI variables are its attributes."""

    SPEC = SPEC
    TABLE_VALUE = "amplitude"

    def check(self) -> list[str]:
        if self.kind == "step" and not self.t_end > self.t_start:
            return [f"parameter t_end = {self.t_end} s must be greater than t_start = {self.t_start} s"]
        if self.kind == "iso8608" and not self.n_max > self.n_min:
            return [f"parameter n_max = {self.n_max} must be greater than n_min = {self.n_min} cycle/m"]
        return self.check_table()

    def after_restore(self) -> None:
        if self.kind == "iso8608" and getattr(self, "_iso_key", None) != self._iso_parameters():
            self._iso_key = self._iso_parameters()
            self._iso = iso8608_components(self.iso_class, self.n_min, self.n_max,
                                           self.components, self.seed)
        super().after_restore()

    def _iso_parameters(self) -> tuple:
        return (self.iso_class, self.n_min, self.n_max, self.components, self.seed)

    def _bump_duration(self) -> float:
        return self.bump_length / self.speed

    def evaluate(self, t: float) -> tuple[float, float]:
        value, slope = self._profile(t)
        return self.offset + value, slope

    def signal_step(self) -> SignalStep | None:
        """The step, sine and bump profiles as the front end makes them in C: the
        parameters of :meth:`_profile` and the breakpoints of :meth:`next_after`
        (ISO 8608 roads and tables are stepped in Python)."""
        kind = self.kind
        if kind == "step":
            shape, end, omega = "step", self.t_end, 0.0
        elif kind == "sine":
            shape, end, omega = "sine", NO_BREAKPOINT, 2.0 * math.pi * self.frequency
        elif kind == "bump":
            duration = self._bump_duration()
            shape, end = self.bump_shape, self.t_start + duration
            omega = (math.pi if shape == "half_sine" else 2.0 * math.pi) / duration
        else:
            return None
        breakpoints = [self.t_start] if kind == "sine" else [self.t_start, end]
        return SignalStep(shape, self.offset, self.amplitude, self.t_start, end, omega, breakpoints,
                          TIME_TOLERANCE, NO_BREAKPOINT, "y_S", "dy_S", "t_next", self.reach)

    def _profile(self, t: float) -> tuple[float, float]:
        kind = self.kind
        if kind == "step":
            inside = reached(t, self.t_start) and not reached(t, self.t_end)
            return (self.amplitude if inside else 0.0), 0.0
        if kind == "sine":
            if not reached(t, self.t_start):
                return 0.0, 0.0
            omega = 2.0 * math.pi * self.frequency
            phase = omega * (t - self.t_start)
            return self.amplitude * math.sin(phase), self.amplitude * omega * math.cos(phase)
        if kind == "bump":
            duration = self._bump_duration()
            tau = t - self.t_start
            if not reached(t, self.t_start) or reached(t, self.t_start + duration):
                return 0.0, 0.0
            if self.bump_shape == "half_sine":
                w = math.pi / duration
                return self.amplitude * math.sin(w * tau), self.amplitude * w * math.cos(w * tau)
            w = 2.0 * math.pi / duration
            return 0.5 * self.amplitude * (1.0 - math.cos(w * tau)), 0.5 * self.amplitude * w * math.sin(w * tau)
        if kind == "iso8608":
            x = self.speed * t
            value = slope = 0.0
            for n, a, phi in zip(*self._iso):
                k = 2.0 * math.pi * n
                value += a * math.cos(k * x + phi)
                slope -= a * k * self.speed * math.sin(k * x + phi)
            return value, slope
        return interpolate(*self._table, t)

    def next_after(self, t: float) -> float:
        kind = self.kind
        if kind == "step":
            return next_breakpoint(t, [self.t_start, self.t_end])
        if kind == "sine":
            return next_breakpoint(t, [self.t_start])
        if kind == "bump":
            return next_breakpoint(t, [self.t_start, self.t_start + self._bump_duration()])
        if kind == "table":
            return next_breakpoint(t, self._table[0])
        return NO_BREAKPOINT

    @property
    def y_S(self) -> float:
        return self._value

    @property
    def dy_S(self) -> float:
        return self._slope

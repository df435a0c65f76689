"""Adaptive Runge-Kutta integration (Dormand-Prince 5(4)) with sign-change events.

Standard library only: this runs inside the FMUs.  The integrator keeps its
step-size suggestion between calls, so it is part of the FMU state.
"""

from __future__ import annotations

import math
from collections.abc import Callable

Rhs = Callable[[float, list[float]], list[float]]

# Dormand-Prince 5(4) tableau.
_C = (0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0)
_A = (
    (),
    (1 / 5,),
    (3 / 40, 9 / 40),
    (44 / 45, -56 / 15, 32 / 9),
    (19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729),
    (9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656),
    (35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84),
)
_B = (35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0.0)
_E = (  # fifth-order minus fourth-order weights
    71 / 57600, 0.0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40,
)


def dopri_step(f: Rhs, t: float, y: list[float], h: float) -> tuple[list[float], list[float]]:
    """One Dormand-Prince step of size h from (t, y).

    Returns
    -------
    y_new : list of float
        Fifth-order solution at t + h.
    error : list of float
        Componentwise local error estimate.
    """
    k = [f(t, y)]
    for stage in range(1, 7):
        coefficients = _A[stage]
        y_stage = [
            yi + h * sum(a * kj[i] for a, kj in zip(coefficients, k)) for i, yi in enumerate(y)
        ]
        k.append(f(t + _C[stage] * h, y_stage))
    y_new = [yi + h * sum(b * kj[i] for b, kj in zip(_B, k)) for i, yi in enumerate(y)]
    error = [h * sum(e * kj[i] for e, kj in zip(_E, k)) for i in range(len(y))]
    return y_new, error


def error_norm(error: list[float], y0: list[float], y1: list[float], rtol: float, atol: float) -> float:
    """RMS of the error scaled by ``atol + rtol * max(|y0|, |y1|)``."""
    total = 0.0
    for e, a, b in zip(error, y0, y1):
        total += (e / (atol + rtol * max(abs(a), abs(b)))) ** 2
    return math.sqrt(total / len(error))


class StepFailure(Exception):
    """The integrator could not meet its tolerance (step size underflow or non-finite values)."""


class TooManySteps(StepFailure):
    """The target time lies too many internal steps away (see ``DormandPrince.max_steps``).

    Attributes ``t`` (time reached), ``t_end`` (target) and ``h`` (last internal step),
    in the unit of t.
    """

    def __init__(self, steps: int, t: float, t_end: float, h: float) -> None:
        self.steps, self.t, self.t_end, self.h = steps, t, t_end, h
        super().__init__(f"{steps} internal steps went from the start only to t = {t:.6g} "
                         f"on the way to {t_end:.6g} (internal step {h:.3g})")


def locate_root(g: Callable[[float], float], lo: float, hi: float, g_lo: float, g_hi: float,
                xtol: float) -> float:
    """Find tau in [lo, hi] with g(tau) = 0 by the Illinois method (g_lo, g_hi of opposite sign)."""
    side = 0
    for _ in range(200):
        if hi - lo <= xtol:
            break
        mid = hi - g_hi * (hi - lo) / (g_hi - g_lo)
        if not lo < mid < hi:
            mid = 0.5 * (lo + hi)
        g_mid = g(mid)
        if g_mid == 0.0:
            return mid
        if (g_mid > 0) == (g_hi > 0):
            hi, g_hi = mid, g_mid
            if side == -1:
                g_lo *= 0.5
            side = -1
        else:
            lo, g_lo = mid, g_mid
            if side == 1:
                g_hi *= 0.5
            side = 1
    return hi


class DormandPrince:
    """Adaptive integrator that advances (t, y) to a target time.

    Parameters
    ----------
    rtol, atol : float
        Relative and absolute tolerance of the local error.
    h_min : float
        Smallest allowed internal step (same unit as t).
    max_steps : int
        Most internal steps (accepted or rejected) one :meth:`advance` may take;
        beyond, it raises :class:`TooManySteps` instead of running for hours.
    """

    def __init__(self, rtol: float, atol: float, h_min: float = 1e-12,
                 max_steps: int = 100_000) -> None:
        self.rtol = rtol
        self.atol = atol
        self.h_min = h_min
        self.max_steps = max_steps

    def advance(self, f: Rhs, t: float, y: list[float], t_end: float, h_first: float = 0.0,
                event: Callable[[list[float]], int | None] | None = None,
                event_tol: float = 1e-12) -> tuple[float, list[float], int | None, float]:
        """Integrate from t to t_end, stopping early at the first event.

        Parameters
        ----------
        f : callable
            Right-hand side ``f(t, y)``.
        t, y : float, list of float
            Initial time and state.
        t_end : float
            Target time.
        h_first : float
            First internal step to try (the ``h_next`` of the previous call); 0
            lets the integrator choose one.
        event : callable, optional
            ``event(y)`` returns the index of a component that became negative, or
            None.  When an accepted step ends with a negative component the crossing
            of zero is located to ``event_tol`` in time and integration stops there.
        event_tol : float
            Time tolerance of event location.

        Returns
        -------
        t, y, index, h_next
            Time reached, state there, the index of the event component (None
            when t_end was reached) and the internal step to try next.
        """
        h = h_first or self._initial_step(f, t, y, t_end - t)
        h_next = h
        steps = 0
        while t < t_end:
            steps += 1
            if steps > self.max_steps:
                raise TooManySteps(self.max_steps, t, t_end, h)
            h = min(h, t_end - t)
            y_new, error = dopri_step(f, t, y, h)
            norm = error_norm(error, y, y_new, self.rtol, self.atol)
            if not math.isfinite(norm):
                norm = 1e10
            if norm <= 1.0:
                factor = min(5.0, 0.9 * norm ** -0.2) if norm > 0 else 5.0
                index = event(y_new) if event is not None else None
                if index is not None:
                    t_root = self._locate(f, t, y, h, index, event_tol)
                    y_root, _ = dopri_step(f, t, y, t_root - t)
                    return t_root, y_root, index, h
                full_step = h == t_end - t
                t = t_end if full_step else t + h
                y = y_new
                if not full_step or factor < 1.0:
                    h_next = h * factor
                h = h * factor
            else:
                h *= max(0.2, 0.9 * norm ** -0.2)
                if h < self.h_min:
                    raise StepFailure(
                        f"step size {h:.3g} below the minimum {self.h_min:.3g} at t = {t:.17g}"
                    )
        return t, y, None, h_next

    @staticmethod
    def _locate(f: Rhs, t: float, y: list[float], h: float, index: int, event_tol: float) -> float:
        def component(tau: float) -> float:
            return dopri_step(f, t, y, tau)[0][index]

        g_hi = component(h)
        return t + locate_root(component, 0.0, h, y[index], g_hi, event_tol)

    def _initial_step(self, f: Rhs, t: float, y: list[float], span: float) -> float:
        """A first step from the scale of the state and its derivative (Hairer's rule)."""
        dy = f(t, y)
        scale = [self.atol + self.rtol * abs(v) for v in y]
        d0 = math.sqrt(sum((v / s) ** 2 for v, s in zip(y, scale)) / len(y))
        d1 = math.sqrt(sum((v / s) ** 2 for v, s in zip(dy, scale)) / len(y))
        h = 0.01 * d0 / d1 if d0 > 1e-5 and d1 > 1e-5 else 1e-6
        return max(min(h, abs(span)), self.h_min)

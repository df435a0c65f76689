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
# The tableau's nonzero entries in order, as unpacked by dopri_step; the seventh
# stage is evaluated at the fifth-order solution (its row of _A equals _B).
_A_FLAT = tuple(a for row in _A[1:6] for a in row)
_B_NONZERO = tuple(b for b in _B if b != 0.0)
_E_NONZERO = tuple(e for e in _E if e != 0.0)


def dopri_step(f: Rhs, t: float, y: list[float], h: float,
               k1: list[float] | None = None) -> tuple[list[float], list[float], list[float]]:
    """One Dormand-Prince step of size h from (t, y).

    The stages are written out (zero coefficients left out, sums in tableau
    order), so each component costs a few float operations and no generator.

    Parameters
    ----------
    f : callable
        Right-hand side ``f(t, y)``.
    t, y, h : float, list of float, float
        Start time, state there and step size (unit of t).
    k1 : list of float, optional
        ``f(t, y)`` if already known (the last stage of the previous accepted
        step, or the first stage of a rejected one); evaluated when None.

    Returns
    -------
    y_new : list of float
        Fifth-order solution at t + h.
    error : list of float
        Componentwise local error estimate.
    k7 : list of float
        ``f(t + h, y_new)``: the first stage of the next step (first same as last).
    """
    a21, a31, a32, a41, a42, a43, a51, a52, a53, a54, a61, a62, a63, a64, a65 = _A_FLAT
    b1, b3, b4, b5, b6 = _B_NONZERO
    e1, e3, e4, e5, e6, e7 = _E_NONZERO
    c2, c3, c4, c5 = _C[1:5]
    if k1 is None:
        k1 = f(t, y)
    k2 = f(t + c2 * h, [yi + h * (a21 * p) for yi, p in zip(y, k1)])
    k3 = f(t + c3 * h, [yi + h * (a31 * p + a32 * q) for yi, p, q in zip(y, k1, k2)])
    k4 = f(t + c4 * h, [yi + h * (a41 * p + a42 * q + a43 * r)
                        for yi, p, q, r in zip(y, k1, k2, k3)])
    k5 = f(t + c5 * h, [yi + h * (a51 * p + a52 * q + a53 * r + a54 * s)
                        for yi, p, q, r, s in zip(y, k1, k2, k3, k4)])
    k6 = f(t + h, [yi + h * (a61 * p + a62 * q + a63 * r + a64 * s + a65 * v)
                   for yi, p, q, r, s, v in zip(y, k1, k2, k3, k4, k5)])
    y_new = [yi + h * (b1 * p + b3 * r + b4 * s + b5 * v + b6 * w)
             for yi, p, r, s, v, w in zip(y, k1, k3, k4, k5, k6)]
    k7 = f(t + h, y_new)
    error = [h * (e1 * p + e3 * r + e4 * s + e5 * v + e6 * w + e7 * z)
             for p, r, s, v, w, z in zip(k1, k3, k4, k5, k6, k7)]
    return y_new, error, k7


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
        rtol, atol, h_min = self.rtol, self.atol, self.h_min
        k1 = None  # f(t, y) once known: kept over rejections, the last stage after acceptance
        steps = 0
        while t < t_end:
            steps += 1
            if steps > self.max_steps:
                raise TooManySteps(self.max_steps, t, t_end, h)
            h = min(h, t_end - t)
            if k1 is None:
                k1 = f(t, y)
            y_new, error, k7 = dopri_step(f, t, y, h, k1)
            norm = error_norm(error, y, y_new, rtol, atol)
            if not math.isfinite(norm):
                norm = 1e10
            if norm <= 1.0:
                factor = min(5.0, 0.9 * norm ** -0.2) if norm > 0 else 5.0
                index = event(y_new) if event is not None else None
                if index is not None:
                    t_root = self._locate(f, t, y, h, index, event_tol)
                    y_root = dopri_step(f, t, y, t_root - t, k1)[0]
                    return t_root, y_root, index, h
                full_step = h == t_end - t
                t = t_end if full_step else t + h
                y = y_new
                k1 = k7  # evaluated at (t + h, y_new): the new (t, y) unless the run ended
                if not full_step or factor < 1.0:
                    h_next = h * factor
                h = h * factor
            else:
                h *= max(0.2, 0.9 * norm ** -0.2)
                if h < h_min:
                    raise StepFailure(
                        f"step size {h:.3g} below the minimum {h_min:.3g} at t = {t:.17g}"
                    )
        return t, y, None, h_next

    @staticmethod
    def _locate(f: Rhs, t: float, y: list[float], h: float, index: int, event_tol: float) -> float:
        k1 = f(t, y)

        def component(tau: float) -> float:
            return dopri_step(f, t, y, tau, k1)[0][index]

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

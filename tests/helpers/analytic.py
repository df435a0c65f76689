"""Independent references: closed forms and scipy solutions of the equations, typed in here.

Nothing here imports the code under test: the quarter car's step response is the
closed form of a second-order underdamped system, the predator-prey references
are scipy ``solve_ivp`` solutions (DOP853, rtol 1e-12 or tighter) of the
equations written out below, with events for extinctions and periods.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp


#: The report's set (report Table 1-1), typed here from the specification.
REPORT_CAR = {"m_R": 60.0, "c_A": 2000.0, "d": 2000.0, "c_R": 20000.0}


@dataclass(frozen=True)
class SecondOrder:
    """m y'' + d y' + c y = k u with c = c_A + c_R and k = c_R (fixed body)."""

    m: float
    c: float
    d: float
    k: float

    @classmethod
    def fixed_body(cls, m_R: float, c_A: float, d: float, c_R: float) -> "SecondOrder":
        return cls(m_R, c_A + c_R, d, c_R)

    @property
    def sigma(self) -> float:
        """Decay rate d / (2 m) [1/s]."""
        return self.d / (2.0 * self.m)

    @property
    def omega_d(self) -> float:
        """Damped natural frequency [rad/s] (underdamped: d^2 < 4 m c)."""
        assert self.d ** 2 < 4.0 * self.m * self.c, "not underdamped"
        return math.sqrt(self.c / self.m - self.sigma ** 2)

    @property
    def gain(self) -> float:
        """Static gain k / c."""
        return self.k / self.c

    def unit_step(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Response (y, y') to a unit step of u at tau = 0, zero before it."""
        tau = np.asarray(tau, dtype=float)
        s, w = self.sigma, self.omega_d
        tp = np.maximum(tau, 0.0)
        decay = np.exp(-s * tp)
        y = self.gain * (1.0 - decay * (np.cos(w * tp) + s / w * np.sin(w * tp)))
        v = self.gain * (self.c / self.m) / w * decay * np.sin(w * tp)
        on = tau >= 0.0
        return np.where(on, y, 0.0), np.where(on, v, 0.0)

    def pulse(self, t: np.ndarray, amplitude: float, t_on: float, t_off: float
              ) -> tuple[np.ndarray, np.ndarray]:
        """Response (y, y') to u = amplitude on [t_on, t_off), 0 elsewhere, from rest."""
        y1, v1 = self.unit_step(np.asarray(t) - t_on)
        y2, v2 = self.unit_step(np.asarray(t) - t_off)
        return amplitude * (y1 - y2), amplitude * (v1 - v2)

    def max_step_rate(self) -> float:
        """max over tau of |y'| of the unit step response (at omega_d tau = atan(omega_d/sigma))."""
        tau = math.atan2(self.omega_d, self.sigma) / self.omega_d
        return float(self.unit_step(np.array([tau]))[1][0])


REPORT_SYSTEM = SecondOrder.fixed_body(**REPORT_CAR)


def quarter_car_matrices(m_A: float, m_R: float, c_A: float, c_R: float, d: float,
                         fixed_body: bool) -> tuple[np.ndarray, np.ndarray]:
    """A, B of the quarter car, state [y_R, v_R] (fixed body) or [y_A, v_A, y_R, v_R]."""
    if fixed_body:
        a = np.array([[0.0, 1.0], [-(c_A + c_R) / m_R, -d / m_R]])
        b = np.array([0.0, c_R / m_R])
        return a, b
    a = np.array([
        [0.0, 1.0, 0.0, 0.0],
        [-c_A / m_A, -d / m_A, c_A / m_A, d / m_A],
        [0.0, 0.0, 0.0, 1.0],
        [c_A / m_R, d / m_R, -(c_A + c_R) / m_R, -d / m_R],
    ])
    b = np.array([0.0, 0.0, 0.0, c_R / m_R])
    return a, b


#: The report_text set, typed here from the specification.
REPORT_TEXT = {"a1": 1.5, "b1": 1.0, "c1": 0.1, "b2": 1.0, "c2": 3.0, "v1": 0.01, "v2": 0.02}


def lv_rhs(p: dict[str, float], u: float, alive: tuple[bool, bool] = (True, True)
           ) -> Callable[[float, np.ndarray], list[float]]:
    """Right-hand side of x1' = a1 x1 - b1 x1 x2 - c1 x1 - v1 u, x2' = b2 x1 x2 - c2 x2 - v2 u."""

    def f(_t: float, x: np.ndarray) -> list[float]:
        x1, x2 = x
        dx1 = p["a1"] * x1 - p["b1"] * x1 * x2 - p["c1"] * x1 - p["v1"] * u
        dx2 = p["b2"] * x1 * x2 - p["c2"] * x2 - p["v2"] * u
        return [dx1 if alive[0] else 0.0, dx2 if alive[1] else 0.0]

    return f


def lv_first_integral(x1, x2, p: dict[str, float]):
    """V = b2 x1 - c2 ln x1 + b1 x2 - (a1 - c1) ln x2 (constant when u = 0)."""
    return p["b2"] * x1 - p["c2"] * np.log(x1) + p["b1"] * x2 - (p["a1"] - p["c1"]) * np.log(x2)


RTOL, ATOL = 1e-12, 1e-14


@dataclass
class LVReference:
    """A piecewise solution with absorbing zero (extinctions located by events)."""

    pieces: list  # (t_a, t_b, callable t -> states (2, n))
    extinct: list  # extinction time of prey, predator (-1 if it lives)

    def __call__(self, t) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        out = np.full((len(t), 2), np.nan)
        for t_a, t_b, sol in self.pieces:
            inside = (t >= t_a) & (t <= t_b)
            if inside.any():
                out[inside] = np.asarray(sol(t[inside])).T
        assert not np.isnan(out).any(), "time outside the reference"
        return out


def _survivor(p: dict[str, float], u: float, i: int, x0: np.ndarray, t0: float):
    """The one living species alone: x' = r x - v u (linear), solved in closed form.

    Returns (solution t -> states, extinction time or inf)."""
    r = (p["a1"] - p["c1"]) if i == 0 else -p["c2"]
    q = (p["v1"] if i == 0 else p["v2"]) * u / r  # the fixed point
    start = x0[i]

    def sol(t):
        t = np.asarray(t, dtype=float)
        x = np.zeros((2, t.size))
        x[i] = q + (start - q) * np.exp(r * (t - t0))
        return x

    ratio = q / (q - start) if q != start else -1.0
    t_zero = t0 + math.log(ratio) / r if ratio > 0 and math.log(ratio) / r > 0 else math.inf
    return sol, t_zero


def lv_reference(p: dict[str, float], x0: tuple[float, float], schedule: list[tuple[float, float, float]],
                 rtol: float = RTOL, atol: float = ATOL) -> LVReference:
    """Solve on each (t_a, t_b, u) of ``schedule``; a species reaching 0 stays at 0.

    While both species live: solve_ivp (DOP853) with terminal events x_i = 0; once one
    is extinct the other obeys a linear equation, solved in closed form.
    """
    x = np.array(x0, dtype=float)
    alive = [bool(x[0] > 0), bool(x[1] > 0)]
    extinct = [-1.0 if a else 0.0 for a in alive]
    pieces = []
    for t_a, t_b, u in schedule:
        t = t_a
        while t < t_b:
            if all(alive):
                events = []
                for i in range(2):
                    def hit(_t, y, i=i):
                        return y[i]
                    hit.terminal, hit.direction = True, -1
                    events.append(hit)
                sol = solve_ivp(lv_rhs(p, u), (t, t_b), x, method="DOP853", rtol=rtol, atol=atol,
                                dense_output=True, events=events)
                assert sol.status >= 0, sol.message
                pieces.append((t, sol.t[-1], sol.sol))
                t, x = sol.t[-1], sol.y[:, -1].copy()
                for i in range(2):
                    if len(sol.t_events[i]):
                        alive[i], extinct[i], x[i] = False, float(sol.t_events[i][0]), 0.0
            elif any(alive):
                i = alive.index(True)
                sol, t_zero = _survivor(p, u, i, x, t)
                t_stop = min(t_zero, t_b)
                pieces.append((t, t_stop, sol))
                x = sol(np.array([t_stop]))[:, 0]
                if t_zero <= t_b:
                    alive[i], extinct[i], x[i] = False, t_zero, 0.0
                t = t_stop
            else:
                pieces.append((t, t_b, lambda s: np.zeros((2, np.size(s)))))
                t = t_b
    return LVReference(pieces, extinct)


def lv_period(p: dict[str, float], x0: tuple[float, float], periods: int = 2) -> float:
    """Period of the unforced orbit through x0: time between returns to x1 = x0[0] in the
    direction x1 has at x0 (solve_ivp event, rtol 1e-12)."""
    direction = math.copysign(1.0, lv_rhs(p, 0.0)(0.0, np.array(x0))[0])

    def back(_t, y):
        return y[0] - x0[0]

    back.direction = direction
    sol = solve_ivp(lv_rhs(p, 0.0), (0.0, 50.0 * periods), x0, method="DOP853", rtol=RTOL,
                    atol=ATOL, events=back)
    crossings = [t for t in sol.t_events[0] if t > 1e-6]
    assert len(crossings) >= periods
    return float(np.mean(np.diff([0.0, *crossings[:periods]])))


def fixed_body_response(times: np.ndarray, segments: list[tuple[float, float]], p: dict,
                        y0: float = 0.0, v0: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Closed-form wheel displacement [m] and velocity [m/s] for a piecewise-constant road.

    Parameters
    ----------
    times : array
        Increasing output times [s], ``>= segments[0][0]``.
    segments : list of (t_begin [s], road height [m])
        The road is constant from each ``t_begin`` to the next one.
    p : dict
        ``m_R`` [kg], ``c_A``, ``c_R`` [N/m], ``d`` [N s/m].
    """
    m, d, c_r = p["m_R"], p["d"], p["c_R"]
    k = p["c_A"] + c_r
    sigma = d / (2.0 * m)
    assert d * d < 4.0 * m * k, "the closed form below is the underdamped one"
    omega = math.sqrt(k / m - sigma * sigma)

    def free(tau, y_start, v_start, u):
        y_p = c_r * u / k
        c1 = y_start - y_p
        c2 = (v_start + sigma * c1) / omega
        e = np.exp(-sigma * tau)
        cos, sin = np.cos(omega * tau), np.sin(omega * tau)
        return (y_p + e * (c1 * cos + c2 * sin),
                e * ((omega * c2 - sigma * c1) * cos - (sigma * c2 + omega * c1) * sin))

    y = np.empty_like(times)
    v = np.empty_like(times)
    bounds = [s[0] for s in segments[1:]] + [math.inf]
    y_start, v_start = y0, v0
    for (t_begin, u), t_stop in zip(segments, bounds):
        inside = (times >= t_begin) & (times < t_stop) if t_stop < math.inf else times >= t_begin
        y[inside], v[inside] = free(times[inside] - t_begin, y_start, v_start, u)
        if t_stop < math.inf:
            y_start, v_start = (float(a) for a in free(t_stop - t_begin, y_start, v_start, u))
    return y, v


# -- a bouncing ball -----------------------------------------------------------------------------
def bouncing_ball_impacts(h0: float, g: float, e: float, v_min: float) -> list[tuple[float, float]]:
    """The impacts of a ball dropped from rest at height ``h0`` [m] under gravity ``g`` [m/s2] > 0.

    At each impact the ball leaves with ``e`` times the speed it arrived with, and rests once that
    is below ``v_min`` [m/s].  Returns (time [s], speed it leaves with [m/s]) of each impact, the
    last one with speed 0 (it rests there).
    """
    time, speed = math.sqrt(2 * h0 / g), math.sqrt(2 * g * h0)
    found = []
    while True:
        speed *= e
        if speed < v_min:
            return found + [(time, 0.0)]
        found.append((time, speed))
        time += 2 * speed / g


def bouncing_ball_height(t: np.ndarray, h0: float, g: float, e: float, v_min: float) -> np.ndarray:
    """The height [m] at times ``t`` [s] of the ball of :func:`bouncing_ball_impacts`."""
    t = np.asarray(t, dtype=float)
    height = h0 - g * t ** 2 / 2
    for time, speed in bouncing_ball_impacts(h0, g, e, v_min):
        after, flight = t >= time, t - time
        height[after] = (speed * flight - g * flight ** 2 / 2)[after] if speed else 0.0
    return height


def van_der_pol(t: np.ndarray, mu: float, x0: tuple[float, float]) -> np.ndarray:
    """x0' = x1, x1' = mu (1 - x0^2) x1 - x0 at times ``t`` (DOP853, rtol 1e-12): shape (2, len(t))."""
    t = np.asarray(t, dtype=float)

    def rhs(_, x):
        return [x[1], mu * (1 - x[0] ** 2) * x[1] - x[0]]

    solution = solve_ivp(rhs, (t[0], t[-1]), x0, method="DOP853", rtol=1e-12, atol=1e-14, t_eval=t)
    return solution.y

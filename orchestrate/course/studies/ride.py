"""Quarter car on an ISO 8608 random road: analytic RMS values to check a sweep against.

Road as white-noise velocity
----------------------------
ISO 8608 gives the one-sided displacement PSD over spatial frequency n [cycle/m]::

    Gd(n) = Gd(n0) (n / n0)^-2,   n0 = 0.1 cycle/m   [m^3]

At speed v the road height under the tyre is y_S(t) = h(v t); a temporal frequency
f = v n carries the same variance, so the one-sided PSD over f is G_y(f) = Gd(f/v) / v
[m^2/Hz], and the road *velocity* dy_S/dt has the PSD::

    G_v(f) = (2 pi f)^2 G_y(f) = (2 pi n0)^2 Gd(n0) v      [m^2/s^2 per Hz]

which does not depend on f: the road velocity is white noise.  A white noise
w(t) with E[w(t) w(t + tau)] = q delta(tau) has the one-sided PSD 2 q, so its
intensity is q = G_v / 2 = 2 pi^2 n0^2 Gd(n0) v  [m^2/s].  (Class C, 20 m/s:
Gd(n0) = 256e-6 m^3, G_v = 2.02e-3 m^2/s^2/Hz, q = 1.01e-3 m^2/s.)

Covariance (Lyapunov) analysis
------------------------------
With the state x = [y_A, v_A, y_R, v_R] and x' = A x + B y_S (matrices from
:func:`fmus.runtime.quarter_car.state_space`), a road raised by a constant moves
the car without any force: A e + B = 0 for e = [1, 0, 1, 0].  In relative
coordinates z = x - e y_S the road enters through its velocity only::

    z' = A z - e w,   a_A = C_a z,  deflection = C_d z,  F_tyre = C_F z

(C e + D = 0 for these three outputs), and z is stationary.  Its covariance P solves
the Lyapunov equation A P + P A^T + q e e^T = 0
(:func:`scipy.linalg.solve_continuous_lyapunov`), and each RMS is sqrt(C P C^T).
For the Wk-weighted acceleration the state is extended by the state-space Wk
filter (input a_A): a_w = C_f x_f, x_f' = A_f x_f + B_f C_a z.

What the synthesized road changes
---------------------------------
The road_profile unit synthesizes the road as N cosines with random phases, one per
band of a log-spaced partition of [n_min, n_max], each carrying its band's exact
variance (:func:`fmus.runtime.road_profile.iso8608_components`).  Against the
white-noise Lyapunov value this has three effects, each computed here:

1. band limit: no road content outside [v n_min, v n_max] (0.22 to 56.6 Hz at 20 m/s):
   :func:`band_rms` integrates |H(f)|^2 G_v over the band (the bias of F_tyre, whose
   response to road velocity falls only as 1/f, is the largest: about -1.5 %);
2. line spectrum: the integral becomes a sum over the N lines (:func:`line_rms`), the
   variance of the cosine sum averaged over random phases;
3. finite record: the time average over [t1, t2] of one realization (one seed)
   differs from (2) because the cross terms of lines a few hundredths of a hertz
   apart do not average out in a few seconds.  :func:`window_rms` is the exact time
   average of the stationary response for the seed, :func:`window_spread` the
   relative standard deviation of the RMS over random phases (the sampling error
   of one run; it falls as about 1/sqrt(t2 - t1)).

A simulation averaged over [t1, t2] therefore agrees with :func:`window_rms` up to
numerical error (start-up transient, sampling, the Wk filter's Tustin
discretization), and with the Lyapunov value up to the bias (1)+(2) and the
sampling error (3).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import solve_continuous_lyapunov

from fmus.runtime import quarter_car, road_profile

from .comfort import wk_analog, wk_state_space

#: Outputs analysed, with their row in quarter_car.OUTPUT_NAMES.
OUTPUTS = ("a_A", "deflection", "F_tyre")
#: Name of the Wk-weighted body acceleration.
WEIGHTED = "a_A_wk"


def road_velocity_psd(iso_class: str, speed: float) -> float:
    """One-sided PSD of the road velocity, (2 pi n0)^2 Gd(n0) v [m^2/s^2/Hz]."""
    gd0 = road_profile.iso8608_psd(iso_class, road_profile.ISO_N0)
    return (2.0 * math.pi * road_profile.ISO_N0) ** 2 * gd0 * speed


def white_noise_intensity(iso_class: str, speed: float) -> float:
    """Intensity q [m^2/s] of the white road velocity: half its one-sided PSD."""
    return 0.5 * road_velocity_psd(iso_class, speed)


def relative_model(parameters: dict) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
    """(A, e, C) of the relative-coordinate model z' = A z - e w, y = C z (two-mass car)."""
    p = {**quarter_car.PARAMETER_SETS["passenger_car"], **parameters}
    if p["fixed_body"]:
        raise ValueError("the random-road analysis is for the two-mass car (fixed_body false)")
    a, b, c, d = (np.array(m, dtype=float) for m in quarter_car.state_space(p))
    e = np.array([1.0, 0.0, 1.0, 0.0])
    if not np.allclose(a @ e + b[:, 0], 0.0, atol=1e-9 * np.abs(a).max()):
        raise AssertionError("A e + B should vanish: a raised road moves the car rigidly")
    rows = {}
    for name in OUTPUTS:
        i = quarter_car.OUTPUT_NAMES.index(name)
        if abs(c[i] @ e + d[i, 0]) > 1e-9 * max(1.0, np.abs(c[i]).max()):
            raise AssertionError(f"{name} should not depend on the absolute road height")
        rows[name] = c[i]
    return a, e, rows


def lyapunov_rms(parameters: dict, iso_class: str = "C", speed: float = 20.0) -> dict[str, float]:
    """RMS of a_A [m/s2], deflection [m], F_tyre [N] and Wk-weighted a_A [m/s2], white road velocity."""
    a, e, rows = relative_model(parameters)
    q = white_noise_intensity(iso_class, speed)
    af, bf, cf, df = wk_state_space()
    n, m = len(a), len(af)
    big = np.zeros((n + m, n + m))
    big[:n, :n] = a
    big[n:, :n] = bf @ rows["a_A"][None, :]
    big[n:, n:] = af
    g = np.concatenate([-e, np.zeros(m)])
    cov = solve_continuous_lyapunov(big, -q * np.outer(g, g))
    out = {name: math.sqrt(row @ cov[:n, :n] @ row) for name, row in rows.items()}
    weighted = np.concatenate([df[0, 0] * rows["a_A"], cf[0]])
    out[WEIGHTED] = math.sqrt(weighted @ cov @ weighted)
    return out


def velocity_response(parameters: dict, frequency: np.ndarray) -> dict[str, np.ndarray]:
    """Frequency responses from road velocity w to each output (and Wk-weighted a_A)."""
    a, e, rows = relative_model(parameters)
    s = 2j * math.pi * np.asarray(frequency, dtype=float)
    eye = np.eye(len(a))
    # z = (sI - A)^-1 (-e) w, one solve per frequency
    z = np.array([np.linalg.solve(si * eye - a, -e) for si in s])
    out = {name: z @ row for name, row in rows.items()}
    num, den = wk_analog()
    out[WEIGHTED] = out["a_A"] * np.polyval(num, s) / np.polyval(den, s)
    return out


def _road(road: dict | None) -> dict:
    defaults = {"iso_class": "C", "speed": 20.0, "n_min": 0.011, "n_max": 2.83,
                "components": 200, "seed": 1}
    return {**defaults, **(road or {})}


def band_rms(parameters: dict, road: dict | None = None, points: int = 40000) -> dict[str, float]:
    """RMS with the road's PSD restricted to [v n_min, v n_max] (continuous band)."""
    r = _road(road)
    f = np.geomspace(r["speed"] * r["n_min"], r["speed"] * r["n_max"], points)
    g = road_velocity_psd(r["iso_class"], r["speed"])
    return {k: math.sqrt(np.trapezoid(np.abs(h) ** 2 * g, f))
            for k, h in velocity_response(parameters, f).items()}


def _lines(parameters: dict, r: dict):
    n, amplitude, phase = road_profile.iso8608_components(
        r["iso_class"], r["n_min"], r["n_max"], r["components"], r["seed"])
    n, amplitude, phase = np.array(n), np.array(amplitude), np.array(phase)
    f = r["speed"] * n
    # displacement response = velocity response * (j omega)
    responses = {k: h * 2j * math.pi * f for k, h in velocity_response(parameters, f).items()}
    return f, amplitude, phase, responses


def line_rms(parameters: dict, road: dict | None = None) -> dict[str, float]:
    """RMS of the response to the road's cosine sum, averaged over random phases."""
    r = _road(road)
    _, amplitude, _, responses = _lines(parameters, r)
    return {k: math.sqrt(0.5 * np.sum((amplitude * np.abs(h)) ** 2)) for k, h in responses.items()}


def _window_matrices(omega: np.ndarray, t1: float, t2: float) -> tuple[np.ndarray, np.ndarray]:
    """Time averages over [t1, t2] of e^{i (w_i - w_j) t} and e^{i (w_i + w_j) t}."""
    span = t2 - t1

    def average(big_omega):
        small = np.abs(big_omega) * span < 1e-12
        safe = np.where(small, 1.0, big_omega)
        value = (np.exp(1j * safe * t2) - np.exp(1j * safe * t1)) / (1j * safe * span)
        return np.where(small, 1.0, value)

    return average(omega[:, None] - omega[None, :]), average(omega[:, None] + omega[None, :])


def _mean_squares(c: np.ndarray, matrices) -> np.ndarray:
    """Time averages of (Re sum_i c_i e^{i w_i t})^2 for rows c of complex amplitudes, exactly."""
    difference, total = matrices
    c = np.atleast_2d(c)
    d = np.einsum("si,ij,sj->s", c, difference, np.conj(c))
    s = np.einsum("si,ij,sj->s", c, total, c)
    return 0.5 * np.real(d + s)


def window_rms(parameters: dict, road: dict | None, t1: float, t2: float) -> dict[str, float]:
    """Exact RMS over [t1, t2] of the stationary response to the road of the given seed."""
    r = _road(road)
    f, amplitude, phase, responses = _lines(parameters, r)
    matrices = _window_matrices(2.0 * math.pi * f, t1, t2)
    return {k: math.sqrt(_mean_squares(amplitude * h * np.exp(1j * phase), matrices)[0])
            for k, h in responses.items()}


def window_spread(parameters: dict, road: dict | None, t1: float, t2: float, samples: int = 200,
                  seed: int = 0) -> dict[str, float]:
    """Relative standard deviation, over random phases, of the RMS over [t1, t2]."""
    r = _road(road)
    f, amplitude, _, responses = _lines(parameters, r)
    matrices = _window_matrices(2.0 * math.pi * f, t1, t2)
    phases = np.random.default_rng(seed).uniform(0.0, 2.0 * math.pi, (samples, len(f)))
    out = {}
    for k, h in responses.items():
        values = np.sqrt(_mean_squares(amplitude * h * np.exp(1j * phases), matrices))
        expected = math.sqrt(0.5 * np.sum((amplitude * np.abs(h)) ** 2))
        out[k] = float(np.std(values / expected))
    return out

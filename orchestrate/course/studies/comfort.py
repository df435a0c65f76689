"""ISO 2631-1 frequency weighting Wk (vertical whole-body vibration), with scipy.signal.

ISO 2631-1:1997 Annex A defines each weighting as the product of four analog
transfer functions in the Laplace variable s (omega_i = 2 pi f_i)::

    band limit, high pass   H_h(s) = s^2 / (s^2 + omega1 s / Q1 + omega1^2)
    band limit, low pass    H_l(s) = omega2^2 / (s^2 + omega2 s / Q2 + omega2^2)
    a-v transition          H_t(s) = (1 + s / omega3) / (1 + s / (Q4 omega4) + s^2 / omega4^2)
    upward step             H_s(s) = (s^2 + omega5 s / Q5 + omega5^2) / (s^2 + omega6 s / Q6 + omega6^2)

with, for Wk: f1 = 0.4 Hz, f2 = 100 Hz, Q1 = Q2 = 1/sqrt(2); f3 = f4 = 12.5 Hz, Q4 = 0.63;
f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91.  (The upward step tends to 1
above f6 and to (f5/f6)^2 ~ 0.5 below f5; in this form the product reproduces
the standard's Table 3, e.g. |Wk| = 0.482 at 1 Hz and 1.054 at 6.3 Hz, within 0.3 %.)

:func:`wk_analog` gives the product as a polynomial ratio (degree 5 over 8, so
strictly proper), :func:`wk_state_space` as A, B, C, D for covariance analysis,
and :func:`wk_filter` weights a sampled signal with the bilinear
(Tustin) discretization, pre-warped at 5.6 Hz (the middle of the Wk pass band).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import signal

#: Wk parameters of ISO 2631-1 Table A.2 (Hz and quality factors).
WK = {"f1": 0.4, "f2": 100.0, "Q1": 1.0 / math.sqrt(2.0), "Q2": 1.0 / math.sqrt(2.0),
      "f3": 12.5, "f4": 12.5, "Q4": 0.63, "f5": 2.37, "Q5": 0.91, "f6": 3.35, "Q6": 0.91}

#: ISO 2631-1 Table 3, Wk weighting factors at one-third-octave centre frequencies.
WK_TABLE = {1.0: 0.482, 1.25: 0.484, 1.6: 0.494, 2.0: 0.531, 2.5: 0.631, 3.15: 0.804,
            4.0: 0.967, 5.0: 1.039, 6.3: 1.054, 8.0: 1.036, 10.0: 0.988, 12.5: 0.902,
            16.0: 0.768, 20.0: 0.636, 25.0: 0.513, 31.5: 0.405, 40.0: 0.314, 50.0: 0.246,
            63.0: 0.186, 80.0: 0.132}

_PREWARP_HZ = 5.6


def wk_analog() -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator of Wk(s) (descending powers of s, s in rad/s)."""
    w = {k: 2.0 * math.pi * v for k, v in WK.items() if k.startswith("f")}
    q = WK
    high = ([1.0, 0.0, 0.0], [1.0, w["f1"] / q["Q1"], w["f1"] ** 2])
    low = ([w["f2"] ** 2], [1.0, w["f2"] / q["Q2"], w["f2"] ** 2])
    transition = ([1.0 / w["f3"], 1.0], [1.0 / w["f4"] ** 2, 1.0 / (q["Q4"] * w["f4"]), 1.0])
    step = ([1.0, w["f5"] / q["Q5"], w["f5"] ** 2], [1.0, w["f6"] / q["Q6"], w["f6"] ** 2])
    num, den = np.array([1.0]), np.array([1.0])
    for b, a in (high, low, transition, step):
        num, den = np.polymul(num, b), np.polymul(den, a)
    return num / den[0], den / den[0]


def wk_gain(frequency: np.ndarray | float) -> np.ndarray:
    """|Wk| at frequencies [Hz]."""
    num, den = wk_analog()
    s = 2j * math.pi * np.asarray(frequency, dtype=float)
    return np.abs(np.polyval(num, s) / np.polyval(den, s))


def wk_state_space() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Wk as a state-space model (A, B, C, D) with input a [m/s2] and output a_w [m/s2]."""
    num, den = wk_analog()
    a, b, c, d = signal.tf2ss(num, den)
    return a, b, c, d


def wk_sos(sample_rate: float) -> np.ndarray:
    """Second-order sections of the discretized Wk filter for a sample rate [Hz]."""
    num, den = wk_analog()
    z, p, k = signal.tf2zpk(num, den)
    zd, pd, kd = signal.bilinear_zpk(z, p, k, fs=_prewarped_rate(sample_rate))
    return signal.zpk2sos(zd, pd, kd)


def _prewarped_rate(sample_rate: float) -> float:
    # Tustin with pre-warping at f_p: use fs' = pi f_p / tan(pi f_p / fs) in the bilinear map.
    fp = min(_PREWARP_HZ, 0.25 * sample_rate)
    return math.pi * fp / math.tan(math.pi * fp / sample_rate)


def wk_filter(values: np.ndarray, sample_interval: float) -> np.ndarray:
    """Wk-weighted signal of ``values`` sampled every ``sample_interval`` [s] (from rest)."""
    if not sample_interval > 0:
        raise ValueError(f"sample interval {sample_interval!r} must be positive")
    return signal.sosfilt(wk_sos(1.0 / sample_interval), np.asarray(values, dtype=float))

"""Checks that the analysis agrees with the FMUs simulated through orchestrate.

Three comparisons, each returning the measured differences:

* :func:`step_agreement` -- the report's road step through road_profile -> quarter_car
  against :func:`~orchestrate.course.analysis.quarter_car.road_step_response`;
* :func:`frequency_sweep` -- sine roads at several frequencies (all in one co-simulation,
  one road/car pair per frequency); amplitude and phase of the steady state, fitted by
  least squares on sin/cos over whole periods, against G(j omega);
* :func:`orbit_period_agreement` -- the predator-prey FMU from x0 without fishing: the
  period between upward crossings of x2 = x2* against :func:`~orchestrate.course.analysis.orbits.orbit_period`.

The FMUs are the ones ``build_fmus.py`` writes (``fmus.fmu_path``).  With the
``jacobi`` algorithm (the default) the quarter car steps on the road's values at the
start of each step, which its first-order hold integrates exactly for a piecewise-linear
road; ``gauss_seidel`` hands it the road's values at the end of the step, which shifts
the road by one step h (the response then equals the analytic one delayed by -h).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from fmus import fmu_path
from fmus.runtime import predator_prey as pp
from fmus.runtime import quarter_car as qc

from .orbits import orbit_period
from .quarter_car import QuarterCarAnalysis, frequency_response, road_step_response
from .quarter_car_report import REPORT_ROAD

STEP_SIZE = 1e-3


def _simulate(system, stop_time: float, step_size: float, algorithm: str):
    from orchestrate import simulate  # the master; imported only when simulating

    return simulate(system, stop_time=stop_time, step_size=step_size, algorithm=algorithm,
                    progress=False)


def _quarter_car_parameters(a: QuarterCarAnalysis) -> dict:
    return {k: a.parameters[k] for k in ("m_A", "m_R", "c_A", "c_R", "d", "fixed_body")}


def step_agreement(analyses: Sequence[QuarterCarAnalysis], step_size: float = STEP_SIZE,
                   algorithm: str = "jacobi") -> dict[str, dict[str, float]]:
    """Largest difference between FMU and analytic response to the report's road.

    All quarter cars run in one co-simulation, driven by one road.

    Returns
    -------
    dict
        Analysis set name -> output name -> ``max |y_fmu - y_analytic| / max |y_analytic|``
        (absolute difference for outputs that are identically zero).
    """
    from orchestrate import System

    system = System()
    system.add("road_profile", fmu_path("road_profile"), parameters={
        "kind": "step", "amplitude": REPORT_ROAD["amplitude"], "t_start": REPORT_ROAD["t_on"],
        "t_end": REPORT_ROAD["t_off"]})
    for i, a in enumerate(analyses):
        name = f"quarter_car_{i}"
        system.add(name, fmu_path("quarter_car"), parameters=_quarter_car_parameters(a))
        system.connect("road_profile.y_S", f"{name}.y_S")
        system.connect("road_profile.dy_S", f"{name}.dy_S")
    result = _simulate(system, REPORT_ROAD["duration"], step_size, algorithm)
    out = {}
    for i, a in enumerate(analyses):
        reference = road_step_response(a.system, result.time, REPORT_ROAD["amplitude"],
                                       REPORT_ROAD["t_on"], REPORT_ROAD["t_off"])
        errors = {}
        for var in qc.OUTPUT_NAMES:
            scale = float(np.max(np.abs(reference[var])))
            diff = float(np.max(np.abs(result[f"quarter_car_{i}.{var}"] - reference[var])))
            errors[var] = diff / scale if scale > 0 else diff
        out[a.set_name] = errors
    return out


def fit_sine(t: np.ndarray, y: np.ndarray, omega: float) -> complex:
    """Complex amplitude ``Y`` with ``y ≈ Im(Y exp(j omega t)) + c`` (least squares).

    ``|Y|`` is the amplitude and ``angle(Y)`` the phase [rad] relative to ``sin(omega t)``.
    """
    basis = np.column_stack([np.sin(omega * t), np.cos(omega * t), np.ones_like(t)])
    (s, c, _), *_ = np.linalg.lstsq(basis, y, rcond=None)
    return complex(s, c)


@dataclass(frozen=True)
class SweepPoint:
    """One frequency of the sweep: simulated and analytic complex gain."""

    frequency_hz: float
    simulated: complex
    analytic: complex

    @property
    def magnitude_error(self) -> float:
        """``|G_sim| / |G| - 1``."""
        return abs(self.simulated) / abs(self.analytic) - 1.0

    @property
    def phase_error(self) -> float:
        """``angle(G_sim / G)`` [rad]."""
        return float(np.angle(self.simulated / self.analytic))


def sweep_frequencies(a: QuarterCarAnalysis, factors: Sequence[float] = (0.6, 0.85, 1.0, 1.15, 1.5)
                      ) -> list[float]:
    """Frequencies [Hz] around each natural frequency of the model (factors of f_n)."""
    natural = sorted({round(m.natural_frequency_hz, 9) for m in a.modes})
    return sorted(f * k for f in natural for k in factors)


def frequency_sweep(a: QuarterCarAnalysis, outputs: Sequence[str], frequencies_hz: Sequence[float],
                    amplitude: float = 0.01, settle: float = 6.0, periods: int = 5,
                    step_size: float = STEP_SIZE, algorithm: str = "jacobi"
                    ) -> dict[str, list[SweepPoint]]:
    """Sine roads through the FMUs against G(j omega) of y_S -> each of ``outputs``.

    Each frequency gets its own road_profile -> quarter_car pair in one co-simulation
    that lasts ``settle`` [s] (transients decay) plus at least ``periods`` periods of the
    slowest sine; the steady state is fitted over whole periods after ``settle``.

    Returns
    -------
    dict
        Output name -> one :class:`SweepPoint` per frequency.
    """
    from orchestrate import System

    system = System()
    for i, f in enumerate(frequencies_hz):
        road, car = f"road_{i}", f"car_{i}"
        system.add(road, fmu_path("road_profile"), parameters={
            "kind": "sine", "amplitude": amplitude, "frequency": float(f), "t_start": 0.0})
        system.add(car, fmu_path("quarter_car"), parameters=_quarter_car_parameters(a))
        system.connect(f"{road}.y_S", f"{car}.y_S")
        system.connect(f"{road}.dy_S", f"{car}.dy_S")
    stop = settle + periods / min(frequencies_hz)
    result = _simulate(system, stop, step_size, algorithm)
    t = result.time
    points: dict[str, list[SweepPoint]] = {output: [] for output in outputs}
    for i, f in enumerate(frequencies_hz):
        omega = 2.0 * math.pi * f
        whole = math.floor((t[-1] - settle) * f) / f
        window = (t >= t[-1] - whole - 1e-9)
        for output in outputs:
            simulated = fit_sine(t[window], result[f"car_{i}.{output}"][window], omega) / amplitude
            analytic = complex(frequency_response(a.system, output, [omega])[0])
            points[output].append(SweepPoint(float(f), simulated, analytic))
    return points


def orbit_period_agreement(set_name: str = "report_text", stop_time: float = 24.0,
                           step_size: float = 0.01) -> dict[str, float]:
    """Period of the predator-prey FMU's orbit from x0 (u = 0) against solve_ivp's.

    Returns
    -------
    dict
        ``fmu_period``, ``reference_period`` [month] and their ``relative_difference``; also
        ``V_drift``, the largest relative change of the FMU's first-integral output V.
    """
    from orchestrate import System

    p = pp.SPEC.parameter_set(set_name)
    p = {**{v.name: v.start for v in pp.SPEC.by_causality("parameter")}, **p}
    system = System()
    system.add("predator_prey", fmu_path("predator_prey"), parameter_set=set_name)
    result = _simulate(system, stop_time, step_size, "jacobi")
    t, x2 = result.time, result["predator_prey.x2"]
    x2s = pp.coexistence_equilibrium(p)[1]
    spline = CubicSpline(t, x2 - x2s)
    roots = [r for r in spline.roots(extrapolate=False) if spline(r, 1) > 0]
    fmu_period = float(np.mean(np.diff(roots)))
    reference = orbit_period(p, (p["x1_0"], p["x2_0"]))
    v = result["predator_prey.V"]
    return {"fmu_period": fmu_period, "reference_period": reference,
            "relative_difference": abs(fmu_period / reference - 1.0),
            "crossings": len(roots),
            "V_drift": float(np.max(np.abs(v - v[0])) / abs(v[0]))}

"""``adaptive`` on the two-mass oscillator, a feedback loop with an exact solution.

``adaptive`` takes each step once whole and once in two halves and accepts it
when the two differ by at most ``atol + rtol |x|``: for a first-order coupling
that difference estimates the local error of the two halves, which it keeps.
Checked against the monolithic solution (a matrix exponential):

- every accepted step, started from orchestrate's own state, ends within the
  tolerance of the exact step from that state (the claim it makes);
- the global error falls as the square root of the tolerance (local error
  h^2 held at the tolerance, global error first order in h);
- on a motion that decays (stronger dampers, 20 s) it reaches the error of a
  fine ``jacobi`` run with fewer FMU steps, because its step grows as the
  motion dies out;
- on the lightly damped benchmark it does not: there ``jacobi`` needs about
  half the FMU steps for the same error (each adaptive step costs three
  Jacobi steps and the step hardly varies).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import expm

from orchestrate import simulate

from .two_mass_oscillator import MASS_1, MASS_2, analytic, oscillator_system, system_matrix

STATES = ["mass_1.x", "mass_1.v", "mass_2.x", "mass_2.v"]
#: stronger dampers than the benchmark's: the motion decays by about e^-9 in 20 s
DAMPED_1 = {**MASS_1, "d": 1.0}
DAMPED_2 = {**MASS_2, "d": 2.0, "d_k": 1.0}


def _run(path, stop: float, algorithm: str, h: float, masses=(MASS_1, MASS_2), **options):
    result = simulate(oscillator_system(path, *masses), stop_time=stop, step_size=h, algorithm=algorithm,
                      algorithm_options=options or None, variables=STATES, progress=False)
    assert result.status == "completed" and result.time[-1] == stop
    error = float(np.max(np.abs(result.values - analytic(result.time, *masses))))
    return result, error


def test_every_accepted_step_ends_within_the_tolerance_of_the_exact_step(c_fmu):
    rtol, atol = 1e-5, 1e-8
    result, _ = _run(c_fmu("oscillator_mass"), 5.0, "adaptive", 0.01, rtol=rtol, atol=atol)
    t, z = result.time, result.values
    steps = np.diff(t)
    assert steps.max() > 2 * steps.min()  # the step adapts
    a = system_matrix()
    worst = 0.0
    for k in range(len(t) - 1):
        exact = expm(a * steps[k]) @ z[k]
        scale = atol + rtol * np.maximum(np.abs(exact), np.abs(z[k + 1]))
        worst = max(worst, float(np.max(np.abs(z[k + 1] - exact) / scale)))
    print(f"adaptive rtol {rtol:g}, atol {atol:g}: {len(steps)} steps, worst local error "
          f"{worst:.3f} x tolerance")
    assert worst <= 1.1  # step doubling estimates the local error to first order


def test_the_global_error_falls_as_the_square_root_of_the_tolerance(c_fmu):
    path = c_fmu("oscillator_mass")
    errors = [_run(path, 5.0, "adaptive", 0.01, rtol=rtol, atol=rtol / 1000)[1]
              for rtol in (1e-3, 1e-4, 1e-5)]
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    print(f"adaptive max error {errors} for rtol 1e-3, 1e-4, 1e-5; ratios {ratios}")
    assert all(abs(r / math.sqrt(10) - 1) <= 0.1 for r in ratios), ratios


def test_on_a_decaying_motion_adaptive_needs_fewer_fmu_steps_than_jacobi_for_the_same_error(c_fmu):
    path, stop, masses = c_fmu("oscillator_mass"), 20.0, (DAMPED_1, DAMPED_2)
    adaptive, adaptive_error = _run(path, stop, "adaptive", 0.01, masses, rtol=0.0, atol=1e-6)
    _, coarse_error = _run(path, stop, "jacobi", 0.01, masses)
    # jacobi's error is first order in h: the step that gives adaptive's error, on a grid to 20 s
    h = stop / math.ceil(stop / (0.01 * adaptive_error / coarse_error))
    jacobi, jacobi_error = _run(path, stop, "jacobi", h, masses)
    print(f"decaying motion: adaptive error {adaptive_error:.3g} in {adaptive.info['fmu_steps']} FMU "
          f"steps; jacobi h = {h:.3g}: error {jacobi_error:.3g} in {jacobi.info['fmu_steps']} FMU steps")
    assert abs(jacobi_error / adaptive_error - 1) <= 0.1  # the same error
    assert jacobi.info["fmu_steps"] > 3 * adaptive.info["fmu_steps"]


def test_on_the_lightly_damped_benchmark_jacobi_is_cheaper_for_the_same_error(c_fmu):
    path = c_fmu("oscillator_mass")
    adaptive, adaptive_error = _run(path, 5.0, "adaptive", 0.01, rtol=1e-5, atol=1e-8)
    _, coarse_error = _run(path, 5.0, "jacobi", 0.01)
    h = 5.0 / math.ceil(5.0 / (0.01 * adaptive_error / coarse_error))
    jacobi, jacobi_error = _run(path, 5.0, "jacobi", h)
    print(f"benchmark: adaptive error {adaptive_error:.3g} in {adaptive.info['fmu_steps']} FMU steps; "
          f"jacobi h = {h:.3g}: error {jacobi_error:.3g} in {jacobi.info['fmu_steps']} FMU steps")
    assert abs(jacobi_error / adaptive_error - 1) <= 0.1
    assert jacobi.info["fmu_steps"] < adaptive.info["fmu_steps"]  # choose jacobi here

"""The analysis agrees with the FMUs simulated through the orchestrate master."""

from __future__ import annotations

import math

import pytest

from fmus import fmu_path
from fmus.runtime import quarter_car as qc
from orchestrate.course.analysis.agreement import (fit_sine, frequency_sweep, orbit_period_agreement,
                                            step_agreement, sweep_frequencies)
from orchestrate.course.analysis.predator_prey import analyze_predator_prey
from orchestrate.course.analysis.quarter_car import analyze_quarter_car


@pytest.fixture(scope="module", autouse=True)
def built_fmus():
    missing = [name for name in ("quarter_car", "road_profile", "predator_prey")
               if not fmu_path(name).exists()]
    assert not missing, f"FMUs not built ({', '.join(missing)}): run build_fmus.py"


def test_fit_sine_recovers_amplitude_and_phase():
    import numpy as np
    t = np.linspace(0, 2, 2001)
    y = 0.3 * np.sin(2 * math.pi * 3 * t + 0.7) + 0.05
    fitted = fit_sine(t, y, 2 * math.pi * 3)
    assert abs(fitted) == pytest.approx(0.3, rel=1e-12)
    assert np.angle(fitted) == pytest.approx(0.7, rel=1e-12)


def test_step_response_through_the_fmus_matches_to_1e_8():
    analyses = [analyze_quarter_car(name) for name in qc.PARAMETER_SETS]
    errors = step_agreement(analyses)
    for name, by_output in errors.items():
        for output, error in by_output.items():
            assert error < 1e-8, f"{name}.{output}: {error:.3g}"


def test_sine_sweep_matches_frequency_response():
    """Ten frequencies around both resonances: |G| and phase of y_R, y_A, a_A to 0.5 %."""
    a = analyze_quarter_car("passenger_car")
    frequencies = sweep_frequencies(a)
    assert len(frequencies) == 10
    for output, points in frequency_sweep(a, ("y_R", "y_A", "a_A"), frequencies).items():
        for point in points:
            assert abs(point.magnitude_error) < 5e-3, (output, point)
            assert abs(point.phase_error) < 5e-3, (output, point)   # rad


@pytest.mark.parametrize("set_name", ["report_text", "report_table"])
def test_orbit_period_of_the_fmu_matches_the_analysis(set_name):
    measured = orbit_period_agreement(set_name)
    assert measured["relative_difference"] < 1e-6
    assert measured["V_drift"] < 1e-8            # the FMU conserves the first integral
    small = analyze_predator_prey(set_name).small_oscillation_period
    assert measured["fmu_period"] > 1.05 * small   # (6, 2) is a large orbit

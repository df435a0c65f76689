"""Quarter-car analysis against closed-form references written out here by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fmus.runtime import quarter_car as qc
from orchestrate.course.analysis import AnalysisError, analyze_quarter_car
from orchestrate.course.analysis.quarter_car import frequency_response, road_step_response, step_response


def second_order(p):
    """Fixed body: m y'' + d y' + c y = c_R y_S with m = m_R, c = c_A + c_R."""
    m, c, d = p["m_R"], p["c_A"] + p["c_R"], p["d"]
    wn = math.sqrt(c / m)
    zeta = d / (2.0 * math.sqrt(c * m))
    return m, c, d, wn, zeta


FIXED_CASES = [("report", None), ("passenger_car", True), ("osp_quarter_truck", True)]
TWO_MASS_SETS = ["report_two_mass", "passenger_car", "osp_quarter_truck"]


@pytest.mark.parametrize("set_name, fixed", FIXED_CASES)
def test_fixed_body_matches_second_order_formulas(set_name, fixed):
    a = analyze_quarter_car(set_name, fixed_body=fixed)
    m, c, d, wn, zeta = second_order(a.parameters)
    assert a.system.nstates == 2
    assert [mode.natural_frequency for mode in a.modes] == pytest.approx([wn, wn], rel=1e-12)
    assert [mode.damping_ratio for mode in a.modes] == pytest.approx([zeta, zeta], rel=1e-12)
    disc = (d / m) ** 2 - 4 * c / m
    expected = np.sort_complex(np.roots([1.0, d / m, c / m]))
    assert np.allclose(np.sort_complex(a.poles), expected, rtol=1e-12)
    assert disc < 0 or all(p.imag == 0 for p in a.poles)
    tf = a.transfers["y_R"].transfer_function
    assert tf.num[0][0] == pytest.approx([a.parameters["c_R"] / m], rel=1e-12)
    assert tf.den[0][0] == pytest.approx([1.0, d / m, c / m], rel=1e-12)
    assert a.transfers["y_R"].dc_gain == pytest.approx(
        a.parameters["c_R"] / (a.parameters["c_A"] + a.parameters["c_R"]), rel=1e-12)


def test_fixed_body_body_outputs_are_identically_zero():
    a = analyze_quarter_car("report")
    assert a.transfers["y_A"].identically_zero and a.transfers["a_A"].identically_zero
    assert a.observability_rank("y_A") == 0
    assert a.controllability_rank == 2 and a.observability_rank("y_R") == 2


def test_report_errata_numbers():
    """333.3/(s^2 + 33.33 s + 366.7), poles -16.67 +/- 9.43i (SPEC section 4)."""
    a = analyze_quarter_car("report")
    tf = a.transfers["y_R"].transfer_function
    assert tf.num[0][0][0] == pytest.approx(20000 / 60)
    assert tf.den[0][0] == pytest.approx([1.0, 2000 / 60, 22000 / 60])
    assert round(tf.num[0][0][0], 1) == 333.3 and round(tf.den[0][0][2], 1) == 366.7
    upper = max(a.poles, key=lambda s: s.imag)
    assert round(upper.real, 2) == -16.67 and round(upper.imag, 2) == 9.43
    # Kalman matrices of the report: Q = [B AB] with det -(c_R/m)^2, O = I.
    assert np.linalg.det(a.controllability) == pytest.approx(-(20000 / 60) ** 2)
    assert np.allclose(a.observability["y_R"], np.eye(2))


@pytest.mark.parametrize("set_name", TWO_MASS_SETS)
def test_two_mass_polynomials_written_out_by_hand(set_name):
    a = analyze_quarter_car(set_name)
    p = a.parameters
    mA, mR, cA, cR, d = p["m_A"], p["m_R"], p["c_A"], p["c_R"], p["d"]
    k = mA * mR
    # det(s I - A) * m_A m_R = m_A m_R s^4 + d (m_A + m_R) s^3 + (c_A m_A + c_A m_R + c_R m_A) s^2
    #                          + d c_R s + c_A c_R
    den = [1.0, d * (mA + mR) / k, (cA * mA + cA * mR + cR * mA) / k, d * cR / k, cA * cR / k]
    num = {"y_R": [cR / mR, cR * d / k, cR * cA / k],
           "y_A": [cR * d / k, cR * cA / k],
           "a_A": [cR * d / k, cR * cA / k, 0.0, 0.0]}
    assert a.system.nstates == 4
    for out, expected in num.items():
        tf = a.transfers[out].transfer_function
        assert tf.den[0][0] == pytest.approx(den, rel=1e-9)
        assert tf.num[0][0] == pytest.approx(expected, rel=1e-9, abs=1e-9 * max(expected))
    assert np.allclose(np.sort_complex(a.poles), np.sort_complex(np.roots(den)), rtol=1e-9)
    assert a.transfers["y_R"].dc_gain == pytest.approx(1.0)
    assert a.transfers["y_A"].dc_gain == pytest.approx(1.0)
    assert a.transfers["a_A"].dc_gain == 0.0
    assert a.controllability_rank == 4
    assert all(a.observability_rank(out) == 4 for out in ("y_R", "y_A", "a_A"))
    assert a.asymptotically_stable


def test_step_response_matches_closed_form_underdamped():
    a = analyze_quarter_car("report")
    m, c, d, wn, zeta = second_order(a.parameters)
    gain = a.parameters["c_R"] / c
    t = np.linspace(0.0, 2.0, 2001)
    sigma, wd = zeta * wn, wn * math.sqrt(1 - zeta ** 2)
    expected = 0.1 * gain * (1 - np.exp(-sigma * t) * (np.cos(wd * t) + sigma / wd * np.sin(wd * t)))
    assert np.max(np.abs(step_response(a.system, t, 0.1)["y_R"] - expected)) < 1e-12
    # The report's road (0.1 m on [1, 4) s) is the difference of two such steps.
    tt = np.linspace(0.0, 8.0, 8001)
    pulse = road_step_response(a.system, tt, 0.1, 1.0, 4.0)["y_R"]
    unit = lambda tau: np.where(tau >= 0, 1 - np.exp(-sigma * tau) * (np.cos(wd * tau) + sigma / wd * np.sin(wd * tau)), 0.0)  # noqa: E731
    assert np.max(np.abs(pulse - 0.1 * gain * (unit(tt - 1.0) - unit(tt - 4.0)))) < 1e-12


def test_frequency_response_matches_hand_formula():
    a = analyze_quarter_car("report")
    m, c, d, wn, zeta = second_order(a.parameters)
    w = np.logspace(-1, 3, 50)
    expected = (a.parameters["c_R"] / m) / (-w ** 2 + 1j * w * d / m + c / m)
    assert np.allclose(frequency_response(a.system, "y_R", w), expected, rtol=1e-12)


def test_state_space_agrees_with_numerical_linearization():
    for name in qc.PARAMETER_SETS:
        assert analyze_quarter_car(name).linearization_error < 1e-9


positive = st.floats(min_value=1.0, max_value=1e6, allow_nan=False)
mass = st.floats(min_value=qc.MASS_RANGE[0], max_value=qc.MASS_RANGE[1], allow_nan=False)


@settings(max_examples=40, deadline=None)
@given(mA=mass, mR=mass, cA=positive, cR=positive, d=st.floats(0.0, 1e5))
def test_poles_are_roots_of_hand_polynomial_and_stable(mA, mR, cA, cR, d):
    a = analyze_quarter_car("passenger_car", {"m_A": mA, "m_R": mR, "c_A": cA, "c_R": cR, "d": d})
    k = mA * mR
    den = [1.0, d * (mA + mR) / k, (cA * mA + cA * mR + cR * mA) / k, d * cR / k, cA * cR / k]
    char = np.poly(a.system.A)
    assert np.allclose(char, den, rtol=1e-8, atol=1e-8 * max(abs(v) for v in den))
    if d > 1e-3:  # any positive damping gives an asymptotically stable car
        # Hurwitz test on the hand-written polynomial s^4 + a1 s^3 + a2 s^2 + a3 s + a4,
        # in exact rational arithmetic, unlike eigenvalues of an ill-conditioned A
        # (mass ratios up to 1e4).
        from fractions import Fraction

        fm_A, fm_R, fc_A, fc_R, fd = (Fraction(v) for v in (mA, mR, cA, cR, d))
        fk = fm_A * fm_R
        a1, a2 = fd * (fm_A + fm_R) / fk, (fc_A * fm_A + fc_A * fm_R + fc_R * fm_A) / fk
        a3, a4 = fd * fc_R / fk, fc_A * fc_R / fk
        assert min(a1, a2, a3, a4) > 0
        assert a1 * a2 - a3 > 0
        assert a3 * (a1 * a2 - a3) - a1**2 * a4 > 0
        # The computed poles agree up to the rounding of the eigenvalue problem.
        assert np.all(a.poles.real < 1e-12 * np.abs(a.poles).max())


@pytest.mark.parametrize("kwargs, message", [
    ({"set_name": "sports_car"}, "no parameter set 'sports_car'"),
    ({"overrides": {"m_R": -1.0}}, "m_R"),
    ({"overrides": {"d": float("nan")}}, "not finite"),
    ({"overrides": {"mass": 1.0}}, "no parameter 'mass'"),
])
def test_bad_input_raises_analysis_error(kwargs, message):
    with pytest.raises(AnalysisError, match=message):
        analyze_quarter_car(**kwargs)
    assert issubclass(AnalysisError, ValueError)

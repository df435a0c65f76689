"""quarter_car at the limits of its declared ranges: right there, refused beyond, and an
error naming the variable when a value stops being finite.

The reference is the closed-form solution of the linear equations for a road step
held from t = 0, x(t) = expm(M t) [x0; y_S], with SciPy's matrix exponential (Padé,
not the unit's Taylor series) evaluated at each time directly, not stepped.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import scipy.linalg
from fmpy.fmi2 import fmi2Error, fmi2OK

from fmus.runtime.quarter_car import DAMPING_MAX, MASS_RANGE, SPEC, STIFFNESS_MAX

ROAD = 0.1  # m, step height held from t = 0


def reference(p: dict, times: np.ndarray, y0: tuple[float, float, float, float]) -> np.ndarray:
    """[y_A, v_A, y_R, v_R] at ``times`` [s] from the equations of SPEC section 1, written anew."""
    m_A, m_R, c_A, c_R, d = (p[k] for k in ("m_A", "m_R", "c_A", "c_R", "d"))
    if p["fixed_body"]:   # m_R y_R'' = -c_A y_R - d y_R' + c_R (y_S - y_R)
        m = np.array([[0, 1, 0], [-(c_A + c_R) / m_R, -d / m_R, c_R / m_R], [0, 0, 0]])
        x0 = np.array([y0[2], y0[3], ROAD])
        states = np.array([scipy.linalg.expm(m * t) @ x0 for t in times])[:, :2]
        return np.column_stack([np.zeros_like(times), np.zeros_like(times), states])
    m = np.array([
        [0, 1, 0, 0, 0],
        [-c_A / m_A, -d / m_A, c_A / m_A, d / m_A, 0],
        [0, 0, 0, 1, 0],
        [c_A / m_R, d / m_R, -(c_A + c_R) / m_R, -d / m_R, c_R / m_R],
        [0, 0, 0, 0, 0],
    ])
    x0 = np.array([*y0, ROAD])
    return np.array([scipy.linalg.expm(m * t) @ x0 for t in times])[:, :4]


CORNERS = [dict(m_A=m_A, m_R=m_R, c_A=c_A, c_R=c_R, d=d)
           for m_A, m_R, c_A, c_R, d in itertools.product(
               MASS_RANGE, MASS_RANGE, (1.0, STIFFNESS_MAX), (1.0, STIFFNESS_MAX), (0.0, DAMPING_MAX))]


@pytest.mark.parametrize("h", [1e-3, 0.1])
@pytest.mark.parametrize("fixed_body", [True, False])
def test_the_exact_step_is_right_at_every_corner_of_the_declared_ranges(open_unit, fixed_body, h):
    n = 20
    times = h * np.arange(1, n + 1)
    worst = 0.0
    for corner in CORNERS:
        if fixed_body and corner["m_A"] != MASS_RANGE[0]:
            continue  # m_A is unused with a fixed body
        p = {**corner, "fixed_body": fixed_body}
        y0 = (0.0 if fixed_body else 0.05, 0.0 if fixed_body else -0.2, -0.03, 0.1)
        unit = open_unit("quarter_car")
        assert unit.initialize(**p, y_A0=y0[0], v_A0=y0[1], y_R0=y0[2], v_R0=y0[3]) == fmi2OK
        unit.set(y_S=ROAD)
        got = []
        for k in range(n):
            assert unit.step(k * h, h) == fmi2OK
            got.append([unit.real(v) for v in ("y_A", "v_A", "y_R", "v_R")])
        unit.free()
        expected = reference(p, times, y0)
        got = np.array(got)
        for j in range(4):  # each state against its own scale
            scale = max(np.max(np.abs(expected[:, j])), 1e-3)
            error = np.max(np.abs(got[:, j] - expected[:, j])) / scale
            worst = max(worst, error)
            assert error < 1e-6, (p, h, j, error)
    assert worst > 0.0  # the comparison compared numbers


@pytest.mark.parametrize("name, value, words", [
    ("m_R", 1e-12, ">= 1 kg"), ("m_R", 1e-30, ">= 1 kg"), ("m_A", 2e4, "<= 10000 kg"),
    ("c_R", 1e8, "<= 1e+07 N/m"), ("d", 1e6, "<= 100000 N.s/m"),
    ("y_A0", 1e308, "<= 1000 m"), ("v_R0", -1e5, ">= -10000 m/s"),
])
def test_values_beyond_the_declared_ranges_are_refused_naming_the_range(open_unit, name, value,
                                                                        words):
    unit = open_unit("quarter_car")
    assert unit.initialize(fixed_body=False, **{name: value}) == fmi2Error
    assert any(name in m and words in m for m in unit.messages_with("error")), unit.messages
    assert unit.step(0.0, 1e-3) == fmi2Error
    variable = SPEC.variable(name)
    md = {v.name: v for v in unit.description.modelVariables}[name]
    assert float(md.max) == variable.maximum  # the model description declares the range
    assert md.min is None if variable.exclusive_minimum else float(md.min) == variable.minimum


def test_a_value_that_stops_being_finite_is_an_error_naming_it(open_unit):
    unit = open_unit("quarter_car")
    assert unit.initialize() == fmi2OK
    assert unit.step(0.0, 1e-3) == fmi2OK
    before = unit.outputs()
    unit.set(y_S=1e305)        # c_R y_S = 2e309: the tyre force overflows
    assert unit.step(1e-3, 1e-3) == fmi2Error
    errors = unit.messages_with("error")
    assert any("F_tyre = inf" in m and "t = 0.002" in m for m in errors), errors
    unit.set(y_S=0.1)
    assert unit.outputs()["y_R"] == before["y_R"]   # the state is kept
    assert unit.step(1e-3, 1e-3) == fmi2OK          # and the instance usable

"""Checks of the independent references of :mod:`tests.helpers.analytic` themselves."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from tests.helpers.analytic import REPORT_SYSTEM, REPORT_TEXT, lv_first_integral, lv_period, lv_reference

# -- checks of the references themselves -------------------------------------------------

def test_closed_form_step_response_solves_the_ode():
    """The closed form agrees with solve_ivp of m y'' + d y' + c y = k u to 1e-10 m."""
    sys_ = REPORT_SYSTEM
    t = np.linspace(0.0, 3.0, 301)
    sol = solve_ivp(lambda _t, x: [x[1], (sys_.k * 1.0 - sys_.d * x[1] - sys_.c * x[0]) / sys_.m],
                    (0.0, 3.0), [0.0, 0.0], method="DOP853", rtol=1e-12, atol=1e-15, t_eval=t)
    y, v = sys_.unit_step(t)
    assert np.max(np.abs(sol.y[0] - y)) < 1e-10
    assert np.max(np.abs(sol.y[1] - v)) < 1e-9
    # report values: poles -16.67 +/- 9.43 i, static gain 20000/22000
    assert sys_.sigma == pytest.approx(16.6667, abs=1e-4)
    assert sys_.omega_d == pytest.approx(9.4281, abs=1e-4)
    assert sys_.gain == pytest.approx(10.0 / 11.0, rel=1e-15)


def test_first_integral_is_conserved_by_the_reference():
    p = REPORT_TEXT
    ref = lv_reference(p, (6.0, 2.0), [(0.0, 10.0, 0.0)])
    x = ref(np.linspace(0.0, 10.0, 200))
    v = lv_first_integral(x[:, 0], x[:, 1], p)
    assert np.ptp(v) < 1e-10 * abs(v[0])
    assert ref.extinct == [-1.0, -1.0]


def test_period_reference_is_consistent():
    """The orbit returns to its start after one period (and the linear period is below it)."""
    p = REPORT_TEXT
    period = lv_period(p, (6.0, 2.0))
    x = lv_reference(p, (6.0, 2.0), [(0.0, period + 1e-9, 0.0)])(period)[0]
    assert x == pytest.approx([6.0, 2.0], abs=1e-8)
    assert period > 2.0 * math.pi / math.sqrt((p["a1"] - p["c1"]) * p["c2"])

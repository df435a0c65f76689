"""The analysis reports' sentences and numbers against references computed here.

Predator-prey: the equations typed in again (``lv_rhs``), their equilibrium with
fishing by fsolve and their orbit by solve_ivp.  Quarter car: the fixed-body DC gain
c_R/(c_A + c_R) by hand.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve

from orchestrate.course.analysis import analyze_predator_prey, analyze_quarter_car
from orchestrate.course.analysis import formatting as fmt
from orchestrate.course.analysis import predator_prey_report, quarter_car_report
from tests.helpers.analytic import lv_rhs
from tests.helpers.cli import run_analyze


def _markdown_pp(set_name: str, fishing: float = 0.0) -> tuple[dict, str]:
    a = analyze_predator_prey(set_name, fishing=fishing)
    data = predator_prey_report.build(a)
    return data, predator_prey_report.markdown(a, data)


@pytest.mark.parametrize("set_name", ["report_text", "report_table"])
def test_fishing_report_prints_the_period_of_the_shifted_focus(set_name):
    a = analyze_predator_prey(set_name)
    p, u = a.parameters, 1.0
    f = lv_rhs(p, u)
    x1, x2 = fsolve(lambda x: f(0.0, x), [p["c2"] / p["b2"], (p["a1"] - p["c1"]) / p["b1"]],
                    xtol=1e-12)
    jacobian = np.array([[p["a1"] - p["c1"] - p["b1"] * x2, -p["b1"] * x1],
                         [p["b2"] * x2, p["b2"] * x1 - p["c2"]]])
    omega = float(np.max(np.abs(np.linalg.eigvals(jacobian).imag)))
    unforced = 2 * math.pi / math.sqrt((p["a1"] - p["c1"]) * p["c2"])
    _, text = _markdown_pp(set_name, fishing=u)
    assert f"2π/|Im λ| = {fmt.number(2 * math.pi / omega, 6)} months" in text
    assert f"|Im λ| = {fmt.number(omega, 5)} 1/month" in text
    assert f"2π/|Im λ| = {fmt.number(unforced, 6)}" not in text  # not the unforced one
    assert f"Without fishing: 2π/sqrt((a1 - c1) c2) = {fmt.number(unforced, 6)} months" in text


@pytest.mark.parametrize("u", [0.0, 1.0])
def test_period_with_a_carrying_capacity_is_the_focus_period_not_the_formula(u):
    a = analyze_predator_prey("report_text", {"K": 10.0}, fishing=u)
    p = a.parameters
    x1 = p["c2"] / p["b2"]
    x2 = (p["a1"] * (1 - x1 / p["K"]) - p["c1"]) / p["b1"]
    jacobian = np.array([[p["a1"] * (1 - 2 * x1 / p["K"]) - p["c1"] - p["b1"] * x2, -p["b1"] * x1],
                         [p["b2"] * x2, p["b2"] * x1 - p["c2"]]])
    lam = np.linalg.eigvals(jacobian)
    period = 2 * math.pi / float(np.max(np.abs(lam.imag)))
    text = predator_prey_report.markdown(a, predator_prey_report.build(a))
    assert f"2π/|Im λ| = {fmt.number(period, 6)} months" in text
    assert "sqrt((a1 - c1) c2) =" not in text  # that formula holds only without K
    if u > 0:  # the shifted point, from the equations with K typed in here
        def f(x):
            return [p["a1"] * x[0] * (1 - x[0] / p["K"]) - p["b1"] * x[0] * x[1] - p["c1"] * x[0]
                    - p["v1"] * u, p["b2"] * x[0] * x[1] - p["c2"] * x[1] - p["v2"] * u]
        y1, y2 = fsolve(f, [x1, x2], xtol=1e-12)
        shifted = np.array([[p["a1"] * (1 - 2 * y1 / p["K"]) - p["c1"] - p["b1"] * y2, -p["b1"] * y1],
                            [p["b2"] * y2, p["b2"] * y1 - p["c2"]]])
        growth = float(np.linalg.eigvals(shifted).real.max())
        assert f"their amplitude {'grows' if growth > 0 else 'decays'}" in text
        assert growth < 0 and "the center becomes" not in text
        assert f"{fmt.number(np.trace(shifted))} 1/month" in text and ": a stable focus." in text


def test_unforced_report_prints_the_centre_period():
    p = analyze_predator_prey("report_text").parameters
    period = 2 * math.pi / math.sqrt((p["a1"] - p["c1"]) * p["c2"])
    _, text = _markdown_pp("report_text")
    assert f"about the coexistence point: 2π/|Im λ| = {fmt.number(period, 6)} months" in text


@pytest.mark.parametrize("set_name", ["report_text", "report_table"])
def test_orbit_ranges_match_an_independent_orbit(set_name, capsys):
    status, out, _ = run_analyze(["predator_prey", "--set", set_name, "--format", "json", "--no-figures"],
                         capsys)
    assert status == 0
    ranges = json.loads(out)["orbit_ranges"]
    p = analyze_predator_prey(set_name).parameters
    x0 = (p["x1_0"], p["x2_0"])
    # a little more than one revolution of the (slower than linear) large orbit
    t_end = 1.5 * 2 * math.pi / math.sqrt((p["a1"] - p["c1"]) * p["c2"])
    sol = solve_ivp(lv_rhs(p, 0.0), (0.0, t_end), x0, method="DOP853", rtol=1e-12,
                    atol=1e-13, dense_output=True)
    x = sol.sol(np.linspace(0.0, t_end, 400_001))
    for i, name in enumerate(("x1", "x2")):
        assert ranges[name] == pytest.approx([x[i].min(), x[i].max()], rel=1e-7), name
    _, text = _markdown_pp(set_name)
    assert (f"prey x1 ranges from {fmt.number(ranges['x1'][0], 6)} to "
            f"{fmt.number(ranges['x1'][1], 6)} thousand") in text


def test_fixed_body_text_follows_the_dc_gain():
    p = analyze_quarter_car("report").parameters
    offset = p["c_A"] / (p["c_A"] + p["c_R"])
    report = quarter_car_report.markdown(analyze_quarter_car("report"),
                                         quarter_car_report.build(analyze_quarter_car("report")))
    assert f"settles {fmt.number(offset)} of the road step below the road" in report
    soft = analyze_quarter_car("report", {"c_A": 1e-3})
    text = quarter_car_report.markdown(soft, quarter_car_report.build(soft))
    assert "c_R/(c_A + c_R) = 1:" in text
    assert "below the road" not in text and "settles on the road" in text

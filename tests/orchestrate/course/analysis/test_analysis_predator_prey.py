"""Predator-prey analysis against formulas written out here and independent integrations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from orchestrate.course.analysis import AnalysisError, analyze_predator_prey
from orchestrate.course.analysis.orbits import orbit_period, small_orbit_periods
from orchestrate.course.analysis.predator_prey import linearization
from orchestrate.course.analysis.stability import classify
from tests.helpers.analytic import lv_rhs

SETS = ["report_text", "report_table"]


@pytest.mark.parametrize("set_name", SETS)
def test_unforced_equilibria_and_their_type(set_name):
    a = analyze_predator_prey(set_name)
    p = a.parameters
    co, ex = a.equilibrium("coexistence"), a.equilibrium("extinction")
    assert co.point == pytest.approx([p["c2"] / p["b2"], (p["a1"] - p["c1"]) / p["b1"]], rel=1e-12)
    assert ex.point == pytest.approx([0.0, 0.0], abs=1e-14)
    x1, x2 = co.point
    hand = np.array([[0.0, -p["b1"] * x1], [p["b2"] * x2, 0.0]])
    assert np.allclose(co.jacobian, hand, atol=1e-9)
    omega = math.sqrt((p["a1"] - p["c1"]) * p["c2"])
    assert sorted(co.eigenvalues.imag) == pytest.approx([-omega, omega], rel=1e-9)
    assert np.allclose(co.eigenvalues.real, 0.0, atol=1e-9)
    assert co.classification == "center"
    assert sorted(ex.eigenvalues.real) == pytest.approx([-p["c2"], p["a1"] - p["c1"]], rel=1e-12)
    assert ex.classification == "saddle"
    assert a.small_oscillation_period == pytest.approx(2 * math.pi / omega, rel=1e-9)


def test_report_sets_differ_as_the_errata_say():
    text, table = analyze_predator_prey("report_text"), analyze_predator_prey("report_table")
    assert text.equilibrium("coexistence").point == pytest.approx([3.0, 1.4])
    assert table.equilibrium("coexistence").point == pytest.approx([3.0, 5.0])
    lam = text.equilibrium("coexistence").eigenvalues
    assert (lam ** 2).real == pytest.approx([-4.2, -4.2])      # lambda^2 = -(a1 - c1) c2
    assert text.equilibrium("coexistence").jacobian[0, 1] == pytest.approx(-3.0)  # J12 = -b1 x1
    assert text.equilibrium("extinction").eigenvalues.real.max() == pytest.approx(1.4)


@pytest.mark.parametrize("set_name", SETS)
@pytest.mark.parametrize("u", [0.5, 1.0, 3.0])
def test_fishing_turns_the_center_into_an_unstable_focus(set_name, u):
    a = analyze_predator_prey(set_name, fishing=u)
    p = a.parameters
    co = a.equilibrium("coexistence")
    assert np.allclose(lv_rhs(p, u)(0, co.point), 0.0, atol=1e-12)
    x1, x2 = co.point
    assert co.trace == pytest.approx(p["v1"] * u / x1 + p["v2"] * u / x2, rel=1e-6)
    assert co.determinant > 0 and co.trace > 0
    assert co.classification == "unstable focus"
    ex = a.equilibrium("extinction")   # moved out of the physical quadrant
    assert not ex.physical and ex.point[1] < 0


@pytest.mark.parametrize("set_name", SETS)
def test_first_integral_is_conserved_along_an_independent_orbit(set_name):
    a = analyze_predator_prey(set_name)
    sol = solve_ivp(lv_rhs(a.parameters, 0.0), (0, 20), a.initial_state, method="LSODA",
                    rtol=1e-11, atol=1e-12, dense_output=True)
    v = [a.first_integral(*sol.sol(t)) for t in np.linspace(0, 20, 200)]
    assert np.ptp(v) < 1e-7 * abs(v[0])


@pytest.mark.parametrize("set_name", SETS)
def test_large_orbit_period_by_an_independent_section(set_name):
    """Period from x0 = (6, 2): section x1 = x1* downwards, other integrator (LSODA)."""
    a = analyze_predator_prey(set_name)
    p = a.parameters
    x1s = p["c2"] / p["b2"]
    event = lambda _t, x: x[0] - x1s  # noqa: E731
    event.direction = -1
    sol = solve_ivp(lv_rhs(p, 0.0), (0, 20), a.initial_state, method="LSODA", rtol=1e-12,
                    atol=1e-12, events=event)
    independent = float(np.mean(np.diff(sol.t_events[0])))
    period = orbit_period(p, a.initial_state)
    assert period == pytest.approx(independent, rel=1e-7)
    assert period > 1.05 * a.small_oscillation_period  # the (6, 2) orbit is not small


@pytest.mark.parametrize("set_name", SETS)
def test_small_orbits_approach_the_linear_period(set_name):
    a = analyze_predator_prey(set_name)
    p = a.parameters
    linear = 2 * math.pi / math.sqrt((p["a1"] - p["c1"]) * p["c2"])
    periods = [T for _, T in small_orbit_periods(p, [0.2, 0.05, 0.01, 0.001])]
    excess = [T / linear - 1 for T in periods]
    assert all(e > 0 for e in excess) and excess == sorted(excess, reverse=True)
    assert excess[-1] < 1e-6
    # the excess shrinks like the square of the amplitude
    assert excess[2] / excess[3] == pytest.approx(100, rel=0.05)


def test_linearization_requires_an_equilibrium():
    a = analyze_predator_prey("report_text")
    with pytest.raises(AnalysisError, match="not an equilibrium"):
        linearization(a.parameters, np.array([6.0, 2.0]))
    lin = linearization(a.parameters, a.equilibrium("coexistence").point)
    assert lin.B[:, 0] == pytest.approx([-0.01, -0.02])   # -v1, -v2


@pytest.mark.parametrize("eigenvalues, expected", [
    ([1.0, -2.0], "saddle"), ([2j, -2j], "center"), ([-1 + 2j, -1 - 2j], "stable focus"),
    ([0.1 + 1j, 0.1 - 1j], "unstable focus"), ([-1.0, -3.0], "stable node"),
    ([1.0, 3.0], "unstable node"), ([0.0, -1.0], "degenerate"),
])
def test_classification(eigenvalues, expected):
    assert classify(np.array(eigenvalues, dtype=complex)) == expected


def test_bad_input():
    with pytest.raises(AnalysisError, match="no parameter set"):
        analyze_predator_prey("report_figure")
    with pytest.raises(AnalysisError, match="c2"):
        analyze_predator_prey(overrides={"c2": -1})
    with pytest.raises(AnalysisError, match="fishing effort"):
        analyze_predator_prey(fishing=-1.0)

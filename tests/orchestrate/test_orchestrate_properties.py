"""Property-based tests (hypothesis) on system structures and parameter values.

* Random connection lists between the four units (and unknown instances and
  variables): ``System.validate()`` never raises and reports a connection exactly
  when the rules below, written here from the FMUs' model descriptions, say it is wrong.
* Random physical parameters of the quarter car: the run completes and equals the
  exact discrete solution x_(n+1) = Phi x_n + Gamma u_n computed here with
  scipy.linalg.expm of the augmented matrix [[A h, B h], [0, 0]].
* Random non-positive masses and stiffnesses are refused at initialization.
"""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from scipy.linalg import expm

from fmus import UNITS, fmu_path
from orchestrate import FMUError, System, simulate
from tests.helpers.analytic import quarter_car_matrices

FEW = settings(max_examples=25, deadline=None, derandomize=True,
               suppress_health_check=[HealthCheck.too_slow])


def _variables(unit: str) -> dict[str, tuple[str, str, str | None]]:
    """name -> (causality, type, unit), read with fmpy from the built FMU."""
    md = read_model_description(str(fmu_path(unit)))
    return {v.name: (v.causality, v.type, v.unit) for v in md.modelVariables}


TABLES = {unit: _variables(unit) for unit in UNITS}
REFS = sorted({f"{u}.{name}" for u, table in TABLES.items() for name in table}
              | {f"{u}.no_such_variable" for u in UNITS} | {"ghost.y", "ghost.u"})
#: The connections the study uses (valid when both instances are present).
GOOD = [("road_profile.y_S", "quarter_car.y_S"), ("road_profile.dy_S", "quarter_car.dy_S"),
        ("fishing_input.u", "predator_prey.u"), ("quarter_car.y_R", "quarter_car.y_S"),
        ("quarter_car.v_R", "quarter_car.dy_S")]


def expected_invalid(connections: list[tuple[str, str]], present: set[str]) -> set[str]:
    """The connections ("source -> sink") that break a rule, in the order they are made."""
    bad, fed = set(), set()
    for source, sink in connections:
        ends = []
        for ref in (source, sink):
            instance, _, name = ref.partition(".")
            if instance in present and name in TABLES[instance]:
                ends.append(TABLES[instance][name])
        ok = len(ends) == 2
        if ok:
            (c_src, t_src, u_src), (c_dst, t_dst, u_dst) = ends
            ok = (c_src == "output" and c_dst == "input" and t_src == t_dst
                  and (u_src == u_dst or not u_src or not u_dst))
        if not ok or sink in fed:
            bad.add(f"{source} -> {sink}")
        fed.add(sink)
    return bad


connection = st.one_of(st.sampled_from(GOOD), st.tuples(st.sampled_from(REFS), st.sampled_from(REFS)))


@FEW
@given(present=st.sets(st.sampled_from(UNITS)), connections=st.lists(connection, max_size=6))
def test_validate_reports_exactly_the_broken_connections(fmu_paths, present, connections):
    system = System()
    for unit in UNITS:  # declaration order does not matter to the rules
        if unit in present:
            system.add(unit, fmu_path(unit))
    for source, sink in connections:
        system.connect(source, sink)
    problems = system.validate()
    expected = expected_invalid(connections, present)
    event("valid" if not expected and present else "invalid")
    assert {p.where for p in problems if " -> " in p.where} == expected
    assert bool(problems) == bool(expected or not present)
    assert all(p.message for p in problems)


@FEW
@given(connections=st.lists(st.sampled_from(GOOD[:3]), min_size=1, max_size=3, unique=True))
def test_the_study_connections_are_valid_in_any_order(fmu_paths, connections):
    system = System()
    for unit in reversed(UNITS):
        system.add(unit, fmu_path(unit))
    for source, sink in connections:
        system.connect(source, sink)
    assert system.validate() == []


# -- quarter-car parameters ------------------------------------------------------------------

H = 1e-3
STEPS = 600

car_parameters = st.fixed_dictionaries({
    "m_A": st.floats(100.0, 600.0), "m_R": st.floats(20.0, 100.0),
    "c_A": st.floats(5e3, 5e4), "c_R": st.floats(5e4, 3e5), "d": st.floats(100.0, 5000.0),
    "fixed_body": st.booleans(),
})


def exact_discrete(p: dict, amplitude: float, n_on: int, n_off: int) -> np.ndarray:
    """States at t_n = n h under a road held over each step at its value at t_n."""
    a, b = quarter_car_matrices(**p)
    n = len(b)
    augmented = np.zeros((n + 1, n + 1))
    augmented[:n, :n], augmented[:n, n] = a * H, b * H
    e = expm(augmented)
    phi, gamma = e[:n, :n], e[:n, n]
    u = np.where((np.arange(STEPS + 1) >= n_on) & (np.arange(STEPS + 1) < n_off), amplitude, 0.0)
    x = np.zeros((STEPS + 1, n))
    for k in range(STEPS):
        x[k + 1] = phi @ x[k] + gamma * u[k]
    return x


@FEW
@given(p=car_parameters, amplitude=st.floats(0.01, 0.2) | st.floats(-0.2, -0.01),
       n_on=st.integers(1, 200), width=st.integers(1, 300))
def test_random_quarter_cars_match_the_exact_discrete_solution(fmu_paths, p, amplitude, n_on, width):
    n_off = n_on + width
    system = System()
    system.add("road_profile", fmu_path("road_profile"), parameters={
        "kind": "step", "amplitude": amplitude, "t_start": n_on * H, "t_end": n_off * H})
    system.add("quarter_car", fmu_path("quarter_car"), parameters=p)
    system.connect("road_profile.y_S", "quarter_car.y_S")
    system.connect("road_profile.dy_S", "quarter_car.dy_S")
    names = ["y_R", "v_R"] if p["fixed_body"] else ["y_A", "v_A", "y_R", "v_R"]
    result = simulate(system, stop_time=STEPS * H, step_size=H, variables=[f"quarter_car.{v}" for v in names])
    assert result.status == "completed" and len(result.time) == STEPS + 1
    x = exact_discrete(p, amplitude, n_on, n_off)
    for i, name in enumerate(names):
        scale = np.max(np.abs(x[:, i]))
        assert scale > 0
        np.testing.assert_allclose(result[f"quarter_car.{name}"], x[:, i], rtol=0, atol=1e-9 * scale)


@settings(max_examples=10, deadline=None, derandomize=True)
@given(name=st.sampled_from(["m_R", "c_A", "c_R"]), value=st.floats(-1e5, 0.0))
def test_non_positive_masses_and_stiffnesses_are_refused(fmu_paths, name, value):
    system = System()
    system.add("quarter_car", fmu_path("quarter_car"), parameter_set="report", parameters={name: value})
    with pytest.raises(FMUError) as caught:
        simulate(system, stop_time=0.01, step_size=H)
    assert caught.value.call == "fmi2ExitInitializationMode"
    assert any(name in m.message for m in caught.value.messages)

"""Master algorithms: Jacobi vs Gauss-Seidel, convergence in h, breakpoints, adaptive, the
time grid and initialization, each against a reference derived here.

The quarter car integrates every communication step exactly (its input held over the
step), so any error of a run is coupling error: when the master samples the road.
Predator-prey integrates to rtol 1e-11 inside the FMU; its input u is piecewise
constant, so again the only error is when the master lets u change.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fmus import fmu_path
from orchestrate import OrchestrateError, System, simulate
from tests.helpers.analytic import REPORT_CAR, REPORT_SYSTEM, REPORT_TEXT, lv_reference
from tests.helpers.systems import car_system, step_road

CAR = ["quarter_car.y_R", "quarter_car.v_R", "quarter_car.y_S"]


def fishing_system(fishing: dict, x0: tuple[float, float] = (6.0, 2.0)) -> System:
    system = System()
    system.add("fishing_input", fmu_path("fishing_input"), parameters=fishing)
    system.add("predator_prey", fmu_path("predator_prey"),
               parameters={"x1_0": x0[0], "x2_0": x0[1]}, parameter_set="report_text")
    system.connect("fishing_input.u", "predator_prey.u")
    return system


def max_error(result, t_on: float, t_off: float, amplitude: float = 0.1) -> float:
    y, _ = REPORT_SYSTEM.pulse(result.time, amplitude, t_on, t_off)
    return float(np.max(np.abs(result["quarter_car.y_R"] - y)))


# -- Jacobi and Gauss-Seidel -------------------------------------------------------------

def test_jacobi_and_gauss_seidel_are_bit_identical_under_constant_fishing(fmu_paths):
    """u is constant: the order of stepping cannot matter, to the last bit."""
    runs = {name: simulate(fishing_system({"kind": "constant", "value": 1.0}), stop_time=12.0, step_size=0.01,
                           algorithm=name)
            for name in ("jacobi", "gauss_seidel", "breakpoints")}
    jacobi = runs["jacobi"]
    assert len(jacobi.time) == 1201 and len(jacobi.columns) >= 8
    for name in ("gauss_seidel", "breakpoints"):
        assert runs[name].columns == jacobi.columns
        np.testing.assert_array_equal(runs[name].time, jacobi.time)
        np.testing.assert_array_equal(runs[name].values, jacobi.values)
    ref = lv_reference(REPORT_TEXT, (6.0, 2.0), [(0.0, 12.0, 1.0)])(jacobi.time)
    assert np.max(np.abs(jacobi["predator_prey.x1"] - ref[:, 0])) < 1e-7


@pytest.mark.parametrize("t_on, t_off", [(1.0, 4.0), (1.0005, 4.0005)], ids=["on_grid", "off_grid"])
def test_gauss_seidel_is_jacobi_one_step_ahead(fmu_paths, t_on, t_off):
    """GS feeds the car the road's newest value (end of the step), Jacobi the value at the
    step's start: the car of GS at t_n is the car of Jacobi at t_(n+1)."""
    h = 1e-3
    runs = {name: simulate(car_system(step_road(t_on, t_off)), stop_time=6.0, step_size=h, algorithm=name, variables=CAR)
            for name in ("jacobi", "gauss_seidel")}
    jac, gs = runs["jacobi"], runs["gauss_seidel"]
    np.testing.assert_array_equal(jac.time, gs.time)
    for column in ("quarter_car.y_R", "quarter_car.v_R"):
        # equal to rounding (the step h = t_(n+1) - t_n varies in its last bits)
        np.testing.assert_allclose(gs[column][:-1], jac[column][1:], rtol=1e-12, atol=1e-15)
    # after each step both hold the same input (the road at the step's end) for the next
    np.testing.assert_array_equal(gs["quarter_car.y_S"], jac["quarter_car.y_S"])
    # and they are not equal unshifted: the test can tell the two schemes apart
    assert np.max(np.abs(gs["quarter_car.y_R"] - jac["quarter_car.y_R"])) > 1e-4
    if t_on == 1.0:  # jumps on the grid: Jacobi is exact, GS is exact one step early
        assert max_error(jac, t_on, t_off) < 1e-12
        assert max_error(gs, t_on - h, t_off - h) < 1e-12


def test_fixed_step_converges_at_first_order_when_jumps_are_off_grid(fmu_paths, capsys):
    """Road jumps half-way between grid points (1 + h/2, 4 + h/2; 1.0005 s for h = 1 ms):
    Jacobi applies each jump h/2 late, GS h/2 early, so both errors are
    (h/2) * 0.1 * max|y'| of the unit step response to first order, and halve with h."""
    rate = 0.1 * REPORT_SYSTEM.max_step_rate()
    errors = {"jacobi": [], "gauss_seidel": []}
    steps = (1e-3, 5e-4, 2.5e-4)
    for h in steps:
        t_on, t_off = 1.0 + h / 2, 4.0 + h / 2
        for name in errors:
            result = simulate(car_system(step_road(t_on, t_off)), stop_time=5.0, step_size=h, algorithm=name,
                              variables=["quarter_car.y_R"])
            errors[name].append(max_error(result, t_on, t_off))
    with capsys.disabled():
        print("\n  first-order convergence, road jumps half-way between grid points:")
        for name, e in errors.items():
            print(f"    {name:13s} " + "  ".join(f"h={h:g}: {x:.3e}" for h, x in zip(steps, e)))
    for name, e in errors.items():
        for h, x in zip(steps, e):
            assert x == pytest.approx(h / 2 * rate, rel=0.05), (name, h)
        assert 1.9 < e[0] / e[1] < 2.1 and 1.9 < e[1] / e[2] < 2.1, (name, e)


def test_breakpoints_land_exactly_on_off_grid_jumps(fmu_paths):
    h = 1e-3
    t_on, t_off = 1.0005, 4.0005
    result = simulate(car_system(step_road(t_on, t_off)), stop_time=6.0, step_size=h, algorithm="breakpoints",
                      variables=CAR)
    assert max_error(result, t_on, t_off) < 1e-12
    t = result.time
    assert t_on in t and t_off in t
    extra = (t == t_on) | (t == t_off)
    n = np.arange(6001)
    np.testing.assert_array_equal(t[~extra], n * h)  # the grid goes on undisturbed
    y_s = np.where((t >= t_on) & (t < t_off), 0.1, 0.0)
    np.testing.assert_array_equal(result["quarter_car.y_S"], y_s)
    jacobi = simulate(car_system(step_road(t_on, t_off)), stop_time=6.0, step_size=h, variables=CAR)
    assert max_error(jacobi, t_on, t_off) > 1e6 * max_error(result, t_on, t_off)


# -- adaptive ----------------------------------------------------------------------------

#: Periodic fishing whose switching times (0.37 + 2.9 k, 0.37 + 2.9 k + 1.189) lie on no
#: binary grid: fixed steps never land on them.
PERIODIC = {"kind": "periodic", "value": 1.0, "t_start": 0.37, "period": 2.9, "duty": 0.41}
HORIZON = 24.0  # months


def periodic_schedule() -> list[tuple[float, float, float]]:
    """(t_a, t_b, u) pieces of PERIODIC on [0, HORIZON], computed here."""
    times = {0.0, HORIZON}
    k = 0
    while PERIODIC["t_start"] + k * PERIODIC["period"] < HORIZON:
        start = PERIODIC["t_start"] + k * PERIODIC["period"]
        times |= {start, start + PERIODIC["duty"] * PERIODIC["period"]}
        k += 1
    times = sorted(t for t in times if t <= HORIZON)
    pieces = []
    for a, b in zip(times[:-1], times[1:]):
        phase = ((a + b) / 2 - PERIODIC["t_start"]) % PERIODIC["period"]
        on = (a + b) / 2 > PERIODIC["t_start"] and phase < PERIODIC["duty"] * PERIODIC["period"]
        pieces.append((a, b, PERIODIC["value"] if on else 0.0))
    return pieces


def test_adaptive_meets_its_tolerance_with_fewer_fmu_steps_than_fixed_step(fmu_paths, capsys):
    """From (6, 2) for 24 months under periodic fishing: the error of x1, x2 against
    solve_ivp of the same piecewise-constant input, adaptive vs fixed-step Jacobi."""
    schedule = periodic_schedule()
    ref = lv_reference(REPORT_TEXT, (6.0, 2.0), schedule)
    switches = [a for a, _, _ in schedule[1:]]
    variables = ["predator_prey.x1", "predator_prey.x2"]
    rtol, atol = 1e-6, 1e-8

    def error(result) -> tuple[float, float]:
        x = np.column_stack([result[v] for v in variables])
        x_ref = ref(result.time)
        err = np.abs(x - x_ref)
        return float(err.max()), float((err / (atol + rtol * np.abs(x_ref))).max())

    adaptive = simulate(fishing_system(PERIODIC), stop_time=HORIZON, step_size=0.01, algorithm="adaptive",
                        variables=variables, algorithm_options={"rtol": rtol, "atol": atol})
    e_adaptive, scaled = error(adaptive)
    n_adaptive = adaptive.info["fmu_steps"]
    assert adaptive.status == "completed" and adaptive.time[-1] == HORIZON
    assert scaled <= 1.0, "the adaptive master misses its own tolerance"
    for b in switches:  # it lands on every switching time
        assert np.min(np.abs(adaptive.time - b)) < 1e-12 * b, b

    fixed = []  # (h, error, fmu steps)
    reached = None
    h = 0.1
    while True:
        result = simulate(fishing_system(PERIODIC), stop_time=HORIZON, step_size=h, variables=variables)
        e, _ = error(result)
        fixed.append((h, e, result.info["fmu_steps"]))
        if e <= e_adaptive:
            reached = fixed[-1]
            break
        if result.info["fmu_steps"] >= 50 * n_adaptive:
            break
        h /= 2
    # first order in h: the step that would reach the adaptive error, and its FMU steps
    h_min, e_min, _ = min(fixed, key=lambda r: r[1])
    h_needed = h_min * e_adaptive / e_min
    steps_needed = 2 * math.ceil(HORIZON / h_needed)
    with capsys.disabled():
        print(f"\n  adaptive (rtol {rtol:g}, atol {atol:g}): max error {e_adaptive:.2e} "
              f"with {n_adaptive} FMU steps ({adaptive.info['rejected_steps']} rejected, "
              f"{len(adaptive.time) - 1} communication steps)")
        for h_, e_, n_ in fixed:
            print(f"  fixed-step jacobi h = {h_:.6g}: max error {e_:.2e} with {n_} FMU steps")
        if reached:
            print(f"  fixed step reaching the adaptive error: h = {reached[0]:g}, {reached[2]} FMU steps")
        else:
            print(f"  no fixed step up to {fixed[-1][2]} FMU steps reaches {e_adaptive:.2e}; "
                  f"first order extrapolation: h ~ {h_needed:.1e}, ~{steps_needed:.1e} FMU steps")
    assert n_adaptive < 1000
    if reached is not None:
        assert reached[2] > n_adaptive
    # every fixed run, even with ~50x the adaptive's FMU steps, is far less accurate
    assert all(e > 1e3 * e_adaptive for _, e, _ in fixed)
    assert fixed[-1][2] >= 50 * n_adaptive


# -- the time grid and initialization ------------------------------------------------------

@pytest.mark.parametrize("algorithm", ["jacobi", "gauss_seidel", "breakpoints"])
def test_the_time_grid_never_drifts(fmu_paths, algorithm):
    """Recorded times are t0 + n h exactly (the end snapped onto the stop time)."""
    t0, h, n = 0.3, 0.1, 3000
    stop = t0 + n * h
    result = simulate(fishing_system({"kind": "constant", "value": 0.0}), stop_time=stop, step_size=h, start_time=t0,
                      algorithm=algorithm, variables=["predator_prey.x1"])
    expected = np.arange(n + 1) * h + t0
    np.testing.assert_array_equal(result.time, expected)
    drifting = t0 + np.cumsum(np.full(n, h))  # what t += h would give
    assert not np.array_equal(drifting, expected[1:]), "choose h, n where t += h drifts"


def test_the_millisecond_grid_of_the_quarter_car(fmu_paths):
    result = simulate(car_system(step_road(1.0, 4.0)), stop_time=8.0, step_size=1e-3, variables=["quarter_car.y_R"])
    np.testing.assert_array_equal(result.time, np.arange(8001) * 1e-3 + 0.0)


@pytest.mark.parametrize("road_first", [True, False], ids=["road_declared_first", "car_declared_first"])
def test_initial_outputs_propagate_before_the_first_step(fmu_paths, road_first):
    """A road step from t = 0 reaches the car before the first step: F_tyre(0) = c_R * 0.05.
    (0.05, not the car's own y_S start of 0.1, so an unconnected input would show.)"""
    result = simulate(car_system(step_road(0.0, 4.0, amplitude=0.05), road_first=road_first),
                      stop_time=0.01, step_size=1e-3, variables=["quarter_car.F_tyre", "quarter_car.y_S",
                                             "road_profile.y_S"])
    assert result.time[0] == 0.0
    assert result["quarter_car.F_tyre"][0] == REPORT_CAR["c_R"] * 0.05
    assert result["quarter_car.y_S"][0] == 0.05 == result["road_profile.y_S"][0]
    late = simulate(car_system(step_road(1.0, 4.0, amplitude=0.05), road_first=road_first),
                    stop_time=0.01, step_size=1e-3, variables=["quarter_car.F_tyre"])
    assert late["quarter_car.F_tyre"][0] == 0.0


def test_initial_fishing_effort_reaches_the_rates_at_t0(fmu_paths):
    """dx1 depends directly on u: its first recorded value uses the generator's u = 3."""
    result = simulate(fishing_system({"kind": "constant", "value": 3.0}), stop_time=0.1, step_size=0.01,
                      variables=["predator_prey.dx1", "predator_prey.dx2"])
    p, x1, x2, u = REPORT_TEXT, 6.0, 2.0, 3.0
    dx1 = p["a1"] * x1 - p["b1"] * x1 * x2 - p["c1"] * x1 - p["v1"] * u
    dx2 = p["b2"] * x1 * x2 - p["c2"] * x2 - p["v2"] * u
    assert result["predator_prey.dx1"][0] == pytest.approx(dx1, abs=1e-14)
    assert result["predator_prey.dx2"][0] == pytest.approx(dx2, abs=1e-14)


@pytest.mark.parametrize("algorithm", ["jacobi", "adaptive"])
def test_an_unknown_algorithm_option_is_a_one_line_error_naming_it(algorithm):
    from orchestrate.algorithms import make_algorithm

    with pytest.raises(OrchestrateError, match="bogus") as error:
        make_algorithm(algorithm, 0.1, bogus=1)
    assert "\n" not in str(error.value)

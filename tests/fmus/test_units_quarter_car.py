"""quarter_car.fmu against references derived here, independent of the communication step.

Fixed body (the report's case): ``m_R y'' + d y' + k y = c_R y_S`` with
``k = c_A + c_R``.  For a road height held constant at ``u`` on an interval the
solution from ``(y0, v0)`` is, with ``sigma = d / (2 m_R)``,
``omega_d = sqrt(k / m_R - sigma^2)`` (underdamped: ``d^2 < 4 m_R k``),
``y_p = c_R u / k``, ``C1 = y0 - y_p`` and ``C2 = (v0 + sigma C1) / omega_d``::

    y(tau) = y_p + exp(-sigma tau) (C1 cos(omega_d tau) + C2 sin(omega_d tau))
    v(tau) = exp(-sigma tau) ((omega_d C2 - sigma C1) cos(omega_d tau)
                              - (sigma C2 + omega_d C1) sin(omega_d tau))

and the state is carried across the road's breakpoints.  The two-mass case is
checked against scipy's ``solve_ivp`` (DOP853, rtol 1e-12, atol 1e-14) on the
equations of SPEC.md, integrated segment by segment between road breakpoints.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from tests.helpers.analytic import REPORT_CAR, fixed_body_response

ROOT = Path(__file__).resolve().parents[2]

#: The report's step road: 0.1 m from t = 1 s to t = 4 s.
STEP = (0.1, 1.0, 4.0)


def step_road(t: float) -> float:
    """The report's step road [m] at time t [s] (right-continuous)."""
    amplitude, t_on, t_off = STEP
    return amplitude if t_on <= t < t_off else 0.0


def two_mass_reference(times: np.ndarray, breakpoints: list[float], road, road_slope,
                       p: dict) -> np.ndarray:
    """Columns y_A, v_A, y_R, v_R at ``times`` by solve_ivp (DOP853, rtol 1e-12, atol 1e-14).

    ``road(t)`` and ``road_slope(t)`` give the road height [m] and its slope [m/s]
    on the current segment; integration restarts at every breakpoint [s].
    """
    m_a, m_r, c_a, c_r, d = (p[k] for k in ("m_A", "m_R", "c_A", "c_R", "d"))

    def rhs(t, x, t_seg, y_seg, dy_seg):
        y_a, v_a, y_r, v_r = x
        y_s = y_seg + dy_seg * (t - t_seg)
        f_susp = c_a * (y_a - y_r) + d * (v_a - v_r)
        return [v_a, -f_susp / m_a, v_r, (f_susp + c_r * (y_s - y_r)) / m_r]

    edges = [times[0], *[b for b in breakpoints if times[0] < b < times[-1]], times[-1]]
    result = np.empty((len(times), 4))
    x = np.zeros(4)
    for lo, hi in zip(edges[:-1], edges[1:]):
        y_seg, dy_seg = road(lo), road_slope(lo)
        sol = solve_ivp(rhs, (lo, hi), x, method="DOP853", rtol=1e-12, atol=1e-14,
                        dense_output=True, args=(lo, y_seg, dy_seg))
        inside = (times >= lo) & (times <= hi)
        result[inside] = sol.sol(times[inside]).T
        x = sol.y[:, -1]
    return result


def run_coupled(open_unit, grid, h: float, stop: float, car_parameters: dict,
                road_parameters: dict, with_slope: bool) -> dict[str, np.ndarray]:
    """road_profile -> quarter_car with a plain fixed-step loop (Gauss-Seidel order).

    At every communication point t_n the road (already at t_n) is read and its
    height (and slope) set on the car, then both step to t_n + h.
    """
    road = open_unit("road_profile")
    car = open_unit("quarter_car")
    road.initialize(stop_time=stop, **road_parameters)
    car.initialize(stop_time=stop, **car_parameters)
    times = grid(stop, h)
    names = ("y_A", "v_A", "y_R", "v_R", "F_tyre")
    rows = []
    for k, t in enumerate(times):
        r = road.get("y_S", "dy_S")
        car.set(y_S=r["y_S"], dy_S=r["dy_S"] if with_slope else 0.0)
        out = car.get(*names)
        rows.append([t] + [out[n] for n in names] + [r["y_S"]])
        if k + 1 < len(times):
            step = times[k + 1] - t
            assert road.step(t, step) == 0
            assert car.step(t, step) == 0
    data = np.array(rows)
    return {name: data[:, i] for i, name in enumerate(("time", *names, "y_S"))}


@pytest.mark.parametrize("h", [0.001, 0.05])
def test_fixed_body_step_road_matches_closed_form(open_unit, grid, h):
    """The report's case (fixed body, report set) follows the analytic step response to 1e-9 m."""
    result = run_coupled(open_unit, grid, h, 8.0, {}, {"kind": "step"}, with_slope=False)
    amplitude, t_on, t_off = STEP
    y, v = fixed_body_response(result["time"], [(0.0, 0.0), (t_on, amplitude), (t_off, 0.0)],
                               REPORT_CAR)
    assert np.max(np.abs(result["y_R"] - y)) < 1e-9
    assert np.max(np.abs(result["v_R"] - v)) < 1e-8  # m/s; |v_R| peaks near 0.75 m/s
    assert np.all(result["y_A"] == 0.0) and np.all(result["v_A"] == 0.0)
    # The tyre force is an output with direct feedthrough of y_S: c_R (y_S - y_R).
    f_tyre = REPORT_CAR["c_R"] * (np.array([step_road(t) for t in result["time"]]) - y)
    assert np.max(np.abs(result["F_tyre"] - f_tyre)) < 1e-9 * REPORT_CAR["c_R"]
    # Sanity of the reference: the peak lies between the static 0.0909 m and 0.1 m.
    assert 0.0909 < y.max() < 0.1


@pytest.mark.parametrize("h", [0.001, 0.05])
@pytest.mark.parametrize("set_name", ["report_two_mass", "osp_quarter_truck", "passenger_car"])
def test_two_mass_step_road_matches_solve_ivp(open_unit, grid, h, set_name):
    """Two-mass sets follow a tight solve_ivp reference to ~1e-9 m at h = 1 ms and 50 ms."""
    from fmus.runtime.quarter_car import PARAMETER_SETS

    p = dict(PARAMETER_SETS[set_name])
    assert p["fixed_body"] is False
    result = run_coupled(open_unit, grid, h, 6.0, p, {"kind": "step"}, with_slope=False)
    ref = two_mass_reference(result["time"], [STEP[1], STEP[2]], step_road, lambda t: 0.0, p)
    assert np.max(np.abs(result["y_A"] - ref[:, 0])) < 2e-9
    assert np.max(np.abs(result["y_R"] - ref[:, 2])) < 2e-9
    assert np.max(np.abs(result["v_A"] - ref[:, 1])) < 2e-8
    assert np.max(np.abs(result["v_R"] - ref[:, 3])) < 2e-8
    assert np.ptp(ref[:, 0]) > 0.05  # the body really moves


@pytest.mark.parametrize("h", [0.001, 0.05])
def test_table_road_with_slope_is_exact_first_order_hold(open_unit, grid, h, tmp_path):
    """A piecewise-linear table road with dy_S connected is integrated exactly (FOH)."""
    rows = [(0.0, 0.0), (1.0, 0.0), (1.5, 0.08), (3.0, 0.08), (3.2, -0.02), (5.0, 0.0)]
    table = tmp_path / "road.csv"
    table.write_text("time,height\n" + "".join(f"{t!r},{y!r}\n" for t, y in rows))
    times_tab = np.array([r[0] for r in rows])
    heights = np.array([r[1] for r in rows])

    def road(t):
        return float(np.interp(t, times_tab, heights))

    def slope(t):
        i = int(np.searchsorted(times_tab, t + 1e-12, side="right")) - 1
        return 0.0 if i >= len(rows) - 1 else (heights[i + 1] - heights[i]) / (times_tab[i + 1] - times_tab[i])

    p = {"m_A": 300.0, "m_R": 60.0, "c_A": 16000.0, "c_R": 190000.0, "d": 1000.0,
         "fixed_body": False}
    result = run_coupled(open_unit, grid, h, 6.0, p, {"kind": "table", "table_file": str(table)},
                         with_slope=True)
    np.testing.assert_allclose(result["y_S"], [road(t) for t in result["time"]], rtol=0, atol=1e-15)
    ref = two_mass_reference(result["time"], list(times_tab), road, slope, p)
    assert np.max(np.abs(result["y_A"] - ref[:, 0])) < 2e-9
    assert np.max(np.abs(result["y_R"] - ref[:, 2])) < 2e-9


def test_initial_state_parameters_give_free_response(open_unit, grid):
    """y_R0, v_R0 set the initial state: a free oscillation decays as the closed form says."""
    car = open_unit("quarter_car")
    car.initialize(y_R0=0.02, v_R0=-0.3)
    car.set(y_S=0.0)
    times = grid(1.0, 0.01)
    y = []
    for k, t in enumerate(times):
        y.append(car.real("y_R"))
        if k + 1 < len(times):
            assert car.step(t, 0.01) == 0
    ref, _ = fixed_body_response(np.array(times), [(0.0, 0.0)], REPORT_CAR, y0=0.02, v0=-0.3)
    assert np.max(np.abs(np.array(y) - ref)) < 1e-9


def _fmpy_cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    """Run the ``fmpy`` command line installed next to this interpreter."""
    script = Path(sys.executable).with_name("fmpy")
    command = [str(script)] if script.exists() else [sys.executable, "-m", "fmpy"]
    return subprocess.run([*command, *args], cwd=cwd, capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("h", ["0.001", "0.05"])
def test_fmpy_simulate_with_road_csv_input_file(fmu_paths, tmp_path, h):
    """scripts/road_csv.py + ``fmpy simulate --input-file`` reproduce the analytic step response."""
    road = tmp_path / "road.csv"
    made = subprocess.run([sys.executable, str(ROOT / "scripts" / "road_csv.py"), "step", str(road)],
                          capture_output=True, text=True, timeout=60)
    assert made.returncode == 0, made.stderr
    header = road.read_text().splitlines()[0]
    assert header == "time,y_S,dy_S"
    out = tmp_path / "out.csv"
    run = _fmpy_cli("simulate", str(fmu_paths["quarter_car"]), "--input-file", str(road),
                    "--output-interval", h, "--stop-time", "8", "--output-file", str(out),
                    cwd=tmp_path)
    assert run.returncode == 0, run.stdout + run.stderr
    data = np.genfromtxt(out, delimiter=",", names=True)
    assert data["time"][-1] == pytest.approx(8.0)
    y, _ = fixed_body_response(data["time"], [(0.0, 0.0), (1.0, 0.1), (4.0, 0.0)], REPORT_CAR)
    assert np.max(np.abs(data["y_R"] - y)) < 1e-9


def test_fmpy_simulate_defaults_is_meaningful(fmu_paths, tmp_path):
    """``fmpy simulate fmus/quarter_car.fmu`` alone: the unconnected road (0.1 m) is a step at 0."""
    out = tmp_path / "out.csv"
    run = _fmpy_cli("simulate", str(fmu_paths["quarter_car"]), "--output-file", str(out),
                    cwd=tmp_path)
    assert run.returncode == 0, run.stdout + run.stderr
    data = np.genfromtxt(out, delimiter=",", names=True)
    assert data["time"][-1] == pytest.approx(8.0)  # DefaultExperiment stopTime
    y, _ = fixed_body_response(data["time"], [(0.0, 0.1)], REPORT_CAR)
    assert np.max(np.abs(data["y_R"] - y)) < 1e-9
    # Settles at the static deflection c_R / (c_A + c_R) * 0.1 m.
    assert data["y_R"][-1] == pytest.approx(0.1 * 20000 / 22000, abs=1e-9)


def test_nan_road_input_is_an_error_naming_what_is_not_finite(open_unit):
    """A NaN input: doStep returns fmi2Error naming the input, and keeps the last good state."""
    car = open_unit("quarter_car")
    car.initialize()
    car.set(y_S=0.05)
    assert car.step(0.0, 0.01) == 0
    good = car.outputs()
    car.set(y_S=float("nan"))
    assert car.step(0.01, 0.01) == 3  # fmi2Error
    assert car.messages_with("error") == [
        "fmi2DoStep: input y_S = nan is not a finite number: the step from t = 0.01 is refused"]
    kept = car.get("y_R", "v_R")
    assert kept == {"y_R": good["y_R"], "v_R": good["v_R"]}
    assert all(math.isfinite(v) for v in kept.values())

"""pytest on exported results: every scenario is run once, its CSV files are read back
(with pandas and with ``fmpy.util.read_csv``) and checked against references derived
here, never from the code under test.

Quarter car (report set, fixed body, 0.1 m road on [1, 4) s): the closed-form step
response of m y'' + d y' + (c_A + c_R) y = c_R y_S to 1e-9 m and the steady offset
c_R/(c_A + c_R) 0.1.  Predator-prey: solve_ivp of the equations (rtol 1e-12) for the
report run, the extinction times of the continuous-fishing cases, the equilibrium held
when started there, and the first integral V, constant whenever u = 0 (after the
fishing window) and changed by the window.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from fmpy.util import read_csv

from fmus import UNITS, fmu_path
from orchestrate import System, simulate
from tests.helpers.analytic import (
    REPORT_CAR, REPORT_SYSTEM, REPORT_TEXT, lv_first_integral, lv_period, lv_reference,
    quarter_car_matrices,
)

FISHING_RATES = ((0.01, 0.01), (0.1, 0.1), (0.1, 0.0), (0.0, 0.1))  # the report's four cases
EQUILIBRIUM = (3.0, 1.4)  # (c2/b2, (a1 - c1)/b1) of report_text


def _case(v1: float, v2: float) -> str:
    return f"v1_{v1:g}_v2_{v2:g}"


def _frame(exported, stem: str) -> pd.DataFrame:
    return pd.read_csv(exported["dir"] / f"{stem}.csv")


def _sidecar(exported, stem: str) -> dict:
    return json.loads((exported["dir"] / f"{stem}.json").read_text())


# -- the files ---------------------------------------------------------------------------

EXPECTED_STEMS = (
    ["quarter_car_step", "quarter_car_sine", "predator_prey", "fishing_steady"]
    + [f"fishing_continuous_{_case(*r)}" for r in FISHING_RATES]
    + [f"fishing_window_{_case(*r)}" for r in FISHING_RATES]
)


def test_every_scenario_writes_csv_json_and_figures(exported):
    directory: Path = exported["dir"]
    for stem in EXPECTED_STEMS:
        assert (directory / f"{stem}.csv").is_file(), stem
        assert (directory / f"{stem}.json").is_file(), stem
    for sid in ("quarter_car_step", "quarter_car_sine", "predator_prey", "fishing_steady",
                "fishing_continuous", "fishing_window"):
        pngs = list(directory.glob(f"{sid}_*.png"))
        assert pngs, f"no figure for {sid}"
        for png in pngs:
            assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    leftovers = [p.name for p in directory.iterdir() if "partial" in p.name or p.name.startswith(".")]
    assert leftovers == []


@pytest.mark.parametrize("stem", EXPECTED_STEMS)
def test_csv_is_read_alike_by_pandas_and_fmpy(exported, stem):
    path = exported["dir"] / f"{stem}.csv"
    frame = pd.read_csv(path)
    traj = read_csv(str(path))
    assert list(frame.columns) == list(traj.dtype.names)
    assert frame.columns[0] == "time"
    assert all(c.count(".") >= 1 and c.split(".")[0] in UNITS for c in frame.columns[1:])
    for name in frame.columns:
        np.testing.assert_array_equal(frame[name].to_numpy(), traj[name])
    assert np.all(np.diff(frame["time"].to_numpy()) > 0)
    meta = _sidecar(exported, stem)
    assert meta["columns"] == list(frame.columns)
    booleans = {"predator_prey.prey_extinct", "predator_prey.predator_extinct"}  # no unit
    for column in frame.columns[1:]:
        assert (column in meta["units"]) != (column in booleans), column


def test_sidecar_units_are_the_models(exported):
    car = _sidecar(exported, "quarter_car_step")["units"]
    assert car["time"] == "s"
    assert car["quarter_car.y_R"] == "m" and car["quarter_car.v_R"] == "m/s"
    assert car["quarter_car.F_tyre"] == "N" and car["road_profile.y_S"] == "m"
    for stem in EXPECTED_STEMS[2:]:  # the predator-prey model's time unit is the month
        fish = _sidecar(exported, stem)["units"]
        assert fish["time"] == "month", stem
        assert fish["predator_prey.x1"] == "thousand" and fish["predator_prey.dx1"] == "thousand/month"
        assert fish["predator_prey.t_prey_extinct"] == "month"


# -- quarter car ---------------------------------------------------------------------------

def test_quarter_car_step_matches_the_closed_form(exported):
    frame = _frame(exported, "quarter_car_step")
    t = frame["time"].to_numpy()
    y, v = REPORT_SYSTEM.pulse(t, 0.1, 1.0, 4.0)
    assert np.max(np.abs(frame["quarter_car.y_R"] - y)) < 1e-9
    assert np.max(np.abs(frame["quarter_car.v_R"] - v)) < 1e-8
    y_s = np.where((t >= 1.0) & (t < 4.0), 0.1, 0.0)
    np.testing.assert_array_equal(frame["road_profile.y_S"], y_s)
    force = REPORT_CAR["c_R"] * (y_s - y)
    assert np.max(np.abs(frame["quarter_car.F_tyre"] - force)) < 1e-9 * REPORT_CAR["c_R"]
    assert np.all(frame["quarter_car.y_A"] == 0.0)  # fixed body
    traj = read_csv(str(exported["dir"] / "quarter_car_step.csv"))
    y, _ = REPORT_SYSTEM.pulse(traj["time"], 0.1, 1.0, 4.0)
    assert np.max(np.abs(traj["quarter_car.y_R"] - y)) < 1e-9


def test_quarter_car_steady_offset(exported):
    frame = _frame(exported, "quarter_car_step")
    c = REPORT_CAR
    offset = c["c_R"] / (c["c_A"] + c["c_R"]) * 0.1
    held = frame[(frame.time >= 3.0) & (frame.time < 4.0)]
    assert np.max(np.abs(held["quarter_car.y_R"] - offset)) < 1e-9
    after = frame[frame.time >= 7.0]
    assert np.max(np.abs(after["quarter_car.y_R"])) < 1e-9  # back to rest after the step


def test_quarter_car_sine_road(exported):
    """The sine road is sampled exactly; the wheel follows it with a bounded lag (sanity)."""
    frame = _frame(exported, "quarter_car_sine")
    t = frame["time"].to_numpy()
    np.testing.assert_allclose(frame["road_profile.y_S"], 0.05 * np.sin(2 * np.pi * t), atol=1e-15)
    # steady state after the transient: |G(j w)| of c_R / (m s^2 + d s + c) at 1 Hz
    s = 2j * np.pi
    gain = abs(REPORT_SYSTEM.k / (REPORT_SYSTEM.m * s * s + REPORT_SYSTEM.d * s + REPORT_SYSTEM.c))
    late = t > 5.0
    amplitude = np.max(np.abs(frame["quarter_car.y_R"][late]))
    assert amplitude == pytest.approx(0.05 * gain, rel=1e-3)


def test_two_mass_passenger_car_matches_the_exact_solution(exported):
    """passenger_car (SPEC: m_A 300, m_R 60, c_A 16000, d 1000, c_R 190000) on the step road:
    the jumps are on the 1 ms grid, so x(t_n) is exactly exp(A h)-propagated (scipy expm)."""
    from scipy.linalg import expm

    p = {"m_A": 300.0, "m_R": 60.0, "c_A": 16000.0, "d": 1000.0, "c_R": 190000.0}
    frame = _frame(exported, "quarter_car_two_mass_passenger_car")
    t = frame["time"].to_numpy()
    h = 1e-3
    np.testing.assert_allclose(np.diff(t), h, rtol=1e-9)
    a, b = quarter_car_matrices(**p, fixed_body=False)
    m = np.zeros((5, 5))
    m[:4, :4], m[:4, 4] = a * h, b * h
    e = expm(m)
    x = np.zeros((len(t), 4))
    u = np.where((t >= 1.0 - 1e-9) & (t < 4.0 - 1e-9), 0.1, 0.0)
    for k in range(len(t) - 1):
        x[k + 1] = e[:4, :4] @ x[k] + e[:4, 4] * u[k]
    for i, name in enumerate(("y_A", "v_A", "y_R", "v_R")):
        scale = np.max(np.abs(x[:, i]))
        assert np.max(np.abs(frame[f"quarter_car.{name}"] - x[:, i])) < 1e-9 * scale, name
    a_body = (-p["c_A"] * (x[:, 0] - x[:, 2]) - p["d"] * (x[:, 1] - x[:, 3])) / p["m_A"]
    assert np.max(np.abs(frame["quarter_car.a_A"] - a_body)) < 1e-9 * np.max(np.abs(a_body))
    # the body settles at the road height (both springs in series carry no static load)
    late = (t > 3.5) & (t < 4.0)
    assert np.max(np.abs(frame["quarter_car.y_A"][late] - 0.1)) < 5e-3


# -- predator-prey ---------------------------------------------------------------------------

def test_predator_prey_report_run_matches_solve_ivp(exported):
    frame = _frame(exported, "predator_prey")
    t = frame["time"].to_numpy()
    assert t[0] == 0.0 and t[-1] == 12.0
    np.testing.assert_array_equal(frame["fishing_input.u"], 1.0)
    ref = lv_reference(REPORT_TEXT, (6.0, 2.0), [(0.0, 12.0, 1.0)])(t)
    assert np.max(np.abs(frame["predator_prey.x1"] - ref[:, 0])) < 1e-7
    assert np.max(np.abs(frame["predator_prey.x2"] - ref[:, 1])) < 1e-7


def test_fishing_steady_holds_the_equilibrium(exported):
    frame = _frame(exported, "fishing_steady")
    assert frame["time"].iloc[-1] == 600.0
    assert np.max(np.abs(frame["predator_prey.x1"] - EQUILIBRIUM[0])) < 1e-9
    assert np.max(np.abs(frame["predator_prey.x2"] - EQUILIBRIUM[1])) < 1e-9
    assert np.max(np.abs(frame["predator_prey.dx1"])) < 1e-9
    v_eq = lv_first_integral(*EQUILIBRIUM, REPORT_TEXT)
    assert np.max(np.abs(frame["predator_prey.V"] - v_eq)) < 1e-9 * abs(v_eq)
    assert _sidecar(exported, "fishing_steady")["status"] == "completed"


@pytest.mark.parametrize("rates", FISHING_RATES, ids=[_case(*r) for r in FISHING_RATES])
def test_fishing_continuous_extinction_times(exported, rates):
    v1, v2 = rates
    stem = f"fishing_continuous_{_case(v1, v2)}"
    frame = _frame(exported, stem)
    meta = _sidecar(exported, stem)
    t_end = frame["time"].iloc[-1]
    p = {**REPORT_TEXT, "v1": v1, "v2": v2}
    ref = lv_reference(p, EQUILIBRIUM, [(0.0, t_end, 1.0)])
    for column, t_ref in zip(("t_prey_extinct", "t_predator_extinct"), ref.extinct):
        t_fmu = frame[f"predator_prey.{column}"].iloc[-1]
        if t_ref < 0:
            assert t_fmu == -1.0, f"{column}: the reference has no extinction before {t_end}"
        else:
            assert abs(t_fmu - t_ref) < 1e-6, (column, t_fmu, t_ref)
            # the flag and the population agree with the time
            flag = frame[f"predator_prey.{column[2:]}"]
            assert np.all(flag[frame.time > t_ref + 0.2] == 1) and np.all(flag[frame.time < t_ref - 0.2] == 0)
    # the populations follow the reference up to a month before the first extinction
    # (the orbit spirals out of an unstable focus: compare relative to the population scale)
    first = min([t for t in ref.extinct if t >= 0] + [t_end + 1.0]) - 1.0
    rows = frame[frame.time < first]
    x = ref(rows["time"])
    for i, name in enumerate(("x1", "x2")):
        column = rows[f"predator_prey.{name}"].to_numpy()
        assert np.max(np.abs(column - x[:, i])) < 1e-5 * np.max(np.abs(x[:, i]))
    # a run that ends early does so the FMI way, its rows kept up to the end
    if meta["status"] == "terminated":
        assert t_end < 600.0 and "max_population" in meta["message"]
        assert frame[["predator_prey.x1", "predator_prey.x2"]].to_numpy().max() < 1e6
    else:
        assert meta["status"] == "completed" and t_end == 600.0


@pytest.mark.parametrize("rates", FISHING_RATES, ids=[_case(*r) for r in FISHING_RATES])
def test_fishing_window_closes_the_orbit_again(exported, rates):
    """u = 0 before 100 (at the equilibrium) and after 150 months: V constant; the window changes V."""
    v1, v2 = rates
    frame = _frame(exported, f"fishing_window_{_case(v1, v2)}")
    t = frame["time"].to_numpy()
    u = frame["fishing_input.u"].to_numpy()
    np.testing.assert_array_equal(u, np.where((t >= 100.0) & (t < 150.0), 1.0, 0.0))
    x1, x2 = frame["predator_prey.x1"].to_numpy(), frame["predator_prey.x2"].to_numpy()
    assert x1.min() > 0 and x2.min() > 0  # no species dies in the window
    v = lv_first_integral(x1, x2, REPORT_TEXT)  # V computed here from the exported states
    before, after = v[t < 100.0], v[t > 150.0]
    v_eq = lv_first_integral(*EQUILIBRIUM, REPORT_TEXT)
    assert np.max(np.abs(before - v_eq)) < 1e-9 * abs(v_eq)
    assert np.ptp(after) < 1e-8 * abs(after.mean())
    assert after.mean() - v_eq > 1e3 * np.ptp(after)  # the equilibrium is V's minimum: V grew
    np.testing.assert_allclose(frame["predator_prey.V"][t > 150.0], after, rtol=1e-12)
    # the state after the window is the one the reference reaches
    ref = lv_reference({**REPORT_TEXT, "v1": v1, "v2": v2}, EQUILIBRIUM,
                       [(0.0, 100.0, 0.0), (100.0, 150.0, 1.0), (150.0, 160.0, 0.0)])
    check = (t >= 150.0) & (t <= 160.0)
    np.testing.assert_allclose(np.column_stack([x1, x2])[check], ref(t[check]), atol=1e-6)


def test_unforced_orbit_period_and_first_integral(fmu_paths, tmp_path, capsys):
    """Our own system, u = 0 from (6, 2), exported and read back with fmpy: V is conserved
    and the orbit's period (returns to x1 = 6 going down, located by cubic Hermite
    interpolation with the exported rates dx1) equals solve_ivp's event period."""
    system = System()
    system.add("fishing_input", fmu_path("fishing_input"), parameters={"kind": "constant", "value": 0.0})
    system.add("predator_prey", fmu_path("predator_prey"), parameter_set="report_text",
               parameters={"x1_0": 6.0, "x2_0": 2.0})
    system.connect("fishing_input.u", "predator_prey.u")
    path = simulate(system, stop_time=12.0, step_size=0.01).to_csv(tmp_path / "orbit.csv")
    traj = read_csv(str(path))
    t, x1, x2, dx1 = (traj[c] for c in ("time", "predator_prey.x1", "predator_prey.x2",
                                        "predator_prey.dx1"))
    v0 = lv_first_integral(6.0, 2.0, REPORT_TEXT)
    v = lv_first_integral(x1, x2, REPORT_TEXT)
    assert np.max(np.abs(v - v0)) < 1e-9 * abs(v0)
    np.testing.assert_allclose(traj["predator_prey.V"], v, rtol=1e-13)
    crossings = []
    for i in np.flatnonzero((x1[:-1] > 6.0) & (x1[1:] <= 6.0)):
        if t[i] < 0.5:
            continue
        h = t[i + 1] - t[i]
        lo, hi = 0.0, 1.0
        for _ in range(60):  # bisection on the Hermite cubic of x1 over the step
            s_ = 0.5 * (lo + hi)
            h00, h10 = 2 * s_**3 - 3 * s_**2 + 1, s_**3 - 2 * s_**2 + s_
            h01, h11 = -2 * s_**3 + 3 * s_**2, s_**3 - s_**2
            value = h00 * x1[i] + h10 * h * dx1[i] + h01 * x1[i + 1] + h11 * h * dx1[i + 1]
            lo, hi = (s_, hi) if value > 6.0 else (lo, s_)
        crossings.append(t[i] + lo * h)
    assert len(crossings) == 3  # three returns in 12 months
    periods = np.diff([0.0, *crossings])
    reference = lv_period(REPORT_TEXT, (6.0, 2.0))
    with capsys.disabled():
        print(f"\n  unforced orbit from (6, 2): periods {', '.join(f'{p:.9f}' for p in periods)} "
              f"months, solve_ivp {reference:.9f}; max |V - V0| / V0 = "
              f"{np.max(np.abs(v - v0)) / abs(v0):.1e}")
    np.testing.assert_allclose(periods, reference, rtol=0, atol=1e-7)

"""predator_prey.fmu: first integral, extinctions, carrying capacity, runaway growth.

References derived here:

* With u = 0 and no carrying capacity, ``V = b2 x1 - c2 ln x1 + b1 x2 - (a1 - c1) ln x2``
  has ``dV/dt = (b2 - c2/x1) x1' + (b1 - (a1 - c1)/x2) x2' = 0`` along orbits.
* Extinction times come from scipy ``solve_ivp`` (DOP853, rtol 1e-12, atol 1e-14)
  with a terminal event at the zero of the dying species.  After the prey dies
  the predators obey ``x2' = -c2 x2 - v2 u``, so from ``x2(t_e)`` they die at
  ``t_e + ln((x2(t_e) + q) / q) / c2`` with ``q = v2 u / c2``; after the predators
  die the prey obeys ``x1' = (a1 - c1) x1 - v1 u`` (closed form below).
* With predators absent and a carrying capacity K the prey is logistic:
  ``x1' = r x1 (1 - x1 / K_e)`` with ``r = a1 - c1`` and ``K_e = K r / a1``.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

#: The report's text parameter set (SPEC.md), written out here on purpose.
TEXT = {"a1": 1.5, "b1": 1.0, "c1": 0.1, "b2": 1.0, "c2": 3.0, "v1": 0.01, "v2": 0.02}
X0 = (6.0, 2.0)


def first_integral(x1, x2, p=TEXT):
    """V of the unforced model [1/month]."""
    return p["b2"] * x1 - p["c2"] * np.log(x1) + p["b1"] * x2 - (p["a1"] - p["c1"]) * np.log(x2)


def rhs(t, x, u, p):
    """Lotka-Volterra with fishing, both species alive (SPEC.md section 1)."""
    x1, x2 = x
    return [p["a1"] * x1 - p["b1"] * x1 * x2 - p["c1"] * x1 - p["v1"] * u,
            p["b2"] * x1 * x2 - p["c2"] * x2 - p["v2"] * u]


def run(unit, grid, h, stop, u=0.0, names=("x1", "x2"), **parameters) -> dict[str, np.ndarray]:
    """Initialize, hold the input u and step on ``n h``; outputs at every point."""
    unit.initialize(stop_time=stop, **parameters)
    unit.set(u=u)
    times = grid(stop, h)
    rows = []
    for k, t in enumerate(times):
        out = unit.get(*names)
        rows.append([t] + [float(out[n]) for n in names])
        if k + 1 < len(times):
            assert unit.step(t, times[k + 1] - t) == 0, unit.messages
    data = np.array(rows)
    return {name: data[:, i] for i, name in enumerate(("time", *names))}


@pytest.mark.parametrize("h", [0.001, 0.05])
def test_first_integral_is_constant_without_fishing(open_unit, grid, h):
    """u = 0: V stays constant to 1e-9 (relative) over 12 months, both step sizes."""
    pp = open_unit("predator_prey")
    result = run(pp, grid, h, 12.0, names=("x1", "x2", "V"))
    v0 = first_integral(*X0)
    drift = np.max(np.abs(result["V"] - v0)) / abs(v0)
    assert drift < 1e-9
    # V as published equals V recomputed from the published populations.
    np.testing.assert_allclose(result["V"], first_integral(result["x1"], result["x2"]), rtol=1e-14)
    # The orbit goes round the coexistence point (c2/b2, (a1-c1)/b1) = (3, 1.4).
    assert result["x1"].min() < 3.0 < result["x1"].max()
    assert result["x2"].min() < 1.4 < result["x2"].max()


def test_trajectory_matches_solve_ivp_with_fishing(open_unit, grid):
    """u = 1 (report's predator_prey experiment): populations follow solve_ivp to 1e-8."""
    pp = open_unit("predator_prey")
    result = run(pp, grid, 0.05, 12.0, u=1.0)
    ref = solve_ivp(rhs, (0.0, 12.0), list(X0), method="DOP853", rtol=1e-12, atol=1e-14,
                    t_eval=result["time"], args=(1.0, TEXT))
    assert np.max(np.abs(result["x1"] - ref.y[0]) / ref.y[0]) < 1e-8
    assert np.max(np.abs(result["x2"] - ref.y[1]) / ref.y[1]) < 1e-8


def _extinction_reference(p, u, index):
    """(t_e, state at t_e) of the first zero of species ``index`` by solve_ivp."""
    def event(t, x, u, p):
        return x[index]
    event.terminal = True
    event.direction = -1
    sol = solve_ivp(rhs, (0.0, 100.0), list(X0), method="DOP853", rtol=1e-12, atol=1e-14,
                    events=event, args=(u, p), dense_output=True)
    assert sol.status == 1, "the reference found no extinction"
    return float(sol.t_events[0][0]), sol.y_events[0][0], sol


@pytest.mark.parametrize("h", [0.05, 0.5])
def test_prey_then_predator_extinction_times(open_unit, grid, h):
    """Heavy prey fishing: prey dies, then predators; both times to 1e-6 month."""
    p = dict(TEXT, v1=5.0)
    t_prey, state, _ = _extinction_reference(p, 1.0, 0)
    q = p["v2"] * 1.0 / p["c2"]
    x2_e = state[1]
    t_pred = t_prey + math.log((x2_e + q) / q) / p["c2"]
    assert 0.0 < t_prey < t_pred < 6.0
    pp = open_unit("predator_prey")
    names = ("x1", "x2", "dx1", "dx2", "prey_extinct", "predator_extinct",
             "t_prey_extinct", "t_predator_extinct", "V")
    result = run(pp, grid, h, 8.0, u=1.0, names=names, v1=5.0)
    last = {n: result[n][-1] for n in names}
    assert last["prey_extinct"] == 1 and last["predator_extinct"] == 1
    assert abs(last["t_prey_extinct"] - t_prey) < 1e-6
    assert abs(last["t_predator_extinct"] - t_pred) < 1e-6
    # Zero is absorbing and an extinct species is no longer harvested: no negative
    # population anywhere, and both stay exactly at 0 with zero rate (although u = 1).
    assert result["x1"].min() >= 0.0 and result["x2"].min() >= 0.0
    after = result["time"] > t_pred + h
    assert np.all(result["x1"][after] == 0.0) and np.all(result["x2"][after] == 0.0)
    assert np.all(result["dx1"][after] == 0.0) and np.all(result["dx2"][after] == 0.0)
    # Between the two extinctions the predators decay as the closed form says.
    between = (result["time"] > t_prey + h) & (result["time"] < t_pred - h)
    tau = result["time"][between] - t_prey
    x2_ref = (x2_e + q) * np.exp(-p["c2"] * tau) - q
    np.testing.assert_allclose(result["x2"][between], x2_ref, rtol=1e-7, atol=1e-10)
    # Before the prey died, the flags were down and the times -1.
    before = result["time"] < t_prey - h
    assert np.all(result["prey_extinct"][before] == 0)
    assert np.all(result["t_prey_extinct"][before] == -1.0)


@pytest.mark.parametrize("h", [0.05, 0.5])
def test_predator_extinction_then_prey_grows(open_unit, grid, h):
    """Heavy predator fishing: predators die at the reference time; prey then grows as
    ``x1' = (a1 - c1) x1 - v1 u`` (harvest of the dead predators has stopped)."""
    p = dict(TEXT, v2=2.0)
    t_pred, state, _ = _extinction_reference(p, 1.0, 1)
    pp = open_unit("predator_prey")
    names = ("x1", "x2", "dx2", "predator_extinct", "t_predator_extinct", "prey_extinct")
    result = run(pp, grid, h, 3.0, u=1.0, names=names, v2=2.0)
    assert result["predator_extinct"][-1] == 1 and result["prey_extinct"][-1] == 0
    assert abs(result["t_predator_extinct"][-1] - t_pred) < 1e-6
    r = p["a1"] - p["c1"]
    q = p["v1"] * 1.0 / r
    after = result["time"] > t_pred
    x1_ref = (state[0] - q) * np.exp(r * (result["time"][after] - t_pred)) + q
    np.testing.assert_allclose(result["x1"][after], x1_ref, rtol=1e-7)
    assert np.all(result["x2"][after] == 0.0) and np.all(result["dx2"][after] == 0.0)


def test_carrying_capacity_gives_logistic_prey(open_unit, grid):
    """K > 0 and no predators: the prey follows the logistic closed form to 1e-8."""
    pp = open_unit("predator_prey")
    result = run(pp, grid, 0.1, 12.0, K=10.0, x2_0=0.0, x1_0=0.5)
    r = TEXT["a1"] - TEXT["c1"]
    k_eff = 10.0 * r / TEXT["a1"]
    ref = k_eff / (1.0 + (k_eff / 0.5 - 1.0) * np.exp(-r * result["time"]))
    np.testing.assert_allclose(result["x1"], ref, rtol=1e-8)
    assert np.all(result["x2"] == 0.0)


def test_runaway_growth_ends_the_fmi_way(open_unit, grid):
    """Past max_population: fmi2Discard + terminated, a clear message, finite last state."""
    pp = open_unit("predator_prey")
    pp.initialize(max_population=50.0, v2=2.0)
    pp.set(u=1.0)
    statuses = []
    for t in grid(12.0, 0.01)[:-1]:
        status = pp.step(t, 0.01)
        statuses.append(status)
        if status != 0:
            break
    assert statuses[-1] == 2 and pp.terminated()  # fmi2Discard, terminated
    messages = pp.messages_with("discard")
    assert messages and "max_population" in messages[-1]
    out = pp.outputs()
    assert all(math.isfinite(float(v)) for v in out.values())
    assert 0.0 < out["x1"] <= 50.0
    # The state is the one at the start of the refused step: stepping again is refused again.
    assert pp.step(t, 0.01) == 2


def _fmpy(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    script = Path(sys.executable).with_name("fmpy")
    command = [str(script)] if script.exists() else [sys.executable, "-m", "fmpy"]
    return subprocess.run([*command, *args], cwd=cwd, capture_output=True, text=True, timeout=120)


def test_fmpy_simulate_defaults_keeps_first_integral(fmu_paths, tmp_path):
    """``fmpy simulate fmus/predator_prey.fmu``: 12 months, V constant, orbit around (3, 1.4)."""
    out = tmp_path / "out.csv"
    run_ = _fmpy("simulate", str(fmu_paths["predator_prey"]), "--output-file", str(out), cwd=tmp_path)
    assert run_.returncode == 0, run_.stdout + run_.stderr
    data = np.genfromtxt(out, delimiter=",", names=True)
    assert data["time"][-1] == pytest.approx(12.0)
    v0 = first_integral(*X0)
    assert np.max(np.abs(data["V"] - v0)) / abs(v0) < 1e-9
    assert data["x1"].min() < 3.0 < data["x1"].max()


def test_fmpy_simulate_stops_gracefully_at_max_population(fmu_paths, tmp_path):
    """fmpy's own master stops at the refused step and keeps the results before it."""
    out = tmp_path / "out.csv"
    run_ = _fmpy("simulate", str(fmu_paths["predator_prey"]), "--start-values", "v2", "2",
                 "max_population", "50", "u", "1", "--output-interval", "0.01",
                 "--output-file", str(out), cwd=tmp_path)
    assert run_.returncode == 0, run_.stdout + run_.stderr
    data = np.genfromtxt(out, delimiter=",", names=True)
    assert 1.0 < data["time"][-1] < 12.0
    assert np.all(np.isfinite(data["x1"])) and data["x1"].max() <= 50.0

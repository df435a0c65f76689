"""The two studies against independent references.

Suspension design: the simulated RMS values (FMUs, one realization of an ISO 8608
class-C road) against (a) the exact time average of the stationary response to that
realization and (b) the Lyapunov values of the linear model with the road as
white-noise velocity, within the stated sampling error.  Fishing map: the report's
four continuous-fishing cases against scipy's solve_ivp with extinction events.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fmus.runtime import predator_prey, road_profile
from orchestrate.course.studies import ride
from orchestrate.course.studies.fishing_map import REPORT_CASES, fishing_map_study
from orchestrate.course.studies.suspension_design import (SUSPENSION_COLUMNS, suspension_comparison,
                                                   suspension_design_study)
from orchestrate.sweep import run_sweep

T1, T2 = 6.0, 26.0


def test_road_velocity_psd_matches_the_synthesized_road():
    """(2 pi n0)^2 Gd(n0) v is the road velocity PSD: check it on the road's own cosines."""
    r = {"iso_class": "C", "speed": 20.0, "n_min": 0.011, "n_max": 2.83}
    n, amplitude, _ = road_profile.iso8608_components("C", r["n_min"], r["n_max"], 200, 1)
    variance = sum(0.5 * a * a * (2 * math.pi * r["speed"] * ni) ** 2 for ni, a in zip(n, amplitude))
    expected = ride.road_velocity_psd("C", 20.0) * r["speed"] * (r["n_max"] - r["n_min"])
    assert variance == pytest.approx(expected, rel=2e-3)
    assert ride.road_velocity_psd("C", 20.0) == pytest.approx((2 * math.pi * 0.1) ** 2 * 256e-6 * 20)


def test_lyapunov_equals_the_white_noise_frequency_integral():
    p = {"c_A": 16000.0, "d": 1000.0}
    lyap = ride.lyapunov_rms(p)
    wide = ride.band_rms(p, {"n_min": 1e-5, "n_max": 2e3}, points=200000)
    for k in lyap:
        assert wide[k] == pytest.approx(lyap[k], rel=2e-3), k


@pytest.fixture(scope="module")
def suspension_table(fmu_paths):
    study = suspension_design_study()
    study.base = study.base.replace(experiment=replace(study.base.experiment, stop_time=T2))
    designs = [{"quarter_car.c_A": 16000.0, "quarter_car.d": 1000.0},
               {"quarter_car.c_A": 30000.0, "quarter_car.d": 2500.0}]
    sweep = study.sweep(points=designs, metrics=[m.replace("@6", f"@{T1:g}") for m in study.metrics])
    table = run_sweep(sweep, scheduler="serial", progress=False).table
    assert (table["status"] == "completed").all()
    return table


def test_suspension_rms_agrees_with_exact_window_and_lyapunov(suspension_table):
    rows = suspension_comparison(suspension_table, T1, T2, spread_samples=100)
    assert {r["output"] for r in rows} == set(SUSPENSION_COLUMNS.values())
    for r in rows:
        # numerical error only: transient, 1 ms sampling, Tustin Wk filter
        assert abs(r["sim_vs_window"]) < 2e-3, r
        # stated sampling error: bias of the band-limited road plus 3 sigma of the finite record
        assert abs(r["sim_vs_lyapunov"] - r["band_bias"]) < 3 * r["sampling_error"] + 2e-3, r
        assert r["sampling_error"] < 0.06


def _reference_extinction(v1: float, v2: float, stop: float = 600.0):
    """Extinction times by solve_ivp (DOP853, events at zero population, zero absorbing)."""
    p = {**predator_prey.PARAMETER_SETS["report_text"], "v1": v1, "v2": v2}
    u = 1.0
    x, t, alive, t_dead = np.array([3.0, 1.4]), 0.0, [True, True], [-1.0, -1.0]

    def rhs(_t, y):
        x1, x2 = y
        d1 = p["a1"] * x1 - p["b1"] * x1 * x2 - p["c1"] * x1 - p["v1"] * u
        d2 = p["b2"] * x1 * x2 - p["c2"] * x2 - p["v2"] * u
        return [d1 if alive[0] else 0.0, d2 if alive[1] else 0.0]

    # with v2 = 0 the predator equation is x2' = x2 (b2 x1 - c2): x2 stays positive for
    # ever (it only decays exponentially once the prey is gone), so it has no zero to find;
    # a solver with an absolute tolerance would report a spurious one near 1e-12
    can_die = [p["v1"] > 0, p["v2"] > 0]

    def event(i):
        def crossing(_t, y):
            return y[i] if alive[i] and can_die[i] else 1.0
        crossing.terminal, crossing.direction = True, -1
        return crossing

    def explode(_t, y):
        return 1e6 - max(y)
    explode.terminal = True

    while t < stop:
        sol = solve_ivp(rhs, (t, stop), x, method="DOP853", rtol=1e-12, atol=1e-12,
                        events=[event(0), event(1), explode])
        t, x = sol.t[-1], sol.y[:, -1].copy()
        hit = [i for i in (0, 1) if len(sol.t_events[i])]
        if len(sol.t_events[2]) or not hit:
            break
        i = hit[0]
        t = sol.t_events[i][0]
        x = sol.y_events[i][0].copy()
        x[i], alive[i], t_dead[i] = 0.0, False, t
    return t_dead, sol.y[:, : len(sol.t)]


@pytest.fixture(scope="module")
def fishing_table(fmu_paths):
    study = fishing_map_study()
    sweep = study.sweep(points=[{"predator_prey.v1": a, "predator_prey.v2": b} for a, b in REPORT_CASES])
    table = run_sweep(sweep, scheduler="serial", progress=False).table
    return table.set_index(["predator_prey.v1", "predator_prey.v2"])


def test_fishing_map_reproduces_the_report_cases(fishing_table):
    for v1, v2 in REPORT_CASES:
        row = fishing_table.loc[(v1, v2)]
        (prey, predator), _ = _reference_extinction(v1, v2)
        for simulated, reference in ((row["t_prey_extinct"], prey), (row["t_predator_extinct"], predator)):
            if reference < 0:
                assert simulated == -1.0, (v1, v2)
            else:
                assert simulated == pytest.approx(reference, abs=1e-3), (v1, v2)
    # what happens in each case (see docs/sweeps.md)
    assert fishing_table.loc[(0.1, 0.1), "t_predator_extinct"] == pytest.approx(67.878, abs=1e-2)
    assert fishing_table.loc[(0.0, 0.1), "t_predator_extinct"] == pytest.approx(106.463, abs=1e-2)
    # prey harvested, predators not: the prey dies out first, then the predators starve
    row = fishing_table.loc[(0.1, 0.0)]
    assert row["t_prey_extinct"] == pytest.approx(273.03, abs=1e-2) and row["t_predator_extinct"] == -1
    assert row["t_prey_extinct"] < row["t_predator_below_one"] < row["t_prey_extinct"] + 5
    # the smallest fishing: the oscillation grows, but nobody dies out within 600 months
    row = fishing_table.loc[(0.01, 0.01)]
    assert row["t_predator_extinct"] == -1 and row["t_prey_extinct"] == -1 and row["min_predator"] > 1
    assert row["status"] == "completed" and row["end_time"] == 600.0


def test_fishing_map_grid_holds_the_report_cases():
    study = fishing_map_study()
    values = [np.linspace(0, 0.1, 21)] * 2
    for case in REPORT_CASES:
        for v, grid in zip(case, values):
            assert np.min(np.abs(grid - v)) < 1e-12
    assert study.axes == ["predator_prey.v1=0:0.1:21", "predator_prey.v2=0:0.1:21"]

"""Cross-host agreement: our exported SSPs in libcosim (libcosimpy), a second C++ master.

libcosim is a fixed-step Jacobi master like orchestrate's ``jacobi``.  Measured
on quarter_car_step (8 s, h = 1 ms) and predator_prey (12 months, h = 0.01):
states and outputs that do not depend directly on an input agree to 7.5e-14.
libcosim samples outputs right after the step, before it sets the new inputs,
so an output with direct feedthrough (F_tyre on y_S, dx1 and dx2 on u) carries
the previous input at the rows where that input changed; everywhere else it
agrees to the same figure.
"""

from __future__ import annotations

import numpy as np
import pytest

from orchestrate import simulate
from orchestrate.ssp import export_ssp, load_ssp
from orchestrate.ssp.libcosim import LibcosimError, nanoseconds, run_libcosim
from tests.helpers.ssp import predator_prey_system, quarter_car_system

pytestmark = pytest.mark.libcosim

#: Bound on the difference of states and non-feedthrough outputs (measured 7.5e-14).
TOLERANCE = 1e-12

CAR = ["road_profile.y_S", "quarter_car.y_R", "quarter_car.v_R", "quarter_car.deflection",
       "quarter_car.F_tyre"]
FISH = ["fishing_input.u", "predator_prey.x1", "predator_prey.x2", "predator_prey.V",
        "predator_prey.dx1", "predator_prey.dx2"]


def _both(system, path, step, stop, variables):
    ssp = export_ssp(system, path, 0.0, stop, step, algorithm="jacobi")
    imported, _ = load_ssp(ssp)
    ours = simulate(imported, stop_time=stop, step_size=step, algorithm="jacobi", variables=variables, progress=False)
    return ours, run_libcosim(ssp, step, stop, variables)


def test_quarter_car_step_agrees_with_jacobi(fmu_paths, tmp_path):
    ours, theirs = _both(quarter_car_system(), tmp_path / "car.ssp", 1e-3, 1.5, CAR)
    assert np.array_equal(ours.time, theirs.time)
    for variable in CAR[:4]:
        assert np.max(np.abs(ours[variable] - theirs[variable])) <= TOLERANCE, variable
    assert np.ptp(ours["quarter_car.y_R"]) > 0.01  # the road stepped at 1 s and the wheel moved
    # F_tyre = c_R (y_S - y_R) with c_R = 2e4 N/m (parameter set "report"): libcosim's
    # value at row k holds y_S of row k-1 (the input before its update at t_k).
    c_R = 2e4
    y_S, y_R = ours["road_profile.y_S"], ours["quarter_car.y_R"]
    held = c_R * (y_S[:-1] - y_R[1:])
    assert np.max(np.abs(theirs["quarter_car.F_tyre"][1:] - held)) <= 1e-8
    changed = np.nonzero(np.diff(y_S))[0] + 1
    assert list(changed) == [1000]
    same = np.setdiff1d(np.arange(len(ours.time)), changed)
    assert np.max(np.abs(ours["quarter_car.F_tyre"][same] - theirs["quarter_car.F_tyre"][same])) <= 1e-8


def test_predator_prey_agrees_with_jacobi(fmu_paths, tmp_path):
    ours, theirs = _both(predator_prey_system(), tmp_path / "fish.ssp", 0.01, 3.0, FISH)
    assert np.array_equal(ours.time, theirs.time)
    for variable in FISH[:4]:
        assert np.max(np.abs(ours[variable] - theirs[variable])) <= TOLERANCE, variable
    assert np.ptp(ours["predator_prey.x1"]) > 0.5
    # u is constant, set once at initialization: the rates agree after row 0, where
    # libcosim reads them before u reached predator_prey.
    for variable in FISH[4:]:
        assert np.max(np.abs(ours[variable][1:] - theirs[variable][1:])) <= TOLERANCE, variable
        assert ours[variable][0] != theirs[variable][0]


def test_step_size_must_be_whole_nanoseconds():
    assert nanoseconds(1e-3) == 1_000_000
    assert nanoseconds(0.01) == 10_000_000
    with pytest.raises(LibcosimError, match="whole nanoseconds.*1e-10"):
        nanoseconds(1e-10)


def test_unknown_variable_is_named(fmu_paths, tmp_path):
    ssp = export_ssp(predator_prey_system(), tmp_path / "fish.ssp", 0.0, 0.1, 0.01)
    with pytest.raises(LibcosimError, match="predator_prey.*no variable 'x9'"):
        run_libcosim(ssp, 0.01, 0.1, ["predator_prey.x9"])


def test_a_start_time_other_than_the_ssps_is_refused(fmu_paths, tmp_path):
    ssp = export_ssp(predator_prey_system(), tmp_path / "fish.ssp", 0.0, 0.1, 0.01)
    with pytest.raises(LibcosimError, match="started .* at 0 s .*not at 0.05 s"):
        run_libcosim(ssp, 0.01, 0.1, ["predator_prey.x1"], start_time=0.05)

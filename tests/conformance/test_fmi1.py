"""FMI 1.0 Co-Simulation FMUs through the same instances as FMI 2 and 3 (``orchestrate.fmi1``).

``lag1`` (C, ``cfmu1/models/lag1``) is an FMI 1.0 CS first-order lag
``T dy/dt = u - y``, stepped exactly with u held, with an Integer step count ``n``
and a Boolean ``high = y > 0.5`` (an FMI 1.0 Boolean is a ``char``).
"""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from orchestrate import FMUError, OrchestrateError, System, simulate

T, X0 = 0.5, 2.0


def test_the_fmu_validates(fmi1_fmu):
    assert validate_fmu(str(fmi1_fmu("lag1"))) == []


def test_it_runs_alone_as_fmpy_runs_it_and_follows_the_exact_solution(fmi1_fmu):
    path = fmi1_fmu("lag1")
    system = System().add("lag", path, {"T": T, "x0": X0, "u": -1.0})
    result = simulate(system, stop_time=2.0, step_size=0.25, progress=False)
    theirs = simulate_fmu(str(path), stop_time=2.0, output_interval=0.25,
                          start_values={"T": T, "x0": X0, "u": -1.0}, output=["y", "n", "high"])
    assert np.array_equal(result.time, theirs["time"])
    for name in ("y", "n", "high"):
        assert np.array_equal(result[f"lag.{name}"], theirs[name].astype(float)), name
    exact = -1.0 + (X0 + 1.0) * np.exp(-result.time / T)
    assert np.max(np.abs(result["lag.y"] - exact)) < 1e-14
    assert result.info["tolerances"] == {"lag": None}


def test_it_couples_with_fmi2_fmus_in_both_directions(fmi1_fmu, c_fmu):
    # an FMI 2 gain (u = 0, so y = b) feeds the FMI 1 lag, whose outputs an FMI 2 echo takes
    system = (System().add("source", c_fmu("gain"), {"b": 0.2})
              .add("lag", fmi1_fmu("lag1"), {"T": T, "x0": X0})
              .add("echo", c_fmu("typed_echo")))
    system.connect("source.y", "lag.u").connect("lag.y", "echo.r_in")
    system.connect("lag.n", "echo.i_in").connect("lag.high", "echo.b_in")
    result = simulate(system, stop_time=2.0, step_size=0.1, progress=False)
    exact = 0.2 + (X0 - 0.2) * np.exp(-result.time / T)
    assert np.max(np.abs(result["lag.y"] - exact)) < 1e-14
    assert np.array_equal(result["echo.r_out"], result["lag.y"])
    assert np.array_equal(result["echo.i_out"], np.arange(len(result.time)))
    assert np.array_equal(result["echo.b_out"], (exact > 0.5).astype(float))
    assert set(np.unique(result["echo.b_out"])) == {0.0, 1.0}


def test_an_algorithm_that_needs_fmu_state_is_refused_in_one_line(fmi1_fmu):
    system = System().add("lag", fmi1_fmu("lag1"))
    with pytest.raises(OrchestrateError) as caught:
        simulate(system, stop_time=1.0, step_size=0.1, algorithm="adaptive", progress=False)
    assert str(caught.value) == ("algorithm 'adaptive' saves and restores FMU state, which lag cannot "
                                 "do: choose jacobi, gauss_seidel or breakpoints")


def test_a_parameter_the_fmu_refuses_fails_initialization_with_its_message(fmi1_fmu):
    system = System().add("lag", fmi1_fmu("lag1"), {"T": -1.0})
    with pytest.raises(FMUError) as caught:
        simulate(system, stop_time=1.0, step_size=0.1, progress=False)
    assert caught.value.call == "fmiInitializeSlave"
    assert "T must be positive" in str(caught.value)

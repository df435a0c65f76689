"""C FMUs that end the run, close an algebraic loop, or produce non-finite values.

- ``counter`` ends the run at t_end (fmi2Discard with fmi2Terminated): orchestrate
  keeps the point at its last successful time, as ``fmpy.simulate_fmu`` does, with the
  values exchanged there (an instance it feeds holds its last outputs on that row too).
- two ``gain`` FMUs (y = k u + b, direct feedthrough) wired into each other form an
  algebraic loop: it is named, and initialization reaches the analytic fixed point.
- values that overflow stop the run with an error naming instance, variable and time.
"""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import simulate_fmu

from orchestrate import System, simulate
from orchestrate.errors import NonFiniteValueError, OrchestrateError, OrchestrateWarning

from .gain_loop import gain_loop


@pytest.mark.parametrize("output_interval", [None, 0.5])
def test_the_point_where_an_fmu_ends_the_run_is_kept_as_fmpy_keeps_it(c_fmu, output_interval):
    path = c_fmu("counter")
    reference = simulate_fmu(str(path), stop_time=2.0, step_size=0.3,
                             start_values={"rate": 2.0, "t_end": 1.0})
    system = System().add("counter", path, parameters={"rate": 2.0, "t_end": 1.0})
    result = simulate(system, stop_time=2.0, step_size=0.3, output_interval=output_interval)
    assert result.status == "terminated" and "counter ended the simulation at t = 1" in result.message
    assert result.info["end_time"] == reference["time"][-1] == 1.0
    assert result.time[-1] == 1.0
    last = dict(zip(result.columns, result.values[-1]))
    assert last["counter.y"] == reference["y"][-1] == 2.0
    assert last["counter.n"] == reference["n"][-1]
    if output_interval is None:  # every communication point, as fmpy records them
        assert np.array_equal(result.time, reference["time"])
        assert np.array_equal(result.values[:, result.columns.index("counter.y")], reference["y"])


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss_seidel"])
def test_the_values_are_exchanged_where_an_fmu_ends_the_run(c_fmu, algorithm):
    # counter ends the run at t_end = 1.0, inside the step from 0.9 to 1.2; the echo passes
    # its inputs straight through, so on every row, the last one too, it holds counter's outputs
    path = c_fmu("counter")
    reference = simulate_fmu(str(path), stop_time=2.0, step_size=0.3,
                             start_values={"rate": 2.0, "t_end": 1.0})
    system = System().add("counter", path, parameters={"rate": 2.0, "t_end": 1.0})
    system.add("echo", c_fmu("typed_echo"))
    system.connect("counter.y", "echo.r_in").connect("counter.n", "echo.i_in")
    result = simulate(system, stop_time=2.0, step_size=0.3, algorithm=algorithm, progress=False)
    assert result.status == "terminated" and result.time[-1] == 1.0
    assert result["echo.r_out"][-1] == result["counter.y"][-1] == reference["y"][-1] == 2.0
    assert result["echo.i_out"][-1] == result["counter.n"][-1] == reference["n"][-1]
    if algorithm == "jacobi":  # the exchange makes every row's echo its source's value
        assert np.array_equal(result["echo.r_out"], result["counter.y"])


def test_a_non_finite_value_at_the_termination_point_stops_the_run_keeping_the_points_before(c_fmu):
    # y = rate t: 1.53e308 at t = 0.9, the last grid point; 1.7e308 x 1.1 overflows at t_end = 1.1
    system = System().add("counter", c_fmu("counter"), parameters={"rate": 1.7e308, "t_end": 1.1})
    with pytest.raises(NonFiniteValueError, match=r"counter\.y is inf at t = 1\.1") as error:
        simulate(system, stop_time=2.0, step_size=0.3, progress=False)
    partial = error.value.result
    assert partial.status == "failed" and partial.info["end_time"] == pytest.approx(0.9)
    assert np.allclose(partial.time, [0.0, 0.3, 0.6, 0.9])
    assert np.allclose(partial["counter.y"], 1.7e308 * partial.time, rtol=1e-15)


def test_an_algebraic_loop_is_named_and_initializes_to_its_fixed_point(c_fmu):
    k1, b1, k2, b2 = 0.5, 1.0, -1.5, 2.0
    with pytest.warns(OrchestrateWarning, match=r"algebraic loop g2\.y -> g1\.u -> g1\.y -> g2\.u -> g2\.y"):
        result = simulate(gain_loop(c_fmu("gain"), k1, b1, k2, b2), stop_time=1.0, step_size=0.1)
    assert result.info["algebraic_loops"] == ["g2.y -> g1.u -> g1.y -> g2.u -> g2.y"]
    y1 = (k1 * b2 + b1) / (1 - k1 * k2)       # y1 = k1 (k2 y1 + b2) + b1
    y2 = k2 * y1 + b2
    first = dict(zip(result.columns, result.values[0]))
    assert first["g1.y"] == pytest.approx(y1, rel=1e-11)
    assert first["g2.y"] == pytest.approx(y2, rel=1e-11)
    # a fixed point stays one while stepping (the loop's one-step delay changes nothing)
    assert np.allclose(result.values, result.values[0], rtol=1e-11, atol=0)


def test_an_algebraic_loop_that_does_not_converge_is_an_error_naming_it(c_fmu):
    with pytest.warns(OrchestrateWarning), \
            pytest.raises(OrchestrateError, match=r"algebraic loop g2\.y -> g1\.u -> g1\.y -> g2\.u -> "
                                                  r"g2\.y did not converge at t = 0.*loop gain below 1"):
        simulate(gain_loop(c_fmu("gain"), 2.0, 1.0, -1.0, 0.0), stop_time=1.0, step_size=0.1)


def lag_into_gains(c_fmu) -> System:
    """lag (x0 = 0, u = 1, T = 1) -> g1 (y = 1e308 u) -> g2 (y = 10 u): g2 overflows once lag.y > 0.1."""
    s = System()
    s.add("lag", c_fmu("first_order_lag"), parameters={"u": 1.0, "T": 1.0, "x0": 0.0})
    s.add("g1", c_fmu("gain"), parameters={"k": 1e308})
    s.add("g2", c_fmu("gain"), parameters={"k": 10.0})
    s.connect("lag.y", "g1.u")
    s.connect("g1.y", "g2.u")
    return s


def test_the_first_inf_stops_the_run_naming_instance_variable_and_time(c_fmu):
    with pytest.raises(NonFiniteValueError, match=r"g2\.y is inf at t = 0\.2") as error:
        simulate(lag_into_gains(c_fmu), stop_time=1.0, step_size=0.1)
    # lag.y = 1 - exp(-t) passes 0.1 at t = 0.105: the points before are kept, all finite
    partial = error.value.result
    assert partial.status == "failed"
    assert np.allclose(partial.time, [0.0, 0.1])
    assert np.all(np.isfinite(partial.values))


def test_an_input_overflowed_by_a_connection_factor_is_named(c_fmu):
    # lag.y = 3 (1 - exp(-t)) passes 1.8 (1e308 x 1.8 overflows) at t = 0.916
    s = System()
    s.add("lag", c_fmu("first_order_lag"), parameters={"u": 3.0, "T": 1.0, "x0": 0.0})
    s.add("g1", c_fmu("gain"))
    s.connect("lag.y", "g1.u", factor=1e308)
    with pytest.raises(NonFiniteValueError, match=r"g1\.u is inf at t = 1:"):
        simulate(s, stop_time=2.0, step_size=0.1)


def test_a_step_larger_than_the_run_is_warned_of(c_fmu):
    system = System().add("lag", c_fmu("first_order_lag"))
    with pytest.warns(OrchestrateWarning, match=r"step size 1 is larger than the run from 0 to 0\.5"):
        result = simulate(system, stop_time=0.5, step_size=1.0)
    assert list(result.time) == [0.0, 0.5]

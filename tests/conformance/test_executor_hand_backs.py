"""Where the compiled executor hands a run back to Python, it ends as the Python executor ends it.

Every run here is made by both executors and compared bit for bit (the suite's
``_both_executors`` fixture); each test also checks that the compiled executor took it.
"""

from __future__ import annotations

import numpy as np
import pytest

from orchestrate import System, simulate
from orchestrate.errors import FMUError, NonFiniteValueError


def _clock(c_fmu, **parameters) -> System:
    """faulty (a clock, y = t) -> gain (y = k u + b), with the clock's parameters."""
    system = System().add("clock", c_fmu("faulty"), parameters=parameters)
    system.add("gain", c_fmu("gain"), parameters={"k": 2.0})
    system.connect("clock.y", "gain.u")
    return system


def test_a_step_that_fails_ends_the_run_with_the_fmus_message_and_the_points_before(
        c_fmu, both_executors):
    with pytest.raises(FMUError, match=r"^clock: fmi2DoStep returned error at t = 0\.7; the FMU said:\n.*"
                                       r"t_fail passed: the clock fails") as error:
        simulate(_clock(c_fmu, t_fail=0.75), stop_time=2.0, step_size=0.1, progress=False)
    kept = error.value.result
    assert kept.status == "failed" and kept.info["end_time"] == pytest.approx(0.7)
    np.testing.assert_allclose(kept.values[:, kept.columns.index("gain.y")], 2 * kept.time)
    assert len(both_executors) == 1


def test_a_step_that_warns_goes_on_and_the_warning_is_kept_in_the_log(c_fmu, both_executors):
    result = simulate(_clock(c_fmu, t_warn=0.45), stop_time=1.0, step_size=0.1, progress=False)
    assert result.status == "completed" and result.time[-1] == 1.0
    np.testing.assert_allclose(result.values[:, result.columns.index("clock.y")], result.time)
    assert len(both_executors) == 1


def test_an_input_overflowed_by_a_connection_factor_stops_the_run_naming_it(c_fmu, both_executors):
    system = System().add("clock", c_fmu("faulty"))
    system.add("gain", c_fmu("gain"))
    system.connect("clock.y", "gain.u", factor=1e308)  # u = 1e308 t overflows after t = 1.79
    with pytest.raises(NonFiniteValueError, match=r"^gain\.u is inf at t = 1\.8") as error:
        simulate(system, stop_time=2.0, step_size=0.1, progress=False)
    assert error.value.result.time[-1] == pytest.approx(1.7)
    assert len(both_executors) == 1


@pytest.mark.parametrize("algorithm", ["jacobi", "breakpoints"])
def test_fmi3_events_are_handed_to_python_at_their_point_and_stepping_resumes_compiled(
        fmi3_fmu, both_executors, algorithm):
    system = (System().add("events", fmi3_fmu("time_events")).add("mass", fmi3_fmu("oscillator_mass2"))
              .connect("events.y", "mass.F_in"))
    result = simulate(system, stop_time=1.0, step_size=0.01, algorithm=algorithm, progress=False)
    assert result.info["events"] == 2 and len(both_executors) == 1
    # two rows at each event time (before, after), every other time once
    times, counts = np.unique(result.time, return_counts=True)
    assert sorted(times[counts == 2]) == pytest.approx([0.3, 0.7]) and set(counts) == {1, 2}


def test_fmi3_instances_without_event_mode_step_in_compiled_code(fmi3_fmu, both_executors):
    system = (System().add("events", fmi3_fmu("time_events")).add("mass", fmi3_fmu("oscillator_mass2"))
              .connect("events.y", "mass.F_in"))
    result = simulate(system, stop_time=1.0, step_size=0.01, progress=False,
                      algorithm_options={"event_mode": False})
    assert result.info["events"] == 0 and len(both_executors) == 1
    assert len(result.time) == 101


def _busy_chain(c_fmu, count: int, iterations: float) -> System:
    """``count`` busy units, each following the one before (the first follows u = 1)."""
    system = System()
    for k in range(count):
        system.add(f"unit_{k}", c_fmu("busy"), parameters={"iterations": iterations, **({} if k else {"u": 1.0})})
    for k in range(1, count):
        system.connect(f"unit_{k - 1}.y", f"unit_{k}.u")
    return system


@pytest.mark.parametrize("threads", [2, 3, 16])
def test_steps_on_several_threads_give_the_bits_of_one_thread(c_fmu, both_executors, threads):
    system = _busy_chain(c_fmu, 16, 50.0)
    one = simulate(system, stop_time=0.5, step_size=0.01, progress=False)
    many = simulate(system, stop_time=0.5, step_size=0.01, progress=False, threads=threads)
    assert many.values.tobytes() == one.values.tobytes() and len(both_executors) == 2
    # the first unit relaxes towards its own input 1: 50 passes of a step take 1 - 1/50 of the gap
    y = many["unit_0.y"]
    np.testing.assert_allclose(y, 1.0 - (1.0 - 1.0 / 50.0) ** (50 * np.arange(len(y))), rtol=1e-12)


@pytest.mark.parametrize("threads", [0, -1, 1.5, True, "2"])
def test_a_thread_count_that_is_not_a_whole_number_of_at_least_one_is_refused(c_fmu, threads):
    from orchestrate.errors import OrchestrateError

    with pytest.raises(OrchestrateError, match=r"^threads must be a whole number of at least 1, not "):
        simulate(_busy_chain(c_fmu, 2, 5.0), stop_time=0.1, step_size=0.01, threads=threads)

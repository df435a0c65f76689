"""The compiled executor against the Python one: the same results bit for bit, the same errors.

The Python executor is the reference (orchestrate.plan); every run here that the compiled
executor takes is made again by the Python one through the ``both_executors`` fixture
(tests/helpers/executors.py), which asserts that the two agree exactly.
"""

from __future__ import annotations

import pytest

from orchestrate import simulate
from orchestrate.errors import OrchestrateError, OrchestrateWarning
from orchestrate.execution import Execution
from orchestrate.experiment import Experiment
from tests.helpers.executors import assert_same_result
from tests.helpers.systems import car_system, step_road


def _scenario_ids() -> list[str]:
    from orchestrate.course.scenarios import scenarios

    return list(scenarios())


@pytest.mark.parametrize("scenario_id", _scenario_ids())
def test_every_case_of_every_scenario_runs_compiled_and_gives_the_python_executors_bits(
        fmu_paths, scenario_id):
    from orchestrate.course.scenarios import get_scenario

    for case in get_scenario(scenario_id).cases():
        compiled = simulate(case.system, case.experiment, progress=False, executor="compiled")
        reference = simulate(case.system, case.experiment, progress=False, executor="python")
        assert_same_result(compiled, reference)


@pytest.mark.parametrize("algorithm", ["jacobi", "breakpoints"])
@pytest.mark.parametrize("output_interval", [None, 0.0125, 0.35])
def test_the_quarter_car_on_a_step_road_is_the_same_with_both_executors(
        fmu_paths, both_executors, algorithm, output_interval):
    # the step at 0.1234 s is off the grid: breakpoints lands on it, jacobi hands that step to
    # Python (which warns of it, once) and takes the others in compiled code
    system = car_system(step_road(0.1234, 0.5))
    with pytest.warns(OrchestrateWarning) if algorithm == "jacobi" else _no_warning():
        result = simulate(system, stop_time=1.0, step_size=0.01, algorithm=algorithm,
                          output_interval=output_interval, progress=False)
    assert len(both_executors) == 1
    assert result.info["fmu_steps"] == 2 * (100 + (algorithm == "breakpoints"))  # one more point: 0.1234


class _no_warning:
    def __enter__(self):
        import warnings

        self._catch = warnings.catch_warnings()
        self._catch.__enter__()
        warnings.simplefilter("error", OrchestrateWarning)

    def __exit__(self, *exc):
        return self._catch.__exit__(*exc)


def test_a_recording_over_many_chunks_and_calls_is_the_same(fmu_paths, both_executors, monkeypatch):
    import orchestrate.plan
    from orchestrate.observers import Recorder

    monkeypatch.setattr(Recorder, "CHUNK_ROWS", 37)  # the compiled run hands back every 37 rows
    monkeypatch.setattr(orchestrate.plan, "POINTS_PER_CALL", 11)
    result = simulate(car_system(step_road(0.1, 0.6)), stop_time=1.0, step_size=1e-3, progress=False)
    assert len(both_executors) == 1 and len(result.time) == 1001


def test_the_executor_is_chosen_by_name_or_refused_with_the_choices(fmu_paths, monkeypatch):
    system = car_system(step_road(0.1, 0.6))
    with pytest.raises(OrchestrateError, match=r"^executor is 'fast': choose auto, python, compiled$"):
        simulate(system, stop_time=0.1, step_size=0.01, executor="fast")
    monkeypatch.setenv("ORCHESTRATE_EXECUTOR", "c")
    with pytest.raises(OrchestrateError, match=r"^\$ORCHESTRATE_EXECUTOR is 'c': choose"):
        simulate(system, stop_time=0.1, step_size=0.01)
    monkeypatch.setenv("ORCHESTRATE_EXECUTOR", "python")
    execution = Execution(system.check(), Experiment(stop_time=0.1, step_size=0.01))
    execution.run()
    assert not execution.compiled


@pytest.mark.parametrize("algorithm, reason", [
    ("gauss_seidel", "algorithm 'gauss_seidel' runs in Python"),
    ("adaptive", "algorithm 'adaptive' runs in Python"),
])
def test_compiled_refuses_what_its_plan_does_not_cover_naming_it(fmu_paths, algorithm, reason):
    with pytest.raises(OrchestrateError, match=f"^the compiled executor cannot run this system: {reason}; "
                                               "run it with executor='auto' or 'python'$"):
        simulate(car_system(step_road(0.1, 0.6)), stop_time=0.1, step_size=0.01, algorithm=algorithm,
                 executor="compiled")


def test_auto_runs_in_python_what_the_plan_does_not_cover_with_the_same_results(fmu_paths):
    from orchestrate.observers import Observer

    class Times(Observer):
        def __init__(self):
            self.times = []

        def step_complete(self, t):
            self.times.append(t)

    watched = Times()
    execution = Execution(car_system(step_road(0.1, 0.6)).check(),
                          Experiment(stop_time=0.1, step_size=0.01), observers=[watched])
    result = execution.run()
    assert not execution.compiled and watched.times == list(result.time[1:])


def test_an_observer_told_only_of_the_start_and_the_end_leaves_the_steps_compiled(fmu_paths, both_executors):
    from orchestrate.observers import Observer

    class Span(Observer):
        def simulation_initialized(self, ports, start, stop, step_size):
            self.start = start

        def simulation_finished(self, t):
            self.end = t

    span = Span()
    simulate(car_system(step_road(0.1, 0.6)), stop_time=0.5, step_size=0.01, observers=[span], progress=False)
    assert (span.start, span.end) == (0.0, 0.5) and len(both_executors) == 1


def test_without_its_library_orchestrate_says_so_once_and_steps_in_python(fmu_paths, monkeypatch):
    import warnings

    import orchestrate.compiled as compiled

    monkeypatch.setattr(compiled, "_installed_library", lambda: None)
    compiled.library.cache_clear()
    try:
        system = car_system(step_road(0.1, 0.6))
        with pytest.warns(OrchestrateWarning, match=r"^orchestrate's compiled executor is not available: "
                                                    r"it was not built .*python orchestrate/compiled/build.py$"):
            first = simulate(system, stop_time=0.2, step_size=0.01, progress=False)
        with warnings.catch_warnings():
            warnings.simplefilter("error", OrchestrateWarning)  # said once
            again = simulate(system, stop_time=0.2, step_size=0.01, progress=False)
        with pytest.raises(OrchestrateError, match="its library is not built"):
            simulate(system, stop_time=0.2, step_size=0.01, executor="compiled")
    finally:
        compiled.library.cache_clear()
    assert_same_result(again, first)

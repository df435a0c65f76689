"""Errors a user meets: every validation problem at once, missing and unusable FMU files,
an FMU that fails mid-run, an FMU that ends the run the FMI way, refused parameters.

The broken FMU files are written by tests/helpers/broken_fmus.py; the FMU
that fails mid-run is built here from a copy of the runtime whose fmi2DoStep logs an
error and raises from t = 2 s on.
"""

from __future__ import annotations

import atexit
import shutil
import tempfile
from pathlib import Path

import numpy as np
import pytest

from tests.helpers.broken_fmus import write_broken_fmus
from fmus import fmu_path
from fmus.build import RUNTIME_DIR, build_unit
from orchestrate import FMUError, Problem, System, ValidationError, simulate
from orchestrate.execution import Execution
from orchestrate.experiment import Experiment
from orchestrate.fmu import FMUFile, Slave

DATA = write_broken_fmus(Path(tempfile.mkdtemp(prefix="broken_fmus_")))
atexit.register(shutil.rmtree, DATA, True)
FAIL_AT = 2.0  # s


def _units(system: System) -> System:
    system.add("road_profile", fmu_path("road_profile"))
    system.add("quarter_car", fmu_path("quarter_car"), parameter_set="report")
    system.add("predator_prey", fmu_path("predator_prey"), parameter_set="report_text")
    system.add("fishing_input", fmu_path("fishing_input"))
    return system


#: connection -> (words its problems must contain); valid connections map to None.
CONNECTIONS = {
    ("road_profile.y_S", "quarter_car.y_S"): None,
    ("road_profile.dy_S", "quarter_car.dy_S"): None,
    ("fishing_input.u", "predator_prey.u"): None,
    ("road_profile.y_S", "nobody.u"): [["sink 'nobody.u'", "no instance 'nobody'", "instances are"]],
    ("road_profile.height", "quarter_car.dy_S"): [["road_profile", "'height'", "its outputs are y_S"]],
    ("road_profile.y_S", "quarter_car.y_R"): [["sink quarter_car.y_R", "output",
                                               "connect an output to an input"]],
    ("quarter_car.y_S", "quarter_car.dy_S"): [["source quarter_car.y_S", "input",
                                               "connect an output to an input"],
                                              ["unit mismatch"]],
    ("quarter_car.y_R", "quarter_car.y_S"): [["quarter_car.y_S", "already fed by road_profile.y_S",
                                              "an input takes one connection"]],
    ("predator_prey.x1", "quarter_car.fixed_body"): [["quarter_car.fixed_body", "parameter",
                                                      "connect an output to an input"],
                                                     ["type mismatch", "Real", "Boolean",
                                                      "same type"]],
    ("predator_prey.prey_extinct", "predator_prey.u"): [["type mismatch", "Boolean", "Real",
                                                         "same type"]],
    ("road_profile.t_next", "quarter_car.y_S"): [["unit mismatch", "road_profile.t_next", " s",
                                                  "quarter_car.y_S", " m", "same unit"]],
    ("road_profile", "quarter_car.y_S"): [["'road_profile'", "instance.variable"]],
}

#: instance -> (FMU file, words of its problem)
BROKEN_FILES = {
    "ghost": (DATA / "does_not_exist.fmu", ["does_not_exist.fmu", "does not exist", "build_fmus.py"]),
    "old": (DATA / "fmi1_cosimulation.fmu", ["fmi1_cosimulation.fmu", "no binary for this platform",
                                             "neither binaries nor sources", "export the FMU"]),
    "me": (DATA / "model_exchange_only.fmu", ["model_exchange_only.fmu", "no binary for this platform",
                                             "neither binaries nor sources"]),
    "text": (DATA / "not_a_zip.fmu", ["not_a_zip.fmu", "not an FMU", "zip"]),
}


def broken_system() -> System:
    system = _units(System())
    system.instances["quarter_car"].parameters.update({"m_X": 1.0, "m_R": "heavy"})
    for name, (path, _) in BROKEN_FILES.items():
        system.add(name, path)
    system.add("second_prey", fmu_path("predator_prey"), parameter_set="no_such_set")
    for source, sink in CONNECTIONS:
        system.connect(source, sink)
    system.connect("old.y", "quarter_car.dy_S")  # an unusable FMU's variables are not re-reported
    return system


def _assert_reported(problems: list[Problem], where: str, words: list[str]) -> None:
    texts = [p.message for p in problems if p.where == where]
    assert any(all(w in f"{where}: {t}" for w in words) for t in texts), (where, words, texts)


def test_validate_reports_every_problem_at_once(fmu_paths):
    system = broken_system()
    problems = system.validate()  # returns, never raises
    assert all(isinstance(p, Problem) for p in problems)
    by_where = {p.where for p in problems}
    for (source, sink), expected in CONNECTIONS.items():
        where = f"{source} -> {sink}"
        if expected is None:
            assert where not in by_where, f"valid connection {where} reported"
        else:
            for words in expected:
                _assert_reported(problems, where, words)
    for name, (_, words) in BROKEN_FILES.items():
        _assert_reported(problems, name, words)
    _assert_reported(problems, "quarter_car.m_X", ["no variable 'm_X'", "its parameters are", "m_R"])
    _assert_reported(problems, "quarter_car.m_R", ["needs a number", "'heavy'"])
    _assert_reported(problems, "second_prey", ["no_such_set", "report_text"])
    expected_count = sum(len(v) for v in CONNECTIONS.values() if v) + len(BROKEN_FILES) + 3
    assert len(problems) == expected_count + 1  # + old.y -> quarter_car.dy_S feeds dy_S twice

    with pytest.raises(ValidationError) as caught:
        system.check()
    assert caught.value.problems == problems
    with pytest.raises(ValidationError) as caught:
        simulate(system, stop_time=1.0, step_size=0.1)
    message = str(caught.value)
    assert f"{len(problems)} problem(s)" in message
    assert all(str(p) in message for p in problems)


def test_a_valid_system_has_no_problems(fmu_paths):
    system = _units(System())
    for (source, sink), expected in CONNECTIONS.items():
        if expected is None:
            system.connect(source, sink)
    assert system.validate() == []


def test_a_missing_fmu_file_is_named_with_the_fix(fmu_paths, tmp_path):
    system = System().add("car", tmp_path / "nowhere" / "quarter_car.fmu")
    with pytest.raises(ValidationError) as caught:
        simulate(system, stop_time=1.0, step_size=0.1)
    (problem,) = caught.value.problems
    assert problem.where == "car"
    assert "nowhere/quarter_car.fmu" in problem.message and "does not exist" in problem.message
    assert "build_fmus.py" in problem.message


def test_an_empty_system_and_duplicate_names(fmu_paths):
    assert [p.where for p in System().validate()] == ["system"]
    system = System().add("car", fmu_path("quarter_car"))
    with pytest.raises(ValidationError, match="unique instance name"):
        system.add("car", fmu_path("quarter_car"))


# -- failures during a run -----------------------------------------------------------------

def _patched_car(tmp_path_factory, folder: str, edits: list[tuple[str, str]]) -> Path:
    """quarter_car built from a copy of the runtime in which each anchor (found once in
    fmi_slave.py) is replaced by its new text."""
    root = tmp_path_factory.mktemp(folder)
    runtime = root / "runtime"
    shutil.copytree(RUNTIME_DIR, runtime, ignore=shutil.ignore_patterns("__pycache__"))
    source = (runtime / "fmi_slave.py").read_text()
    for anchor, new in edits:
        assert source.count(anchor) == 1
        source = source.replace(anchor, new)
    (runtime / "fmi_slave.py").write_text(source)
    return build_unit("quarter_car", root / "out", runtime_dir=runtime).path


STEP = "        try:\n            ok = self.model.step(current_time, step_size)"


@pytest.fixture(scope="session")
def failing_car(fmu_paths, tmp_path_factory) -> Path:
    """quarter_car whose fmi2DoStep logs an error and raises from t = FAIL_AT on."""
    injected = (f"        if current_time >= {FAIL_AT!r} - 1e-9:\n"
                "            self.log(f'deliberate failure at t = {current_time!r}', Fmi2Status.error)\n"
                "            raise RuntimeError('deliberate failure')\n")
    return _patched_car(tmp_path_factory, "failing_car", [(STEP, injected + STEP)])


def _car_on_road(car: Path, name: str = "wheel") -> System:
    system = System()
    system.add("road_profile", fmu_path("road_profile"))
    system.add(name, car, parameter_set="report")
    system.connect("road_profile.y_S", f"{name}.y_S")
    return system


def test_an_fmu_failing_mid_run_raises_fmuerror_with_the_partial_result(failing_car, monkeypatch):
    # the failure is in the unit's Python step, which the front end's C step of the car bypasses
    monkeypatch.setenv("FMU_COURSE_PURE_PYTHONFMU", "1")
    with pytest.raises(FMUError) as caught:
        simulate(_car_on_road(failing_car), stop_time=8.0, step_size=1e-3)
    error = caught.value
    assert error.instance == "wheel"  # the instance, not the model
    assert error.call == "fmi2DoStep"
    assert error.time == FAIL_AT
    assert error.status in ("error", "fatal")
    assert any(f"deliberate failure at t = {FAIL_AT!r}" in m.message for m in error.messages)
    text = str(error)
    assert "wheel" in text and "fmi2DoStep" in text and "t = 2" in text and "deliberate failure" in text
    partial = error.result
    assert partial.status == "failed"
    assert partial.time[-1] == FAIL_AT and len(partial.time) == 2001
    healthy = simulate(_car_on_road(fmu_path("quarter_car")), stop_time=FAIL_AT, step_size=1e-3)
    assert partial.columns == healthy.columns
    np.testing.assert_array_equal(partial.values, healthy.values)  # everything up to the failure
    # the process is still fine: the same FMU runs again up to its failure
    again = simulate(_car_on_road(failing_car), stop_time=1.5, step_size=1e-3)
    assert again.status == "completed"


@pytest.fixture(scope="session")
def failing_reads_car(fmu_paths, tmp_path_factory) -> Path:
    """quarter_car whose fmi2GetReal fails once its steps have reached t = FAIL_AT."""
    read = "    def get_real(self, vrs: list[int]) -> list[float]:\n"
    failure = (f"        if getattr(self, 'reached', 0.0) >= {FAIL_AT!r} - 1e-9:\n"
               "            self.log('deliberate read failure', Fmi2Status.error)\n"
               "            raise RuntimeError('deliberate read failure')\n")
    return _patched_car(tmp_path_factory, "failing_reads_car", [
        (STEP, "        self.reached = current_time + step_size\n" + STEP), (read, read + failure)])


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss_seidel", "breakpoints"])
def test_a_failing_read_mid_run_names_the_time_it_was_made(failing_reads_car, algorithm, monkeypatch):
    # the read fails in the unit's Python get_real, which only the pure-pythonfmu path enters
    monkeypatch.setenv("FMU_COURSE_PURE_PYTHONFMU", "1")
    with pytest.raises(FMUError) as caught:
        simulate(_car_on_road(failing_reads_car), stop_time=8.0, step_size=1e-3, algorithm=algorithm)
    error = caught.value
    assert error.instance == "wheel" and error.call == "fmi2GetReal"
    assert error.time == pytest.approx(FAIL_AT, abs=1e-12)
    assert "t = 2" in str(error)
    assert error.result.time[-1] == pytest.approx(FAIL_AT - 1e-3, abs=1e-12)


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss_seidel", "breakpoints", "adaptive"])
def test_every_instance_names_the_time_the_algorithm_reached(fmu_paths, algorithm):
    execution = Execution(_car_on_road(fmu_path("quarter_car")).check(),
                          Experiment(stop_time=1.0, step_size=0.01, algorithm=algorithm), progress=False)
    execution.initialize()
    try:
        t = execution.start_time
        assert [s.time for s in execution.slaves.values()] == [t, t]
        for _ in range(5):
            t = execution.algorithm.advance(t, execution.stop_time)
            assert [s.time for s in execution.slaves.values()] == pytest.approx([t, t], abs=1e-12)
        assert t > 0.04
    finally:
        execution.close()


REFUSED = 1234.5  # the value the refusing car rejects
POISON = 777.0  # the value after which the refusing car's reads fail


@pytest.fixture(scope="session")
def refusing_car(fmu_paths, tmp_path_factory) -> Path:
    """quarter_car whose fmi2SetReal refuses REFUSED, and whose fmi2GetReal fails once
    POISON has been set."""
    write = "    def set_real(self, vrs: list[int], values: list[float]) -> None:\n"
    read = "    def get_real(self, vrs: list[int]) -> list[float]:\n"
    refuse = (f"        if {REFUSED!r} in values:\n"
              "            self.log('deliberate refusal of a set', Fmi2Status.error)\n"
              "            raise RuntimeError('deliberate refusal')\n"
              f"        self.poisoned = {POISON!r} in values\n")
    fail = ("        if getattr(self, 'poisoned', False):\n"
            "            self.log('deliberate failure of a get', Fmi2Status.error)\n"
            "            raise RuntimeError('deliberate failure')\n")
    return _patched_car(tmp_path_factory, "refusing_car", [(write, write + refuse), (read, read + fail)])


def _failure_by_name(car: Path, action) -> FMUError:
    """The FMUError that ``action(slave)`` raises on a fresh instance of ``car`` set up at t = 0.5."""
    slave = Slave(FMUFile(car), "wheel")
    try:
        slave.setup_experiment(0.5)
        slave.set({"m_R": 40.0})
        assert slave.get(["m_R"]) == {"m_R": 40.0}
        with pytest.raises(FMUError) as caught:
            action(slave)
        return caught.value
    finally:
        slave.free()


def test_a_failing_set_or_get_by_name_raises_fmuerror(refusing_car, monkeypatch):
    # set/get by name reach the unit's Python set_real/get_real on the pure-pythonfmu path only
    monkeypatch.setenv("FMU_COURSE_PURE_PYTHONFMU", "1")
    refused = _failure_by_name(refusing_car, lambda slave: slave.set({"m_R": REFUSED}))
    failed = _failure_by_name(refusing_car, lambda slave: (slave.set({"m_R": POISON}), slave.get(["m_R"])))
    for error, call, said in ((refused, "fmi2SetReal", "deliberate refusal of a set"),
                              (failed, "fmi2GetReal", "deliberate failure of a get")):
        assert (error.instance, error.call, error.time) == ("wheel", call, 0.5)
        assert error.status in ("error", "fatal")
        assert any(said in m.message for m in error.messages)
        assert "wheel" in str(error) and call in str(error) and "t = 0.5" in str(error)


def test_an_fmu_ending_the_run_the_fmi_way_keeps_the_results(fmu_paths):
    """predator_prey past max_population: fmi2Discard + terminated -> status 'terminated'."""
    def system(limit: float) -> System:
        s = System()
        s.add("fishing_input", fmu_path("fishing_input"), parameters={"kind": "constant", "value": 1.0})
        s.add("predator_prey", fmu_path("predator_prey"), parameter_set="report_text",
              parameters={"max_population": limit})
        s.connect("fishing_input.u", "predator_prey.u")
        return s

    free = simulate(system(1e6), stop_time=12.0, step_size=0.01)
    limit = 0.5 * (6.0 + free["predator_prey.x1"].max())  # reached on the way up
    ended = simulate(system(limit), stop_time=12.0, step_size=0.01)
    assert ended.status == "terminated"
    assert "max_population" in ended.message and "predator_prey" in ended.message
    n = len(ended.time)
    assert 10 < n < len(free.time)
    np.testing.assert_array_equal(ended.time, free.time[:n])
    np.testing.assert_array_equal(ended.values, free.values[:n])
    assert ended["predator_prey.x1"].max() <= limit < free["predator_prey.x1"][n]
    assert ended.info["end_time"] == ended.time[-1]


def test_a_refused_parameter_names_itself(fmu_paths):
    system = _car_on_road(fmu_path("quarter_car"), name="quarter_car")
    system.set("quarter_car.m_R", -1.0)
    with pytest.raises(FMUError) as caught:
        simulate(system, stop_time=1.0, step_size=1e-3)
    assert caught.value.call == "fmi2ExitInitializationMode"
    assert caught.value.instance == "quarter_car"
    assert any("m_R" in m.message for m in caught.value.messages)


@pytest.mark.parametrize("values", [
    {"quarter_car.c_A": 20000.0, "road_profile.speed": 10.0},          # one of the set's, one new
    {"quarter_car.m_R": "heavy", "quarter_car.m_X": 1.0},               # wrong type, unknown name
    {"quarter_car.y_S": 0.1, "road_profile.kind": "sine", "quarter_car.a_A": 1.0},  # fed, output
    {"car.c_A": 1.0},                                                    # unknown instance
])
def test_with_values_checks_as_a_check_of_the_changed_copy(fmu_paths, values):
    import copy

    system = _car_on_road(fmu_path("quarter_car"), name="quarter_car")
    system.set("road_profile.speed", 20.0)
    checked = system.check()
    before = copy.deepcopy(checked.start_values)
    changed = copy.deepcopy(system)
    try:
        for reference, value in values.items():
            changed.set(reference, value)
        expected = changed.check()
    except ValidationError as error:
        with pytest.raises(ValidationError) as caught:
            checked.with_values(values)
        assert str(caught.value) == str(error) and caught.value.problems == error.problems
    else:
        again = checked.with_values(values)
        assert again.start_values == expected.start_values
        assert [list(v) for v in again.start_values.values()] == \
            [list(v) for v in expected.start_values.values()]  # set in the same order
        assert {n: s.parameters for n, s in again.system.instances.items()} == \
            {n: s.parameters for n, s in expected.system.instances.items()}
        assert again.connections == expected.connections and again.fmus is checked.fmus
    assert checked.start_values == before  # the base is not changed
    assert system.instances["quarter_car"].parameters == {}

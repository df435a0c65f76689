"""The Linux front end's counters, one unit instance driven by raw FMI calls, and a stepped
quarter_car_step system (what the counter tests and benchmarks/step_instructions.py measure)."""

from __future__ import annotations

import ctypes

from orchestrate.execution import Execution
from orchestrate.experiment import Experiment
from orchestrate.course.scenarios import get_scenario

#: Environment variable that keeps every FMI call in pythonfmu's Python (the reference path).
PURE = "FMU_COURSE_PURE_PYTHONFMU"


def set_mode(monkeypatch, pure: bool) -> None:
    """Keep every FMI call in Python (``pure``) or let the front end serve it, for the
    instances made from now on in this test."""
    if pure:
        monkeypatch.setenv(PURE, "1")
    else:
        monkeypatch.delenv(PURE, raising=False)


def both_ways(monkeypatch, run, *args) -> dict[bool, object]:
    """``run(*args)`` with the front end (key False) and on the pure pythonfmu path (True)."""
    runs = {}
    for pure in (False, True):
        set_mode(monkeypatch, pure)
        runs[pure] = run(*args)
    return runs


def _count(dll, component, counter: str) -> int:
    """The front end's counter ``counter`` of instance ``component``."""
    function = getattr(dll, counter)
    function.restype = ctypes.c_ulong
    function.argtypes = [ctypes.c_void_p]
    return function(component)


def python_entries(dll, component) -> int:
    """Calls of this instance that entered Python so far (the front end's counter)."""
    return _count(dll, component, "fmu_course_python_entries")


def direct_steps(dll, component) -> int:
    """fmi2DoStep calls of this instance that called the unit's step directly."""
    return _count(dll, component, "fmu_course_direct_steps")


def c_steps(dll, component) -> int:
    """fmi2DoStep calls of this instance made in C, without Python."""
    return _count(dll, component, "fmu_course_c_steps")


class Unit:
    """One unit instance (predator_prey unless named) through raw FMI calls, with the front
    end's counter."""

    def __init__(self, fmu_paths, name: str = "predator_prey") -> None:
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        path = str(fmu_paths[name])
        self.description = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in self.description.modelVariables}
        self.fmu = FMU2Slave(guid=self.description.guid, unzipDirectory=extract(path),
                             modelIdentifier=name, instanceName=name)
        self.fmu.instantiate(loggingOn=False)
        self.dll, self.component = self.fmu.dll, self.fmu.component

    def entries(self) -> int:
        return python_entries(self.dll, self.component)

    def initialize(self, parameters: dict[str, object] | None = None) -> None:
        """Set up at time 0, set ``parameters`` (by name, each with its variable's type), initialize."""
        self.fmu.setupExperiment(startTime=0.0)
        setters = {"Real": self.fmu.setReal, "Integer": self.fmu.setInteger,
                   "Boolean": self.fmu.setBoolean, "String": self.fmu.setString}
        types = {v.name: v.type for v in self.description.modelVariables}
        for name, value in (parameters or {}).items():
            setters[types[name]]([self.vr[name]], [value])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def real(self, name: str) -> float:
        return self.fmu.getReal([self.vr[name]])[0]

    def set_real(self, name: str, value: float) -> int:
        array = (ctypes.c_double * 1)(value)
        refs = (ctypes.c_uint * 1)(self.vr[name])
        return self.dll.fmi2SetReal(self.component, refs, 1, array)

    def refused_steps(self, parameters: dict[str, object] | None = None) -> list[int]:
        """fmi2DoStep (h = 1 ms) before initialization, then, initialized with ``parameters``,
        from time 0, from a time the unit has not reached, with a negative step, a good one,
        and after fmi2Terminate: the FMI statuses."""
        statuses = [self.dll.fmi2DoStep(self.component, 0.0, 1e-3, 1)]
        self.initialize(parameters)
        statuses.append(self.dll.fmi2DoStep(self.component, 0.0, 1e-3, 1))
        for t, h in ((0.5, 1e-3), (1e-3, -1e-3), (1e-3, 1e-3)):
            statuses.append(self.dll.fmi2DoStep(self.component, t, h, 1))
        self.fmu.terminate()
        statuses.append(self.dll.fmi2DoStep(self.component, 2e-3, 1e-3, 1))
        return statuses

    def free(self) -> None:
        self.dll.fmi2FreeInstance(self.component)


def stepped_quarter_car_step(steps: int):
    """orchestrate's quarter_car_step system (Jacobi, every output recorded) after ``steps``
    steps: the Execution, the time reached and each instance's Python entries in those steps."""
    case = get_scenario("quarter_car_step").cases()[0]
    experiment = Experiment(stop_time=case.experiment.stop_time, step_size=1e-3, algorithm="jacobi")
    execution = Execution(case.system.check(), experiment, progress=False)
    execution.initialize()
    slaves = execution.slaves
    before = {name: python_entries(s.dll, s.component) for name, s in slaves.items()}
    t = execution.start_time
    for _ in range(steps):
        t = execution.algorithm.advance(t, execution.stop_time)
        for observer in execution.observers:
            observer.step_complete(t)
    entries = {name: python_entries(s.dll, s.component) - before[name] for name, s in slaves.items()}
    return execution, t, entries

"""FMI 3.0 events of the units: breakpoints as nextEventTime, extinction as early return, the
end of a run as terminateSimulation."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import fmi3Boolean, fmi3Float64

from fmus import FMI_VERSION_VARIABLE, fmu_path
from orchestrate import System, simulate
from orchestrate.course.scenarios.predator_prey import FISHING_RATES, LONG_STEP, equilibrium_start, fishing_system
from tests.helpers.units3 import Unit3, event_rows_merged


class Step:
    """fmi3DoStep of a Unit3 with its out-arguments."""

    def __init__(self, unit: Unit3) -> None:
        self.unit = unit
        self.event, self.terminate, self.early = fmi3Boolean(), fmi3Boolean(), fmi3Boolean()
        self.last = fmi3Float64()

    def __call__(self, t: float, h: float) -> int:
        """The status of fmi3DoStep(t, h)."""
        fmu = self.unit.fmu
        try:
            return fmu.fmi3DoStep(fmu.component, t, h, fmi3Boolean(False), ctypes.byref(self.event),
                                  ctypes.byref(self.terminate), ctypes.byref(self.early), ctypes.byref(self.last))
        except FMICallException as error:  # fmpy raises on a status worse than warning
            return error.status


def _next_event(unit: Unit3) -> float | None:
    """fmi3UpdateDiscreteStates in Event Mode: its nextEventTime (None if undefined); then Step Mode."""
    again, terminate, _, _, defined, time = unit.fmu.updateDiscreteStates()
    assert not again and not terminate
    unit.fmu.enterStepMode()
    return time if defined else None


@pytest.mark.parametrize("name, parameters, breakpoints", [
    ("road_profile", {"kind": "step", "amplitude": 0.1, "t_start": 1.0, "t_end": 4.0}, [1.0, 4.0]),
    ("fishing_input", {"kind": "periodic", "t_start": 10.0, "period": 12.0, "duty": 0.25},
     [10.0, 13.0, 22.0, 25.0, 34.0]),
])
def test_generators_announce_each_breakpoint_as_next_event_time(unit3, name, parameters, breakpoints):
    """After initialization and after each event the next breakpoint is nextEventTime; a step that
    reaches it says eventHandlingNeeded, one that stops short does not."""
    unit = unit3(name, event_mode=True)
    unit.initialize(**parameters)
    step, t, announced = Step(unit), 0.0, []
    next_time = _next_event(unit)
    while next_time is not None and len(announced) < len(breakpoints):
        announced.append(next_time)
        short = 0.5 * (next_time - t)
        assert step(t, short) == 0 and not step.event.value and step.last.value == t + short
        assert step(t + short, next_time - (t + short)) == 0 and step.event.value
        t = next_time
        unit.fmu.enterEventMode()
        next_time = _next_event(unit)
    assert announced == breakpoints
    if name == "road_profile":
        assert next_time is None  # no breakpoint after the step's end


@pytest.mark.filterwarnings("error")  # no warning of a skipped breakpoint: it is landed on
def test_a_step_lands_on_the_breakpoints_as_with_the_breakpoints_algorithm(fmu3_paths):
    """jacobi at h = 0.3 s on an FMI 3 road lands on its breakpoints 1.0 s and 4.0 s (Event Mode) as
    the breakpoints algorithm does on the FMI 2 road's t_next: the same rows, the same numbers."""
    def system(version: int) -> System:
        s = System()
        s.add("road", fmu_path("road_profile", version), parameters={"kind": "step", "amplitude": 0.1,
                                                                     "t_start": 1.0, "t_end": 4.0})
        s.add("car", fmu_path("quarter_car", version), parameter_set="passenger_car")
        for v in ("y_S", "dy_S"):
            s.connect(f"road.{v}", f"car.{v}")
        return s

    fmi2 = simulate(system(2), stop_time=6.0, step_size=0.3, algorithm="breakpoints").to_pandas()
    fmi3 = simulate(system(3), stop_time=6.0, step_size=0.3, algorithm="jacobi")
    assert fmi3.info["events"] == 2
    merged = event_rows_merged(fmi3.to_pandas().reset_index())
    assert {1.0, 4.0} <= set(merged["time"])
    assert np.array_equal(merged["time"].to_numpy(), fmi2.index.to_numpy())
    assert np.array_equal(merged.drop(columns="time").to_numpy(dtype=float), fmi2.to_numpy(dtype=float))


def _fishing_run(version: str, v1: float, v2: float, monkeypatch, **options: bool):
    monkeypatch.setenv(FMI_VERSION_VARIABLE, version)
    system = fishing_system({"kind": "constant", "value": 1.0}, {**equilibrium_start(), "v1": v1, "v2": v2})
    return simulate(system, stop_time=300.0, step_size=LONG_STEP, algorithm="breakpoints",
                    algorithm_options=options, progress=False)


@pytest.mark.parametrize("v1, v2", [rates for rates in FISHING_RATES if 0.0 in rates or rates == (0.1, 0.1)])
def test_early_return_at_extinction_gives_the_located_times_at_the_same_step(fmu3_paths, monkeypatch, v1, v2):
    """The report's fishing cases that end a species: the FMI 3 unit returns early at the time the
    FMI 2 unit locates inside its step (to 1e-11 month), with the master's step unchanged."""
    fmi2 = _fishing_run("2", v1, v2, monkeypatch)
    fmi3 = _fishing_run("3", v1, v2, monkeypatch, early_return=True)
    names = ["predator_prey.t_prey_extinct", "predator_prey.t_predator_extinct"]
    located = fmi2.to_pandas()[names].iloc[-1].to_numpy()
    returned = fmi3.to_pandas()[names].iloc[-1].to_numpy()
    assert (located > 0).sum() == 1  # one species died out
    assert np.max(np.abs(returned - located)) <= 1e-11
    extinction = located.max()
    times = fmi3.to_pandas().index.to_numpy()
    assert fmi3.info["early_returns"] == 1 and fmi3.info["step_size"] == fmi2.info["step_size"] == LONG_STEP
    assert np.min(np.abs(times - extinction)) <= 1e-11  # a communication point at the extinction
    assert set(fmi2.to_pandas().index) <= set(times)  # and every point of the FMI 2 grid
    assert fmi3.status == fmi2.status and fmi3.info["end_time"] == fmi2.info["end_time"]


def test_past_max_population_a_step_ends_the_run_with_terminate_simulation(unit3):
    unit = unit3("predator_prey")
    unit.initialize(**equilibrium_start(), v1=0.0, v2=0.1, max_population=50.0)
    unit.set(u=1.0)
    step, t = Step(unit), 0.0
    for k in range(10_000):
        assert step(t, 0.1) == 0  # fmi3OK
        if step.terminate.value:
            break
        t = (k + 1) * 0.1
    assert step.terminate.value and not step.early.value
    assert step.last.value == t  # the run ends at the step's start, where the state still is
    assert unit.get("time") == t and max(unit.get("x1"), unit.get("x2")) <= 50.0
    assert any("exceeds max_population = 50 thousand" in text and f"ends at t = {t:g}" in text
               for _, text in unit.messages)
    unit.fmu.terminate()


def test_without_early_return_the_step_reaches_its_end(unit3):
    """An instance not allowed to return early steps through the extinction (located, as FMI 2)."""
    unit = unit3("predator_prey", event_mode=True, early_return=False)
    unit.initialize(**equilibrium_start(), v1=0.0, v2=0.1)
    unit.fmu.enterStepMode()
    unit.set(u=1.0)
    step, t = Step(unit), 0.0
    while unit.get("t_predator_extinct") < 0:
        assert step(t, 1.0) == 0 and not step.early.value and step.last.value == t + 1.0
        t += 1.0
    assert t - 1.0 < unit.get("t_predator_extinct") < t

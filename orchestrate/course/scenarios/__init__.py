"""The reference study's experiments as scenarios: systems, settings and figures.

A :class:`Scenario` makes one or more :class:`Case` objects (a system and its
experiment) and draws its figures from their results.  :func:`run_scenario`
simulates every case, writes one CSV per case and the figures as PNG.

>>> from orchestrate.course.scenarios import get_scenario, run_scenario
>>> run_scenario("quarter_car_step", "results")          # doctest: +SKIP
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

from ...execution import simulate
from ...experiment import Experiment, HoldsExperiment
from ...references import split_reference
from ...results import Result
from ...structure import System


@dataclass(init=False)
class Case(HoldsExperiment):
    """One simulation of a scenario: a system and its experiment.

    Parameters
    ----------
    name : str
        Name of the case (and of its CSV file).
    system : System
        What to simulate.
    start_time, stop_time, step_size : float
        Span and step [time unit].
    algorithm : str
        Master algorithm.
    output_interval : float, optional
        Recording interval [time unit]; None: every communication point.
    label : str
        Legend of the case in the figures.
    time_unit : str, optional
        Unit of the times; None: the unit the FMUs declare (``s`` if none does).
    inputs : optional
        Inputs from a table (see :mod:`orchestrate.inputs`), or None.
    """

    name: str
    system: System
    experiment: Experiment
    label: str
    inputs: object

    def __init__(self, name: str, system: System, start_time: float, stop_time: float,
                 step_size: float, algorithm: str = "breakpoints",
                 output_interval: float | None = None, label: str = "",
                 time_unit: str | None = None, inputs: object = None) -> None:
        self.name, self.system, self.label, self.inputs = name, system, label, inputs
        self.experiment = Experiment(start_time, stop_time, step_size, algorithm,
                                     output_interval=output_interval, time_unit=time_unit)

    def run(self, progress: bool | None = None) -> Result:
        """Simulate this case."""
        result = simulate(self.system, experiment=self.experiment, progress=progress,
                          inputs=self.inputs)
        result.info["start_values"] = {name: dict(spec.parameters)
                                       for name, spec in self.system.instances.items()}
        return result


def start_value(result: Result, reference: str, default: object = None) -> object:
    """The start value set for ``instance.variable`` in the case that gave ``result``.

    ``default`` if the case left it at the unit's own (or its parameter set's) value.
    """
    instance, variable = split_reference(reference)
    return result.info.get("start_values", {}).get(instance, {}).get(variable, default)


@dataclass
class Scenario:
    """An experiment of the study.

    Parameters
    ----------
    id : str
        Name used on the command line.
    title : str
        One line for ``orchestrate list``.
    make_cases : callable
        Returns the list of :class:`Case` to simulate.
    draw : callable
        ``draw(results, directory, scenario_id)`` writes the figures and returns their paths.
    report_figures : str
        Which figures of the report it reproduces.
    """

    id: str
    title: str
    make_cases: Callable[[], list[Case]]
    draw: Callable[[dict[str, Result], Path, str], list[Path]]
    report_figures: str = ""

    def cases(self) -> list[Case]:
        """The cases of this scenario (a new System each call)."""
        return self.make_cases()


@dataclass
class ScenarioRun:
    """What :func:`run_scenario` produced."""

    scenario: Scenario
    results: dict[str, Result]
    files: list[Path] = field(default_factory=list)
    seconds: float = 0.0


def _registry() -> dict[str, Scenario]:
    from ...extras import require_extra

    require_extra("plot", "orchestrate.course.scenarios")
    from . import predator_prey, quarter_car

    return {s.id: s for s in (*quarter_car.SCENARIOS, *predator_prey.SCENARIOS)}


def scenarios() -> dict[str, Scenario]:
    """Every scenario by id, in the order of the study."""
    return _registry()


def get_scenario(scenario_id: str) -> Scenario:
    """The scenario ``scenario_id``; KeyError lists the known ids."""
    known = _registry()
    try:
        return known[scenario_id]
    except KeyError:
        raise KeyError(f"unknown scenario {scenario_id!r}; known: {', '.join(known)}") from None


def apply_overrides(cases: list[Case], overrides: dict[str, object]) -> None:
    """Set ``instance.variable`` start values in every case that has the instance."""
    for case in cases:
        for reference, value in overrides.items():
            instance = split_reference(reference)[0]
            if instance in case.system.instances:
                case.system.set(reference, value)


def run_scenario(scenario_id: str, directory: str | Path, overrides: dict[str, object] | None = None,
                 progress: bool | None = None, figures: bool = True,
                 settings: dict[str, object] | None = None,
                 report: Callable[[str, Result], None] | None = None) -> ScenarioRun:
    """Run every case of a scenario, write CSVs (and figures) under ``directory``.

    Files: ``<id>.csv`` for a one-case scenario, else ``<id>_<case>.csv``; each
    with its ``.json`` sidecar (units, run information); figures ``<id>_*.png``.

    Parameters
    ----------
    overrides : dict, optional
        ``instance.variable`` start values applied to every case.
    settings : dict, optional
        Case settings to replace (``algorithm``, ``step_size``, ``stop_time``, ...).
    report : callable, optional
        Called as ``report(file_stem, result)`` after each case.
    """
    began = time.perf_counter()
    scenario = get_scenario(scenario_id)
    cases = scenario.cases()
    apply_overrides(cases, overrides or {})
    directory = Path(directory)
    results: dict[str, Result] = {}
    files: list[Path] = []
    for case in cases:
        case.experiment = replace(case.experiment, **(settings or {}))
        result = case.run(progress)
        results[case.name] = result
        stem = scenario.id if len(cases) == 1 else f"{scenario.id}_{case.name}"
        files.append(result.to_csv(directory / f"{stem}.csv"))
        if report is not None:
            report(stem, result)
    if figures:
        files.extend(scenario.draw(results, directory, scenario.id))
    return ScenarioRun(scenario, results, files, time.perf_counter() - began)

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
from dataclasses import dataclass, field
from pathlib import Path

from ...case import Case
from ...experiment import Experiment, ExperimentOverrides
from ...references import split_reference
from ...inputs import InputSource
from ...results import Result
from ...structure import System


#: The study's master algorithm: communication points land on the generators' breakpoints.
STUDY_ALGORITHM = "breakpoints"


def study_case(name: str, system: System, start_time: float, stop_time: float, step_size: float,
               label: str = "") -> Case:
    """A case of the study: ``system`` from ``start_time`` to ``stop_time`` [time unit] with
    the communication step ``step_size``, by :data:`STUDY_ALGORITHM`, legend ``label``."""
    return Case(system, Experiment(start_time, stop_time, step_size, STUDY_ALGORITHM),
                name=name, label=label)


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


def run_scenario(scenario_id: str, directory: str | Path, start_values: dict[str, object] | None = None,
                 progress: bool | None = None, figures: bool = True,
                 overrides: ExperimentOverrides | None = None, inputs: InputSource | None = None,
                 report: Callable[[str, Result], None] | None = None) -> ScenarioRun:
    """Run every case of a scenario, write CSVs (and figures) under ``directory``.

    Files: ``<id>.csv`` for a one-case scenario, else ``<id>_<case>.csv``; each
    with its ``.json`` sidecar (units, run information); figures ``<id>_*.png``.

    Parameters
    ----------
    start_values : dict, optional
        ``instance.variable`` start values applied to every case that has the instance.
    overrides : ExperimentOverrides, optional
        Experiment settings that win over the cases' own (``algorithm``, ``step_size``, ...).
    inputs : optional
        Inputs from a table for every case (see :mod:`orchestrate.inputs`).
    report : callable, optional
        Called as ``report(file_stem, result)`` after each case.
    """
    began = time.perf_counter()
    scenario = get_scenario(scenario_id)
    cases = scenario.cases()
    apply_overrides(cases, start_values or {})
    directory = Path(directory)
    results: dict[str, Result] = {}
    files: list[Path] = []
    for case in cases:
        if overrides is not None:
            case = case.replace(experiment=overrides.apply(case.experiment))
        if inputs is not None:
            case = case.replace(inputs=inputs)
        result = case.run(progress=progress)
        results[case.name] = result
        stem = scenario.id if len(cases) == 1 else f"{scenario.id}_{case.name}"
        files.append(result.to_csv(directory / f"{stem}.csv"))
        if report is not None:
            report(stem, result)
    if figures:
        files.extend(scenario.draw(results, directory, scenario.id))
    return ScenarioRun(scenario, results, files, time.perf_counter() - began)

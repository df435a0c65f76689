"""The explorer's experiment and its simulations: what each slider move runs, and the last result.

:func:`explorer_experiment` fills an :class:`~orchestrate.experiment.Experiment`
from the setup's short run and checks it; a :class:`Simulator` runs cases
(:class:`orchestrate.Case`) through the FMUs and keeps the last result
and its wall time.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

from ...errors import OrchestrateError
from ...case import Case
from ...experiment import Experiment
from ...results import Result
from .errors import ExploreError
from .setups import Setup


def explorer_experiment(setup: Setup, experiment: Experiment | None = None) -> Experiment:
    """The experiment the explorer runs: ``experiment`` with its unset values from ``setup``.

    Parameters
    ----------
    setup : Setup
        The unit's setup: its short run (8 s at 5 ms for the car, 60 months at
        0.1 month for predator-prey), algorithm and time unit.
    experiment : Experiment, optional
        The experiment to run (default: the setup's); its unset start (0), stop,
        step and time unit come from the setup.

    Returns
    -------
    Experiment
        Start, stop and step as floats [the setup's time unit].

    Raises
    ------
    ExploreError
        A time is not a number, the stop is not after the start, or the step
        is not positive or longer than the simulated time.
    """
    chosen = setup.experiment if experiment is None else experiment
    filled = replace(chosen,
                     start_time=0.0 if chosen.start_time is None else chosen.start_time,
                     stop_time=setup.stop_time if chosen.stop_time is None else chosen.stop_time,
                     step_size=setup.step_size if chosen.step_size is None else chosen.step_size,
                     time_unit=setup.time_unit if chosen.time_unit is None else chosen.time_unit)
    try:
        filled.validate()
    except OrchestrateError as error:
        raise ExploreError(str(error)) from None
    filled = replace(filled, start_time=float(filled.start_time), stop_time=float(filled.stop_time),
                     step_size=float(filled.step_size))
    span = filled.stop_time - filled.start_time
    if not (math.isfinite(filled.step_size) and 0 < filled.step_size <= span):
        raise ExploreError(f"step size {filled.step_size:g} must be positive and at most "
                           f"the simulated time {span:g}")
    return filled


class Simulator:
    """Runs cases; keeps the last result and how long it took.

    Attributes
    ----------
    result : Result or None
        The last simulation.
    update_seconds : float
        Wall time of the last simulation [s] (NaN before the first).
    simulations : int
        How many simulations have run.
    """

    def __init__(self) -> None:
        self.result: Result | None = None
        self.update_seconds = math.nan
        self.simulations = 0

    def run(self, case: Case) -> Result:
        """Simulate ``case`` through the FMUs; store and return the result.

        Raises
        ------
        ExploreError
            The simulation ended at once (its message says why).
        OrchestrateError
            The simulation failed.
        """
        began = time.perf_counter()
        result = case.run(progress=False)
        if len(result.time) < 2:
            raise ExploreError(f"the simulation ended at once: {result.message or result.status}")
        self.update_seconds = time.perf_counter() - began
        self.simulations += 1
        self.result = result
        return result

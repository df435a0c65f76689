"""A case: one system, its experiment and its inputs, ready to run.

A :class:`Case` is what the study's scenarios make, what a sweep starts every
run from (its base case), what the cross-check compares, what the explorer
re-simulates and what :func:`orchestrate.ssp.load_case` reads from an SSP file.

>>> from orchestrate import Case, Experiment, System
>>> case = Case(system, Experiment(stop_time=8.0, step_size=1e-3), name="step")  # doctest: +SKIP
>>> result = case.run()                                                           # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field

from .execution import simulate
from .experiment import Experiment
from .inputs import InputSource
from .observers import Observer
from .results import Result
from .structure import System


@dataclass(frozen=True)
class Case:
    """A system, its experiment and its inputs.

    Parameters
    ----------
    system : System
        What to simulate.
    experiment : Experiment
        When and how (unset values come from the FMUs' DefaultExperiment).
    inputs : str, Path, array or mapping, optional
        Inputs from a table, set before every step (see :mod:`orchestrate.inputs`).
    name : str
        Name of the case (of its CSV file in a scenario, of its record in a sweep).
    label : str
        Legend of the case in figures (default: its name).
    """

    system: System
    experiment: Experiment = field(default_factory=Experiment)
    inputs: InputSource | None = None
    name: str = "case"
    label: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.experiment, Experiment):
            raise TypeError(f"a Case's experiment must be an Experiment, not "
                            f"{type(self.experiment).__name__}: Case(system, Experiment(...))")
        if not self.label:
            object.__setattr__(self, "label", self.name)

    def replace(self, **changes: object) -> "Case":
        """A copy with some fields replaced (``system``, ``experiment``, ``inputs``, ``name``, ``label``)."""
        return dataclasses.replace(self, **changes)

    def run(self, *, progress: bool | None = None, variables: list[str] | None = None,
            observers: Sequence[Observer] = ()) -> Result:
        """Simulate this case.

        Parameters
        ----------
        progress : bool, optional
            Progress bar (None: only on a terminal).
        variables : list of str, optional
            ``instance.variable`` to record (None: every output).
        observers : sequence of Observer
            More observers of the run (see :mod:`orchestrate.observers`).

        Returns
        -------
        Result
            Its ``info`` also holds the case's ``name`` and the ``start_values``
            set on each instance (``info["start_values"][instance][variable]``).
        """
        result = simulate(self.system, self.experiment, inputs=self.inputs, variables=variables,
                          observers=observers, progress=progress)
        result.info["case"] = self.name
        result.info["start_values"] = {name: dict(spec.parameters)
                                       for name, spec in self.system.instances.items()}
        return result

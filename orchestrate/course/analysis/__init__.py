"""Linear-system analysis of the units, built on the equation code the FMUs run.

Quarter car (:mod:`.quarter_car`): state-space model, transfer functions, poles,
damping, DC gains, Kalman controllability/observability, step and frequency
responses, via python-control.  Predator-prey (:mod:`.predator_prey`,
:mod:`.orbits`): equilibria with and without fishing, Jacobians, classification,
first integral, periods of small and large orbits.  :mod:`.errata` computes the
corrections of the report; :mod:`.command` is the ``orchestrate analyze`` command.
"""

import importlib

from ...extras import require_extra

require_extra("analysis", "orchestrate.course.analysis")

from .errors import AnalysisError

#: Public names and the module that defines each; imported on first use, so that
#: the command line does not load python-control and scipy just to start.
_LAZY = {
    "Erratum": "errata", "all_errata": "errata",
    "PredatorPreyAnalysis": "predator_prey", "analyze_predator_prey": "predator_prey",
    "QuarterCarAnalysis": "quarter_car", "analyze_quarter_car": "quarter_car",
}

__all__ = ["AnalysisError", *_LAZY]


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

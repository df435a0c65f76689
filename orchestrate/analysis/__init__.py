"""Linear-system analysis of the units, built on the equation code the FMUs run.

Quarter car (:mod:`.quarter_car`): state-space model, transfer functions, poles,
damping, DC gains, Kalman controllability/observability, step and frequency
responses, via python-control.  Predator-prey (:mod:`.predator_prey`,
:mod:`.orbits`): equilibria with and without fishing, Jacobians, classification,
first integral, periods of small and large orbits.  :mod:`.errata` computes the
corrections of the report; :mod:`.command` is the ``orchestrate analyze`` command.
"""

from .errata import Erratum, all_errata
from .errors import AnalysisError
from .predator_prey import PredatorPreyAnalysis, analyze_predator_prey
from .quarter_car import QuarterCarAnalysis, analyze_quarter_car

__all__ = [
    "AnalysisError", "Erratum", "PredatorPreyAnalysis", "QuarterCarAnalysis", "all_errata",
    "analyze_predator_prey", "analyze_quarter_car",
]

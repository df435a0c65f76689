"""orchestrate: an fmpy-based master algorithm for FMI 2.0 Co-Simulation FMUs.

>>> from orchestrate import System, simulate
>>> system = System()                                                   # doctest: +SKIP
>>> system.add("road_profile", "fmus/road_profile.fmu")                 # doctest: +SKIP
>>> system.add("quarter_car", "fmus/quarter_car.fmu", parameter_set="report")  # doctest: +SKIP
>>> system.connect("road_profile.y_S", "quarter_car.y_S")               # doctest: +SKIP
>>> result = simulate(system, stop_time=8.0, step_size=1e-3)            # doctest: +SKIP
>>> result.to_pandas().plot()                                           # doctest: +SKIP
"""

from .algorithms import ALGORITHMS, MasterAlgorithm
from .case import Case
from .errors import FMUError, FMULoadError, OrchestrateError, Problem, ValidationError
from .execution import Execution, simulate
from .experiment import Experiment
from .results import Result
from .structure import CheckedSystem, Connection, InstanceSpec, System

__all__ = [
    "ALGORITHMS", "Case", "CheckedSystem", "Connection", "Execution", "Experiment", "FMUError", "FMULoadError", "InstanceSpec",
    "MasterAlgorithm", "OrchestrateError", "Problem", "Result", "System", "ValidationError",
    "simulate",
]

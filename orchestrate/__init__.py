"""orchestrate: an fmpy-based master algorithm for FMI 2.0 Co-Simulation FMUs.

>>> from orchestrate import System, simulate
>>> system = System()                                                   # doctest: +SKIP
>>> system.add("road_profile", "fmus/road_profile.fmu")                 # doctest: +SKIP
>>> system.add("quarter_car", "fmus/quarter_car.fmu", parameter_set="report")  # doctest: +SKIP
>>> system.connect("road_profile.y_S", "quarter_car.y_S")               # doctest: +SKIP
>>> result = simulate(system, stop_time=8.0, step_size=1e-3)            # doctest: +SKIP
>>> result.to_pandas().plot()                                           # doctest: +SKIP
"""

import importlib

#: Where each name of the package's interface lives; each is imported when first used,
#: so ``import orchestrate`` (and the command line's ``--help``) loads neither numpy
#: nor fmpy nor scipy.
_EXPORTS = {
    "ALGORITHMS": "algorithms", "MasterAlgorithm": "algorithms",
    "Case": "case",
    "FMUError": "errors", "FMULoadError": "errors", "OrchestrateError": "errors",
    "Problem": "errors", "ValidationError": "errors",
    "Execution": "execution", "simulate": "execution",
    "Experiment": "experiment",
    "Result": "results",
    "CheckedSystem": "structure", "Connection": "structure", "InstanceSpec": "structure",
    "System": "structure",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'orchestrate' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))

"""Which FMI interface an instance runs through: Co-Simulation or Model Exchange.

An FMU may carry both.  An instance runs through Co-Simulation where the FMU has it,
unless its :meth:`~orchestrate.System.add` asks for ``interface="model_exchange"``;
an FMU with Model Exchange only runs through Model Exchange, integrated by
orchestrate between communication points (:mod:`orchestrate.model_exchange`).

>>> choose_interface(description, None, "ball.fmu")                 # doctest: +SKIP
'co_simulation'
"""

from __future__ import annotations

from pathlib import Path

from .errors import FMULoadError

#: The FMU computes its own steps (fmi2DoStep / fmi3DoStep).
CO_SIMULATION = "co_simulation"
#: orchestrate integrates the FMU's equations between communication points.
MODEL_EXCHANGE = "model_exchange"
#: Every interface an instance can run through, as ``System.add(..., interface=...)`` spells it.
INTERFACES = (CO_SIMULATION, MODEL_EXCHANGE)
_LABELS = {CO_SIMULATION: "Co-Simulation", MODEL_EXCHANGE: "Model Exchange"}


def unknown_interface(interface: object) -> str | None:
    """Why ``interface`` names no interface (one line), or None if it is one (or None: the default)."""
    if interface is None or interface in INTERFACES:
        return None
    return f"interface {interface!r} is not one orchestrate runs: choose {' or '.join(map(repr, INTERFACES))}"


def available(description) -> list[str]:
    """The interfaces a model description declares that orchestrate runs, Co-Simulation first."""
    return [interface for interface, part in ((CO_SIMULATION, description.coSimulation),
                                              (MODEL_EXCHANGE, description.modelExchange)) if part]


def choose_interface(description, requested: str | None, path: str | Path) -> str:
    """The interface an instance of the FMU at ``path`` runs through.

    Parameters
    ----------
    description : fmpy.model_description.ModelDescription
        The FMU's model description.
    requested : str or None
        ``"co_simulation"``, ``"model_exchange"``, or None: Co-Simulation where the
        FMU has it, else Model Exchange.
    path : str or Path
        The FMU file, for messages.

    Raises
    ------
    FMULoadError
        The FMU lacks the requested interface, or has neither (one line, naming what it has).
    """
    problem = unknown_interface(requested)
    if problem:
        raise FMULoadError(f"{path}: {problem}")
    found = available(description)
    if requested is None and found:
        return found[0]
    if requested in found:
        return requested
    others = [_LABELS[i] for i in found]
    if getattr(description, "scheduledExecution", None):
        others.append("Scheduled Execution")
    has = f"{' and '.join(others)} only" if others else "none"
    if requested is None:
        raise FMULoadError(f"{path} has neither a Co-Simulation nor a Model Exchange interface ({has}): "
                           f"orchestrate runs those two; export it as an FMI {description.fmiVersion} "
                           "Co-Simulation or Model Exchange FMU")
    return_instead = f"leave out interface={requested!r}" if found else "export it with that interface"
    raise FMULoadError(f"{path} has no {_LABELS[requested]} interface ({has}): {return_instead}")

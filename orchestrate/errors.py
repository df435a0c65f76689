"""Exceptions of orchestrate: each names the thing at fault and the fix."""

from __future__ import annotations

from dataclasses import dataclass


class OrchestrateError(Exception):
    """Base class of every error orchestrate reports to a user.

    In IPython and Jupyter it shows as its message (for a
    :class:`ValidationError`, one line per problem), not as a traceback.
    """

    def _render_traceback_(self) -> list[str]:
        """The lines IPython shows instead of a traceback: the class name and the message."""
        text = self.args[0] if len(self.args) == 1 and isinstance(self.args[0], str) else str(self)
        first, *rest = text.splitlines() or [""]
        return [f"{type(self).__name__}: {first}", *rest]


@dataclass(frozen=True)
class Problem:
    """One problem found in a system structure.

    Parameters
    ----------
    where : str
        The instance, variable or connection at fault (``"quarter_car.y_S"``).
    message : str
        What is wrong and how to fix it.
    """

    where: str
    message: str

    def __str__(self) -> str:
        return f"{self.where}: {self.message}"


class ValidationError(OrchestrateError):
    """A system structure has problems; ``problems`` lists every one of them."""

    def __init__(self, problems: list[Problem]) -> None:
        self.problems = list(problems)
        lines = "\n".join(f"  - {p}" for p in self.problems)
        super().__init__(f"the system has {len(self.problems)} problem(s):\n{lines}")


class FMULoadError(OrchestrateError):
    """An FMU file cannot be used (missing, not a zip, wrong FMI version or kind)."""


@dataclass(frozen=True)
class LogMessage:
    """A message an FMU sent to its logger callback."""

    instance: str
    status: str
    category: str
    message: str

    def __str__(self) -> str:
        return f"[{self.status}] {self.instance}: {self.message}"


class FMUError(OrchestrateError):
    """An FMU returned a status worse than warning.

    Parameters
    ----------
    instance : str
        Instance name.
    call : str
        FMI function (``fmi2DoStep``).
    time : float
        Simulation time of the call [s or the model's time unit].
    status : str
        Returned status (``error``, ``fatal``, ``discard``).
    messages : list of LogMessage
        The FMU's own log messages around the call.
    """

    def __init__(self, instance: str, call: str, time: float, status: str,
                 messages: list[LogMessage]) -> None:
        self.instance, self.call, self.time, self.status = instance, call, time, status
        self.messages = list(messages)
        text = f"{instance}: {call} returned {status} at t = {time:g}"
        if self.messages:
            text += "; the FMU said:\n" + "\n".join(f"  {m}" for m in self.messages)
        else:
            text += " (the FMU logged no message)"
        super().__init__(text)


class MissingFunctionError(FMUError):
    """An FMU's binary does not export an FMI function orchestrate needs (an FMU implementing part of the API).

    Parameters
    ----------
    instance : str
        Instance name.
    call : str
        The missing FMI function (``fmi3GetFMUState``).
    time : float
        Simulation time at which it was needed [the model's time unit].
    """

    def __init__(self, instance: str, call: str, time: float) -> None:
        self.instance, self.call, self.time, self.status, self.messages = \
            instance, call, time, "missing", []
        OrchestrateError.__init__(
            self, f"{instance}: the FMU's binary does not implement {call} (needed at t = {time:g}): "
                  "choose an algorithm or an option that does without it, or export the FMU with it")


class NonFiniteValueError(FMUError):
    """A Real value exchanged or recorded is NaN or infinite.

    Parameters
    ----------
    instance, variable : str
        Where the value is (an output, or an input set through a transformed connection).
    time : float
        Simulation time at which it was found [the model's time unit].
    value : float
        The value (nan, inf or -inf).
    messages : list of LogMessage
        The FMU's own log messages.
    """

    def __init__(self, instance: str, variable: str, time: float, value: float,
                 messages: list[LogMessage]) -> None:
        self.instance, self.variable, self.time, self.value = instance, variable, time, value
        self.call, self.status, self.messages = "fmi2GetReal", "non-finite", list(messages)
        OrchestrateError.__init__(
            self, f"{instance}.{variable} is {value} at t = {time:g}: the run stops at the first "
                  "non-finite value. Check the parameters, the connections' factor and offset, "
                  "and the step size of the instances that feed it")


class OrchestrateWarning(UserWarning):
    """A run goes ahead, but probably not as meant (a step coarser than the run, an algebraic loop)."""


class AlgebraicLoopWarning(OrchestrateWarning):
    """A system closes an algebraic loop: allowed, and solved at initialization only."""

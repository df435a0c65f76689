"""A test double of :class:`orchestrate.fmu.Slave`: a slave whose model is Python code, no FMI.

It offers the surface the ports and master algorithms use (``fmu.variables``,
``channel``, ``dll.fmi2Get*/fmi2Set*``, ``do_step_function``, ``terminated``,
``last_successful_time``, FMU state), so the algorithms run on it unchanged,
as libcosim tests its algorithms on a mock slave.  Every FMI call is logged in
``calls`` (shared between slaves when given), to check the call order.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from types import SimpleNamespace

from orchestrate.coupling import Ports, build_ports
from orchestrate.errors import FMUError
from orchestrate.fmu import DISCARD, OK, Channel
from orchestrate.variables import VariableInfo

#: step(values, t, h) -> status or None (OK); it updates ``values`` in place.
StepFunction = Callable[[dict, float, float], "int | None"]


class PythonSlave:
    """One instance of a Python model.

    Parameters
    ----------
    name : str
        Instance name.
    inputs, outputs, parameters : dict
        Start values by variable name (all Real).
    step : callable
        ``step(values, t, h)`` advances the model from t by h with the inputs in ``values``.
    feedthrough : callable, optional
        ``feedthrough(values)`` recomputes the outputs that depend directly on inputs;
        called before every get, as an FMU does.
    dependencies : dict, optional
        Output name -> tuple of the inputs it depends on directly; an output not
        listed has None (may depend on every input).
    calls : list, optional
        Log of (instance, call, detail) to append to; shared by slaves to see their order.
    """

    def __init__(self, name: str, inputs: dict[str, float], outputs: dict[str, float],
                 step: StepFunction, feedthrough: Callable[[dict], None] | None = None,
                 parameters: dict[str, float] | None = None,
                 dependencies: dict[str, tuple[str, ...]] | None = None,
                 calls: list | None = None) -> None:
        self.name = name
        self.values = {**inputs, **outputs, **(parameters or {})}
        self._step, self._feedthrough = step, feedthrough
        self.calls = calls if calls is not None else []
        causality = {**{n: "input" for n in inputs}, **{n: "output" for n in outputs},
                     **{n: "parameter" for n in parameters or {}}}
        dependencies = dependencies or {}
        variables = {n: VariableInfo(n, k, "Real", causality[n], "continuous", None, v, "",
                                     dependencies.get(n) if causality[n] == "output" else None)
                     for k, (n, v) in enumerate(self.values.items())}
        self._names = list(self.values)
        self.fmu = SimpleNamespace(variables=variables, path=name,
                                   names=lambda c: [n for n, v in variables.items() if v.causality == c])
        self.dll = self
        self.component = None
        self.do_step_function = self.fmi2DoStep
        self.messages: list = []
        self.time = 0.0
        self.fatal = False
        self.ended_at: float | None = None

    # -- the raw FMI functions the prepared channels call ---------------------------
    def fmi2GetReal(self, component, vrs, n: int, values) -> int:
        if self._feedthrough is not None:
            self._feedthrough(self.values)
        names = [self._names[vrs[k]] for k in range(n)]
        for k, name in enumerate(names):
            values[k] = self.values[name]
        self.calls.append((self.name, "get", tuple(names)))
        return OK

    def fmi2SetReal(self, component, vrs, n: int, values) -> int:
        names = [self._names[vrs[k]] for k in range(n)]
        for k, name in enumerate(names):
            self.values[name] = values[k]
        self.calls.append((self.name, "set", tuple(names)))
        return OK

    def fmi2DoStep(self, component, t: float, h: float, no_set_prior: int) -> int:
        self.calls.append((self.name, "step", t))
        status = self._step(self.values, t, h) or OK
        if status == OK:
            self.time = t + h
        return status

    # -- what the algorithms ask of a slave ---------------------------------------------
    def channel(self, names: list[str], type_name: str, direction: str, values=None) -> Channel:
        return Channel(self, names, type_name, direction, values)

    def end(self, time: float) -> int:
        """For a step function: end the run at ``time`` (returns fmi2Discard)."""
        self.ended_at = time
        return DISCARD

    def terminated(self) -> bool:
        return self.ended_at is not None

    def last_successful_time(self) -> float | None:
        return self.ended_at

    def fail(self, call: str, status: int) -> None:
        raise FMUError(self.name, call, self.time, str(status), self.messages)

    def get_state(self) -> dict:
        return copy.deepcopy((self.values, self.time))

    def set_state(self, state: dict) -> None:
        values, self.time = copy.deepcopy(state)
        self.values.update(values)

    def free_state(self, state: dict) -> None:
        pass


def python_ports(slaves: list[PythonSlave], connections: list[tuple[str, str]]) -> Ports:
    """Ports of ``slaves`` wired by ``connections`` ("a.y", "b.u"), every output recorded."""
    by_name = {s.name: s for s in slaves}
    wired = [(*a.split("."), *b.split(".")) for a, b in connections]
    return build_ports(by_name, wired, {s.name: s.fmu.names("output") for s in slaves})

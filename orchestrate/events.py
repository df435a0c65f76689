"""Event Mode across FMUs (hybrid co-simulation) for FMI 3 instances that use it.

An FMI 3 instance uses Event Mode when its FMU declares ``hasEventMode`` and
the algorithm handles events (``jacobi``, ``gauss_seidel``, ``breakpoints``;
not ``adaptive``, whose FMUs handle their events inside ``fmi3DoStep``).  The
strategy, one communication point at a time:

1. **Landing.**  Every such instance publishes ``nextEventTime`` (after
   initialization and after every event); a step never passes the earliest
   one: the communication point lands on it exactly, as on a generator's
   ``t_next`` (:meth:`EventHandler.next_time`).
2. **Detection.**  An event is due at the point ``t`` reached when an
   instance's ``fmi3DoStep`` returned ``eventHandlingNeeded`` or ``t`` is its
   ``nextEventTime`` (within 1e-12 relative).
3. **Handling.**  The values before the event are recorded at ``t``; then
   every Event-Mode instance enters Event Mode (``fmi3EnterEventMode``) and, pass
   after pass, each calls ``fmi3UpdateDiscreteStates`` and the system exchanges
   (every output read, every input set, FMI 2 instances included).  Passes
   repeat while an instance needs another update
   (``discreteStatesNeedUpdate``) or an exchanged input changed, at most
   :data:`MAX_PASSES` times (then an error names the instances that never
   settle).  Every instance returns to Step Mode (``fmi3EnterStepMode``), the
   values after the event are recorded at the same ``t`` (two rows at one
   time, as fmpy writes them) and ``result.info["events"]`` counts the event.
4. **Termination.**  ``terminateSimulation`` from ``fmi3UpdateDiscreteStates``
   ends the run at ``t`` like ``terminateSimulation`` from ``fmi3DoStep``, once
   the pass's values (after the event) are exchanged and recorded.

Early return is not allowed to any instance (``earlyReturnAllowed = false``):
an FMU that may return early steps to the communication point it was asked
for, and signals an event inside the step with ``eventHandlingNeeded`` at its end.
"""

from __future__ import annotations

import math

import numpy as np

from .coupling import Port
from .errors import OrchestrateError

#: fmi3UpdateDiscreteStates passes at one event before the instances are said never to settle.
MAX_PASSES = 100


class EventHandler:
    """The events of the Event-Mode instances among ``ports`` (see the module docstring).

    Parameters
    ----------
    ports : list of Port
        Every port of the system, in instance order.
    exchange : callable
        The system's exchange after a step (:class:`orchestrate.exchange.Exchange`).
    """

    def __init__(self, ports: list[Port], exchange) -> None:
        self.slaves = [p.slave for p in ports if getattr(p.slave, "event_mode", False)]
        self.exchange = exchange
        self._inputs = [c.array for p in ports for c in p.inputs.values()
                        if c.type not in ("String", "Binary")]
        #: Events handled so far.
        self.count = 0
        #: True if any instance uses Event Mode.
        self.active = bool(self.slaves)

    def next_time(self, t: float) -> float:
        """The earliest ``nextEventTime`` after ``t`` published by an instance (inf if none)."""
        best = math.inf
        for slave in self.slaves:
            e = slave.next_event_time
            if e is not None and t < e < best:
                best = e
        return best

    def land(self, t: float, t_new: float) -> float:
        """``t_new``, or the earliest event time between ``t`` and it."""
        return min(t_new, self.next_time(t))

    def pending(self, t: float) -> bool:
        """True if an event is due at the communication point ``t`` just reached."""
        tolerance = 1e-12 * max(1.0, abs(t))
        return any(s.event_needed or (s.next_event_time is not None and abs(s.next_event_time - t) <= tolerance)
                   for s in self.slaves)

    def handle(self, t: float) -> str | None:
        """Handle the event at ``t``; the name of an instance that ends the run, or None.

        Raises
        ------
        OrchestrateError
            The instances still need passes after :data:`MAX_PASSES` (the message names them).
        """
        for slave in self.slaves:
            slave.enter_event_mode()
        unsettled: list[str] = []
        for _ in range(MAX_PASSES):
            unsettled, ending = [], None
            for slave in self.slaves:
                again, terminate, next_time = slave.update_discrete_states()
                slave.next_event_time = next_time
                if terminate and ending is None:
                    ending = slave.name
                if again:
                    unsettled.append(slave.name)
            before = [a.copy() for a in self._inputs]
            self.exchange()
            if ending is not None:  # the values after the event are read: the run ends with them
                self.count += 1
                return ending
            changed = any(not np.array_equal(a, b) for a, b in zip(self._inputs, before))
            if not unsettled and not changed:
                break
        else:
            names = ", ".join(unsettled) or ", ".join(s.name for s in self.slaves)
            raise OrchestrateError(
                f"the event at t = {t:g} does not settle: after {MAX_PASSES} passes of "
                f"fmi3UpdateDiscreteStates and exchange, {names} still "
                f"{'need' if len(unsettled) != 1 else 'needs'} another pass: check the discrete "
                "feedback between these instances")
        for slave in self.slaves:
            slave.enter_step_mode()
        self.count += 1
        return None

"""The event iteration of orchestrate.events on test doubles: bounded, and naming who never settles."""

from __future__ import annotations

import pytest

from orchestrate.errors import OrchestrateError
from orchestrate.events import MAX_PASSES, EventHandler


class _Slave:
    """An Event-Mode instance that needs ``passes`` updates (None: never settles)."""

    def __init__(self, name: str, passes: int | None, next_time=None, terminate_at: int | None = None):
        self.name, self.passes, self.event_mode = name, passes, True
        self.next_time = next_time
        self.terminate_at = terminate_at
        self.updates, self.modes = 0, []
        self.event_needed, self.next_event_time = False, None

    def enter_event_mode(self):
        self.modes.append("event")

    def enter_step_mode(self):
        self.modes.append("step")

    def update_discrete_states(self):
        self.updates += 1
        again = self.passes is None or self.updates < self.passes
        return again, self.updates == self.terminate_at, None if again else self.next_time


class _Port:
    def __init__(self, slave):
        self.slave, self.inputs = slave, {}


def _handler(*slaves):
    exchanges = []
    handler = EventHandler([_Port(s) for s in slaves], lambda: exchanges.append(1))
    return handler, exchanges


def test_passes_repeat_until_no_instance_needs_another():
    a, b = _Slave("a", 1, next_time=0.5), _Slave("b", 3)
    handler, exchanges = _handler(a, b)
    assert handler.active and handler.handle(0.3) is None
    assert (a.updates, b.updates, len(exchanges)) == (3, 3, 3)
    assert a.modes == b.modes == ["event", "step"] and handler.count == 1
    assert handler.next_time(0.3) == 0.5 and handler.land(0.3, 0.6) == 0.5 and handler.land(0.3, 0.4) == 0.4


def test_an_instance_that_never_settles_is_named():
    handler, _ = _handler(_Slave("calm", 1), _Slave("restless", None))
    with pytest.raises(OrchestrateError) as caught:
        handler.handle(1.25)
    text = str(caught.value)
    assert "t = 1.25" in text and "restless still needs another pass" in text and "calm" not in text
    assert f"after {MAX_PASSES} passes" in text


def test_terminate_simulation_names_the_instance():
    handler, _ = _handler(_Slave("a", 2), _Slave("stopper", 5, terminate_at=1))
    assert handler.handle(0.0) == "stopper"


def test_an_event_is_due_at_the_published_time_or_when_a_step_asked_for_it():
    a = _Slave("a", 1)
    handler, _ = _handler(a)
    a.next_event_time = 0.7
    assert handler.pending(0.7) and not handler.pending(0.7 + 1e-9)
    a.next_event_time, a.event_needed = None, True
    assert handler.pending(0.123)

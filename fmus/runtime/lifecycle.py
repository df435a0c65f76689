"""The FMI 2.0 Co-Simulation state machine of a unit, enforced call by call.

The FMI 2.0 standard (section 4.2.4) allows each call in some states only.  A
:class:`Lifecycle` knows the unit's state and time and answers, for each call,
None (allowed: the state advances) or the message of the refusal, which names
the call, the state and what to do instead.  The slave logs that message with
status fmi2Error and leaves the model untouched.

States used here::

    instantiated --fmi2EnterInitializationMode--> initializationMode
    initializationMode --fmi2ExitInitializationMode--> stepComplete
    stepComplete --fmi2DoStep--> stepComplete
    any state but terminated --fmi2Terminate--> terminated
    (fmi2Reset from any state goes back to instantiated)

Standard library only: this module runs inside the FMUs.
"""

from __future__ import annotations

import math

INSTANTIATED = "instantiated"
INITIALIZATION_MODE = "initializationMode"
STEP_COMPLETE = "stepComplete"
TERMINATED = "terminated"

#: Relative tolerance of currentCommunicationPoint against the unit's time: a
#: master's grid t0 + n h and the sum of its steps differ in the last bits.
TIME_TOLERANCE = 1e-9


class Lifecycle:
    """State and time of one FMI instance (time 0 until fmi2SetupExperiment)."""

    def __init__(self) -> None:
        self.state = INSTANTIATED
        self.time = 0.0

    # -- the calls ------------------------------------------------------------------
    def setup_experiment(self, start_time: float) -> str | None:
        """fmi2SetupExperiment: allowed once instantiated, before initialization."""
        if self.state != INSTANTIATED:
            return self._refused("fmi2SetupExperiment", "before fmi2EnterInitializationMode "
                                 "(or after fmi2Reset)")
        if not math.isfinite(start_time):
            return f"fmi2SetupExperiment: startTime = {start_time!r} is not a finite number"
        self.time = float(start_time)
        return None

    def enter_initialization_mode(self) -> str | None:
        """fmi2EnterInitializationMode: allowed once instantiated."""
        if self.state != INSTANTIATED:
            return self._refused("fmi2EnterInitializationMode", "once after instantiation "
                                 "(or after fmi2Reset)")
        self.state = INITIALIZATION_MODE
        return None

    def exit_initialization_mode(self) -> str | None:
        """fmi2ExitInitializationMode: allowed in initialization mode."""
        if self.state != INITIALIZATION_MODE:
            return self._refused("fmi2ExitInitializationMode", "after fmi2EnterInitializationMode")
        self.state = STEP_COMPLETE
        return None

    def do_step(self, t: float, h: float) -> str | None:
        """fmi2DoStep from t [time unit] over h: allowed after initialization, from the unit's time."""
        if t == self.time and 0.0 <= h and t + h < math.inf and self.state == STEP_COMPLETE:
            return None  # the usual step, decided in three comparisons
        if self.state != STEP_COMPLETE:
            return self._refused("fmi2DoStep", "after fmi2ExitInitializationMode and before "
                                 "fmi2Terminate")
        if not (h >= 0.0 and math.isfinite(h)):
            return (f"fmi2DoStep: communicationStepSize = {h!r} must be a finite number >= 0: "
                    "time cannot go backwards (restore an earlier FMU state instead)")
        if not math.isfinite(t + h):
            return (f"fmi2DoStep: the step from {t!r} over {h!r} ends at {t + h!r}, "
                    "not a finite time")
        if not abs(t - self.time) <= TIME_TOLERANCE * max(abs(t), abs(self.time), abs(h), 1.0):
            return (f"fmi2DoStep: currentCommunicationPoint = {t!r} differs from the time "
                    f"{self.time!r} the instance has reached: step from {self.time!r} "
                    "(or restore the FMU state of that time)")
        return None

    def stepped(self, t_end: float) -> None:
        """Record a successful step that reached t_end."""
        self.time = t_end

    def terminate(self) -> str | None:
        """fmi2Terminate: allowed once (hosts also end instances that were never initialized)."""
        if self.state == TERMINATED:
            return self._refused("fmi2Terminate", "once (fmi2Reset starts again)")
        self.state = TERMINATED
        return None

    def setting_parameters(self) -> bool:
        """True while fixed parameters may be set (before fmi2ExitInitializationMode)."""
        return self.state in (INSTANTIATED, INITIALIZATION_MODE)

    def setting_inputs(self) -> bool:
        """True while inputs may be set (every state but terminated)."""
        return self.state != TERMINATED

    def refused_set(self, call: str, names: list[str]) -> str:
        """The message refusing ``call`` for variables ``names`` in the current state."""
        if self.state == TERMINATED:
            fix = "nothing can be set after fmi2Terminate: call fmi2Reset first"
        else:
            fix = ("parameters are fixed after fmi2ExitInitializationMode: set them before it, "
                   "or call fmi2Reset first")
        return f"{call}: cannot set {', '.join(names)} in state {self.state}: {fix}"

    # -- FMU state ----------------------------------------------------------------------
    def snapshot(self) -> tuple[str, float]:
        """(state, time), for fmi2GetFMUstate."""
        return self.state, self.time

    def restore(self, snapshot: tuple[str, float] | list) -> None:
        """Restore a :meth:`snapshot` (also one that went through JSON)."""
        self.state, self.time = snapshot[0], float(snapshot[1])

    def _refused(self, call: str, allowed: str) -> str:
        return f"{call} is not allowed in state {self.state}: call it {allowed}"

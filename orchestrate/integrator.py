"""The integrator of a Model Exchange instance: fmpy's CVode binding, stopping exactly where told.

:class:`Integrator` is :class:`fmpy.sundials.CVodeSolver` (SUNDIALS CVODE, BDF with a dense
Newton solver, root finding on the event indicators), as ``fmpy.simulate_fmu`` uses it
for Model Exchange, with three changes for a master that steps it between communication
points:

- it never integrates past the time it is asked to reach (``CVodeSetStopTime``): past a
  communication point the inputs change, past a time event the equations do;
- a state event is reported only when a root was found (fmpy's ``step`` also reports
  reaching the stop time as one);
- an FMU call that fails inside CVode's callbacks stops CVode (an unrecoverable
  right-hand side or root function) and is raised from :meth:`Integrator.advance` as the
  :class:`~orchestrate.errors.FMUError` it was, instead of a traceback that ctypes prints
  while CVode goes on; CVode's own messages are kept, not printed.

The tolerance bounds the error of the run, not of one step: CVode controls the error of
each step, and the error of a run accumulates beyond it, so CVode is asked for
``rtol = tolerance * LOCAL_ERROR_FRACTION`` and ``atol = rtol * nominal`` per state (the
FMU's ``getNominalsOfContinuousStates``, as fmpy sets them); the error of a run on
``dx/dt = -2 x`` over 5 s then stays below 0.3 times ``tolerance`` from 1e-4 to 1e-10
(``python scripts/model_exchange_accuracy.py``).
"""

from __future__ import annotations

import ctypes
import math
from collections.abc import Callable

import numpy as np
from fmpy.sundials import CVodeSolver
from fmpy.sundials.cvode import CV_NORMAL, CV_ROOT_RETURN, CVode, CVodeGetRootInfo
from fmpy.sundials.libraries import sundials_core, sundials_cvode
from fmpy.sundials.sundials_types import SUNContext, realtype

from .errors import FMUError

#: The tolerance of an instance whose experiment and DefaultExperiment give none.
DEFAULT_TOLERANCE = 1e-6
#: CVode's relative tolerance per step, as a fraction of the tolerance of the run.
LOCAL_ERROR_FRACTION = 0.01
#: Internal steps CVode may take to reach one target time before it gives up.
MAX_STEPS = 100_000

_set_stop_time = sundials_cvode.CVodeSetStopTime
_set_stop_time.argtypes, _set_stop_time.restype = [ctypes.c_void_p, ctypes.c_double], ctypes.c_int
_clear_handlers = sundials_core.SUNContext_ClearErrHandlers
_clear_handlers.argtypes, _clear_handlers.restype = [SUNContext], ctypes.c_int
_push_handler = sundials_core.SUNContext_PushErrHandler


class _HeldInputs:
    """The inputs as fmpy's solver sees them: set by the master at communication points, held between."""

    @staticmethod
    def apply(time: float, **_) -> None:
        """Nothing to do: the master set the inputs of this step before it."""


class IntegrationError(FMUError):
    """CVode failed (too many steps, error test or convergence failures); the message is CVode's."""


#: ``call(pointer, n)`` of one FMU function on an array of doubles (states, derivatives, ...).
ArrayCall = Callable[[ctypes.POINTER(ctypes.c_double), int], None]


class Integrator(CVodeSolver):
    """CVode on one Model Exchange instance's equations (see the module docstring).

    Parameters
    ----------
    name : str
        The instance, for messages.
    n_states, n_indicators : int
        Numbers of continuous states and of event indicators.
    get_x, set_x, get_dx, get_z, get_nominals : callable
        ``f(pointer, n)``: the FMU's continuous states (get and set), their derivatives,
        the event indicators and the states' nominal values; each raises FMUError when the
        FMU call fails.
    set_time : callable
        ``f(t)``: the FMU's time [the model's time unit].
    start : float
        The time the states are at [the model's time unit].
    tolerance : float
        The relative error the run may have (> 0): CVode's relative tolerance is
        ``tolerance * LOCAL_ERROR_FRACTION``, its absolute tolerance of each state that
        times the state's nominal value.
    max_step : float
        Largest internal step [the model's time unit] (inf: none), so that no event
        indicator crosses zero twice unseen within a step.
    """

    def __init__(self, name: str, n_states: int, n_indicators: int, get_x: ArrayCall, set_x: ArrayCall,
                 get_dx: ArrayCall, get_z: ArrayCall, get_nominals: ArrayCall,
                 set_time: Callable[[float], None], start: float, tolerance: float,
                 max_step: float = math.inf) -> None:
        self.name = name
        self.failure: FMUError | None = None
        self.tolerance = tolerance
        super().__init__(nx=n_states, nz=n_indicators, get_x=get_x, set_x=set_x, get_dx=get_dx,
                         get_z=get_z, get_nominals=get_nominals, set_time=set_time, input=_HeldInputs(),
                         startTime=start, maxStep=max_step,
                         relativeTolerance=tolerance * LOCAL_ERROR_FRACTION,
                         maxNumSteps=MAX_STEPS)
        _clear_handlers(self.sunctx)  # CVode's messages go to error_info only, not to stderr
        _push_handler(self.sunctx, self.ehfun_, None)
        self._reached = realtype(0.0)
        self._roots = np.zeros(max(n_indicators, 1), dtype=np.int32)
        self._roots_pointer = np.ctypeslib.as_ctypes(self._roots)
        #: The time the states are at [the model's time unit].
        self.time = start

    def f(self, t, y, ydot, user_data) -> int:
        """The right-hand side: a failed FMU call stops CVode (-1) and is kept for :meth:`advance`."""
        try:
            return super().f(t, y, ydot, user_data)
        except FMUError as error:
            self.failure = error
            return -1

    def g(self, t, y, gout, user_data) -> int:
        """The root function (the event indicators); a failed FMU call stops CVode (-1)."""
        try:
            return super().g(t, y, gout, user_data)
        except FMUError as error:
            self.failure = error
            return -1

    def restart(self, time: float) -> None:
        """Start again at ``time`` from the FMU's current states (after an event, a set, a rollback)."""
        self.reset(time)
        self.time = time

    def advance(self, target: float) -> tuple[float, bool]:
        """Integrate from :attr:`time` towards ``target``, stopping at the first state event.

        Returns
        -------
        (float, bool)
            The time reached (``target`` exactly, or the time of a state event located by
            CVode's root finding) and whether a state event stopped it there; the FMU's
            states are those of the time reached, its time is not set.

        Raises
        ------
        FMUError
            An FMU call failed during the integration (that call's error).
        IntegrationError
            CVode failed (its message: too much work, error test failures, ...).
        """
        self.failure = None
        _set_stop_time(self.cvode_mem, target)
        if not self.discrete:
            self.get_x(self.px, self.nx)
        flag = CVode(self.cvode_mem, target, self.x, ctypes.byref(self._reached), CV_NORMAL)
        if self.failure is not None:
            raise self.failure
        if flag < 0:
            code, _, _, message = self.error_info or (flag, "", "", "CVode failed")
            raise IntegrationError(self.name, "CVode", self.time, f"error {code} ({message.strip()})", [])
        if not self.discrete:
            self.set_x(self.px, self.nx)
        self.time = float(self._reached.value)
        found = flag == CV_ROOT_RETURN and self.nz > 0
        if found:
            CVodeGetRootInfo(self.cvode_mem, self._roots_pointer)
        return (target if self.time >= target else self.time), bool(found and self._roots[:self.nz].any())

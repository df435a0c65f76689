"""FMI 3.0 Co-Simulation test FMUs written in C, built at test time, and a small loop to run them.

The FMUs are compiled by ``tests/conformance/cfmu3/build.py`` (``models/<name>.c``
over the generic front end ``framework.c``; the FMI 3.0 headers are the ones
fmpy installs) into a temporary folder, once per test session:

.. code-block:: python

    # in a test of tests/conformance, whose conftest.py holds the fixture
    def test_something(fmi3_fmu):
        path = fmi3_fmu("time_events")              # Path of time_events.fmu

Every FMU is FMI 3.0 Co-Simulation, passes ``fmpy validate``, has the
independent variable ``time`` (value reference 0), refuses calls outside the
standard's state machine with fmi3Error and a log message, and implements no
Model Exchange, Scheduled Execution, clocks, derivatives or state serialization
(fmi3Error with a log message).  Each is checked against its analytic values by
``tests/conformance/test_fmi3_material.py``.

``time_events``
    Time events.  Outputs ``y`` (Float64, vr 1) and ``n`` (Int32, vr 2):
    ``n(t)`` = number of event times ``T = (0.3, 0.7, 1.5, 2.0)`` s with
    ``T[j] <= t``, ``y(t) = LEVEL[n(t)]`` with ``LEVEL = (0, 1.5, -2, 4.25, 0.5)``.
    hasEventMode, mightReturnEarlyFromDoStep, canHandleVariableCommunicationStepSize,
    canGetAndSetFMUState.  With ``eventModeUsed``: after
    fmi3ExitInitializationMode (Event Mode) fmi3UpdateDiscreteStates gives
    ``nextEventTimeDefined``, ``nextEventTime = 0.3``; a doStep that reaches an
    event time (within 1e-9 s) returns ``eventHandlingNeeded`` with y, n still
    the values before the event; if the event lies inside the step and
    ``earlyReturnAllowed``, doStep stops there (``earlyReturn``,
    ``lastSuccessfulTime = T[j]``); fmi3UpdateDiscreteStates in Event Mode
    applies the events due and publishes the next event time (none after 2.0 s).
    Without Event Mode doStep applies the events itself (and still returns early
    at one inside the step when allowed), so y, n at every communication point
    are the values just after its events.

``bouncing_ball``
    State events at analytic times.  Outputs ``h`` [m] (vr 1), ``v`` [m/s]
    (vr 2); parameters ``g = 10`` (3), ``e = 0.5`` (4), ``h0 = 5`` (5),
    ``v_min = 1`` (6).  ``h' = v``, ``v' = -g``, flight integrated exactly; at
    ``h = 0`` falling, ``v := e |v|``, or rest for good (``h = v = 0``) when
    ``e |v| < v_min``.  Impacts at t = 1, 2, 2.5, 2.75 s with speeds 10, 5,
    2.5, 1.25 m/s; ``h(t) = h_k + u_k (t - t_k) - 5 (t - t_k)^2`` on the flight
    from ``t_k`` with upward speed ``u_k`` = 0, 5, 2.5, 1.25 (``h_0 = 5``, else 0);
    at rest from 2.75 s.  hasEventMode, mightReturnEarlyFromDoStep,
    canHandleVariableCommunicationStepSize, canGetAndSetFMUState.  An impact
    inside a step with ``earlyReturnAllowed`` ends the step there (``earlyReturn``,
    ``lastSuccessfulTime`` = impact time, ``h = 0``); with ``eventModeUsed``
    the step that reaches an impact (early or at its end) returns
    ``eventHandlingNeeded`` with ``v`` the impact velocity (-10, -5, -2.5,
    -1.25) and fmi3UpdateDiscreteStates bounces; otherwise doStep bounces
    itself, also inside a step when early return is not allowed.

``tolerance_probe3``
    Output ``tolerance`` (vr 1): the relative tolerance fmi3EnterInitializationMode
    gave it, 0 if none was defined; its DefaultExperiment states ``tolerance="1e-07"``.

``stop_at``
    Termination from doStep.  Output ``x`` (vr 1) = ``r (t - t_start)``;
    parameters ``r = 2`` (2), ``t_stop = 0.75`` s (3).  The doStep that reaches
    ``t_stop`` (within 1e-9 s) returns ``terminateSimulation`` with fmi3OK; one
    that would pass it stops at ``t_stop`` (``lastSuccessfulTime = t_stop``,
    ``x = r t_stop``, ``earlyReturn`` if allowed).  A later doStep is fmi3Error
    ("the model has ended the simulation").  mightReturnEarlyFromDoStep,
    canHandleVariableCommunicationStepSize, canGetAndSetFMUState; no Event Mode.

``all_types``
    Every FMI 3 type, direct feedthrough (declared as Output dependencies,
    ``dependenciesKind="constant"``).  For the k-th type of Float32, Float64,
    Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Boolean, String,
    Binary, Enumeration (type ``Option``: 1 one, 2 two, 3 three; an Int64 in
    the API) the input ``<T>_input`` has vr 2k-1 and the output
    ``<T>_output = <T>_input`` vr 2k (1, 2 Float32 ... 27, 28 Enumeration),
    equal bit for bit and without a doStep (outputs are recomputed before every
    get).  Start values 0, false, "Set me!", b"foo", 1.  Arrays:
    ``fixed_input`` (vr 30, Float64[3], start 1 2 3) -> ``fixed_output`` (31);
    ``sized_input`` (32, Float64[n], start 0) -> ``sized_output`` (33) and
    ``sized_sum`` (34, the sum of ``sized_input``), where ``n`` (vr 29, UInt64,
    start 4, max 8) is a structural parameter, settable only in Configuration
    Mode (more than 8 is refused at fmi3ExitConfigurationMode).
    canHandleVariableCommunicationStepSize, canGetAndSetFMUState.

``partial_api``
    Part of the API only.  Input ``u`` (vr 1, Float64, start 1); outputs
    ``y = 2 u`` (2, Float64), ``z = float32(u)`` (3, Float32), ``k`` (4, Int32,
    number of doSteps).  fmi3GetInt32 and fmi3SetInt32 log "fmi3GetInt32: not
    implemented by this FMU" (resp. Set) and return fmi3Error; the FMU-state
    functions log "... not supported (canGetAndSetFMUState=false)" and return
    fmi3Error.  canHandleVariableCommunicationStepSize only.

``partial_api_no_get_float32``
    The same source and modelDescription built without the ``fmi3GetFloat32``
    symbol (the library lacks it; ``fmpy.fmi3.FMU3Slave`` raises
    AttributeError when it loads the library).

``oscillator_mass3`` and ``oscillator_mass2``
    One mass of the two-mass oscillator (``tests/conformance/two_mass_oscillator.py``),
    ``m x'' = -c x - d v + F_in - F_out``, ``F_out = c_k (x - x_in) + d_k (v - v_in)``,
    as FMI 3.0 and as FMI 2.0 from one C source (``cfmu3/models/oscillator_mass.c``,
    the arithmetic of the FMI 2 suite's ``oscillator_mass``): classical
    Runge-Kutta on 200 sub-steps per communication step with the inputs held.
    Same variable names as the FMI 2 model: inputs ``F_in``, ``x_in``,
    ``v_in``; outputs ``x``, ``v``, ``F_out`` (direct feedthrough from
    ``x_in``, ``v_in``); parameters ``m = 1``, ``c = 1``, ``d = 0``, ``c_k = 0``,
    ``d_k = 0``, ``x0 = 0``, ``v0 = 0``.  FMI 3 value references are the FMI 2
    ones plus one (0 is time).  For the same communication steps the two
    builds give the same numbers bit for bit, so
    ``oscillator_system(fmi3_fmu("oscillator_mass3"))`` and the same system on
    ``oscillator_mass2`` can be compared with ``==``; with the benchmark's
    parameters a fixed-step Jacobi coupling is 0.0453 from the monolithic
    solution over 5 s at h = 0.01 (first order: 0.0223 at h = 0.005).
    canHandleVariableCommunicationStepSize, canGetAndSetFMUState.
"""

from __future__ import annotations

import shutil
import tempfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from tests.conformance.cfmu3.build import RECIPES, build_fmu

#: The FMU names the fixture ``fmi3_fmu`` (tests/conformance/conftest.py) builds.
NAMES = tuple(sorted(RECIPES))


def slave(path: str | Path, *, event_mode: bool = False, early_return: bool = False,
          logger: Callable[[int, str], None] | None = None, name: str = "instance"):
    """An instantiated ``fmpy.fmi3.FMU3Slave`` of the FMU at ``path`` (extracted into a temporary folder).

    Parameters
    ----------
    path : str or Path
        The FMU.
    event_mode, early_return : bool
        ``eventModeUsed`` and ``earlyReturnAllowed`` of fmi3InstantiateCoSimulation.
    logger : callable, optional
        ``logger(status, message)`` for the FMU's log messages (default: fmpy prints them).
    name : str
        Instance name.

    Returns
    -------
    fmpy.fmi3.FMU3Slave
        Instantiated; ``slave.unzipDirectory`` is removed by :func:`free`.
    """
    from fmpy import extract, read_model_description
    from fmpy.fmi3 import FMU3Slave

    description = read_model_description(str(path))
    unzipped = extract(str(path), tempfile.mkdtemp(prefix="fmi3_slave_"))
    fmu = FMU3Slave(guid=description.guid, unzipDirectory=unzipped,
                    modelIdentifier=description.coSimulation.modelIdentifier, instanceName=name)
    log = None
    if logger is not None:
        def log(environment, status, category, message):  # noqa: ARG001 - fmpy's callback signature
            logger(status, message.decode())
    fmu.instantiate(eventModeUsed=event_mode, earlyReturnAllowed=early_return, logMessage=log)
    return fmu


def free(fmu) -> None:
    """Terminate and free ``fmu`` (from :func:`slave`), remove its extracted folder."""
    try:
        fmu.terminate()
    finally:
        fmu.freeInstance()
        shutil.rmtree(fmu.unzipDirectory, ignore_errors=True)


@dataclass
class Run:
    """What :func:`run` recorded: one row per communication point, two at an event (before, after).

    Attributes
    ----------
    time : list of float
        The row's time [s].
    values : dict of str to list
        Per recorded variable name, its value at each row.
    status : str
        ``"completed"``, or ``"terminated"`` when the FMU asked to end the run.
    early_returns : list of float
        The times doStep returned early at.
    """

    time: list[float] = field(default_factory=list)
    values: dict[str, list] = field(default_factory=dict)
    status: str = "completed"
    early_returns: list[float] = field(default_factory=list)


def _getter(fmu, variable) -> Callable[[], object]:
    kind = "Int64" if variable.type == "Enumeration" else variable.type
    get = getattr(fmu, f"get{kind}")
    if variable.dimensions:
        return lambda: list(get([variable.valueReference], nValues=_size(fmu, variable)))
    return lambda: get([variable.valueReference])[0]


def _size(fmu, variable) -> int:
    size = 1
    for dimension in variable.dimensions:
        if dimension.valueReference is not None:
            size *= int(fmu.getUInt64([dimension.valueReference])[0])
        else:
            size *= int(dimension.start)
    return size


def run(path: str | Path, stop: float, step: float, names: list[str], *, event_mode: bool = False,
        early_return: bool = False, start: float = 0.0) -> Run:
    """Run the FMU at ``path`` alone from ``start`` to ``stop`` with communication step ``step`` [s].

    The loop of an event-aware master: with ``event_mode`` it runs the event
    iteration after initialization and wherever doStep asks for it, records a
    row before and after each event, and shortens a step to the published
    next event time; an early return continues from ``lastSuccessfulTime``;
    ``terminateSimulation`` ends the run at ``lastSuccessfulTime``.

    Parameters
    ----------
    path : str or Path
        The FMU.
    stop, step, start : float
        Stop time, communication step and start time [s].
    names : list of str
        Variables to record.
    event_mode, early_return : bool
        ``eventModeUsed`` and ``earlyReturnAllowed``.

    Returns
    -------
    Run
        The recorded rows.
    """
    from fmpy import read_model_description

    description = read_model_description(str(path))
    by_name = {v.name: v for v in description.modelVariables}
    fmu = slave(path, event_mode=event_mode, early_return=early_return)
    result = Run(values={n: [] for n in names})
    try:
        fmu.enterInitializationMode(startTime=start, stopTime=stop)
        fmu.exitInitializationMode()
        getters = {n: _getter(fmu, by_name[n]) for n in names}

        def record(t: float) -> None:
            result.time.append(t)
            for n in names:
                result.values[n].append(getters[n]())

        next_event = None

        def event_iteration() -> bool:
            nonlocal next_event
            need, terminate, next_event = True, False, None
            while need and not terminate:
                need, terminate, _, _, defined, at = fmu.updateDiscreteStates()
                next_event = at if defined else None
            fmu.enterStepMode()
            return terminate

        if event_mode and event_iteration():
            result.status = "terminated"
        time = start
        record(time)
        k = 0
        while result.status == "completed" and time < stop - 1e-9 * step:
            target = min(start + (k + 1) * step, stop)
            if next_event is not None and time < next_event < target - 1e-12:
                target = next_event
            event, terminate, early, last = fmu.doStep(currentCommunicationPoint=time,
                                                       communicationStepSize=target - time)
            if early:
                result.early_returns.append(last)
            time = last if (early or terminate) else target
            if abs(time - (start + (k + 1) * step)) <= 1e-9 * step:
                k += 1
            record(time)
            if terminate:
                result.status = "terminated"
            elif event_mode and event:
                fmu.enterEventMode()
                if event_iteration():
                    result.status = "terminated"
                record(time)
    finally:
        free(fmu)
    return result


def all_fmus(folder: str | Path) -> Iterator[Path]:
    """Build every FMU of :data:`NAMES` into ``folder``; yield their paths (for use outside pytest)."""
    for name in NAMES:
        yield build_fmu(name, folder)

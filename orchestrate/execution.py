"""One execution owns the simulation loop: initialize, step, observe, clean up.

    limit = algorithm.step_limit(stop, recorder.next_sample_time, inputs.next_row_time)
    while t is before stop:
        t_new = algorithm.advance(t, limit(t));  observers.step_complete(t_new)

(the algorithms' contract: :class:`orchestrate.algorithms.MasterAlgorithm`).

Initialization sets parameters, enters initialization mode, exchanges the
initial values (:meth:`orchestrate.exchange.Exchange.initialize`: every output
read, then every input set in feedthrough order, algebraic loops iterated to a
fixed point), leaves initialization mode and exchanges once more, so every
input holds its source's value at the start time.
"""

from __future__ import annotations

import dataclasses
import time as wallclock
import warnings
from pathlib import Path
from collections.abc import Sequence

from .algorithms import Terminated, make_algorithm
from .coupling import build_ports
from .experiment import Experiment
from .errors import (AlgebraicLoopWarning, FMUError, NonFiniteValueError, OrchestrateError,
                     OrchestrateWarning, ValidationError, Problem)
from .exchange import loop_note
from .feedthrough import describe
from .fmi_types import NOT_NUMBERS
from .fmu import FMUFile, Slave
from .instances import new_instance
from .inputs import FileInputs, InputSource, bind_inputs
from .interrupts import defer_interrupts
from .observers import FiniteCheck, Observer, ProgressBar, Recorder
from .plan import compiled_run, executor_choice, thread_count
from .results import Result
from .references import UnknownReferenceError, lookup, split_reference
from .structure import CheckedSystem, System
from .timegrid import check_grid, tolerance


def _recordable(info) -> str | None:
    """Why the variable ``info`` (a VariableInfo) cannot be recorded, or None if it can."""
    if info.type in NOT_NUMBERS:
        return f"a {info.type} variable"
    if info.shape:
        return f"an array variable (shape {info.shape})"
    return None


def _with_elements(references: list[str], fmus: dict[str, FMUFile]) -> list[str]:
    """``references`` with each array (``a.x``) replaced by its elements (``a.x[1]``, ...)."""
    result = []
    for ref in references:
        instance, name = split_reference(ref)
        variables = fmus[instance].variables if instance in fmus else {}
        if name in variables and variables[name].shape:
            result.extend(f"{instance}.{n}" for n, v in variables.items() if v.array == name)
        else:
            result.append(ref)
    return result


def _recorded_variables(system: System, fmus: dict[str, FMUFile],
                        variables: list[str] | None) -> dict[str, list[str]]:
    if variables is None:  # every scalar output that has a number type
        return {n: [v for v in fmus[n].names("output") if _recordable(fmus[n].variables[v]) is None]
                for n in system.instances}
    recorded: dict[str, list[str]] = {}
    problems = []
    for ref in variables:
        try:
            instance, name, info = lookup(ref, fmus, "output")
        except UnknownReferenceError as error:
            problems.append(Problem(ref, f"cannot record: {error}"))
            continue
        refusal = _recordable(info)
        if info.shape and info.type not in NOT_NUMBERS:  # an array: its elements
            recorded.setdefault(instance, []).extend(
                n for n in fmus[instance].variables if fmus[instance].variables[n].array == name)
        elif refusal:
            problems.append(Problem(ref, f"cannot record {refusal}"))
        else:
            recorded.setdefault(instance, []).append(name)
    if problems:
        raise ValidationError(problems)
    return recorded


class Execution:
    """A prepared run of a checked system; use :func:`simulate` unless you need the steps.

    Parameters
    ----------
    checked : CheckedSystem
        What to simulate, as :meth:`orchestrate.System.check` returns it (FMUs
        opened, start values and connections resolved).
    experiment : Experiment
        When and how; unset values come from the FMUs' DefaultExperiment.
    inputs : str, Path, array or mapping, optional
        Inputs from a table (CSV file: ``time`` and ``instance.variable`` columns),
        set before every step; see :mod:`orchestrate.inputs`.
    variables : list of str, optional
        ``instance.variable`` to record (None: every output).
    observers : sequence of Observer
        More :class:`~orchestrate.observers.Observer` objects, told of the run after
        the built-in ones (see :mod:`orchestrate.observers`).
    progress : bool, optional
        Show a progress bar (None: only on a terminal).
    slave_pool : optional
        Where instances come from and go back to, for many runs in one process
        (see :class:`orchestrate.sweep.pool.SlavePool`): an object with
        ``acquire(fmu, name) -> Slave`` (an instance fresh from fmi2Instantiate or
        fmi2Reset) and ``release(slave)`` (called once per acquired instance when the
        run ends). None (default): instantiate every FMU and free it after the run.
    executor : str, optional
        ``auto``, ``python`` or ``compiled``: who takes the steps (see :mod:`orchestrate.plan`;
        None: ``$ORCHESTRATE_EXECUTOR``, else ``auto``).  The results are the same bit for bit.
    threads : int
        Threads the compiled executor makes the steps of one communication point on
        (default 1; see :mod:`orchestrate.plan`).
    """

    def __init__(self, checked: CheckedSystem, experiment: Experiment, *,
                 inputs: InputSource | None = None, variables: list[str] | None = None,
                 observers: Sequence[Observer] = (), progress: bool | None = None,
                 slave_pool=None, executor: str | None = None, threads: int = 1) -> None:
        if not isinstance(checked, CheckedSystem):
            raise OrchestrateError("Execution takes a checked system: Execution(system.check(), "
                                   "experiment), or use simulate(system, ...)")
        if not isinstance(experiment, Experiment):
            raise OrchestrateError(f"Execution takes an Experiment, not {type(experiment).__name__}: "
                                   "Execution(checked, Experiment(stop_time=..., step_size=...))")
        self.checked = checked
        self.system = checked.system
        self.slave_pool = slave_pool
        self.executor = executor_choice(executor)
        self.threads = thread_count(threads)
        #: Whether the compiled executor took the steps it covers (known once the run began).
        self.compiled = False
        self.fmus = checked.fmus
        #: The experiment with every default filled in from the FMUs.
        self.experiment = experiment.with_defaults(self.fmus)
        self.start_time, self.stop_time, self.step_size = (
            self.experiment.start_time, self.experiment.stop_time, self.experiment.step_size)
        self.algorithm = make_algorithm(self.experiment.algorithm, self.step_size,
                                        **self.experiment.algorithm_options)
        if self.algorithm.needs_state:
            lacking = [n for n, f in self.fmus.items() if not f.can_get_set_state]
            if lacking and self.algorithm.early_return:
                early = [n for n, f in self.fmus.items() if f.might_return_early]
                raise OrchestrateError(
                    f"early return rolls every instance back to the time an FMU returned early "
                    f"({', '.join(early) or 'none of them may'}), which needs FMU state that "
                    f"{', '.join(lacking)} cannot save and restore: run without early_return")
            if lacking:
                raise OrchestrateError(f"algorithm {self.algorithm.name!r} saves and restores FMU "
                                       f"state, which {', '.join(lacking)} cannot do: choose "
                                       "jacobi, gauss_seidel or breakpoints")
        check_grid(self.start_time, self.stop_time, self.step_size)
        #: The run ends at the first communication point not before this time.
        self.end_time = self.stop_time - tolerance(self.step_size)  # timegrid.before(t, stop)
        self.recorded = _recorded_variables(self.system, self.fmus, variables)
        self.requested = _with_elements(variables, self.fmus) if variables else None
        if self.step_size > self.stop_time - self.start_time:
            warnings.warn(f"step size {self.step_size:g} is larger than the run from "
                          f"{self.start_time:g} to {self.stop_time:g}: the run takes a single step "
                          f"of {self.stop_time - self.start_time:g}. Choose a step size of at most "
                          f"{self.stop_time - self.start_time:g}", OrchestrateWarning, stacklevel=3)
        self.recorder = Recorder(self.recorded, self.experiment.output_interval)
        self.recorder.check_fits(self.start_time, self.stop_time, self.step_size,
                                 sum(len(names) for names in self.recorded.values()))
        self.inputs = None if inputs is None else FileInputs(
            bind_inputs(inputs, self.system, self.fmus), self.step_size)
        # the finite check comes before the recorder: a NaN stops the run before it is recorded
        self.finite_check = FiniteCheck()
        self.observers = [self.finite_check, self.recorder, ProgressBar(progress), *observers]
        self._started: list[Observer] = []  # the observers told of the initialization
        self.slaves: dict[str, Slave] = {}
        #: The relative tolerance [1] each instance is given (None: none defined), see
        #: :meth:`~orchestrate.experiment.Experiment.tolerance_for`.
        self.tolerances = {name: self.experiment.tolerance_for(self.fmus[name])
                           for name in self.system.instances}
        #: The algebraic loops of the system (known after initialization).
        self.algebraic_loops: list[str] = []

    def _instance_options(self, fmu: FMUFile) -> dict[str, bool]:
        """How an instance of ``fmu`` is made for this run's algorithm: an FMI 3 instance
        uses Event Mode where the FMU has it and the algorithm handles events, and may
        return early where the algorithm asks for it (see :mod:`orchestrate.events`)."""
        if fmu.fmi_version < 3:
            return {}
        return {"event_mode": self.algorithm.handles_events,
                "early_return": self.algorithm.early_return}

    def _instantiate(self) -> None:
        for name in self.system.instances:
            fmu = self.fmus[name]
            options = self._instance_options(fmu)
            if self.slave_pool is not None:
                slave = self.slave_pool.acquire(fmu, name, **options)
            else:
                slave = new_instance(fmu, name, **options)
            self.slaves[name] = slave
            slave.setup_experiment(self.start_time, self.stop_time, self.tolerances[name])
            slave.set(self.checked.start_values[name])
            slave.enter_initialization_mode()
            if self.inputs is not None:
                slave.set(self.inputs.start_values(name, self.start_time))

    def initialize(self) -> None:
        """Instantiate, set parameters, propagate initial values, leave initialization mode."""
        self._instantiate()
        connections = [(*c.split(), c.factor, c.offset) for c in self.checked.connections]
        self.ports = build_ports(self.slaves, connections, self.recorded)
        if self.inputs is not None:  # before the exchange is prepared: it sets them
            self.inputs.attach(self.ports)
        self.algorithm.setup(self.ports, self.start_time)
        # the algorithm's exchange checks every step's values before an instance steps on them
        self.finite_check.every_step = not self.algorithm.checks_finite
        exchange = self.algorithm.exchange
        self.algebraic_loops = [describe(loop) for loop in exchange.loops]
        for loop in self.algebraic_loops:
            warnings.warn(loop_note(loop), AlgebraicLoopWarning, stacklevel=3)
        exchange.initialize(self.start_time)
        for port in self.ports:
            port.slave.exit_initialization_mode()
        exchange.initialize(self.start_time)
        for observer in self.observers:
            self._started.append(observer)
            observer.simulation_initialized(self.ports, self.start_time, self.stop_time, self.step_size)

    def run(self) -> Result:
        """Run to the stop time (or until an FMU ends the run) and return the result.

        Ctrl-C stops the run between steps with KeyboardInterrupt, never inside an
        FMU call (see :mod:`orchestrate.interrupts`).
        """
        with defer_interrupts() as self._interrupts:
            return self._run()

    def _run(self) -> Result:
        began = wallclock.perf_counter()
        status, message, t = "completed", "", self.start_time
        try:
            self.initialize()
            stop, recorder, observers = self.stop_time, self.recorder, self.observers
            algorithm = self.algorithm
            events = algorithm.events if algorithm.events.active else None
            # the algorithm says which of the stop time, the sample times and the rows bound a step
            limit = algorithm.step_limit(stop, recorder.next_sample_time,
                                         None if self.inputs is None else self.inputs.next_row_time)
            end = self.end_time
            fast = compiled_run(self, self.executor)  # the steps it covers, in compiled code
            self.compiled = fast is not None
            while t < end:
                if fast is not None:  # up to where Python must take the step, or complete the point
                    t = fast.run(t)
                    fast.raise_failure()  # the step from t failed: as the Python executor says
                    self._interrupts.check()
                    if not (fast.python_step or fast.python_point):
                        continue
                if fast is None or fast.python_step:
                    t = algorithm.advance(t, stop if limit is None else limit(t))
                for observer in observers:
                    observer.step_complete(t)
                if events is not None and events.pending(t):  # the values before it are recorded: handle it
                    ended = events.handle(t)
                    for observer in observers:
                        observer.event_handled(t)
                    if ended is not None:
                        raise Terminated(ended, t, self.slaves[ended].messages[-5:])
                self._interrupts.check()
        except Terminated as ended:  # its last point is kept, at its last successful time
            try:  # the values read there are checked as every step's are
                self.finite_check.check(ended.time)
            except NonFiniteValueError as error:  # the points before it are kept
                error.result = self._result(t, "failed", str(error), began)
                raise error from None
            status, message, t = "terminated", str(ended), ended.time
        except FMUError as error:
            self._interrupts.check()  # an FMU that failed because of the interrupt
            error.result = self._result(t, "failed", str(error), began)
            raise
        finally:
            for observer in self._started:
                observer.simulation_finished(t)
            self.close()
        return self._result(t, status, message, began)

    def _result(self, t: float, status: str, message: str, began: float) -> Result:
        times, values = self.recorder.data()
        # The recorder groups columns by instance and type for speed; a result lists
        # them as requested (or in each FMU's model-description order).
        wanted = self.requested or [f"{i}.{n}" for i, names in self.recorded.items() for n in names]
        columns = list(dict.fromkeys(c for c in wanted if c in self.recorder.columns))
        values = values[:, [self.recorder.columns.index(c) for c in columns]]
        units = {}
        for column in columns:
            instance, name = split_reference(column)
            unit = self.fmus[instance].variables[name].unit
            if unit:
                units[column] = unit
        info = {
            "algorithm": self.algorithm.name, "step_size": self.step_size,
            "time_unit": self.experiment.time_unit,
            "start_time": self.start_time, "stop_time": self.stop_time, "end_time": t,
            "fmu_steps": self.algorithm.fmu_steps, "rejected_steps": self.algorithm.rejected,
            "events": self.algorithm.events.count if hasattr(self.algorithm, "events") else 0,
            "early_returns": getattr(self.algorithm, "early_returns", 0),
            "algebraic_loops": self.algebraic_loops,
            "tolerances": dict(self.tolerances),
            "wall_time_s": wallclock.perf_counter() - began,
            "instances": {n: str(Path(s.path)) for n, s in self.system.instances.items()},
            "interfaces": {n: fmu.interface for n, fmu in self.fmus.items()},
        }
        return Result(times, columns, values, units, status, message, info)

    def close(self) -> None:
        """Terminate and free every instance (safe to call more than once)."""
        for slave in self.slaves.values():
            if self.slave_pool is not None:
                self.slave_pool.release(slave)
                continue
            try:
                slave.terminate()
            finally:
                slave.free()
        self.slaves.clear()


def simulate(system: System, experiment: Experiment | None = None, *,
             inputs: InputSource | None = None, variables: list[str] | None = None,
             observers: Sequence[Observer] = (), progress: bool | None = None,
             executor: str | None = None, threads: int = 1, **experiment_keywords: object) -> Result:
    """Simulate a system and return its :class:`~orchestrate.results.Result`.

    Parameters
    ----------
    system : System
        Instances and connections.
    experiment : Experiment, optional
        When and how (default: ``Experiment()``, every value from the FMUs'
        DefaultExperiment and the ``jacobi`` algorithm).
    inputs : str, Path, numpy structured array or mapping, optional
        Inputs from a table: a CSV file with ``time`` and ``instance.variable``
        columns (see :mod:`orchestrate.inputs`), as ``fmpy simulate --input-file``.
    variables : list of str, optional
        ``instance.variable`` names to record; None records every output.
    observers : sequence of Observer
        More observers of the run, told after the built-in ones (see :mod:`orchestrate.observers`).
    progress : bool, optional
        Progress bar; None shows one only on a terminal.
    executor : str, optional
        ``auto``, ``python`` or ``compiled`` (see :mod:`orchestrate.plan`); the results are
        the same bit for bit.
    threads : int
        Threads the compiled executor makes the steps of one communication point on (default
        1): C FMUs step in parallel, pythonfmu units one after another (see :mod:`orchestrate.plan`).
    **experiment_keywords
        Settings of the experiment (the fields of :class:`~orchestrate.experiment.Experiment`:
        ``start_time``, ``stop_time``, ``step_size`` in the models' time unit,
        ``algorithm`` (``jacobi``, ``gauss_seidel``, ``breakpoints``, ``adaptive``),
        ``algorithm_options``, ``output_interval``, ``time_unit``, ``tolerance``); they replace
        those of ``experiment``.

    Raises
    ------
    ValidationError
        The system has problems (every one is listed).
    OrchestrateError
        The experiment is not valid (the message names the setting), or an
        unknown keyword is given.
    FMUError
        An FMU failed; the exception names instance, call, time and the FMU's
        messages, and carries the partial result as ``.result``.

    Examples
    --------
    >>> result = simulate(system, stop_time=8.0, step_size=1e-3)             # doctest: +SKIP
    >>> result = simulate(system, Experiment(0.0, 8.0, 1e-3, "breakpoints"))  # doctest: +SKIP
    """
    return Execution(system.check(), _experiment_of(experiment, experiment_keywords),
                     inputs=inputs, variables=variables, observers=observers,
                     progress=progress, executor=executor, threads=threads).run()


def _experiment_of(experiment: Experiment | None, keywords: dict[str, object]) -> Experiment:
    """``experiment`` (default ``Experiment()``) with the settings given as keywords replaced."""
    if experiment is None:
        experiment = Experiment()
    elif not isinstance(experiment, Experiment):
        raise OrchestrateError(f"simulate's second argument is an Experiment, not {experiment!r}: "
                               "pass stop_time=..., step_size=... as keywords")
    known = {f.name for f in dataclasses.fields(Experiment)}
    unknown = sorted(set(keywords) - known)
    if unknown:
        raise OrchestrateError(f"simulate has no setting {', '.join(map(repr, unknown))}: the "
                               f"experiment's settings are {', '.join(sorted(known))}")
    return dataclasses.replace(experiment, **keywords) if keywords else experiment

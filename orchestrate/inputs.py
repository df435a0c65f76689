"""Inputs from files: any input of any instance fed from a table, as ``fmpy simulate --input-file``.

The table is a CSV file (or an array, see :func:`read_table`) whose first column
is ``time`` and whose other columns name inputs:

``instance.variable``
    an input of one instance;
``variable``
    an input of the only instance of a one-instance system (so fmpy and
    Reference-FMUs input files work as they are);
``...:hold``
    a Real column held between rows instead of interpolated.

Real inputs are linear between rows (held if the column says ``:hold`` or the
variable's variability is discrete, as fmpy does); Integer, Boolean and String
inputs are held.  A time written on two rows is a step: before it the earlier
row's segment applies, at and after it the later row.  Before the first row the
first value holds, after the last row the last value.

Values are set with the other inputs of their instance: in initialization
mode at the start time, and at every communication point in the exchange's
feedthrough-ordered pass (:mod:`orchestrate.exchange`; under ``gauss_seidel``
right before the instance steps), so an output that depends directly on a file
input is read again before another instance takes it or it is recorded.  At a
time that is the same as a row's (within the master's tolerance,
:mod:`orchestrate.timegrid`) the row's own value is set, exactly.  The
fixed-step algorithms (``jacobi``, ``gauss_seidel``) keep their grid; ``breakpoints`` and ``adaptive`` also place
communication points on the rows' times, so a step or a kink of the table is
never stepped over.
"""

from __future__ import annotations

import csv
import hashlib
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Union

import numpy as np

from .coupling import Port
from .errors import Problem, ValidationError
from .fmi_types import FLOATS, storage
from .fmu import WARNING, FMUFile, call_type
from .references import split_reference, unknown_variable
from .structure import System
from .timegrid import before, first_after, tolerance
from .values import not_settable, to_fmi

#: Column suffix that holds a Real input between rows instead of interpolating it.
HOLD_SUFFIX = ":hold"
TIME_COLUMN = "time"


@dataclass(frozen=True)
class InputTable:
    """Raw table of inputs: times and the cells of each named column.

    Parameters
    ----------
    source : str
        Where the table comes from (a file name, or ``inputs``), for messages.
    times : numpy.ndarray
        Row times, non-decreasing [the models' time unit].
    columns : dict
        Column name -> list of cells (text or Python values), one per row.
    rows : list of str
        How to name each row in messages (``line 3``).
    """

    source: str
    times: np.ndarray
    columns: dict[str, list[object]]
    rows: list[str]

    def fingerprint(self) -> str:
        """A digest of the times and cells (not of where they were read from)."""
        digest = hashlib.sha256(self.times.tobytes())
        for name, cells in self.columns.items():
            digest.update(repr((name, [str(c) for c in cells])).encode())
        return digest.hexdigest()[:16]


#: What may be given as ``inputs``: a CSV file, a numpy structured array, a mapping or a table.
InputSource = Union[str, Path, np.ndarray, Mapping, InputTable]


def read_table(inputs: InputSource) -> InputTable:
    """The :class:`InputTable` of a CSV file, a numpy structured array or a mapping.

    Parameters
    ----------
    inputs : str, Path, numpy structured array or mapping
        A CSV file (header row, first column ``time``); an array whose first field
        is ``time`` (as ``fmpy.simulate_fmu(input=...)`` takes); or a mapping of
        column name -> sequence with a ``time`` entry.

    Raises
    ------
    ValidationError
        The file cannot be read, has no ``time`` column, no rows, a row of the
        wrong length, a time that is not a finite number or that decreases.
    """
    if isinstance(inputs, InputTable):
        return inputs
    if isinstance(inputs, (str, Path)):
        return _read_csv(Path(inputs))
    if isinstance(inputs, np.ndarray) and inputs.dtype.names:
        names = list(inputs.dtype.names)
        data = {name: inputs[name].tolist() for name in names}
        return _table("inputs", names, data, [f"row {k + 1}" for k in range(len(inputs))])
    if isinstance(inputs, Mapping):
        names = list(inputs)
        data = {name: list(values) for name, values in inputs.items()}
        lengths = {len(v) for v in data.values()}
        if len(lengths) > 1:
            raise _error("inputs", "its columns have different lengths "
                                   f"({', '.join(f'{k}: {len(v)}' for k, v in data.items())}): "
                                   "give every column one value per time")
        count = lengths.pop() if lengths else 0
        return _table("inputs", names, data, [f"row {k + 1}" for k in range(count)])
    raise _error("inputs", f"cannot use {type(inputs).__name__}: give a CSV file, a numpy "
                           "structured array or a mapping of column -> values")


def _error(where: str, message: str) -> ValidationError:
    return ValidationError([Problem(where, message)])


def _read_csv(path: Path) -> InputTable:
    try:
        with path.open(newline="", encoding="utf-8") as file:
            lines = [row for row in csv.reader(file)]
    except OSError as error:
        raise _error(str(path), f"cannot read the input file: {error.strerror or error}") from None
    except (UnicodeDecodeError, csv.Error) as error:
        raise _error(str(path), f"is not a CSV text file: {error}") from None
    numbered = [(k + 1, row) for k, row in enumerate(lines) if any(cell.strip() for cell in row)]
    if not numbered:
        raise _error(str(path), "is empty: write a header row 'time,instance.variable,...' and "
                                "one row per time")
    (_, header), body = numbered[0], numbered[1:]
    names = [name.strip() for name in header]
    for line, row in body:
        if len(row) != len(names):
            raise _error(f"{path} line {line}", f"has {len(row)} cells but the header has "
                                                f"{len(names)} columns: one cell per column")
    data = {name: [row[k].strip() for _, row in body] for k, name in enumerate(names)}
    if len(data) != len(names):
        repeated = sorted({n for n in names if names.count(n) > 1})
        raise _error(str(path), f"names column(s) {', '.join(repeated)} twice: one column per input")
    return _table(str(path), names, data, [f"line {line}" for line, _ in body])


def _python_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _table(source: str, names: list[str], data: dict[str, list[object]], rows: list[str]) -> InputTable:
    if not names or names[0].lower() != TIME_COLUMN:
        raise _error(source, f"its first column is {names[0] if names else 'missing'!r}, not "
                             f"{TIME_COLUMN!r}: the first column holds the time of each row")
    if not rows:
        raise _error(source, "has no rows: write one row per time")
    if len(names) < 2:
        raise _error(source, "names no input: add columns 'instance.variable'")
    for name in names:  # Python's float() reads 1_0 as 10; a CSV file does not mean 10 by it
        for k, cell in enumerate(data[name]):
            if isinstance(cell, str) and "_" in cell and _python_number(cell):
                raise _error(f"{source} {rows[k]}", f"{name} {cell!r} is not a number as a CSV file "
                                                    "writes one (no '_' between digits)")
    times = np.empty(len(rows))
    for k, cell in enumerate(data[names[0]]):
        try:
            times[k] = float(cell)
        except (TypeError, ValueError):
            raise _error(f"{source} {rows[k]}", f"time {cell!r} is not a number") from None
        if not math.isfinite(times[k]):
            raise _error(f"{source} {rows[k]}", f"time {cell!r} is not a finite number")
        if k and times[k] < times[k - 1]:
            raise _error(f"{source} {rows[k]}", f"time {times[k]:g} comes after {times[k - 1]:g}: "
                                                "rows must be in time order (a time written twice "
                                                "is a step)")
    return InputTable(source, times, {n: data[n] for n in names[1:]}, rows)


@dataclass(frozen=True)
class InputSignal:
    """One input fed from a table column.

    Parameters
    ----------
    column : str
        The column's name in the table.
    instance, variable : str
        The input it feeds.
    type : str
        FMI type of the variable (``Real``, ``Integer``, ``Boolean``, ``String``).
    linear : bool
        Interpolate linearly between rows (Real only); else hold the row's value.
    times : numpy.ndarray
        Row times [the models' time unit].
    values : list
        The value of each row, of the variable's type.
    """

    column: str
    instance: str
    variable: str
    type: str
    linear: bool
    times: np.ndarray
    values: list

    def value_at(self, t: float, tolerance: float = 0.0) -> object:
        """The input's value at time ``t`` [the models' time unit]; a row that is the same time
        as ``t`` within ``tolerance`` (absolute, :func:`orchestrate.timegrid.same_time`) gives
        its own value."""
        times = self.times
        i = first_after(times, t, tolerance) - 1  # the last row not after t
        if i < 0:
            return self.values[0]
        if not self.linear or not before(times[i], t, tolerance) or i + 1 == len(times):
            return self.values[i]
        t0, t1 = times[i], times[i + 1]
        v0, v1 = self.values[i], self.values[i + 1]
        return v0 + (v1 - v0) * ((t - t0) / (t1 - t0))


def bind_inputs(inputs: InputSource, system: System, fmus: dict[str, FMUFile]) -> list[InputSignal]:
    """The signals of a table, checked against the system.

    Parameters
    ----------
    inputs : str, Path, numpy structured array, mapping or InputTable
        The table (see :func:`read_table`).
    system : System
        The system whose inputs it feeds.
    fmus : dict
        The system's opened FMUs by instance.

    Raises
    ------
    ValidationError
        Every problem of the table at once: a column naming an unknown instance
        or variable, a variable that is not an input, an input that a connection
        feeds already, the same input twice, a cell that is not a value of the
        input's type.
    """
    table = read_table(inputs)
    fed = {c.sink: c.source for c in system.connections}
    problems: list[Problem] = []
    signals: list[InputSignal] = []
    seen: dict[str, str] = {}
    for column, cells in table.columns.items():
        where = f"{table.source} column {column!r}"
        name, hold = (column[:-len(HOLD_SUFFIX)], True) if column.endswith(HOLD_SUFFIX) else (column, False)
        target = _resolve(name, system, fmus)
        if isinstance(target, str):
            problems.append(Problem(where, target))
            continue
        instance, variable = target
        info = fmus[instance].variables[variable]
        reference = f"{instance}.{variable}"
        refusal = not_settable(info, "run")
        if refusal:
            problems.append(Problem(where, f"{reference} {refusal}: "
                                           "a file feeds inputs only (set parameters with --set)"))
            continue
        if reference in fed:
            problems.append(Problem(where, f"{reference} is already fed by the connection from "
                                           f"{fed[reference]}: remove the column or the connection"))
            continue
        if reference in seen:
            problems.append(Problem(where, f"{reference} is fed by column {seen[reference]!r} already: "
                                           "one column per input"))
            continue
        seen[reference] = column
        if hold and storage(info.type) not in FLOATS:
            problems.append(Problem(where, f"{HOLD_SUFFIX} applies to Real inputs; {reference} is "
                                           f"{info.type}, which is always held"))
            continue
        values, bad = [], []
        for row, cell in zip(table.rows, cells):
            try:
                values.append(to_fmi(info.type, cell))
            except ValueError as error:
                bad.append(Problem(f"{table.source} {row} column {column!r}", f"{reference} {error}"))
        if bad:
            problems.extend(bad[:3])
            continue
        linear = storage(info.type) in FLOATS and not hold and info.variability != "discrete"
        signals.append(InputSignal(column, instance, variable, info.type, linear, table.times, values))
    if problems:
        raise ValidationError(problems)
    return signals


def _channel_key(slave, type_name: str) -> str:
    """The type of the set-channel of a file input of ``type_name``: the FMI 2 call type
    (an Enumeration is an Integer), an FMI 3 type as it is (a Float64 keyed ``Real``)."""
    if getattr(slave.fmu, "fmi_version", 2) >= 3:
        return "Real" if type_name == "Float64" else type_name
    return call_type(type_name)


def _resolve(name: str, system: System, fmus: dict[str, FMUFile]) -> tuple[str, str] | str:
    """(instance, variable) a column names, or the message saying why it names none."""
    for instance in sorted(system.instances, key=len, reverse=True):  # longest prefix first
        if name.startswith(instance + ".") and instance in fmus:
            variable = name[len(instance) + 1:]
            if variable in fmus[instance].variables:
                return instance, variable
            return unknown_variable(fmus[instance], variable, "input", instance=instance)
    if len(system.instances) == 1:
        (instance,) = system.instances
        if instance in fmus and name in fmus[instance].variables:
            return instance, name
        if instance in fmus:
            missing = unknown_variable(fmus[instance], name, "input")
            if "." in name:
                return (f"no instance {split_reference(name)[0]!r} (the instance is {instance}) "
                        f"and {missing}")
            return f"{missing} (or write {instance}.VARIABLE)"
    instance = split_reference(name)[0]
    return (f"names no input of the system: write instance.variable, the instances being "
            f"{', '.join(system.instances) or 'none'} (no instance {instance!r})")


class FileInputs:
    """Sets the table's inputs with the other inputs of each instance: in the exchange's
    feedthrough-ordered pass (:mod:`orchestrate.exchange`) and before each instance steps
    under ``gauss_seidel``.

    Parameters
    ----------
    signals : list of InputSignal
        From :func:`bind_inputs`.
    step_size : float
        Communication step h; a time that is the same as a row's within the tolerance of h
        (:func:`orchestrate.timegrid.tolerance`) is taken as the row's.
    """

    def __init__(self, signals: list[InputSignal], step_size: float) -> None:
        self.signals = signals
        self._tolerance = tolerance(step_size)
        self._row_times = np.unique(np.concatenate([s.times for s in signals])) if signals else np.zeros(0)

    def next_row_time(self, t: float) -> float:
        """The first row time after ``t`` (beyond the tolerance), inf after the last row."""
        i = first_after(self._row_times, t, self._tolerance)
        return float(self._row_times[i]) if i < len(self._row_times) else math.inf

    def start_values(self, instance: str, t: float) -> dict[str, object]:
        """The values of ``instance``'s file inputs at the start time ``t`` (set in initialization)."""
        return {s.variable: s.value_at(t, self._tolerance) for s in self.signals if s.instance == instance}

    def attach(self, ports: list[Port]) -> None:
        """Make each fed port's :meth:`~orchestrate.coupling.Port.pull` set its file inputs first,
        at the time of its instance's clock (the time of the values being exchanged), and name
        them in its ``file_inputs``.  Called before the exchange is prepared."""
        for port in ports:
            chosen = [s for s in self.signals if s.instance == port.name]
            if chosen:
                port.file_inputs = tuple(s.variable for s in chosen)
                port.pull = self._pull_with_files(port, chosen)

    def _pull_with_files(self, port: Port, chosen: list[InputSignal]):
        """``port.pull`` preceded by setting the signals ``chosen`` (one set-channel per type)."""
        slave = port.slave
        keys = {s.variable: _channel_key(slave, s.type) for s in chosen}
        writes = []
        for type_name in dict.fromkeys(keys.values()):
            signals = [s for s in chosen if keys[s.variable] == type_name]
            channel = None if type_name in ("String", "Binary") else \
                slave.channel([s.variable for s in signals], type_name, "set")
            writes.append((channel, signals))
        pull, tolerance = port.pull, self._tolerance

        def pull_with_files() -> None:
            t = slave.clock.time
            for channel, signals in writes:
                if channel is None:
                    slave.set({s.variable: s.value_at(t, tolerance) for s in signals})
                    continue
                for k, signal in enumerate(signals):
                    channel.values[k] = signal.value_at(t, tolerance)
                function, arguments, _ = channel.call
                status = function(*arguments)
                if status > WARNING:
                    channel.failed(status)
            pull()
        return pull_with_files

"""The modelica/Reference-FMUs built for FMI 3.0: their reference results, a comparison, a table.

::

    python scripts/reference_fmus3.py FMU_DIR SOURCE_DIR
    python scripts/reference_fmus3.py FMU_DIR SOURCE_DIR --orchestrate [--no-fmpy]

``FMU_DIR`` holds the ``<Model>.fmu`` files built with ``cmake -DFMI_VERSION=3``
(``<build>/fmus``), ``SOURCE_DIR`` the Reference-FMUs sources (for
``<Model>/<Model>_in.csv``).  An FMI 3.0 Reference-FMU carries its reference
result inside: ``extra/org.fmi-standard.fmi-ls-ref/<Model>_out.csv`` (the
``result`` of that folder's ``fmi-ls-manifest.xml``).  Each Co-Simulation
model runs in ``fmpy.simulate_fmu`` on the reference's experiment (start and
stop from the DefaultExperiment, else the reference's first and last time;
output interval the reference's row spacing), without and, where the FMU
declares ``hasEventMode``, with Event Mode; the table gives the largest error
per variable against the reference (also with early return allowed where it
declares ``mightReturnEarlyFromDoStep``) and the capability flags it declares.
Feedthrough also runs with ``Feedthrough_in.csv``, against the reference with
each ``<T>_output`` replaced by the file's ``<T>_input``.

With ``--orchestrate`` each model runs through orchestrate instead
(:func:`check_model_orchestrate`): alone, with ``jacobi`` at the reference's
output interval, plain (``event_mode=False``), with Event Mode where it declares
``hasEventMode`` and with Event Mode and early return where it declares
``mightReturnEarlyFromDoStep`` (Feedthrough also with its input file as
``inputs=``); the table gives per model and mode the largest error against the
reference and its variable, the events met, the early returns, the status,
fmpy's error in the same mode and the largest difference from fmpy's result
(``--no-fmpy`` leaves fmpy out), and the reference columns the result cannot
carry (String, Binary), which are not compared.

For a master's own result, :func:`max_errors` (or :func:`compare` for the
details) takes the reference and the result's times and columns::

    import importlib.util, sys
    spec = importlib.util.spec_from_file_location("reference_fmus3", "scripts/reference_fmus3.py")
    reference_fmus3 = sys.modules["reference_fmus3"] = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(reference_fmus3)
    reference = reference_fmus3.reference_result("BouncingBall.fmu")
    errors = reference_fmus3.max_errors(reference, result_time, {"h": h, "v": v})   # {"h": ..., "v": ...}

Rows are matched by time (to ``TIME_MATCH`` relative to max(1, |t|)) and by
event: a time that appears more than once is an event, its first row the
values before it and its last row the values after it.  Equal counts of rows
at a time are paired in order; a single row stands for the values after the
event (so a single reference row is compared with the result's last row at
that time, and a single result row with the reference's last row, the
reference's earlier rows there then being unmatched).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import re
import sys
import zipfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

#: Folder of the reference results inside an FMI 3.0 Reference-FMU.
REFERENCE_FOLDER = "extra/org.fmi-standard.fmi-ls-ref"
#: Two times closer than this, relative to max(1, |t|) [s], label the same row.
TIME_MATCH = 1e-9
#: The capability flags of the table, as fmpy's CoSimulation attributes.
CAPABILITIES = ("hasEventMode", "mightReturnEarlyFromDoStep", "canHandleVariableCommunicationStepSize",
                "canGetAndSetFMUState")
_INTEGER = re.compile(r"^[+-]?\d+$")


# -- reference results ------------------------------------------------------------------------
def reference_result(fmu: str | Path) -> pd.DataFrame | None:
    """The reference result shipped in an FMI 3.0 FMU, or None when it has none.

    Parameters
    ----------
    fmu : str or Path
        The FMU file.

    Returns
    -------
    pandas.DataFrame or None
        ``<REFERENCE_FOLDER>/<Model>_out.csv`` (else the first ``*_out.csv``
        there) with every cell a string, as in the file; :func:`compare` parses them.
    """
    with zipfile.ZipFile(fmu) as archive:
        names = [n for n in archive.namelist() if n.startswith(REFERENCE_FOLDER + "/") and n.endswith("_out.csv")]
        if not names:
            return None
        preferred = f"{REFERENCE_FOLDER}/{Path(fmu).stem}_out.csv"
        with archive.open(preferred if preferred in names else sorted(names)[0]) as file:
            return read_result(io.TextIOWrapper(file, encoding="utf-8"))


def read_result(path_or_file) -> pd.DataFrame:
    """A reference-format CSV (``time`` first) with every cell kept as a string."""
    return pd.read_csv(path_or_file, dtype=str, skipinitialspace=True, keep_default_na=False)


def parse_cell(text: str):
    """One CSV cell: ``true``/``false`` -> 1/0, integers exactly as int, reals as float,
    a space-separated list as a float array (an array variable), anything else the string itself."""
    text = text.strip()
    if text in ("true", "false"):
        return int(text == "true")
    if _INTEGER.match(text):
        return int(text)
    try:
        return float(text)
    except ValueError:
        pass
    parts = text.split()
    if len(parts) > 1:
        try:
            return np.array([float(p) for p in parts])
        except ValueError:
            pass
    return text


def _difference(expected, ours) -> float:
    """|expected - ours| of one cell (exact for integers); 0 or inf for strings and bytes."""
    if isinstance(expected, str):
        if isinstance(ours, (bytes, bytearray)):
            same = ours.hex() == expected.lower() or ours == expected.encode()
        else:
            same = str(ours) == expected
        return 0.0 if same else math.inf
    if isinstance(expected, np.ndarray):
        values = np.asarray(ours, dtype=float).ravel()
        if values.shape != expected.shape:
            return math.inf
        gap = np.abs(values - expected)
        gap[np.isnan(values) & np.isnan(expected)] = 0.0
        return float(np.max(gap)) if len(gap) else 0.0
    if isinstance(ours, (bool, np.bool_)):
        ours = int(ours)
    if isinstance(expected, int) and isinstance(ours, (int, np.integer)):
        return float(abs(expected - int(ours)))
    a, b = float(expected), float(ours)
    if math.isnan(a) and math.isnan(b):
        return 0.0
    return abs(a - b)


def _blocks(times: np.ndarray) -> list[tuple[float, list[int]]]:
    """Runs of equal times (within TIME_MATCH): (time, row indices)."""
    blocks: list[tuple[float, list[int]]] = []
    for k, t in enumerate(times):
        if blocks and abs(t - blocks[-1][0]) <= TIME_MATCH * max(1.0, abs(t)):
            blocks[-1][1].append(k)
        else:
            blocks.append((float(t), [k]))
    return blocks


@dataclass
class Comparison:
    """What :func:`compare` found.

    Attributes
    ----------
    errors : dict of str to float
        Per compared variable, the largest |reference - result| over the matched
        rows (exact for integers; for a String or Binary, 0 if every row
        agrees, else inf; for an array, over its elements).
    worst : dict of str to float
        Per variable, the reference time of its largest error.
    missing : list of float
        Reference times the result has no row at.
    unmatched : list of float
        Reference times one of whose rows (before an event) has no counterpart.
    not_compared : list of str
        Reference columns the result has no column for.
    """

    errors: dict[str, float] = field(default_factory=dict)
    worst: dict[str, float] = field(default_factory=dict)
    missing: list[float] = field(default_factory=list)
    unmatched: list[float] = field(default_factory=list)
    not_compared: list[str] = field(default_factory=list)


def compare(reference: pd.DataFrame | str | Path, times: Sequence[float],
            columns: Mapping[str, Sequence]) -> Comparison:
    """Compare a result with a reference, row by row, matched by time and by event.

    Parameters
    ----------
    reference : pandas.DataFrame, str or Path
        From :func:`reference_result` or :func:`read_result`, or a CSV path.
    times : sequence of float
        The result's times [s], non-decreasing; a repeated time is an event
        (first row before, last row after it).
    columns : mapping of str to sequence
        Per variable name (as in the reference's header), one value per row of
        ``times``: a number, bool, str, bytes, or a sequence for an array variable.

    Returns
    -------
    Comparison
        Errors per variable and the rows that could not be matched.
    """
    if not isinstance(reference, pd.DataFrame):
        reference = read_result(reference)
    result_time = np.asarray(times, dtype=float)
    found = Comparison()
    names = [c for c in reference.columns if c != "time"]
    compared = [n for n in names if n in columns]
    found.not_compared = [n for n in names if n not in columns]
    for name in compared:
        if len(columns[name]) != len(result_time):
            raise ValueError(f"column {name!r} has {len(columns[name])} values for {len(result_time)} times")
    ref_time = np.array([float(t) for t in reference["time"]])
    ours = _blocks(result_time)
    our_times = np.array([t for t, _ in ours])
    cells = {n: [parse_cell(v) for v in reference[n]] for n in compared}
    found.errors = {n: 0.0 for n in compared}
    found.worst = {n: math.nan for n in compared}
    for t, rows in _blocks(ref_time):
        k = int(np.searchsorted(our_times, t - TIME_MATCH * max(1.0, abs(t))))
        if k >= len(ours) or abs(our_times[k] - t) > TIME_MATCH * max(1.0, abs(t)):
            found.missing.append(t)
            continue
        mine = ours[k][1]
        if len(rows) == len(mine):
            pairs = list(zip(rows, mine))
        elif len(rows) == 1:
            pairs = [(rows[0], mine[-1])]
        elif len(mine) == 1:
            pairs = [(rows[-1], mine[0])]
            found.unmatched.append(t)
        else:
            pairs = [(rows[0], mine[0]), (rows[-1], mine[-1])]
            found.unmatched.append(t)
        for name in compared:
            for r, m in pairs:
                gap = _difference(cells[name][r], columns[name][m])
                if gap > found.errors[name] or (math.isnan(found.worst[name]) and gap == found.errors[name]):
                    found.errors[name], found.worst[name] = gap, t
    return found


def max_errors(reference: pd.DataFrame | str | Path, times: Sequence[float],
               columns: Mapping[str, Sequence]) -> dict[str, float]:
    """Largest error per variable of a result against a reference (see :func:`compare`).

    Parameters
    ----------
    reference : pandas.DataFrame, str or Path
        The reference result.
    times : sequence of float
        The result's times [s] (a repeated time is an event: before, after).
    columns : mapping of str to sequence
        The result's values per variable, one per row of ``times``.

    Returns
    -------
    dict of str to float
        Per reference variable the result has a column for, its largest
        absolute error; inf for every variable when a reference time has no
        row in the result.
    """
    found = compare(reference, times, columns)
    if found.missing:
        return {name: math.inf for name in found.errors}
    return found.errors


# -- running the Reference-FMUs in fmpy ----------------------------------------------------------
@dataclass
class Experiment:
    """Start, stop and output interval [s] of one run."""

    start: float
    stop: float
    interval: float


def experiment(description, reference: pd.DataFrame) -> Experiment:
    """The reference's run: DefaultExperiment start/stop (else the reference's), its row spacing."""
    times = np.array([float(t) for t in reference["time"]])
    distinct = np.unique(times)
    interval = float(np.median(np.diff(distinct))) if len(distinct) > 1 else 1.0
    default = description.defaultExperiment
    start = float(default.startTime) if default and default.startTime is not None else float(times[0])
    stop = float(default.stopTime) if default and default.stopTime is not None else float(times[-1])
    return Experiment(start, stop, interval)


def capabilities(description) -> dict[str, bool]:
    """The FMU's Co-Simulation capability flags of :data:`CAPABILITIES` (fmpy spells one ``...FMUstate``)."""
    spelling = {"canGetAndSetFMUState": "canGetAndSetFMUstate"}
    return {flag: bool(getattr(description.coSimulation, spelling.get(flag, flag), False)) for flag in CAPABILITIES}


_NUMPY_TYPE = {"Float32": np.float32, "Float64": np.float64, "Int8": np.int8, "UInt8": np.uint8,
               "Int16": np.int16, "UInt16": np.uint16, "Int32": np.int32, "UInt32": np.uint32,
               "Int64": np.int64, "UInt64": np.uint64, "Boolean": np.bool_, "Enumeration": np.int64}


def input_signals(path: Path, description) -> np.ndarray:
    """``<Model>_in.csv`` as fmpy's input array, each column in its variable's own type.

    (``fmpy.util.read_csv`` reads numbers as float64, which cannot hold
    Int64/UInt64 values such as 2^63 - 1.)
    """
    frame = read_result(path)
    types = {v.name: v.type for v in description.modelVariables}
    names = ["time"] + [c for c in frame.columns if c != "time" and types.get(c) in _NUMPY_TYPE]
    dtype = [("time", np.float64)] + [(n, _NUMPY_TYPE[types[n]]) for n in names[1:]]
    rows = [tuple(float(r["time"]) if n == "time" else parse_cell(r[n]) for n in names) for _, r in frame.iterrows()]
    return np.array(rows, dtype=dtype)


#: Wall-clock limit of one fmpy run [s] (fmpy stops its loop there; the rows after are missing).
TIMEOUT = 60.0


def run_fmpy(path: Path, run: Experiment, outputs: list[str], *, event_mode: bool = False,
             early_return: bool = False, inputs: np.ndarray | None = None) -> tuple[np.ndarray, dict[str, list]]:
    """``fmpy.simulate_fmu`` in co-simulation: its time column and one list per output."""
    from fmpy import simulate_fmu

    with contextlib.redirect_stdout(io.StringIO()):      # fmpy's "missing input" warnings
        rows = simulate_fmu(str(path), fmi_type="CoSimulation", start_time=run.start, stop_time=run.stop,
                            output_interval=run.interval, output=outputs, input=inputs,
                            use_event_mode=event_mode, early_return_allowed=early_return, timeout=TIMEOUT)
    recorded = [n for n in outputs if n in rows.dtype.names]
    return np.asarray(rows["time"], dtype=float), {n: list(rows[n]) for n in recorded}


@dataclass
class Row:
    """One line of the table."""

    model: str
    experiment: str = ""
    flags: dict[str, bool] = field(default_factory=dict)
    errors: dict[str, float] = field(default_factory=dict)
    event_mode_errors: dict[str, float] | None = None
    early_return_errors: dict[str, float] | None = None
    notes: list[str] = field(default_factory=list)


def _outputs(description, reference: pd.DataFrame) -> list[str]:
    types = {v.name: v.type for v in description.modelVariables}
    return [c for c in reference.columns if c != "time" and c in types]


def _check(path: Path, reference: pd.DataFrame, run: Experiment, outputs: list[str], row: Row, label: str,
           **options) -> dict[str, float]:
    time, values = run_fmpy(path, run, outputs, **options)
    found = compare(reference, time, values)
    if found.missing:
        row.notes.append(f"{label}: {len(found.missing)} reference rows missing "
                         f"(t = {', '.join(f'{t:g}' for t in found.missing[:3])})")
    if found.unmatched:
        row.notes.append(f"{label}: before-event rows unmatched at t = "
                         f"{', '.join(f'{t:g}' for t in found.unmatched[:3])}")
    if found.not_compared:
        row.notes.append(f"{label}: fmpy records no {', '.join(found.not_compared)}")
    for name, error in found.errors.items():
        if error > 0:
            row.notes.append(f"{label}: {name} worst at t = {found.worst[name]:g}")
    return found.errors


def check_model(path: Path, source: Path | None) -> list[Row]:
    """Run one FMU in fmpy against its shipped reference (and Feedthrough with its input file)."""
    from fmpy import read_model_description

    model = path.stem
    row = Row(model)
    description = read_model_description(str(path))
    if description.coSimulation is None:
        row.notes.append("no co-simulation interface")
        return [row]
    row.flags = capabilities(description)
    reference = reference_result(path)
    if reference is None:
        row.notes.append(f"no {REFERENCE_FOLDER}/{model}_out.csv in the FMU")
        return [row]
    run = experiment(description, reference)
    row.experiment = f"{run.start:g} to {run.stop:g} s, output every {run.interval:g}"
    outputs = _outputs(description, reference)
    row.errors = _check(path, reference, run, outputs, row, "fmpy")
    if row.flags["hasEventMode"]:
        row.event_mode_errors = _check(path, reference, run, outputs, row, "fmpy, Event Mode", event_mode=True)
    if row.flags["mightReturnEarlyFromDoStep"]:
        row.early_return_errors = _check(path, reference, run, outputs, row, "fmpy, early return",
                                         event_mode=row.flags["hasEventMode"], early_return=True)
    rows = [row]
    inputs_csv = source / model / f"{model}_in.csv" if source else None
    if inputs_csv is not None and inputs_csv.is_file():
        signals = input_signals(inputs_csv, description)
        expected = _expected_with_inputs(reference, signals)
        with_inputs = Row(f"{model} with `{model}_in.csv`", row.experiment, row.flags)
        with_inputs.errors = _check(path, expected, run, outputs, with_inputs, "fmpy", inputs=signals)
        if row.flags["hasEventMode"]:
            with_inputs.event_mode_errors = _check(path, expected, run, outputs, with_inputs, "fmpy, Event Mode",
                                                   inputs=signals, event_mode=True)
        rows.append(with_inputs)
    return rows


def _expected_with_inputs(reference: pd.DataFrame, signals: np.ndarray) -> pd.DataFrame:
    """The reference with each ``<T>_output`` the input file's ``<T>_input`` (last row at or before t)."""
    expected = reference.copy()
    times = signals["time"]
    for name in signals.dtype.names[1:]:
        output = name.replace("_input", "_output")
        if output in expected.columns:
            at = [int(np.searchsorted(times, float(t) + TIME_MATCH * max(1.0, abs(float(t))), side="right")) - 1
                  for t in expected["time"]]
            expected[output] = [str(signals[name][max(k, 0)].item()).lower() for k in at]
    return expected


def _summary(errors: dict[str, float] | None) -> str:
    if errors is None:
        return "-"
    if not errors:
        return "nothing compared"
    worst = max(errors.values())
    if worst == 0:
        return "0"
    parts = [f"{n} {_number(e)}" for n, e in errors.items() if e > 0]
    return "; ".join(parts) + (" (others 0)" if len(parts) < len(errors) else "")


def _number(value: float) -> str:
    return "inf" if math.isinf(value) else f"{value:.3g}"


def table(rows: list[Row]) -> str:
    """The Markdown table of ``rows``."""
    lines = ["| model | experiment | fmpy vs reference | fmpy, Event Mode | fmpy, Event Mode and early return "
             "| hasEventMode | mightReturnEarlyFromDoStep | canHandleVariableCommunicationStepSize "
             "| canGetAndSetFMUState | notes |", "|---|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        flags = " | ".join(("yes" if row.flags.get(f) else "no") if row.flags else "-" for f in CAPABILITIES)
        lines.append(f"| {row.model} | {row.experiment} | {_summary(row.errors)} "
                     f"| {_summary(row.event_mode_errors)} | {_summary(row.early_return_errors)} | {flags} "
                     f"| {'; '.join(row.notes)} |")
    return "\n".join(lines)


# -- running the Reference-FMUs in orchestrate -----------------------------------------------------
#: The modes of :func:`check_model_orchestrate`: label -> (jacobi's algorithm options, the
#: capability flag the FMU must declare for the mode, or None, the fmpy options of the same mode).
MODES = {
    "plain": ({"event_mode": False}, None, {}),
    "Event Mode": ({"event_mode": True}, "hasEventMode", {"event_mode": True}),
    "Event Mode and early return": ({"event_mode": True, "early_return": True}, "mightReturnEarlyFromDoStep",
                                    {"event_mode": True, "early_return": True}),
}


def run_orchestrate(path: Path, run: Experiment, outputs: list[str], options: dict,
                    inputs: Path | None = None):
    """One jacobi run of the FMU alone in orchestrate at the reference's output interval.

    Returns the result, its times and one list per output the result records
    (an array variable as one array per row, from its ``name[i]`` columns).
    """
    from orchestrate import System, simulate

    instance = path.stem
    result = simulate(System().add(instance, str(path)), start_time=run.start, stop_time=run.stop,
                      step_size=run.interval, algorithm="jacobi", algorithm_options=options,
                      inputs=str(inputs) if inputs else None, progress=False)
    prefix = instance + "."
    columns: dict[str, list] = {}
    for name in outputs:
        if prefix + name in result.columns:
            columns[name] = list(result[prefix + name])
        else:
            elements = [c for c in result.columns if c.startswith(f"{prefix}{name}[")]
            if elements:
                columns[name] = list(np.column_stack([result[c] for c in elements]))
    return result, np.asarray(result.time, dtype=float), columns


def _cell(value) -> str:
    """One value written as a reference CSV cell (so a result can serve as a reference)."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, np.ndarray) or isinstance(value, (list, tuple)):
        return " ".join(_cell(v) for v in np.ravel(value))
    if isinstance(value, (bytes, bytearray)):
        return value.hex()
    if isinstance(value, str):
        return value
    return repr(float(value))


def as_reference(times: Sequence[float], columns: Mapping[str, Sequence]) -> pd.DataFrame:
    """A result in the reference format of :func:`read_result` (every cell a string)."""
    frame = {"time": [repr(float(t)) for t in times]}
    frame.update({name: [_cell(v) for v in values] for name, values in columns.items()})
    return pd.DataFrame(frame)


@dataclass
class ModeRow:
    """One line of the orchestrate table: one model in one mode."""

    model: str
    mode: str
    errors: dict[str, float] | None = None
    worst: str = ""
    events: int | str = "-"
    early_returns: int | str = "-"
    status: str = "-"
    fmpy_errors: dict[str, float] | None = None
    versus_fmpy: dict[str, float] | None = None
    not_compared: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def _worst(found: Comparison) -> str:
    if not found.errors or max(found.errors.values()) == 0:
        return ""
    name = max(found.errors, key=lambda n: found.errors[n])
    return f"{name} at t = {found.worst[name]:g}"


def _errors(found: Comparison, row: ModeRow, label: str) -> dict[str, float]:
    if found.missing:
        row.notes.append(f"{label}: {len(found.missing)} reference rows missing "
                         f"(t = {', '.join(f'{t:g}' for t in found.missing[:3])})")
        return {name: math.inf for name in found.errors}
    return found.errors


def check_model_orchestrate(path: Path, source: Path | None, fmpy: bool = True) -> list[ModeRow]:
    """Run one FMU in orchestrate (jacobi) in every mode it offers, against its reference and fmpy.

    The modes (:data:`MODES`): plain (``event_mode=False``), Event Mode where the FMU
    declares ``hasEventMode``, Event Mode and early return where it declares
    ``mightReturnEarlyFromDoStep``; a model with ``<Model>/<Model>_in.csv`` in
    ``source`` runs again with that file as ``inputs=`` in each mode, against the
    reference with each ``<T>_output`` the file's ``<T>_input``.  With ``fmpy``,
    fmpy runs the same mode, and the orchestrate result is compared with fmpy's too.
    """
    from fmpy import read_model_description

    model = path.stem
    description = read_model_description(str(path))
    if description.coSimulation is None:
        return [ModeRow(model, "-", notes=["no co-simulation interface"])]
    reference = reference_result(path)
    if reference is None:
        return [ModeRow(model, "-", notes=[f"no {REFERENCE_FOLDER}/{model}_out.csv in the FMU"])]
    flags = capabilities(description)
    run = experiment(description, reference)
    outputs = _outputs(description, reference)
    cases: list[tuple[str, pd.DataFrame, Path | None, np.ndarray | None]] = [(model, reference, None, None)]
    inputs_csv = source / model / f"{model}_in.csv" if source else None
    if inputs_csv is not None and inputs_csv.is_file():
        signals = input_signals(inputs_csv, description)
        cases.append((f"{model} with `{model}_in.csv`", _expected_with_inputs(reference, signals),
                      inputs_csv, signals))
    rows: list[ModeRow] = []
    for name, expected, inputs, signals in cases:
        for mode, (options, flag, fmpy_options) in MODES.items():
            if flag is not None and not flags[flag]:
                continue
            if "early_return" in options and not flags["canGetAndSetFMUState"]:
                rows.append(ModeRow(name, mode, notes=["early return needs FMU state, which the FMU lacks"]))
                continue
            row = ModeRow(name, mode)
            rows.append(row)
            try:
                result, times, values = run_orchestrate(path, run, outputs, options, inputs)
            except Exception as error:  # one failing mode must not hide the others
                row.status = "failed"
                row.notes.append(f"{type(error).__name__}: {str(error).splitlines()[0]}")
                continue
            row.status, row.events = result.status, result.info["events"]
            row.early_returns = result.info["early_returns"]
            found = compare(expected, times, values)
            row.errors, row.worst, row.not_compared = _errors(found, row, "orchestrate"), _worst(found), \
                found.not_compared
            if found.unmatched:
                row.notes.append("before-event rows unmatched at t = "
                                 + ", ".join(f"{t:g}" for t in found.unmatched[:3]))
            if fmpy:
                try:
                    fmpy_time, fmpy_values = run_fmpy(path, run, outputs, inputs=signals, **fmpy_options)
                except Exception as error:
                    row.notes.append(f"fmpy failed: {type(error).__name__}: {str(error).splitlines()[0]}")
                    continue
                row.fmpy_errors = _errors(compare(expected, fmpy_time, fmpy_values), row, "fmpy")
                both = {n: v for n, v in values.items() if n in fmpy_values}
                end = times[-1] + TIME_MATCH * max(1.0, abs(times[-1])) if len(times) else -math.inf
                shared = fmpy_time <= end
                if not shared.all():
                    row.notes.append(f"fmpy goes on after orchestrate's last time ({times[-1]:g}), "
                                     f"to {fmpy_time[-1]:g}: not compared there")
                fmpy_rows = as_reference(fmpy_time[shared], {n: list(np.asarray(v, dtype=object)[shared])
                                                              for n, v in fmpy_values.items()})
                row.versus_fmpy = _errors(compare(fmpy_rows, times, both), row, "orchestrate vs fmpy")
    return rows


def orchestrate_table(rows: list[ModeRow]) -> str:
    """The Markdown table of :func:`check_model_orchestrate`'s rows."""
    lines = ["| model | mode | orchestrate vs reference | worst | events | early returns | status "
             "| fmpy vs reference | orchestrate vs fmpy | not compared | notes |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        lines.append(f"| {row.model} | {row.mode} | {_summary(row.errors)} | {row.worst} | {row.events} "
                     f"| {row.early_returns} | {row.status} | {_summary(row.fmpy_errors)} "
                     f"| {_summary(row.versus_fmpy)} | {', '.join(row.not_compared)} | {'; '.join(row.notes)} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("fmu_dir", type=Path, help="folder of the <Model>.fmu files built with -DFMI_VERSION=3")
    parser.add_argument("source_dir", type=Path, nargs="?",
                        help="Reference-FMUs source folder (for <Model>/<Model>_in.csv)")
    parser.add_argument("--orchestrate", action="store_true",
                        help="run every model in orchestrate (jacobi) plain, with Event Mode and with "
                             "early return, against the reference and fmpy")
    parser.add_argument("--no-fmpy", action="store_true",
                        help="with --orchestrate: leave out the fmpy columns")
    args = parser.parse_args(argv)
    if not args.fmu_dir.is_dir():
        print(f"error: the FMU folder {args.fmu_dir} does not exist; see docs/conformance.md for how to "
              "fetch and build the Reference-FMUs for FMI 3.0", file=sys.stderr)
        return 2
    fmus = sorted(args.fmu_dir.glob("*.fmu"))
    if not fmus:
        print(f"error: no .fmu files in {args.fmu_dir}; build them with cmake -DFMI_VERSION=3 "
              "(docs/conformance.md)", file=sys.stderr)
        return 2
    if args.orchestrate:
        mode_rows: list[ModeRow] = []
        for path in fmus:
            try:
                mode_rows += check_model_orchestrate(path, args.source_dir, fmpy=not args.no_fmpy)
            except Exception as error:  # one failing model must not hide the others
                mode_rows.append(ModeRow(path.stem, "-", status="failed",
                                         notes=[f"{type(error).__name__}: {str(error).splitlines()[0]}"]))
        print(orchestrate_table(mode_rows))
        return 0
    rows: list[Row] = []
    for path in fmus:
        try:
            rows += check_model(path, args.source_dir)
        except Exception as error:  # one failing model must not hide the others
            rows.append(Row(path.stem, notes=[f"failed: {type(error).__name__}: {str(error).splitlines()[0]}"]))
    print(table(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

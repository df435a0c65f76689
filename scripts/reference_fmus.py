"""Run the modelica/Reference-FMUs (FMI 2.0 CS) through orchestrate and fmpy; print a Markdown table.

::

    python scripts/reference_fmus.py FMU_DIR SOURCE_DIR [--output docs/conformance_table.md]

``FMU_DIR`` holds the built ``<Model>.fmu`` files (``cmake -DFMI_VERSION=2``
puts them in ``<build>/fmus``), ``SOURCE_DIR`` the Reference-FMUs sources with
``<Model>/<Model>_out.csv`` (or ``_ref.csv``), and ``<Model>/<Model>_in.csv``
for a model with inputs.  Each model runs as a one-instance system in
orchestrate (``jacobi``) and in ``fmpy.simulate_fmu`` (co-simulation), on the
reference's experiment: start and stop from the FMU's DefaultExperiment (else
the reference's first and last time), output interval the reference's row
spacing, step the DefaultExperiment step (else that interval).  For every
Real, Integer, Boolean or Enumeration column the reference and the FMU have in
common, the largest absolute difference is taken over the reference's rows
(matched by time); String columns are not compared (fmpy records none).
"""

from __future__ import annotations

import argparse
import contextlib
import inspect
import io
import math
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

#: Two times closer than this [s] label the same row.
TIME_MATCH = 1e-9
#: Relative difference beyond which a row is named as differing in the status.
DIFFERENT = 1e-9


@dataclass
class Row:
    """One model's line of the table."""

    model: str
    experiment: str = ""
    vs_reference: float = math.nan
    vs_fmpy: float = math.nan
    with_inputs: float = math.nan
    status: str = ""


@dataclass
class Experiment:
    """Start, stop, communication step and output interval [s] of one run."""

    start: float
    stop: float
    step: float
    interval: float


def reference_csv(source: Path, model: str) -> Path | None:
    """The model's reference result, ``<Model>_out.csv`` or the older ``<Model>_ref.csv``."""
    for suffix in ("_out.csv", "_ref.csv"):
        path = source / model / f"{model}{suffix}"
        if path.is_file():
            return path
    return None


def read_table(path: Path) -> pd.DataFrame:
    """A reference or input CSV; ``true``/``false`` become 1/0."""
    frame = pd.read_csv(path, skipinitialspace=True)
    return frame.replace({"true": 1, "false": 0, True: 1, False: 0})


def experiment(fmu, reference: pd.DataFrame) -> Experiment:
    """The run the reference was made with (see the module docstring)."""
    times = reference["time"].to_numpy(dtype=float)
    interval = float(np.median(np.diff(times))) if len(times) > 1 else 1.0
    default = fmu.defaultExperiment
    start = float(default.startTime) if default and default.startTime is not None else float(times[0])
    stop = float(default.stopTime) if default and default.stopTime is not None else float(times[-1])
    step = float(default.stepSize) if default and default.stepSize is not None else interval
    return Experiment(start, stop, step, interval)


def filtered_inputs(source: Path, model: str, names: set[str], folder: Path) -> Path | None:
    """``<Model>_in.csv`` reduced to the columns this FMU has (the FMI 3 file lists more types)."""
    path = source / model / f"{model}_in.csv"
    if not path.is_file():
        return None
    frame = pd.read_csv(path, skipinitialspace=True, dtype=str)
    keep = ["time"] + [c for c in frame.columns if c != "time" and c in names]
    if len(keep) == 1:
        return None
    target = folder / f"{model}_in.csv"
    frame[keep].to_csv(target, index=False)
    return target


@dataclass
class Difference:
    """Largest |difference| over the rows both runs have, the rows that differ, the rows a run lacks."""

    largest: float
    differing: list[float]
    missing: list[float]


def difference(reference: pd.DataFrame, time: np.ndarray, columns: dict[str, np.ndarray]) -> Difference:
    """Compare ``columns`` (sampled at ``time``) with ``reference`` at the reference's rows."""
    ref_time = reference["time"].to_numpy(dtype=float)
    index = np.clip(np.searchsorted(time, ref_time - TIME_MATCH), 0, len(time) - 1)
    found = np.abs(time[index] - ref_time) <= TIME_MATCH * max(1.0, abs(ref_time[-1]))
    largest = 0.0
    differs = np.zeros(int(found.sum()), dtype=bool)
    for name, values in columns.items():
        expected = reference[name].to_numpy(dtype=float)[found]
        ours = np.asarray(values, dtype=float)[index[found]]
        if len(ours):
            gap = np.abs(expected - ours)
            largest = max(largest, float(np.max(gap)))
            differs |= gap > DIFFERENT * (1.0 + np.abs(expected))
    return Difference(largest, [float(t) for t in ref_time[found][differs]],
                      [float(t) for t in ref_time[~found]])


def _quiet(function, *args):
    """Call ``function`` with its printed warnings (fmpy's "missing input") kept out of the table."""
    with contextlib.redirect_stdout(io.StringIO()):
        return function(*args)


def run_fmpy(path: Path, run: Experiment, outputs: list[str], inputs: Path | None):
    """``fmpy.simulate_fmu`` in co-simulation: its time column and one array per output."""
    from fmpy import simulate_fmu
    from fmpy.util import read_csv

    rows = _quiet(lambda: simulate_fmu(str(path), fmi_type="CoSimulation", start_time=run.start,
                                       stop_time=run.stop, step_size=run.step,
                                       output_interval=run.interval, output=outputs,
                                       input=read_csv(str(inputs)) if inputs else None))
    return np.asarray(rows["time"], dtype=float), {n: np.asarray(rows[n]) for n in outputs}


def orchestrate_accepts_inputs() -> bool:
    """Whether :func:`orchestrate.simulate` takes ``inputs=`` (a CSV of input values)."""
    from orchestrate import simulate

    return "inputs" in inspect.signature(simulate).parameters


def run_orchestrate(path: Path, model: str, run: Experiment, outputs: list[str], inputs: Path | None):
    """One-instance system in orchestrate's jacobi: its time column, one array per output, status."""
    from orchestrate import System, simulate

    system = System().add(model, path)
    extra = {"inputs": inputs} if inputs else {}
    result = simulate(system, stop_time=run.stop, step_size=run.step, start_time=run.start, algorithm="jacobi",
                      output_interval=run.interval, variables=[f"{model}.{n}" for n in outputs],
                      progress=False, **extra)
    return result.time, {n: result[f"{model}.{n}"] for n in outputs}, result.status


def _compare(label: str, expected: pd.DataFrame, time, values, notes: list[str]) -> float:
    found = difference(expected, time, values)
    if found.differing:
        notes.append(f"{label}: differs at t = {', '.join(f'{t:g}' for t in found.differing[:3])} "
                     f"({len(found.differing)} of {len(expected)} rows)")
    if found.missing:
        notes.append(f"{label}: {len(found.missing)} of {len(expected)} rows missing "
                     f"(t = {', '.join(f'{t:g}' for t in found.missing[:3])})")
    return found.largest


def check_model(path: Path, source: Path, folder: Path) -> Row:
    """Run one FMU in orchestrate and fmpy against its reference CSV (and fmpy with its input file)."""
    from fmpy import read_model_description

    model = path.stem
    row = Row(model)
    csv = reference_csv(source, model)
    description = read_model_description(str(path))
    if description.coSimulation is None:
        row.status = "no co-simulation interface"
        return row
    if csv is None:
        row.status = f"no {model}_out.csv in {source / model}"
        return row
    reference = read_table(csv)
    types = {v.name: v.type for v in description.modelVariables}
    outputs = [c for c in reference.columns if c != "time" and types.get(c, "String") != "String"]
    run = experiment(description, reference)
    row.experiment = f"{run.start:g} to {run.stop:g} s, step {run.step:g}, output every {run.interval:g}"
    notes: list[str] = []
    fmpy_time, fmpy_values = run_fmpy(path, run, outputs, None)
    fmpy_frame = _as_frame(fmpy_time, fmpy_values)
    fmpy_error = _compare("fmpy vs reference", reference, fmpy_time, fmpy_values, notes)
    try:
        time, values, status = run_orchestrate(path, model, run, outputs, None)
    except Exception as error:  # one failing model must not hide the others
        notes.insert(0, f"orchestrate failed: {type(error).__name__}: {str(error).splitlines()[0]}")
    else:
        row.vs_reference = _compare("orchestrate", reference, time, values, notes)
        row.vs_fmpy = _compare("orchestrate vs fmpy", fmpy_frame, time, values, [])
        if status != "completed":
            notes.insert(0, f"orchestrate {status} at t = {time[-1]:g}")
    inputs = filtered_inputs(source, model, set(types), folder)
    if inputs is not None:
        row.with_inputs = _check_inputs(path, model, run, outputs, inputs, notes)
    notes.append(f"fmpy vs reference {fmpy_error:.3g}")
    missing = [c for c in reference.columns if c != "time" and c not in types]
    strings = [c for c in reference.columns if types.get(c) == "String"]
    if missing:
        notes.append(f"{len(missing)} reference columns not in the FMI 2 FMU")
    if strings:
        notes.append(f"String columns not compared ({', '.join(strings)})")
    row.status = "; ".join(notes)
    return row


def _check_inputs(path: Path, model: str, run: Experiment, outputs: list[str], inputs: Path,
                  notes: list[str]) -> float:
    """orchestrate against fmpy, both driven by ``<Model>_in.csv``."""
    if not orchestrate_accepts_inputs():
        notes.insert(0, f"{model}_in.csv: needs file inputs (orchestrate.simulate has no inputs=)")
        return math.nan
    fmpy_time, fmpy_values = run_fmpy(path, run, outputs, inputs)
    try:
        time, values, _ = run_orchestrate(path, model, run, outputs, inputs)
    except Exception as error:  # reported in the table, the other models still run
        notes.insert(0, f"orchestrate with {model}_in.csv failed: {type(error).__name__}: "
                        f"{str(error).splitlines()[0]}")
        return math.nan
    return _compare(f"orchestrate with {model}_in.csv vs fmpy", _as_frame(fmpy_time, fmpy_values),
                    time, values, notes)


def _as_frame(time: np.ndarray, values: dict[str, np.ndarray]) -> pd.DataFrame:
    return pd.DataFrame({"time": time, **values})


def table(rows: list[Row]) -> str:
    """The Markdown table of ``rows``."""
    lines = ["| model | experiment | max abs error vs reference CSV | vs fmpy.simulate_fmu "
             "| with `<Model>_in.csv`, vs fmpy | status |", "|---|---|---|---|---|---|"]
    for row in rows:
        lines.append(f"| {row.model} | {row.experiment} | {_number(row.vs_reference)} | {_number(row.vs_fmpy)} "
                     f"| {_number(row.with_inputs)} | {row.status} |")
    return "\n".join(lines)


def _number(value: float) -> str:
    if math.isnan(value):
        return "-"
    return "0" if value == 0 else f"{value:.3g}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("fmu_dir", type=Path, help="folder of the built <Model>.fmu files")
    parser.add_argument("source_dir", type=Path, help="Reference-FMUs source folder (<Model>/<Model>_out.csv)")
    args = parser.parse_args(argv)
    for folder, what in ((args.fmu_dir, "FMU folder"), (args.source_dir, "source folder")):
        if not folder.is_dir():
            print(f"error: the {what} {folder} does not exist; see docs/conformance.md for how to "
                  "fetch and build the Reference-FMUs", file=sys.stderr)
            return 2
    fmus = sorted(args.fmu_dir.glob("*.fmu"))
    if not fmus:
        print(f"error: no .fmu files in {args.fmu_dir}; build them with cmake -DFMI_VERSION=2 "
              "(docs/conformance.md)", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory(prefix="reference_fmus_") as temp:
        rows = [check_model(path, args.source_dir, Path(temp)) for path in fmus]
    print(table(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

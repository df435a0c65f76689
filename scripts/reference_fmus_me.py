"""The modelica/Reference-FMUs through Model Exchange in orchestrate: a comparison table.

::

    python scripts/reference_fmus_me.py FMU_DIR [FMU_DIR ...]

Each ``FMU_DIR`` holds Reference-FMUs built for FMI 2.0 or 3.0 (``<build>/fmus``); each
FMU carries its reference result in ``extra/org.fmi-standard.fmi-ls-ref/<Model>_out.csv``
(read by ``scripts/reference_fmus3.py``).  BouncingBall, Dahlquist, Stair and VanDerPol
(those of :data:`MODELS` found) run alone in orchestrate through Model Exchange
(``System.add(..., interface="model_exchange")``, ``jacobi``, communication step the
reference's row spacing, the integrator's default tolerance) and in
``fmpy.simulate_fmu(fmi_type="ModelExchange")`` with CVode at the same relative tolerance
per step (:data:`orchestrate.integrator.LOCAL_ERROR_FRACTION` of it).  The table gives,
per model and FMI version, the largest absolute difference per variable from the
reference result, from fmpy, and (orchestrate's and fmpy's) from the exact solution (``tests/helpers/analytic.py``:
Dahlquist x' = -k x in closed form, BouncingBall's analytic flights between its analytic
impacts, VanDerPol by SciPy's DOP853 at rtol 1e-12), with the reference's own difference
from it.

The reference results are the Co-Simulation runs of the same FMUs, which integrate with
forward Euler at a fixed step (``FIXED_SOLVER_STEP`` of each model's ``config.h``) and
handle events at those steps: a Model Exchange run integrated to a tolerance differs from
them by Euler's error, and equals them where the model is discrete (Stair).
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import io
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
if str(REPO) not in sys.path:  # for tests.helpers.analytic, the exact solutions
    sys.path.insert(0, str(REPO))
_SCRIPT = Path(__file__).resolve().parent / "reference_fmus3.py"
_spec = importlib.util.spec_from_file_location("reference_fmus3", _SCRIPT)
reference_fmus3 = sys.modules.setdefault("reference_fmus3", importlib.util.module_from_spec(_spec))
if not hasattr(reference_fmus3, "compare"):
    _spec.loader.exec_module(reference_fmus3)

#: The Reference-FMUs with a Model Exchange interface and a continuous or time-event model.
MODELS = ("BouncingBall", "Dahlquist", "Stair", "VanDerPol")


@dataclass
class Row:
    """One line of the table: one model of one FMI version."""

    model: str
    fmi: str
    experiment: str = ""
    status: str = "-"
    reference: dict[str, float] | None = None
    fmpy: dict[str, float] | None = None
    exact: float | None = None
    fmpy_exact: float | None = None
    reference_exact: float | None = None
    notes: list[str] = field(default_factory=list)


def run_orchestrate(path: Path, run) -> tuple[object, np.ndarray, dict[str, list]]:
    """The FMU alone through Model Exchange: the result, its times and one list per output."""
    from orchestrate import System, simulate

    result = simulate(System().add("m", str(path), interface="model_exchange"), start_time=run.start,
                      stop_time=run.stop, step_size=run.interval, progress=False)
    columns = {c.partition(".")[2]: list(result[c]) for c in result.columns}
    return result, np.asarray(result.time, dtype=float), columns


def run_fmpy(path: Path, run, outputs: list[str]) -> tuple[np.ndarray, dict[str, list]]:
    """``fmpy.simulate_fmu`` through Model Exchange with CVode at orchestrate's tolerance per step."""
    from fmpy import simulate_fmu

    from orchestrate.integrator import DEFAULT_TOLERANCE, LOCAL_ERROR_FRACTION

    with contextlib.redirect_stdout(io.StringIO()):
        rows = simulate_fmu(str(path), fmi_type="ModelExchange", start_time=run.start, stop_time=run.stop,
                            output_interval=run.interval, output=outputs, record_events=False,
                            relative_tolerance=DEFAULT_TOLERANCE * LOCAL_ERROR_FRACTION)
    return np.asarray(rows["time"], dtype=float), {n: list(rows[n]) for n in outputs if n in rows.dtype.names}


def _errors(found, row: Row, label: str) -> dict[str, float]:
    if found.missing:
        row.notes.append(f"{label}: {len(found.missing)} rows missing "
                         f"(t = {', '.join(f'{t:g}' for t in found.missing[:3])})")
    return found.errors


def check_model(path: Path) -> Row:
    """Run one Reference-FMU through Model Exchange against its reference, fmpy and (Dahlquist) exactly."""
    from fmpy import read_model_description

    description = read_model_description(str(path))
    row = Row(path.stem, description.fmiVersion)
    if description.modelExchange is None:
        row.notes.append("no Model Exchange interface")
        return row
    reference = reference_fmus3.reference_result(path)
    if reference is None:
        row.notes.append(f"no {reference_fmus3.REFERENCE_FOLDER}/{path.stem}_out.csv in the FMU")
        return row
    run = reference_fmus3.experiment(description, reference)
    row.experiment = f"{run.start:g} to {run.stop:g} s, step {run.interval:g}"
    try:
        result, times, columns = run_orchestrate(path, run)
    except Exception as error:  # a failing model is reported in its row; the others still run
        row.status = f"failed: {str(error).splitlines()[0]}"
        return row
    row.status = result.status + (f" at t = {result.info['end_time']:g}" if result.status == "terminated" else "")
    row.reference = _errors(reference_fmus3.compare(reference, times, columns), row, "vs reference")
    fmpy_times, fmpy_columns = None, {}
    try:
        fmpy_times, fmpy_columns = run_fmpy(path, run, list(columns))
    except Exception as error:  # fmpy's failure is noted; orchestrate's comparisons stand
        row.notes.append(f"fmpy failed: {str(error).splitlines()[0]}")
    else:
        row.fmpy = _errors(reference_fmus3.compare(reference_fmus3.as_reference(fmpy_times, fmpy_columns),
                                                   times, columns), row, "vs fmpy")
    exact = exact_solution(path.stem, description)
    if exact is not None:
        variable, solution = exact
        row.exact = float(np.max(np.abs(np.asarray(columns[variable]) - solution(times))))
        if variable in fmpy_columns:
            row.fmpy_exact = float(np.max(np.abs(np.asarray(fmpy_columns[variable]) - solution(fmpy_times))))
        ref_times = np.array([float(t) for t in reference["time"]])
        ref_values = np.array([float(x) for x in reference[variable]])
        row.reference_exact = float(np.max(np.abs(ref_values - solution(ref_times))))
        row.notes.append(f"exact: {variable}")
    return row


def exact_solution(model: str, description):
    """(variable, ``f(times) -> values``) of the exact solution of ``model``, or None."""
    from tests.helpers.analytic import bouncing_ball_height, van_der_pol

    starts = {v.name: float(v.start) for v in description.modelVariables
              if v.start is not None and v.type in ("Real", "Float64")}
    if model == "Dahlquist":
        return "x", lambda t: starts["x"] * np.exp(-starts["k"] * t)
    if model == "BouncingBall":
        # the Reference-FMU's g is signed (-9.81) and its ball rests below v_min = 0.1 m/s
        return "h", lambda t: bouncing_ball_height(t, starts["h"], -starts["g"], starts["e"], 0.1)
    if model == "VanDerPol":
        return "x0", lambda t: van_der_pol(t, starts["mu"], (starts["x0"], starts["x1"]))[0]
    return None


def _summary(errors: dict[str, float] | None) -> str:
    if errors is None:
        return "-"
    return "; ".join(f"{n} {_number(e)}" for n, e in errors.items()) or "nothing compared"


def _number(value: float | None) -> str:
    if value is None:
        return "-"
    return "inf" if math.isinf(value) else "0" if value == 0 else f"{value:.3g}"


def table(rows: list[Row]) -> str:
    """The Markdown table of ``rows``."""
    lines = ["| model | FMI | experiment | orchestrate status | vs reference result | vs fmpy (CVode) "
             "| vs exact solution | fmpy vs exact | reference vs exact | notes |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r.model} | {r.fmi} | {r.experiment} | {r.status} | {_summary(r.reference)} "
                     f"| {_summary(r.fmpy)} | {_number(r.exact)} | {_number(r.fmpy_exact)} "
                     f"| {_number(r.reference_exact)} | {'; '.join(r.notes)} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("fmu_dirs", nargs="+", type=Path, help="folders of Reference-FMUs (<build>/fmus)")
    args = parser.parse_args(argv)
    rows = [check_model(folder / f"{model}.fmu") for folder in args.fmu_dirs for model in MODELS
            if (folder / f"{model}.fmu").is_file()]
    if not rows:
        print(f"no {', '.join(MODELS)} FMU in {', '.join(map(str, args.fmu_dirs))}", file=sys.stderr)
        return 2
    print(table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Cross-tool agreement: our exported SSPs run in orchestrate, Ecos (in process and command line), libcosim and fmpy.ssp.

::

    python -m orchestrate.course.studies.crosscheck            # full experiments (8 s, 12 months)
    python -m orchestrate.course.studies.crosscheck --stop 1   # shorter
    python -m orchestrate.course.studies.crosscheck --ssp-version 2.0   # the same as SSP 2.0

For each system the SSP is exported, imported again and run by orchestrate's
``jacobi`` master (Ecos is a fixed-step Jacobi master too), then by each tool
at the same step; the largest absolute difference of each recorded variable is
printed.  libcosim records an output right after the step, before the new
inputs are set: an output that depends directly on an input (F_tyre on y_S,
dx1 on u) differs from orchestrate's at the rows where that input changed.
``fmpy.ssp.simulate_ssp`` is experimental: it starts every input at
0, labels each row with the time at the *start* of the step it has just taken,
and neither applies ParameterBindings nor LinearTransformations; its rows are
compared shifted by one step, and what it did is reported.
"""

from __future__ import annotations

import argparse
import tempfile
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ...case import Case
from ...execution import simulate
from ...results import Result
from ...ssp.exporter import export_ssp
from ...ssp.importer import load_ssp

#: Variables compared for each system.
VARIABLES = {
    "quarter_car_step": ["road_profile.y_S", "quarter_car.y_R", "quarter_car.v_R",
                         "quarter_car.F_tyre", "quarter_car.deflection"],
    "predator_prey": ["fishing_input.u", "predator_prey.x1", "predator_prey.x2",
                      "predator_prey.dx1", "predator_prey.dx2", "predator_prey.V"],
}


def reference_cases() -> dict[str, Case]:
    """quarter_car_step and predator_prey: the first case of each scenario, by ``jacobi``
    (the algorithm every tool of the cross-check runs)."""
    from ..scenarios import get_scenario

    cases = {}
    for name in VARIABLES:
        case = get_scenario(name).cases()[0]
        cases[name] = case.replace(name=name, experiment=replace(case.experiment, algorithm="jacobi"))
    return cases


@dataclass
class Comparison:
    """Largest absolute differences of one tool against orchestrate, by variable."""

    tool: str
    differences: dict[str, float] = field(default_factory=dict)
    note: str = ""

    @property
    def largest(self) -> float:
        return max(self.differences.values()) if self.differences else float("nan")


def _difference(reference: Result, other: Result, variables: list[str], shift: int = 0) -> dict[str, float]:
    n = min(len(reference.time) - shift, len(other.time))
    if shift == 0:
        assert np.allclose(reference.time[:n], other.time[:n], rtol=0, atol=1e-9), "time grids differ"
    return {v: float(np.max(np.abs(reference[v][shift:shift + n] - other[v][:n]))) for v in variables}


def run_fmpy_ssp(ssp: Path, case: Case, variables: list[str], stop_time: float) -> Result:
    """fmpy.ssp.simulate_ssp on the SSP, as a Result (rows as fmpy labels them)."""
    from fmpy.ssp.simulation import simulate_ssp

    rows = simulate_ssp(str(ssp), start_time=case.experiment.start_time, stop_time=stop_time,
                        step_size=case.experiment.step_size)
    return Result(np.asarray(rows["time"], dtype=float), list(variables),
                  np.column_stack([np.asarray(rows[v], dtype=float) for v in variables]))


def crosscheck(case: Case, directory: Path, stop_time: float | None = None,
               tools: tuple[str, ...] = ("roundtrip", "ecospy", "ecos", "libcosim", "fmpy"),
               version: str | None = None) -> list[Comparison]:
    """Export ``case`` (as SSP ``version``, default as :func:`export_ssp` chooses), run it in
    every tool, return the differences against orchestrate's jacobi."""
    from ...ssp.ecos import run_ecos, run_ecos_cli
    from ...ssp.libcosim import run_libcosim

    experiment = case.experiment
    stop = experiment.stop_time if stop_time is None else stop_time
    start, step = experiment.start_time, experiment.step_size
    variables = VARIABLES.get(case.name, [])
    ssp = export_ssp(case.system, directory / f"{case.name}.ssp", experiment=experiment, version=version)
    direct = simulate(case.system, experiment, stop_time=stop, variables=variables, progress=False)
    comparisons = []
    for tool in tools:
        try:
            if tool == "roundtrip":
                system, info = load_ssp(ssp, directory / f"{case.name}_unpacked")
                other = simulate(system, info.experiment, stop_time=stop, variables=variables,
                                 progress=False)
                comparisons.append(Comparison("orchestrate (SSP import)", _difference(direct, other, variables),
                                              "bit-identical" if np.array_equal(direct.values, other.values)
                                              else "not bit-identical"))
            elif tool == "ecospy":
                other = run_ecos(ssp, step, stop, variables, start)
                comparisons.append(Comparison("ecospy (in process)", _difference(direct, other, variables)))
            elif tool == "ecos":
                other = run_ecos_cli(ssp, step, stop, variables, directory / f"{case.name}_ecos", start)
                comparisons.append(Comparison("ecos simulate (command line)",
                                              _difference(direct, other, variables),
                                              "CSV has 6 decimals"))
            elif tool == "libcosim":
                other = run_libcosim(ssp, step, stop, variables, start)
                comparisons.append(Comparison("libcosim (libcosimpy)", _difference(direct, other, variables),
                                              "direct-feedthrough outputs read before the new inputs"))
            elif tool == "fmpy":
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    other = run_fmpy_ssp(ssp, case, variables, stop)
                comparisons.append(Comparison("fmpy.ssp.simulate_ssp", _difference(direct, other, variables, 1),
                                              "rows shifted one step; inputs start at 0; "
                                              "ParameterBindings not applied"))
        except Exception as error:  # a tool that cannot run the SSP is reported, not fatal
            comparisons.append(Comparison(tool, {}, f"failed: {type(error).__name__}: {error}"))
    return comparisons


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m orchestrate.course.studies.crosscheck", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--stop", type=float, help="stop time (default: each experiment's)")
    parser.add_argument("--tools", default="roundtrip,ecospy,ecos,libcosim,fmpy")
    parser.add_argument("--ssp-version", choices=("1.0", "2.0"), help="SSP version to export (default: "
                        "the one export_ssp chooses: 1.0 for these FMI 2 systems)")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="ssp_crosscheck_") as temp:
        for case in reference_cases().values():
            experiment = case.experiment
            stop = experiment.stop_time if args.stop is None else args.stop
            print(f"\n{case.name}: step {experiment.step_size:g}, {experiment.start_time:g} to {stop:g}, "
                  "against orchestrate jacobi")
            for c in crosscheck(case, Path(temp), args.stop, tuple(args.tools.split(",")), args.ssp_version):
                print(f"  {c.tool:32s} largest |difference| {c.largest:.3g}  {c.note}")
                for variable, value in c.differences.items():
                    print(f"      {variable:28s} {value:.3g}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

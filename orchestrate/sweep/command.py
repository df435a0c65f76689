"""``orchestrate sweep``: parameter studies from the command line.

    orchestrate sweep TARGET [--param instance.name=START:STOP:N ...] [--random N --seed S]
                      [--metric [NAME=]REDUCER:instance.variable[OP VALUE][@FROM[:TO]] ...]
                      [--scheduler ADDRESS | --serial] [--workers N] -o DIR

TARGET is a study of :mod:`orchestrate.course.studies.sweeps` (default axes and metrics,
figures), a scenario of :mod:`orchestrate.course.scenarios` (``--case NAME`` when it has
several cases) or an SSP file (``FILE.ssp``).  Bad input gives one
line ``orchestrate sweep: error: ...`` on stderr and exit status 2, before
anything is written.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

from ..errors import OrchestrateError
from ..files import output_path
from .engine import Sweep, SweepError, run_sweep
from .metrics import SYNTAX as METRIC_SYNTAX, MetricError, parse_metric, reducer_names
from .params import SYNTAX as PARAM_SYNTAX, ParameterError, parse_axis

PROG = "orchestrate sweep"


class UsageError(Exception):
    """Bad input from the command line: reported in one line, exit status 2."""


def _studies() -> dict:
    """The studies offered as targets, by name (importing them registers their reducers)."""
    from ..course.studies.sweeps import STUDIES

    return STUDIES


def register(subparsers) -> argparse.ArgumentParser:
    """Add the ``sweep`` subcommand to an argparse ``subparsers`` object."""
    studies = _studies()
    examples = [example for factory in studies.values() for example in factory().examples]
    parser = subparsers.add_parser(
        "sweep", help="parameter study: grid or random sample of runs, on Dask",
        description="Run a system many times over a grid or random sample of parameters, reduce "
                    "each run to metrics and write one row per run (results.csv, results.parquet).",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=f"--param: {PARAM_SYNTAX}\n--metric: {METRIC_SYNTAX}\n"
               f"reducers: {' '.join(reducer_names())}\n"
               "examples:\n" + "".join(f"  orchestrate sweep {e}\n" for e in examples))
    parser.add_argument("target", help=f"study ({', '.join(studies)}), scenario name, or FILE.ssp")
    parser.add_argument("--case", help="case of a scenario that has several")
    parser.add_argument("--param", action="append", default=[], metavar="REF=SPEC",
                        help="swept parameter, instance.name=START:STOP:N (repeatable)")
    parser.add_argument("--metric", action="append", default=[], metavar="METRIC",
                        help="reducer, e.g. rms:INSTANCE.VARIABLE or first_time:INSTANCE.VARIABLE<=0")
    parser.add_argument("--random", type=str, default=None, metavar="N",
                        help="random sample of N runs over the parameter ranges instead of a grid")
    parser.add_argument("--seed", type=str, default="0", help="seed of the random sample (default 0)")
    parser.add_argument("--lhs", action="store_true", help="Latin hypercube instead of independent draws")
    parser.add_argument("--stop-time", type=str, default=None, help="override the stop time")
    parser.add_argument("--input-file", metavar="FILE.csv", default=None,
                        help="inputs of every run from a CSV file (time, instance.variable columns)")
    parser.add_argument("--step-size", type=str, default=None, help="override the step size")
    parser.add_argument("--trajectories", action="store_true",
                        help="also keep every run's full trajectory (DIR/trajectories/)")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="existing Dask scheduler, e.g. tcp://127.0.0.1:8786 (default: a local "
                            "cluster of --workers processes)")
    where.add_argument("--serial", action="store_true", help="run in this process, no Dask")
    parser.add_argument("--workers", type=str, default="2", help="local cluster size (default 2)")
    parser.add_argument("--timeout", type=str, default="5",
                        help="seconds to wait for a --scheduler and its first worker (default 5)")
    parser.add_argument("--worker-timeout", type=str, default="60",
                        help="seconds a Dask cluster may have no worker before the sweep gives up "
                             "and records the runs not done as lost (default 60)")
    parser.add_argument("--progress", dest="progress", action="store_true", default=None,
                        help="progress bar even when stderr is not a terminal")
    parser.add_argument("--no-progress", dest="progress", action="store_false")
    parser.add_argument("-o", "--output", required=True, type=output_path, metavar="DIR", help="output folder")
    parser.set_defaults(func=main)
    return parser


def _number(text: str | None, what: str, kind=float, minimum=None):
    if text is None:
        return None
    try:
        value = kind(text)
    except ValueError:
        raise UsageError(f"{what} {text!r} is not a{' whole' if kind is int else ''} number") from None
    if minimum is not None and value < minimum:
        raise UsageError(f"{what} {text!r} must be at least {minimum}")
    return value


def _base_and_study(args):
    target = args.target
    studies = _studies()
    if target in studies:
        study = studies[target]()
        return study.base, study
    if target.lower().endswith(".ssp"):
        if not Path(target).is_file():
            raise UsageError(f"SSP file {target} does not exist")
        try:
            from ..ssp import load_case
        except ImportError:
            raise SweepError("SSP files need orchestrate.ssp, which this installation does "
                             "not have yet") from None
        return load_case(target), None
    try:
        from ..course.scenarios import get_scenario
    except ImportError:
        raise UsageError(f"unknown target {target!r}: give a study ({', '.join(studies)}) "
                         "or an SSP file (orchestrate.course.scenarios is not available)") from None
    try:
        scenario = get_scenario(target)
    except (KeyError, LookupError, ValueError) as error:
        message = error.args[0] if error.args else str(error)
        raise UsageError(f"unknown target {target!r}: {message}; studies: "
                         f"{', '.join(studies)}") from None
    cases = list(scenario.cases())
    if args.case is not None:
        chosen = [c for c in cases if c.name == args.case]
        if not chosen:
            raise UsageError(f"scenario {target} has no case {args.case!r}; its cases: "
                             f"{', '.join(c.name for c in cases)}")
        return chosen[0], None
    if len(cases) != 1:
        raise UsageError(f"scenario {target} has {len(cases)} cases: choose one with --case "
                         f"({', '.join(c.name for c in cases)})")
    return cases[0], None


def build(args) -> tuple[Sweep, object]:
    """The Sweep (and the study, if any) described by parsed arguments; UsageError if bad."""
    axes = [parse_axis(text) for text in args.param]
    metrics = [parse_metric(text) for text in args.metric]
    samples = _number(args.random, "--random", int, 1)
    seed = _number(args.seed, "--seed", int, 0)
    base, study = _base_and_study(args)
    if args.input_file is not None:
        from ..inputs import read_table

        base = base.replace(inputs=read_table(args.input_file))
    if study is not None:
        axes = axes or [parse_axis(a) for a in study.axes]
        metrics = metrics or [parse_metric(m) for m in study.metrics]
    if not metrics:
        raise UsageError("no metric: give at least one --metric, e.g. --metric "
                         "final:INSTANCE.VARIABLE (or use a study)")
    stop, step = _number(args.stop_time, "--stop-time"), _number(args.step_size, "--step-size")
    if stop is not None:
        base = base.replace(experiment=replace(base.experiment, stop_time=stop))
    if step is not None:
        base = base.replace(experiment=replace(base.experiment, step_size=step))
    if args.lhs and samples is None:
        raise UsageError("--lhs chooses how --random draws its sample: give --random N with it "
                         "(a grid has no sampling)")
    if samples is not None:
        for axis in axes:
            if axis.count is not None and axis.count > 1:
                raise UsageError(f"--param {axis.describe()}: with --random give a range "
                                 f"START:STOP (without :N)")
    sweep = Sweep(base, axes=axes, metrics=metrics, samples=samples, seed=seed,
                  sampling="lhs" if args.lhs else "uniform", trajectories=bool(args.trajectories))
    sweep.check()
    return sweep, study


def main(args) -> int:
    """Run ``orchestrate sweep``; return the exit status (0 ok, 1 runs failed, 2 bad input)."""
    try:
        workers = _number(args.workers, "--workers", int, 1)
        timeout = _number(args.timeout, "--timeout", float, 0.1)
        worker_timeout = _number(args.worker_timeout, "--worker-timeout", float, 0.1)
        sweep, study = build(args)
        scheduler = "serial" if args.serial else (args.scheduler or "local")
        outcome = run_sweep(sweep, args.output, scheduler=scheduler, workers=workers,
                            progress=args.progress, timeout=timeout, worker_timeout=worker_timeout)
    except (UsageError, SweepError, ParameterError, MetricError, OrchestrateError) as error:
        text = " ".join(str(error).split())
        print(f"{PROG}: error: {text}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted; finished runs are kept in {args.output}/runs: run the same "
              "command again to resume", file=sys.stderr)
        return 130
    out = Path(args.output)
    if outcome.message:
        print(f"{PROG}: {outcome.message}", file=sys.stderr)
    written = [outcome.csv, outcome.parquet]
    if study is not None and study.report is not None:
        written += study.report(outcome.table, out)
    total = len(outcome.table)
    print(f"{total} runs ({outcome.executed} executed, {outcome.skipped} already in {out}), "
          f"{outcome.failed} failed, {outcome.lost} lost, {outcome.wall_time_s:.1f} s")
    for path in written:
        print(f"  {path}")
    return 1 if outcome.failed or outcome.lost else 0

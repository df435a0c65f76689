"""The ``orchestrate analyze`` command: linear-system analysis of a unit.

``register(subparsers)`` adds the subcommand to the main command line; its
``func`` returns the exit status (0, or 2 for bad input with a one-line message).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from ...files import output_path
from .errors import AnalysisError
from .parameters import parse_assignment

UNITS = ("quarter_car", "predator_prey")

DESCRIPTION = """\
Linear-system analysis of a unit, from the same equation code its FMU runs.
quarter_car: A, B, C, D, transfer functions from the road height, poles, natural
frequencies, damping ratios, DC gains, Kalman controllability/observability, step
and frequency response.  predator_prey: equilibria (shifted by constant fishing with
--fishing), Jacobians, eigenvalues and their type, first integral, periods, phase
portrait; with --operating-point also the linearization and its transfer functions.
Prints the report (Markdown, or JSON with --format json); with -o DIR also writes
DIR/<unit>_analysis.md, DIR/<unit>_analysis.json and PNG figures."""


def register(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the ``analyze`` subcommand to ``subparsers``; returns its parser."""
    parser = subparsers.add_parser(
        "analyze", help="linear-system analysis of quarter_car or predator_prey",
        description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("unit", metavar="UNIT", help="quarter_car or predator_prey")
    parser.add_argument("--set", dest="set_name", metavar="NAME",
                        help="named parameter set of the unit (default: the unit's first set)")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                        help="override one parameter (repeatable), e.g. --param d=1500")
    body = parser.add_mutually_exclusive_group()
    body.add_argument("--fixed-body", dest="fixed_body", action="store_const", const=True,
                      help="quarter_car: body held still (2 states), as in the report")
    body.add_argument("--two-mass", dest="fixed_body", action="store_const", const=False,
                      help="quarter_car: moving body (4 states)")
    parser.add_argument("--fishing", nargs="?", const=1.0, type=float, metavar="U",
                        help="predator_prey: constant fishing effort U (default 1 if given)")
    parser.add_argument("--operating-point", metavar="POINT",
                        help="predator_prey: linearize about an equilibrium (extinction, "
                             "coexistence) or X1,X2 [thousand]; adds transfer functions from u")
    parser.add_argument("--transfer-function", action="store_true",
                        help="require transfer functions (always shown for quarter_car; "
                             "predator_prey needs --operating-point)")
    parser.add_argument("--format", choices=("text", "json"), default="text",
                        help="what to print: the Markdown report (text) or JSON")
    parser.add_argument("-o", "--output", type=output_path, metavar="DIR",
                        help="write the report (Markdown and JSON) and figures into DIR")
    parser.add_argument("--no-figures", action="store_true", help="do not draw figures")
    parser.set_defaults(func=run)
    return parser


def _check_options(args: argparse.Namespace) -> None:
    if args.unit not in UNITS:
        raise AnalysisError(f"unknown unit {args.unit!r}: analyze one of {', '.join(UNITS)}")
    if args.unit == "quarter_car":
        if args.fishing is not None:
            raise AnalysisError("--fishing applies to predator_prey; the quarter car has no "
                                "fishing input (its input is the road height y_S)")
        if args.operating_point is not None:
            raise AnalysisError("--operating-point applies to predator_prey: the quarter car is "
                                "linear, its transfer functions need no operating point")
    else:
        if args.fixed_body is not None:
            raise AnalysisError("--fixed-body/--two-mass apply to quarter_car, not predator_prey")
        if args.transfer_function and args.operating_point is None:
            raise AnalysisError("the predator-prey model is nonlinear: it has a transfer function "
                                "only for its linearization about an operating point; add "
                                "--operating-point coexistence (or extinction, or X1,X2)")


def analyze(args: argparse.Namespace) -> tuple[str, dict, object, object]:
    """Run the analysis the arguments ask for.

    Returns
    -------
    (unit, data, report module, analysis)
        ``data`` is JSON-able; the report module renders the Markdown.
    """
    _check_options(args)
    overrides = [parse_assignment(text) for text in args.param]
    if args.unit == "quarter_car":
        from . import quarter_car_report as report
        from .quarter_car import analyze_quarter_car
        analysis = analyze_quarter_car(args.set_name, overrides, args.fixed_body)
        data = report.build(analysis)
    else:
        from . import predator_prey_report as report
        from .predator_prey import analyze_predator_prey
        analysis = analyze_predator_prey(args.set_name, overrides, args.fishing or 0.0)
        data = report.build(analysis, args.operating_point)
    return args.unit, data, report, analysis


def run(args: argparse.Namespace) -> int:
    """Execute ``orchestrate analyze``; return the exit status."""
    try:
        unit, data, report, analysis = analyze(args)
        figures: list[str] = []
        if args.output is not None:
            out = Path(args.output)
            out.mkdir(parents=True, exist_ok=True)
            if not args.no_figures:
                if unit == "quarter_car":
                    from .quarter_car_figures import figures as draw
                else:
                    from .predator_prey_figures import figures as draw
                figures = draw(analysis, out)
            data["figures"] = figures
            (out / f"{unit}_analysis.json").write_text(json.dumps(data, indent=2) + "\n")
            (out / f"{unit}_analysis.md").write_text(report.markdown(analysis, data, figures))
        if args.format == "json":
            print(json.dumps(data, indent=2))
        else:
            print(report.markdown(analysis, data, figures))
    except (AnalysisError, ValueError) as error:
        print(f"orchestrate analyze: error: {error}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader of stdout went away (e.g. `| head`): not an error
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - keep Python from failing at exit
        return 0
    except OSError as error:
        print(f"orchestrate analyze: error: cannot write the results: {error}", file=sys.stderr)
        return 2
    return 0


def main(argv: list[str] | None = None) -> int:
    """Stand-alone entry point: ``python -m orchestrate.course.analysis.command ...``."""
    parser = argparse.ArgumentParser(prog="orchestrate")
    register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())

"""The ``orchestrate`` command line.

    orchestrate list
    orchestrate run <scenario> -o DIR        one scenario of the study
    orchestrate run all -o DIR               every scenario (the main job)
    orchestrate run FILE.ssp -o DIR          a system from an SSP file
    orchestrate run ... --input-file IN.csv  inputs from a table (time, instance.variable, ...)

Bad input ends with a one-line message naming the problem and status 2; an FMU
that fails during a run ends it with status 1 and the FMU's own messages.
Warnings are one line each on stderr (``warning: ...``); ``run`` names the
algebraic loops of what it runs before running (``note: algebraic loop ...``).
"""

from __future__ import annotations

import argparse
import errno
import importlib
import sys
import time
import warnings
from pathlib import Path

# Only light modules here: ``--help`` and ``list`` must not wait for numpy, fmpy, scipy,
# python-control, matplotlib, pandas or Dask; each command imports what it needs when it runs.
from .errors import AlgebraicLoopWarning, FMUError, OrchestrateError, ValidationError
from .extras import MissingExtraError
from .files import check_target, output_path
from .references import UnknownReferenceError, find_instance, is_reference, split_reference

PROGRAM = "orchestrate"

#: The names of :data:`orchestrate.algorithms.ALGORITHMS` (``--algorithm``), known without
#: importing the algorithms (a test keeps the two the same).
ALGORITHM_NAMES = ("jacobi", "gauss_seidel", "breakpoints", "adaptive")


def _assignment(text: str) -> tuple[str, str]:
    reference, equals, value = text.partition("=")
    if not equals or not is_reference(reference):
        raise argparse.ArgumentTypeError(
            f"{text!r} is not instance.variable=VALUE (e.g. road_profile.frequency=2)")
    return reference, value


def _fail(command: str, message: str, status: int = 2) -> int:
    print(f"{PROGRAM} {command}: error: {message}", file=sys.stderr)
    return status


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Print a warning as one line, ``warning: <message>``, on stderr (a ``warnings.showwarning``)."""
    print(f"warning: {message}", file=sys.stderr if file is None else file)


def _note_algebraic_loops(systems: list) -> None:
    """Name the algebraic loops of ``systems`` on stderr, once each, before anything runs.

    The run's own :class:`~orchestrate.errors.AlgebraicLoopWarning` is then silenced.
    """
    from .exchange import loop_note

    for loop in dict.fromkeys(loop for system in systems for loop in system.algebraic_loops()):
        print(f"note: {loop_note(loop)}", file=sys.stderr)
    warnings.simplefilter("ignore", AlgebraicLoopWarning)


def _overrides(args: argparse.Namespace):
    """The experiment settings given on the command line (they win over a scenario's or SSP's)."""
    from .experiment import ExperimentOverrides

    return ExperimentOverrides(stop_time=args.stop, step_size=args.step, algorithm=args.algorithm,
                               output_interval=args.output_interval, tolerance=args.tolerance)


def _check_outputs(folder: Path, stems: list[str]) -> None:
    """Refuse, before anything runs, result files (``stem.csv`` and ``.json``) that cannot be replaced."""
    if folder.exists() and not folder.is_dir():
        raise NotADirectoryError(errno.ENOTDIR, "it is not a folder: give a folder with -o", str(folder))
    for stem in stems:
        for suffix in (".csv", ".json"):
            check_target(folder / f"{stem}{suffix}")


def _check_sets(assignments: list[tuple[str, str]]) -> None:
    """Refuse a parameter given twice with ``--set`` (which of them is meant is not said)."""
    seen: dict[str, str] = {}
    for reference, value in assignments:
        if reference in seen:
            raise OrchestrateError(f"--set {reference}={seen[reference]} and --set {reference}={value}: "
                                  "the parameter is set twice; give it once")
        seen[reference] = value


def _run_ssp(args: argparse.Namespace) -> int:
    from .ssp import load_case

    _check_outputs(Path(args.output), [Path(args.target).stem])
    case = load_case(args.target)
    for spec in case.system.instances.values() if args.compile else ():
        spec.compile = True
    for reference, value in args.set:
        case.system.set(reference, value)
    # what the SSP states; the command line wins
    case = case.replace(experiment=_overrides(args).apply(case.experiment))
    if args.input_file is not None:
        case = case.replace(inputs=_input_table(args, [case.system]))
    _note_algebraic_loops([case.system])
    result = case.run(progress=args.progress)
    path = result.to_csv(Path(args.output) / f"{Path(args.target).stem}.csv")
    _print_case(Path(args.target).name, result)
    print(f"  -> {path}")
    return 0


def _input_table(args: argparse.Namespace, systems: list):
    """The table of ``--input-file``, checked against every system before anything runs."""
    from .inputs import bind_inputs, read_table

    table = read_table(args.input_file)
    for system in systems:
        bind_inputs(table, system, system.check().fmus)
    return table


def _print_case(stem: str, result) -> None:
    note = f" ({result.message})" if result.status != "completed" else ""
    print(f"{stem}: {result.status} at t = {result.time[-1]:g}, "
          f"{result.info['fmu_steps']} FMU steps{note}")


def _run(args: argparse.Namespace) -> int:
    from .course.scenarios import get_scenario, run_scenario, scenarios

    _check_sets(args.set)
    if args.target.endswith((".ssp", ".ssd")) or (Path(args.target) / "SystemStructure.ssd").is_file():
        return _run_ssp(args)  # an archive, its SSD, or an unpacked package folder
    ids = list(scenarios()) if args.target == "all" else [args.target]
    for scenario_id in ids:  # unknown ids fail before anything runs
        get_scenario(scenario_id)
    instances = {name for scenario_id in ids for case in get_scenario(scenario_id).cases()
                 for name in case.system.instances}
    for reference, _ in args.set:  # so does a --set that no case would receive
        try:
            find_instance(split_reference(reference)[0], sorted(instances))
        except UnknownReferenceError as error:
            return _fail("run", f"--set {reference}: {args.target} has {error}")
    cases = [case for scenario_id in ids for case in get_scenario(scenario_id).cases()]
    stems = []
    for scenario_id in ids:
        own = get_scenario(scenario_id).cases()
        stems += [scenario_id] if len(own) == 1 else [f"{scenario_id}_{c.name}" for c in own]
    _check_outputs(Path(args.output), stems)
    inputs = None
    if args.input_file is not None:  # every case must take the file before the first one runs
        inputs = _input_table(args, [case.system for case in cases])
    _note_algebraic_loops([case.system for case in cases])
    began = time.perf_counter()
    for scenario_id in ids:
        run = run_scenario(scenario_id, args.output, dict(args.set), args.progress,
                           not args.no_figures, _overrides(args), inputs, _print_case)
        figures = sum(1 for f in run.files if f.suffix == ".png")
        print(f"  {scenario_id}: {len(run.results)} CSV, {figures} figure(s) in {args.output} "
              f"({run.seconds:.1f} s)")
    print(f"done in {time.perf_counter() - began:.1f} s")
    return 0


def _list(args: argparse.Namespace) -> int:
    from .course.scenarios import scenarios

    print("scenarios (orchestrate run <id> -o DIR):")
    for scenario in scenarios().values():
        figures = f"  [report figures {scenario.report_figures}]" if scenario.report_figures else ""
        print(f"  {scenario.id:22s} {scenario.title}{figures}")
    print("algorithms (--algorithm): " + ", ".join(ALGORITHM_NAMES))
    return 0


#: Modules that add their own subcommands with ``register(subparsers)``: the extra each
#: needs and the subcommands it adds (offered, with the fix, when the extra is missing).
REGISTERED_COMMANDS = {
    "orchestrate.course.analysis.command": ("analysis", ("analyze",)),
    "orchestrate.ssp.command": ("ssp", ("export-ssp", "host-env")),
    "orchestrate.sweep.command": ("sweep", ("sweep",)),
    "orchestrate.course.explore.command": ("explore", ("explore", "animate")),
}

#: The one-line help of each registered subcommand, shown by ``orchestrate --help`` without
#: importing its module (a test keeps these the same as the modules' own).
COMMAND_HELP = {
    "analyze": "linear-system analysis of quarter_car or predator_prey",
    "export-ssp": "export a scenario's system as an SSP 1.0 package",
    "host-env": "print the environment a non-Python FMI tool needs for pythonfmu FMUs",
    "sweep": "parameter study: grid or random sample of runs, on Dask",
    "explore": "interactive window: sliders, input switch, animated drawing, live plots",
    "animate": "render the explorer's drawing of a scenario to a GIF or MP4 file",
}


def _register_commands(sub, command: str | None = None) -> None:
    """Add every registered module's subcommands; one whose extra is missing says so when used.

    With ``command`` (the subcommand about to run), only the module that adds it is
    imported; the others get a stand-in parser with their one-line help, which is all
    ``orchestrate --help`` shows of them.
    """
    for module_name, (extra, commands) in REGISTERED_COMMANDS.items():
        if command is not None and command not in commands:
            for name in commands:
                stand_in = sub.add_parser(name, help=COMMAND_HELP[name], add_help=False)
                stand_in.set_defaults(func=_not_loaded)
            continue
        try:
            module = importlib.import_module(module_name)
        except MissingExtraError as missing:
            for command in commands:
                parser = sub.add_parser(command, help=f"(needs the {extra!r} extra, not installed)")
                parser.add_argument("arguments", nargs=argparse.REMAINDER)
                parser.set_defaults(func=_unavailable(missing))
            continue
        module.register(sub)


def _not_loaded(args: argparse.Namespace) -> int:  # pragma: no cover - never chosen
    raise OrchestrateError(f"{args.command} was not loaded")


def _unavailable(missing: MissingExtraError):
    """The ``func`` of a subcommand whose extra is missing: it raises the error saying so."""
    def run(args: argparse.Namespace) -> int:
        raise missing
    return run


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The argument parser of the ``orchestrate`` command.

    With ``command``, only that subcommand's module is imported (see
    :func:`_register_commands`); without it every subcommand is complete.
    """
    parser = argparse.ArgumentParser(prog=PROGRAM, description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    run = sub.add_parser("run", help="run a scenario, every scenario ('all') or an SSP file")
    run.add_argument("target", help="scenario id (see `orchestrate list`), 'all', FILE.ssp, "
                     "its SystemStructure.ssd or an unpacked SSP folder")
    run.add_argument("-o", "--output", default="results", type=output_path,
                     help="output folder (default: results)")
    run.add_argument("--set", type=_assignment, action="append", default=[],
                     metavar="INSTANCE.VAR=VALUE",
                     help="override a parameter (repeatable, once per parameter)")
    run.add_argument("--algorithm", choices=list(ALGORITHM_NAMES), help="master algorithm")
    run.add_argument("--step", type=float, help="communication step size")
    run.add_argument("--stop", type=float, help="stop time")
    run.add_argument("--output-interval", type=float, metavar="INTERVAL",
                     help="record every INTERVAL (default: every communication point)")
    run.add_argument("--tolerance", type=float, metavar="RTOL",
                     help="relative tolerance of the FMUs' own solvers (default: each FMU's "
                          "DefaultExperiment tolerance)")
    run.add_argument("--compile", action="store_true",
                     help="compile the sources of an SSP's FMUs that have no binary for this "
                          "platform (needs CMake and a C compiler; cached by the FMU's SHA-256)")
    run.add_argument("--no-figures", action="store_true", help="write CSV files only")
    run.add_argument("--input-file", metavar="FILE.csv",
                     help="inputs from a CSV file: a time column, then instance.variable columns "
                          "(Real linear between rows, held for a discrete-variability Real "
                          "or with NAME:hold; others held)")
    run.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                     help="progress bar (default: only on a terminal)")
    run.set_defaults(func=_run)
    listing = sub.add_parser("list", help="list the scenarios and algorithms")
    listing.set_defaults(func=_list)
    _register_commands(sub, command)
    return parser


def _command(argv: list[str]) -> str:
    """The subcommand ``argv`` asks for (its first word that is not an option), or ``""``."""
    return next((word for word in argv if not word.startswith("-")), "")


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``orchestrate`` console script; returns the exit status.

    Ctrl-C at any time, also while a command still imports its modules, ends it
    with one line and status 130.
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    command = _command(argv)
    try:
        parser = build_parser(command)
        args = parser.parse_args(argv)
        with warnings.catch_warnings():  # restores Python's own display when main returns
            warnings.showwarning = _show_warning
            return _dispatch(args)
    except KeyboardInterrupt:
        print(f"{PROGRAM}{' ' + command if command else ''}: error: interrupted", file=sys.stderr)
        return 130


def _dispatch(args: argparse.Namespace) -> int:
    """Run the chosen command; errors become one message and an exit status."""
    try:
        return args.func(args)
    except ValidationError as error:
        return _fail(args.command, str(error))
    except FMUError as error:  # refused parameters are bad input; failures later are not
        bad_input = error.call in ("fmi2ExitInitializationMode", "fmi2Instantiate",
                                   "fmi3ExitInitializationMode", "fmi3InstantiateCoSimulation",
                                   "fmiInitializeSlave", "fmiInstantiateSlave")
        return _fail(args.command, str(error), status=2 if bad_input else 1)
    except (OrchestrateError, KeyError, ValueError) as error:
        message = error.args[0] if isinstance(error, KeyError) and error.args else str(error)
        return _fail(args.command, str(message))
    except OSError as error:  # an output folder that cannot be written, a file that cannot be read
        where = f" {error.filename}" if error.filename else ""
        return _fail(args.command, f"cannot use{where}: {error.strerror or error}")
    except KeyboardInterrupt:
        return _fail(args.command, "interrupted", status=130)


if __name__ == "__main__":
    sys.exit(main())

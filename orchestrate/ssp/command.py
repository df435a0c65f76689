"""Command-line subcommands ``export-ssp`` and ``host-env`` (wired into ``orchestrate`` by :func:`register`).

::

    orchestrate export-ssp quarter_car_step -o quarter_car_step.ssp
    orchestrate export-ssp fishing_continuous --case v0.1_0.1 -o fishing.ssp
    eval "$(orchestrate host-env)"                 # Linux, macOS
    orchestrate host-env --shell powershell | Invoke-Expression   # Windows
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from ..errors import OrchestrateError
from ..files import output_path
from ..host_env import HostEnvironmentError, host_environment


def _fail(command: str, message: str) -> int:
    first = str(message).strip().splitlines()[0] if str(message).strip() else "failed"
    print(f"orchestrate {command}: error: {first}", file=sys.stderr)
    return 2


def export_ssp_command(args: argparse.Namespace) -> int:
    """``orchestrate export-ssp <scenario> -o FILE.ssp [--case NAME] [--inline]``."""
    from .exporter import export_ssp

    try:
        from ..course.scenarios import get_scenario
    except ImportError as error:
        return _fail("export-ssp", f"scenarios are not available: {error}")
    try:
        scenario = get_scenario(args.scenario)
    except KeyError as error:
        return _fail("export-ssp", error.args[0])
    try:
        cases = scenario.cases()
    except OrchestrateError as error:
        return _fail("export-ssp", str(error))
    if not cases:
        return _fail("export-ssp", f"scenario {args.scenario!r} has no cases")
    if args.case is None:
        chosen = cases[:1]
    elif args.case == "all":
        chosen = cases
    else:
        chosen = [c for c in cases if c.name == args.case]
        if not chosen:
            return _fail("export-ssp", f"scenario {args.scenario!r} has no case {args.case!r}; its "
                                       f"cases are {', '.join(c.name for c in cases)} (or 'all')")
    output = Path(args.output)
    if output.suffix.lower() != ".ssp":
        return _fail("export-ssp", f"output {output} must end in .ssp")
    for case in chosen:
        target = output if args.case != "all" or len(cases) == 1 else \
            output.with_name(f"{output.stem}_{case.name}{output.suffix}")
        try:
            path = export_ssp(case.system, target, experiment=case.experiment,
                              parameter_values="inline" if args.inline else "ssv",
                              name=args.scenario if len(cases) == 1 else f"{args.scenario}_{case.name}")
        except OrchestrateError as error:
            message = str(error)
            problems = getattr(error, "problems", None)
            if problems:
                message = f"{problems[0]}" + (f" (and {len(problems) - 1} more)" if len(problems) > 1 else "")
            return _fail("export-ssp", message)
        others = [c.name for c in cases if c is not case] if args.case is None else []
        note = f" (case {case.name}; other cases: {', '.join(others)}; --case NAME or all)" if others else ""
        print(f"wrote {path}{note}")
    return 0


def format_environment(environment: dict[str, str], shell: str) -> list[str]:
    """Shell lines that set ``environment``: ``export K='v'`` (sh) or ``$env:K = 'v'`` (powershell)."""
    if shell == "powershell":
        return [f"$env:{key} = '{value.replace(chr(39), chr(39) * 2)}'" for key, value in environment.items()]
    return [f"export {key}={shlex.quote(value)}" for key, value in environment.items()]


def _windows_environment(environment: dict[str, str]) -> dict[str, str]:
    """The variables for a Windows host: no LD_PRELOAD; python3.dll's folder first on PATH.

    The pythonfmu DLL links ``python3.dll`` (Windows allows no undefined symbols), which
    Windows finds on PATH; it lives in ``sys.base_prefix``, the venv's python.exe beside it.
    """
    import os
    import site

    packages = [p for p in site.getsitepackages() if Path(p).is_dir()]
    path = [sys.base_prefix, str(Path(sys.executable).parent)]
    rest = environment.get("PATH", os.environ.get("PATH", "")).split(os.pathsep)
    return {
        "PYTHONHOME": environment.get("PYTHONHOME", sys.base_prefix),
        "PYTHONPATH": environment.get("PYTHONPATH", os.pathsep.join(packages)),
        "PATH": os.pathsep.join(dict.fromkeys(p for p in path + rest if p)),
    }


def host_env_command(args: argparse.Namespace) -> int:
    """``orchestrate host-env [--shell sh|powershell]``."""
    shell = args.shell
    try:
        environment = host_environment()
    except HostEnvironmentError as error:  # no shared libpython
        if shell != "powershell":
            return _fail("host-env", str(error))
        environment = {}  # Windows needs no shared-library preload: build the rest here
    if shell == "powershell":
        environment = _windows_environment(environment)
    print("# environment for a non-Python FMI host (ecos, OMSimulator, ...) to run pythonfmu FMUs")
    for line in format_environment(environment, shell):
        print(line)
    return 0


def register(subparsers) -> None:
    """Add ``export-ssp`` and ``host-env`` to an argparse ``subparsers`` object."""
    export = subparsers.add_parser(
        "export-ssp", help="export a scenario's system as an SSP 1.0 package",
        description="Write a scenario's system (its first case, or --case NAME) as an SSP 1.0 "
                    "package: SystemStructure.ssd, the FMUs under resources/, start values as .ssv.")
    export.add_argument("scenario", help="scenario id (see `orchestrate list`)")
    export.add_argument("-o", "--output", required=True, type=output_path, help="the .ssp file to write")
    export.add_argument("--case", help="case of the scenario to export (default: the first); 'all' "
                                       "writes FILE_<case>.ssp for every case")
    export.add_argument("--inline", action="store_true",
                        help="write start values inline in the SSD instead of .ssv files")
    export.set_defaults(func=export_ssp_command)
    host = subparsers.add_parser(
        "host-env", help="print the environment a non-Python FMI tool needs for pythonfmu FMUs",
        description="Print shell lines that let a non-Python FMI host (the ecos command line, "
                    "OMSimulator, ...) run pythonfmu FMUs: libpython preloaded globally, "
                    "PYTHONHOME and PYTHONPATH of this interpreter.  Use: eval \"$(orchestrate host-env)\".")
    host.add_argument("--shell", choices=("sh", "powershell"), default="sh",
                      help="sh (export lines, default) or powershell ($env: lines)")
    host.set_defaults(func=host_env_command)

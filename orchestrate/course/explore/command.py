"""The ``orchestrate explore`` and ``orchestrate animate`` commands.

    orchestrate explore quarter_car               a window: sliders, input switch, drawing, plots
    orchestrate explore predator_prey --input window
    orchestrate explore quarter_car --benchmark   no window: time per slider move
    orchestrate animate quarter_car_step -o anim.gif

``register(subparsers)`` adds both subcommands to the main command line; each
``func(args)`` returns the exit status: 0, or 2 with a one-line
``orchestrate <cmd>: error: ...`` on stderr for bad input (never a traceback).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import time
from dataclasses import replace

from ...errors import OrchestrateError
from ...experiment import Experiment
from ...files import output_path
from ...values import parse_scalar
from .model import ExploreError, ExplorerModel
from .setups import SETUPS

PROGRAM = "orchestrate"
EXAMPLE_ANIMATION = "orchestrate animate quarter_car_step -o anim.gif"

EXPLORE_DESCRIPTION = """\
An interactive window, like the report's Unity tool: sliders for the unit's and
the input generator's parameters (ranges from the units' declarations), a switch
for the input kind (step, sine, bump, ISO 8608 road; constant, window, periodic
fishing), the animated system (masses, springs and damper over the road; the
phase point on its orbit) and live plots.  Every slider move re-simulates the
coupled FMUs with orchestrate (a short, coarse run: 8 s at 5 ms for the car, 60
months at 0.1 month for predator-prey).  TARGET is quarter_car, predator_prey or
a scenario id (see `orchestrate list`).  Needs a display; without one, render an
animation with `orchestrate animate`."""

ANIMATE_DESCRIPTION = """\
Render the explorer's drawing and plots of a scenario (or of quarter_car /
predator_prey with the explorer's defaults) to an animated GIF (always
available, via Pillow) or MP4 (needs ffmpeg).  The simulated interval is spread
over --duration seconds of playback at --fps frames per second."""


class CommandError(Exception):
    """Bad input to a command: reported as one line with exit status 2."""


def _one_line_errors(parser: argparse.ArgumentParser, command: str) -> None:
    """Make argparse report usage errors as ``orchestrate <cmd>: error: ...`` (status 2)."""
    def error(message: str):
        print(f"{PROGRAM} {command}: error: {message} (see `{PROGRAM} {command} --help`)",
              file=sys.stderr)
        sys.exit(2)

    parser.error = error  # type: ignore[method-assign]


def _fail(command: str, message: str) -> int:
    print(f"{PROGRAM} {command}: error: {message}", file=sys.stderr)
    return 2


def parse_params(items: list[str]) -> dict[str, object]:
    values = {}
    for item in items:
        name, equals, text = item.partition("=")
        if not equals or not name.strip():
            raise CommandError(f"--param {item!r} is not NAME=VALUE (e.g. --param d=1500 or "
                               "--param road_profile.amplitude=0.05)")
        values[name.strip()] = parse_scalar(text)
    return values


def parse_size(text: str) -> tuple[int, int]:
    width, x, height = text.lower().partition("x")
    try:
        return int(width), int(height)
    except ValueError:
        raise CommandError(
            f"--size {text!r} is not WIDTHxHEIGHT in pixels (e.g. 640x360)") from None


def _common_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--case", metavar="NAME",
                        help="case of a scenario with several (default: its first)")
    parser.add_argument("--set", dest="parameter_set", metavar="NAME",
                        help="named parameter set of the unit (e.g. passenger_car, report_table)")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                        help="start value of a parameter (repeatable): d=1500, "
                             "road_profile.amplitude=0.05")
    parser.add_argument("--input", dest="kind", metavar="KIND",
                        help="input kind: step, sine, bump, iso8608 (road); constant, window, "
                             "periodic (fishing)")
    parser.add_argument("--stop-time", type=float, metavar="T", help="simulated time")
    parser.add_argument("--step-size", type=float, metavar="H", help="communication step")
    parser.add_argument("--exaggerate", type=float, default=1.0, metavar="K",
                        help="quarter_car: draw displacements K times larger (default 1: to scale)")


def register(subparsers: argparse._SubParsersAction) -> tuple[argparse.ArgumentParser, ...]:
    """Add the ``explore`` and ``animate`` subcommands to ``subparsers``; returns their parsers."""
    explore = subparsers.add_parser(
        "explore", help="interactive window: sliders, input switch, animated drawing, live plots",
        description=EXPLORE_DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    explore.add_argument("target", metavar="TARGET",
                         help="quarter_car, predator_prey or a scenario id")
    _common_arguments(explore)
    explore.add_argument("--benchmark", nargs="?", const=20, type=int, metavar="N",
                         help="open no window: move the sliders N times (default 20) headless "
                              "and print the time per update")
    explore.set_defaults(func=run_explore)
    _one_line_errors(explore, "explore")

    animate = subparsers.add_parser(
        "animate", help="render the explorer's drawing of a scenario to a GIF or MP4 file",
        description=ANIMATE_DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    animate.add_argument("target", metavar="SCENARIO",
                         help="scenario id (see `orchestrate list`), quarter_car or predator_prey")
    animate.add_argument("-o", "--output", type=output_path, metavar="FILE",
                         help="FILE.gif or FILE.mp4 (required)")
    _common_arguments(animate)
    animate.add_argument("--fps", type=float, default=12.0, help="frames per second (default 12)")
    animate.add_argument("--duration", type=float, default=8.0, metavar="SECONDS",
                         help="playback length (default 8 s)")
    animate.add_argument("--frames", type=int, metavar="N", help="number of frames (overrides "
                                                                 "--duration)")
    animate.add_argument("--size", default="640x360", metavar="WxH",
                         help="frame size in pixels (default 640x360)")
    animate.add_argument("--dpi", type=float, default=80.0,
                         help="resolution: larger makes text and lines bigger (default 80)")
    animate.set_defaults(func=run_animate)
    _one_line_errors(animate, "animate")
    return explore, animate


def build_model(args: argparse.Namespace, simulate_now: bool = True,
                live: bool = False) -> ExplorerModel:
    """The ExplorerModel the arguments ask for (a unit with the explorer's defaults, or a case).

    With ``live`` (the explorer) a scenario case runs at the explorer's coarse step
    when its own is finer, unless --step-size says otherwise, so that a slider
    move re-simulates quickly; ``animate`` keeps the case's experiment.
    """
    if not math.isfinite(args.exaggerate) or args.exaggerate <= 0:
        raise CommandError(f"--exaggerate {args.exaggerate:g} must be a positive number")
    values = parse_params(args.param)
    options = {"parameter_set": args.parameter_set, "kind": args.kind, "values": values}
    if args.target in SETUPS:
        if args.case is not None:
            raise CommandError(f"--case applies to scenarios; {args.target} is a unit")
        experiment = _with_times(SETUPS[args.target].experiment, args.stop_time, args.step_size)
        return ExplorerModel(args.target, experiment=experiment, simulate_now=simulate_now,
                             **options)
    from ..scenarios import get_scenario

    try:
        scenario = get_scenario(args.target)
    except KeyError as error:
        raise CommandError(f"{error.args[0]}; or a unit: {', '.join(SETUPS)}") from None
    cases = scenario.cases()
    if args.case is None:
        case = cases[0]
    else:
        by_name = {c.name: c for c in cases}
        if args.case not in by_name:
            raise CommandError(f"scenario {scenario.id} has no case {args.case!r}; its cases: "
                               f"{', '.join(by_name)}")
        case = by_name[args.case]
    step_size = args.step_size
    if live and step_size is None:
        setup = SETUPS["quarter_car" if "quarter_car" in case.system.instances else "predator_prey"]
        step_size = max(case.experiment.step_size, setup.step_size)
    experiment = _with_times(case.experiment, args.stop_time, step_size)
    return ExplorerModel.from_case(case, experiment=experiment, simulate_now=simulate_now,
                                   **options)


def _with_times(experiment: Experiment, stop_time: float | None,
                step_size: float | None) -> Experiment:
    """``experiment`` with the stop time and step size given on the command line (None: its own)."""
    given = {"stop_time": stop_time, "step_size": step_size}
    return replace(experiment, **{k: v for k, v in given.items() if v is not None})


# -- explore --------------------------------------------------------------------------------------
def display_problem() -> str | None:
    """Why no window can be opened here, or None (checked before opening one)."""
    hint = f"use `{EXAMPLE_ANIMATION}` to render to a file"
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY")
                                                 or os.environ.get("WAYLAND_DISPLAY")):
        return f"no display available (DISPLAY is not set); {hint}"
    import matplotlib

    backend = matplotlib.get_backend()
    try:
        from matplotlib.backends import BackendFilter, backend_registry

        passive = backend_registry.list_builtin(BackendFilter.NON_INTERACTIVE)
    except ImportError:  # matplotlib < 3.9
        passive = ["agg", "cairo", "pdf", "pgf", "ps", "svg", "template"]
    if backend.lower() in passive:
        source = ("MPLBACKEND" if os.environ.get("MPLBACKEND")
                  else "no GUI toolkit found (install tkinter, e.g. python3-tk, or PyQt)")
        return (f"no interactive matplotlib backend: it is {backend!r} ({source}); {hint}")
    return None


def benchmark(model: ExplorerModel, moves: int, stream=None) -> dict[str, float]:
    """Move the sliders ``moves`` times headless (Agg); print and return the timings.

    Each move sets one unit slider (in turn) to another value inside its range,
    re-simulates through the FMUs and redraws the whole window (1300 x 750 px).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from .view import ExplorerView

    figure = Figure(figsize=(13.0, 7.5), dpi=100)
    FigureCanvasAgg(figure)
    view = ExplorerView(model, figure=figure, debounce=0)
    figure.canvas.draw()
    names = list(model.setup.unit_controls)
    totals, simulations = [], []
    for i in range(moves):
        name = names[i % len(names)]
        slider = view.sliders[name]
        fraction = (0.2, 0.5, 0.35, 0.65)[(i // len(names)) % 4]
        position = slider.valmin + fraction * (slider.valmax - slider.valmin)
        began = time.perf_counter()
        slider.set_val(position)  # re-simulates; the Agg canvas redraws at once
        totals.append(time.perf_counter() - began)
        simulations.append(model.update_seconds)
    timing = {"moves": moves, "simulate_median_s": statistics.median(simulations),
              "simulate_max_s": max(simulations), "total_median_s": statistics.median(totals),
              "total_max_s": max(totals)}
    print(f"{model.describe()}\n{moves} slider moves: re-simulation through the FMUs median "
          f"{1000 * timing['simulate_median_s']:.0f} ms (max {1000 * timing['simulate_max_s']:.0f} "
          f"ms); with redrawing the window (Agg, 1300x750 px) median "
          f"{1000 * timing['total_median_s']:.0f} ms (max {1000 * timing['total_max_s']:.0f} ms)",
          file=stream or sys.stdout)
    return timing


def run_explore(args: argparse.Namespace) -> int:
    """Execute ``orchestrate explore``; return the exit status."""
    try:
        if args.benchmark is not None:
            if not 1 <= args.benchmark <= 1000:
                raise CommandError(f"--benchmark {args.benchmark} must be from 1 to 1000 moves")
            benchmark(build_model(args, live=True), args.benchmark)
            return 0
        problem = display_problem()
        if problem is None:
            model = build_model(args, live=True)
            import matplotlib.pyplot as plt

            from .view import ExplorerView

            try:
                view = ExplorerView(model, exaggeration=args.exaggerate)
            except Exception as error:  # e.g. a DISPLAY that does not answer
                problem = (f"cannot open a window: {str(error).splitlines()[0]}; use "
                           f"`{EXAMPLE_ANIMATION}` to render to a file")
            else:
                view.start()
                print(f"{model.describe()}; close the window to end", file=sys.stderr)
                plt.show()
                return 0
        return _fail("explore", problem)
    except (CommandError, ExploreError, OrchestrateError) as error:
        return _fail("explore", str(error).splitlines()[0])


# -- animate --------------------------------------------------------------------------------------
def run_animate(args: argparse.Namespace) -> int:
    """Execute ``orchestrate animate``; return the exit status."""
    from .animation import AnimationError, make_writer, render

    try:
        if args.output is None:
            raise CommandError(f"give the output file: -o FILE.gif or -o FILE.mp4 "
                               f"(e.g. `{EXAMPLE_ANIMATION}`)")
        size = parse_size(args.size)
        make_writer(args.output, args.fps if args.fps > 0 else 1)  # fail before simulating
        model = build_model(args)
        rendered = render(model, args.output, fps=args.fps, duration=args.duration,
                          frames=args.frames, size=size, dpi=args.dpi,
                          exaggeration=args.exaggerate)
    except (CommandError, ExploreError, AnimationError, OrchestrateError) as error:
        return _fail("animate", str(error).splitlines()[0])
    except OSError as error:
        return _fail("animate", f"cannot write {args.output}: {error.strerror or error}")
    print(f"{model.describe()}\n{rendered.path}: {rendered.frames} frames, "
          f"{rendered.size[0]}x{rendered.size[1]} px, {rendered.fps:g} fps, "
          f"{rendered.bytes / 1024:.0f} KiB ({rendered.seconds:.1f} s)")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Stand-alone entry point: ``python -m orchestrate.course.explore explore quarter_car``."""
    parser = argparse.ArgumentParser(prog=PROGRAM)
    register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())

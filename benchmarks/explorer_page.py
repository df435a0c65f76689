"""Benchmark: a re-simulation in the explorer's web page against the explorer's window.

The page: Voila serves notebooks/explore_quarter_car.ipynb on localhost and
headless chromium opens it; the benchmark drags the damper's slider with the
mouse --moves times, back and forth, and the page itself times each from the
release of the mouse button to the readout that follows the new picture (the
kernel renders and sends the figure, then the readout).  The window: the Tk
explorer (TkAgg) on an X display, Xvfb started here if none is set; each move
sets the damper's slider to the same values and times the update with the
window's redraw (``set_val``, then Tk's event flush that draws), without
the window's 60 ms rest delay after a drag.  Both run the same ExplorerModel:
8 s of the car at 5 ms steps through the FMUs.  Prints the medians, the ratio,
the machine's load before and after.

Run:  python benchmarks/explorer_page.py [--moves 10]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPOSITORY))

#: Damper values [N.s/m] the window is set to, in turn (the page's drags reach about these).
WINDOW_VALUES = (700.0, 2700.0)
#: Pixels of each drag in the page, in turn.
DRAGS = (-20, 20)


def page_timings(moves: int) -> dict[str, list[float]]:
    """Milliseconds per re-simulation in the page: release to readout, and the kernel's simulation."""
    from tests.notebooks.browser import chromium, voila_page
    from tests.notebooks.explorer_page import ExplorerPage

    latencies, simulations = [], []
    with tempfile.TemporaryDirectory() as work:
        notebook = REPOSITORY / "notebooks" / "explore_quarter_car.ipynb"
        with voila_page(notebook, Path(work) / "voila.log") as address, chromium() as driver:
            page = ExplorerPage(driver, address)
            for i in range(moves):
                latencies.append(page.drag("d [N.s/m]", DRAGS[i % len(DRAGS)]))
                simulations.append(page.readout()["simulate_ms"])
    return {"update_ms": latencies, "simulate_ms": simulations}


def window_timings(moves: int) -> dict[str, list[float]]:
    """Milliseconds per update of the Tk window (run in this process, on TkAgg)."""
    import matplotlib

    matplotlib.use("TkAgg")
    import matplotlib.pyplot as plt

    from orchestrate.course.explore import ExplorerModel
    from orchestrate.course.explore.view import ExplorerView

    figure = plt.figure(figsize=(13.0, 7.5))
    view = ExplorerView(ExplorerModel("quarter_car"), figure=figure, debounce=0)
    plt.show(block=False)
    figure.canvas.draw()
    figure.canvas.flush_events()
    updates, simulations = [], []
    for i in range(moves):
        began = time.perf_counter()
        view.sliders["d"].set_val(WINDOW_VALUES[i % len(WINDOW_VALUES)])  # re-simulates
        figure.canvas.flush_events()  # Tk runs the redraw the update asked for
        updates.append(1000 * (time.perf_counter() - began))
        simulations.append(1000 * view.model.update_seconds)
    plt.close(figure)
    return {"update_ms": updates, "simulate_ms": simulations}


def run_window(moves: int) -> dict[str, list[float]]:
    """:func:`window_timings` in a child process on an X display (Xvfb when none is set)."""
    env = dict(os.environ)
    env.pop("MPLBACKEND", None)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPOSITORY), env.get("PYTHONPATH")) if p)
    server = None
    if not env.get("DISPLAY"):
        if shutil.which("Xvfb") is None:
            sys.exit("explorer_page: no DISPLAY and no Xvfb: apt-get install xvfb (scripts/setup.sh does)")
        display = f":{90 + os.getpid() % 100}"
        server = subprocess.Popen(["Xvfb", display, "-screen", "0", "1600x1000x24", "-nolisten", "tcp"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(1.0)
        env["DISPLAY"] = display
    try:
        done = subprocess.run([sys.executable, __file__, "--window-only", "--moves", str(moves)],
                              capture_output=True, text=True, env=env, timeout=600)
    finally:
        if server is not None:
            server.terminate()
            server.wait()
    if done.returncode != 0:
        sys.exit(f"explorer_page: the window's run failed:\n{done.stderr[-2000:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def _median(values: list[float]) -> float:
    return statistics.median(values)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--moves", type=int, default=10, help="slider moves in each front end")
    parser.add_argument("--window-only", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.window_only:
        print(json.dumps(window_timings(args.moves)))
        return 0
    load_before = os.getloadavg()
    window = run_window(args.moves)
    page = page_timings(args.moves)
    load_after = os.getloadavg()
    for name, timing in (("Tk window (TkAgg, Xvfb)", window), ("web page (Voila, chromium)", page)):
        print(f"{name}: {args.moves} moves, update median {_median(timing['update_ms']):.0f} ms "
              f"(max {max(timing['update_ms']):.0f}), of which simulation median "
              f"{_median(timing['simulate_ms']):.0f} ms")
    ratio = _median(page["update_ms"]) / _median(window["update_ms"])
    print(f"page / window: {ratio:.2f}x (target: at most 1.5x)")
    print(f"load average {load_before[0]:.1f} before, {load_after[0]:.1f} after; "
          f"{os.cpu_count()} CPUs")
    return 0


if __name__ == "__main__":
    sys.exit(main())

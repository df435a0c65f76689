#!/usr/bin/env python3
"""Cost of the master's guards: the non-finite check, and a feedback loop against a raw textbook loop.

Usage: python benchmarks/exchange_cost.py [--repeat R]

1. quarter_car_step with ``jacobi`` (h = 1 ms, 8 s, every output recorded), run
   as orchestrate runs it and with its non-finite check (``FiniteCheck``)
   removed: the ratio is what the check costs.
2. The two-mass oscillator of the conformance suite (two C FMUs in a feedback
   loop, h = 1 ms, 5 s) with ``jacobi``, against the same textbook Jacobi loop
   written on raw ctypes calls: the ratio is the master's overhead on a loop.

CPU time (this process), best of R interleaved rounds, so a busy machine skews the
ratios little; the absolute figures depend on the machine and its load.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from orchestrate import System  # noqa: E402
from orchestrate.execution import Execution  # noqa: E402
from orchestrate.experiment import Experiment
from orchestrate.fmu import FMUFile, Slave  # noqa: E402
from orchestrate.observers import FiniteCheck  # noqa: E402
from orchestrate.course.scenarios import get_scenario  # noqa: E402
from tests.conformance.cfmu.build import build_c_fmu  # noqa: E402
from tests.conformance.two_mass_oscillator import MASS_1, MASS_2, oscillator_system  # noqa: E402

H, OSCILLATOR_STOP = 1e-3, 5.0


def run(system: System, stop: float, with_check: bool) -> None:
    execution = Execution(system.check(), Experiment(stop_time=stop, step_size=H, algorithm="jacobi"),
                          progress=False)
    if not with_check:
        execution.observers = [o for o in execution.observers if not isinstance(o, FiniteCheck)]
    execution.run()


def raw_textbook_jacobi(path: Path) -> None:
    """Step both, read mass 1, set mass 2, read mass 2's force again, set mass 1; no recording."""
    fmu = FMUFile.open(path)
    one, two = Slave(fmu, "mass_1"), Slave(fmu, "mass_2")
    for slave, values in ((one, MASS_1), (two, MASS_2)):
        slave.setup_experiment(0.0, OSCILLATOR_STOP)
        slave.set(values)
        slave.enter_initialization_mode()
        slave.exit_initialization_mode()
    get1, set2 = one.channel(["x", "v"], "Real", "get"), two.channel(["x_in", "v_in"], "Real", "set")
    get2, set1 = two.channel(["x", "v", "F_out"], "Real", "get"), one.channel(["F_in"], "Real", "set")
    do_step, getr, setr = one.dll.fmi2DoStep, one.dll.fmi2GetReal, one.dll.fmi2SetReal
    c1, c2 = one.component, two.component
    for n in range(round(OSCILLATOR_STOP / H)):
        do_step(c1, n * H, H, 1)
        do_step(c2, n * H, H, 1)
        getr(c1, get1.vrs, 2, get1.values)
        set2.values[0], set2.values[1] = get1.values[0], get1.values[1]
        setr(c2, set2.vrs, 2, set2.values)
        getr(c2, get2.vrs, 3, get2.values)
        set1.values[0] = get2.values[2]
        setr(c1, set1.vrs, 1, set1.values)
    for slave in (one, two):
        slave.terminate()
        slave.free()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    car = get_scenario("quarter_car_step").cases()[0].system
    mass = build_c_fmu("oscillator_mass", tempfile.mkdtemp(prefix="exchange_cost_"))
    runs = {
        "quarter_car_step, jacobi": lambda: run(car, 8.0, True),
        "quarter_car_step, jacobi, no FiniteCheck": lambda: run(car, 8.0, False),
        "oscillator loop, jacobi": lambda: run(oscillator_system(mass), OSCILLATOR_STOP, True),
        "oscillator loop, raw textbook Jacobi": lambda: raw_textbook_jacobi(mass),
    }
    steps = {"quarter_car_step": round(8.0 / H), "oscillator": round(OSCILLATOR_STOP / H)}
    best = {name: float("inf") for name in runs}
    for round_ in range(args.repeat):
        order = list(runs.items())
        for name, function in (order if round_ % 2 == 0 else order[::-1]):  # no run always first
            began = time.process_time()
            function()
            best[name] = min(best[name], time.process_time() - began)
    print(f"CPU us/step, best of {args.repeat} interleaved rounds (h = {H:g})")
    per_step = {n: 1e6 * t / steps[n.split(",")[0].split(" ")[0]] for n, t in best.items()}
    for name, value in per_step.items():
        print(f"  {name:42s} {value:8.2f}")
    names = list(per_step)
    print(f"FiniteCheck: with / without = {per_step[names[0]] / per_step[names[1]]:.3f}")
    print(f"feedback loop: orchestrate / raw textbook loop = {per_step[names[2]] / per_step[names[3]]:.2f}")


if __name__ == "__main__":
    main()
